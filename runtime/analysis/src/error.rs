//! The crate's one error type: a failure of the runtime or of one of the analyses, each with the
//! message of the error it wraps, unchanged.

use std::fmt;

use crate::crash::{ClosedLoopError, CrashError};
use crate::identification::IdentificationError;
use crate::iso_mme::IsoMmeError;
use crate::rating::RatingError;
use crate::roles::MissingRole;

/// `Result` with this crate's [`AnalysisError`].
pub type Result<T, E = AnalysisError> = std::result::Result<T, E>;

/// Everything that can go wrong in this crate: the analyses' own errors and the runtime's.
#[derive(Debug)]
pub enum AnalysisError {
    /// Dynamics, integration, linear algebra or a file of the runtime, with the time and the
    /// state where they apply.
    Runtime(occupant_runtime::Error),
    /// A pulse, a filter, an injury criterion or a crash setting.
    Crash(CrashError),
    /// The closed loop or a whole crash run.
    ClosedLoop(ClosedLoopError),
    /// Reference responses, sensitivity analysis, the fit or robustness.
    Identification(IdentificationError),
    /// The ISO/TS 18571 rating of a signal.
    Rating(RatingError),
    /// An ISO-MME test that cannot be read, or channels that cannot be written as one.
    IsoMme(IsoMmeError),
    /// The model's spec declares no role the analysis needs (the estimator design's channels;
    /// a crash's or a fit's missing role comes inside their own errors).
    MissingRole(MissingRole),
}

impl fmt::Display for AnalysisError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Runtime(error) => write!(f, "{error}"),
            Self::Crash(error) => write!(f, "{error}"),
            Self::ClosedLoop(error) => write!(f, "{error}"),
            Self::Identification(error) => write!(f, "{error}"),
            Self::Rating(error) => write!(f, "{error}"),
            Self::IsoMme(error) => write!(f, "{error}"),
            Self::MissingRole(error) => write!(f, "{error}"),
        }
    }
}

impl std::error::Error for AnalysisError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Runtime(error) => Some(error),
            Self::Crash(error) => Some(error),
            Self::ClosedLoop(error) => Some(error),
            Self::Identification(error) => Some(error),
            Self::Rating(error) => Some(error),
            Self::IsoMme(error) => Some(error),
            Self::MissingRole(error) => Some(error),
        }
    }
}

impl From<occupant_runtime::Error> for AnalysisError {
    fn from(error: occupant_runtime::Error) -> Self {
        Self::Runtime(error)
    }
}

impl From<occupant_runtime::linear::LinearError> for AnalysisError {
    fn from(error: occupant_runtime::linear::LinearError) -> Self {
        Self::Runtime(error.into())
    }
}

/// A step of the real-time estimator (`occupant_realtime`), as the runtime's error without a
/// time.
impl From<occupant_realtime::EstimatorError> for AnalysisError {
    fn from(error: occupant_realtime::EstimatorError) -> Self {
        Self::Runtime(error.into())
    }
}

impl From<CrashError> for AnalysisError {
    fn from(error: CrashError) -> Self {
        Self::Crash(error)
    }
}

impl From<ClosedLoopError> for AnalysisError {
    fn from(error: ClosedLoopError) -> Self {
        Self::ClosedLoop(error)
    }
}

impl From<IdentificationError> for AnalysisError {
    fn from(error: IdentificationError) -> Self {
        Self::Identification(error)
    }
}

impl From<RatingError> for AnalysisError {
    fn from(error: RatingError) -> Self {
        Self::Rating(error)
    }
}

impl From<IsoMmeError> for AnalysisError {
    fn from(error: IsoMmeError) -> Self {
        Self::IsoMme(error)
    }
}

impl From<MissingRole> for AnalysisError {
    fn from(error: MissingRole) -> Self {
        Self::MissingRole(error)
    }
}
