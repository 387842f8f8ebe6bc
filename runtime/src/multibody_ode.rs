//! A [`System`] driven by an [`InputSource`] as a first-order system with state x = [q; qd].

use crate::dynamics::{forward_dynamics, state_jacobian_into, StateJacobian};
use crate::error::{ensure_len, Result};
use crate::inputs::InputSource;
use crate::naming::state_label;
use crate::ode::{OdeSystem, Structure};
use crate::system::{System, Workspace};

/// x' = [qd; qdd(q, qd, u(t, q, qd))] for x = [q; qd] (m or rad, m/s or rad/s).
pub struct MultibodyOde<'s, 'a, I: InputSource + ?Sized> {
    system: &'s System<'a>,
    inputs: &'s I,
    workspace: Workspace,
    /// Inputs at the latest evaluation.
    u: Vec<f64>,
    jacobian: StateJacobian,
}

impl<'s, 'a, I: InputSource + ?Sized> MultibodyOde<'s, 'a, I> {
    /// `system` driven by `inputs`, with its own workspace.
    pub fn new(system: &'s System<'a>, inputs: &'s I) -> Self {
        let info = system.info();
        Self {
            system,
            inputs,
            workspace: Workspace::new(info),
            u: vec![0.0; info.nu()],
            jacobian: StateJacobian {
                a: nalgebra::DMatrix::zeros(2 * info.nq(), 2 * info.nq()),
                b: nalgebra::DMatrix::zeros(2 * info.nq(), info.nu()),
            },
        }
    }
}

impl<I: InputSource + ?Sized> OdeSystem for MultibodyOde<'_, '_, I> {
    fn dimension(&self) -> usize {
        2 * self.system.info().nq()
    }

    fn rhs(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<()> {
        let n = self.dimension();
        ensure_len("state x", n, x.len())?;
        ensure_len("derivative dx/dt", n, dxdt.len())?;
        let (q, qd) = x.split_at(n / 2);
        let (dq, dqd) = dxdt.split_at_mut(n / 2);
        self.inputs.inputs(t, q, qd, &mut self.u);
        dq.copy_from_slice(qd);
        forward_dynamics(self.system, &mut self.workspace, t, q, qd, &self.u, dqd)
    }

    /// The analytic state Jacobian at the inputs of (t, x), for the linearly implicit
    /// integrators; inputs that depend on the state (a feedback law) are held, which the
    /// W-method tolerates.
    fn jacobian(&mut self, t: f64, x: &[f64], jacobian: &mut [f64]) -> Result<bool> {
        let n = self.dimension();
        let (q, qd) = x.split_at(n / 2);
        self.inputs.inputs(t, q, qd, &mut self.u);
        state_jacobian_into(
            self.system,
            &mut self.workspace,
            t,
            q,
            qd,
            &self.u,
            &mut self.jacobian,
        )?;
        for (i, row) in jacobian.chunks_exact_mut(n).enumerate() {
            for (j, value) in row.iter_mut().enumerate() {
                *value = self.jacobian.a[(i, j)];
            }
        }
        Ok(true)
    }

    /// q' = qd: the positions are followed by their velocities.
    fn structure(&self) -> Structure {
        Structure {
            second_order: self.dimension() / 2,
            quadratures: 0,
        }
    }

    /// `q0 (theta1)` for positions, `qd0 (d_theta1)` for velocities.
    fn component_name(&self, i: usize) -> String {
        state_label(self.system.info(), i)
    }
}
