//! Allocation-free building blocks for real-time loops over generated models, usable from
//! `no_std` code: a dense Cholesky
//! factorization, an LU inverse for the estimators' non-symmetric systems, and the discrete
//! state-estimator step of van der Laan et al. (ACC 2007, section IV-B) with the nonlinear output equation.
//! Matrices are row-major slices; SI units throughout.
//!
//! The estimator's data come from its design in `occupant-runtime`
//! (`EstimatorDesign::realtime`); the crate documentation of `occupant-analysis` has the whole
//! job as a tested example: the design, then [`LtiEstimator::step`] at every sample of a
//! crash, with no allocation in the loop. (It lives there because this crate cannot depend on
//! the crates that depend on it.) Every error here implements [`core::error::Error`], and the
//! runtime's and the analyses' errors convert from [`EstimatorError`], so `?` carries it into
//! either.

#![no_std]

pub mod cholesky;
mod estimator;
pub mod lu;

pub use estimator::{EstimatorError, LtiEstimator};
