//! Eigenvalues through nalgebra's real Schur form with a bounded QR iteration (its unbounded
//! form can loop forever on hard matrices), for the stability checks of the linear tools.

use nalgebra::{Complex, DMatrix, Schur};

use super::error::{LinearError, LinearResult};

/// QR sweeps allowed per state in the real Schur decomposition (LAPACK allows 30).
const SCHUR_SWEEPS_PER_STATE: usize = 30;

/// The eigenvalues (1/s) of the square matrix `m`, labelled `what` in errors, in the order of
/// its real Schur form.
pub fn eigenvalues(what: &'static str, m: &DMatrix<f64>) -> LinearResult<Vec<Complex<f64>>> {
    Ok(schur_form_eigenvalues(&real_schur(what, m)?.1))
}

/// The eigenvalues of a quasi-upper-triangular `t`, block by block.
fn schur_form_eigenvalues(t: &DMatrix<f64>) -> Vec<Complex<f64>> {
    let mut values = Vec::with_capacity(t.nrows());
    for (i, size) in diagonal_blocks(t) {
        if size == 1 {
            values.push(Complex::new(t[(i, i)], 0.0));
            continue;
        }
        // A 2x2 block [[a, b], [c, d]]: (a + d)/2 ± sqrt(((a - d)/2)^2 + b c).
        let (a, b, c, d) = (t[(i, i)], t[(i, i + 1)], t[(i + 1, i)], t[(i + 1, i + 1)]);
        let (mean, half_difference) = (0.5 * (a + d), 0.5 * (a - d));
        let discriminant = half_difference * half_difference + b * c;
        let root = Complex::new(discriminant, 0.0).sqrt();
        values.push(Complex::new(mean, 0.0) + root);
        values.push(Complex::new(mean, 0.0) - root);
    }
    values
}

/// The largest real part (1/s) of the eigenvalues of `m`: negative for a stable system.
pub fn spectral_abscissa(what: &'static str, m: &DMatrix<f64>) -> LinearResult<f64> {
    Ok(spectral_abscissa_of_schur_form(&real_schur(what, m)?.1))
}

/// The largest real part of the eigenvalues of a quasi-upper-triangular `t`.
pub(super) fn spectral_abscissa_of_schur_form(t: &DMatrix<f64>) -> f64 {
    schur_form_eigenvalues(t)
        .iter()
        .map(|l| l.re)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// The real Schur form A = U T U^T (U orthogonal, T quasi-upper-triangular); fails with
/// [`LinearError::NoConvergence`] (residual NaN: none is defined) if the QR iteration stalls.
pub(super) fn real_schur(
    what: &'static str,
    a: &DMatrix<f64>,
) -> LinearResult<(DMatrix<f64>, DMatrix<f64>)> {
    let iterations = SCHUR_SWEEPS_PER_STATE * a.nrows().max(1);
    Schur::try_new(a.clone(), f64::EPSILON, iterations)
        .map(Schur::unpack)
        .ok_or(LinearError::NoConvergence {
            what,
            iterations,
            residual: f64::NAN,
        })
}

/// The diagonal blocks of a quasi-upper-triangular `t` as (first index, size 1 or 2): a 2x2
/// block wherever the subdiagonal entry is nonzero.
pub(super) fn diagonal_blocks(t: &DMatrix<f64>) -> Vec<(usize, usize)> {
    let n = t.nrows();
    let mut blocks = Vec::with_capacity(n);
    let mut i = 0;
    while i < n {
        let size = if i + 1 < n && t[(i + 1, i)] != 0.0 {
            2
        } else {
            1
        };
        blocks.push((i, size));
        i += size;
    }
    blocks
}
