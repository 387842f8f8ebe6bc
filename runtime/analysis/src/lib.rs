//! Analyses built on `occupant-runtime`: frontal-crash scenarios and the closed loop of van der
//! Laan et al. (ACC 2007) with its pulses, filters and injury criteria ([`crash`]), the choice
//! of the linearization's operating point over a crash ([`scan`]), the estimators run over a
//! recorded crash ([`estimation`]) and in the loop ([`estimate_in_loop`]), and the
//! multi-fidelity modelling: reference responses,
//! replays, sensitivity analysis, identification and robustness ([`identification`]), the
//! ISO/TS 18571 objective rating of one signal against another ([`rating`]), and ISO-MME
//! crash-test data in and out ([`iso_mme`]).
//!
//! The runtime provides the models' simulation, linearization and estimators; this crate adds
//! the models' roles in the paper (the belt force, the pulse, the chest), and what the analyses
//! at rest leave out ([`at_rest`]: the contacts' friction). Each module keeps its
//! own error type; [`AnalysisError`] wraps them and the runtime's
//! [`Error`](occupant_runtime::Error) for callers that handle them together. SI units
//! throughout.

pub mod at_rest;
pub mod crash;
mod error;
pub mod estimate_in_loop;
pub mod estimation;
pub mod identification;
pub mod iso_mme;
pub mod pipeline;
pub mod rating;
pub mod roles;
pub mod scan;

pub use error::{AnalysisError, Result};
