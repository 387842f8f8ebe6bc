//! Failures of the linear-systems algorithms: dimensions, non-finite data, iterations that do
//! not converge and designs that are not stabilizing.

use std::fmt;

/// Everything that can go wrong in [`linear`](super).
#[derive(Debug, Clone, PartialEq)]
pub enum LinearError {
    /// A matrix or vector had the wrong shape: `what` should be `expected`, is `actual`.
    Dimension {
        what: &'static str,
        expected: (usize, usize),
        actual: (usize, usize),
    },
    /// An input matrix held a NaN or an infinity.
    NonFinite { what: &'static str },
    /// A matrix that must be invertible (or definite) was not, numerically.
    Singular { what: &'static str },
    /// An iteration stopped after `iterations` steps with `residual` above its tolerance.
    NoConvergence {
        what: &'static str,
        iterations: usize,
        residual: f64,
    },
    /// A design that must stabilize does not: `what` has an eigenvalue with real part
    /// `max_real_part` (1/s) >= 0.
    NotStabilizing {
        what: &'static str,
        max_real_part: f64,
    },
    /// The problem has no solution of the kind asked for (e.g. a Hamiltonian eigenvalue on the
    /// imaginary axis): `reason` says why.
    Unsolvable { what: &'static str, reason: String },
}

/// `Result` with [`LinearError`].
pub type LinearResult<T> = std::result::Result<T, LinearError>;

impl fmt::Display for LinearError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Dimension {
                what,
                expected,
                actual,
            } => write!(
                f,
                "{what} must be {} x {}, is {} x {}",
                expected.0, expected.1, actual.0, actual.1
            ),
            Self::NonFinite { what } => write!(f, "{what} holds a NaN or an infinity"),
            Self::Singular { what } => write!(f, "{what} is numerically singular"),
            Self::NoConvergence {
                what,
                iterations,
                residual,
            } => write!(
                f,
                "{what} did not converge in {iterations} iterations (residual {residual:e})"
            ),
            Self::NotStabilizing {
                what,
                max_real_part,
            } => write!(
                f,
                "{what} is not stable: an eigenvalue has real part {max_real_part:e} 1/s"
            ),
            Self::Unsolvable { what, reason } => write!(f, "{what} has no solution: {reason}"),
        }
    }
}

impl std::error::Error for LinearError {}

/// Fails unless `m` is `rows` x `cols`.
pub(crate) fn ensure_shape(
    what: &'static str,
    m: &nalgebra::DMatrix<f64>,
    rows: usize,
    cols: usize,
) -> LinearResult<()> {
    if m.shape() == (rows, cols) {
        Ok(())
    } else {
        Err(LinearError::Dimension {
            what,
            expected: (rows, cols),
            actual: m.shape(),
        })
    }
}

/// Fails if `m` holds a NaN or an infinity.
pub(crate) fn ensure_finite(what: &'static str, m: &nalgebra::DMatrix<f64>) -> LinearResult<()> {
    if m.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(LinearError::NonFinite { what })
    }
}

/// Fails unless `v` has `n` entries.
pub(crate) fn ensure_len(
    what: &'static str,
    v: &nalgebra::DVector<f64>,
    n: usize,
) -> LinearResult<()> {
    if v.len() == n {
        Ok(())
    } else {
        Err(LinearError::Dimension {
            what,
            expected: (n, 1),
            actual: (v.len(), 1),
        })
    }
}
