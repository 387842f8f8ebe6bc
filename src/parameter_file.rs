//! Parameter files: the fitted values `fit` writes and every command reads with
//! `--params-file`, one `NAME = VALUE` per line (SI units, the spec's names), `#` comments.

use std::path::Path;

use occupant_runtime::System;

use crate::crash_cmd::write_text;
use crate::simulate_cmd::assignment;

/// The assignments of the file at `path`, in file order; errors name the file and line.
pub fn read(path: &Path) -> Result<Vec<(String, f64)>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    text.lines()
        .enumerate()
        .map(|(i, line)| (i + 1, line.split('#').next().unwrap_or("").trim()))
        .filter(|(_, line)| !line.is_empty())
        .map(|(n, line)| assignment(line).map_err(|e| format!("{}:{n}: {e}", path.display())))
        .collect()
}

/// Writes `values` (name, value) under the comment lines `header` to `path`, atomically.
pub fn write(path: &Path, header: &[String], values: &[(&str, f64)]) -> Result<(), String> {
    let mut text: String = header.iter().map(|h| format!("# {h}\n")).collect();
    for (name, value) in values {
        text += &format!("{name} = {value:e}\n");
    }
    write_text(path, &text)
}

/// The generated model `model` with the parameters of `file` (if any), then the `NAME=VALUE`
/// overrides `params`, applied; unknown names and non-finite values are errors.
pub fn system(
    model: &str,
    file: Option<&Path>,
    params: &[String],
) -> Result<System<'static>, String> {
    let generated =
        occupant_generated::model(model).ok_or_else(|| format!("unknown model '{model}'"))?;
    let mut assignments = match file {
        Some(path) => read(path)?,
        None => Vec::new(),
    };
    for p in params {
        assignments.push(assignment(p)?);
    }
    let mut system = System::new(generated);
    for (name, value) in assignments {
        system = system.with_param(&name, value).map_err(|e| e.to_string())?;
    }
    Ok(system)
}
