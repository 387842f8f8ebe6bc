//! One FMU instance: a generated model with its parameter values, the continuous state
//! x = [q; qd] (m or rad, m/s or rad/s), the inputs and the time (s), and what was evaluated
//! at them (the accelerations, the outputs, the Jacobians), kept until one of them changes. A
//! Co-Simulation instance integrates itself over each communication step with the runtime's
//! Rosenbrock method.
//!
//! Until initialization ends the states set are the start, and the initial state comes from it:
//! the start itself, or with `start_settled` the crash's settling from it
//! ([`settle_from`] with the crash's default settings and the current parameters), computed
//! when a state, derivative or output is first read or initialization ends.

use nalgebra::DMatrix;
use occupant_analysis::crash::{settle_from, CrashSettings, Settling};
use occupant_generated::Model;
use occupant_runtime::{
    forward_dynamics, integrate, state_jacobian_into, AbsoluteTolerance, ConstantInputs, Method,
    MultibodyOde, Rosenbrock, StateJacobian, StepControl, System, Workspace,
};

use crate::error::{Error, Result};
use crate::layout::{Layout, Variable};

/// The FMI interface an instance was instantiated for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interface {
    ModelExchange,
    CoSimulation,
}

/// The states of the FMI 3.0 state machines this FMU follows (Event Mode and Continuous-Time
/// Mode of Model Exchange, Step Mode of Co-Simulation).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    Instantiated,
    Initialization,
    Event,
    ContinuousTime,
    Step,
    Terminated,
}

impl Mode {
    /// The mode's name in messages.
    pub fn name(self) -> &'static str {
        match self {
            Self::Instantiated => "the instantiated state",
            Self::Initialization => "Initialization Mode",
            Self::Event => "Event Mode",
            Self::ContinuousTime => "Continuous-Time Mode",
            Self::Step => "Step Mode",
            Self::Terminated => "the terminated state",
        }
    }
}

/// The Jacobian of [der(x); y] with respect to [x; u] at the instance's point.
struct Linearization {
    /// d[qd; qdd]/dx and d[qd; qdd]/du.
    state: StateJacobian,
    /// dy/dx, ny x 2nq, with the accelerations chain-ruled through.
    output_x: DMatrix<f64>,
    /// dy/du, ny x nu.
    output_u: DMatrix<f64>,
}

/// An instance of one generated model.
pub struct Instance {
    interface: Interface,
    /// Relative tolerance of the Co-Simulation integrator (the importer's, if it gives one); the
    /// absolute tolerance is the same number in the states' units.
    tolerance: f64,
    layout: Layout,
    system: System<'static>,
    ws: Workspace,
    mode: Mode,
    /// Time, s.
    time: f64,
    /// x = [q; qd].
    x: Vec<f64>,
    /// Inputs, in the order and units of the model's inputs.
    u: Vec<f64>,
    /// Whether initialization starts from the settled state (the FMU's `start_settled`).
    start_settled: bool,
    /// The states as the importer left them before initialization ended (their start values
    /// or the values set): the initial state, or the settling's start.
    start: Vec<f64>,
    /// Whether `x` is the initial state of `start`, `start_settled` and the parameters
    /// (always, once initialization has ended).
    initialized: bool,
    /// The settling from `start`, once computed: with the current parameters until
    /// initialization ends, fixed from then on.
    settled: Option<Settling>,
    /// The parameters at the end of initialization, for a settling first asked for after it.
    initial_system: Option<System<'static>>,
    /// qdd at the current point, when `evaluated`.
    qdd: Vec<f64>,
    /// The outputs at the current point, when `evaluated`.
    y: Vec<f64>,
    evaluated: bool,
    /// The Jacobians at the current point, when `linearized`.
    linearization: Linearization,
    linearized: bool,
}

impl Instance {
    /// A fresh instance of `model` for `interface`: parameters at their defaults, the spec's
    /// initial state, inputs zero, time zero.
    pub fn new(model: &'static (dyn Model + Sync), interface: Interface) -> Self {
        let info = model.info();
        let (nq, nu, ny) = (info.nq(), info.nu(), info.ny());
        let system = System::new(model);
        let (q0, qd0) = system.initial_state();
        let x: Vec<f64> = q0.into_iter().chain(qd0).collect();
        Self {
            interface,
            tolerance: DEFAULT_TOLERANCE,
            layout: Layout::new(info),
            ws: Workspace::new(info),
            system,
            mode: Mode::Instantiated,
            time: 0.0,
            start: x.clone(),
            x,
            u: vec![0.0; nu],
            start_settled: false,
            initialized: true,
            settled: None,
            initial_system: None,
            qdd: vec![0.0; nq],
            y: vec![0.0; ny],
            evaluated: false,
            linearization: Linearization {
                state: StateJacobian {
                    a: DMatrix::zeros(2 * nq, 2 * nq),
                    b: DMatrix::zeros(2 * nq, nu),
                },
                output_x: DMatrix::zeros(ny, 2 * nq),
                output_u: DMatrix::zeros(ny, nu),
            },
            linearized: false,
        }
    }

    /// The variables' value references.
    pub fn layout(&self) -> &Layout {
        &self.layout
    }

    /// Moves to `to` if the current mode is one of `from`; `function` names the call in errors.
    pub fn transition(&mut self, function: &'static str, from: &[Mode], to: Mode) -> Result<()> {
        if !from.contains(&self.mode) {
            return Err(Error::WrongMode {
                function,
                mode: self.mode.name(),
            });
        }
        self.mode = to;
        Ok(())
    }

    /// Back to the instantiated state with the defaults of [`Instance::new`].
    pub fn reset(&mut self) {
        *self = Self::new(self.system.model(), self.interface);
    }

    /// The interface the instance was instantiated for.
    pub fn interface(&self) -> Interface {
        self.interface
    }

    /// Whether initialization has not ended yet: the states set are the start.
    fn initializing(&self) -> bool {
        matches!(self.mode, Mode::Instantiated | Mode::Initialization)
    }

    /// Makes `x` the initial state (while initializing): the start, or with `start_settled`
    /// the settled state. Fails when the occupant does not settle.
    fn initialize(&mut self) -> Result<()> {
        if self.initialized {
            return Ok(());
        }
        self.x = if self.start_settled {
            let settled = self.settling()?;
            settled.q.iter().chain(&settled.qd).copied().collect()
        } else {
            self.start.clone()
        };
        self.initialized = true;
        self.changed();
        Ok(())
    }

    /// The end of initialization: the initial state in place, and the parameters kept for the
    /// settled belt force if it was not computed yet (it is fixed from now on).
    pub fn end_initialization(&mut self) -> Result<()> {
        self.initialize()?;
        if self.settled.is_none() {
            self.initial_system = Some(self.system.clone());
        }
        Ok(())
    }

    /// The settling from `start` with the parameters of initialization: computed on first use,
    /// then kept until initialization ends, and after it.
    fn settling(&mut self) -> Result<&Settling> {
        let settled = match self.settled.take() {
            Some(settled) => settled,
            None => {
                let nq = self.layout.info().nq();
                let system = self.initial_system.as_ref().unwrap_or(&self.system);
                let (q0, qd0) = self.start.split_at(nq);
                settle_from(system, &CrashSettings::default(), q0, qd0).map_err(Error::Settling)?
            }
        };
        Ok(self.settled.insert(settled))
    }

    /// While initializing, forgets the initial state and the settling of the former start or
    /// parameters.
    fn start_changed(&mut self) {
        if self.initializing() {
            self.initialized = false;
            self.settled = None;
        }
    }

    /// Sets the Co-Simulation integrator's relative tolerance.
    pub fn set_tolerance(&mut self, tolerance: f64) {
        self.tolerance = tolerance;
    }

    /// Co-Simulation: integrates from the time `from` (s) over `step` s with the inputs held,
    /// by the runtime's Rosenbrock method at the instance's tolerance. On failure the state and
    /// the time stay as they were.
    pub fn do_step(&mut self, from: f64, step: f64) -> Result<()> {
        let inputs = ConstantInputs::new(self.layout.info(), self.u.clone())?;
        let mut ode = MultibodyOde::new(&self.system, &inputs);
        let method = Method::Rosenbrock(Rosenbrock {
            control: StepControl {
                rtol: self.tolerance,
                atol: AbsoluteTolerance::Uniform(self.tolerance),
                ..StepControl::default()
            },
            ..Rosenbrock::default()
        });
        let mut x = self.x.clone();
        integrate(&mut ode, &method, &[from, from + step], &mut x, |_, _| {
            Ok(())
        })?;
        self.x = x;
        self.set_time(from + step);
        Ok(())
    }

    /// Fails with [`Error::WrongMode`] unless the current mode is one of `allowed`.
    pub fn require(&self, function: &'static str, allowed: &[Mode]) -> Result<()> {
        if allowed.contains(&self.mode) {
            Ok(())
        } else {
            Err(Error::WrongMode {
                function,
                mode: self.mode.name(),
            })
        }
    }

    fn changed(&mut self) {
        self.evaluated = false;
        self.linearized = false;
    }

    /// Sets the time, s.
    pub fn set_time(&mut self, time: f64) {
        self.time = time;
        self.changed();
    }

    /// The continuous state x = [q; qd] (the initial state while initializing).
    pub fn states(&mut self) -> Result<&[f64]> {
        self.initialize()?;
        Ok(&self.x)
    }

    /// Sets the continuous state x = [q; qd].
    pub fn set_states(&mut self, x: &[f64]) -> Result<()> {
        check_len("continuous states", self.x.len(), x.len())?;
        self.x.copy_from_slice(x);
        self.changed();
        Ok(())
    }

    /// Sets the Float64 variable `vr` to `value`: a state (while initializing, the start), an
    /// input, or (outside Continuous-Time Mode) a parameter.
    pub fn set(&mut self, vr: u32, value: f64) -> Result<()> {
        let variable = self.variable(vr)?;
        let not_settable = |instance: &Self| Error::NotSettable {
            name: instance.layout.name(variable),
            mode: instance.mode.name(),
        };
        if self.mode == Mode::Terminated {
            return Err(not_settable(self));
        }
        match variable {
            Variable::State(i) if self.initializing() => {
                self.start[i] = value;
                self.start_changed();
            }
            Variable::State(i) => self.x[i] = value,
            Variable::Input(k) => self.u[k] = value,
            Variable::Parameter(k) if self.mode != Mode::ContinuousTime => {
                let name = self.layout.info().parameters[k].name;
                if !value.is_finite() {
                    return Err(Error::NonFiniteParameter {
                        name: name.to_owned(),
                        value,
                    });
                }
                self.system = self.system.clone().with_param(name, value)?;
                self.start_changed();
            }
            Variable::StartSettled => return Err(self.not_float64(variable)),
            _ => return Err(not_settable(self)),
        }
        self.changed();
        Ok(())
    }

    /// Sets the Boolean `start_settled` (variability fixed: only while initializing).
    pub fn set_boolean(&mut self, vr: u32, value: bool) -> Result<()> {
        let variable = self.variable(vr)?;
        if variable != Variable::StartSettled {
            return Err(self.not_boolean(variable));
        }
        if !self.initializing() {
            return Err(Error::NotSettable {
                name: self.layout.name(variable),
                mode: self.mode.name(),
            });
        }
        self.start_settled = value;
        self.initialized = false;
        Ok(())
    }

    /// The value of the Boolean `start_settled`.
    pub fn get_boolean(&self, vr: u32) -> Result<bool> {
        match self.variable(vr)? {
            Variable::StartSettled => Ok(self.start_settled),
            other => Err(self.not_boolean(other)),
        }
    }

    fn not_boolean(&self, variable: Variable) -> Error {
        Error::WrongType {
            name: self.layout.name(variable),
            accessor: "Boolean",
            variable_type: "Float64",
        }
    }

    fn not_float64(&self, variable: Variable) -> Error {
        Error::WrongType {
            name: self.layout.name(variable),
            accessor: "Float64",
            variable_type: "Boolean",
        }
    }

    /// The value of the Float64 variable `vr`, evaluating the model if it is a derivative or an
    /// output, and settling the occupant if it is the settled belt force.
    pub fn get(&mut self, vr: u32) -> Result<f64> {
        let nq = self.layout.info().nq();
        Ok(match self.variable(vr)? {
            Variable::Time => self.time,
            Variable::State(i) => self.states()?[i],
            Variable::Derivative(i) if i < nq => self.states()?[nq + i],
            Variable::Derivative(i) => {
                self.evaluate()?;
                self.qdd[i - nq]
            }
            Variable::Input(k) => self.u[k],
            Variable::Output(k) => {
                self.evaluate()?;
                self.y[k]
            }
            Variable::Parameter(k) => self.system.params()[k],
            Variable::SettledBeltForce => self.settling()?.belt_force,
            variable @ Variable::StartSettled => return Err(self.not_float64(variable)),
        })
    }

    /// Writes dx/dt = [qd; qdd] into `dx`.
    pub fn derivatives(&mut self, dx: &mut [f64]) -> Result<()> {
        let nq = self.layout.info().nq();
        check_len("continuous state derivatives", 2 * nq, dx.len())?;
        self.evaluate()?;
        dx[..nq].copy_from_slice(&self.x[nq..]);
        dx[nq..].copy_from_slice(&self.qdd);
        Ok(())
    }

    /// The directional derivative: `sensitivity[i]` = sum over j of
    /// d unknowns[i] / d knowns[j] * seed[j], from the analytic Jacobians.
    pub fn directional_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        sensitivity: &mut [f64],
    ) -> Result<()> {
        check_len("seed", knowns.len(), seed.len())?;
        check_len("sensitivity", unknowns.len(), sensitivity.len())?;
        let (rows, columns) = self.jacobian_indices(unknowns, knowns)?;
        self.linearize()?;
        for (s, &row) in sensitivity.iter_mut().zip(&rows) {
            *s = columns
                .iter()
                .zip(seed)
                .map(|(&column, &v)| self.partial(row, column) * v)
                .sum();
        }
        Ok(())
    }

    /// The adjoint derivative: `sensitivity[j]` = sum over i of
    /// seed[i] * d unknowns[i] / d knowns[j].
    pub fn adjoint_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        sensitivity: &mut [f64],
    ) -> Result<()> {
        check_len("seed", unknowns.len(), seed.len())?;
        check_len("sensitivity", knowns.len(), sensitivity.len())?;
        let (rows, columns) = self.jacobian_indices(unknowns, knowns)?;
        self.linearize()?;
        for (s, &column) in sensitivity.iter_mut().zip(&columns) {
            *s = rows
                .iter()
                .zip(seed)
                .map(|(&row, &v)| v * self.partial(row, column))
                .sum();
        }
        Ok(())
    }

    fn variable(&self, vr: u32) -> Result<Variable> {
        self.layout
            .variable(vr)
            .ok_or(Error::UnknownValueReference {
                model: self.layout.info().name,
                vr,
            })
    }

    /// The unknowns and knowns as rows and columns of the Jacobian of [der(x); y; x] with
    /// respect to [x; u].
    fn jacobian_indices(
        &self,
        unknowns: &[u32],
        knowns: &[u32],
    ) -> Result<(Vec<Row>, Vec<Column>)> {
        let refuse = |variable: Variable, role| Error::NotDifferentiable {
            name: self.layout.name(variable),
            role,
        };
        let rows = unknowns
            .iter()
            .map(|&vr| match self.variable(vr)? {
                Variable::Derivative(i) => Ok(Row::Derivative(i)),
                Variable::Output(k) => Ok(Row::Output(k)),
                Variable::State(i) => Ok(Row::State(i)),
                other => Err(refuse(other, "unknown")),
            })
            .collect::<Result<Vec<_>>>()?;
        let columns = knowns
            .iter()
            .map(|&vr| match self.variable(vr)? {
                Variable::State(j) => Ok(Column::State(j)),
                Variable::Input(k) => Ok(Column::Input(k)),
                other => Err(refuse(other, "known")),
            })
            .collect::<Result<Vec<_>>>()?;
        Ok((rows, columns))
    }

    /// One entry of the Jacobian at the current point; `linearize` must have run.
    fn partial(&self, row: Row, column: Column) -> f64 {
        let l = &self.linearization;
        match (row, column) {
            (Row::Derivative(i), Column::State(j)) => l.state.a[(i, j)],
            (Row::Derivative(i), Column::Input(k)) => l.state.b[(i, k)],
            (Row::Output(i), Column::State(j)) => l.output_x[(i, j)],
            (Row::Output(i), Column::Input(k)) => l.output_u[(i, k)],
            (Row::State(i), Column::State(j)) => f64::from(u8::from(i == j)),
            (Row::State(_), Column::Input(_)) => 0.0,
        }
    }

    /// qdd and the outputs at the current point.
    fn evaluate(&mut self) -> Result<()> {
        self.initialize()?;
        if self.evaluated {
            return Ok(());
        }
        let nq = self.layout.info().nq();
        let (q, qd) = self.x.split_at(nq);
        forward_dynamics(
            &self.system,
            &mut self.ws,
            self.time,
            q,
            qd,
            &self.u,
            &mut self.qdd,
        )?;
        self.system
            .model()
            .outputs(self.system.params(), q, qd, &self.qdd, &self.u, &mut self.y);
        self.evaluated = true;
        Ok(())
    }

    /// The Jacobians at the current point: the runtime's state Jacobian, and the outputs'
    /// Jacobians with the accelerations chain-ruled through it, dy/dx = [dy/dq dy/dqd] +
    /// dy/dqdd dqdd/dx and dy/du = dy/du + dy/dqdd dqdd/du.
    fn linearize(&mut self) -> Result<()> {
        if self.linearized {
            return Ok(());
        }
        self.evaluate()?;
        let info = self.layout.info();
        let (nq, nu, ny) = (info.nq(), info.nu(), info.ny());
        let (q, qd) = self.x.split_at(nq);
        let l = &mut self.linearization;
        state_jacobian_into(
            &self.system,
            &mut self.ws,
            self.time,
            q,
            qd,
            &self.u,
            &mut l.state,
        )?;
        let (mut dq, mut dqd) = (vec![0.0; ny * nq], vec![0.0; ny * nq]);
        let (mut dqdd, mut du) = (vec![0.0; ny * nq], vec![0.0; ny * nu]);
        self.system.model().output_jacobians(
            self.system.params(),
            q,
            qd,
            &self.qdd,
            &self.u,
            &mut dq,
            &mut dqd,
            &mut dqdd,
            &mut du,
        );
        let dy_dqdd = DMatrix::from_row_slice(ny, nq, &dqdd);
        let direct_x = DMatrix::from_fn(ny, 2 * nq, |i, j| {
            if j < nq {
                dq[i * nq + j]
            } else {
                dqd[i * nq + j - nq]
            }
        });
        l.output_x = direct_x + &dy_dqdd * l.state.a.rows(nq, nq);
        l.output_u = DMatrix::from_row_slice(ny, nu, &du) + &dy_dqdd * l.state.b.rows(nq, nq);
        self.linearized = true;
        Ok(())
    }
}

/// The Co-Simulation integrator's relative tolerance when the importer gives none.
const DEFAULT_TOLERANCE: f64 = 1e-6;

/// An unknown of a directional derivative: a row of the Jacobian.
#[derive(Debug, Clone, Copy)]
enum Row {
    Derivative(usize),
    Output(usize),
    State(usize),
}

/// A known of a directional derivative: a column of the Jacobian.
#[derive(Debug, Clone, Copy)]
enum Column {
    State(usize),
    Input(usize),
}

fn check_len(what: &'static str, expected: usize, actual: usize) -> Result<()> {
    if expected == actual {
        Ok(())
    } else {
        Err(Error::Array {
            what,
            expected,
            actual,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cart_pole() -> Instance {
        Instance::new(
            occupant_generated::model("cart_pole").unwrap(),
            Interface::ModelExchange,
        )
    }

    #[test]
    fn directional_derivatives_of_the_derivatives_are_the_state_jacobian() {
        let mut instance = cart_pole();
        let layout = *instance.layout();
        let nx = layout.nx();
        let x: Vec<f64> = (0..nx).map(|i| 0.1 + 0.2 * i as f64).collect();
        instance.set_states(&x).unwrap();
        instance
            .set(layout.value_reference(Variable::Input(0)), 3.0)
            .unwrap();
        let unknowns: Vec<u32> = (0..nx)
            .map(|i| layout.value_reference(Variable::Derivative(i)))
            .collect();
        let knowns: Vec<u32> = (0..nx)
            .map(|j| layout.value_reference(Variable::State(j)))
            .collect();
        // Oracle: central differences of the derivatives along the seed.
        let seed: Vec<f64> = (0..nx).map(|j| 1.0 - 0.3 * j as f64).collect();
        let mut sensitivity = vec![0.0; nx];
        instance
            .directional_derivative(&unknowns, &knowns, &seed, &mut sensitivity)
            .unwrap();
        let h = 1e-6;
        let along = |instance: &mut Instance, s: f64| {
            let moved: Vec<f64> = x.iter().zip(&seed).map(|(x, d)| x + s * d).collect();
            instance.set_states(&moved).unwrap();
            let mut dx = vec![0.0; nx];
            instance.derivatives(&mut dx).unwrap();
            dx
        };
        let (plus, minus) = (along(&mut instance, h), along(&mut instance, -h));
        for i in 0..nx {
            let difference = (plus[i] - minus[i]) / (2.0 * h);
            assert!(
                (sensitivity[i] - difference).abs() < 1e-6 * (1.0 + difference.abs()),
                "row {i}: {} against {difference}",
                sensitivity[i]
            );
        }
    }

    #[test]
    fn adjoint_is_the_transpose_of_the_directional_derivative() {
        let mut instance = cart_pole();
        let layout = *instance.layout();
        let info = layout.info();
        let unknowns: Vec<u32> = (0..layout.nx())
            .map(|i| layout.value_reference(Variable::Derivative(i)))
            .chain((0..info.ny()).map(|k| layout.value_reference(Variable::Output(k))))
            .collect();
        let knowns: Vec<u32> = (0..layout.nx())
            .map(|j| layout.value_reference(Variable::State(j)))
            .chain((0..info.nu()).map(|k| layout.value_reference(Variable::Input(k))))
            .collect();
        // e_i^T J e_j both ways, for every pair.
        for (i, _) in unknowns.iter().enumerate() {
            for (j, _) in knowns.iter().enumerate() {
                let mut seed = vec![0.0; knowns.len()];
                seed[j] = 1.0;
                let mut column = vec![0.0; unknowns.len()];
                instance
                    .directional_derivative(&unknowns, &knowns, &seed, &mut column)
                    .unwrap();
                let mut seed = vec![0.0; unknowns.len()];
                seed[i] = 1.0;
                let mut row = vec![0.0; knowns.len()];
                instance
                    .adjoint_derivative(&unknowns, &knowns, &seed, &mut row)
                    .unwrap();
                assert_eq!(column[i], row[j]);
            }
        }
    }

    /// The design model's instance with `start_settled` and `k_seat` (N/m) set before
    /// initialization, its value references of `k_seat`, `start_settled` and the settled belt
    /// force.
    fn settling_design(start_settled: bool, k_seat: f64) -> (Instance, [u32; 3]) {
        let model = occupant_generated::model("design").unwrap();
        let mut instance = Instance::new(model, Interface::CoSimulation);
        let layout = *instance.layout();
        let k = model
            .info()
            .parameters
            .iter()
            .position(|p| p.name == "k_seat")
            .unwrap();
        let vrs = [
            Variable::Parameter(k),
            Variable::StartSettled,
            Variable::SettledBeltForce,
        ]
        .map(|v| layout.value_reference(v));
        instance.set(vrs[0], k_seat).unwrap();
        instance.set_boolean(vrs[1], start_settled).unwrap();
        instance.mode = Mode::Initialization;
        (instance, vrs)
    }

    #[test]
    fn the_settled_start_settles_with_the_parameters_of_initialization() {
        let (mut instance, [k_seat, start_settled, belt]) = settling_design(true, 5e4);
        let system = |k: f64| {
            System::new(occupant_generated::model("design").unwrap())
                .with_param("k_seat", k)
                .unwrap()
        };
        let settled = |k| occupant_analysis::crash::settle(&system(k), &CrashSettings::default());
        let expected = settled(5e4).unwrap();
        let x: Vec<f64> = expected.q.iter().chain(&expected.qd).copied().collect();
        // Read in Initialization Mode, then settled anew after a parameter changes there.
        assert_eq!(instance.states().unwrap(), &x[..]);
        assert_eq!(instance.get(belt).unwrap(), expected.belt_force);
        instance.set(k_seat, 1e5).unwrap();
        instance.end_initialization().unwrap();
        instance.mode = Mode::Step;
        let stiffer = settled(1e5).unwrap();
        let x: Vec<f64> = stiffer.q.iter().chain(&stiffer.qd).copied().collect();
        assert_eq!(instance.states().unwrap(), &x[..]);
        assert_ne!(stiffer.q, expected.q);
        // Fixed after initialization: a tunable parameter changed in Step Mode leaves the
        // settled belt force as it was, and start_settled cannot be set.
        instance.set(k_seat, 2e5).unwrap();
        assert_eq!(instance.get(belt).unwrap(), stiffer.belt_force);
        assert!(matches!(
            instance.set_boolean(start_settled, false),
            Err(Error::NotSettable { .. })
        ));
        assert!(matches!(
            instance.get(start_settled),
            Err(Error::WrongType { .. })
        ));
        assert!(matches!(
            instance.get_boolean(belt),
            Err(Error::WrongType { .. })
        ));
    }

    #[test]
    fn read_while_initializing_a_derivative_is_the_initial_state_s() {
        // A start moving forward at 0.1 m/s: der(x_pelvis) = d_x_pelvis read first, before any
        // state, is that speed, or with the settled start 0 (the settling ends at rest).
        for (start_settled, expected) in [(false, 0.1), (true, 0.0)] {
            let (mut instance, _) = settling_design(start_settled, 7.5e4);
            let layout = *instance.layout();
            let nq = layout.info().nq();
            instance
                .set(layout.value_reference(Variable::State(nq)), 0.1)
                .unwrap();
            for variable in [Variable::Derivative(0), Variable::State(nq)] {
                let vr = layout.value_reference(variable);
                assert_eq!(
                    instance.get(vr).unwrap(),
                    expected,
                    "{}, start_settled {start_settled}",
                    layout.name(variable)
                );
            }
        }
    }

    #[test]
    fn without_the_settled_start_the_start_values_stay_and_the_belt_force_is_still_the_settled_one()
    {
        let (mut instance, [k_seat, _, belt]) = settling_design(false, 5e4);
        let start = instance.start.clone();
        instance.end_initialization().unwrap();
        instance.mode = Mode::Step;
        assert_eq!(instance.states().unwrap(), &start[..]);
        // Asked for only after initialization, with the parameters it ended with.
        instance.set(k_seat, 2e5).unwrap();
        let system = System::new(occupant_generated::model("design").unwrap())
            .with_param("k_seat", 5e4)
            .unwrap();
        let expected = occupant_analysis::crash::settle(&system, &CrashSettings::default());
        assert_eq!(instance.get(belt).unwrap(), expected.unwrap().belt_force);
    }

    #[test]
    fn outputs_and_derivatives_cannot_be_set_and_parameters_not_in_continuous_time() {
        let mut instance = cart_pole();
        let layout = *instance.layout();
        let derivative = layout.value_reference(Variable::Derivative(0));
        assert!(matches!(
            instance.set(derivative, 1.0),
            Err(Error::NotSettable { .. })
        ));
        let parameter = layout.value_reference(Variable::Parameter(0));
        instance.set(parameter, 2.5).unwrap();
        assert_eq!(instance.get(parameter).unwrap(), 2.5);
        assert!(matches!(
            instance.set(parameter, f64::NAN),
            Err(Error::NonFiniteParameter { .. })
        ));
        instance.mode = Mode::ContinuousTime;
        assert!(matches!(
            instance.set(parameter, 3.0),
            Err(Error::NotSettable { .. })
        ));
        assert!(matches!(
            instance.get(1_000_000),
            Err(Error::UnknownValueReference { .. })
        ));
    }
}
