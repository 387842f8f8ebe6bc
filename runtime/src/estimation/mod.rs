//! State estimation on the nonlinear model: an extended Kalman filter (the paper's LTI
//! estimator is designed in [`linear`](crate::linear)), and the seeded random numbers that
//! perturb estimators' initial estimates and measurements. Running the estimators over a
//! recorded run is in `occupant-analysis`.

mod ekf;
mod rng;

pub use ekf::ExtendedKalmanFilter;
pub use rng::SplitMix64;
