//! The reference-responses CSV format, its loader and its writer: the responses of one crash from
//! another simulator or a sled test, to stand in for the reference model.
//!
//! ```text
//! t [ms],a_chest [g],x_belt [mm],F_belt [kN],a_vehicle [g]
//! 0,0.0,0.0,0.05,0.0
//! 1,0.02,0.0,0.06,0.6
//! ...
//! ```
//!
//! - The first non-blank line is the header: comma-separated `name [unit]` fields. Five columns
//!   are required, by name (case matters) and in any order:
//!
//!   | name | quantity | units |
//!   |---|---|---|
//!   | `t` | time | `s`, `ms` |
//!   | `a_chest` | the chest's forward deceleration, positive in a frontal crash | `m/s^2`, `g` |
//!   | `x_belt` | belt paid out of the retractor since the first sample | `m`, `mm` |
//!   | `F_belt` | belt force at the retractor | `N`, `kN` |
//!   | `a_vehicle` | vehicle deceleration, positive when the vehicle slows down | `m/s^2`, `g` |
//!
//!   Other columns (a sled file's further channels) are allowed and ignored, but each required
//!   name may appear only once.
//! - Then at least two data rows, each with exactly as many fields as the header. The fields of
//!   the required columns are finite numbers, the times strictly increasing; the fields of the
//!   other columns must be there but are not read.
//! - Blank lines are skipped (but counted in line numbers), a leading byte-order mark and `\r\n`
//!   line ends are accepted, fields may carry spaces around them.
//! - No gaps: no time step may exceed [`GAP_FACTOR`] times the median step of the file.
//! - Values are converted to SI with one rounding each: ms and mm divided by 1000, kN multiplied
//!   by 1000, g by [`STANDARD_GRAVITY`] = 9.80665 m/s^2. `x_belt` is taken as given (by
//!   convention 0 on the first row).
//!
//! [`Responses::write_csv`] writes SI units, `t [s],a_chest [m/s^2],x_belt [m],F_belt [N],
//! a_vehicle [m/s^2]`, with numbers that read back bit for bit.
//!
//! The loader rejects, naming the file and the line ([`ResponsesFileProblem`]): an empty file, a
//! missing header, a header field that is not `name [unit]`, a required column missing,
//! duplicated or in another unit, a row with another number of fields than the header, a
//! required field that is not a number, NaN or infinite (or overflows in SI units), a time not
//! greater than the row before, a gap, and fewer than two data rows (reported at the line after
//! the last one).

use std::fmt;
use std::io;
use std::path::Path;

use occupant_runtime::csv_io::{self, content_lines, first_gap, split_name_unit};
use occupant_runtime::Error;

use crate::crash::{GAP_FACTOR, STANDARD_GRAVITY};

use super::error::{IdentificationError, Result};
use super::responses::{Responses, ResponsesProblem};

/// A required column: its name and accepted units, SI first.
struct Column {
    name: &'static str,
    units: &'static [&'static str],
}

/// The required columns, in the order of [`Responses`]' signals.
const COLUMNS: [Column; 5] = [
    Column {
        name: "t",
        units: &["s", "ms"],
    },
    Column {
        name: "a_chest",
        units: &["m/s^2", "g"],
    },
    Column {
        name: "x_belt",
        units: &["m", "mm"],
    },
    Column {
        name: "F_belt",
        units: &["N", "kN"],
    },
    Column {
        name: "a_vehicle",
        units: &["m/s^2", "g"],
    },
];

/// The header [`Responses::write_csv`] writes, in the order of [`COLUMNS`].
const SI_HEADER: [&str; 5] = [
    "t [s]",
    "a_chest [m/s^2]",
    "x_belt [m]",
    "F_belt [N]",
    "a_vehicle [m/s^2]",
];

/// A header like the one in the module documentation, for messages.
const EXAMPLE_HEADER: &str = "t [ms],a_chest [g],x_belt [mm],F_belt [kN],a_vehicle [g]";

/// What is wrong with a reference-responses CSV file, at the line given in
/// [`IdentificationError::ResponsesFile`]. Columns count from 1; times are in s, converted from
/// the file's unit.
#[derive(Debug, Clone, PartialEq)]
pub enum ResponsesFileProblem {
    /// No non-blank line at all.
    Empty,
    /// The first line starts with a number: the header is missing.
    MissingHeader { found: String },
    /// A header field is not of the form `name [unit]`.
    BadColumnHeader { column: usize, text: String },
    /// A required column is not in the header; `expected` are its accepted units.
    MissingColumn {
        name: &'static str,
        expected: &'static [&'static str],
    },
    /// A required column appears twice, as columns `first` and `second`.
    DuplicateColumn {
        name: &'static str,
        first: usize,
        second: usize,
    },
    /// A required column is in a unit other than the `expected` ones.
    Unit {
        name: &'static str,
        found: String,
        expected: &'static [&'static str],
    },
    /// A header but fewer than two data rows; `found` is how many there were.
    TooFewRows { found: usize },
    /// A data row with another number of fields than the header.
    FieldCount { expected: usize, found: usize },
    /// A field of a required column that does not parse as a number.
    NotANumber { column: &'static str, text: String },
    /// A field of a required column that parses as NaN or an infinity.
    NonFinite { column: &'static str, text: String },
    /// A finite field that is no longer finite once converted to SI units.
    OutOfRange { column: &'static str, text: String },
    /// A time not greater than the one on the row before.
    NonIncreasingTime { previous: f64, time: f64 },
    /// A time step more than [`GAP_FACTOR`] times the median step of the file: rows are
    /// probably missing.
    Gap {
        previous: f64,
        time: f64,
        median_step: f64,
    },
}

/// `[a] or [b]`.
struct Units(&'static [&'static str]);

impl fmt::Display for Units {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, unit) in self.0.iter().enumerate() {
            if i > 0 {
                f.write_str(" or ")?;
            }
            write!(f, "[{unit}]")?;
        }
        Ok(())
    }
}

impl fmt::Display for ResponsesFileProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Empty => write!(
                f,
                "the file is empty; expected a header like `{EXAMPLE_HEADER}` and data rows"
            ),
            Self::MissingHeader { found } => write!(
                f,
                "no header line: expected `name [unit]` columns like `{EXAMPLE_HEADER}`, found \
                 the number `{found}`"
            ),
            Self::BadColumnHeader { column, text } => write!(
                f,
                "column {column} header `{text}` is not of the form `name [unit]`"
            ),
            Self::MissingColumn { name, expected } => write!(
                f,
                "no column `{name}` in the header; expected it in {}",
                Units(expected)
            ),
            Self::DuplicateColumn {
                name,
                first,
                second,
            } => write!(
                f,
                "column `{name}` appears twice, as columns {first} and {second}"
            ),
            Self::Unit {
                name,
                found,
                expected,
            } => write!(
                f,
                "column `{name}` is in [{found}]; expected {}",
                Units(expected)
            ),
            Self::TooFewRows { found } => {
                write!(f, "{found} data rows; reference responses need at least 2")
            }
            Self::FieldCount { expected, found } => {
                write!(
                    f,
                    "expected {expected} fields as in the header, found {found}"
                )
            }
            Self::NotANumber { column, text } => {
                write!(f, "column `{column}`: `{text}` is not a number")
            }
            Self::NonFinite { column, text } => {
                write!(f, "column `{column}`: `{text}` is not finite")
            }
            Self::OutOfRange { column, text } => write!(
                f,
                "column `{column}`: `{text}` overflows when converted to SI units"
            ),
            Self::NonIncreasingTime { previous, time } => write!(
                f,
                "time {time} s does not increase past the previous row's {previous} s"
            ),
            Self::Gap {
                previous,
                time,
                median_step,
            } => write!(
                f,
                "gap: the step from {previous} s to {time} s is more than {GAP_FACTOR} times the \
                 median step {median_step} s (missing rows?)"
            ),
        }
    }
}

/// Where a required column is in the file and how its values become SI: `value * multiply /
/// divide`, one of the factors 1, so one rounding.
#[derive(Clone, Copy)]
struct Conversion {
    field: usize,
    multiply: f64,
    divide: f64,
}

/// The factors of [`Conversion`] for an accepted unit.
fn si_factors(unit: &str) -> Option<(f64, f64)> {
    match unit {
        "s" | "m" | "N" | "m/s^2" => Some((1.0, 1.0)),
        "ms" | "mm" => Some((1.0, 1000.0)),
        "kN" => Some((1000.0, 1.0)),
        "g" => Some((STANDARD_GRAVITY, 1.0)),
        _ => None,
    }
}

/// What the header says: how many fields a row has and where the required columns are.
struct Layout {
    fields: usize,
    columns: [Conversion; 5],
}

impl Responses {
    /// Reads reference responses from a CSV file, converted to SI; `source` is the path. The
    /// format (documented in `runtime/analysis/src/identification/responses_csv.rs`): a header of
    /// `name [unit]` fields with the columns `t` (s or ms), `a_chest` and `a_vehicle` (m/s^2 or
    /// g), `x_belt` (m or mm) and `F_belt` (N or kN) in any order, other columns ignored; then at
    /// least two rows of finite numbers, times strictly increasing, no step above
    /// [`GAP_FACTOR`] median steps. A malformed file fails with
    /// [`IdentificationError::ResponsesFile`] naming the line and the [`ResponsesFileProblem`],
    /// an unreadable one with [`IdentificationError::Io`].
    pub fn read_csv(path: impl AsRef<Path>) -> Result<Responses> {
        let path = path.as_ref();
        let text = occupant_runtime::input_file::read_text(path).map_err(|source| {
            IdentificationError::Io {
                action: "read",
                path: path.to_path_buf(),
                source,
            }
        })?;
        Self::parse_csv(&text, path)
    }

    /// Parses the text of a reference-responses file read from `path` (named in errors and
    /// kept as `source`), like [`read_csv`](Self::read_csv).
    pub fn parse_csv(text: &str, path: &Path) -> Result<Responses> {
        let fail =
            |line: usize, problem: ResponsesFileProblem| IdentificationError::ResponsesFile {
                path: path.to_path_buf(),
                line,
                problem,
            };
        let mut lines = content_lines(text);
        let (header_line, header) = lines
            .next()
            .ok_or_else(|| fail(1, ResponsesFileProblem::Empty))?;
        let layout = parse_header(header).map_err(|problem| fail(header_line, problem))?;

        let mut signals: [Vec<f64>; 5] = Default::default();
        let mut row_lines = Vec::new();
        let mut last_line = header_line;
        for (line, row) in lines {
            last_line = line;
            let values = parse_row(row, &layout).map_err(|problem| fail(line, problem))?;
            if let Some(&previous) = signals[0].last() {
                if values[0] <= previous {
                    return Err(fail(
                        line,
                        ResponsesFileProblem::NonIncreasingTime {
                            previous,
                            time: values[0],
                        },
                    ));
                }
            }
            for (signal, value) in signals.iter_mut().zip(values) {
                signal.push(value);
            }
            row_lines.push(line);
        }
        let [time, chest, belt_displacement, belt_force, vehicle] = signals;
        if time.len() < 2 {
            return Err(fail(
                last_line + 1,
                ResponsesFileProblem::TooFewRows { found: time.len() },
            ));
        }
        if let Some((row, median_step)) = first_gap(&time, GAP_FACTOR) {
            return Err(fail(
                row_lines[row],
                ResponsesFileProblem::Gap {
                    previous: time[row - 1],
                    time: time[row],
                    median_step,
                },
            ));
        }
        Ok(Responses {
            source: path.display().to_string(),
            time,
            chest,
            belt_displacement,
            belt_force,
            vehicle,
        })
    }

    /// Writes the responses to `path` in SI units, `t [s],a_chest [m/s^2],x_belt [m],F_belt [N],
    /// a_vehicle [m/s^2]`, with numbers that read back bit for bit. The file is written under a
    /// temporary name and renamed into place, so `path` never holds a partial file.
    ///
    /// Responses that fail [`check`](Self::check), or have a gap that
    /// [`read_csv`](Self::read_csv) would reject ([`ResponsesProblem::Gap`]), fail with
    /// [`IdentificationError::Responses`] before any file is touched; a failed write with
    /// [`IdentificationError::Io`].
    pub fn write_csv(&self, path: impl AsRef<Path>) -> Result<()> {
        let path = path.as_ref();
        self.check()?;
        if let Some((index, median_step)) = first_gap(&self.time, GAP_FACTOR) {
            return Err(IdentificationError::Responses {
                what: self.source.clone(),
                problem: ResponsesProblem::Gap {
                    index,
                    previous: self.time[index - 1],
                    time: self.time[index],
                    median_step,
                },
            });
        }
        let header = SI_HEADER.map(str::to_owned);
        let rows = (0..self.time.len()).map(|i| {
            [
                self.time[i],
                self.chest[i],
                self.belt_displacement[i],
                self.belt_force[i],
                self.vehicle[i],
            ]
        });
        csv_io::write_csv(path, &header, rows).map_err(|error| match error {
            Error::Io {
                action,
                path,
                source,
            } => IdentificationError::Io {
                action,
                path,
                source,
            },
            // `csv_io::write_csv` fails only with `Io`; keep anything else as its message.
            other => IdentificationError::Io {
                action: "write",
                path: path.to_path_buf(),
                source: io::Error::other(other.to_string()),
            },
        })
    }
}

/// Where the required columns are and their conversions to SI.
fn parse_header(header: &str) -> Result<Layout, ResponsesFileProblem> {
    let fields: Vec<&str> = header.split(',').map(str::trim).collect();
    if fields[0].parse::<f64>().is_ok() {
        return Err(ResponsesFileProblem::MissingHeader {
            found: fields[0].to_owned(),
        });
    }
    let mut found: [Option<Conversion>; 5] = [None; 5];
    for (field, text) in fields.iter().enumerate() {
        let (name, unit) =
            split_name_unit(text).ok_or_else(|| ResponsesFileProblem::BadColumnHeader {
                column: field + 1,
                text: (*text).to_owned(),
            })?;
        let Some(k) = COLUMNS.iter().position(|c| c.name == name) else {
            continue;
        };
        let column = &COLUMNS[k];
        if let Some(first) = found[k] {
            return Err(ResponsesFileProblem::DuplicateColumn {
                name: column.name,
                first: first.field + 1,
                second: field + 1,
            });
        }
        let (multiply, divide) = column
            .units
            .contains(&unit)
            .then(|| si_factors(unit))
            .flatten()
            .ok_or_else(|| ResponsesFileProblem::Unit {
                name: column.name,
                found: unit.to_owned(),
                expected: column.units,
            })?;
        found[k] = Some(Conversion {
            field,
            multiply,
            divide,
        });
    }
    let mut columns = [Conversion {
        field: 0,
        multiply: 1.0,
        divide: 1.0,
    }; 5];
    for ((conversion, found), column) in columns.iter_mut().zip(found).zip(&COLUMNS) {
        *conversion = found.ok_or(ResponsesFileProblem::MissingColumn {
            name: column.name,
            expected: column.units,
        })?;
    }
    Ok(Layout {
        fields: fields.len(),
        columns,
    })
}

/// The required values of one data row in SI units, in the order of [`COLUMNS`].
fn parse_row(row: &str, layout: &Layout) -> Result<[f64; 5], ResponsesFileProblem> {
    let fields: Vec<&str> = row.split(',').map(str::trim).collect();
    if fields.len() != layout.fields {
        return Err(ResponsesFileProblem::FieldCount {
            expected: layout.fields,
            found: fields.len(),
        });
    }
    let mut values = [0.0; 5];
    for ((value, conversion), column) in values.iter_mut().zip(&layout.columns).zip(&COLUMNS) {
        let text = fields[conversion.field];
        let column = column.name;
        let number: f64 = text.parse().map_err(|_| ResponsesFileProblem::NotANumber {
            column,
            text: text.to_owned(),
        })?;
        if !number.is_finite() {
            return Err(ResponsesFileProblem::NonFinite {
                column,
                text: text.to_owned(),
            });
        }
        *value = number * conversion.multiply / conversion.divide;
        if !value.is_finite() {
            return Err(ResponsesFileProblem::OutOfRange {
                column,
                text: text.to_owned(),
            });
        }
    }
    Ok(values)
}
