//! Pulses by name: an analytic pulse by its shape and numbers ([`PulseShape`], written the way
//! the CLI's `--pulse` reads it: `half-sine:DV:T`, `haversine:DV:T`,
//! `trapezoid:DV:T:RISE:FALL`, delta-v in m/s, times in s), and a pulse with the label tables
//! show it by ([`LabelledPulse`]).

use std::fmt;

use super::error::Result;
use super::pulse::{Pulse, BUNDLED_DEFAULT_PATH};
use super::record::{condition, RecordOptions};

/// An analytic crash pulse by its delta-v (m/s) and times (s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PulseShape {
    /// [`Pulse::half_sine_with_delta_v`].
    HalfSine { delta_v: f64, duration: f64 },
    /// [`Pulse::haversine_with_delta_v`].
    Haversine { delta_v: f64, duration: f64 },
    /// [`Pulse::trapezoid_with_delta_v`]: a linear rise over `rise`, a plateau and a linear
    /// fall over `fall`, `duration` in all.
    Trapezoid {
        delta_v: f64,
        duration: f64,
        rise: f64,
        fall: f64,
    },
}

impl PulseShape {
    /// The pulse; its constructor checks the numbers.
    pub fn pulse(&self) -> Result<Pulse> {
        match *self {
            Self::HalfSine { delta_v, duration } => {
                Pulse::half_sine_with_delta_v(delta_v, duration)
            }
            Self::Haversine { delta_v, duration } => {
                Pulse::haversine_with_delta_v(delta_v, duration)
            }
            Self::Trapezoid {
                delta_v,
                duration,
                rise,
                fall,
            } => Pulse::trapezoid_with_delta_v(delta_v, duration, rise, fall),
        }
    }
}

impl fmt::Display for PulseShape {
    /// The CLI's syntax, each number as Rust prints it (`half-sine:15:0.1`).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::HalfSine { delta_v, duration } => write!(f, "half-sine:{delta_v}:{duration}"),
            Self::Haversine { delta_v, duration } => write!(f, "haversine:{delta_v}:{duration}"),
            Self::Trapezoid {
                delta_v,
                duration,
                rise,
                fall,
            } => write!(f, "trapezoid:{delta_v}:{duration}:{rise}:{fall}"),
        }
    }
}

/// A pulse and the label tables show it by: a file's path as given, or a [`PulseShape`]'s text.
#[derive(Debug, Clone, PartialEq)]
pub struct LabelledPulse {
    pub label: String,
    pub pulse: Pulse,
}

impl LabelledPulse {
    /// The pulse of `shape`, labelled by its text.
    pub fn of(shape: PulseShape) -> Result<Self> {
        Ok(Self {
            label: shape.to_string(),
            pulse: shape.pulse()?,
        })
    }

    /// The bundled default pulse ([`Pulse::bundled_default`]) conditioned as a record is by
    /// default ([`RecordOptions::default`]: the pre-trigger offset removed, CFC 60), labelled
    /// by its path [`BUNDLED_DEFAULT_PATH`]: the CLI's default `--pulse`.
    pub fn bundled_default() -> Result<Self> {
        let (pulse, _) = condition(&Pulse::bundled_default()?, &RecordOptions::default())?;
        Ok(Self {
            label: BUNDLED_DEFAULT_PATH.to_owned(),
            pulse,
        })
    }
}
