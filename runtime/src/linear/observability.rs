//! How well the measured output y = C x sees the states: the PBH detectability test on the modes
//! that do not decay, and the output energy of scaled states from a finite-horizon
//! observability Gramian (the plain observability matrix of a stiff 22-state model is useless
//! numerically; its condition number is reported only to show that).

use nalgebra::{Complex, DMatrix, DVector};

use super::discretize::zero_order_hold;
use super::error::{ensure_finite, ensure_len, ensure_shape, LinearError, LinearResult};
use super::spectrum::eigenvalues;

/// One mode that the PBH test examined.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModeTest {
    /// The eigenvalue λ of A (1/s).
    pub eigenvalue: Complex<f64>,
    /// The smallest singular value of [λI - A; C] relative to ||[A; C]||: 0 for an unobservable
    /// mode.
    pub margin: f64,
}

/// The PBH test of (A, C) on the modes with non-negative real part.
#[derive(Debug, Clone, PartialEq)]
pub struct Detectability {
    /// Every mode with Re λ >= -`tolerance` max|λ|, in order of increasing real part.
    pub modes: Vec<ModeTest>,
    /// Whether every such mode has a margin above the rank tolerance.
    pub detectable: bool,
}

/// Detectability of (A, C) by the Popov-Belevitch-Hautus test: every eigenvalue λ with
/// Re λ >= -`tolerance` max|λ| must give [λI - A; C] full column rank (relative margin above
/// `tolerance`).
pub fn pbh_detectability(
    a: &DMatrix<f64>,
    c: &DMatrix<f64>,
    tolerance: f64,
) -> LinearResult<Detectability> {
    let n = a.nrows();
    ensure_shape("A", a, n, n)?;
    ensure_shape("C", c, c.nrows(), n)?;
    ensure_finite("A", a)?;
    ensure_finite("C", c)?;
    let eigenvalues = eigenvalues("A", a)?;
    let spectral_radius = eigenvalues.iter().map(|l| l.norm()).fold(0.0, f64::max);
    let scale = a.norm().max(c.norm());
    let mut modes: Vec<ModeTest> = eigenvalues
        .iter()
        .filter(|l| l.re >= -tolerance * spectral_radius)
        .map(|&eigenvalue| {
            let stacked = DMatrix::from_fn(n + c.nrows(), n, |i, j| {
                if i < n {
                    let diagonal = if i == j {
                        eigenvalue
                    } else {
                        Complex::new(0.0, 0.0)
                    };
                    diagonal - Complex::new(a[(i, j)], 0.0)
                } else {
                    Complex::new(c[(i - n, j)], 0.0)
                }
            });
            let smallest = stacked.singular_values().min();
            ModeTest {
                eigenvalue,
                margin: smallest / scale,
            }
        })
        .collect();
    modes.sort_by(|x, y| x.eigenvalue.re.total_cmp(&y.eigenvalue.re));
    let detectable = modes.iter().all(|m| m.margin > tolerance);
    Ok(Detectability { modes, detectable })
}

/// The output energy of the scaled states over a finite horizon.
#[derive(Debug, Clone, PartialEq)]
pub struct ObservabilityEnergy {
    /// W = ∫_0^T e^(A^T t) C^T C e^(A t) dt for the scaled state x = S x_s, i.e. S W S.
    pub gramian: DMatrix<f64>,
    /// sqrt of the eigenvalues of the scaled Gramian, decreasing: the RMS output (over the
    /// horizon, times sqrt(T)) that a unit scaled initial state along each principal direction
    /// produces.
    pub singular_values: Vec<f64>,
    /// sqrt of the Gramian's diagonal per state: the same for a unit scaled deviation of that
    /// state alone.
    pub state_energy: Vec<f64>,
    /// How many singular values reach `threshold` times the largest.
    pub dominant: usize,
    /// The condition number of the plain observability matrix [C; C A; ...; C A^(n-1)].
    pub observability_matrix_condition: f64,
}

/// The finite-horizon observability Gramian of (A, C) for states scaled by `scaling` (typical
/// deviations, in the states' units), over `horizon` s, as the exact sum over 2^`doublings`
/// steps of the sampled system (the doubling W_2N = W_N + Phi_N^T W_N Phi_N), which needs no
/// stable A. States whose singular values reach `threshold` times the largest dominate.
pub fn observability_energy(
    a: &DMatrix<f64>,
    c: &DMatrix<f64>,
    scaling: &DVector<f64>,
    horizon: f64,
    doublings: u32,
    threshold: f64,
) -> LinearResult<ObservabilityEnergy> {
    let n = a.nrows();
    ensure_shape("C", c, c.nrows(), n)?;
    ensure_len("state scaling", scaling, n)?;
    let step = horizon / f64::from(1u32 << doublings);
    let phi = zero_order_hold(a, &DMatrix::zeros(n, 0), step)?.phi;
    let s = DMatrix::from_diagonal(scaling);
    let (mut gramian, mut power) = (c.transpose() * c * step, phi);
    for _ in 0..doublings {
        gramian += power.transpose() * &gramian * &power;
        power = &power * &power;
    }
    let gramian = &s * gramian * &s;
    ensure_finite("observability Gramian", &gramian)?;
    let mut singular_values: Vec<f64> = gramian
        .clone()
        .symmetric_eigen()
        .eigenvalues
        .iter()
        .map(|e| e.max(0.0).sqrt())
        .collect();
    singular_values.sort_by(|x, y| y.total_cmp(x));
    let largest = singular_values[0];
    if largest <= 0.0 {
        return Err(LinearError::Singular {
            what: "observability Gramian",
        });
    }
    let dominant = singular_values
        .iter()
        .filter(|&&v| v >= threshold * largest)
        .count();
    let state_energy = gramian
        .diagonal()
        .iter()
        .map(|d| d.max(0.0).sqrt())
        .collect();
    Ok(ObservabilityEnergy {
        observability_matrix_condition: observability_matrix_condition(a, c),
        gramian,
        singular_values,
        state_energy,
        dominant,
    })
}

/// cond([C; C A; ...; C A^(n-1)]) by its singular values (infinite when rank deficient).
fn observability_matrix_condition(a: &DMatrix<f64>, c: &DMatrix<f64>) -> f64 {
    let (n, p) = (a.nrows(), c.nrows());
    let mut matrix = DMatrix::zeros(n * p, n);
    let mut block = c.clone();
    for k in 0..n {
        matrix.rows_mut(k * p, p).copy_from(&block);
        block = &block * a;
    }
    let values = matrix.singular_values();
    values.max() / values.min()
}
