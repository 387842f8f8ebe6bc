//! The reference chest deceleration a_ref(t) of van der Laan et al. (ACC 2007, Sec. II-B, after
//! Hesseling 2004): the chest deceleration with the lowest peak such that the chest does not
//! reach the vehicle interior and moves with the vehicle again at the end of the crash.
//!
//! # Construction
//!
//! Work along the vehicle's forward axis in inertial space. The vehicle decelerates by the
//! pulse w(t) (m/s^2, positive in a frontal crash; see [`Pulse`]), the chest by a_ref(t). Both
//! start at the same speed v0: the occupant sits at rest relative to the vehicle. The chest's
//! velocity and position relative to the vehicle, forward positive, are then
//!
//! ```text
//! v(t) = ∫ (w - a_ref) dt,        s(t) = ∫ v dt,        v(t0) = s(t0) = 0,
//! ```
//!
//! whatever v0 is. The constraints are
//!
//! 1. the chest never reaches the interior: s(t) <= s_avail, the available travel (default
//!    [`DEFAULT_AVAILABLE_TRAVEL`] = 0.30 m, chest to steering wheel or dashboard; approx., a
//!    typical driver's clearance, configurable in [`ReferenceSettings`]);
//! 2. the chest cannot move rearward relative to the vehicle, into the seat back: v(t) >= 0;
//! 3. at the end of the crash the chest moves with the vehicle again: v = 0.
//!
//! and the objective is the smallest peak of a_ref.
//!
//! **The policy for a given bound A.** Among decelerations a_ref <= A that respect v >= 0, the
//! one that keeps v lowest at every instant is
//!
//! ```text
//! a_ref(t) = A       while v(t) > 0 or w(t) > A        (plateau)
//! a_ref(t) = w(t)    otherwise, i.e. while v = 0 and w <= A   (riding down with the vehicle)
//! ```
//!
//! Proof: any admissible a_ref has v' = w - a_ref >= w - A. On an interval (t1, t) on which the
//! policy's v_A stays positive, starting from v_A(t1) = 0, v_A(t) = ∫ (w - A) <= v(t) - v(t1)
//! <= v(t); elsewhere v_A = 0 <= v. So v_A <= v pointwise, hence also s_A <= s pointwise, and s is
//! non-decreasing because v >= 0: its maximum is its final value. The policy's a_ref never
//! exceeds A, and reaches A as soon as the pulse does.
//!
//! **The optimal A.** v_A, and with it the final excursion S(A), is non-increasing and
//! continuous in A (the comparison above, applied to two bounds). S(0) is unbounded for a pulse
//! with Δv > 0 (the chest never slows down), and S(max w) = 0 (the chest rides down with the
//! vehicle throughout). So the smallest peak is the A with S(A) = s_avail, found by bisection on
//! [0, max w]. Any deceleration with a lower peak P < A would, by the comparison with the
//! policy for P, travel at least S(P) > s_avail.
//!
//! For a pulse whose deceleration rises above A once and then stays below it, as the frontal
//! pulses here do, the result has three phases, as in Hesseling's construction:
//! a_ref = min(w, A) = w while the vehicle decelerates less than A (the chest rides down with
//! the vehicle), then the plateau A from the time w first exceeds A until the chest's velocity
//! equals the vehicle's again, then w (the chest moves with the vehicle). A pulse that rises
//! above A again later gives further plateaus; all are reported.
//!
//! If the plateau outlasts the pulse (a short, severe pulse), the chest is still moving
//! forward when the vehicle has stopped; a_ref stays at A until it has stopped too, so the
//! crash ends, for the occupant, at [`ReferenceDeceleration::end`], later than the pulse.
//! Constraint 3 then holds at that later end. Closed form for a constant pulse W0 on [0, T]
//! (Δv = W0 T): the plateau starts at 0, the chest stops at Δv / A and travels
//! Δv^2 / (2 A) while the vehicle travels Δv T / 2, so A = Δv^2 / (2 s_avail + Δv T) when that
//! is below W0 (otherwise the plateau ends before T and A depends on s_avail differently).
//!
//! # Numerics
//!
//! The pulse is read on a grid of step at most `grid_step` (default 0.1 ms): each interval of a
//! tabulated pulse is divided evenly, so every table row is a grid point and the grid's
//! piecewise-linear pulse *is* the table's; analytic shapes are sampled uniformly. Within a
//! grid cell w is linear, so v is quadratic and s cubic in time, and the policy is propagated in
//! closed form: the switch to the plateau where w crosses A and the return where v reaches 0
//! are roots found exactly inside the cell. After the pulse ends w = 0, so a plateau still
//! running ends Δv_rel / A later with v^2 / (2 A) more travel. The bisection stops when the
//! bracket is 1e-12 of max w wide and returns its upper, feasible end: the excursion is at most
//! s_avail and equal to it to about 1e-12 relative.

use super::error::{require, Result};
use super::pulse::Pulse;

/// The default available travel (m) of the chest before it reaches the interior (steering
/// wheel, dashboard). approx.: a typical driver's chest-to-wheel clearance, to be set per
/// vehicle.
pub const DEFAULT_AVAILABLE_TRAVEL: f64 = 0.30;

/// The default largest step (s) of the grid on which the reference is built and tabulated.
pub const DEFAULT_GRID_STEP: f64 = 1e-4;

/// The bisection stops when its bracket on A is this fraction of the pulse's peak wide.
const BISECTION_TOLERANCE: f64 = 1e-12;

/// More plateau switches than this within one grid cell can only be rounding.
const MAX_SWITCHES_PER_CELL: usize = 8;

/// How the reference is built.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceSettings {
    /// Available forward travel s_avail (m, finite, > 0) of the chest relative to the vehicle.
    pub available_travel: f64,
    /// Largest grid step (s, finite, > 0).
    pub grid_step: f64,
    /// Read "the end of the crash" as the end of the pulse: the chest must move with the
    /// vehicle again by then, so no plateau may outlast the pulse. This can only raise A, and
    /// the excursion may then stay below s_avail. On by default, the paper's reading: the chest
    /// is at rest relative to the vehicle when the crash (the pulse) is over. Off, the crash
    /// ends for the occupant whenever its chest has stopped (see the module documentation).
    pub stop_by_pulse_end: bool,
}

impl Default for ReferenceSettings {
    /// s_avail = [`DEFAULT_AVAILABLE_TRAVEL`] (0.30 m), grid step [`DEFAULT_GRID_STEP`] (1e-4
    /// s), the chest stopped relative to the vehicle by the end of the pulse
    /// (`stop_by_pulse_end` true).
    fn default() -> Self {
        Self {
            available_travel: DEFAULT_AVAILABLE_TRAVEL,
            grid_step: DEFAULT_GRID_STEP,
            stop_by_pulse_end: true,
        }
    }
}

/// The optimal chest deceleration a_ref(t) (m/s^2, positive = chest slowing down) for one pulse
/// and available travel; see the module documentation for its construction.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceDeceleration {
    pulse: Pulse,
    plateau: f64,
    intervals: Vec<(f64, f64)>,
    available_travel: f64,
    max_excursion: f64,
    end: f64,
    times: Vec<f64>,
    values: Vec<f64>,
    relative_velocity: Vec<f64>,
    excursion: Vec<f64>,
}

impl ReferenceDeceleration {
    /// The lowest-peak chest deceleration for `pulse` that keeps the chest within
    /// `settings.available_travel` of its start, never moving rearward relative to the vehicle
    /// and moving with it again at the end. Fails on settings out of range.
    pub fn optimal(pulse: &Pulse, settings: &ReferenceSettings) -> Result<Self> {
        let ReferenceSettings {
            available_travel,
            grid_step,
            stop_by_pulse_end,
        } = *settings;
        require(
            "available travel",
            available_travel,
            available_travel.is_finite() && available_travel > 0.0,
            "must be finite and > 0 m",
        )?;
        require(
            "reference grid step",
            grid_step,
            grid_step.is_finite() && grid_step > 0.0,
            "must be finite and > 0 s",
        )?;
        let grid = Grid::new(pulse, grid_step);
        let peak = grid.w.iter().copied().fold(0.0, f64::max);
        let (mut lo, mut hi) = (0.0, peak);
        while hi - lo > BISECTION_TOLERANCE * peak {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            let outcome = grid.propagate(mid, None);
            let stopped = !stop_by_pulse_end || outcome.velocity_at_pulse_end <= 0.0;
            if outcome.excursion <= available_travel && stopped {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        let mut trace = Trace::default();
        let max_excursion = grid.propagate(hi, Some(&mut trace)).excursion;
        let end = trace.times.last().copied().unwrap_or(pulse.end());
        Ok(Self {
            pulse: pulse.clone(),
            plateau: hi,
            intervals: trace.intervals,
            available_travel,
            max_excursion,
            end: end.max(pulse.end()),
            times: trace.times,
            values: trace.values,
            relative_velocity: trace.velocity,
            excursion: trace.excursion,
        })
    }

    /// a_ref(t) (m/s^2) at time `t` (s): the plateau on the plateau intervals, the pulse w(t)
    /// elsewhere (zero outside the pulse, so zero after [`end`](Self::end)).
    pub fn value(&self, t: f64) -> f64 {
        if self.intervals.iter().any(|&(a, b)| t >= a && t < b) {
            self.plateau
        } else {
            self.pulse.w(t)
        }
    }

    /// The plateau level A (m/s^2): the peak of a_ref.
    pub fn plateau(&self) -> f64 {
        self.plateau
    }

    /// The intervals [start, end) (s) on which a_ref = A; one for the usual frontal pulse,
    /// none for a pulse without deceleration.
    pub fn plateau_intervals(&self) -> &[(f64, f64)] {
        &self.intervals
    }

    /// When the (first) plateau starts (s): the pulse first exceeds A.
    pub fn plateau_start(&self) -> Option<f64> {
        self.intervals.first().map(|&(a, _)| a)
    }

    /// When the (last) plateau ends (s): the chest moves with the vehicle again.
    pub fn plateau_end(&self) -> Option<f64> {
        self.intervals.last().map(|&(_, b)| b)
    }

    /// The available travel s_avail (m) the reference was built for.
    pub fn available_travel(&self) -> f64 {
        self.available_travel
    }

    /// The largest excursion of the chest relative to the vehicle under a_ref (m): s_avail to
    /// about 1e-12 relative, never above it.
    pub fn max_excursion(&self) -> f64 {
        self.max_excursion
    }

    /// The end of the crash for the occupant (s): the later of the pulse's end and the last
    /// plateau's end.
    pub fn end(&self) -> f64 {
        self.end
    }

    /// The times (s) of the tabulated reference: the grid points and the plateau switches,
    /// non-decreasing. A time listed twice marks the jump at a plateau's end (first the
    /// plateau, then the pulse); [`value`](Self::value) is the exact signal.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// a_ref (m/s^2) at [`times`](Self::times).
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// The chest's velocity relative to the vehicle v (m/s, forward) at
    /// [`times`](Self::times); zero at the end.
    pub fn relative_velocity(&self) -> &[f64] {
        &self.relative_velocity
    }

    /// The chest's excursion relative to the vehicle s (m, forward) at
    /// [`times`](Self::times); non-decreasing.
    pub fn excursion(&self) -> &[f64] {
        &self.excursion
    }

    /// The pulse the reference was built for.
    pub fn pulse(&self) -> &Pulse {
        &self.pulse
    }
}

/// The pulse on the construction grid: times (s) and w (m/s^2), linear in between.
struct Grid {
    times: Vec<f64>,
    w: Vec<f64>,
    step: f64,
}

impl Grid {
    fn new(pulse: &Pulse, step: f64) -> Self {
        let (mut times, mut w) = (Vec::new(), Vec::new());
        match pulse.table() {
            Some((t, v)) => {
                for i in 0..t.len() - 1 {
                    let n = cells(t[i + 1] - t[i], step);
                    for j in 0..n {
                        let f = j as f64 / n as f64;
                        times.push(t[i] + f * (t[i + 1] - t[i]));
                        w.push(v[i] + f * (v[i + 1] - v[i]));
                    }
                }
                times.push(t[t.len() - 1]);
                w.push(v[v.len() - 1]);
            }
            None => {
                let (start, span) = (pulse.start(), pulse.duration());
                let n = cells(span, step);
                for j in 0..=n {
                    let t = if j == n {
                        pulse.end()
                    } else {
                        start + span * j as f64 / n as f64
                    };
                    times.push(t);
                    w.push(pulse.w(t));
                }
            }
        }
        Self { times, w, step }
    }

    /// Runs the policy for the bound `a` (m/s^2) over the grid and after it. With `trace`,
    /// records the samples and plateau intervals.
    fn propagate(&self, a: f64, mut trace: Option<&mut Trace>) -> Outcome {
        let (times, w) = (&self.times, &self.w);
        let (mut v, mut s) = (0.0, 0.0);
        let mut plateau = w[0] > a;
        let mut start = times[0];
        let mut record = |t: f64, value: f64, v: f64, s: f64| {
            if let Some(trace) = trace.as_deref_mut() {
                trace.push(t, value, v, s);
            }
        };
        record(times[0], if plateau { a } else { w[0] }, 0.0, 0.0);
        let mut intervals = Vec::new();
        for k in 0..times.len() - 1 {
            let (t0, h) = (times[k], times[k + 1] - times[k]);
            let (w0, w1) = (w[k], w[k + 1]);
            let m = (w1 - w0) / h;
            let mut tau = 0.0;
            // A piecewise-linear cell switches at most three times (a crossing, a return, a
            // second crossing); the cap only guards against rounding ping-pong.
            let mut switches = 0;
            while tau < h {
                if switches > MAX_SWITCHES_PER_CELL {
                    if plateau {
                        let b = w0 + m * tau - a;
                        let span = h - tau;
                        s += travel(v, b, m, span);
                        v = (v + b * span + 0.5 * m * span * span).max(0.0);
                    }
                    break;
                }
                switches += 1;
                if !plateau {
                    // Riding down with the vehicle until w rises above a.
                    let wt = w0 + m * tau;
                    let crossing = if wt > a {
                        Some(tau)
                    } else if w1 > a {
                        Some(((a - w0) / m).clamp(tau, h))
                    } else {
                        None
                    };
                    match crossing {
                        Some(tc) if tc < h => {
                            tau = tc;
                            plateau = true;
                            start = t0 + tc;
                            record(start, a, 0.0, s);
                        }
                        _ => tau = h,
                    }
                } else {
                    // On entering the plateau w >= a; rounding must not end it at once.
                    let b = w0 + m * tau - a;
                    let b = if v <= 0.0 { b.max(0.0) } else { b };
                    let span = h - tau;
                    match first_return(v, b, m, span) {
                        Some(sigma) => {
                            s += travel(v, b, m, sigma);
                            v = 0.0;
                            tau += sigma;
                            plateau = false;
                            let t = if tau >= h { times[k + 1] } else { t0 + tau };
                            if t > start {
                                intervals.push((start, t));
                            }
                            record(t, a, 0.0, s);
                            record(t, if tau >= h { w1 } else { w0 + m * tau }, 0.0, s);
                        }
                        None => {
                            s += travel(v, b, m, span);
                            v = (v + b * span + 0.5 * m * span * span).max(0.0);
                            tau = h;
                        }
                    }
                }
            }
            // A sample already recorded at the cell's end (a return there) is not repeated.
            record(times[k + 1], if plateau { a } else { w1 }, v, s);
        }
        let velocity_at_pulse_end = v;
        if plateau {
            // After the pulse w = 0: the chest decelerates at a until it stops relative to the
            // vehicle.
            let t_end = times[times.len() - 1];
            if v > 0.0 {
                if a <= 0.0 {
                    return Outcome {
                        excursion: f64::INFINITY,
                        velocity_at_pulse_end,
                    };
                }
                let duration = v / a;
                let mut j = 1;
                while (j as f64) * self.step < duration {
                    let sigma = j as f64 * self.step;
                    record(
                        t_end + sigma,
                        a,
                        v - a * sigma,
                        s + v * sigma - 0.5 * a * sigma * sigma,
                    );
                    j += 1;
                }
                s += v * v / (2.0 * a);
                let t_stop = t_end + duration;
                intervals.push((start, t_stop));
                record(t_stop, a, 0.0, s);
                record(t_stop, 0.0, 0.0, s);
            } else if t_end > start {
                intervals.push((start, t_end));
            }
        }
        if let Some(trace) = trace {
            trace.intervals = intervals;
        }
        Outcome {
            excursion: s,
            velocity_at_pulse_end,
        }
    }
}

/// What the policy for one bound gives.
struct Outcome {
    /// The final, largest excursion (m); infinite when the chest never stops relative to the
    /// vehicle.
    excursion: f64,
    /// The relative velocity (m/s) when the pulse ends.
    velocity_at_pulse_end: f64,
}

/// The number of equal cells, each at most `step` long, that divide `span`.
fn cells(span: f64, step: f64) -> usize {
    ((span / step) * (1.0 - 1e-9)).ceil().max(1.0) as usize
}

/// The travel (m) over `sigma` s of a relative velocity v(σ) = v0 + b σ + m σ^2 / 2.
fn travel(v0: f64, b: f64, m: f64, sigma: f64) -> f64 {
    sigma * (v0 + sigma * (0.5 * b + sigma * m / 6.0))
}

/// The first σ in (0, span] at which v(σ) = v0 + b σ + m σ^2 / 2 (v0 >= 0) comes back to zero,
/// if any; with v0 = 0 the root at σ = 0 does not count unless v turns negative at once.
fn first_return(v0: f64, b: f64, m: f64, span: f64) -> Option<f64> {
    let root = if v0 <= 0.0 {
        if b < 0.0 || (b == 0.0 && m <= 0.0) {
            Some(0.0)
        } else if m < 0.0 {
            Some(-2.0 * b / m)
        } else {
            None
        }
    } else if m == 0.0 {
        (b < 0.0).then(|| -v0 / b)
    } else {
        let disc = b * b - 2.0 * m * v0;
        if disc < 0.0 {
            None
        } else {
            // Roots of (m/2) σ^2 + b σ + v0 without cancellation.
            let q = -0.5 * (b + b.signum() * disc.sqrt());
            let roots = [q / (0.5 * m), if q != 0.0 { v0 / q } else { f64::NAN }];
            roots
                .into_iter()
                .filter(|r| *r > 0.0)
                .min_by(f64::total_cmp)
        }
    };
    match root {
        Some(r) if r <= span => Some(r),
        // Rounding: a root just past the cell while v already ends at or below zero.
        _ if v0 + b * span + 0.5 * m * span * span <= 0.0 && v0 > 0.0 => Some(span),
        _ => None,
    }
}

/// Samples and plateau intervals recorded by [`Grid::propagate`].
#[derive(Default)]
struct Trace {
    times: Vec<f64>,
    values: Vec<f64>,
    velocity: Vec<f64>,
    excursion: Vec<f64>,
    intervals: Vec<(f64, f64)>,
}

impl Trace {
    fn push(&mut self, t: f64, value: f64, v: f64, s: f64) {
        if self.times.last() == Some(&t) && self.values.last() == Some(&value) {
            return;
        }
        self.times.push(t);
        self.values.push(value);
        self.velocity.push(v);
        self.excursion.push(s);
    }
}
