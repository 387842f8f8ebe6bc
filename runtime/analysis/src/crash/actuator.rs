//! The limits of a belt actuator a car could have, and how close a run came to them.
//!
//! The paper's controller C(s) = 5e5 / s has no limits: on the default pulse it reels in about
//! 0.5 m of webbing and pulls 17.7 kN. A retractor that a production car carries is limited in
//! three ways, each a field of [`ActuatorLimits`]:
//!
//! - **force**: the largest belt force it applies (the motor or the pyrotechnic drive and the
//!   spool's strength);
//! - **force rate**: how fast the force can rise or fall (the drive's bandwidth);
//! - **stroke**: how much webbing it can reel in from where the crash found it (the spool's
//!   travel). At the end of its stroke the spool stops against a stiff end stop, which acts on
//!   the webbing like a locked retractor ([`STOP_STIFFNESS`], [`STOP_DAMPING`]): the net belt
//!   force is the actuator's force less the stop's reaction, never negative, so the end stop
//!   holds the webbing but never pushes it out.
//!
//! The controller respects them with anti-windup: its integrator stops while the force is at
//! its limit, while the stop holds the webbing and the error asks for more force, and its rate
//! is clamped to the force-rate limit (see [`Restraint`](super::Restraint)).

use super::error::{require, Result};
use super::restraint::{LOCKED_DAMPING, LOCKED_STIFFNESS};

/// Stiffness (N/m) of the spool's end stop: that of a locked retractor.
pub const STOP_STIFFNESS: f64 = LOCKED_STIFFNESS;

/// Damping (N s/m) of the spool's end stop: that of a locked retractor.
pub const STOP_DAMPING: f64 = LOCKED_DAMPING;

/// The limits of a belt actuator (each may be infinite: no limit).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActuatorLimits {
    /// Largest belt force (N, > 0).
    pub force: f64,
    /// Largest |du/dt| (N/s, > 0).
    pub force_rate: f64,
    /// Largest webbing reel-in from the payout at the start of the crash (m, > 0).
    pub stroke: f64,
}

impl ActuatorLimits {
    /// No limit at all: the paper's controller.
    pub const NONE: Self = Self {
        force: f64::INFINITY,
        force_rate: f64::INFINITY,
        stroke: f64::INFINITY,
    };

    /// A belt actuator a car could have (approx., engineering values, not a product's data):
    /// - force 6 kN: the upper end of the 2-6 kN of production load limiters
    ///   (`../shared/reference`: "load limiters 2-6 kN, 4 kN typical"), a belt force that the
    ///   chest of a 50th percentile occupant tolerates in a 56 km/h test;
    /// - force rate 1 kN/ms (1e6 N/s): a pyrotechnic pretensioner's drive reaches its 2-3 kN
    ///   in a few milliseconds;
    /// - stroke 0.15 m: the webbing a retractor pretensioner reels in (typically 0.1-0.15 m).
    pub const PRODUCTION: Self = Self {
        force: 6_000.0,
        force_rate: 1e6,
        stroke: 0.15,
    };

    /// Checks that every limit is > 0 (infinite allowed).
    pub fn validate(&self) -> Result<()> {
        for (name, value, unit) in [
            ("actuator force limit", self.force, "N"),
            ("actuator force-rate limit", self.force_rate, "N/s"),
            ("actuator stroke limit", self.stroke, "m"),
        ] {
            require(name, value, value > 0.0, unit_requirement(unit))?;
        }
        Ok(())
    }

    /// The end stop's reaction (N, >= 0) at the webbing paid out since the start of the crash
    /// `payout` (m; negative when reeled in) and its rate (m/s): zero until the reel-in
    /// reaches the stroke, then k (reel-in - stroke) + c (reel-in rate), never pulling.
    pub fn stop_reaction(&self, payout: f64, payout_rate: f64) -> f64 {
        let overtravel = -payout - self.stroke;
        if overtravel > 0.0 {
            (STOP_STIFFNESS * overtravel - STOP_DAMPING * payout_rate).max(0.0)
        } else {
            0.0
        }
    }

    /// Whether the end stop holds the webbing at `payout` (m since the start of the crash).
    pub fn at_stop(&self, payout: f64) -> bool {
        -payout >= self.stroke
    }
}

fn unit_requirement(unit: &str) -> &'static str {
    match unit {
        "N" => "must be > 0 N (infinite for no limit)",
        "N/s" => "must be > 0 N/s (infinite for no limit)",
        _ => "must be > 0 m (infinite for no limit)",
    }
}

/// How close a run came to each limit: the largest belt force, force rate and reel-in, and
/// each as a fraction of its limit (0 for an infinite limit).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActuatorUsage {
    /// Largest belt force u (N).
    pub peak_force: f64,
    /// Largest |du/dt| between samples (N/s).
    pub peak_force_rate: f64,
    /// Largest webbing reel-in since the start of the crash (m; 0 if it only paid out).
    pub peak_stroke: f64,
    /// The limits the run had.
    pub limits: ActuatorLimits,
}

impl ActuatorUsage {
    /// From the recorded belt force `force` (N) and payout since the start `payout` (m) at the
    /// sample `times` (s).
    pub fn from_samples(
        times: &[f64],
        force: &[f64],
        payout: &[f64],
        limits: ActuatorLimits,
    ) -> Self {
        let peak_force_rate = times
            .windows(2)
            .zip(force.windows(2))
            .map(|(t, u)| ((u[1] - u[0]) / (t[1] - t[0])).abs())
            .fold(0.0, f64::max);
        Self {
            peak_force: force.iter().copied().fold(0.0, f64::max),
            peak_force_rate,
            peak_stroke: payout.iter().map(|s| -s).fold(0.0, f64::max),
            limits,
        }
    }

    /// [force, force rate, stroke] as fractions of their limits (0 where unlimited).
    pub fn fractions(&self) -> [f64; 3] {
        let fraction = |value: f64, limit: f64| {
            if limit.is_finite() {
                value / limit
            } else {
                0.0
            }
        };
        [
            fraction(self.peak_force, self.limits.force),
            fraction(self.peak_force_rate, self.limits.force_rate),
            fraction(self.peak_stroke, self.limits.stroke),
        ]
    }
}
