//! Option values checked before a command runs or writes anything, each error naming the option.

/// Refuses `value` of `option` unless it is finite, positive and at most `max` (`unit` for the
/// message).
pub fn positive(option: &str, value: f64, max: f64, unit: &str) -> Result<(), String> {
    if value > 0.0 && value <= max && value.is_finite() {
        return Ok(());
    }
    Err(format!(
        "{option} {}: must be positive and finite{}",
        readable(value),
        bound(max, unit)
    ))
}

/// Refuses `value` of `option` unless it is finite, not negative and at most `max`.
pub fn non_negative(option: &str, value: f64, max: f64, unit: &str) -> Result<(), String> {
    if value >= 0.0 && value <= max && value.is_finite() {
        return Ok(());
    }
    Err(format!(
        "{option} {}: must be finite and >= 0{}",
        readable(value),
        bound(max, unit)
    ))
}

use occupant_runtime::readable;

fn bound(max: f64, unit: &str) -> String {
    let max_text = readable(max);
    match (max < f64::MAX, unit.is_empty()) {
        (true, true) => format!(", at most {max_text}"),
        (true, false) => format!(", at most {max_text} {unit}"),
        (false, true) => String::new(),
        (false, false) => format!(" ({unit})"),
    }
}
