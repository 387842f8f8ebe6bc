//! Crash pulses: the acceleration field w(t) an occupant feels in a frontal crash.
//!
//! # Sign convention
//!
//! The vehicle frame has +x pointing forward (in the driving direction). A [`Pulse`] gives the
//! vehicle **deceleration** w(t) in m/s^2: the vehicle's acceleration along +x is -w(t). Positive
//! w means the vehicle slows down, as in a frontal crash; in the (non-inertial) vehicle frame the
//! occupant then feels an inertial acceleration field of magnitude w(t) along +x, i.e. is thrown
//! forward into the belt. The vehicle's velocity change up to time t is
//! Δv(t) = ∫ w dt (m/s, positive = speed lost), and [`Pulse::delta_v`] is its total.
//!
//! Every pulse is zero outside its support: [start, end] for a table, [0, T] for the analytic
//! shapes.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use super::error::{require, CrashError, PulseFileProblem, Result};
use super::pulse_csv;
use super::series::{check_series, interpolate};

/// A crash pulse w(t) (m/s^2, positive = vehicle decelerating; see the module documentation):
/// a table read from CSV or given as samples, or an analytic shape.
#[derive(Debug, Clone, PartialEq)]
pub struct Pulse {
    shape: Shape,
}

#[derive(Debug, Clone, PartialEq)]
enum Shape {
    /// Linear interpolation between rows, zero outside [times[0], times[last]].
    Table {
        path: Option<PathBuf>,
        times: Vec<f64>,
        values: Vec<f64>,
        /// Already filtered at CFC 60 ([`Pulse::cfc60`] returns it as it is).
        filtered: bool,
    },
    /// w = A sin(pi t / T) on [0, T].
    HalfSine { peak: f64, duration: f64 },
    /// w = A sin^2(pi t / T) on [0, T].
    Haversine { peak: f64, duration: f64 },
    /// Linear rise to `level`, plateau, linear fall to 0.
    Trapezoid {
        level: f64,
        rise: f64,
        plateau: f64,
        fall: f64,
    },
}

impl Pulse {
    /// Reads a pulse table from a CSV file in the format of `model-spec/pulses/README.md`
    /// (see also [`GAP_FACTOR`](super::GAP_FACTOR)): header
    /// `t [s],a [m/s^2]` (or `a [g]`), then rows of time (s) and deceleration. Errors name the
    /// file and line: empty file, missing or wrong header, wrong field count, non-number,
    /// non-finite value, non-increasing time, a gap (a step above
    /// [`GAP_FACTOR`](super::GAP_FACTOR) median steps), fewer than two rows.
    pub fn read_csv(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let text =
            occupant_runtime::input_file::read_text(path).map_err(|source| CrashError::Io {
                path: path.to_path_buf(),
                source,
            })?;
        Self::parse_csv(&text, path)
    }

    /// Parses the text of a pulse file read from `path` (named in errors and kept as the
    /// table's source), like [`read_csv`](Self::read_csv).
    pub fn parse_csv(text: &str, path: &Path) -> Result<Self> {
        let table = pulse_csv::parse(text, path)?;
        check_table(&table.times).map_err(|e| CrashError::PulseFile {
            path: path.to_path_buf(),
            line: text
                .lines()
                .enumerate()
                .filter(|(_, l)| !l.trim().is_empty())
                .last()
                .map_or(1, |(i, _)| i + 1),
            problem: PulseFileProblem::OutsideLimits {
                reason: e.to_string(),
            },
        })?;
        Ok(Self {
            shape: Shape::Table {
                path: Some(path.to_path_buf()),
                times: table.times,
                values: table.values,
                filtered: false,
            },
        })
    }

    /// The bundled default pulse, `model-spec/pulses/frontal_15ms.csv` (delta-v 15 m/s, 140
    /// ms), built into the crate so that no run depends on the working directory; named by
    /// that path in messages.
    pub fn bundled_default() -> Result<Self> {
        Self::parse_csv(
            include_str!("../../../../model-spec/pulses/frontal_15ms.csv"),
            Path::new(BUNDLED_DEFAULT_PATH),
        )
    }

    /// A table of `times` (s, strictly increasing, at least two) and decelerations `values`
    /// (m/s^2), all finite.
    pub fn from_table(times: Vec<f64>, values: Vec<f64>) -> Result<Self> {
        check_series("pulse table", &times, &values, 2)?;
        check_table(&times)?;
        Ok(Self {
            shape: Shape::Table {
                path: None,
                times,
                values,
                filtered: false,
            },
        })
    }

    /// A table of the same rows as this one's (and its source file), with `values` (m/s^2, one
    /// per row, finite) in place of its own: what conditioning a record (offset, sign) gives.
    /// `None` for an analytic shape or a count that differs from the rows'.
    pub(super) fn with_values(&self, values: Vec<f64>, filtered: bool) -> Option<Self> {
        match &self.shape {
            Shape::Table { path, times, .. } if times.len() == values.len() => Some(Self {
                shape: Shape::Table {
                    path: path.clone(),
                    times: times.clone(),
                    values,
                    filtered,
                },
            }),
            _ => None,
        }
    }

    /// The pulse after the CFC 60 filter (SAE J211's class for a vehicle acceleration used as
    /// a collision simulation's input, phaseless), with the filter constant `constant`: for a
    /// table sampled uniformly (steps within
    /// [`UNIFORM_STEP_TOLERANCE`](super::UNIFORM_STEP_TOLERANCE) of the median) its filtered
    /// rows; a table that is already filtered, is not uniform or is sampled too slowly for the
    /// filter (below 250 Hz, where it holds nothing the filter would remove) and the analytic
    /// shapes, which are smooth by construction, as they are.
    pub fn cfc60(&self, constant: super::FilterConstant) -> Self {
        let Shape::Table {
            times,
            values,
            filtered: false,
            ..
        } = &self.shape
        else {
            return self.clone();
        };
        match super::cfc_filter_with(super::ChannelFrequencyClass::Cfc60, constant, times, values) {
            Ok(smooth) => self
                .with_values(smooth, true)
                .unwrap_or_else(|| self.clone()),
            Err(_) => self.clone(),
        }
    }

    /// The pulse up to time `end` (s): a table's rows before it and one interpolated at it, zero
    /// after; an analytic shape, or a table that ends before `end`, as it is.
    pub fn until(&self, end: f64) -> Self {
        let Shape::Table {
            path,
            times,
            values,
            filtered,
        } = &self.shape
        else {
            return self.clone();
        };
        let keep = times.partition_point(|&t| t < end);
        if keep >= times.len() || keep == 0 {
            return self.clone();
        }
        let mut times = times[..keep].to_vec();
        let mut values = values[..keep].to_vec();
        let w = self.w(end);
        times.push(end);
        values.push(w);
        Self {
            shape: Shape::Table {
                path: path.clone(),
                times,
                values,
                filtered: *filtered,
            },
        }
    }

    /// Whether this is a table filtered by [`cfc60`](Self::cfc60).
    pub fn is_filtered(&self) -> bool {
        matches!(self.shape, Shape::Table { filtered: true, .. })
    }

    /// The finest time scale of the pulse (s): the smallest step between a table's rows, a
    /// hundredth of an analytic shape's duration. The crash's integrators step no further
    /// ([`Method::bounded_by`](occupant_runtime::Method::bounded_by)), so that no row of a
    /// record and no part of a shape is stepped over, whatever the record's length, start or
    /// padding.
    pub fn resolution(&self) -> f64 {
        match &self.shape {
            Shape::Table { times, .. } => occupant_runtime::csv_io::smallest_step(times),
            _ => self.duration() / 100.0,
        }
    }

    /// Half-sine w = A sin(pi t / T) on [0, T]: `peak` A (m/s^2, finite, >= 0), `duration` T
    /// (s, from [`MIN_PULSE_DURATION`] to [`MAX_PULSE_DURATION`]). Its Δv is 2 A T / pi.
    pub fn half_sine(peak: f64, duration: f64) -> Result<Self> {
        check_level("peak", peak)?;
        check_duration("duration", duration)?;
        Ok(Self {
            shape: Shape::HalfSine { peak, duration },
        })
    }

    /// The half-sine of `duration` T (s) whose Δv is `delta_v` (m/s, >= 0): A = pi Δv / (2 T).
    pub fn half_sine_with_delta_v(delta_v: f64, duration: f64) -> Result<Self> {
        check_level("delta-v", delta_v)?;
        check_duration("duration", duration)?;
        Self::half_sine(PI * delta_v / (2.0 * duration), duration)
    }

    /// Haversine w = A sin^2(pi t / T) on [0, T]: `peak` A (m/s^2, finite, >= 0), `duration` T
    /// (s, from [`MIN_PULSE_DURATION`] to [`MAX_PULSE_DURATION`]). Its Δv is A T / 2.
    pub fn haversine(peak: f64, duration: f64) -> Result<Self> {
        check_level("peak", peak)?;
        check_duration("duration", duration)?;
        Ok(Self {
            shape: Shape::Haversine { peak, duration },
        })
    }

    /// The haversine of `duration` T (s) whose Δv is `delta_v` (m/s, >= 0): A = 2 Δv / T.
    pub fn haversine_with_delta_v(delta_v: f64, duration: f64) -> Result<Self> {
        check_level("delta-v", delta_v)?;
        check_duration("duration", duration)?;
        Self::haversine(2.0 * delta_v / duration, duration)
    }

    /// Trapezoid: a linear rise over `rise` (s) from 0 to `level` (m/s^2, >= 0), a plateau of
    /// `plateau` (s), a linear fall to 0 over `fall` (s). The times are finite and >= 0 with a
    /// positive sum; a zero rise or fall is a step. Its Δv is level (rise/2 + plateau + fall/2).
    pub fn trapezoid(level: f64, rise: f64, plateau: f64, fall: f64) -> Result<Self> {
        check_level("level", level)?;
        for (name, value) in [("rise", rise), ("plateau", plateau), ("fall", fall)] {
            check_ramp(name, value)?;
        }
        check_duration("rise + plateau + fall", rise + plateau + fall)?;
        Ok(Self {
            shape: Shape::Trapezoid {
                level,
                rise,
                plateau,
                fall,
            },
        })
    }

    /// The trapezoid of total `duration` (s) with the given `rise` and `fall` times (s; the
    /// plateau is what remains, so rise + fall <= duration) whose Δv is `delta_v` (m/s, >= 0):
    /// level = Δv / (duration - (rise + fall) / 2).
    pub fn trapezoid_with_delta_v(
        delta_v: f64,
        duration: f64,
        rise: f64,
        fall: f64,
    ) -> Result<Self> {
        check_level("delta-v", delta_v)?;
        check_duration("duration", duration)?;
        for (name, value) in [("rise", rise), ("fall", fall)] {
            check_ramp(name, value)?;
        }
        let ramps = rise + fall;
        require(
            "rise + fall",
            ramps,
            ramps <= duration * (1.0 + 1e-12),
            "must not exceed the duration",
        )?;
        let plateau = (duration - ramps).max(0.0);
        let level = delta_v / (plateau + 0.5 * ramps);
        Self::trapezoid(level, rise, plateau, fall)
    }

    /// The deceleration w(t) (m/s^2) at time `t` (s); 0 outside the pulse's support, NaN for a
    /// NaN time.
    pub fn w(&self, t: f64) -> f64 {
        if t.is_nan() {
            return f64::NAN;
        }
        if t < self.start() || t > self.end() {
            return 0.0;
        }
        match self.shape {
            Shape::Table {
                ref times,
                ref values,
                ..
            } => interpolate(times, values, t),
            Shape::HalfSine { peak, duration } => peak * (PI * t / duration).sin(),
            Shape::Haversine { peak, duration } => peak * (PI * t / duration).sin().powi(2),
            Shape::Trapezoid {
                level,
                rise,
                plateau,
                fall,
            } => {
                if t < rise {
                    level * t / rise
                } else if t <= rise + plateau {
                    level
                } else {
                    level * (rise + plateau + fall - t) / fall
                }
            }
        }
    }

    /// The start of the support (s): the first row's time for a table, 0 for analytic shapes.
    pub fn start(&self) -> f64 {
        match self.shape {
            Shape::Table { ref times, .. } => times[0],
            _ => 0.0,
        }
    }

    /// The end of the support (s): the last row's time for a table, T for analytic shapes.
    pub fn end(&self) -> f64 {
        match self.shape {
            Shape::Table { ref times, .. } => times[times.len() - 1],
            Shape::HalfSine { duration, .. } | Shape::Haversine { duration, .. } => duration,
            Shape::Trapezoid {
                rise,
                plateau,
                fall,
                ..
            } => rise + plateau + fall,
        }
    }

    /// The length of the support (s): end - start.
    pub fn duration(&self) -> f64 {
        self.end() - self.start()
    }

    /// The total velocity change Δv = ∫ w dt (m/s): the trapezoidal integral of a table (exact
    /// for its linear interpolation), the closed form for analytic shapes.
    pub fn delta_v(&self) -> f64 {
        self.delta_v_until(self.end())
    }

    /// The velocity change up to time `t` (s), ∫ w dt from the start to `t` (m/s); 0 before the
    /// start, [`delta_v`](Self::delta_v) after the end, NaN for a NaN time.
    pub fn delta_v_until(&self, t: f64) -> f64 {
        if t.is_nan() {
            return f64::NAN;
        }
        let t = t.clamp(self.start(), self.end());
        match self.shape {
            Shape::Table {
                ref times,
                ref values,
                ..
            } => table_integral(times, values, t),
            Shape::HalfSine { peak, duration } => {
                peak * duration / PI * (1.0 - (PI * t / duration).cos())
            }
            Shape::Haversine { peak, duration } => {
                peak * (0.5 * t - duration / (4.0 * PI) * (2.0 * PI * t / duration).sin())
            }
            Shape::Trapezoid {
                level,
                rise,
                plateau,
                fall,
            } => {
                if t < rise {
                    level * t * t / (2.0 * rise)
                } else if t <= rise + plateau {
                    level * (0.5 * rise + t - rise)
                } else {
                    let u = t - rise - plateau;
                    level * (0.5 * rise + plateau + u - u * u / (2.0 * fall))
                }
            }
        }
    }

    /// The velocity change up to each row of a table (m/s): [`delta_v_until`](Self::delta_v_until)
    /// at its times, in one pass; `None` for an analytic shape.
    pub fn delta_v_at_rows(&self) -> Option<Vec<f64>> {
        let (times, values) = self.table()?;
        let mut sum = 0.0;
        let steps = times.windows(2).zip(values.windows(2)).map(|(t, w)| {
            sum += 0.5 * (t[1] - t[0]) * (w[0] + w[1]);
            sum
        });
        Some(std::iter::once(0.0).chain(steps).collect())
    }

    /// The largest deceleration (m/s^2): the largest row of a table, A or the level of an
    /// analytic shape.
    pub fn peak(&self) -> f64 {
        self.peak_and_time().0
    }

    /// The first time (s) at which the deceleration reaches [`peak`](Self::peak).
    pub fn peak_time(&self) -> f64 {
        self.peak_and_time().1
    }

    /// The file a table was read from, if any.
    pub fn path(&self) -> Option<&Path> {
        match self.shape {
            Shape::Table { ref path, .. } => path.as_deref(),
            _ => None,
        }
    }

    /// The rows of a tabulated pulse: times (s) and decelerations (m/s^2); `None` for analytic
    /// shapes.
    pub fn table(&self) -> Option<(&[f64], &[f64])> {
        match self.shape {
            Shape::Table {
                ref times,
                ref values,
                ..
            } => Some((times, values)),
            _ => None,
        }
    }

    fn peak_and_time(&self) -> (f64, f64) {
        match self.shape {
            Shape::Table {
                ref times,
                ref values,
                ..
            } => {
                let mut best = 0;
                for (i, &v) in values.iter().enumerate() {
                    if v > values[best] {
                        best = i;
                    }
                }
                (values[best], times[best])
            }
            Shape::HalfSine { peak, duration } | Shape::Haversine { peak, duration } => {
                (peak, 0.5 * duration)
            }
            Shape::Trapezoid { level, rise, .. } => (level, rise),
        }
    }
}

/// ∫ of the linear interpolant of a table from its first row to `t` (within the table).
fn table_integral(times: &[f64], values: &[f64], t: f64) -> f64 {
    let mut sum = 0.0;
    for i in 0..times.len() - 1 {
        let (t0, t1) = (times[i], times[i + 1]);
        if t <= t0 {
            break;
        }
        let end = t.min(t1);
        let w_end = values[i] + (end - t0) / (t1 - t0) * (values[i + 1] - values[i]);
        sum += 0.5 * (end - t0) * (values[i] + w_end);
    }
    sum
}

fn check_level(name: &'static str, value: f64) -> Result<()> {
    require(
        name,
        value,
        value.is_finite() && value >= 0.0,
        "must be finite and >= 0",
    )
}

/// Where the bundled default pulse lives in the workspace (its name in messages).
pub const BUNDLED_DEFAULT_PATH: &str = "model-spec/pulses/frontal_15ms.csv";

/// The shortest pulse (s) a crash accepts: 3 ms, the window of the a3ms criterion (thirty
/// output samples).
pub const MIN_PULSE_DURATION: f64 = 3e-3;
/// The longest pulse (s) a crash accepts: 2 s, 20,000 output samples; frontal crash pulses
/// last 60-200 ms.
pub const MAX_PULSE_DURATION: f64 = 2.0;
/// The most samples a tabulated pulse may have.
pub const MAX_PULSE_SAMPLES: usize = 1_000_000;

fn check_duration(name: &'static str, value: f64) -> Result<()> {
    require(
        name,
        value,
        (MIN_PULSE_DURATION..=MAX_PULSE_DURATION).contains(&value),
        "must be from 3 ms to 2 s (MIN_PULSE_DURATION, MAX_PULSE_DURATION)",
    )
}

/// A table's samples: at most [`MAX_PULSE_SAMPLES`], spanning a duration that
/// [`check_duration`] accepts.
fn check_table(times: &[f64]) -> Result<()> {
    require(
        "pulse table samples",
        times.len() as f64,
        times.len() <= MAX_PULSE_SAMPLES,
        "must be at most 1,000,000 (MAX_PULSE_SAMPLES)",
    )?;
    match (times.first(), times.last()) {
        (Some(first), Some(last)) => check_duration("pulse table duration", last - first),
        _ => Ok(()),
    }
}

fn check_ramp(name: &'static str, value: f64) -> Result<()> {
    require(
        name,
        value,
        value.is_finite() && value >= 0.0,
        "must be finite and >= 0 s",
    )
}
