//! Labels and column headers derived from [`ModelInfo`], shared by error messages and files.

use occupant_generated::{CoordinateKind, ModelInfo};

use crate::error::NamedValues;

/// `q{i} ({name})`: coordinate `i` in messages.
pub(crate) fn coordinate_label(info: &ModelInfo, i: usize) -> String {
    format!("q{i} ({})", info.coordinates[i].name)
}

/// Component `i` of the state x = [q; qd] in messages: `q0 (theta1)` or `qd0 (d_theta1)`.
pub fn state_label(info: &ModelInfo, i: usize) -> String {
    let nq = info.nq();
    if i < nq {
        coordinate_label(info, i)
    } else {
        let j = i - nq;
        format!("qd{j} (d_{})", info.coordinates[j].name)
    }
}

/// q with its coordinate labels.
pub(crate) fn named_coordinates(info: &ModelInfo, q: &[f64]) -> NamedValues {
    NamedValues::new(q, |i| coordinate_label(info, i))
}

/// The CSV header of the `order`-th time derivative (0, 1 or 2) of coordinate `i`:
/// `theta1 [rad]`, `d_theta1 [rad/s]`, `dd_theta1 [rad/s^2]`.
pub(crate) fn coordinate_column(info: &ModelInfo, i: usize, order: usize) -> String {
    let coordinate = &info.coordinates[i];
    let base = match coordinate.kind {
        CoordinateKind::Translation => "m",
        CoordinateKind::Rotation => "rad",
    };
    let (prefix, per_time) = match order {
        0 => ("", ""),
        1 => ("d_", "/s"),
        _ => ("dd_", "/s^2"),
    };
    format!("{prefix}{} [{base}{per_time}]", coordinate.name)
}
