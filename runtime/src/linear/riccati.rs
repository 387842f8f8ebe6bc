//! Continuous algebraic Riccati equations: the stabilizing solution of the control-form CARE
//! and, as its dual, the steady-state Kalman filter of the paper's section V.
//!
//! Method (nalgebra has no ordered Schur form): the states are scaled by powers of two that
//! balance the Hamiltonian H = [[A, -G], [-Q, -A^T]] (G = B R^-1 B^T), the matrix sign function
//! of H is computed by the determinant-scaled Newton iteration, X follows from the stable
//! invariant subspace by least squares, and Newton-Kleinman steps (one Lyapunov solve each)
//! refine X until the residual stops decreasing.
//!
//! The relative residual of a solution X is ||A^T X + X A - X G X + Q||_F divided by
//! ||A^T X||_F + ||X A||_F + ||X G X||_F + ||Q||_F, in the caller's coordinates.

use std::cmp::Ordering;

use nalgebra::DMatrix;

use super::error::{ensure_finite, ensure_shape, LinearError, LinearResult};
use super::lyapunov::{ensure_symmetric, solve_lyapunov_unchecked, symmetric_part};
use super::spectrum::spectral_abscissa;

/// Largest relative residual accepted after refinement.
const RESIDUAL_TOLERANCE: f64 = 1e-9;

/// Newton iterations allowed for the sign function before the Hamiltonian is declared to have
/// eigenvalues on (or too near) the imaginary axis.
const MAX_SIGN_ITERATIONS: usize = 100;

/// Relative change ||Z+ - Z||_F / ||Z+||_F below which the sign iteration stops: convergence is
/// quadratic, so the last iterate is then accurate to about the square of this, below the
/// rounding floor; Newton-Kleinman refinement does the rest.
const SIGN_TOLERANCE: f64 = 1e-6;

/// Relative change below which determinant scaling is switched off (it would slow the final
/// quadratic convergence).
const SCALING_CUTOFF: f64 = 1e-2;

/// Newton-Kleinman steps allowed after the sign-function solution.
const MAX_REFINEMENTS: usize = 10;

/// Relative residual at which refinement stops early: about the rounding floor of the residual's
/// evaluation (45 eps), where a further step would only be rejected.
const RESIDUAL_FLOOR: f64 = 1e-14;

/// Balancing sweeps allowed (each changes every scale by a power of two or stops).
const MAX_BALANCING_SWEEPS: usize = 64;

/// The stabilizing solution of the control-form CARE A^T X + X A - X B R^-1 B^T X + Q = 0.
#[derive(Debug, Clone, PartialEq)]
pub struct CareSolution {
    /// X, symmetric, with A - B R^-1 B^T X stable.
    pub x: DMatrix<f64>,
    /// The relative residual of X (see the module documentation).
    pub residual: f64,
    /// Newton iterations of the sign function.
    pub iterations: usize,
    /// Newton-Kleinman refinement steps accepted.
    pub refinements: usize,
}

/// The stabilizing solution of A^T X + X A - X B R^-1 B^T X + Q = 0 for n x n `a`, n x m `b`,
/// symmetric n x n `q` and symmetric positive definite m x m `r`.
/// Fails with [`LinearError::Unsolvable`] if the Hamiltonian has eigenvalues on the imaginary
/// axis (or the stable subspace is not a graph), [`LinearError::NoConvergence`] if the residual
/// stays above 1e-9 and [`LinearError::NotStabilizing`] if A - B R^-1 B^T X is not stable.
pub fn solve_care(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> LinearResult<CareSolution> {
    let solution = stabilizing_solution(a, b, q, r, &CARE_NAMES)?;
    Ok(CareSolution {
        x: solution.x,
        residual: solution.residual,
        iterations: solution.iterations,
        refinements: solution.refinements,
    })
}

/// Steady-state Kalman filter for x' = A x + w, y = C x + v with E[w w^T] = W, E[v v^T] = V
/// (intensities): A P + P A^T - P C^T V^-1 C P + W = 0, gain K = P C^T V^-1, A - K C stable.
#[derive(Debug, Clone, PartialEq)]
pub struct KalmanFilterDesign {
    /// The steady-state error covariance P, symmetric positive semidefinite.
    pub p: DMatrix<f64>,
    /// The gain K = P C^T V^-1, n x p.
    pub gain: DMatrix<f64>,
    /// The relative residual of P (the module's definition on the dual CARE, term by term the
    /// same norms as A P + P A^T - P C^T V^-1 C P + W).
    pub residual: f64,
    /// The largest real part of the eigenvalues of A - K C (1/s), negative.
    pub max_real_part: f64,
    /// Newton iterations of the sign function.
    pub iterations: usize,
    /// Newton-Kleinman refinement steps accepted.
    pub refinements: usize,
}

/// The Kalman filter of [`KalmanFilterDesign`] for n x n `a`, p x n `c`, symmetric n x n
/// `process_noise` W and symmetric positive definite p x p `measurement_noise` V, as the dual
/// CARE (A^T, C^T, W, V). Fails like [`solve_care`], with [`LinearError::Singular`] if V is not
/// positive definite.
pub fn kalman_gain(
    a: &DMatrix<f64>,
    c: &DMatrix<f64>,
    process_noise: &DMatrix<f64>,
    measurement_noise: &DMatrix<f64>,
) -> LinearResult<KalmanFilterDesign> {
    ensure_shape("C", c, c.nrows(), a.nrows())?;
    let solution = stabilizing_solution(
        &a.transpose(),
        &c.transpose(),
        process_noise,
        measurement_noise,
        &KALMAN_NAMES,
    )?;
    let noise = measurement_noise
        .clone()
        .cholesky()
        .ok_or(LinearError::Singular {
            what: KALMAN_NAMES.r,
        })?;
    // K^T = V^-1 C P.
    let gain = noise.solve(&(c * &solution.x)).transpose();
    Ok(KalmanFilterDesign {
        p: solution.x,
        gain,
        residual: solution.residual,
        max_real_part: solution.max_real_part,
        iterations: solution.iterations,
        refinements: solution.refinements,
    })
}

/// How the inputs and results of one Riccati problem are named in errors.
struct Names {
    a: &'static str,
    b: &'static str,
    q: &'static str,
    r: &'static str,
    equation: &'static str,
    closed_loop: &'static str,
}

const CARE_NAMES: Names = Names {
    a: "A",
    b: "B",
    q: "Q",
    r: "R",
    equation: "CARE",
    closed_loop: "A - B R^-1 B^T X",
};

const KALMAN_NAMES: Names = Names {
    a: "A",
    b: "C^T",
    q: "W (process noise)",
    r: "V (measurement noise)",
    equation: "Kalman filter Riccati equation",
    closed_loop: "A - K C",
};

/// A solved CARE with its closed-loop spectral abscissa.
struct Solution {
    x: DMatrix<f64>,
    residual: f64,
    iterations: usize,
    refinements: usize,
    max_real_part: f64,
}

/// The stabilizing solution of the CARE (`a`, `b`, `q`, `r`), validated and checked (residual,
/// closed-loop stability), with errors named by `names`.
fn stabilizing_solution(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    names: &Names,
) -> LinearResult<Solution> {
    let g = control_weight(a, b, q, r, names)?;
    let q = symmetric_part(q);
    let scales = symplectic_balance(a, &g, &q);
    let (a_bal, g_bal, q_bal) = (
        scale(a, &scales, -1, 1),
        scale(&g, &scales, -1, -1),
        scale(&q, &scales, 1, 1),
    );
    let (x_bal, iterations) = sign_solution(&a_bal, &g_bal, &q_bal)?;
    let (x_bal, refinements) = refine(&a_bal, &g_bal, &q_bal, x_bal)?;
    let x = scale(&x_bal, &scales, -1, -1);
    let (_, residual) = care_residual(a, &g, &q, &x);
    if residual > RESIDUAL_TOLERANCE {
        return Err(LinearError::NoConvergence {
            what: names.equation,
            iterations: refinements,
            residual,
        });
    }
    let max_real_part = spectral_abscissa(names.closed_loop, &(&a_bal - &g_bal * &x_bal))?;
    if max_real_part >= 0.0 {
        return Err(LinearError::NotStabilizing {
            what: names.closed_loop,
            max_real_part,
        });
    }
    Ok(Solution {
        x,
        residual,
        iterations,
        refinements,
        max_real_part,
    })
}

/// G = B R^-1 B^T (symmetric by construction, as F^T F with F = L^-1 B^T, R = L L^T) after
/// checking shapes, finiteness, symmetry of Q and R and definiteness of R.
fn control_weight(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    names: &Names,
) -> LinearResult<DMatrix<f64>> {
    let (n, m) = (a.nrows(), b.ncols());
    ensure_shape(names.a, a, n, n)?;
    ensure_shape(names.b, b, n, m)?;
    ensure_shape(names.q, q, n, n)?;
    ensure_shape(names.r, r, m, m)?;
    for (what, matrix) in [(names.a, a), (names.b, b), (names.q, q), (names.r, r)] {
        ensure_finite(what, matrix)?;
    }
    ensure_symmetric(names.q, q)?;
    ensure_symmetric(names.r, r)?;
    let factor = symmetric_part(r)
        .cholesky()
        .ok_or(LinearError::Singular { what: names.r })?;
    let f = factor
        .l()
        .solve_lower_triangular(&b.transpose())
        .ok_or(LinearError::Singular { what: names.r })?;
    Ok(f.transpose() * f)
}

/// Scales d_i = 2^k_i of the states (x = D x~) that balance the 1-norms of row i of [A, G] and
/// column i of [A; Q] of the scaled problem (D^-1 A D, D^-1 G D^-1, D Q D): row i and column
/// n + i of H repeat them, so this balances H by the symplectic similarity diag(D, D^-1).
/// Powers of two make the scaling exact; it evens out stiff problems (m vs m/s, 1e5 rad/s).
fn symplectic_balance(a: &DMatrix<f64>, g: &DMatrix<f64>, q: &DMatrix<f64>) -> Vec<f64> {
    let n = a.nrows();
    let mut d = vec![1.0; n];
    for _ in 0..MAX_BALANCING_SWEEPS {
        let mut changed = false;
        for i in 0..n {
            let (mut column, mut row) = (0.0, 0.0);
            for j in 0..n {
                if j != i {
                    column += a[(j, i)].abs() * d[i] / d[j];
                    row += a[(i, j)].abs() * d[j] / d[i];
                }
                column += q[(j, i)].abs() * d[i] * d[j];
                row += g[(i, j)].abs() / (d[i] * d[j]);
            }
            if column == 0.0 || row == 0.0 {
                continue;
            }
            let factor = 2f64.powi((0.5 * (row / column).log2()).round() as i32);
            if column * factor + row / factor < 0.95 * (column + row) {
                d[i] *= factor;
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    d
}

/// M with entry (i, j) multiplied by d_i^row_power d_j^col_power (powers ±1).
fn scale(m: &DMatrix<f64>, d: &[f64], row_power: i32, col_power: i32) -> DMatrix<f64> {
    DMatrix::from_fn(m.nrows(), m.ncols(), |i, j| {
        m[(i, j)] * d[i].powi(row_power) * d[j].powi(col_power)
    })
}

/// X from the sign function S of H = [[A, -G], [-Q, -A^T]]: the stable invariant subspace
/// [I; X] is the null space of S + I, so [S12; S22 + I] X = -[S11 + I; S21] (least squares by
/// QR). Returns X and the number of sign iterations.
fn sign_solution(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
) -> LinearResult<(DMatrix<f64>, usize)> {
    let n = a.nrows();
    let mut h = DMatrix::zeros(2 * n, 2 * n);
    h.view_mut((0, 0), (n, n)).copy_from(a);
    h.view_mut((0, n), (n, n)).copy_from(&-g);
    h.view_mut((n, 0), (n, n)).copy_from(&-q);
    h.view_mut((n, n), (n, n)).copy_from(&-a.transpose());
    let (mut s, iterations) = matrix_sign(h)?;
    for i in 0..2 * n {
        s[(i, i)] += 1.0;
    }
    let lhs = s.columns(n, n).clone_owned();
    let mut rhs = -s.columns(0, n);
    let qr = lhs.qr();
    qr.q_tr_mul(&mut rhs);
    let r = qr.r();
    let diagonal = r.diagonal().abs();
    if diagonal.min() <= f64::EPSILON * n as f64 * diagonal.max() {
        return Err(LinearError::Unsolvable {
            what: "Hamiltonian",
            reason: "its stable invariant subspace is not of the form [I; X] (the pair is not \
                     stabilizable or not detectable)"
                .into(),
        });
    }
    let x = r
        .solve_upper_triangular(&rhs.rows(0, n))
        .ok_or(LinearError::Singular {
            what: "stable invariant subspace",
        })?;
    Ok((symmetric_part(&x), iterations))
}

/// sign(Z) by Newton's iteration Z <- (c Z + Z^-1 / c) / 2 with determinant scaling
/// c = |det Z|^(-1/N) while far from convergence. Fails with [`LinearError::Unsolvable`] when
/// an iterate is singular or the iteration does not converge: an eigenvalue on the imaginary
/// axis.
fn matrix_sign(mut z: DMatrix<f64>) -> LinearResult<(DMatrix<f64>, usize)> {
    let order = z.nrows() as f64;
    let mut scaling = true;
    for iteration in 1..=MAX_SIGN_ITERATIONS {
        let lu = z.clone().lu();
        let log_det: f64 = lu
            .lu_internal()
            .diagonal()
            .iter()
            .map(|u| u.abs().ln())
            .sum();
        let inverse = lu
            .try_inverse()
            .filter(|_| log_det.is_finite())
            .ok_or_else(|| LinearError::Unsolvable {
                what: "Hamiltonian",
                reason: "a sign-function iterate is singular: an eigenvalue on the imaginary \
                         axis"
                    .into(),
            })?;
        let c = if scaling {
            (-log_det / order).exp()
        } else {
            1.0
        };
        let next = (&z * c + inverse / c) * 0.5;
        let change = (&next - &z).norm() / next.norm();
        z = next;
        if change <= SIGN_TOLERANCE {
            return Ok((z, iteration));
        }
        scaling &= change > SCALING_CUTOFF;
    }
    Err(LinearError::Unsolvable {
        what: "Hamiltonian",
        reason: format!(
            "the sign iteration did not converge in {MAX_SIGN_ITERATIONS} steps: an eigenvalue \
             on or near the imaginary axis"
        ),
    })
}

/// Newton-Kleinman refinement of a symmetric `x`: X <- X + D with
/// (A - G X)^T D + D (A - G X) + Res(X) = 0, while the relative residual decreases. Returns the
/// best X and the number of steps accepted.
fn refine(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
    mut x: DMatrix<f64>,
) -> LinearResult<(DMatrix<f64>, usize)> {
    let (mut res, mut residual) = care_residual(a, g, q, &x);
    for step in 0..MAX_REFINEMENTS {
        if residual <= RESIDUAL_FLOOR {
            return Ok((x, step));
        }
        let closed_loop = a - g * &x;
        let correction = solve_lyapunov_unchecked(&closed_loop.transpose(), &res)?;
        let candidate = symmetric_part(&(&x + correction));
        let (candidate_res, candidate_residual) = care_residual(a, g, q, &candidate);
        // A NaN residual (diverged step) counts as no improvement.
        if candidate_residual.partial_cmp(&residual) != Some(Ordering::Less) {
            return Ok((x, step));
        }
        (x, res, residual) = (candidate, candidate_res, candidate_residual);
    }
    Ok((x, MAX_REFINEMENTS))
}

/// The residual A^T X + X A - X G X + Q (symmetrized) of a symmetric `x`, and its relative size
/// (the module's definition; 0 when every term vanishes).
fn care_residual(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
    x: &DMatrix<f64>,
) -> (DMatrix<f64>, f64) {
    let xa = x * a;
    let xgx = x * g * x;
    let res = symmetric_part(&(xa.transpose() + &xa - &xgx + q));
    let terms = 2.0 * xa.norm() + xgx.norm() + q.norm();
    let relative = if terms > 0.0 { res.norm() / terms } else { 0.0 };
    (res, relative)
}
