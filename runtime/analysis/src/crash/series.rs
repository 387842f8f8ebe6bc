//! Checks on sampled signals given as slices, and linear interpolation between their samples.

use super::error::{CrashError, Result, SeriesProblem};

/// Largest relative deviation of a time step from the mean step that still counts as uniform
/// sampling (1 %: it admits times written with few digits, e.g. 0.1 ms steps to 1e-6 s).
pub const UNIFORM_STEP_TOLERANCE: f64 = 0.01;

fn fail(what: &'static str, problem: SeriesProblem) -> CrashError {
    CrashError::Series { what, problem }
}

/// `Ok` when `values` has at least `needed` entries, all finite.
pub(crate) fn check_values(what: &'static str, values: &[f64], needed: usize) -> Result<()> {
    if values.len() < needed {
        return Err(fail(
            what,
            SeriesProblem::TooFewSamples {
                found: values.len(),
                needed,
            },
        ));
    }
    finite(what, "value", values)
}

/// `Ok` when `times` (s) and `values` have the same length of at least `needed`, all finite,
/// with strictly increasing times.
pub(crate) fn check_series(
    what: &'static str,
    times: &[f64],
    values: &[f64],
    needed: usize,
) -> Result<()> {
    if times.len() != values.len() {
        return Err(fail(
            what,
            SeriesProblem::LengthMismatch {
                times: times.len(),
                values: values.len(),
            },
        ));
    }
    check_values(what, values, needed)?;
    finite(what, "time", times)?;
    for (index, pair) in times.windows(2).enumerate() {
        if pair[1] <= pair[0] {
            return Err(fail(
                what,
                SeriesProblem::NonIncreasingTime {
                    index: index + 1,
                    previous: pair[0],
                    time: pair[1],
                },
            ));
        }
    }
    Ok(())
}

/// The mean time step (s) of strictly increasing `times` (at least two) when every step lies
/// within [`UNIFORM_STEP_TOLERANCE`] of the median step (the median, so that the one odd step
/// is the one reported).
pub(crate) fn uniform_step(what: &'static str, times: &[f64]) -> Result<f64> {
    let n = times.len();
    let mut steps: Vec<f64> = times.windows(2).map(|w| w[1] - w[0]).collect();
    steps.sort_by(f64::total_cmp);
    let median_step = steps[(n - 1) / 2];
    for (index, pair) in times.windows(2).enumerate() {
        let step = pair[1] - pair[0];
        if (step - median_step).abs() > UNIFORM_STEP_TOLERANCE * median_step {
            return Err(fail(
                what,
                SeriesProblem::NonUniformStep {
                    index: index + 1,
                    step,
                    median_step,
                },
            ));
        }
    }
    Ok((times[n - 1] - times[0]) / (n - 1) as f64)
}

/// `Ok` when the signal spans at least `needed` seconds.
pub(crate) fn check_span(what: &'static str, times: &[f64], needed: f64) -> Result<()> {
    let span = times[times.len() - 1] - times[0];
    if span < needed {
        return Err(fail(what, SeriesProblem::TooShort { span, needed }));
    }
    Ok(())
}

fn finite(what: &'static str, array: &'static str, values: &[f64]) -> Result<()> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(fail(
            what,
            SeriesProblem::NonFinite {
                array,
                index,
                value: values[index],
            },
        )),
        None => Ok(()),
    }
}

/// The piecewise-linear interpolant of (`times`, `values`) at `t`, held at the end values
/// outside the table. `times` strictly increasing, at least one entry.
pub(crate) fn interpolate(times: &[f64], values: &[f64], t: f64) -> f64 {
    let last = times.len() - 1;
    if t <= times[0] {
        return values[0];
    }
    if t >= times[last] {
        return values[last];
    }
    let j = times.partition_point(|&ti| ti <= t);
    let i = j - 1;
    values[i] + (t - times[i]) / (times[j] - times[i]) * (values[j] - values[i])
}
