//! Piecewise-linear tabulated signals read from CSV: a time column and one or more named value
//! columns under a header of `name [unit]` fields.

use std::path::{Path, PathBuf};

use crate::csv_io::{content_lines, split_name_unit};
use crate::error::{Error, Result, SignalProblem};

/// One column of a [`Signal`]: its name, unit and values, one per row.
#[derive(Debug, Clone, PartialEq)]
pub struct SignalColumn {
    name: String,
    unit: String,
    values: Vec<f64>,
}

impl SignalColumn {
    /// The name from the header.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The unit from the header, without brackets.
    pub fn unit(&self) -> &str {
        &self.unit
    }

    /// The values, one per row, all finite.
    pub fn values(&self) -> &[f64] {
        &self.values
    }
}

/// Value columns over a strictly increasing time column (s), interpolated linearly between rows
/// and held at the first and last rows outside them.
#[derive(Debug, Clone, PartialEq)]
pub struct Signal {
    path: PathBuf,
    time: SignalColumn,
    columns: Vec<SignalColumn>,
}

impl Signal {
    /// Reads a CSV file: a header line of `name [unit]` fields, the first of them a time in
    /// `[s]`, then rows of finite numbers with strictly increasing times. Blank lines are
    /// skipped. Errors name the file and the line (and the column).
    pub fn read_csv(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let text = crate::input_file::read_text(path).map_err(|source| Error::Io {
            action: "read",
            path: path.to_path_buf(),
            source,
        })?;
        parse_csv(&text, path)
    }

    /// Parses the text of a signal file read from `path` (named in errors), like
    /// [`read_csv`](Self::read_csv).
    pub fn parse_csv(text: &str, path: &Path) -> Result<Self> {
        parse_csv(text, path)
    }

    /// The file the signal was read from.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The time column (s).
    pub fn time(&self) -> &SignalColumn {
        &self.time
    }

    /// The value columns, in file order.
    pub fn columns(&self) -> &[SignalColumn] {
        &self.columns
    }

    /// Writes the value of each column at time `t` (s) into `out`, in column order (as many as
    /// both have).
    pub fn sample(&self, t: f64, out: &mut [f64]) {
        let (i, j, w) = self.segment(t);
        for (o, column) in out.iter_mut().zip(&self.columns) {
            let v = &column.values;
            *o = v[i] + w * (v[j] - v[i]);
        }
    }

    /// The same time axis with other columns.
    pub(crate) fn with_columns(&self, columns: Vec<SignalColumn>) -> Self {
        Self {
            path: self.path.clone(),
            time: self.time.clone(),
            columns,
        }
    }

    /// Rows `i` and `j` around `t` and the weight of row `j` in [0, 1].
    fn segment(&self, t: f64) -> (usize, usize, f64) {
        let time = &self.time.values;
        let last = time.len() - 1;
        if t.is_nan() || t <= time[0] {
            return (0, 0, 0.0);
        }
        if t >= time[last] {
            return (last, last, 0.0);
        }
        let j = time.partition_point(|&ti| ti <= t);
        let i = j - 1;
        (i, j, (t - time[i]) / (time[j] - time[i]))
    }
}

fn parse_csv(text: &str, path: &Path) -> Result<Signal> {
    let fail = |line: usize, problem: SignalProblem| Error::SignalFile {
        path: path.to_path_buf(),
        line,
        problem,
    };
    let mut lines = content_lines(text);
    let (header_line, header) = lines.next().ok_or_else(|| fail(1, SignalProblem::Empty))?;
    let mut columns = parse_header(header).map_err(|problem| fail(header_line, problem))?;
    let mut last_line = header_line;
    for (line, row) in lines {
        last_line = line;
        parse_row(row, &mut columns).map_err(|problem| fail(line, problem))?;
    }
    let time = columns.remove(0);
    if time.values.is_empty() {
        return Err(fail(last_line + 1, SignalProblem::NoRows));
    }
    Ok(Signal {
        path: path.to_path_buf(),
        time,
        columns,
    })
}

/// The columns named by a header line, still without values.
fn parse_header(header: &str) -> Result<Vec<SignalColumn>, SignalProblem> {
    let mut columns: Vec<SignalColumn> = Vec::new();
    for (i, field) in header.split(',').map(str::trim).enumerate() {
        if i == 0 && field.parse::<f64>().is_ok() {
            return Err(SignalProblem::MissingHeader {
                found: field.to_owned(),
            });
        }
        let (name, unit) =
            split_name_unit(field).ok_or_else(|| SignalProblem::BadColumnHeader {
                column: i + 1,
                text: field.to_owned(),
            })?;
        if i == 0 && unit != "s" {
            return Err(SignalProblem::TimeUnit {
                header: field.to_owned(),
            });
        }
        if columns.iter().any(|c| c.name == name) {
            return Err(SignalProblem::DuplicateColumn {
                name: name.to_owned(),
            });
        }
        columns.push(SignalColumn {
            name: name.to_owned(),
            unit: unit.to_owned(),
            values: Vec::new(),
        });
    }
    if columns.len() < 2 {
        return Err(SignalProblem::NoValueColumns);
    }
    Ok(columns)
}

/// Appends one data row to `columns`, the first of which is time.
fn parse_row(row: &str, columns: &mut [SignalColumn]) -> Result<(), SignalProblem> {
    let found = row.split(',').count();
    if found != columns.len() {
        return Err(SignalProblem::FieldCount {
            expected: columns.len(),
            found,
        });
    }
    for (column, field) in columns.iter_mut().zip(row.split(',').map(str::trim)) {
        let value: f64 = field.parse().map_err(|_| SignalProblem::NotANumber {
            column: column.name.clone(),
            text: field.to_owned(),
        })?;
        if !value.is_finite() {
            return Err(SignalProblem::NonFiniteValue {
                column: column.name.clone(),
                text: field.to_owned(),
            });
        }
        column.values.push(value);
    }
    let time = &columns[0];
    if let [.., previous, current] = time.values[..] {
        if current <= previous {
            return Err(SignalProblem::NonIncreasingTime {
                column: time.name.clone(),
                previous,
                time: current,
            });
        }
    }
    Ok(())
}
