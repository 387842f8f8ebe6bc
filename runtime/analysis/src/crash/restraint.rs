//! Belt-force laws at the retractor: the belt force u (N) that the actuator applies, pulling the
//! belt back into the retractor. A belt cannot push, so every law gives u >= 0.
//!
//! - [`Restraint::Controlled`]: the integral controller C(s) = gain / s of van der Laan et al.
//!   (ACC 2007, Sec. II-B, gain 5e5) on the tracking error e = a_ref(t) - z, where
//!   z = -a_chest_x is the chest's forward deceleration (inertial; positive in a frontal crash),
//!   within the limits of its actuator ([`ActuatorLimits`]). Its state is the integral xi (m/s)
//!   of e: the command u_c = clamp(gain xi, 0, force limit), xi' = e clamped to
//!   ± force-rate limit / gain, so that |du_c/dt| stays within the rate limit. While u_c is
//!   saturated, or the spool's end stop holds the webbing, and e pushes further, xi' = 0
//!   (conditional integration, the usual anti-windup), so the controller leaves saturation as
//!   soon as e changes sign. The belt force is u = max(u_c - stop reaction, 0) (see
//!   [`ActuatorLimits::stop_reaction`]). u is a function of the state (xi, the payout), not of
//!   z, so there is no algebraic loop: u is known before the accelerations that z needs are
//!   computed. A sampled controller integrates the same law by forward Euler between samples
//!   ([`sampled`](super::sampled)).
//! - [`Restraint::Locked`]: an uncontrolled retractor that locks when the crash begins (the
//!   vehicle-sensitive lock of a real retractor): u = clamp(k (s - s_lock) + c s', 0, limit)
//!   with s the belt paid out of the retractor (the model's `belt_payout`), s_lock its value at
//!   the lock, k and c the stiffness and damping of the locked spool and webbing pack, and an
//!   optional load limiter capping u.

use super::actuator::ActuatorLimits;
use super::error::{require, Result};

/// The paper's controller gain (N per m/s, i.e. N s / m: the force per unit of integrated
/// acceleration error): C(s) = 5e5 / s.
pub const PAPER_GAIN: f64 = 5e5;

/// Default stiffness (N/m) of a locked retractor: spool, film spool and webbing pack.
/// approx.: stiff compared with the webbing span (1.5e5 N/m in the design model).
pub const LOCKED_STIFFNESS: f64 = 1e6;

/// Default damping (N s/m) of a locked retractor. approx.
pub const LOCKED_DAMPING: f64 = 500.0;

/// A typical load limiter's force (N): 4 kN (facts: load limiters 2-6 kN, 4 kN typical).
pub const TYPICAL_LOAD_LIMIT: f64 = 4_000.0;

/// The belt-force law at the retractor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Restraint {
    /// Integral control of the chest deceleration within the actuator's limits: see the
    /// module documentation.
    Controlled {
        /// Integrator gain (N s/m, finite, > 0); the paper's is [`PAPER_GAIN`].
        gain: f64,
        /// The actuator's limits ([`ActuatorLimits::NONE`] in the paper).
        limits: ActuatorLimits,
    },
    /// A locked retractor: u = clamp(k (s - s_lock) + c s', 0, load_limit).
    Locked {
        /// k (N/m, finite, >= 0).
        stiffness: f64,
        /// c (N s/m, finite, >= 0).
        damping: f64,
        /// The load limiter's force (N, finite, > 0), or none.
        load_limit: Option<f64>,
    },
}

impl Restraint {
    /// The paper's controller: gain [`PAPER_GAIN`], no actuator limits.
    pub fn paper_controller() -> Self {
        Self::controller(ActuatorLimits::NONE)
    }

    /// The paper's gain on an actuator with `limits`.
    pub fn controller(limits: ActuatorLimits) -> Self {
        Self::Controlled {
            gain: PAPER_GAIN,
            limits,
        }
    }

    /// The actuator limits of the controller; none for a locked retractor (its load limiter is
    /// part of its law).
    pub fn limits(&self) -> ActuatorLimits {
        match *self {
            Self::Controlled { limits, .. } => limits,
            Self::Locked { .. } => ActuatorLimits::NONE,
        }
    }

    /// The locked retractor with the default [`LOCKED_STIFFNESS`] and [`LOCKED_DAMPING`] and no
    /// load limiter.
    pub fn locked() -> Self {
        Self::Locked {
            stiffness: LOCKED_STIFFNESS,
            damping: LOCKED_DAMPING,
            load_limit: None,
        }
    }

    /// The default locked retractor with a load limiter at `limit` N (e.g.
    /// [`TYPICAL_LOAD_LIMIT`]).
    pub fn load_limited(limit: f64) -> Self {
        Self::Locked {
            stiffness: LOCKED_STIFFNESS,
            damping: LOCKED_DAMPING,
            load_limit: Some(limit),
        }
    }

    /// Whether this is the controller (it then needs a reference and integrates xi).
    pub fn is_controlled(&self) -> bool {
        matches!(self, Self::Controlled { .. })
    }

    /// Checks every setting against its range.
    pub fn validate(&self) -> Result<()> {
        match *self {
            Self::Controlled { gain, limits } => {
                require(
                    "controller gain",
                    gain,
                    gain.is_finite() && gain > 0.0,
                    "must be finite and > 0 N s/m",
                )?;
                limits.validate()
            }
            Self::Locked {
                stiffness,
                damping,
                load_limit,
            } => {
                require(
                    "retractor stiffness",
                    stiffness,
                    stiffness.is_finite() && stiffness >= 0.0,
                    "must be finite and >= 0 N/m",
                )?;
                require(
                    "retractor damping",
                    damping,
                    damping.is_finite() && damping >= 0.0,
                    "must be finite and >= 0 N s/m",
                )?;
                match load_limit {
                    Some(limit) => require(
                        "load limit",
                        limit,
                        limit.is_finite() && limit > 0.0,
                        "must be finite and > 0 N",
                    ),
                    None => Ok(()),
                }
            }
        }
    }

    /// The controller's command u_c (N) at state `xi` (m/s): clamp(gain xi, 0, force limit);
    /// 0 for a locked retractor.
    pub fn command(&self, xi: f64) -> f64 {
        match *self {
            Self::Controlled { gain, limits } => (gain * xi).clamp(0.0, limits.force),
            Self::Locked { .. } => 0.0,
        }
    }

    /// The belt force u (N, >= 0) for the controller state `xi` (m/s; ignored by a locked
    /// retractor), the belt paid out since the lock or the start of the crash `payout`
    /// s - s_lock (m) and its rate `payout_rate` s' (m/s).
    pub fn belt_force(&self, xi: f64, payout: f64, payout_rate: f64) -> f64 {
        match *self {
            Self::Controlled { limits, .. } => {
                (self.command(xi) - limits.stop_reaction(payout, payout_rate)).max(0.0)
            }
            Self::Locked {
                stiffness,
                damping,
                load_limit,
            } => {
                let force = (stiffness * payout + damping * payout_rate).max(0.0);
                load_limit.map_or(force, |limit| force.min(limit))
            }
        }
    }

    /// xi' (m/s^2) for the controller state `xi` (m/s), the tracking error `error` = a_ref - z
    /// (m/s^2) and the payout since the start `payout` (m): `error` clamped to the force-rate
    /// limit over the gain, except 0 while the command is saturated or the end stop holds the
    /// webbing and the error would drive it further (conditional anti-windup). Always 0 for a
    /// locked retractor.
    pub fn integrator_rate(&self, xi: f64, error: f64, payout: f64) -> f64 {
        match *self {
            Self::Controlled { gain, limits } => {
                let demand = gain * xi;
                let pushing = error > 0.0 && (demand >= limits.force || limits.at_stop(payout));
                let releasing = demand <= 0.0 && error < 0.0;
                if pushing || releasing {
                    0.0
                } else {
                    let rate = limits.force_rate / gain;
                    error.clamp(-rate, rate)
                }
            }
            Self::Locked { .. } => 0.0,
        }
    }

    /// The controller state (m/s) that gives belt force `force` (N): `force / gain` (within
    /// the force limit), so a run can hand over from a locked retractor without a jump in u; 0
    /// for a locked retractor.
    pub fn integrator_state_for(&self, force: f64) -> f64 {
        match *self {
            Self::Controlled { gain, limits } => force.min(limits.force) / gain,
            Self::Locked { .. } => 0.0,
        }
    }
}
