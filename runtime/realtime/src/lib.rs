//! Allocation-free building blocks for real-time loops over generated models, usable from
//! `no_std` code: a dense Cholesky factorization for M(q), an LU inverse for the estimators'
//! non-symmetric systems, and the discrete state-estimator step
//! of van der Laan et al. (ACC 2007, section IV-B) with the nonlinear output equation.
//! Matrices are row-major slices; SI units throughout.

#![no_std]

pub mod cholesky;
mod estimator;
pub mod lu;

pub use estimator::{EstimatorError, LtiEstimator};
