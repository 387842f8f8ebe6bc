//! One frontal crash in the closed loop: [`run_crash`] settles the occupant on the seat, runs the
//! crash and returns a [`CrashResult`] with the recorded signals, the injury criteria and the
//! checks of the run.
//!
//! # Phases
//!
//! 1. **Settling** before the crash. The spec's initial state has the occupant just touching
//!    the cushion with every spring at rest: not in equilibrium, since gravity still has to
//!    compress the cushion and bend the spine, arms and legs. So the run first integrates for
//!    [`DEFAULT_SETTLE_DURATION`] = 0.3 s with w = 0 and the retractor locked
//!    ([`Restraint::locked`] at the spec's initial payout; the actuator's weight
//!    m_actuator g keeps the webbing snug like a retractor's winding spring). The arms and
//!    shanks swing at about 1.5 Hz with ζ about 0.2 on the model's own joint damping, far too
//!    slowly to come to rest in 0.3 s, so this phase adds a numerical drag -α M qd
//!    ([`DEFAULT_SETTLE_DRAG`], α = 15 1/s, about critical for them), which changes the path to
//!    equilibrium but not the equilibrium. Even so they still move at about 0.4 rad/s after
//!    0.3 s, so settling ends with Newton's method on the static equilibrium
//!    f(q, qd = 0, u(q), w = 0) = 0 (the model's force Jacobians plus the retractor law's), from
//!    the settled positions, to a largest acceleration below [`EQUILIBRIUM_TOLERANCE`]; the
//!    velocities are then zero. [`Settling`] reports the dynamic phase's last speed, whether
//!    Newton converged (if not, the dynamic state is kept) and the residual acceleration.
//! 2. **Crash**, from t = 0 (or the pulse's start, if earlier) over the pulse's duration plus
//!    an optional margin (default 0), rounded up to a whole number of output intervals. The
//!    energy accounts start at zero. The retractor locks where the belt is: a locked
//!    restraint's lock position is set so that its force continues from the settling phase's
//!    (s_lock = s - u / k); the controller starts from the same force (xi = u / gain), so u has
//!    no jump at t = 0. The reference a_ref is built from the pulse for every restraint (tracked
//!    by the controller, recorded otherwise); when its plateau outlasts the pulse (the default
//!    pulse with 0.30 m of travel: A = 101.8 m/s^2 until 164.7 ms), a margin shows the rest of
//!    the ride-down.
//!
//! # Integration
//!
//! The closed loop is stiff (the 0.1 kg belt-actuator body between the belt damper and the
//! locked retractor or the integral controller), so both phases use the linearly implicit
//! Rosenbrock-W method ROS34PW2 with the loop's analytic Jacobian
//! ([`ClosedLoop`]'s [`OdeSystem::jacobian`](occupant_runtime::OdeSystem::jacobian)), one
//! Jacobian for up to 4 steps, interpolating the output times (0.1 ms) instead of landing on
//! them. The crash ([`default_integrator`]) runs at rtol 4e-5 and atol 1e-7 on every component
//! but the energy accounts (m, rad, m/s, rad/s), steps down to 1e-14 s; the settling phase at
//! rtol 1e-3 and atol 1e-5, since Newton's method ends it. The tolerances come from a tolerance
//! study of the chest acceleration against Dormand-Prince 5(4) at rtol 1e-7 (the test
//! `tolerance_study` in `runtime/analysis/tests/closed_loop.rs`, figures in the README): at the default the injury criteria
//! (CFC 180 peak and a3ms) are within 1e-3 g of it, the unfiltered chest resultant within
//! 0.04 g (largest difference) / 1e-3 g (RMS) in the uncontrolled crash and 0.4 g / 0.012 g in
//! the controlled one, the largest differences at the belt's slip reversals and the contact
//! switches. The energy accounts are quadratures of the loop (Simpson's rule on each step, see
//! [`ClosedLoop`]); the energy balance then closes to about 2e-6 and 7e-6 (Dormand-Prince at
//! rtol 1e-7, still available as [`Method::DormandPrince`], to 5e-12 and 3e-9).
//!
//! # Criteria and checks
//!
//! Chest resultant after CFC 180 with its peak and a3ms (cumulative and single window), the
//! belt force after CFC 60, the chest's forward excursion relative to the vehicle, the seat
//! check ([`SeatCheck`]), the tracking error of the controller, the energy balance, and the
//! smallest contact or belt force.

use std::f64::consts::TAU;
use std::path::Path;

use occupant_generated::{CoordinateKind, ModelInfo};
use occupant_runtime::csv_io;
use occupant_runtime::naming::state_label;
use occupant_runtime::{
    integrate, AbsoluteTolerance, Error, Method, NamedValues, Rosenbrock, Stats, StepControl,
    System,
};

use super::actuator::ActuatorUsage;
use super::cfc::{cfc_filter_with, ChannelFrequencyClass, FilterConstant};
use super::chest_axes::ChestAxes;
use super::closed_loop::{
    Channels, ClosedLoop, ClosedLoopError, ClosedLoopResult, LoopSignals, StateLayout,
};
use super::error::{require, Result as CrashResultOf};
use super::injury::{a3ms_cumulative, a3ms_single_window, forward_excursion, peak};
use super::pulse::Pulse;
use super::reference::{ReferenceDeceleration, ReferenceSettings};
use super::restraint::{Restraint, LOCKED_DAMPING, LOCKED_STIFFNESS};
use super::sampled::SampledController;
use super::window::CrashWindow;
use crate::at_rest::without_contact_friction;
use crate::roles::{self, Role};

/// Default length of the settling phase (s).
pub const DEFAULT_SETTLE_DURATION: f64 = 0.3;

/// Default numerical drag while settling (1/s): about critical damping for the slowest
/// modes, the arms and shanks swinging at about 1.5 Hz (10 rad/s), which the model's own joint
/// damping (ζ about 0.2) would leave swinging for seconds.
pub const DEFAULT_SETTLE_DRAG: f64 = 15.0;

/// Default time between recorded samples (s): 0.1 ms, 10 kHz (SAE J211 asks at least 10 x the
/// CFC's -3 dB frequency for CFC 180 and 60).
pub const DEFAULT_OUTPUT_INTERVAL: f64 = 1e-4;

/// Time after which the controller's tracking error counts (s): the belt first has to take up
/// the load.
pub const TRACKING_START: f64 = 0.02;

/// Largest excursion (m) of a translation coordinate from its value at the start of a phase
/// before the run counts as diverged: the interior is about 1 m long.
pub const DIVERGENCE_TRANSLATION: f64 = 2.0;
/// Largest excursion (rad) of a rotation coordinate from its start value: one full turn.
pub const DIVERGENCE_ROTATION: f64 = TAU;
/// Largest speed (m/s or rad/s) of any coordinate.
pub const DIVERGENCE_SPEED: f64 = 1e3;

/// The default integrator of the crash: Rosenbrock-W ROS34PW2 with the closed loop's analytic
/// Jacobian, rtol 4e-5, atol 1e-7, one Jacobian for up to 4 steps, steps down to 1e-14 s, at
/// most 10 million steps (see the module documentation).
pub fn default_integrator() -> Method {
    rosenbrock(4e-5, 1e-7)
}

/// The default integrator of the settling phase: [`default_integrator`] at rtol 1e-3 and atol
/// 1e-5. The path to equilibrium does not matter (Newton's method ends the phase), only that
/// the occupant comes close to rest.
fn default_settle_integrator() -> Method {
    rosenbrock(1e-3, 1e-5)
}

/// ROS34PW2 at `rtol` and uniform `atol` with the limits of [`default_integrator`].
fn rosenbrock(rtol: f64, atol: f64) -> Method {
    Method::Rosenbrock(Rosenbrock {
        control: StepControl {
            rtol,
            atol: AbsoluteTolerance::Uniform(atol),
            min_step: 1e-14,
            max_steps: 10_000_000,
            ..StepControl::default()
        },
        jacobian_reuse: 4,
    })
}

/// How a crash is run.
#[derive(Debug, Clone, PartialEq)]
pub struct CrashSettings {
    /// Settling time before the crash (s, finite, >= 0; 0 starts from the spec's state).
    pub settle_duration: f64,
    /// Whether to finish settling with Newton's method on the static equilibrium.
    pub settle_to_equilibrium: bool,
    /// The belt law while settling; a locked retractor.
    pub settling_retractor: Restraint,
    /// The numerical drag α (1/s, finite, >= 0) while settling (see
    /// [`ClosedLoop::with_drag`]); 0 settles on the model's own damping alone.
    pub settle_drag: f64,
    /// Extra time after the end of the crash (s, finite, >= 0).
    pub margin: f64,
    /// Time between recorded samples (s, finite, > 0).
    pub output_interval: f64,
    /// The integrator of the crash.
    pub integrator: Method,
    /// The integrator of the settling phase.
    pub settle_integrator: Method,
    /// How the reference deceleration a_ref is built (available travel, grid).
    pub reference: ReferenceSettings,
    /// The CFC filters' design constant for the criteria and the exported filtered signals.
    pub filter_constant: FilterConstant,
}

impl Default for CrashSettings {
    /// 0.3 s settling ([`DEFAULT_SETTLE_DURATION`]) with [`Restraint::locked`] and a drag of
    /// 15 1/s ([`DEFAULT_SETTLE_DRAG`]), finished by Newton's method on the static equilibrium;
    /// no margin (0 s); samples every 0.1 ms ([`DEFAULT_OUTPUT_INTERVAL`]); the crash by
    /// [`default_integrator`] (ROS34PW2 at rtol 4e-5, atol 1e-7) and the settling by ROS34PW2
    /// at rtol 1e-3, atol 1e-5 (see the module documentation); [`ReferenceSettings::default`]
    /// (0.30 m of travel, a 1e-4 s grid); SAE J211's filter constant 2.0775
    /// ([`FilterConstant::SaeJ211`]).
    fn default() -> Self {
        Self {
            settle_duration: DEFAULT_SETTLE_DURATION,
            settle_to_equilibrium: true,
            settling_retractor: Restraint::locked(),
            settle_drag: DEFAULT_SETTLE_DRAG,
            margin: 0.0,
            output_interval: DEFAULT_OUTPUT_INTERVAL,
            integrator: default_integrator(),
            settle_integrator: default_settle_integrator(),
            reference: ReferenceSettings::default(),
            filter_constant: FilterConstant::default(),
        }
    }
}

/// The state at the end of the settling phase, the crash's initial state.
#[derive(Debug, Clone, PartialEq)]
pub struct Settling {
    /// How long the dynamic settling lasted (s).
    pub duration: f64,
    /// The largest |qd_i| (m/s or rad/s) at the end of the dynamic settling, before the
    /// equilibrium solve.
    pub dynamic_max_speed: f64,
    /// Whether Newton's method found the static equilibrium (then qd = 0); otherwise the
    /// state is the dynamic settling's.
    pub equilibrium: bool,
    /// The largest |qdd_i| (m/s^2 or rad/s^2) in the crash's initial state with w = 0: how far
    /// from equilibrium the occupant starts.
    pub residual_acceleration: f64,
    /// Positions q (m or rad).
    pub q: Vec<f64>,
    /// Velocities qd (m/s or rad/s).
    pub qd: Vec<f64>,
    /// The largest |qd_i| (m/s or rad/s): how still the occupant sits.
    pub max_speed: f64,
    /// Kinetic energy T (J).
    pub kinetic_energy: f64,
    /// The belt force u (N) the retractor held at the end.
    pub belt_force: f64,
    /// Work of the integrator.
    pub stats: Stats,
}

impl Settling {
    /// The settled state [q; qd]: the crash's initial state.
    pub fn state(&self) -> nalgebra::DVector<f64> {
        nalgebra::DVector::from_iterator(
            self.q.len() + self.qd.len(),
            self.q.iter().chain(&self.qd).copied(),
        )
    }
}

/// Where the diagonal belt lay across the shoulder over a run (m, along the coordinate of role
/// `shoulder_belt`, positive as its joint's axis), against the shoulder's extent (the
/// coordinate's declared range).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShoulderBelt {
    /// The smallest and largest position (m).
    pub least: f64,
    pub most: f64,
    /// The shoulder's extent `[min, max]` (m).
    pub shoulder: [f64; 2],
    /// When the belt first left the shoulder (s), if it did: from there the model, whose belt
    /// still runs across the shoulder, no longer follows the occupant.
    pub off: Option<f64>,
}

/// Whether the pelvis stayed on the seat during the crash.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeatCheck {
    /// The smallest total seat-cushion force (the sum of the outputs of role `seat_forces`)
    /// over the crash (N).
    pub min_seat_force: f64,
    /// When it occurred (s).
    pub time_of_min: f64,
    /// The largest rise of pelvis_z above its value at t = 0 (m; negative when the pelvis only
    /// sank).
    pub max_pelvis_rise: f64,
    /// The pelvis stayed on the seat: the cushion carried a positive force at every sample,
    /// i.e. the occupant never lifted off the cushion entirely.
    pub on_seat: bool,
}

/// The smallest value of the force outputs (unit N: belt tensions and contact forces).
#[derive(Debug, Clone, PartialEq)]
pub struct MinForce {
    /// The output's name.
    pub name: &'static str,
    /// When (s).
    pub t: f64,
    /// Its value (N).
    pub value: f64,
}

/// The recorded crash: per sample the time, closed-loop state, accelerations, outputs, model
/// inputs, reference and energies, plus the settling state and the run's statistics.
#[derive(Debug, Clone)]
pub struct CrashResult {
    info: &'static ModelInfo,
    layout: StateLayout,
    restraint: Restraint,
    reference: ReferenceDeceleration,
    window: CrashWindow,
    /// When the controller stopped and the retractor locked (s), if it did.
    release: Option<f64>,
    settling: Settling,
    stats: Stats,
    time: Vec<f64>,
    state: Vec<f64>,
    acceleration: Vec<f64>,
    outputs: Vec<f64>,
    inputs: Vec<f64>,
    /// Per sample: belt force u (N), pulse w (m/s^2), a_ref (m/s^2), z (m/s^2), and the chest
    /// deceleration the controller read (m/s^2; z but for a sampled controller on an estimate).
    signals: Vec<[f64; 5]>,
    /// Per sample: [T, V] (J).
    energy: Vec<[f64; 2]>,
    /// The outputs of roles `chest_acceleration`, `chest_lateral_acceleration` (if declared) and
    /// `chest_vertical_acceleration`: the axes the criteria filter.
    chest_axes: ChestAxes<usize>,
    chest_position: usize,
    pelvis_height: usize,
    seat_forces: &'static [usize],
    /// The pulse's direction from x towards y (rad): the parameter of role `pulse_angle`,
    /// `None` for a model without it. The field's direction is (cos, sin, 0) of it (checked
    /// when the model is generated).
    pulse_angle: Option<f64>,
    filter_constant: FilterConstant,
    /// The input of role `belt_force`.
    belt_input: usize,
    /// The coordinate of role `belt_payout` and its value at the lock or the start of the crash
    /// (m).
    payout: usize,
    lock_position: f64,
}

/// Runs a crash of `system` under `pulse` with the belt law `restraint`: settling, then the
/// crash recorded every `settings.output_interval`; see the module documentation. The
/// reference a_ref is built from the pulse with `settings.reference` for any restraint
/// (tracked by the controller, recorded for comparison otherwise). Fails on settings out of
/// range, on a model without the channels named in this module and in
/// [`closed_loop`](super::ClosedLoop), and when the simulation fails or diverges (with the time
/// and the state).
pub fn run_crash(
    system: &System,
    pulse: &Pulse,
    restraint: &Restraint,
    settings: &CrashSettings,
) -> ClosedLoopResult<CrashResult> {
    // The restraint and the roles before settling (which checks the settings), so that a bad
    // input fails before any integration; `crash_from` checks them for its other callers.
    restraint.validate()?;
    CrashRoles::resolve(system.info())?;
    let settling = settle(system, settings)?;
    crash_from(system, pulse, restraint, settings, settling, None)
}

/// The outputs the crash's criteria and checks read, from the model's roles.
struct CrashRoles {
    chest_axes: ChestAxes<usize>,
    chest_position: usize,
    pelvis_height: usize,
    seat_forces: &'static [usize],
}

impl CrashRoles {
    fn resolve(info: &'static ModelInfo) -> ClosedLoopResult<Self> {
        const ANALYSIS: &str = "the crash";
        let role = |role| roles::index(info, role, ANALYSIS);
        Ok(Self {
            chest_axes: ChestAxes {
                forward: role(Role::ChestAcceleration)?,
                lateral: role(Role::ChestLateralAcceleration).ok(),
                vertical: role(Role::ChestVerticalAcceleration)?,
            },
            chest_position: role(Role::ChestPosition)?,
            pelvis_height: role(Role::PelvisHeight)?,
            seat_forces: roles::seat_forces(info, ANALYSIS)?,
        })
    }
}

/// The crash phase of [`run_crash`] from `settling`, the controller continuous or, with
/// `sampled`, sampled (see [`sampled`](super::sampled)).
pub(super) fn crash_from(
    system: &System,
    pulse: &Pulse,
    restraint: &Restraint,
    settings: &CrashSettings,
    settling: Settling,
    sampled: Option<&mut SampledController>,
) -> ClosedLoopResult<CrashResult> {
    validate(settings)?;
    restraint.validate()?;
    let info = system.info();
    let CrashRoles {
        chest_axes,
        chest_position,
        pelvis_height,
        seat_forces,
    } = CrashRoles::resolve(info)?;
    // The crash window and the reference come from the CFC 60 pulse (the pulse itself when it
    // is filtered already or an analytic shape); the reference ends with the crash.
    let filtered = pulse.cfc60(settings.filter_constant);
    let window = CrashWindow::of(&filtered);
    let reference =
        ReferenceDeceleration::optimal(&filtered.until(window.end), &settings.reference)?;
    let layout = StateLayout { nq: info.nq() };
    // No step over a row of the pulse, whatever the record's length, start or padding.
    let integrator = settings.integrator.bounded_by(pulse.resolution());

    // The crash.
    let channels = Channels::resolve(info, "the crash")?;
    let payout = channels.payout;
    let lock = match *restraint {
        Restraint::Locked { stiffness, .. } if stiffness > 0.0 => {
            settling.q[payout] - settling.belt_force / stiffness
        }
        _ => settling.q[payout],
    };
    let crash_loop = |restraint: Restraint, lock: f64| -> ClosedLoopResult<ClosedLoop> {
        Ok(
            ClosedLoop::crash(system, pulse, restraint, Some(&reference))?
                .with_lock_position(lock)
                .with_trigger(window.trigger),
        )
    };
    let ode = crash_loop(*restraint, lock)?;
    let probe = crash_loop(*restraint, lock)?;
    let mut x = ode.initial_state(
        &settling.q,
        &settling.qd,
        restraint.integrator_state_for(settling.belt_force),
    )?;
    let times = crash_times(pulse, settings);
    // A controller stops pulling when the crash is over: from the first sample at or after
    // the window's end the retractor is locked where the webbing is.
    let release = if restraint.is_controlled() {
        times
            .iter()
            .position(|&t| t >= window.end - 1e-9 * settings.output_interval)
            .filter(|&k| k + 1 < times.len())
    } else {
        None
    };
    let during = &times[..=release.unwrap_or(times.len() - 1)];
    let result = CrashResult {
        info,
        layout,
        restraint: *restraint,
        reference: reference.clone(),
        window,
        release: release.map(|k| times[k]),
        settling,
        stats: Stats::default(),
        time: Vec::with_capacity(times.len()),
        state: Vec::with_capacity(times.len() * layout.dimension()),
        acceleration: Vec::with_capacity(times.len() * info.nq()),
        outputs: Vec::with_capacity(times.len() * info.ny()),
        inputs: Vec::with_capacity(times.len() * info.nu()),
        signals: Vec::with_capacity(times.len()),
        energy: Vec::with_capacity(times.len()),
        chest_axes,
        chest_position,
        pelvis_height,
        seat_forces,
        pulse_angle: roles::index(info, Role::PulseAngle, "the crash")
            .ok()
            .map(|i| system.params()[i]),
        filter_constant: settings.filter_constant,
        belt_input: channels.belt_force,
        payout,
        lock_position: lock,
    };
    let mut recorder = Recorder {
        system,
        probe,
        start: x.clone(),
        divergence: None,
        result,
    };
    match sampled {
        None => {
            let mut ode = ode;
            let outcome = integrate(&mut ode, &integrator, during, &mut x, |t, x| {
                recorder.record(t, x).map(|_| ())
            });
            recorder.result.stats = outcome.map_err(|e| recorder.failure(e))?;
        }
        Some(controller) => {
            let ode = ode.with_sampled_controller();
            x = super::sampled::run(controller, ode, &mut recorder, &integrator, during, x)?;
        }
    }
    if let Some(k) = release {
        // The locked retractor continues the controller's force: u = k (s - s_lock) + c s'.
        let u = recorder.result.signals.last().map_or(0.0, |s| s[0]);
        let limits = restraint.limits();
        let locked = Restraint::Locked {
            stiffness: LOCKED_STIFFNESS,
            damping: LOCKED_DAMPING,
            load_limit: limits.force.is_finite().then_some(limits.force),
        };
        let lock = x[payout] - (u - LOCKED_DAMPING * x[layout.nq + payout]) / LOCKED_STIFFNESS;
        let mut ode = crash_loop(locked, lock)?;
        recorder.probe = crash_loop(locked, lock)?;
        let after = &times[k..];
        let outcome = integrate(&mut ode, &integrator, after, &mut x, |t, x| {
            if t > after[0] {
                recorder.record(t, x)?;
            }
            Ok(())
        });
        let stats = outcome.map_err(|e| recorder.failure(e))?;
        recorder.result.stats += stats;
    }
    Ok(recorder.result)
}

/// Records the samples of a crash into its [`CrashResult`] and watches for divergence.
pub(super) struct Recorder<'s, 'a> {
    system: &'s System<'a>,
    /// Evaluates the loop at the samples (outputs, inputs, accelerations).
    pub(super) probe: ClosedLoop<'s, 'a>,
    start: Vec<f64>,
    divergence: Option<ClosedLoopError>,
    pub(super) result: CrashResult,
}

impl Recorder<'_, '_> {
    /// Records the sample at time `t` (s) and closed-loop state `x`, with the chest
    /// deceleration the controller read equal to the true one until
    /// [`set_reading`](Self::set_reading); fails when the run has diverged.
    pub(super) fn record(&mut self, t: f64, x: &[f64]) -> occupant_runtime::Result<LoopSignals> {
        self.check(t, x)?;
        let result = &mut self.result;
        let (model, p) = (self.system.model(), self.system.params());
        let signals = self.probe.evaluate(t, x, true)?;
        result.time.push(t);
        result.state.extend_from_slice(x);
        result.acceleration.extend_from_slice(self.probe.qdd());
        result.outputs.extend_from_slice(self.probe.outputs());
        result.inputs.extend_from_slice(self.probe.inputs());
        result
            .signals
            .push([signals.u, signals.w, signals.a_ref, signals.z, signals.z]);
        let l = result.layout;
        result.energy.push(model.energy(p, &x[l.q()], &x[l.qd()]));
        Ok(signals)
    }

    /// Sets the chest deceleration (m/s^2) the controller read at the latest recorded sample.
    pub(super) fn set_reading(&mut self, z: f64) {
        if let Some(signals) = self.result.signals.last_mut() {
            signals[4] = z;
        }
    }

    /// Fails, keeping the reason, when `x` at time `t` (s) has left the plausible range.
    pub(super) fn check(&mut self, t: f64, x: &[f64]) -> occupant_runtime::Result<()> {
        let (info, layout) = (self.result.info, self.result.layout);
        halt_on_divergence(&mut self.divergence, info, layout, t, &self.start, x)
    }

    /// The error of a failed integration: the divergence if that stopped it, with what was
    /// happening then (where in the crash window, the last sample's pulse and belt force) and
    /// what to try.
    pub(super) fn failure(&mut self, error: Error) -> ClosedLoopError {
        match self.divergence.take() {
            Some(ClosedLoopError::Diverged { t, reason, state }) => ClosedLoopError::Diverged {
                t,
                reason: format!("{reason} ({})", self.moment(t)),
                state,
            },
            Some(other) => other,
            None => ClosedLoopError::Simulation(error),
        }
    }

    /// Where time `t` (s) lies in the crash, what the last sample held, and what to try.
    fn moment(&self, t: f64) -> String {
        let result = &self.result;
        let window = result.window;
        let ms = |t: f64| format!("{:.1} ms", 1e3 * t);
        let place = if t < window.trigger {
            format!("before the trigger at {}", ms(window.trigger))
        } else if t <= window.end {
            format!(
                "inside the crash window {} to {}",
                ms(window.trigger),
                ms(window.end)
            )
        } else {
            format!(
                "{} after the crash window ended at {}",
                ms(t - window.end),
                ms(window.end)
            )
        };
        let last = result.signals.last().map_or(String::new(), |s| {
            format!(
                "; last sample: pulse {:.1} g, belt force {:.0} N, chest deceleration {:.1} g",
                super::to_g(s[1]),
                s[0],
                super::to_g(s[3])
            )
        });
        let hint = if t > window.end {
            "the occupant left the model's range after the crash: the criteria need only the \
             crash, so cut the record after its end, or check its tail (an offset, a wrong sign)"
        } else if result.restraint.is_controlled() {
            "the controller drove the occupant out of the model's range: try a limited \
             actuator (--actuator car), the true feedback or the EKF (--feedback truth|ekf), or \
             check the pulse's units, sign and offset"
        } else {
            "check the pulse's units, sign and offset, and the parameters"
        };
        format!("{place}{last}; what to try: {hint}")
    }
}

/// The settling phase of [`run_crash`] on its own: from the spec's initial state with w = 0 and
/// `settings.settling_retractor`, for `settings.settle_duration` with the numerical drag, then
/// Newton's method on the static equilibrium (see the module documentation), all without the
/// contacts' friction, which vanishes at rest ([`at_rest`](crate::at_rest)). The crash and the
/// open-loop replays of a reference run start from its state.
pub fn settle(system: &System, settings: &CrashSettings) -> ClosedLoopResult<Settling> {
    let (q0, qd0) = system.initial_state();
    settle_from(system, settings, &q0, &qd0)
}

/// [`settle`] from the positions `q0` (m or rad) and velocities `qd0` (m/s or rad/s) instead of
/// the spec's initial state, the retractor locked at `q0`'s payout: an FMU settles from its
/// states' values at initialization, which an importer may have set.
pub fn settle_from(
    system: &System,
    settings: &CrashSettings,
    q0: &[f64],
    qd0: &[f64],
) -> ClosedLoopResult<Settling> {
    validate(settings)?;
    let system = &without_contact_friction(system);
    let info = system.info();
    let settle = ClosedLoop::settling(system, settings.settling_retractor)?
        .with_drag(settings.settle_drag)?;
    let mut x = settle.initial_state(q0, qd0, 0.0)?;
    let payout = settle.channels().payout;
    let mut settle = settle.with_lock_position(q0[payout]);
    let layout = settle.layout();
    let mut settle_stats = Stats::default();
    if settings.settle_duration > 0.0 {
        let times = sample_times(0.0, settings.settle_duration, 1e-3);
        let start = x.clone();
        let mut divergence = None;
        let outcome = integrate(
            &mut settle,
            &settings.settle_integrator,
            &times,
            &mut x,
            |t, x| halt_on_divergence(&mut divergence, info, layout, t, &start, x),
        );
        settle_stats = outcome.map_err(|e| divergence.unwrap_or(ClosedLoopError::Simulation(e)))?;
    }
    let dynamic_max_speed = max_abs(&x[layout.qd()]);
    let equilibrium = if settings.settle_to_equilibrium {
        static_equilibrium(&settle, system, &x[layout.q()])
    } else {
        None
    };
    if let Some(q) = &equilibrium {
        x[layout.q()].copy_from_slice(q);
        x[layout.qd()].fill(0.0);
    }
    let held = settle.evaluate(settings.settle_duration, &x, false)?;
    let (q_settled, qd_settled) = (x[layout.q()].to_vec(), x[layout.qd()].to_vec());
    let settling = Settling {
        duration: settings.settle_duration,
        dynamic_max_speed,
        equilibrium: equilibrium.is_some(),
        residual_acceleration: max_abs(settle.qdd()),
        max_speed: max_abs(&qd_settled),
        kinetic_energy: system
            .model()
            .energy(system.params(), &q_settled, &qd_settled)[0],
        belt_force: held.u,
        q: q_settled,
        qd: qd_settled,
        stats: settle_stats,
    };

    Ok(settling)
}

fn validate(settings: &CrashSettings) -> CrashResultOf<()> {
    let CrashSettings {
        settle_duration,
        margin,
        output_interval,
        ..
    } = *settings;
    require(
        "settle duration",
        settle_duration,
        settle_duration.is_finite() && settle_duration >= 0.0,
        "must be finite and >= 0 s",
    )?;
    require(
        "margin",
        margin,
        margin.is_finite() && margin >= 0.0,
        "must be finite and >= 0 s",
    )?;
    require(
        "output interval",
        output_interval,
        output_interval.is_finite() && output_interval > 0.0,
        "must be finite and > 0 s",
    )?;
    if settings.settling_retractor.is_controlled() {
        return Err(super::error::CrashError::InvalidParameter {
            name: "settling retractor",
            value: f64::NAN,
            requirement: "must be a locked retractor, not the controller",
        });
    }
    Ok(())
}

/// The largest |v_i| of `v`.
fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m: f64, x| m.max(x.abs()))
}

/// Newton's method, from the positions `q_start`, on the static equilibrium of the settling
/// loop: f(q, qd = 0, u(q), w = 0) = 0 with u the locked retractor's law. The Jacobian is the
/// model's df/dq plus df/du du/dq for the retractor; each step is halved until the
/// acceleration residual max |M^-1 f| drops. Converged when that residual is below
/// [`EQUILIBRIUM_TOLERANCE`]; `None` when it does not converge within
/// [`EQUILIBRIUM_ITERATIONS`] steps or a linear solve fails.
fn static_equilibrium(settle: &ClosedLoop, system: &System, q_start: &[f64]) -> Option<Vec<f64>> {
    let info = system.info();
    let (model, p) = (system.model(), system.params());
    let (nq, nu) = (info.nq(), info.nu());
    let channels = settle.channels();
    let law = settle.restraint();
    let Restraint::Locked {
        stiffness,
        load_limit,
        ..
    } = law
    else {
        return None;
    };
    let lock = settle.lock_position();
    let zero = vec![0.0; nq];
    let mut ws = occupant_runtime::Workspace::new(info);
    let (mut df_dq, mut df_dqd, mut df_du) =
        (vec![0.0; nq * nq], vec![0.0; nq * nq], vec![0.0; nq * nu]);
    let mut inputs = vec![0.0; nu];
    let mut qdd = vec![0.0; nq];
    // The acceleration residual at q, and the input vector used there.
    let mut residual = |q: &[f64], inputs: &mut [f64], qdd: &mut [f64]| -> Option<f64> {
        inputs.fill(0.0);
        inputs[channels.belt_force] = law.belt_force(0.0, q[channels.payout] - lock, 0.0);
        occupant_runtime::forward_dynamics(system, &mut ws, 0.0, q, &zero, inputs, qdd).ok()?;
        Some(max_abs(qdd))
    };
    let mut q = q_start.to_vec();
    let mut current = residual(&q, &mut inputs, &mut qdd)?;
    let mut f = vec![0.0; nq];
    for _ in 0..EQUILIBRIUM_ITERATIONS {
        if current <= EQUILIBRIUM_TOLERANCE {
            return Some(q);
        }
        let mut mass = vec![0.0; nq * nq];
        model.dynamics(p, &q, &zero, &inputs, &mut mass, &mut f);
        model.force_jacobians(p, &q, &zero, &inputs, &mut df_dq, &mut df_dqd, &mut df_du);
        let mut jacobian = nalgebra::DMatrix::from_row_slice(nq, nq, &df_dq);
        let stretch = stiffness * (q[channels.payout] - lock);
        if stretch > 0.0 && load_limit.is_none_or(|limit| stretch < limit) {
            for i in 0..nq {
                jacobian[(i, channels.payout)] += df_du[i * nu + channels.belt_force] * stiffness;
            }
        }
        let step = jacobian
            .lu()
            .solve(&-nalgebra::DVector::from_column_slice(&f))?;
        let mut scale = 1.0;
        let mut trial = q.clone();
        loop {
            for ((t, qi), di) in trial.iter_mut().zip(&q).zip(step.iter()) {
                *t = qi + scale * di;
            }
            let value = residual(&trial, &mut inputs, &mut qdd);
            if let Some(value) = value.filter(|&v| v < current) {
                current = value;
                break;
            }
            scale *= 0.5;
            if scale < 1e-6 {
                return None;
            }
        }
        q = trial;
    }
    (current <= EQUILIBRIUM_TOLERANCE).then_some(q)
}

/// Newton's method on the static equilibrium stops when the largest acceleration is below this
/// (m/s^2 or rad/s^2).
pub const EQUILIBRIUM_TOLERANCE: f64 = 1e-9;

/// The most Newton steps on the static equilibrium.
const EQUILIBRIUM_ITERATIONS: usize = 50;

/// The sample times (s) of the crash on `pulse` with `settings`: from t = 0 (or the pulse's
/// start, if earlier) to the pulse's end plus the margin, every output interval.
pub fn crash_times(pulse: &Pulse, settings: &CrashSettings) -> Vec<f64> {
    let t0 = pulse.start().min(0.0);
    sample_times(t0, pulse.end() + settings.margin, settings.output_interval)
}

/// t0, t0 + dt, ... up to the first whole multiple of dt at or after `end`.
fn sample_times(t0: f64, end: f64, dt: f64) -> Vec<f64> {
    let n = (((end - t0) / dt) * (1.0 - 1e-12)).ceil().max(1.0) as usize;
    (0..=n).map(|k| t0 + k as f64 * dt).collect()
}

/// Stores a [`ClosedLoopError::Diverged`] in `divergence` and stops the integration (with an
/// error that the caller replaces by the stored one) when a coordinate of `x` has left the
/// plausible range around `start` or moves implausibly fast.
fn halt_on_divergence(
    divergence: &mut Option<ClosedLoopError>,
    info: &'static ModelInfo,
    layout: StateLayout,
    t: f64,
    start: &[f64],
    x: &[f64],
) -> occupant_runtime::Result<()> {
    let mut reason = None;
    for (i, coordinate) in info.coordinates.iter().enumerate() {
        let (limit, unit) = match coordinate.kind {
            CoordinateKind::Translation => (DIVERGENCE_TRANSLATION, "m"),
            CoordinateKind::Rotation => (DIVERGENCE_ROTATION, "rad"),
        };
        let moved = x[i] - start[i];
        let speed = x[layout.nq + i];
        if moved.abs() > limit {
            reason = Some(format!(
                "coordinate {} moved {moved} {unit}, more than {limit} {unit}",
                coordinate.name
            ));
        } else if speed.abs() > DIVERGENCE_SPEED {
            reason = Some(format!(
                "coordinate {} moves at {speed} {unit}/s, more than {DIVERGENCE_SPEED}",
                coordinate.name
            ));
        }
        if reason.is_some() {
            break;
        }
    }
    let Some(reason) = reason else {
        return Ok(());
    };
    let state = closed_loop_state(info, layout, x);
    *divergence = Some(ClosedLoopError::Diverged {
        t,
        reason,
        state: state.clone(),
    });
    Err(Error::NonFiniteState { t, state })
}

/// `x` with the closed loop's component names.
fn closed_loop_state(info: &'static ModelInfo, layout: StateLayout, x: &[f64]) -> NamedValues {
    const EXTRA: [&str; 4] = ["xi", "W_u", "W_w", "D"];
    NamedValues::new(x, |i| {
        if i < 2 * layout.nq {
            state_label(info, i)
        } else {
            EXTRA[i - 2 * layout.nq].to_owned()
        }
    })
}

impl CrashResult {
    /// The model the run belongs to.
    pub fn info(&self) -> &'static ModelInfo {
        self.info
    }

    /// The belt law of the crash.
    pub fn restraint(&self) -> Restraint {
        self.restraint
    }

    /// The reference deceleration of the pulse (tracked by the controller).
    pub fn reference(&self) -> &ReferenceDeceleration {
        &self.reference
    }

    /// The state at the end of settling: the crash's initial state.
    pub fn settling(&self) -> &Settling {
        &self.settling
    }

    /// Work of the integrator in the crash phase.
    pub fn stats(&self) -> Stats {
        self.stats
    }

    /// Adds the work of one stretch of the crash (a sampled loop's interval).
    pub(super) fn add_stats(&mut self, stats: Stats) {
        self.stats += stats;
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.time.len()
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }

    /// Sample times (s), uniformly spaced by the output interval.
    pub fn times(&self) -> &[f64] {
        &self.time
    }

    /// The closed-loop state [q; qd; xi; W_u; W_w; D] at sample `k`.
    pub fn state(&self, k: usize) -> &[f64] {
        let n = self.layout.dimension();
        &self.state[k * n..(k + 1) * n]
    }

    /// Positions q at sample `k` (m or rad).
    pub fn q(&self, k: usize) -> &[f64] {
        &self.state(k)[self.layout.q()]
    }

    /// Velocities qd at sample `k` (m/s or rad/s).
    pub fn qd(&self, k: usize) -> &[f64] {
        &self.state(k)[self.layout.qd()]
    }

    /// Accelerations qdd at sample `k` (m/s^2 or rad/s^2).
    pub fn qdd(&self, k: usize) -> &[f64] {
        let nq = self.info.nq();
        &self.acceleration[k * nq..(k + 1) * nq]
    }

    /// Outputs y at sample `k`, in the order and units of [`ModelInfo::outputs`].
    pub fn outputs(&self, k: usize) -> &[f64] {
        let ny = self.info.ny();
        &self.outputs[k * ny..(k + 1) * ny]
    }

    /// The model inputs (belt force, pulse) at sample `k`, in the model's order.
    pub fn inputs(&self, k: usize) -> &[f64] {
        let nu = self.info.nu();
        &self.inputs[k * nu..(k + 1) * nu]
    }

    /// Output `i` (of [`ModelInfo::outputs`]) at every sample.
    pub fn output(&self, i: usize) -> Vec<f64> {
        let ny = self.info.ny();
        self.outputs.iter().skip(i).step_by(ny).copied().collect()
    }

    fn signal(&self, j: usize) -> Vec<f64> {
        self.signals.iter().map(|s| s[j]).collect()
    }

    fn state_column(&self, i: usize) -> Vec<f64> {
        let n = self.layout.dimension();
        self.state.iter().skip(i).step_by(n).copied().collect()
    }

    /// The belt force u at the retractor (N) at every sample.
    pub fn belt_force(&self) -> Vec<f64> {
        self.signal(0)
    }

    /// The pulse w (m/s^2) at every sample.
    pub fn pulse(&self) -> Vec<f64> {
        self.signal(1)
    }

    /// The pulse's direction from x towards y (rad; `None` for a model without role
    /// `pulse_angle`, whose pulse is along its field's fixed direction): the vehicle accelerates
    /// by -w (cos, sin, 0) of it.
    pub fn pulse_angle(&self) -> Option<f64> {
        self.pulse_angle
    }

    /// The reference a_ref (m/s^2) at every sample.
    pub fn reference_values(&self) -> Vec<f64> {
        self.signal(2)
    }

    /// The chest's forward deceleration z = -a_chest_x (m/s^2, unfiltered: the controlled
    /// signal) at every sample.
    pub fn chest_deceleration(&self) -> Vec<f64> {
        self.signal(3)
    }

    /// The chest deceleration the controller read (m/s^2) at every sample: z for the continuous
    /// controller and the locked retractor, the sampled true value or estimate for a sampled
    /// controller.
    pub fn controller_reading(&self) -> Vec<f64> {
        self.signal(4)
    }

    /// The belt paid out since the lock or the start of the crash (m; negative when reeled
    /// in) at every sample.
    pub fn payout_since_start(&self) -> Vec<f64> {
        self.state_column(self.payout)
            .into_iter()
            .map(|s| s - self.lock_position)
            .collect()
    }

    /// The controller's command u_c (N) at every sample (see
    /// [`Restraint::command`]); 0 for a locked retractor.
    pub fn command(&self) -> Vec<f64> {
        let restraint = self.restraint;
        let release = self.release.unwrap_or(f64::INFINITY);
        self.controller_state()
            .into_iter()
            .zip(&self.time)
            .map(|(xi, &t)| {
                if t > release {
                    0.0
                } else {
                    restraint.command(xi)
                }
            })
            .collect()
    }

    /// The outputs of roles `chest_acceleration`, `chest_lateral_acceleration` and
    /// `chest_vertical_acceleration` (indices of [`ModelInfo::outputs`]): the chest's forward,
    /// lateral (where declared) and vertical accelerations (m/s^2, inertial, y left, z up).
    pub fn chest_axes(&self) -> &ChestAxes<usize> {
        &self.chest_axes
    }

    /// The chest's forward position (m, the output of role `chest_position`) at every sample.
    pub fn chest_positions(&self) -> Vec<f64> {
        self.output(self.chest_position)
    }

    /// The webbing's payout rate at the retractor (m/s; negative while reeled in) at sample
    /// `k`.
    pub fn payout_rate(&self, k: usize) -> f64 {
        self.qd(k)[self.payout]
    }

    /// The crash window of the run's pulse (the controller acts inside it).
    pub fn window(&self) -> CrashWindow {
        self.window
    }

    /// When the controller stopped pulling and the retractor locked (s): the first sample at
    /// or after the window's end; `None` for a locked retractor or a run that ends first.
    pub fn release(&self) -> Option<f64> {
        self.release
    }

    /// How close the run came to its actuator's limits while it commanded (up to the
    /// [`release`](Self::release)): the command's peak and rate, the webbing reel-in since the
    /// start.
    pub fn actuator_usage(&self) -> ActuatorUsage {
        let force = if self.restraint.is_controlled() {
            self.command()
        } else {
            self.belt_force()
        };
        // While the controller commands: up to its release.
        let n = self
            .release
            .map_or(self.len(), |r| self.time.partition_point(|&t| t <= r));
        ActuatorUsage::from_samples(
            &self.time[..n],
            &force[..n],
            &self.payout_since_start()[..n],
            self.restraint.limits(),
        )
    }

    /// The controller state xi (m/s) at every sample.
    pub fn controller_state(&self) -> Vec<f64> {
        self.state_column(self.layout.xi())
    }

    /// The belt actuator's work W_u (J) since t = 0 at every sample.
    pub fn work_belt(&self) -> Vec<f64> {
        self.state_column(self.layout.work_belt())
    }

    /// The pulse's work W_w (J) since t = 0 at every sample.
    pub fn work_pulse(&self) -> Vec<f64> {
        self.state_column(self.layout.work_pulse())
    }

    /// The work D (J) done on dampers, contacts and the belt since t = 0 at every sample.
    pub fn dissipated(&self) -> Vec<f64> {
        self.state_column(self.layout.dissipated())
    }

    /// Kinetic energy T (J) at every sample.
    pub fn kinetic_energy(&self) -> Vec<f64> {
        self.energy.iter().map(|e| e[0]).collect()
    }

    /// Potential energy V (J) at every sample.
    pub fn potential_energy(&self) -> Vec<f64> {
        self.energy.iter().map(|e| e[1]).collect()
    }

    /// The energy balance's residual T + V (t) - T + V (0) + D - W_u - W_w (J) at every sample:
    /// zero but for integration error.
    pub fn energy_residual(&self) -> Vec<f64> {
        let e0 = self.energy.first().map_or(0.0, |e| e[0] + e[1]);
        let l = self.layout;
        (0..self.len())
            .map(|k| {
                let x = self.state(k);
                let e = self.energy[k];
                e[0] + e[1] - e0 + x[l.dissipated()] - x[l.work_belt()] - x[l.work_pulse()]
            })
            .collect()
    }

    /// The run's energy scale (J): the largest of |T + V - T + V (0)|, |D|, |W_u| and |W_w|
    /// over all samples.
    pub fn energy_scale(&self) -> f64 {
        let e0 = self.energy.first().map_or(0.0, |e| e[0] + e[1]);
        let l = self.layout;
        (0..self.len()).fold(0.0, |m: f64, k| {
            let x = self.state(k);
            let de = (self.energy[k][0] + self.energy[k][1] - e0).abs();
            m.max(de)
                .max(x[l.dissipated()].abs())
                .max(x[l.work_belt()].abs())
                .max(x[l.work_pulse()].abs())
        })
    }

    /// The largest |energy residual| (J) over all samples.
    pub fn largest_energy_residual(&self) -> f64 {
        self.energy_residual()
            .iter()
            .fold(0.0, |m: f64, r| m.max(r.abs()))
    }

    /// The largest |energy residual| relative to the run's [`energy_scale`](Self::energy_scale)
    /// (absolute when the scale is zero).
    pub fn energy_balance_error(&self) -> f64 {
        let (worst, scale) = (self.largest_energy_residual(), self.energy_scale());
        if scale > 0.0 {
            worst / scale
        } else {
            worst
        }
    }

    /// The filter constant of the run's criteria.
    pub fn filter_constant(&self) -> FilterConstant {
        self.filter_constant
    }

    /// The chest's accelerations (m/s^2, inertial) on its axes, each after the CFC 180 filter.
    pub fn chest_axes_cfc180(&self) -> CrashResultOf<ChestAxes<Vec<f64>>> {
        self.chest_axes.try_map(|&i| {
            cfc_filter_with(
                ChannelFrequencyClass::Cfc180,
                self.filter_constant,
                &self.time,
                &self.output(i),
            )
        })
    }

    /// The chest's resultant acceleration (m/s^2) as SAE J211 forms it: each axis filtered at
    /// CFC 180 ([`chest_axes_cfc180`](Self::chest_axes_cfc180)), then sqrt(x^2 + z^2), or
    /// sqrt(x^2 + y^2 + z^2) where the model declares the lateral axis.
    pub fn chest_resultant_cfc180(&self) -> CrashResultOf<Vec<f64>> {
        Ok(self.chest_axes_cfc180()?.resultant())
    }

    /// The peak of the CFC 180 chest resultant (m/s^2).
    pub fn chest_peak(&self) -> CrashResultOf<f64> {
        peak(&self.chest_resultant_cfc180()?)
    }

    /// The cumulative 3 ms criterion (FMVSS 208) of the CFC 180 chest resultant (m/s^2).
    pub fn chest_a3ms_cumulative(&self) -> CrashResultOf<f64> {
        a3ms_cumulative(&self.time, &self.chest_resultant_cfc180()?)
    }

    /// The single-window 3 ms criterion of the CFC 180 chest resultant (m/s^2).
    pub fn chest_a3ms_single_window(&self) -> CrashResultOf<f64> {
        a3ms_single_window(&self.time, &self.chest_resultant_cfc180()?)
    }

    /// The belt force u at the retractor (N) after the CFC 60 filter.
    pub fn belt_force_cfc60(&self) -> CrashResultOf<Vec<f64>> {
        cfc_filter_with(
            ChannelFrequencyClass::Cfc60,
            self.filter_constant,
            &self.time,
            &self.belt_force(),
        )
    }

    /// The chest's forward excursion relative to the vehicle (m): the largest chest_x minus its
    /// value at t = 0.
    pub fn chest_excursion(&self) -> CrashResultOf<f64> {
        forward_excursion(&self.output(self.chest_position))
    }

    /// The head's lateral excursion relative to the vehicle, where the model declares the head's
    /// lateral position (role `head_lateral_position`): the largest |y - y(0)| (m) with its sign
    /// (positive to the left) and its time (s).
    pub fn head_lateral_excursion(&self) -> Option<(f64, f64)> {
        let i = roles::index(self.info, Role::HeadLateralPosition, "the crash").ok()?;
        let y = self.output(i);
        let y0 = *y.first()?;
        let k = (0..y.len()).max_by(|&a, &b| (y[a] - y0).abs().total_cmp(&(y[b] - y0).abs()))?;
        Some((y[k] - y0, self.time[k]))
    }

    /// Where the diagonal belt lay across the shoulder, for a model that declares it (role
    /// `shoulder_belt`); see [`ShoulderBelt`].
    pub fn shoulder_belt(&self) -> Option<ShoulderBelt> {
        let i = roles::index(self.info, Role::ShoulderBelt, "the crash").ok()?;
        let shoulder = self.info.coordinates[i].range;
        let mut belt = ShoulderBelt {
            least: f64::INFINITY,
            most: f64::NEG_INFINITY,
            shoulder,
            off: None,
        };
        for k in 0..self.len() {
            let s = self.q(k)[i];
            belt.least = belt.least.min(s);
            belt.most = belt.most.max(s);
            if belt.off.is_none() && !(shoulder[0]..=shoulder[1]).contains(&s) {
                belt.off = Some(self.time[k]);
            }
        }
        Some(belt)
    }

    /// Whether the pelvis stayed on the seat; see [`SeatCheck`].
    pub fn seat_check(&self) -> SeatCheck {
        let mut check = SeatCheck {
            min_seat_force: f64::INFINITY,
            time_of_min: f64::NAN,
            max_pelvis_rise: f64::NEG_INFINITY,
            on_seat: false,
        };
        let z0 = self.outputs.get(self.pelvis_height).copied().unwrap_or(0.0);
        for k in 0..self.len() {
            let y = self.outputs(k);
            let force: f64 = self.seat_forces.iter().map(|&i| y[i]).sum();
            if force < check.min_seat_force {
                check.min_seat_force = force;
                check.time_of_min = self.time[k];
            }
            check.max_pelvis_rise = check.max_pelvis_rise.max(y[self.pelvis_height] - z0);
        }
        check.on_seat = check.min_seat_force > 0.0;
        check
    }

    /// The RMS of the tracking error z - a_ref over the samples of the crash window from `from`
    /// (s) after its trigger to its end, relative to the plateau A (not finite for a pulse
    /// whose plateau is 0).
    pub fn tracking_error(&self, from: f64) -> f64 {
        let (start, end) = (self.window.trigger + from, self.window.end);
        let (mut sum, mut n) = (0.0, 0usize);
        for (k, &t) in self.time.iter().enumerate() {
            if t >= start && t <= end {
                let [_, _, a_ref, z, _] = self.signals[k];
                sum += (z - a_ref).powi(2);
                n += 1;
            }
        }
        (sum / n.max(1) as f64).sqrt() / self.reference.plateau()
    }

    /// The smallest sample of the outputs in N (belt tensions and contact forces), if any.
    pub fn min_force(&self) -> Option<MinForce> {
        let mut best: Option<MinForce> = None;
        for (i, output) in self.info.outputs.iter().enumerate() {
            if output.unit != "N" {
                continue;
            }
            for (k, &t) in self.time.iter().enumerate() {
                let value = self.outputs(k)[i];
                if best.as_ref().is_none_or(|b| value < b.value) {
                    best = Some(MinForce {
                        name: output.name,
                        t,
                        value,
                    });
                }
            }
        }
        best
    }

    /// Writes a CSV file with a header of `name [unit]` fields: `t [s]`, the coordinates, their
    /// velocities `d_<name>` and accelerations `dd_<name>`, the outputs, the model inputs,
    /// `a_ref [m/s^2]`, `z [m/s^2]` (chest forward deceleration), `z_read [m/s^2]` (what the
    /// controller read: z, or a sampled controller's estimate of it), `xi [m/s]`, `W_u [J]`,
    /// `W_w [J]`, `D [J]`, `kinetic_energy [J]`, `potential_energy [J]`,
    /// `energy_residual [J]`, and the filtered signals of the criteria: the chest's axes (two, or three with the lateral)
    /// `<output>_cfc180 [m/s^2]` and their resultant `chest_resultant_cfc180 [m/s^2]`, and the
    /// belt force `<input>_cfc60 [N]`. Numbers round-trip exactly. The file is written beside
    /// `path` under a temporary name and renamed into place, so `path` never holds a partial
    /// file.
    pub fn write_csv(&self, path: impl AsRef<Path>) -> ClosedLoopResult<()> {
        let l = self.layout;
        let axes = self.chest_axes_cfc180()?;
        let resultant = axes.resultant();
        let belt = self.belt_force_cfc60()?;
        let outputs = &self.info.outputs;
        let belt_input = self.info.inputs[self.belt_input].name;
        let mut header = csv_io::model_columns(self.info);
        header.extend(
            [
                "a_ref [m/s^2]",
                "z [m/s^2]",
                "z_read [m/s^2]",
                "xi [m/s]",
                "W_u [J]",
                "W_w [J]",
                "D [J]",
                "kinetic_energy [J]",
                "potential_energy [J]",
                "energy_residual [J]",
            ]
            .map(str::to_owned),
        );
        header.extend(
            self.chest_axes
                .iter()
                .map(|&i| format!("{}_cfc180 [m/s^2]", outputs[i].name)),
        );
        header.extend([
            "chest_resultant_cfc180 [m/s^2]".to_owned(),
            format!("{belt_input}_cfc60 [N]"),
        ]);
        let residual = self.energy_residual();
        let rows = (0..self.len()).map(|k| {
            let state = self.state(k);
            let [_, _, a_ref, chest, z_read] = self.signals[k];
            std::iter::once(self.time[k])
                .chain(self.q(k).iter().copied())
                .chain(self.qd(k).iter().copied())
                .chain(self.qdd(k).iter().copied())
                .chain(self.outputs(k).iter().copied())
                .chain(self.inputs(k).iter().copied())
                .chain([
                    a_ref,
                    chest,
                    z_read,
                    state[l.xi()],
                    state[l.work_belt()],
                    state[l.work_pulse()],
                    state[l.dissipated()],
                ])
                .chain(self.energy[k])
                .chain([residual[k]])
                .chain(axes.iter().map(move |a| a[k]))
                .chain([resultant[k], belt[k]])
        });
        Ok(csv_io::write_csv(path.as_ref(), &header, rows)?)
    }
}
