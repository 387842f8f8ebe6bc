//! The FMU's variables and their value references, derived from a model's
//! [`ModelInfo`]: the one place that numbers them, read by the model description and by the
//! C API alike.
//!
//! Value references, in this order: 0 the time, then the 2 nq continuous states x = [q; qd],
//! their 2 nq derivatives [qd; qdd], the nu inputs, the ny outputs and the np parameters; then,
//! for a model that settles on the seat as the crash settles it (its spec declares the roles the
//! settling reads: belt force, crash pulse, belt payout, chest acceleration), the Boolean
//! parameter `start_settled` and the settled state's belt force.

use occupant_analysis::crash::Channels;
use occupant_generated::{CoordinateKind, ModelInfo};

/// One FMU variable, by what it is in the model's arrays.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variable {
    /// The independent variable, s.
    Time,
    /// Component `i` of the state x = [q; qd].
    State(usize),
    /// The time derivative of state `i`: qd (for i < nq) or qdd.
    Derivative(usize),
    /// Input `k` of [`ModelInfo::inputs`].
    Input(usize),
    /// Output `k` of [`ModelInfo::outputs`].
    Output(usize),
    /// Parameter `k` of [`ModelInfo::parameters`].
    Parameter(usize),
    /// The Boolean parameter `start_settled`: whether initialization replaces the states by the
    /// settled state (a model that settles).
    StartSettled,
    /// The belt force (N) the locked retractor holds in the settled state, a calculated
    /// parameter (a model that settles).
    SettledBeltForce,
}

/// A block of consecutive value references: the variable of each index in it.
type Block = fn(usize) -> Variable;

/// The value references of one model's variables.
#[derive(Debug, Clone, Copy)]
pub struct Layout {
    info: &'static ModelInfo,
    /// The channels the settling reads, for a model that settles.
    settling: Option<Channels>,
}

impl Layout {
    /// The layout of `info`'s model.
    pub fn new(info: &'static ModelInfo) -> Self {
        Self {
            info,
            settling: Channels::resolve(info, "the settled start").ok(),
        }
    }

    /// The channels the settling reads, if the model settles (then it has the variables
    /// [`Variable::StartSettled`] and [`Variable::SettledBeltForce`]).
    pub fn settling(&self) -> Option<Channels> {
        self.settling
    }

    /// Number of variables after the parameters: 2 for a model that settles, else 0.
    fn settling_variables(&self) -> usize {
        if self.settling.is_some() {
            2
        } else {
            0
        }
    }

    /// The model's metadata.
    pub fn info(&self) -> &'static ModelInfo {
        self.info
    }

    /// Number of continuous states, 2 nq.
    pub fn nx(&self) -> usize {
        2 * self.info.nq()
    }

    /// The value reference of `variable`.
    pub fn value_reference(&self, variable: Variable) -> u32 {
        let nx = self.nx();
        let (nu, ny) = (self.info.nu(), self.info.ny());
        let index = match variable {
            Variable::Time => 0,
            Variable::State(i) => 1 + i,
            Variable::Derivative(i) => 1 + nx + i,
            Variable::Input(k) => 1 + 2 * nx + k,
            Variable::Output(k) => 1 + 2 * nx + nu + k,
            Variable::Parameter(k) => 1 + 2 * nx + nu + ny + k,
            Variable::StartSettled => 1 + 2 * nx + nu + ny + self.info.np(),
            Variable::SettledBeltForce => 2 + 2 * nx + nu + ny + self.info.np(),
        };
        u32::try_from(index).expect("fewer than 2^32 variables")
    }

    /// The variable with value reference `vr`, if there is one.
    pub fn variable(&self, vr: u32) -> Option<Variable> {
        let nx = self.nx();
        let (nu, ny, np) = (self.info.nu(), self.info.ny(), self.info.np());
        let mut index = usize::try_from(vr).ok()?;
        if index == 0 {
            return Some(Variable::Time);
        }
        index -= 1;
        let settling = |k| {
            if k == 0 {
                Variable::StartSettled
            } else {
                Variable::SettledBeltForce
            }
        };
        let blocks: [(usize, Block); 6] = [
            (nx, Variable::State),
            (nx, Variable::Derivative),
            (nu, Variable::Input),
            (ny, Variable::Output),
            (np, Variable::Parameter),
            (self.settling_variables(), settling),
        ];
        for (len, variable) in blocks {
            if index < len {
                return Some(variable(index));
            }
            index -= len;
        }
        None
    }

    /// Every variable, in the order of their value references.
    pub fn variables(&self) -> impl Iterator<Item = Variable> + '_ {
        let count = 1
            + 2 * self.nx()
            + self.info.nu()
            + self.info.ny()
            + self.info.np()
            + self.settling_variables();
        (0..count).map(|vr| {
            self.variable(u32::try_from(vr).expect("fewer than 2^32 variables"))
                .expect("every value reference below the count names a variable")
        })
    }

    /// The variable's name: `time`, the coordinate's name for q, `d_` and the name for qd,
    /// `der(...)` of a state for its derivative, the spec's names of inputs, outputs and
    /// parameters, `start_settled`, and the belt-force input's name with `_settled` for the
    /// settled state's belt force (`u_settled`).
    pub fn name(&self, variable: Variable) -> String {
        let info = self.info;
        let nq = info.nq();
        let state = |i: usize| {
            if i < nq {
                info.coordinates[i].name.to_owned()
            } else {
                format!("d_{}", info.coordinates[i - nq].name)
            }
        };
        match variable {
            Variable::Time => "time".to_owned(),
            Variable::State(i) => state(i),
            Variable::Derivative(i) => format!("der({})", state(i)),
            Variable::Input(k) => info.inputs[k].name.to_owned(),
            Variable::Output(k) => info.outputs[k].name.to_owned(),
            Variable::Parameter(k) => info.parameters[k].name.to_owned(),
            Variable::StartSettled => "start_settled".to_owned(),
            Variable::SettledBeltForce => format!("{}_settled", info.inputs[self.belt()].name),
        }
    }

    /// The belt-force input of a model that settles (index into [`ModelInfo::inputs`]).
    fn belt(&self) -> usize {
        self.settling
            .expect("only a model that settles has the settling's variables")
            .belt_force
    }

    /// The variable's unit as the spec writes units (`m/s^2`, `N m/rad`); none for the Boolean
    /// `start_settled`.
    pub fn unit(&self, variable: Variable) -> Option<String> {
        let info = self.info;
        let nq = info.nq();
        // The `order`-th time derivative of coordinate j's unit.
        let coordinate = |j: usize, order: usize| {
            let base = match info.coordinates[j].kind {
                CoordinateKind::Translation => "m",
                CoordinateKind::Rotation => "rad",
            };
            match order {
                0 => base.to_owned(),
                1 => format!("{base}/s"),
                _ => format!("{base}/s^2"),
            }
        };
        Some(match variable {
            Variable::Time => "s".to_owned(),
            Variable::State(i) => coordinate(i % nq, i / nq),
            Variable::Derivative(i) => coordinate(i % nq, i / nq + 1),
            Variable::Input(k) => info.inputs[k].unit.to_owned(),
            Variable::Output(k) => info.outputs[k].unit.to_owned(),
            Variable::Parameter(k) => info.parameters[k].unit.to_owned(),
            Variable::StartSettled => return None,
            Variable::SettledBeltForce => info.inputs[self.belt()].unit.to_owned(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn value_references_and_variables_are_inverse() {
        for model in occupant_generated::MODELS {
            let layout = Layout::new(model.info());
            for (vr, variable) in layout.variables().enumerate() {
                assert_eq!(layout.value_reference(variable) as usize, vr);
            }
            let count = layout.variables().count() as u32;
            assert_eq!(layout.variable(count), None, "{}", model.info().name);
        }
    }

    #[test]
    fn states_and_derivatives_are_named_and_dimensioned() {
        let info = occupant_generated::model("cart_pole").unwrap().info();
        let layout = Layout::new(info);
        let nq = info.nq();
        let slider = info
            .coordinates
            .iter()
            .position(|c| c.kind == CoordinateKind::Translation)
            .unwrap();
        let name = info.coordinates[slider].name;
        assert_eq!(layout.name(Variable::State(slider)), name);
        assert_eq!(
            layout.name(Variable::Derivative(nq + slider)),
            format!("der(d_{name})")
        );
        assert_eq!(layout.unit(Variable::State(nq + slider)).unwrap(), "m/s");
        assert_eq!(
            layout.unit(Variable::Derivative(nq + slider)).unwrap(),
            "m/s^2"
        );
    }

    #[test]
    fn only_a_model_that_settles_has_the_settled_start() {
        let design = Layout::new(occupant_generated::model("design").unwrap().info());
        let info = design.info();
        let last = design.variables().count() - 1;
        assert_eq!(
            design.variable(last as u32 - 1),
            Some(Variable::StartSettled)
        );
        assert_eq!(design.name(Variable::StartSettled), "start_settled");
        assert_eq!(design.unit(Variable::StartSettled), None);
        let belt = &info.inputs[info.roles.belt_force.unwrap()];
        assert_eq!(
            design.name(Variable::SettledBeltForce),
            format!("{}_settled", belt.name)
        );
        assert_eq!(
            design.unit(Variable::SettledBeltForce).as_deref(),
            Some(belt.unit)
        );
        let cart_pole = Layout::new(occupant_generated::model("cart_pole").unwrap().info());
        assert!(cart_pole.settling().is_none());
        assert!(cart_pole
            .variables()
            .all(|v| !matches!(v, Variable::StartSettled | Variable::SettledBeltForce)));
    }
}
