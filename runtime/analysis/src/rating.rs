//! The objective rating of ISO/TS 18571:2014 (road vehicles, objective rating metric for
//! non-ambiguous signals): how well a comparison signal (a model's response, an estimate)
//! matches a reference signal (a test, the truth) on one time grid, as four scores in [0, 1]
//! and their weighted sum, the overall rating, with its grade.
//!
//! With T the reference and C the comparison at the N samples of the evaluation interval:
//!
//! - **Corridor** Z: the mean over the samples of 1 inside the inner corridor
//!   |C - T| < a0 T_norm, 0 outside the outer corridor |C - T| > b0 T_norm, and
//!   ((b0 T_norm - |C - T|) / ((b0 - a0) T_norm))^kz between them; T_norm = max |T|.
//! - **Phase** E_P: C is shifted against T by whole samples, up to eps_P N either way, to the
//!   shift n that maximizes the (Pearson) cross-correlation of the overlapping parts; both are
//!   truncated to that overlap of N - |n| samples for the magnitude and slope scores. A later
//!   comparison (moved earlier to match) is tried before an earlier one at each shift, and a
//!   shift replaces the best so far only when its correlation is strictly greater, so the
//!   smallest shift wins ties. E_P = ((eps_P N - |n|) / (eps_P N))^kP, 1 for n = 0 and 0 for
//!   |n| >= eps_P N.
//! - **Magnitude** E_M (EEARTH): the shifted signals are aligned by dynamic time warping (squared
//!   differences, steps (1, 0), (0, 1), (1, 1) of unit weight, a Sakoe-Chiba band of half-width
//!   ceil(w N') - 1 samples for N' = N - |n|); the magnitude error is
//!   e_M = sum |C_w - T_w| / sum |T_w| over the warping path, E_M = ((eps_M - e_M) / eps_M)^kM,
//!   0 beyond eps_M.
//! - **Slope** E_S: the derivatives of the shifted signals by central differences (one-sided at
//!   the ends), smoothed by a centred moving average over 9 samples that narrows to 7, 5, 3 and
//!   1 at the ends; e_S = sum |C' - T'| / sum |T'|, E_S = ((eps_S - e_S) / eps_S)^kS, 0 beyond
//!   eps_S.
//! - **Overall** R = w_Z Z + w_P E_P + w_M E_M + w_S E_S, graded excellent (R > 0.94), good
//!   (> 0.8), fair (> 0.58) or poor.
//!
//! The standard asks for signals sampled at 10 kHz over the evaluation interval (the 9-sample
//! smoothing of the slope is 0.9 ms there); [`rating`] takes any uniform grid and rates the
//! samples it is given, so the caller cuts and resamples. The details the standard leaves to
//! the implementation (the warping band's width in samples, the order of the shifts, the end
//! windows of the smoothing) follow the `objective_rating_metrics` package of VSI TU Graz, the
//! test oracle (`tests/data/iso18571/README.md`).

use std::fmt;

use crate::crash::{check_series, require, uniform_step, CrashError};

/// Samples of the moving average that smooths the derivatives for the slope score.
const SLOPE_SMOOTHING: usize = 9;

/// The parameters of the rating; [`Default`] gives the values ISO/TS 18571:2014 prescribes.
#[derive(Debug, Clone, PartialEq)]
pub struct RatingSettings {
    /// a0: the inner corridor's half-width as a fraction of max |reference| (default 0.05).
    pub inner_corridor: f64,
    /// b0: the outer corridor's half-width as a fraction of max |reference| (default 0.5).
    pub outer_corridor: f64,
    /// kz: the exponent of the corridor score between the corridors (default 2).
    pub corridor_exponent: u32,
    /// eps_P: the largest phase shift as a fraction of the interval's samples (default 0.2).
    pub max_phase_shift: f64,
    /// kP: the exponent of the phase score (default 1).
    pub phase_exponent: u32,
    /// eps_M: the magnitude error at which the magnitude score reaches 0 (default 0.5).
    pub magnitude_limit: f64,
    /// kM: the exponent of the magnitude score (default 1).
    pub magnitude_exponent: u32,
    /// eps_S: the slope error at which the slope score reaches 0 (default 2.0).
    pub slope_limit: f64,
    /// kS: the exponent of the slope score (default 1).
    pub slope_exponent: u32,
    /// The Sakoe-Chiba band of the dynamic time warping as a fraction of the shifted signals'
    /// samples (default 0.1).
    pub warping_window: f64,
    /// w_Z: the corridor score's weight in the overall rating (default 0.4).
    pub corridor_weight: f64,
    /// w_P: the phase score's weight (default 0.2).
    pub phase_weight: f64,
    /// w_M: the magnitude score's weight (default 0.2).
    pub magnitude_weight: f64,
    /// w_S: the slope score's weight (default 0.2).
    pub slope_weight: f64,
}

impl Default for RatingSettings {
    /// ISO/TS 18571:2014's values (all dimensionless): corridors a0 0.05 and b0 0.5 of max
    /// |reference| with kz 2; phase shift up to eps_P 0.2 of the samples with kP 1; eps_M 0.5
    /// with kM 1; eps_S 2.0 with kS 1; the warping band 0.1 of the samples; weights w_Z 0.4,
    /// w_P, w_M and w_S 0.2 each.
    fn default() -> Self {
        Self {
            inner_corridor: 0.05,
            outer_corridor: 0.5,
            corridor_exponent: 2,
            max_phase_shift: 0.2,
            phase_exponent: 1,
            magnitude_limit: 0.5,
            magnitude_exponent: 1,
            slope_limit: 2.0,
            slope_exponent: 1,
            warping_window: 0.1,
            corridor_weight: 0.4,
            phase_weight: 0.2,
            magnitude_weight: 0.2,
            slope_weight: 0.2,
        }
    }
}

impl RatingSettings {
    /// `Ok` when every parameter is in its range: 0 < a0 < b0, 0 < eps_P < 1, eps_M and eps_S
    /// positive, 0 < w <= 1, exponents at least 1, weights non-negative with sum 1 (to 1e-9).
    pub fn validate(&self) -> Result<(), RatingError> {
        let positive = |name, value: f64| require(name, value, value > 0.0, "must be positive");
        positive("inner corridor a0", self.inner_corridor)?;
        require(
            "outer corridor b0",
            self.outer_corridor,
            self.outer_corridor > self.inner_corridor && self.outer_corridor.is_finite(),
            "must be finite and exceed the inner corridor a0",
        )?;
        require(
            "max phase shift eps_P",
            self.max_phase_shift,
            self.max_phase_shift > 0.0 && self.max_phase_shift < 1.0,
            "must lie in (0, 1)",
        )?;
        for (name, limit) in [
            ("magnitude limit eps_M", self.magnitude_limit),
            ("slope limit eps_S", self.slope_limit),
        ] {
            require(
                name,
                limit,
                limit > 0.0 && limit.is_finite(),
                "must be positive and finite",
            )?;
        }
        require(
            "warping window",
            self.warping_window,
            self.warping_window > 0.0 && self.warping_window <= 1.0,
            "must lie in (0, 1]",
        )?;
        for (name, exponent) in [
            ("corridor exponent kz", self.corridor_exponent),
            ("phase exponent kP", self.phase_exponent),
            ("magnitude exponent kM", self.magnitude_exponent),
            ("slope exponent kS", self.slope_exponent),
        ] {
            require(
                name,
                f64::from(exponent),
                exponent >= 1,
                "must be at least 1",
            )?;
        }
        let weights = self.weights();
        for (name, weight) in ["corridor", "phase", "magnitude", "slope"]
            .into_iter()
            .zip(weights)
        {
            require(
                name,
                weight,
                (0.0..=1.0).contains(&weight),
                "weight must lie in [0, 1]",
            )?;
        }
        let sum: f64 = weights.iter().sum();
        require(
            "sum of the weights",
            sum,
            (sum - 1.0).abs() <= 1e-9,
            "must be 1",
        )?;
        Ok(())
    }

    /// The weights of the corridor, phase, magnitude and slope scores, in that order.
    fn weights(&self) -> [f64; 4] {
        [
            self.corridor_weight,
            self.phase_weight,
            self.magnitude_weight,
            self.slope_weight,
        ]
    }

    /// The largest phase shift (samples) over an interval of `samples`: floor(eps_P N).
    fn max_shift(&self, samples: usize) -> usize {
        (self.max_phase_shift * samples as f64).floor() as usize
    }

    /// The fewest samples the rating needs (11 at eps_P = 0.2): the shifted signals must keep
    /// the 9 samples of the slope's smoothing however far the phase search shifts them. For
    /// validated settings (eps_P < 1), so that the search ends.
    fn min_samples(&self) -> usize {
        (SLOPE_SMOOTHING..)
            .find(|&n| n - self.max_shift(n) >= SLOPE_SMOOTHING)
            .unwrap_or(usize::MAX)
    }
}

/// The grade of an overall rating R, by the bands of ISO/TS 18571.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Grade {
    /// R <= 0.58.
    Poor,
    /// 0.58 < R <= 0.8.
    Fair,
    /// 0.8 < R <= 0.94.
    Good,
    /// R > 0.94.
    Excellent,
}

impl Grade {
    /// The grade of the overall rating `overall`.
    pub fn of(overall: f64) -> Self {
        if overall > 0.94 {
            Self::Excellent
        } else if overall > 0.8 {
            Self::Good
        } else if overall > 0.58 {
            Self::Fair
        } else {
            Self::Poor
        }
    }
}

impl fmt::Display for Grade {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::Excellent => "excellent",
            Self::Good => "good",
            Self::Fair => "fair",
            Self::Poor => "poor",
        })
    }
}

/// The rating of a comparison signal against a reference signal. Scores are in [0, 1], 1 for
/// a perfect match.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rating {
    /// Z, the corridor score.
    pub corridor: f64,
    /// E_P, the phase score.
    pub phase: f64,
    /// E_M, the magnitude score.
    pub magnitude: f64,
    /// E_S, the slope score.
    pub slope: f64,
    /// R, the weighted sum of the four scores.
    pub overall: f64,
    /// The grade of R.
    pub grade: Grade,
    /// The phase shift (s) that best correlates the signals, positive when the comparison lags
    /// the reference (its samples were moved earlier to match).
    pub time_shift: f64,
    /// e_M, the magnitude error of the warped signals relative to the reference (1).
    pub magnitude_error: f64,
    /// e_S, the error of the smoothed slopes relative to the reference's (1).
    pub slope_error: f64,
}

/// Why two signals cannot be rated.
#[derive(Debug)]
pub enum RatingError {
    /// A setting out of its range, or a malformed signal: lengths that differ, too few
    /// samples, a value that is not finite, times that do not increase uniformly.
    Input(CrashError),
    /// The reference is zero throughout: it spans no corridor.
    ZeroReference,
    /// The reference is zero throughout what the phase shift kept of it (`what` =
    /// "reference"), or its smoothed slope is (`what` = "reference slope"), so the magnitude or
    /// slope error, relative to it, is undefined.
    ZeroAfterShift { what: &'static str },
}

impl fmt::Display for RatingError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Input(error) => write!(f, "ISO/TS 18571 rating: {error}"),
            Self::ZeroReference => f.write_str(
                "ISO/TS 18571 rating: the reference is zero throughout, so it spans no corridor",
            ),
            Self::ZeroAfterShift { what } => write!(
                f,
                "ISO/TS 18571 rating: the {what} is zero throughout the phase-shifted interval, \
                 so the error relative to it is undefined"
            ),
        }
    }
}

impl std::error::Error for RatingError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Input(error) => Some(error),
            _ => None,
        }
    }
}

impl From<CrashError> for RatingError {
    fn from(error: CrashError) -> Self {
        Self::Input(error)
    }
}

/// The ISO/TS 18571 rating of `comparison` against `reference`, both sampled at
/// `reference_times` (s, uniform; 10 kHz for the standard's rating), in the same unit. The
/// signals need enough samples for the shifted ones to keep the 9 of the slope's smoothing (11
/// at the default eps_P). The time warping's table takes about 2 w N^2 cells of one byte
/// (w the band; 0.45 MB for 150 ms at 10 kHz) and the phase search about 4 eps_P N^2 products.
pub fn rating(
    reference_times: &[f64],
    reference: &[f64],
    comparison: &[f64],
    settings: &RatingSettings,
) -> Result<Rating, RatingError> {
    settings.validate()?;
    let needed = settings.min_samples();
    check_series("reference", reference_times, reference, needed)?;
    check_series("comparison", reference_times, comparison, needed)?;
    let step = uniform_step("reference", reference_times)?;

    let corridor = corridor_score(reference, comparison, settings)?;
    let n = reference.len();
    let max_shift = settings.max_shift(n);
    let shift = phase_shift(reference, comparison, max_shift);
    let phase = decay(
        shift.unsigned_abs() as f64,
        settings.max_phase_shift * n as f64,
        settings.phase_exponent,
    );
    let (shifted_reference, shifted_comparison) = shifted(reference, comparison, shift);
    let magnitude_error = warped_error(
        shifted_reference,
        shifted_comparison,
        settings.warping_window,
    )?;
    let magnitude = decay(
        magnitude_error,
        settings.magnitude_limit,
        settings.magnitude_exponent,
    );
    let slope_error = relative_l1(
        &smoothed_slope(shifted_reference, step),
        &smoothed_slope(shifted_comparison, step),
        "reference slope",
    )?;
    let slope = decay(slope_error, settings.slope_limit, settings.slope_exponent);

    let overall = settings
        .weights()
        .iter()
        .zip([corridor, phase, magnitude, slope])
        .map(|(w, s)| w * s)
        .sum();
    Ok(Rating {
        corridor,
        phase,
        magnitude,
        slope,
        overall,
        grade: Grade::of(overall),
        time_shift: shift as f64 * step,
        magnitude_error,
        slope_error,
    })
}

/// The score of an error `error` >= 0 that reaches 0 at `limit`: ((limit - error) / limit)^k,
/// 1 at no error, 0 from `limit` on (the phase, magnitude and slope scores).
fn decay(error: f64, limit: f64, exponent: u32) -> f64 {
    if error >= limit {
        0.0
    } else {
        ((limit - error) / limit).powi(exponent as i32)
    }
}

/// Z: the mean over the samples of the corridor score of each (see the module's doc).
fn corridor_score(
    reference: &[f64],
    comparison: &[f64],
    settings: &RatingSettings,
) -> Result<f64, RatingError> {
    let norm = reference.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    if norm == 0.0 {
        return Err(RatingError::ZeroReference);
    }
    let inner = settings.inner_corridor * norm;
    let outer = settings.outer_corridor * norm;
    let sum: f64 = reference
        .iter()
        .zip(comparison)
        .map(|(t, c)| {
            let deviation = (c - t).abs();
            if deviation < inner {
                1.0
            } else if deviation > outer {
                0.0
            } else {
                ((outer - deviation) / (outer - inner)).powi(settings.corridor_exponent as i32)
            }
        })
        .sum();
    Ok(sum / reference.len() as f64)
}

/// The overlapping parts of `reference` and `comparison` when the comparison is shifted by
/// `shift` samples: for a positive shift (comparison late), comparison[shift..] pairs with
/// reference[..N - shift]; for a negative one, comparison[..N - |shift|] with
/// reference[|shift|..].
fn shifted<'a>(
    reference: &'a [f64],
    comparison: &'a [f64],
    shift: isize,
) -> (&'a [f64], &'a [f64]) {
    let n = reference.len();
    let m = shift.unsigned_abs();
    if shift >= 0 {
        (&reference[..n - m], &comparison[m..])
    } else {
        (&reference[m..], &comparison[..n - m])
    }
}

/// The shift (samples, positive when the comparison lags) within +-`max_shift` that maximizes
/// the cross-correlation of the overlapping parts; at each |shift| the lagging case is tried
/// first and only a strictly greater correlation replaces the best, so ties go to the smaller
/// shift. Shifts whose correlation is undefined (a constant part) never win; 0 when none is
/// defined.
fn phase_shift(reference: &[f64], comparison: &[f64], max_shift: usize) -> isize {
    let mut best = (0, correlation(reference, comparison));
    for m in 1..=max_shift as isize {
        for shift in [m, -m] {
            let (r, c) = shifted(reference, comparison, shift);
            if let Some(rho) = correlation(r, c) {
                if best.1.is_none_or(|b| rho > b) {
                    best = (shift, Some(rho));
                }
            }
        }
    }
    best.0
}

/// Pearson's correlation coefficient of `a` and `b` (equal lengths), clamped to [-1, 1];
/// `None` when either is constant.
fn correlation(a: &[f64], b: &[f64]) -> Option<f64> {
    let n = a.len() as f64;
    let mean_a = a.iter().sum::<f64>() / n;
    let mean_b = b.iter().sum::<f64>() / n;
    let (mut ab, mut aa, mut bb) = (0.0, 0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        let (dx, dy) = (x - mean_a, y - mean_b);
        ab += dx * dy;
        aa += dx * dx;
        bb += dy * dy;
    }
    (aa > 0.0 && bb > 0.0).then(|| (ab / aa.sqrt() / bb.sqrt()).clamp(-1.0, 1.0))
}

/// The step into a cell of the warping's cost table, in the order ties are broken.
#[derive(Clone, Copy)]
enum Step {
    /// From the cell of the previous comparison sample, same reference sample.
    Comparison,
    /// From the cell of the previous reference sample, same comparison sample.
    Reference,
    /// From the cell of both previous samples.
    Both,
}

/// e_M: the L1 distance of the signals aligned by dynamic time warping over the L1 norm of the
/// aligned reference ([`relative_l1`] over the warping path). The cumulative cost of cell (i, j) (comparison sample i, reference
/// sample j, |i - j| within the band) is (C_i - T_j)^2 plus the least of its three
/// predecessors', the first of [`Step`]'s order on ties; the path is traced back from the last
/// cell. The table keeps one step per cell of the band (bytes) and two rows of costs.
fn warped_error(reference: &[f64], comparison: &[f64], window: f64) -> Result<f64, RatingError> {
    let n = reference.len();
    let band = ((window * n as f64).ceil() as usize).saturating_sub(1);
    let width = 2 * band + 1;
    // Row i holds the cells j = i - band + k for k in 0..width, at index i * width + k.
    let mut steps = vec![Step::Both; n * width];
    let mut previous = vec![f64::INFINITY; width];
    let mut current = vec![f64::INFINITY; width];
    for (i, c) in comparison.iter().enumerate() {
        current.fill(f64::INFINITY);
        for k in 0..width {
            let Some(j) = (i + k).checked_sub(band).filter(|&j| j < n) else {
                continue;
            };
            let cost = (c - reference[j]) * (c - reference[j]);
            if i == 0 && j == 0 {
                current[k] = cost;
                continue;
            }
            // Cell (i - 1, j) sits at k + 1 of the previous row, (i, j - 1) at k - 1 of this
            // one, (i - 1, j - 1) at k of the previous row.
            let up = if i > 0 && k + 1 < width {
                previous[k + 1]
            } else {
                f64::INFINITY
            };
            let left = if j > 0 && k > 0 {
                current[k - 1]
            } else {
                f64::INFINITY
            };
            let diagonal = if i > 0 && j > 0 {
                previous[k]
            } else {
                f64::INFINITY
            };
            let mut best = (up, Step::Comparison);
            for candidate in [(left, Step::Reference), (diagonal, Step::Both)] {
                if candidate.0 < best.0 {
                    best = candidate;
                }
            }
            current[k] = best.0 + cost;
            steps[i * width + k] = best.1;
        }
        std::mem::swap(&mut previous, &mut current);
    }
    let (mut i, mut j) = (n - 1, n - 1);
    let (mut warped_reference, mut warped_comparison) = (Vec::new(), Vec::new());
    loop {
        warped_reference.push(reference[j]);
        warped_comparison.push(comparison[i]);
        if i == 0 && j == 0 {
            break;
        }
        match steps[i * width + j + band - i] {
            Step::Comparison => i -= 1,
            Step::Reference => j -= 1,
            Step::Both => {
                i -= 1;
                j -= 1;
            }
        }
    }
    relative_l1(&warped_reference, &warped_comparison, "reference")
}

/// The derivative of `values` (per s, sampled every `step` s) by central differences, one-sided
/// at the two ends, smoothed by a centred moving average over [`SLOPE_SMOOTHING`] samples whose
/// window narrows symmetrically near the ends (to 7, 5, 3 and 1 samples).
fn smoothed_slope(values: &[f64], step: f64) -> Vec<f64> {
    let n = values.len();
    let derivative: Vec<f64> = (0..n)
        .map(|k| {
            let (before, after) = (k.saturating_sub(1), (k + 1).min(n - 1));
            (values[after] - values[before]) / ((after - before) as f64 * step)
        })
        .collect();
    (0..n)
        .map(|k| {
            let half = (SLOPE_SMOOTHING / 2).min(k).min(n - 1 - k);
            let window = &derivative[k - half..=k + half];
            window.iter().sum::<f64>() / window.len() as f64
        })
        .collect()
}

/// sum |comparison - reference| / sum |reference|; [`RatingError::ZeroAfterShift`] naming
/// `what` when the reference is zero throughout.
fn relative_l1(
    reference: &[f64],
    comparison: &[f64],
    what: &'static str,
) -> Result<f64, RatingError> {
    let norm: f64 = reference.iter().map(|v| v.abs()).sum();
    if norm == 0.0 {
        return Err(RatingError::ZeroAfterShift { what });
    }
    let difference: f64 = reference
        .iter()
        .zip(comparison)
        .map(|(t, c)| (c - t).abs())
        .sum();
    Ok(difference / norm)
}
