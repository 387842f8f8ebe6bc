//! Simulation, linearization and estimation over generated multibody models; the analyses built
//! on them are in `occupant-analysis`.
//!
//! A [`System`] (a [`Model`](occupant_generated::Model) with its parameter values) is immutable;
//! the scratch buffers the algorithms need live apart from it in a [`Workspace`], so the hot paths
//! ([`forward_dynamics`], one integrator step) do not allocate. Algorithms are free functions over
//! the two. Every failure is an [`Error`] value that names the time and the state, with the
//! coordinate names from [`ModelInfo`](occupant_generated::ModelInfo). SI units throughout.

pub mod csv_io;
mod dynamics;
mod error;
pub mod estimation;
pub mod input_file;
mod inputs;
mod integrate;
pub mod linear;
mod multibody_ode;
pub mod naming;
mod ode;
pub mod output;
mod signal;
mod simulate;
mod system;
mod trajectory;

pub use dynamics::{
    forward_dynamics, state_jacobian, state_jacobian_after_dynamics, state_jacobian_into,
    StateJacobian,
};
pub use error::{ensure_len, readable, Error, NamedValues, Result, SignalProblem};
pub use inputs::{ConstantInputs, InputSource, TabulatedInputs};
pub use integrate::{
    integrate, AbsoluteTolerance, DormandPrince, Method, Rk4, Rosenbrock, Stats, StepControl,
    Structure,
};
pub use multibody_ode::MultibodyOde;
pub use ode::OdeSystem;
pub use signal::{Signal, SignalColumn};
pub use simulate::{simulate, SimulationSettings};
pub use system::{System, Workspace};
pub use trajectory::Trajectory;
