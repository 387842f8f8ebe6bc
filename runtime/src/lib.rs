//! Simulation, linearization and estimation over generated multibody models; the analyses built
//! on them are in `occupant-analysis`.
//!
//! A [`System`] (a [`Model`](occupant_generated::Model) with its parameter values) is immutable;
//! the scratch buffers the algorithms need live apart from it in a [`Workspace`], so the hot paths
//! ([`forward_dynamics`], one integrator step) do not allocate. Algorithms are free functions over
//! the two. Every failure is an [`Error`] value that names the time and the state, with the
//! coordinate names from [`ModelInfo`](occupant_generated::ModelInfo). SI units throughout.
//!
//! # Evaluate and simulate a generated model
//!
//! The models of `occupant-generated` (one module per spec, and [`occupant_generated::model`]
//! by name) evaluate their equations directly; a [`System`] adds the parameter values
//! (defaults from the spec, [`System::with_param`] to change one) for the algorithms. The
//! design model's mass matrix at the spec's seated posture, and its accelerations there:
//!
//! ```
//! use nalgebra::{DMatrix, DVector};
//! use occupant_runtime::{forward_dynamics, System, Workspace};
//!
//! let design = System::new(&occupant_generated::design::Design);
//! let (info, n) = (design.info(), design.info().nq());
//! let (q, qd) = design.initial_state();
//! let u = vec![0.0; info.nu()]; // belt force and crash pulse off
//! let (mut m, mut f) = (vec![0.0; n * n], vec![0.0; n]);
//! design.model().dynamics(design.params(), &q, &qd, &u, &mut m, &mut f); // M(q), k + Q_nc
//! let m = DMatrix::from_row_slice(n, n, &m);
//! assert!((&m - m.transpose()).amax() <= 1e-12 * m.amax(), "M is symmetric");
//! assert!(m.clone().cholesky().is_some(), "M is positive definite");
//!
//! // qdd = M^-1 (k + Q_nc) without allocating, from buffers kept in the workspace.
//! let mut ws = Workspace::new(info);
//! let mut qdd = vec![0.0; n];
//! forward_dynamics(&design, &mut ws, 0.0, &q, &qd, &u, &mut qdd)?;
//! let residual = &m * DVector::from_vec(qdd) - DVector::from_vec(f.clone());
//! assert!(residual.amax() <= 1e-9 * DVector::from_vec(f).amax());
//! # Ok::<(), occupant_runtime::Error>(())
//! ```
//!
//! A simulation records states, outputs and the energies [T, V] at every output time. The
//! double pendulum, released from the spec's state with no inputs, keeps its energy:
//!
//! ```
//! use occupant_runtime::{
//!     simulate, ConstantInputs, DormandPrince, Method, SimulationSettings, System,
//! };
//!
//! let pendulum = System::new(&occupant_generated::double_pendulum::DoublePendulum);
//! let (q0, qd0) = pendulum.initial_state();
//! let no_inputs = ConstantInputs::new(pendulum.info(), vec![])?;
//! let settings = SimulationSettings {
//!     duration: 2.0,        // s
//!     output_interval: 0.01, // s
//!     method: Method::DormandPrince(DormandPrince {
//!         rtol: 1e-10,
//!         ..DormandPrince::default()
//!     }),
//! };
//! let run = simulate(&pendulum, &no_inputs, &q0, &qd0, &settings)?;
//! assert_eq!(run.len(), 201);
//! let total = |[t, v]: [f64; 2]| t + v; // J
//! let e0 = total(run.energy()[0]);
//! // (m1 + m2) g l1 (parameters m1, m2, l1, l2 in kg and m), the swing's energy scale.
//! let p = pendulum.params();
//! let scale = (p[0] + p[1]) * 9.81 * p[2];
//! assert!(run.energy().iter().all(|&e| (total(e) - e0).abs() < 1e-9 * scale));
//! # Ok::<(), occupant_runtime::Error>(())
//! ```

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
    StateJacobian, SINGULAR_CLEARANCE,
};
pub use error::{ensure_len, readable, Error, NamedValues, Result, SignalProblem, SingularJoint};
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
