//! The matrix W of the W-methods: the system's own Jacobian when it has one, else forward
//! differences.

use super::{evaluate, Stats};
use crate::error::Result;
use crate::ode::OdeSystem;

/// Writes an approximation of dF/dx at (`t`, `x`) into `jacobian` (row-major n x n): the
/// system's [`OdeSystem::jacobian`] when it provides one (counted in
/// `stats.jacobian_evaluations`), else forward differences from `f` = F(t, x), one evaluation
/// of F per column with the increment sqrt(ε max(1e-5, |x_j|)) of Hairer's RADAU5. `x_probe`
/// and `f_probe` are scratch of length n.
#[allow(clippy::too_many_arguments)]
pub(super) fn approximate<S: OdeSystem + ?Sized>(
    ode: &mut S,
    t: f64,
    x: &[f64],
    f: &[f64],
    jacobian: &mut [f64],
    (x_probe, f_probe): (&mut [f64], &mut [f64]),
    stats: &mut Stats,
) -> Result<()> {
    stats.jacobian_evaluations += 1;
    if ode.jacobian(t, x, jacobian)? {
        return Ok(());
    }
    let n = x.len();
    x_probe.copy_from_slice(x);
    for j in 0..n {
        let increment = (f64::EPSILON * x[j].abs().max(1e-5)).sqrt();
        x_probe[j] = x[j] + increment;
        // The increment actually represented.
        let delta = x_probe[j] - x[j];
        evaluate(ode, t, x_probe, f_probe, stats)?;
        for i in 0..n {
            jacobian[i * n + j] = (f_probe[i] - f[i]) / delta;
        }
        x_probe[j] = x[j];
    }
    Ok(())
}
