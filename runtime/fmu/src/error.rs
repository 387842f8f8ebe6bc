//! The crate's one error type: for writing an FMU, and for the calls of the C API, which report
//! it through the importer's logger and an FMI status code.

use std::fmt;
use std::io;
use std::path::PathBuf;

/// Everything that can go wrong while writing or running an FMU.
#[derive(Debug)]
pub enum Error {
    /// A value reference that names no variable of the model.
    UnknownValueReference { model: &'static str, vr: u32 },
    /// A variable that cannot be set, or not in the instance's current mode.
    NotSettable { name: String, mode: &'static str },
    /// A parameter set to NaN or an infinity.
    NonFiniteParameter { name: String, value: f64 },
    /// A variable read or set through the accessor of another type.
    WrongType {
        name: String,
        accessor: &'static str,
        variable_type: &'static str,
    },
    /// The occupant did not settle on the seat (the settled start or its belt force).
    Settling(occupant_analysis::crash::ClosedLoopError),
    /// A function called in a mode that does not allow it.
    WrongMode {
        function: &'static str,
        mode: &'static str,
    },
    /// An array argument of the wrong length or a null pointer for a non-empty array.
    Array {
        what: &'static str,
        expected: usize,
        actual: usize,
    },
    /// A directional derivative of or with respect to a variable the analytic Jacobians do not
    /// cover (`role` is "unknown" or "known").
    NotDifferentiable { name: String, role: &'static str },
    /// A function of the FMI API this FMU does not provide.
    Unsupported { function: &'static str },
    /// The model's equations failed at the instance's state (singular mass matrix, non-finite
    /// accelerations).
    Evaluation(occupant_runtime::Error),
    /// The model's name is not a C identifier, which FMI requires of a model identifier.
    ModelIdentifier { model: String },
    /// Two of the model's FMU variables would share a name.
    DuplicateName { model: &'static str, name: String },
    /// The FMU library is not where it was looked for.
    LibraryMissing { looked_in: Vec<PathBuf> },
    /// The output path cannot take the FMU (it exists and is not a regular file, its folder is
    /// not a directory, the move into place failed).
    Output(occupant_runtime::Error),
    /// Reading or writing a file failed.
    Io {
        action: &'static str,
        path: PathBuf,
        source: io::Error,
    },
    /// The library is too large for a zip archive without zip64 (4 GiB).
    ArchiveTooLarge { library: PathBuf },
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::UnknownValueReference { model, vr } => {
                write!(f, "model `{model}` has no variable with value reference {vr}")
            }
            Self::NotSettable { name, mode } => {
                write!(f, "variable `{name}` cannot be set in {mode}")
            }
            Self::NonFiniteParameter { name, value } => {
                write!(f, "parameter `{name}` must be finite, got {value}")
            }
            Self::WrongType {
                name,
                accessor,
                variable_type,
            } => write!(
                f,
                "variable `{name}` is a {variable_type}: it is not read or set through the \
                 {accessor} functions"
            ),
            Self::Settling(error) => write!(
                f,
                "the occupant does not settle on the seat from the states' values with these \
                 parameters (start_settled, or the settled belt force asked for): {error}"
            ),
            Self::WrongMode { function, mode } => {
                write!(f, "{function} cannot be called in {mode}")
            }
            Self::Array {
                what,
                expected,
                actual,
            } => write!(
                f,
                "{what} has {actual} elements (or is null), expected {expected}"
            ),
            Self::NotDifferentiable { name, role } => write!(
                f,
                "`{name}` cannot be a directional derivative's {role}: the analytic Jacobians \
                 give the state derivatives, outputs and states with respect to the states and \
                 inputs"
            ),
            Self::Unsupported { function } => {
                write!(f, "{function} is not provided by this FMU")
            }
            Self::Evaluation(error) => write!(f, "{error}"),
            Self::ModelIdentifier { model } => write!(
                f,
                "model name `{model}` is not a C identifier, which an FMU's model identifier must be"
            ),
            Self::DuplicateName { model, name } => write!(
                f,
                "model `{model}` would have two FMU variables named `{name}` (coordinates, their \
                 `d_` velocities, inputs, outputs and parameters share one name space)"
            ),
            Self::LibraryMissing { looked_in } => {
                let places: Vec<String> =
                    looked_in.iter().map(|p| p.display().to_string()).collect();
                write!(
                    f,
                    "the FMU library {} is not built (looked for {}): build it with \
                     `cargo build --release -p occupant-fmu`, or name it with --library",
                    crate::LIBRARY_FILE,
                    places.join(", ")
                )
            }
            Self::Output(error) => write!(f, "--out: {error}"),
            Self::Io {
                action,
                path,
                source,
            } => write!(f, "cannot {action} {}: {source}", path.display()),
            Self::ArchiveTooLarge { library } => write!(
                f,
                "the FMU library {} is too large for a zip archive without zip64 (4 GiB)",
                library.display()
            ),
        }
    }
}

impl std::error::Error for Error {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Io { source, .. } => Some(source),
            Self::Evaluation(error) | Self::Output(error) => Some(error),
            Self::Settling(error) => Some(error),
            _ => None,
        }
    }
}

impl From<occupant_runtime::Error> for Error {
    fn from(error: occupant_runtime::Error) -> Self {
        Self::Evaluation(error)
    }
}

/// `Result` with this crate's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;
