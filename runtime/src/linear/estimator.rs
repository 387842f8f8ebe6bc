//! The paper's LTI state estimator G_estim (section IV-B): a Kalman gain for (A, C2) from the
//! filter Riccati equation, discretized exactly for a fixed-rate loop, and stepped by the
//! allocation-free [`LtiEstimator`] of `occupant-realtime`.

use nalgebra::{DMatrix, DVector};
use occupant_realtime::LtiEstimator;

use crate::system::System;

use super::discretize::{zero_order_hold, Discretized};
use super::error::{LinearError, LinearResult};
use super::model::{concat_columns, LinearModel};
use super::riccati::{kalman_gain, KalmanFilterDesign};
use super::time_response::Drift;

/// Noise intensities that weigh the Kalman design: white process noise on every position state
/// and every velocity state, white measurement noise on each measured output.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NoiseWeights {
    /// Process noise intensity on each position state ((m or rad)^2/s).
    pub position: f64,
    /// Process noise intensity on each velocity state ((m/s or rad/s)^2/s).
    pub velocity: f64,
    /// Standard deviation (m, in the measured output's unit) of the noise on one sample; its
    /// intensity is sigma^2 h for the sampling step h.
    pub measurement: f64,
}

impl Default for NoiseWeights {
    /// `position` 1 (m or rad)^2/s, `velocity` 1e-3 (m/s or rad/s)^2/s, `measurement` 1e-4 m
    /// (0.1 mm per sample: at the pipeline's 10 kHz, V = sigma^2 h = 1e-12 m^2 s). Tuned on
    /// the README's estimation example: position noise dominating the velocity noise makes the
    /// filter follow the displacement measurement closely; the estimates of the unmeasured
    /// outputs are insensitive to the values over several decades in that regime.
    fn default() -> Self {
        Self {
            position: 1.0,
            velocity: 1e-3,
            measurement: 1e-4,
        }
    }
}

impl NoiseWeights {
    /// Fails unless every weight is positive and finite.
    pub fn validate(&self) -> LinearResult<()> {
        for (what, value) in [
            ("position noise intensity", self.position),
            ("velocity noise intensity", self.velocity),
            ("measurement noise", self.measurement),
        ] {
            if !(value > 0.0 && value.is_finite()) {
                return Err(LinearError::Unsolvable {
                    what: "Kalman design",
                    reason: format!("the {what} must be positive and finite, is {value}"),
                });
            }
        }
        Ok(())
    }

    /// The process noise intensity of each of the `nx` states [q; qd]: `position` on the
    /// first half, `velocity` on the second.
    pub fn process_intensity(&self, nx: usize) -> DVector<f64> {
        DVector::from_fn(nx, |i, _| {
            if i < nx / 2 {
                self.position
            } else {
                self.velocity
            }
        })
    }

    /// The intensity sigma^2 h I (ny x ny) of white measurement noise of standard deviation
    /// sigma per sample taken every `step` s.
    pub fn measurement_intensity(&self, ny: usize, step: f64) -> DMatrix<f64> {
        DMatrix::identity(ny, ny) * (self.measurement.powi(2) * step)
    }
}

/// A designed estimator: the LTI model, its Kalman gain and the sampled estimator dynamics.
#[derive(Debug, Clone)]
pub struct EstimatorDesign {
    pub model: LinearModel,
    pub weights: NoiseWeights,
    pub drift: Drift,
    pub filter: KalmanFilterDesign,
    /// Δx̂_{k+1} = Φ Δx̂_k + Γ [Δw; Δu; y - y*; 1] with Φ = e^((A - K C2) h).
    pub sampled: Discretized,
    /// Φ and Γ column-major, for [`LtiEstimator`].
    phi: Vec<f64>,
    gamma: Vec<f64>,
    x_star: Vec<f64>,
    inputs: Vec<usize>,
    y_star: Vec<f64>,
}

/// Designs the paper's G_estim,
/// Δx̂' = (A - K C2) Δx̂ + (B1 - K D21) Δw + (B2 - K D22) Δu + K (y - y*)
/// (+ the drift when `drift` is [`Drift::Kept`]), with the Kalman gain K for `weights`, and samples it exactly at `step` s with its inputs held over each step. Holding y
/// costs an error of order h on a sampled plant, but the sampled estimator is stable for any
/// gain, which the high-gain designs that estimate the unmeasured outputs best need.
pub fn design_estimator(
    model: &LinearModel,
    weights: NoiseWeights,
    drift: Drift,
    step: f64,
) -> LinearResult<EstimatorDesign> {
    weights.validate()?;
    let nx = model.nx();
    let w = DMatrix::from_diagonal(&weights.process_intensity(nx));
    let v = weights.measurement_intensity(model.c2.nrows(), step);
    let filter = kalman_gain(&model.a, &model.c2, &w, &v)?;
    let k = &filter.gain;
    let drift_column = match drift {
        Drift::Dropped => DMatrix::zeros(nx, 1),
        Drift::Kept => DMatrix::from_column_slice(nx, 1, model.drift.as_slice()),
    };
    let b = concat_columns(
        &concat_columns(&(&model.b1 - k * &model.d21), &(&model.b2 - k * &model.d22)),
        &concat_columns(k, &drift_column),
    );
    let sampled = zero_order_hold(&(&model.a - k * &model.c2), &b, step)?;
    Ok(EstimatorDesign {
        phi: sampled.phi.as_slice().to_vec(),
        gamma: sampled.gamma.as_slice().to_vec(),
        x_star: model.x_star.as_slice().to_vec(),
        inputs: model
            .channels
            .w
            .iter()
            .chain(&model.channels.u)
            .copied()
            .collect(),
        y_star: model.y_star.as_slice().to_vec(),
        model: model.clone(),
        weights,
        drift,
        filter,
        sampled,
    })
}

impl EstimatorDesign {
    /// The real-time step over this design for `system` (the model the design came from).
    pub fn realtime<'a>(&'a self, system: &'a System) -> LtiEstimator<'a> {
        LtiEstimator {
            model: system.model(),
            params: system.params(),
            phi: &self.phi,
            gamma: &self.gamma,
            x_star: &self.x_star,
            inputs_star: &self.model.inputs_star,
            inputs: &self.inputs,
            measured: &self.model.channels.y,
            y_star: &self.y_star,
        }
    }
}
