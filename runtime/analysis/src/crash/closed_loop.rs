//! The closed loop of van der Laan et al. (ACC 2007, Fig. 3): an occupant model driven by the
//! crash pulse w(t) and by the belt force u of a [`Restraint`], as a first-order system
//! ([`OdeSystem`]) for the integrators.
//!
//! # State
//!
//! x = [q; qd; xi; W_u; W_w; D] (see [`StateLayout`]):
//!
//! - q, qd: the model's coordinates and velocities (m or rad, m/s or rad/s);
//! - xi (m/s): the controller's integral of the tracking error, u = gain xi (constant for a
//!   locked retractor);
//! - three energy accounts (J), quadratures integrated with the motion so that they are about
//!   as accurate as it.
//!   The generated Q_nc(q, qd, u) is affine in the inputs, so it splits exactly into
//!   Q_nc = Q_0 + Q_u + Q_w with Q_0 = Q_nc(q, qd, u = 0, w = 0) (dampers, contacts, belt
//!   tensions and friction), Q_u = Q_nc(u, 0) - Q_0 (the belt actuator) and
//!   Q_w = Q_nc(0, w) - Q_0 (the crash pulse's inertial field). Then
//!   W_u = ∫ Q_u · qd dt is the work of the belt actuator, W_w = ∫ Q_w · qd dt that of the
//!   pulse, and D = -∫ Q_0 · qd dt the work done on dampers, contacts and the belt (stored in
//!   their springs or dissipated). Since M qdd = k + Q_nc with k the gradient of -V plus the
//!   gyroscopic terms, d(T + V)/dt = Q_nc · qd, so
//!   `T + V (t) - T + V (t0) + D = W_u + W_w` holds to integrator accuracy: the check of a run.
//!
//! # One evaluation
//!
//! The pulse w = w(t) and the reference a_ref(t) are read first. The belt force is a function of
//! the state (u = clamp(gain xi) or the locked-retractor law of q and qd), so it is known before
//! the accelerations and there is no algebraic loop. Then qdd by [`forward_dynamics`], then (for
//! the controller, or when asked) the outputs, which need qdd: z = -a_chest_x, e = a_ref - z,
//! xi' from the anti-windup law ([`ClosedLoop::evaluate`]). The energy accounts' rates, the
//! three Q_nc evaluations, are a separate step ([`ClosedLoop::powers`]): the accounts are
//! quadratures ([`Structure`]), which the Rosenbrock-W integrator evaluates only at the ends and
//! the midpoint of each step instead of at every stage. Nothing allocates.
//!
//! A settling loop may add a numerical drag -α M qd ([`ClosedLoop::with_drag`]); its power
//! α qd^T M qd = 2 α T is part of D.
//!
//! # Jacobian
//!
//! [`OdeSystem::jacobian`] gives the linearly implicit integrators dF/dx, exact except for the
//! energy rows. The q rows are [0 I 0]; the qd rows are the model's state Jacobian
//! ([`state_jacobian_after_dynamics`], reusing the forward dynamics of the latest evaluation
//! when it was at the same point: dqdd/dq, dqdd/dqd at fixed inputs) plus dqdd/du du/dx through the
//! belt-force law (u = gain xi, or k (s - s_lock) + c s' for the locked retractor; zero where
//! it is clamped) and -α I for the drag. The xi row of the controller is de/dx with
//! e = a_ref + a_chest_x, chain-ruled through qdd as in
//! [`linearize`](occupant_runtime::linear::linearize): dy/dq + dy/dqdd dqdd/dq, and likewise for
//! qd and through u (zero while the anti-windup holds xi).
//! The energy rows are left zero: the accounts do not feed back into the motion, and the
//! W-method's order does not need them. Evaluating it does not allocate.

use std::fmt;
use std::ops::Range;

use occupant_generated::ModelInfo;
use occupant_runtime::naming::state_label;
use occupant_runtime::{
    ensure_len, forward_dynamics, state_jacobian_after_dynamics, Error, NamedValues, OdeSystem,
    Result, StateJacobian, Structure, System, Workspace,
};

use super::actuator::{STOP_DAMPING, STOP_STIFFNESS};
use super::error::CrashError;
use super::pulse::Pulse;
use super::reference::ReferenceDeceleration;
use super::restraint::Restraint;
use crate::roles::{self, MissingRole, Role};

/// States after [q; qd]: xi, W_u, W_w, D.
pub const EXTRA_STATES: usize = 4;

/// The energy accounts W_u, W_w, D: the last extra states, quadratures.
pub const ENERGY_ACCOUNTS: usize = 3;

/// Names of the extra states in messages, in state order.
const EXTRA_NAMES: [&str; EXTRA_STATES] = ["xi", "W_u", "W_w", "D"];

/// Everything that can go wrong in a closed-loop crash run.
#[derive(Debug)]
pub enum ClosedLoopError {
    /// The model's spec declares no role the crash needs.
    MissingRole(MissingRole),
    /// A controlled restraint was given no reference deceleration to track.
    MissingReference,
    /// The simulation failed: dynamics or integration, with the time and the state.
    Simulation(Error),
    /// A crash computation failed: a setting, the reference, a filter or a criterion.
    Crash(CrashError),
    /// A sampled controller's observer failed, or gave a non-finite estimate, at time `t`
    /// (s): the estimate destabilized the loop.
    Estimator { t: f64, error: Error },
    /// The state left the plausible range at time `t` (s): the simulation diverged.
    Diverged {
        t: f64,
        reason: String,
        state: NamedValues,
    },
}

impl ClosedLoopError {
    /// When the run failed (s), for a divergence or an estimator's failure.
    pub fn time(&self) -> Option<f64> {
        match self {
            Self::Diverged { t, .. } | Self::Estimator { t, .. } => Some(*t),
            _ => None,
        }
    }
}

/// `Result` with [`ClosedLoopError`].
pub type ClosedLoopResult<T> = std::result::Result<T, ClosedLoopError>;

impl fmt::Display for ClosedLoopError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::MissingRole(missing) => write!(f, "{missing}"),
            Self::MissingReference => {
                f.write_str("a controlled restraint needs a reference deceleration a_ref to track")
            }
            Self::Simulation(error) => write!(f, "closed-loop simulation failed: {error}"),
            Self::Crash(error) => write!(f, "{error}"),
            Self::Estimator { t, error } => {
                write!(f, "the estimator in the loop failed at t = {t} s: {error}")
            }
            Self::Diverged { t, reason, state } => {
                write!(
                    f,
                    "simulation diverged at t = {t} s: {reason}; state: {state}"
                )
            }
        }
    }
}

impl std::error::Error for ClosedLoopError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Simulation(error) | Self::Estimator { error, .. } => Some(error),
            Self::Crash(error) => Some(error),
            Self::MissingRole(missing) => Some(missing),
            _ => None,
        }
    }
}

impl From<Error> for ClosedLoopError {
    fn from(error: Error) -> Self {
        Self::Simulation(error)
    }
}

impl From<MissingRole> for ClosedLoopError {
    fn from(missing: MissingRole) -> Self {
        Self::MissingRole(missing)
    }
}

impl From<CrashError> for ClosedLoopError {
    fn from(error: CrashError) -> Self {
        Self::Crash(error)
    }
}

/// The indices of the model's inputs, coordinate and output that the closed loop uses, from the
/// roles its spec declares.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Channels {
    /// The input of role `belt_force`: the belt force u (N).
    pub belt_force: usize,
    /// The input of role `crash_pulse`: the pulse w (m/s^2).
    pub pulse: usize,
    /// The coordinate of role `belt_payout`: webbing paid out of the retractor (m), read by the
    /// locked retractor.
    pub payout: usize,
    /// The output of role `chest_acceleration`: the chest's forward acceleration, inertial
    /// (m/s^2; negative while the chest decelerates), read by the controller.
    pub chest_forward_acceleration: usize,
}

impl Channels {
    /// The channels of `info`'s roles; `analysis` names what needs them in the message for a
    /// role the spec does not declare.
    pub fn resolve(info: &'static ModelInfo, analysis: &'static str) -> ClosedLoopResult<Self> {
        let index = |role| roles::index(info, role, analysis);
        Ok(Self {
            belt_force: index(Role::BeltForce)?,
            pulse: index(Role::CrashPulse)?,
            payout: index(Role::BeltPayout)?,
            chest_forward_acceleration: index(Role::ChestAcceleration)?,
        })
    }
}

/// Where each part of the closed-loop state x = [q; qd; xi; W_u; W_w; D] sits.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StateLayout {
    /// Number of coordinates.
    pub nq: usize,
}

impl StateLayout {
    /// Length of x: 2 nq + [`EXTRA_STATES`].
    pub fn dimension(self) -> usize {
        2 * self.nq + EXTRA_STATES
    }
    /// Positions q.
    pub fn q(self) -> Range<usize> {
        0..self.nq
    }
    /// Velocities qd.
    pub fn qd(self) -> Range<usize> {
        self.nq..2 * self.nq
    }
    /// The controller state xi (m/s).
    pub fn xi(self) -> usize {
        2 * self.nq
    }
    /// The belt actuator's work W_u (J).
    pub fn work_belt(self) -> usize {
        2 * self.nq + 1
    }
    /// The pulse's work W_w (J).
    pub fn work_pulse(self) -> usize {
        2 * self.nq + 2
    }
    /// The work D done on dampers, contacts and the belt (J).
    pub fn dissipated(self) -> usize {
        2 * self.nq + 3
    }
}

/// The scalar signals of one evaluation of the loop's motion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopSignals {
    /// Pulse w (m/s^2).
    pub w: f64,
    /// Belt force u (N).
    pub u: f64,
    /// Reference a_ref (m/s^2); 0 without a reference.
    pub a_ref: f64,
    /// Chest forward deceleration z = -a_chest_x (m/s^2); NaN when the outputs were not
    /// computed.
    pub z: f64,
    /// xi' (m/s^2): the tracking error after anti-windup; 0 for a locked retractor.
    pub xi_rate: f64,
}

/// The rates of the energy accounts at one state (W).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Powers {
    /// Q_u · qd: power of the belt actuator, the rate of W_u.
    pub belt: f64,
    /// Q_w · qd: power of the pulse, the rate of W_w.
    pub pulse: f64,
    /// -Q_0 · qd (plus the settling drag's α qd^T M qd): power into dampers, contacts and the
    /// belt, the rate of D.
    pub dissipated: f64,
}

/// An occupant model in the closed loop of pulse, restraint and (for the controller)
/// reference; see the module documentation.
pub struct ClosedLoop<'s, 'a> {
    system: &'s System<'a>,
    /// `None` while settling: w = 0.
    pulse: Option<&'s Pulse>,
    reference: Option<&'s ReferenceDeceleration>,
    restraint: Restraint,
    lock_position: f64,
    /// α (1/s) of the settling drag qdd -= α qd; 0 in a crash.
    drag: f64,
    /// Whether a sampled controller outside the loop sets xi at its samples (xi' = 0 here).
    sampled: bool,
    /// The controller integrates from this time on (s; the crash's trigger): before it xi is
    /// held, so the belt holds the settled force.
    trigger: f64,
    channels: Channels,
    layout: StateLayout,
    workspace: Workspace,
    inputs: Vec<f64>,
    probe: Vec<f64>,
    q_passive: Vec<f64>,
    q_belt: Vec<f64>,
    q_pulse: Vec<f64>,
    qdd: Vec<f64>,
    y: Vec<f64>,
    /// The time (s) and [q; qd; xi] of the latest [`evaluate`](ClosedLoop::evaluate), whose
    /// forward dynamics (qdd, the factor of M in the workspace) and outputs the
    /// Jacobian at the same point reuses: the integrator asks for it where it has just
    /// evaluated F.
    evaluated_at: f64,
    evaluated_x: Vec<f64>,
    jacobian: JacobianBuffers,
}

/// Scratch for [`OdeSystem::jacobian`]: the model's state Jacobian, output Jacobians
/// (row-major, ny x nq and ny x nu) and qdd without the settling drag.
struct JacobianBuffers {
    state: StateJacobian,
    dy_dq: Vec<f64>,
    dy_dqd: Vec<f64>,
    dy_dqdd: Vec<f64>,
    dy_du: Vec<f64>,
    qdd: Vec<f64>,
}

impl<'s, 'a> ClosedLoop<'s, 'a> {
    /// The crash: `system` driven by `pulse` and `restraint`; a controlled restraint tracks
    /// `reference` (required then). The retractor's lock position is the spec's initial payout
    /// until [`with_lock_position`](Self::with_lock_position) sets it.
    pub fn crash(
        system: &'s System<'a>,
        pulse: &'s Pulse,
        restraint: Restraint,
        reference: Option<&'s ReferenceDeceleration>,
    ) -> ClosedLoopResult<Self> {
        if restraint.is_controlled() && reference.is_none() {
            return Err(ClosedLoopError::MissingReference);
        }
        Self::build(system, Some(pulse), restraint, reference)
    }

    /// Settling before the crash: no pulse (w = 0), the belt held by `restraint` (a locked
    /// retractor in [`run_crash`](super::run_crash)).
    pub fn settling(system: &'s System<'a>, restraint: Restraint) -> ClosedLoopResult<Self> {
        if restraint.is_controlled() {
            return Err(ClosedLoopError::MissingReference);
        }
        Self::build(system, None, restraint, None)
    }

    fn build(
        system: &'s System<'a>,
        pulse: Option<&'s Pulse>,
        restraint: Restraint,
        reference: Option<&'s ReferenceDeceleration>,
    ) -> ClosedLoopResult<Self> {
        restraint.validate()?;
        let info = system.info();
        let channels = Channels::resolve(info, "the crash")?;
        let (nq, nu) = (info.nq(), info.nu());
        Ok(Self {
            system,
            pulse,
            reference,
            restraint,
            lock_position: info.coordinates[channels.payout].initial_position,
            drag: 0.0,
            sampled: false,
            trigger: f64::NEG_INFINITY,
            channels,
            layout: StateLayout { nq },
            workspace: Workspace::new(info),
            inputs: vec![0.0; nu],
            probe: vec![0.0; nu],
            q_passive: vec![0.0; nq],
            q_belt: vec![0.0; nq],
            q_pulse: vec![0.0; nq],
            qdd: vec![0.0; nq],
            y: vec![0.0; info.ny()],
            evaluated_at: f64::NAN,
            evaluated_x: vec![0.0; 2 * nq + 1],
            jacobian: JacobianBuffers {
                state: StateJacobian {
                    a: nalgebra::DMatrix::zeros(2 * nq, 2 * nq),
                    b: nalgebra::DMatrix::zeros(2 * nq, nu),
                },
                dy_dq: vec![0.0; info.ny() * nq],
                dy_dqd: vec![0.0; info.ny() * nq],
                dy_dqdd: vec![0.0; info.ny() * nq],
                dy_du: vec![0.0; info.ny() * nu],
                qdd: vec![0.0; nq],
            },
        })
    }

    /// The same loop with the retractor locked at payout `s_lock` (m).
    pub fn with_lock_position(mut self, s_lock: f64) -> Self {
        self.lock_position = s_lock;
        self
    }

    /// The same loop with a numerical drag on every body, proportional to its mass and
    /// inertia: the generalized force -α M qd, i.e. qdd -= α qd, with `alpha` α in 1/s (finite
    /// and not negative). Meant for settling: it changes the path to equilibrium, not the
    /// equilibrium. Its power α qd^T M qd is counted in D, so the energy balance still holds.
    pub fn with_drag(mut self, alpha: f64) -> ClosedLoopResult<Self> {
        super::error::require(
            "settling drag",
            alpha,
            alpha.is_finite() && alpha >= 0.0,
            "must be finite and >= 0 1/s",
        )?;
        self.drag = alpha;
        Ok(self)
    }

    /// The same loop with the controller's integrator held (xi' = 0): a sampled controller
    /// ([`sampled`](super::sampled)) sets xi, and so the belt force command, at its samples
    /// and the loop holds it in between (a zero-order hold).
    pub fn with_sampled_controller(mut self) -> Self {
        self.sampled = true;
        self
    }

    /// The same loop with the controller idle before `trigger` (s, the crash window's
    /// trigger): xi' = 0 there, so the belt force stays what settling left.
    pub fn with_trigger(mut self, trigger: f64) -> Self {
        self.trigger = trigger;
        self
    }

    /// Whether the controller integrates at time `t` (s): from the trigger on.
    pub fn controller_active(&self, t: f64) -> bool {
        self.restraint.is_controlled() && t >= self.trigger
    }

    /// The payout (m) at which a locked retractor holds the belt.
    pub fn lock_position(&self) -> f64 {
        self.lock_position
    }

    /// The layout of the state x.
    pub fn layout(&self) -> StateLayout {
        self.layout
    }

    /// The channels used.
    pub fn channels(&self) -> Channels {
        self.channels
    }

    /// The restraint law.
    pub fn restraint(&self) -> Restraint {
        self.restraint
    }

    /// The state [q; qd; xi; 0; 0; 0] (energy accounts start at zero).
    pub fn initial_state(&self, q: &[f64], qd: &[f64], xi: f64) -> Result<Vec<f64>> {
        ensure_len("initial positions q", self.layout.nq, q.len())?;
        ensure_len("initial velocities qd", self.layout.nq, qd.len())?;
        let mut x = vec![0.0; self.layout.dimension()];
        x[self.layout.q()].copy_from_slice(q);
        x[self.layout.qd()].copy_from_slice(qd);
        x[self.layout.xi()] = xi;
        Ok(x)
    }

    /// The belt force u (N) and the pulse w (m/s^2) at time `t` (s) and state `x`.
    fn belt_force_and_pulse(&self, t: f64, x: &[f64]) -> (f64, f64) {
        let layout = self.layout;
        let payout = self.channels.payout;
        let u = self.restraint.belt_force(
            x[layout.xi()],
            x[payout] - self.lock_position,
            x[layout.nq + payout],
        );
        (u, self.pulse.map_or(0.0, |pulse| pulse.w(t)))
    }

    /// Writes the model inputs (the belt force and the pulse, in the model's order; zero for any
    /// other input) at time `t` (s) and state `x` into `inputs`.
    pub fn inputs_at(&self, t: f64, x: &[f64], inputs: &mut [f64]) {
        let (u, w) = self.belt_force_and_pulse(t, x);
        inputs.fill(0.0);
        inputs[self.channels.belt_force] = u;
        inputs[self.channels.pulse] = w;
    }

    /// Evaluates the loop's motion at time `t` (s) and state `x`; afterwards
    /// [`qdd`](Self::qdd) and [`inputs`](Self::inputs) hold this evaluation's values, and
    /// [`outputs`](Self::outputs) too when `with_outputs` is set or the restraint is the
    /// controller. The energy accounts' rates are [`powers`](Self::powers). Does not allocate.
    pub fn evaluate(&mut self, t: f64, x: &[f64], with_outputs: bool) -> Result<LoopSignals> {
        let layout = self.layout;
        ensure_len("closed-loop state x", layout.dimension(), x.len())?;
        let (model, p) = (self.system.model(), self.system.params());
        let c = self.channels;
        let (q, qd) = (&x[layout.q()], &x[layout.qd()]);
        let xi = x[layout.xi()];
        let a_ref = self.reference.map_or(0.0, |r| r.value(t));
        let mut inputs = std::mem::take(&mut self.inputs);
        self.inputs_at(t, x, &mut inputs);
        self.inputs = inputs;
        let (u, w) = (self.inputs[c.belt_force], self.inputs[c.pulse]);
        forward_dynamics(
            self.system,
            &mut self.workspace,
            t,
            q,
            qd,
            &self.inputs,
            &mut self.qdd,
        )?;
        let continuous = self.restraint.is_controlled() && !self.sampled;
        let (z, xi_rate) = if with_outputs || continuous {
            model.outputs(p, q, qd, &self.qdd, &self.inputs, &mut self.y);
            let z = -self.y[c.chest_forward_acceleration];
            let payout = q[c.payout] - self.lock_position;
            let rate = if continuous && t >= self.trigger {
                self.restraint.integrator_rate(xi, a_ref - z, payout)
            } else {
                0.0
            };
            (z, rate)
        } else {
            (f64::NAN, 0.0)
        };
        if self.drag > 0.0 {
            for (a, v) in self.qdd.iter_mut().zip(qd) {
                *a -= self.drag * v;
            }
        }
        self.evaluated_at = t;
        self.evaluated_x.copy_from_slice(&x[..=layout.xi()]);
        Ok(LoopSignals {
            w,
            u,
            a_ref,
            z,
            xi_rate,
        })
    }

    /// The rates of the energy accounts at time `t` (s) and state `x`: Q_nc at no input, at
    /// the belt force alone and at the pulse alone (see the module documentation), and the
    /// settling drag's power from the kinetic energy. Does not allocate.
    pub fn powers(&mut self, t: f64, x: &[f64]) -> Result<Powers> {
        let layout = self.layout;
        ensure_len("closed-loop state x", layout.dimension(), x.len())?;
        let (model, p) = (self.system.model(), self.system.params());
        let c = self.channels;
        let (q, qd) = (&x[layout.q()], &x[layout.qd()]);
        let (u, w) = self.belt_force_and_pulse(t, x);
        self.probe.fill(0.0);
        model.nonconservative_forces(p, q, qd, &self.probe, &mut self.q_passive);
        self.probe[c.belt_force] = u;
        model.nonconservative_forces(p, q, qd, &self.probe, &mut self.q_belt);
        self.probe[c.belt_force] = 0.0;
        self.probe[c.pulse] = w;
        model.nonconservative_forces(p, q, qd, &self.probe, &mut self.q_pulse);
        let (mut passive, mut belt, mut pulse) = (0.0, 0.0, 0.0);
        let forces = self.q_passive.iter().zip(&self.q_belt).zip(&self.q_pulse);
        for (((&q0, &qu), &qw), &v) in forces.zip(qd) {
            passive += q0 * v;
            belt += (qu - q0) * v;
            pulse += (qw - q0) * v;
        }
        if self.drag > 0.0 {
            // qd^T M qd = 2 T.
            passive -= self.drag * 2.0 * model.energy(p, q, qd)[0];
        }
        Ok(Powers {
            belt,
            pulse,
            dissipated: -passive,
        })
    }

    /// qdd of the latest evaluation.
    pub fn qdd(&self) -> &[f64] {
        &self.qdd
    }

    /// The model inputs u (belt force and pulse, in the model's order) of the latest evaluation.
    pub fn inputs(&self) -> &[f64] {
        &self.inputs
    }

    /// The outputs y of the latest evaluation that computed them.
    pub fn outputs(&self) -> &[f64] {
        &self.y
    }
}

impl OdeSystem for ClosedLoop<'_, '_> {
    fn dimension(&self) -> usize {
        self.layout.dimension()
    }

    fn rhs(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<()> {
        self.rhs_without_quadratures(t, x, dxdt)?;
        let rates = &mut dxdt[self.layout.work_belt()..];
        self.quadrature_rates(t, x, rates)
    }

    /// q' = qd, and the energy accounts are quadratures.
    fn structure(&self) -> Structure {
        Structure {
            second_order: self.layout.nq,
            quadratures: ENERGY_ACCOUNTS,
        }
    }

    fn rhs_without_quadratures(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<()> {
        let layout = self.layout;
        ensure_len(
            "closed-loop derivative dx/dt",
            layout.dimension(),
            dxdt.len(),
        )?;
        let signals = self.evaluate(t, x, false)?;
        dxdt[layout.q()].copy_from_slice(&x[layout.qd()]);
        dxdt[layout.qd()].copy_from_slice(&self.qdd);
        dxdt[layout.xi()] = signals.xi_rate;
        Ok(())
    }

    /// [W_u', W_w', D'] = [`powers`](ClosedLoop::powers).
    fn quadrature_rates(&mut self, t: f64, x: &[f64], rates: &mut [f64]) -> Result<()> {
        ensure_len("energy account rates", ENERGY_ACCOUNTS, rates.len())?;
        let powers = self.powers(t, x)?;
        rates.copy_from_slice(&[powers.belt, powers.pulse, powers.dissipated]);
        Ok(())
    }

    /// See the module documentation.
    fn jacobian(&mut self, t: f64, x: &[f64], jacobian: &mut [f64]) -> Result<bool> {
        let layout = self.layout;
        let (n, nq) = (layout.dimension(), layout.nq);
        ensure_len("closed-loop state x", n, x.len())?;
        ensure_len("closed-loop Jacobian", n * n, jacobian.len())?;
        let (model, p) = (self.system.model(), self.system.params());
        let c = self.channels;
        let (q, qd) = (&x[layout.q()], &x[layout.qd()]);
        let xi = x[layout.xi()];
        let (payout, rate) = (q[c.payout] - self.lock_position, qd[c.payout]);
        if !(self.evaluated_at == t && self.evaluated_x[..] == x[..=layout.xi()]) {
            self.evaluate(t, x, false)?;
        }
        let buffers = &mut self.jacobian;
        // The model's qdd: without the drag.
        for ((a, &ad), &v) in buffers.qdd.iter_mut().zip(&self.qdd).zip(qd) {
            *a = ad + self.drag * v;
        }
        state_jacobian_after_dynamics(
            self.system,
            &mut self.workspace,
            q,
            qd,
            &self.inputs,
            &buffers.qdd,
            &mut buffers.state,
        );
        // du/dx: nonzero in the columns of xi, the payout and its rate.
        let [du_dxi, du_ds, du_dsd] = belt_force_gradient(self.restraint, xi, payout, rate);
        let du_dx = [
            (layout.xi(), du_dxi),
            (c.payout, du_ds),
            (nq + c.payout, du_dsd),
        ];
        let (a, b) = (&buffers.state.a, &buffers.state.b);
        jacobian.fill(0.0);
        for i in 0..2 * nq {
            let row = &mut jacobian[i * n..(i + 1) * n];
            for (j, r) in row[..2 * nq].iter_mut().enumerate() {
                *r = a[(i, j)];
            }
            for &(j, du) in &du_dx {
                row[j] += b[(i, c.belt_force)] * du;
            }
        }
        for i in nq..2 * nq {
            jacobian[i * n + i] -= self.drag;
        }
        if self.restraint.is_controlled() && !self.sampled && t >= self.trigger {
            // The chest output (from the evaluation at this point) and its Jacobians.
            let qdd = &buffers.qdd;
            let a_ref = self.reference.map_or(0.0, |r| r.value(t));
            let error = a_ref + self.y[c.chest_forward_acceleration];
            let xi_rate = self.restraint.integrator_rate(xi, error, payout);
            // xi' = e (not clamped by the rate limit or the anti-windup) depends on the state.
            if xi_rate == error {
                model.output_jacobians(
                    p,
                    q,
                    qd,
                    qdd,
                    &self.inputs,
                    &mut buffers.dy_dq,
                    &mut buffers.dy_dqd,
                    &mut buffers.dy_dqdd,
                    &mut buffers.dy_du,
                );
                let k = c.chest_forward_acceleration;
                let dy_dqdd = &buffers.dy_dqdd[k * nq..(k + 1) * nq];
                let through_qdd = |m: &nalgebra::DMatrix<f64>, j: usize| -> f64 {
                    (0..nq).map(|l| dy_dqdd[l] * m[(nq + l, j)]).sum()
                };
                let row = &mut jacobian[layout.xi() * n..(layout.xi() + 1) * n];
                for j in 0..nq {
                    row[j] = buffers.dy_dq[k * nq + j] + through_qdd(a, j);
                    row[nq + j] = buffers.dy_dqd[k * nq + j] + through_qdd(a, nq + j);
                }
                let dy_du = buffers.dy_du[k * self.inputs.len() + c.belt_force]
                    + through_qdd(b, c.belt_force);
                for &(j, du) in &du_dx {
                    row[j] += dy_du * du;
                }
            }
        }
        Ok(true)
    }

    /// `q0 (x_pelvis)`, `qd0 (d_x_pelvis)`, then `xi`, `W_u`, `W_w`, `D`.
    fn component_name(&self, i: usize) -> String {
        let n = 2 * self.layout.nq;
        if i < n {
            state_label(self.system.info(), i)
        } else {
            EXTRA_NAMES.get(i - n).unwrap_or(&"?").to_string()
        }
    }
}

/// du/d(xi, s, s') of the belt-force law `restraint` at the controller state `xi` (m/s), the
/// payout since the lock `payout` (m) and its rate (m/s): (gain, 0, 0) for the controller
/// within its force limit, plus (0, k, c) of the end stop while it holds the webbing, and
/// (0, k, c) for the locked retractor; zero where the law is clamped (one-sided at the clamps,
/// as the generated Jacobians are at their switches).
fn belt_force_gradient(restraint: Restraint, xi: f64, payout: f64, rate: f64) -> [f64; 3] {
    match restraint {
        Restraint::Controlled { gain, limits } => {
            if restraint.belt_force(xi, payout, rate) <= 0.0 {
                return [0.0; 3];
            }
            let demand = gain * xi;
            let du_dxi = if demand > 0.0 && demand < limits.force {
                gain
            } else {
                0.0
            };
            if limits.stop_reaction(payout, rate) > 0.0 {
                [du_dxi, STOP_STIFFNESS, STOP_DAMPING]
            } else {
                [du_dxi, 0.0, 0.0]
            }
        }
        Restraint::Locked {
            stiffness,
            damping,
            load_limit,
        } => {
            let force = stiffness * payout + damping * rate;
            if force > 0.0 && load_limit.is_none_or(|limit| force < limit) {
                [0.0, stiffness, damping]
            } else {
                [0.0; 3]
            }
        }
    }
}
