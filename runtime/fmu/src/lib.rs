//! The generated models as FMI 3.0 FMUs for Model Exchange and Co-Simulation.
//!
//! The shared library of this crate (the `cdylib`) exports the FMI 3.0 C API ([`api`]) for every
//! generated model at once; the model description's instantiation token picks the model (and checks
//! that the library's equations come from the same spec). An instance holds the model's parameters
//! (tunable), inputs, time and continuous state x = [q; qd]; its derivatives are [qd; qdd] with qdd
//! = M(q)^-1 (k + Q_nc) from the runtime's forward dynamics, and its directional and adjoint
//! derivatives come from the generated analytic Jacobians through the runtime's state Jacobian. A
//! Co-Simulation instance integrates itself over each communication step with the runtime's
//! Rosenbrock method, the inputs held. A model that settles on the seat as the crash does (its spec
//! declares the roles the settling reads) has the Boolean parameter `start_settled`: initialization
//! then replaces the states by the crash's settling from them, and `u_settled` is the belt force
//! that holds it. The `rlib` writes the FMU: [`model_description`] and [`write_fmu`], which zips it
//! with the library. SI units throughout.

pub mod api;
mod archive;
mod description;
mod error;
mod instance;
pub mod layout;
mod package;
mod units;

pub use description::{instantiation_token, model_description};
pub use error::{Error, Result};
pub use package::{locate_library, platform_tuple, write_fmu, LIBRARY_FILE, READ_LIBRARY};
