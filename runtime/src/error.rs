//! The crate's one error type: every failure is a value that says what went wrong, and where and
//! when (time in s, state with coordinate names).

use std::fmt;
use std::io;
use std::path::PathBuf;

use occupant_generated::Singularity;

/// `Result` with this crate's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Values with the labels they belong to, e.g. a state with its coordinate names; shown as
/// `q0 (theta1) = 0.1, qd0 (d_theta1) = NaN`.
#[derive(Debug, Clone, PartialEq)]
pub struct NamedValues(pub Vec<(String, f64)>);

impl NamedValues {
    /// Pairs `label(i)` with `values[i]`.
    pub fn new(values: &[f64], label: impl Fn(usize) -> String) -> Self {
        Self(
            values
                .iter()
                .enumerate()
                .map(|(i, &v)| (label(i), v))
                .collect(),
        )
    }

    /// The value labelled `label`, if any.
    pub fn get(&self, label: &str) -> Option<f64> {
        self.0.iter().find(|(l, _)| l == label).map(|&(_, v)| v)
    }
}

/// `value` as a person reads it in a message: plain between 1e-4 and 1e15 (and 0, and the
/// non-finite ones), in exponent notation outside, not the hundreds of digits of `1e300`
/// written out.
pub fn readable(value: f64) -> String {
    if value == 0.0 || !value.is_finite() || (1e-4..1e15).contains(&value.abs()) {
        format!("{value}")
    } else {
        format!("{value:e}")
    }
}

impl fmt::Display for NamedValues {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, (label, value)) in self.0.iter().enumerate() {
            if i > 0 {
                f.write_str(", ")?;
            }
            write!(f, "{label} = {value}")?;
        }
        Ok(())
    }
}

/// What is wrong with a tabulated-signal file, at the line given in [`Error::SignalFile`].
#[derive(Debug, Clone, PartialEq)]
pub enum SignalProblem {
    /// No non-blank line at all.
    Empty,
    /// The first line holds numbers: the header is missing.
    MissingHeader { found: String },
    /// A header field is not of the form `name [unit]`; `column` counts from 1.
    BadColumnHeader { column: usize, text: String },
    /// The first column is not a time in s.
    TimeUnit { header: String },
    /// The header has a time column only.
    NoValueColumns,
    /// Two header fields share a name.
    DuplicateColumn { name: String },
    /// A header but no data rows.
    NoRows,
    /// A data row with a different number of fields than the header.
    FieldCount { expected: usize, found: usize },
    /// A field that does not parse as a number.
    NotANumber { column: String, text: String },
    /// A field that parses as NaN or an infinity.
    NonFiniteValue { column: String, text: String },
    /// A time (s) not greater than the one on the row before.
    NonIncreasingTime {
        column: String,
        previous: f64,
        time: f64,
    },
}

impl fmt::Display for SignalProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Empty => f.write_str(
                "the file is empty; expected a header line of `name [unit]` columns",
            ),
            Self::MissingHeader { found } => write!(
                f,
                "no header line: expected `name [unit]` columns, found the number `{found}`"
            ),
            Self::BadColumnHeader { column, text } => write!(
                f,
                "column {column} header `{text}` is not of the form `name [unit]`"
            ),
            Self::TimeUnit { header } => write!(
                f,
                "the first column must be time in [s], found `{header}`"
            ),
            Self::NoValueColumns => f.write_str(
                "the header has only a time column; expected one or more value columns after it",
            ),
            Self::DuplicateColumn { name } => {
                write!(f, "column `{name}` appears more than once")
            }
            Self::NoRows => f.write_str("no data rows after the header"),
            Self::FieldCount { expected, found } => {
                write!(f, "expected {expected} fields as in the header, found {found}")
            }
            Self::NotANumber { column, text } => {
                write!(f, "column `{column}`: `{text}` is not a number")
            }
            Self::NonFiniteValue { column, text } => {
                write!(f, "column `{column}`: `{text}` is not finite")
            }
            Self::NonIncreasingTime {
                column,
                previous,
                time,
            } => write!(
                f,
                "column `{column}`: time {time} s does not increase past the previous row's {previous} s"
            ),
        }
    }
}

/// Everything that can go wrong in this crate.
/// Where a joint met its rotation sequence's singular configuration ([`Error::SingularJoint`]).
#[derive(Debug, Clone, PartialEq)]
pub struct SingularJoint {
    /// Time in s.
    pub t: f64,
    /// The joint, its sequence and its middle angle's coordinate.
    pub singularity: Singularity,
    /// The middle angle's coordinate label and value (rad).
    pub coordinate: String,
    pub angle: f64,
    /// |cos| or |sin| of the middle angle ([`Singularity::clearance`]).
    pub clearance: f64,
    pub q: NamedValues,
    /// The spec file, for the message's pointer.
    pub spec_file: &'static str,
}

#[derive(Debug)]
pub enum Error {
    /// A name the model lacks: `what` is "parameter" or "output".
    UnknownName {
        model: &'static str,
        what: &'static str,
        name: String,
        known: Vec<&'static str>,
    },
    /// A parameter or input value that must be finite was not.
    NonFinite { what: String, value: f64 },
    /// A slice or list had the wrong length.
    Dimension {
        what: &'static str,
        expected: usize,
        actual: usize,
    },
    /// An integrator or simulation setting is out of its range.
    InvalidSetting {
        name: String,
        value: f64,
        requirement: &'static str,
    },
    /// The factorization of M(q) met a pivot that is not positive and finite.
    SingularMassMatrix {
        /// Time in s.
        t: f64,
        q: NamedValues,
        /// Index of the failing pivot.
        pivot: usize,
        /// The pivot's value, D_pivot of M = L^T D L.
        value: f64,
    },
    /// A spherical or free joint's rotation sequence at (or within [`SINGULAR_CLEARANCE`] of)
    /// its singular configuration, where M is singular.
    ///
    /// [`SINGULAR_CLEARANCE`]: crate::SINGULAR_CLEARANCE
    SingularJoint(Box<SingularJoint>),
    /// A state with a NaN or infinite component.
    NonFiniteState { t: f64, state: NamedValues },
    /// The right-hand side returned NaN or infinite components (listed in `derivative`) at a
    /// finite `state`.
    NonFiniteDerivative {
        t: f64,
        state: NamedValues,
        derivative: NamedValues,
    },
    /// The adaptive step size (s) fell below the minimum.
    StepSizeUnderflow {
        t: f64,
        step: f64,
        min_step: f64,
        state: NamedValues,
    },
    /// The integrator used up its step budget before the end time.
    TooManySteps {
        t: f64,
        max_steps: usize,
        state: NamedValues,
    },
    /// A linear-systems computation failed (discretization, Riccati, Gramian, ...).
    Linear(crate::linear::LinearError),
    /// A step of the real-time LTI estimator ([`occupant_realtime::LtiEstimator`]) failed: M(q̂)
    /// at the estimate was not positive definite, or a slice had the wrong length. `t` is the
    /// sample's time in s where the caller knows it (the analyses' observers); `None` when the
    /// step's own error was converted by `?`.
    Estimator {
        t: Option<f64>,
        error: occupant_realtime::EstimatorError,
    },
    /// Reading or writing a file failed.
    Io {
        action: &'static str,
        path: PathBuf,
        source: io::Error,
    },
    /// An output path that exists and is not a regular file (`kind` says what it is): refused,
    /// not replaced.
    NotAFile { path: PathBuf, kind: &'static str },
    /// An output directory (or one of its ancestors) that exists and is not a directory
    /// (`kind` says what it is; a symbolic link to a directory is refused, not followed).
    NotADirectory { path: PathBuf, kind: &'static str },
    /// A malformed tabulated-signal file; `line` counts from 1.
    SignalFile {
        path: PathBuf,
        line: usize,
        problem: SignalProblem,
    },
    /// A signal file lacks the column for one of a model's inputs.
    MissingInputColumn {
        path: PathBuf,
        model: &'static str,
        input: &'static str,
        unit: &'static str,
    },
    /// A signal column holds an input in a different unit than the model expects.
    InputUnitMismatch {
        path: PathBuf,
        input: &'static str,
        expected: &'static str,
        found: String,
    },
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::UnknownName {
                model,
                what,
                name,
                known,
            } => write!(
                f,
                "model `{model}` has no {what} `{name}`; its {what}s are: {}",
                known.join(", ")
            ),
            Self::NonFinite { what, value } => write!(f, "{what} must be finite, got {value}"),
            Self::Dimension {
                what,
                expected,
                actual,
            } => write!(f, "{what} has {actual} values, expected {expected}"),
            Self::InvalidSetting {
                name,
                value,
                requirement,
            } => write!(
                f,
                "invalid setting {name} = {}: {requirement}",
                readable(*value)
            ),
            Self::SingularMassMatrix { t, q, pivot, value } => write!(
                f,
                "mass matrix is not positive definite at t = {t} s, q = [{q}] (pivot {pivot} is {value:e})"
            ),
            Self::SingularJoint(s) => {
                let SingularJoint {
                    t,
                    singularity,
                    coordinate,
                    angle,
                    clearance,
                    q,
                    spec_file,
                } = s.as_ref();
                let (joint, sequence) = (singularity.joint, singularity.sequence);
                let (function, configuration) = if singularity.proper_euler() {
                    ("sin", "0 or pi")
                } else {
                    ("cos", "+-pi/2")
                };
                write!(
                    f,
                    "joint {joint} reaches the singular configuration of its rotation sequence \
                     {sequence} at t = {t} s: its middle angle {coordinate} = {angle} rad has \
                     |{function}| = {clearance:.1e} (singular at {configuration}, where the first \
                     and third axes line up and M is singular); q = [{q}]. Choose a sequence in \
                     {spec_file} whose singular configuration the motion avoids \
                     (model-spec/README.md, \"Spatial models\")"
                )
            }
            Self::NonFiniteState { t, state } => {
                write!(f, "non-finite state at t = {t} s: {state}")
            }
            Self::NonFiniteDerivative {
                t,
                state,
                derivative,
            } => write!(
                f,
                "non-finite derivative at t = {t} s: {derivative}; state: {state}"
            ),
            Self::StepSizeUnderflow {
                t,
                step,
                min_step,
                state,
            } => write!(
                f,
                "step size {step:e} s fell below the minimum {min_step:e} s at t = {t} s: {state}"
            ),
            Self::TooManySteps {
                t,
                max_steps,
                state,
            } => write!(
                f,
                "gave up after the maximum of {max_steps} steps at t = {t} s: {state}"
            ),
            Self::Linear(error) => write!(f, "{error}"),
            Self::Estimator { t, error } => {
                f.write_str("the LTI estimator's step failed")?;
                if let Some(t) = t {
                    write!(f, " at t = {t} s")?;
                }
                write!(f, ": {error}")
            }
            Self::Io {
                action,
                path,
                source,
            } => write!(f, "cannot {action} {}: {source}", path.display()),
            Self::NotAFile { path, kind } => write!(
                f,
                "{} exists and is {kind}, not a regular file: refused and left as it is",
                path.display()
            ),
            Self::NotADirectory { path, kind } => write!(
                f,
                "{} exists and is {kind}, not a directory: refused and left as it is",
                path.display()
            ),
            Self::SignalFile {
                path,
                line,
                problem,
            } => write!(f, "{}, line {line}: {problem}", path.display()),
            Self::MissingInputColumn {
                path,
                model,
                input,
                unit,
            } => write!(
                f,
                "{}: no column `{input} [{unit}]` for input `{input}` of model `{model}`",
                path.display()
            ),
            Self::InputUnitMismatch {
                path,
                input,
                expected,
                found,
            } => write!(
                f,
                "{}: column `{input}` is in [{found}], but the model's input `{input}` is in [{expected}]",
                path.display()
            ),
        }
    }
}

impl std::error::Error for Error {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Io { source, .. } => Some(source),
            Self::Linear(error) => Some(error),
            Self::Estimator { error, .. } => Some(error),
            _ => None,
        }
    }
}

impl From<crate::linear::LinearError> for Error {
    fn from(error: crate::linear::LinearError) -> Self {
        Self::Linear(error)
    }
}

/// The real-time estimator's error without the time, which its step does not know.
impl From<occupant_realtime::EstimatorError> for Error {
    fn from(error: occupant_realtime::EstimatorError) -> Self {
        Self::Estimator { t: None, error }
    }
}

/// `Ok` when a slice called `what` has the `expected` length.
pub fn ensure_len(what: &'static str, expected: usize, actual: usize) -> Result<()> {
    if expected == actual {
        Ok(())
    } else {
        Err(Error::Dimension {
            what,
            expected,
            actual,
        })
    }
}

/// Fails with [`Error::InvalidSetting`] unless `value` is finite and positive.
pub(crate) fn ensure_positive(name: &str, value: f64) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(Error::InvalidSetting {
            name: name.to_owned(),
            value,
            requirement: "must be finite and > 0",
        })
    }
}
