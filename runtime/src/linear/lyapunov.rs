//! The continuous Lyapunov equation A X + X A^T + Q = 0 by the Bartels-Stewart method on the
//! real Schur form of A (1x1 and 2x2 diagonal blocks), and the symmetry helpers it shares with
//! the Riccati solvers.

use nalgebra::{DMatrix, DMatrixView};

use super::error::{ensure_finite, ensure_shape, LinearError, LinearResult};
use super::spectrum::{diagonal_blocks, real_schur, spectral_abscissa_of_schur_form};

/// Largest asymmetry max|M - M^T| accepted in a symmetric input, relative to max|M|: a few
/// hundred rounding errors, so that products such as C^T C pass and genuine asymmetry fails.
const SYMMETRY_TOLERANCE: f64 = 1e-10;

/// The solution X (symmetric) of A X + X A^T + Q = 0 for a stable A (every eigenvalue with a
/// negative real part) and a symmetric Q: for Q >= 0, the Gramian X = ∫ e^{A t} Q e^{A^T t} dt.
/// Fails with [`LinearError::NotStabilizing`] if A is not stable.
pub fn solve_lyapunov(a: &DMatrix<f64>, q: &DMatrix<f64>) -> LinearResult<DMatrix<f64>> {
    let n = a.nrows();
    ensure_shape("A", a, n, n)?;
    ensure_shape("Q", q, n, n)?;
    ensure_finite("A", a)?;
    ensure_finite("Q", q)?;
    ensure_symmetric("Q", q)?;
    let (u, t) = real_schur("A", a)?;
    let max_real_part = spectral_abscissa_of_schur_form(&t);
    if max_real_part >= 0.0 {
        return Err(LinearError::NotStabilizing {
            what: "A",
            max_real_part,
        });
    }
    solve_in_schur_basis(&u, &t, &symmetric_part(q))
}

/// [`solve_lyapunov`] without validation or stability check, for a symmetric `q`: unique
/// whenever no two eigenvalues of A sum to zero (used by Newton steps on an unstable iterate).
pub(super) fn solve_lyapunov_unchecked(
    a: &DMatrix<f64>,
    q: &DMatrix<f64>,
) -> LinearResult<DMatrix<f64>> {
    let (u, t) = real_schur("A", a)?;
    solve_in_schur_basis(&u, &t, q)
}

/// Fails unless `m` is symmetric up to [`SYMMETRY_TOLERANCE`]; asymmetry is reported as
/// [`LinearError::Unsolvable`] since the equations are defined for symmetric data only.
pub(super) fn ensure_symmetric(what: &'static str, m: &DMatrix<f64>) -> LinearResult<()> {
    let asymmetry = (m - m.transpose()).amax();
    if asymmetry <= SYMMETRY_TOLERANCE * m.amax() {
        Ok(())
    } else {
        Err(LinearError::Unsolvable {
            what,
            reason: format!("it must be symmetric, but max|M - M^T| = {asymmetry:e}"),
        })
    }
}

/// (M + M^T) / 2: removes the rounding asymmetry of a matrix that is symmetric in exact
/// arithmetic.
pub(super) fn symmetric_part(m: &DMatrix<f64>) -> DMatrix<f64> {
    (m + m.transpose()) * 0.5
}

/// X = U Y U^T where T Y + Y T^T + U^T Q U = 0, for A = U T U^T and a symmetric `q`.
fn solve_in_schur_basis(
    u: &DMatrix<f64>,
    t: &DMatrix<f64>,
    q: &DMatrix<f64>,
) -> LinearResult<DMatrix<f64>> {
    let f = u.transpose() * q * u;
    let y = solve_quasi_triangular(t, &f)?;
    Ok(symmetric_part(&(u * y * u.transpose())))
}

/// The symmetric Y with T Y + Y T^T + F = 0 for quasi-upper-triangular T and symmetric F:
/// block columns from the last, each by back substitution over its block rows i <= j (the rows
/// below follow by symmetry), each block a Sylvester equation of order at most 4.
fn solve_quasi_triangular(t: &DMatrix<f64>, f: &DMatrix<f64>) -> LinearResult<DMatrix<f64>> {
    let n = t.nrows();
    let blocks = diagonal_blocks(t);
    let mut y = DMatrix::zeros(n, n);
    // Right-hand side of T Y + Y T^T = -F, less the terms of the block columns already solved.
    let mut rhs = -f;
    for (jb, &(j, q)) in blocks.iter().enumerate().rev() {
        for &(i, p) in blocks[..=jb].iter().rev() {
            let below = i + p;
            let mut r = rhs.view((i, j), (p, q)).clone_owned();
            r -= t.view((i, below), (p, n - below)) * y.view((below, j), (n - below, q));
            let block = solve_block_sylvester(t.view((i, i), (p, p)), t.view((j, j), (q, q)), &r)?;
            y.view_mut((i, j), (p, q)).copy_from(&block);
            y.view_mut((j, i), (q, p)).copy_from(&block.transpose());
        }
        // (Y T^T)_{:,k} holds Y_{:,j} T_{kj}^T for every block column k < j.
        let mut earlier = rhs.columns_mut(0, j);
        earlier -= y.columns(j, q) * t.view((0, j), (j, q)).transpose();
    }
    Ok(y)
}

/// The p x q block Y of T_ii Y + Y T_jj^T = R, through its Kronecker form
/// (I ⊗ T_ii + T_jj ⊗ I) vec(Y) = vec(R) (column-major vec); singular when an eigenvalue of
/// T_ii and one of T_jj sum to zero.
fn solve_block_sylvester(
    tii: DMatrixView<f64>,
    tjj: DMatrixView<f64>,
    r: &DMatrix<f64>,
) -> LinearResult<DMatrix<f64>> {
    let (p, q) = (tii.nrows(), tjj.nrows());
    let kronecker = DMatrix::from_fn(p * q, p * q, |row, col| {
        let (a, b, c, d) = (row % p, row / p, col % p, col / p);
        let left = if b == d { tii[(a, c)] } else { 0.0 };
        let right = if a == c { tjj[(b, d)] } else { 0.0 };
        left + right
    });
    let vec_r = DMatrix::from_column_slice(p * q, 1, r.as_slice());
    kronecker
        .lu()
        .solve(&vec_r)
        .map(|v| DMatrix::from_column_slice(p, q, v.as_slice()))
        .ok_or(LinearError::Singular {
            what: "Lyapunov operator (two eigenvalues of A sum to zero)",
        })
}
