//! Injury criteria on sampled signals: peak, the 3 ms criterion (a3ms) in its cumulative and
//! single-window forms, forward excursion, and conversions to g.
//!
//! Signals are slices of times (s, finite, strictly increasing) and values (finite, any unit;
//! accelerations in m/s^2 by convention), read as the piecewise-linear interpolant of the
//! samples. The criteria are computed on the signal as given: filter it first (chest
//! acceleration: CFC 180, see [`cfc_filter`](super::cfc_filter)).

use super::error::{require, Result};
use super::series::{check_series, check_span, check_values, interpolate};
use super::STANDARD_GRAVITY;

/// The window of the 3 ms criterion (s).
pub const A3MS_WINDOW: f64 = 0.003;

/// `a` (m/s^2) in units of standard gravity g = 9.80665 m/s^2.
pub fn to_g(a: f64) -> f64 {
    a / STANDARD_GRAVITY
}

/// `g` (in units of standard gravity) in m/s^2.
pub fn from_g(g: f64) -> f64 {
    g * STANDARD_GRAVITY
}

/// The largest sample of `values` (at least one, all finite), in their unit.
pub fn peak(values: &[f64]) -> Result<f64> {
    check_values("peak", values, 1)?;
    Ok(values.iter().copied().fold(f64::NEG_INFINITY, f64::max))
}

/// The forward excursion of a displacement signal `x` (m, positive forward; at least one
/// sample, all finite): the largest sample minus the first, so never negative.
pub fn forward_excursion(x: &[f64]) -> Result<f64> {
    check_values("forward excursion", x, 1)?;
    Ok(peak(x)? - x[0])
}

/// The cumulative 3 ms criterion (FMVSS 208 wording) of `values` at `times`:
/// [`cumulative_level`] with the window [`A3MS_WINDOW`].
pub fn a3ms_cumulative(times: &[f64], values: &[f64]) -> Result<f64> {
    cumulative_level(times, values, A3MS_WINDOW)
}

/// The single-window 3 ms criterion of `values` at `times`: [`single_window_level`] with the
/// window [`A3MS_WINDOW`].
pub fn a3ms_single_window(times: &[f64], values: &[f64]) -> Result<f64> {
    single_window_level(times, values, A3MS_WINDOW)
}

/// The largest level L (in the values' unit) that the piecewise-linear signal reaches or exceeds
/// for a cumulative time of at least `window` seconds: max { L : |{t : v(t) >= L}| >= window }.
/// Any number of separate intervals count together. Fails unless `window` is finite and > 0,
/// the signal valid (at least two samples) and at least `window` long.
pub fn cumulative_level(times: &[f64], values: &[f64], window: f64) -> Result<f64> {
    check_window(times, values, window, "cumulative level")?;
    let mut levels = values.to_vec();
    levels.sort_by(|a, b| b.total_cmp(a));
    levels.dedup();
    let at_or_above = |level| time_with(times, values, level, |v, l| v >= l);
    // The first level, from the top, held for the window; the lowest always is, as the span is
    // long enough (the `min` only guards against rounding in the sum of the steps).
    let k = levels
        .partition_point(|&level| at_or_above(level) < window)
        .min(levels.len() - 1);
    if k == 0 {
        return Ok(levels[0]);
    }
    let (hi, lo) = (levels[k - 1], levels[k]);
    // Between two adjacent sample values the time held is linear in the level, from the time
    // strictly above `lo` (at lo+) to the time at or above `hi`.
    let above_lo = time_with(times, values, lo, |v, l| v > l);
    if above_lo < window {
        return Ok(lo);
    }
    let held_hi = at_or_above(hi);
    Ok(lo + (hi - lo) * (above_lo - window) / (above_lo - held_hi))
}

/// The largest level (in the values' unit) that the piecewise-linear signal stays at or above
/// throughout one window of `window` seconds: max over t1 of min { v(t) : t1 <= t <= t1 + window }.
/// Fails unless `window` is finite and > 0, the signal valid (at least two samples) and at least
/// `window` long.
pub fn single_window_level(times: &[f64], values: &[f64], window: f64) -> Result<f64> {
    check_window(times, values, window, "single-window level")?;
    let (first, last) = (times[0], times[times.len() - 1] - window);
    // Window starts at which a sample enters or leaves the window; between two of them both
    // window ends move along fixed segments and the samples inside stay the same.
    let mut starts: Vec<f64> = times
        .iter()
        .flat_map(|&t| [t, t - window])
        .filter(|&s| s >= first && s <= last)
        .chain([first, last])
        .collect();
    starts.sort_by(f64::total_cmp);
    starts.dedup();
    let v = |t: f64| interpolate(times, values, t);
    let mut inside = SlidingMin::default();
    let mut best = f64::NEG_INFINITY;
    if starts.len() == 1 {
        return Ok(values.iter().copied().fold(f64::INFINITY, f64::min));
    }
    for pair in starts.windows(2) {
        let (s0, s1) = (pair[0], pair[1]);
        let mid = 0.5 * (s0 + s1);
        let lo = times.partition_point(|&t| t <= mid);
        let hi = times.partition_point(|&t| t < mid + window);
        let interior = inside.min(values, lo, hi);
        // The ends' values are linear in t1 here: the best of their minimum is at an end of the
        // interval or where the two cross.
        let (l0, l1) = (v(s0), v(s1));
        let (r0, r1) = (v(s0 + window), v(s1 + window));
        let mut ends = l0.min(r0).max(l1.min(r1));
        let (d0, d1) = (l0 - r0, l1 - r1);
        if d0 * d1 < 0.0 {
            ends = ends.max(l0 + d0 / (d0 - d1) * (l1 - l0));
        }
        best = best.max(ends.min(interior));
    }
    Ok(best)
}

fn check_window(times: &[f64], values: &[f64], window: f64, what: &'static str) -> Result<()> {
    require(
        "window",
        window,
        window.is_finite() && window > 0.0,
        "must be finite and > 0 s",
    )?;
    check_series(what, times, values, 2)?;
    check_span(what, times, window)
}

/// The time (s) during which the piecewise-linear signal satisfies `keep(v, level)`, where
/// `keep` is `>=` or `>`.
fn time_with(times: &[f64], values: &[f64], level: f64, keep: fn(f64, f64) -> bool) -> f64 {
    let mut total = 0.0;
    for i in 0..times.len() - 1 {
        let (a, b) = (values[i], values[i + 1]);
        let h = times[i + 1] - times[i];
        total += match (keep(a, level), keep(b, level)) {
            (true, true) => h,
            (false, false) => 0.0,
            (true, false) => h * (a - level) / (a - b),
            (false, true) => h * (b - level) / (b - a),
        };
    }
    total
}

/// The minimum of `values[lo..hi]` for ranges whose ends never move back (a monotonic deque of
/// indices); +infinity for an empty range.
#[derive(Default)]
struct SlidingMin {
    queue: std::collections::VecDeque<usize>,
    next: usize,
}

impl SlidingMin {
    fn min(&mut self, values: &[f64], lo: usize, hi: usize) -> f64 {
        while self.next < hi {
            while self
                .queue
                .back()
                .is_some_and(|&j| values[j] >= values[self.next])
            {
                self.queue.pop_back();
            }
            self.queue.push_back(self.next);
            self.next += 1;
        }
        while self.queue.front().is_some_and(|&j| j < lo) {
            self.queue.pop_front();
        }
        self.queue.front().map_or(f64::INFINITY, |&j| values[j])
    }
}
