//! The text of parameter assignments: `NAME=VALUE` (`--param`, `--input`) and parameter files,
//! one `NAME = VALUE` per line with `#` comments. Pure parsing over text (no model, no files),
//! so that the fuzz targets (`fuzz/`) drive the same code.

use std::path::Path;

/// `NAME=VALUE` with a finite value.
pub fn assignment(text: &str) -> Result<(String, f64), String> {
    let (name, value) = text
        .split_once('=')
        .ok_or_else(|| format!("'{text}' is not NAME=VALUE"))?;
    let value: f64 = value
        .trim()
        .parse()
        .map_err(|_| format!("'{text}': '{value}' is not a number"))?;
    if !value.is_finite() {
        return Err(format!("'{text}': the value must be finite"));
    }
    Ok((name.trim().to_string(), value))
}

/// The assignments of parameter-file `text` (read from `path`, for messages), in file order,
/// with their 1-based line numbers (after a leading byte-order mark); errors name the file and
/// line.
/// A name assigned twice is refused with both lines.
pub fn parse(text: &str, path: &Path) -> Result<Vec<(usize, String, f64)>, String> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let assignments: Vec<(usize, String, f64)> = text
        .lines()
        .enumerate()
        .map(|(i, line)| (i + 1, line.split('#').next().unwrap_or("").trim()))
        .filter(|(_, line)| !line.is_empty())
        .map(|(n, line)| {
            assignment(line)
                .map(|(name, value)| (n, name, value))
                .map_err(|e| format!("{}:{n}: {e}", path.display()))
        })
        .collect::<Result<_, _>>()?;
    for (k, (n, name, _)) in assignments.iter().enumerate() {
        if let Some((first, ..)) = assignments[..k].iter().find(|(_, other, _)| other == name) {
            return Err(format!(
                "{}:{n}: `{name}` is set again (first on line {first})",
                path.display()
            ));
        }
    }
    Ok(assignments)
}
