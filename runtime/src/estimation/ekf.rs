//! An extended Kalman filter on the nonlinear model, beyond the paper: at every sample the
//! analytic state Jacobian linearizes the dynamics about the current estimate, the measurement
//! y_k corrects the estimate, the nonlinear output equation gives z, and a linearly implicit
//! (Rosenbrock-Euler) step predicts the next state, stable on the stiff belt and contact modes.

use nalgebra::{DMatrix, DVector};

use crate::dynamics::{forward_dynamics, state_jacobian_into, StateJacobian};
use crate::error::{Error, Result};
use crate::linear::{LinearError, NoiseWeights};
use crate::system::{System, Workspace};

/// The filter's state and scratch buffers over one system.
pub struct ExtendedKalmanFilter<'s, 'a> {
    system: &'s System<'a>,
    measured: Vec<usize>,
    step: f64,
    /// Process noise per step W h and measurement noise covariance R (sigma^2 I).
    process: DMatrix<f64>,
    measurement: DMatrix<f64>,
    /// The estimate x̂ = [q̂; q̂d] and its covariance P.
    x: DVector<f64>,
    p: DMatrix<f64>,
    ws: Workspace,
    jacobian: StateJacobian,
    /// Output Jacobians dy/dq, dy/dqd, dy/dqdd, dy/du (row-major) and outputs.
    dy: [Vec<f64>; 4],
    outputs: Vec<f64>,
    qdd: Vec<f64>,
}

impl<'s, 'a> ExtendedKalmanFilter<'s, 'a> {
    /// A filter for `system` measuring the outputs `measured` (model output indices), sampled
    /// every `step` s, from the estimate `x0` with covariance `p0`, weighted like the LTI
    /// design by `weights`.
    pub fn new(
        system: &'s System<'a>,
        measured: &[usize],
        step: f64,
        weights: NoiseWeights,
        x0: DVector<f64>,
        p0: DMatrix<f64>,
    ) -> Self {
        let info = system.info();
        let (nq, nu, ny) = (info.nq(), info.nu(), info.ny());
        let nx = 2 * nq;
        let process = DMatrix::from_fn(nx, nx, |i, j| match (i == j, i < nq) {
            (true, true) => weights.position * step,
            (true, false) => weights.velocity * step,
            _ => 0.0,
        });
        let m = measured.len();
        Self {
            system,
            measured: measured.to_vec(),
            step,
            process,
            measurement: DMatrix::identity(m, m) * weights.measurement.powi(2),
            x: x0,
            p: p0,
            ws: Workspace::new(info),
            jacobian: StateJacobian {
                a: DMatrix::zeros(nx, nx),
                b: DMatrix::zeros(nx, nu),
            },
            dy: [
                vec![0.0; ny * nq],
                vec![0.0; ny * nq],
                vec![0.0; ny * nq],
                vec![0.0; ny * nu],
            ],
            outputs: vec![0.0; ny],
            qdd: vec![0.0; nq],
        }
    }

    /// The current estimate [q̂; q̂d].
    pub fn state(&self) -> &DVector<f64> {
        &self.x
    }

    /// Restarts from the estimate `x` with covariance `p`.
    pub fn reset(&mut self, x: DVector<f64>, p: DMatrix<f64>) {
        self.x = x;
        self.p = p;
    }

    /// One sample at time `t` (s): corrects the estimate with the measurement `y` (the
    /// measured outputs) taken under model inputs `inputs`, writes every model output at the
    /// corrected estimate into `outputs`, then predicts the estimate at t + step.
    pub fn step(&mut self, t: f64, inputs: &[f64], y: &[f64], outputs: &mut [f64]) -> Result<()> {
        let (model, params) = (self.system.model(), self.system.params());
        let nq = self.system.info().nq();
        let nx = 2 * nq;
        let (q, qd) = self.x.as_slice().split_at(nq);
        state_jacobian_into(
            self.system,
            &mut self.ws,
            t,
            q,
            qd,
            inputs,
            &mut self.jacobian,
        )?;

        // Measurement update with H = dy/dx + dy/dqdd dqdd/dx at the prediction.
        let qdd = &self.ws.qdd;
        model.outputs(params, q, qd, qdd, inputs, &mut self.outputs);
        let [dq, dqd, dqdd, du] = &mut self.dy;
        model.output_jacobians(params, q, qd, qdd, inputs, dq, dqd, dqdd, du);
        let accel = self.jacobian.a.rows(nq, nq);
        let h = DMatrix::from_fn(self.measured.len(), nx, |r, j| {
            let i = self.measured[r];
            let direct = if j < nq {
                dq[i * nq + j]
            } else {
                dqd[i * nq + j - nq]
            };
            direct
                + (0..nq)
                    .map(|l| dqdd[i * nq + l] * accel[(l, j)])
                    .sum::<f64>()
        });
        let innovation = DVector::from_fn(self.measured.len(), |r, _| {
            y[r] - self.outputs[self.measured[r]]
        });
        let ph = &self.p * h.transpose();
        let s = &h * &ph + &self.measurement;
        let gain = s
            .cholesky()
            .ok_or(Error::Linear(LinearError::Singular {
                what: "EKF innovation covariance",
            }))?
            .solve(&ph.transpose())
            .transpose();
        self.x += &gain * innovation;
        let i_kh = DMatrix::identity(nx, nx) - &gain * &h;
        self.p = &i_kh * &self.p * i_kh.transpose() + &gain * &self.measurement * gain.transpose();

        // Outputs and accelerations at the corrected estimate.
        let (q, qd) = self.x.as_slice().split_at(nq);
        forward_dynamics(self.system, &mut self.ws, t, q, qd, inputs, &mut self.qdd)?;
        model.outputs(params, q, qd, &self.qdd, inputs, outputs);

        // Prediction: x += h (I - h J)^-1 f(x), P = F P F^T + W h with F = (I - h J)^-1.
        let implicit = DMatrix::identity(nx, nx) - &self.jacobian.a * self.step;
        let transition = implicit
            .try_inverse()
            .ok_or(Error::Linear(LinearError::Singular {
                what: "EKF prediction matrix I - h A",
            }))?;
        let rate = DVector::from_iterator(nx, qd.iter().chain(&self.qdd).copied());
        self.x += &transition * rate * self.step;
        self.p = &transition * &self.p * transition.transpose() + &self.process;
        Ok(())
    }
}
