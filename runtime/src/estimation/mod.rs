//! State estimation on the nonlinear model: the paper's LTI estimator and an extended Kalman
//! filter, run over a recorded closed-loop crash and scored on the chest acceleration.

mod ekf;
mod rng;
mod run;

pub use ekf::ExtendedKalmanFilter;
pub use rng::SplitMix64;
pub use run::{
    initial_estimate, run_ekf, run_lti_estimator, Estimate, EstimationSettings, EstimatorKind,
};
