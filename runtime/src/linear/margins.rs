//! Gain and phase margins of a SISO loop L(s) under negative feedback, from its frequency
//! response on a grid refined by bisection. Frequencies in Hz, margins in degrees and dB.

use nalgebra::Complex;

/// Relative width (of the frequency, Hz) to which each crossover is refined.
const RELATIVE_TOLERANCE: f64 = 1e-10;

/// Largest angle (rad) between L and the negative real axis at an accepted phase crossover:
/// refinement leaves about |d phase / d ln f| * 1e-10, and sign changes of Im L through a pole or
/// a zero on the imaginary axis, or across the positive real axis, stay far above it.
const PHASE_CROSSOVER_ANGLE: f64 = 1e-6;

/// Gain and phase margins of a SISO loop L(s) for negative feedback. With several crossovers,
/// `crossover_hz` is the lowest gain crossover (the bandwidth), `phase_margin_deg` the phase
/// margin of smallest magnitude over all gain crossovers, and `gain_margin_db` the gain margin of
/// smallest magnitude over all phase crossovers, at `phase_crossover_hz`: the smallest change of
/// phase or gain (up or down) that puts L through -1. Their signs alone do not decide closed-loop
/// stability when there are several crossovers (count encirclements). `None` where the grid
/// holds no such crossover.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopMargins {
    /// Lowest frequency (Hz) with |L| = 1.
    pub crossover_hz: Option<f64>,
    /// 180 + arg L (degrees, in (-180, 180]) of smallest magnitude over the gain crossovers.
    pub phase_margin_deg: Option<f64>,
    /// Frequency (Hz) of the phase crossover (arg L = -180 mod 360) that gives `gain_margin_db`.
    pub phase_crossover_hz: Option<f64>,
    /// -20 log10 |L| (dB) of smallest magnitude over the phase crossovers; negative if |L| > 1
    /// there (a gain reduction by that much reaches -1).
    pub gain_margin_db: Option<f64>,
}

/// Margins of the loop `loop_fn`: frequency (Hz) -> L(j 2 pi f), scanned on `grid` (Hz,
/// increasing) for sign changes of ln |L| (gain crossovers) and of Im L where L ends on the
/// negative real axis (phase crossovers), each refined by bisection to 1e-10 relative.
/// Crossovers between grid points closer than the grid resolves (an even number of sign
/// changes) are missed: the grid must resolve resonances.
pub fn loop_margins(loop_fn: impl Fn(f64) -> Complex<f64>, grid: &[f64]) -> LoopMargins {
    let samples: Vec<Complex<f64>> = grid.iter().map(|&f| loop_fn(f)).collect();
    let log_gain = |l: Complex<f64>| l.norm().ln();
    let imaginary = |l: Complex<f64>| l.im;
    let gain_crossovers = crossings(&loop_fn, grid, &samples, log_gain);
    let phase_margin = smallest(
        gain_crossovers
            .iter()
            .map(|&f| (f, phase_margin_deg(loop_fn(f)))),
    );
    let gain_margin = smallest(
        crossings(&loop_fn, grid, &samples, imaginary)
            .into_iter()
            .map(|f| (f, loop_fn(f)))
            .filter(|&(_, l)| on_negative_real_axis(l))
            .map(|(f, l)| (f, -20.0 * l.norm().log10())),
    );
    LoopMargins {
        crossover_hz: gain_crossovers.first().copied(),
        phase_margin_deg: phase_margin.map(|(_, margin)| margin),
        phase_crossover_hz: gain_margin.map(|(f, _)| f),
        gain_margin_db: gain_margin.map(|(_, margin)| margin),
    }
}

/// 180 + arg L in degrees, wrapped to (-180, 180]: the phase margin at a gain crossover.
fn phase_margin_deg(l: Complex<f64>) -> f64 {
    (-l).arg().to_degrees()
}

/// Whether L lies on the negative real axis to within [`PHASE_CROSSOVER_ANGLE`].
fn on_negative_real_axis(l: Complex<f64>) -> bool {
    l.re < 0.0 && l.im.abs() <= PHASE_CROSSOVER_ANGLE * -l.re
}

/// The (frequency, margin) pair whose margin has the smallest magnitude, if any.
fn smallest(pairs: impl Iterator<Item = (f64, f64)>) -> Option<(f64, f64)> {
    pairs.min_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
}

/// Frequencies (Hz, increasing) where `g(L(f))` changes sign along `grid` (with `samples` =
/// L on the grid): grid points where it is exactly zero, and roots refined by bisection inside
/// each interval whose ends have strictly opposite signs.
fn crossings(
    loop_fn: &impl Fn(f64) -> Complex<f64>,
    grid: &[f64],
    samples: &[Complex<f64>],
    g: impl Fn(Complex<f64>) -> f64,
) -> Vec<f64> {
    let values: Vec<f64> = samples.iter().map(|&l| g(l)).collect();
    let mut roots = Vec::new();
    for k in 0..grid.len() {
        if values[k] == 0.0 {
            roots.push(grid[k]);
        } else if k + 1 < grid.len() && values[k] * values[k + 1] < 0.0 {
            roots.push(bisect(|f| g(loop_fn(f)), grid[k], grid[k + 1], values[k]));
        }
    }
    roots
}

/// A root of `h` in [lo, hi] (Hz) given h(lo) = `h_lo` of the opposite sign to h(hi), halving
/// the bracket until its width is at most [`RELATIVE_TOLERANCE`] of its upper end.
fn bisect(h: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64, h_lo: f64) -> f64 {
    loop {
        let mid = 0.5 * (lo + hi);
        if hi - lo <= RELATIVE_TOLERANCE * hi.abs() || mid == lo || mid == hi {
            return mid;
        }
        let h_mid = h(mid);
        if h_mid == 0.0 {
            return mid;
        }
        if (h_mid < 0.0) == (h_lo < 0.0) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
}
