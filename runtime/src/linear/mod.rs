//! Linear-systems tools for the paper's sections IV-V: the LTI model (3) from the analytic
//! Jacobians, its time and frequency responses, observability, the Kalman filter Riccati
//! equation and the state estimators. Dense nalgebra matrices; SI units throughout.

mod discretize;
mod error;
mod estimator;
mod feedback;
mod frequency;
mod lyapunov;
mod margins;
mod model;
mod observability;
mod riccati;
mod spectrum;
mod time_response;

pub use discretize::{zero_order_hold, Discretized};
pub use error::{LinearError, LinearResult};
pub use estimator::{design_estimator, EstimatorDesign, NoiseWeights};
pub use feedback::{integral_closed_loop, integral_loop, integral_loop_gain};
pub use frequency::*;
pub use lyapunov::*;
pub use margins::*;
pub use model::{linearize, LeftOut, LinearChannels, LinearModel};
pub use observability::{
    observability_energy, pbh_detectability, Detectability, ModeTest, ObservabilityEnergy,
};
pub use riccati::*;
pub use spectrum::{eigenvalues, spectral_abscissa};
pub use time_response::{simulate_linear, Drift};
