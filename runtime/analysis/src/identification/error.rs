//! The identification module's error type: every failure names the file and line, the sample,
//! the parameter or the run that went wrong.

use crate::roles::MissingRole;
use std::fmt;
use std::path::PathBuf;

use crate::crash::ClosedLoopError;

use super::levenberg_marquardt::LmError;
use super::responses::ResponsesProblem;
use super::responses_csv::ResponsesFileProblem;

/// `Result` with the identification module's [`IdentificationError`].
pub type Result<T, E = IdentificationError> = std::result::Result<T, E>;

/// What can go wrong in reference data, sensitivity analysis and identification.
#[derive(Debug)]
pub enum IdentificationError {
    /// A reference-responses CSV file is malformed at `line` (counted from 1).
    ResponsesFile {
        path: PathBuf,
        line: usize,
        problem: ResponsesFileProblem,
    },
    /// Responses held in memory are malformed (see [`Responses::check`]); `what` is their
    /// `source`.
    ///
    /// [`Responses::check`]: super::Responses::check
    Responses {
        what: String,
        problem: ResponsesProblem,
    },
    /// Reading or writing a file failed.
    Io {
        action: &'static str,
        path: PathBuf,
        source: std::io::Error,
    },
    /// An open-loop run failed: dynamics or integration, with the time and the state.
    Simulation(occupant_runtime::Error),
    /// Settling a model, or a reference crash, failed.
    ClosedLoop(ClosedLoopError),
    /// A setting or a parameter choice is out of range.
    InvalidSetting { name: String, requirement: String },
    /// The least-squares fit failed.
    Fit(LmError<Box<IdentificationError>>),
    /// The model's spec declares no role the analysis needs.
    MissingRole(MissingRole),
}

impl From<MissingRole> for IdentificationError {
    fn from(e: MissingRole) -> Self {
        Self::MissingRole(e)
    }
}

impl From<ClosedLoopError> for IdentificationError {
    fn from(e: ClosedLoopError) -> Self {
        Self::ClosedLoop(e)
    }
}

impl fmt::Display for IdentificationError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::ResponsesFile {
                path,
                line,
                problem,
            } => write!(f, "{}:{line}: {problem}", path.display()),
            Self::Responses { what, problem } => write!(f, "responses from {what}: {problem}"),
            Self::Io {
                action,
                path,
                source,
            } => write!(f, "cannot {action} {}: {source}", path.display()),
            Self::Simulation(e) => write!(f, "open-loop run: {e}"),
            Self::ClosedLoop(e) => write!(f, "{e}"),
            Self::InvalidSetting { name, requirement } => write!(f, "{name}: {requirement}"),
            Self::Fit(e) => write!(f, "fit: {e}"),
            Self::MissingRole(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for IdentificationError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Io { source, .. } => Some(source),
            Self::Simulation(e) => Some(e),
            Self::ClosedLoop(e) => Some(e),
            Self::Fit(e) => Some(e),
            Self::MissingRole(e) => Some(e),
            Self::ResponsesFile { .. } | Self::Responses { .. } | Self::InvalidSetting { .. } => {
                None
            }
        }
    }
}
