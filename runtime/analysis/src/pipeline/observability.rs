//! Observability of the selected model's (A, C2): the PBH test on its modes with Re >= 0, and
//! the finite-horizon observability Gramian over the controlled crash, each state scaled by its
//! largest deviation from x* in the crash.

use nalgebra::DVector;
use occupant_runtime::linear::{
    observability_energy, pbh_detectability, Detectability, LinearModel, LinearResult,
    ObservabilityEnergy,
};

use crate::crash::CrashResult;

use super::settings::ObservabilitySettings;

/// The observability of (A, C2).
#[derive(Debug, Clone, PartialEq)]
pub struct Observability {
    /// The PBH test on the modes with Re >= 0.
    pub detectability: Detectability,
    /// Each state's largest deviation from x* during the crash (the state's unit): the
    /// Gramian's scaling.
    pub scaling: DVector<f64>,
    /// The Gramian's horizon (s): the crash's duration.
    pub horizon: f64,
    /// The square roots of the scaled Gramian's eigenvalues, its diagonal, how many dominate
    /// and the plain observability matrix's condition number.
    pub energy: ObservabilityEnergy,
}

/// The observability of `model`'s (A, C2) over the crash `run`.
pub fn observability(
    model: &LinearModel,
    run: &CrashResult,
    settings: &ObservabilitySettings,
) -> LinearResult<Observability> {
    let detectability = pbh_detectability(&model.a, &model.c2, settings.pbh_tolerance)?;
    let mut scaling = DVector::from_element(model.nx(), 0.0);
    for k in 0..run.len() {
        let x = run.q(k).iter().chain(run.qd(k));
        for (i, v) in x.enumerate() {
            scaling[i] = f64::max(scaling[i], (v - model.x_star[i]).abs());
        }
    }
    let horizon = run.times()[run.len() - 1] - run.times()[0];
    let energy = observability_energy(
        &model.a,
        &model.c2,
        &scaling,
        horizon,
        settings.doublings,
        settings.dominant_threshold,
    )?;
    Ok(Observability {
        detectability,
        scaling,
        horizon,
        energy,
    })
}
