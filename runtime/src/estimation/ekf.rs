//! An extended Kalman filter on the nonlinear model, beyond the paper: at every sample the
//! analytic state Jacobian J linearizes the dynamics about the predicted estimate x̂⁻, the
//! nonlinear output equation there gives z (from the measurements before this one, as the LTI
//! estimator's), the measurement y_k corrects the estimate by δ, and a linearly implicit
//! (Rosenbrock-Euler) step from x̂⁺ = x̂⁻ + δ with f(x̂⁺) ≈ f(x̂⁻) + J δ predicts the next
//! state, stable on stiff spring and contact modes.
//!
//! The transition F = (I - h J)^-1 of J = [[0, I], [Jq, Jv]] has the block form
//! F X = [X_top + h R; R] with R = S^-1 (h Jq X_top + X_bottom) and S = I - h Jv - h^2 Jq, so
//! F X costs one nq x nq x 2nq product and one LU solve with 2nq right-hand sides, and
//! F P F^T = F (F P)^T (P symmetric) two of each. These run on row-major buffers with
//! contiguous rows.

use nalgebra::{DMatrix, DVector};
use occupant_realtime::{cholesky, lu};

use crate::dynamics::{
    forward_dynamics, state_jacobian_after_dynamics, state_jacobian_into, StateJacobian,
};
use crate::error::{Error, Result};
use crate::linear::{LinearError, NoiseWeights};
use crate::system::{System, Workspace};

/// The filter's state and its scratch buffers over one system.
pub struct ExtendedKalmanFilter<'s, 'a> {
    system: &'s System<'a>,
    measured: Vec<usize>,
    step: f64,
    /// Process noise per step W h (diagonal) and measurement noise covariance R (sigma^2 I).
    process: DVector<f64>,
    measurement: DMatrix<f64>,
    /// The estimate x̂ = [q̂; q̂d] and its covariance P.
    x: DVector<f64>,
    p: DMatrix<f64>,
    ws: Workspace,
    jacobian: StateJacobian,
    /// Output Jacobians dy/dq, dy/dqd, dy/dqdd, dy/du (row-major).
    dy: [Vec<f64>; 4],
    /// f = [qd; qdd] at the prediction, then linearly corrected to the corrected estimate.
    rate: DVector<f64>,
    /// The measured outputs at the prediction from [`estimate`](Self::estimate), and the
    /// inputs they were evaluated under; `fresh` until the following update.
    predicted: Vec<f64>,
    estimated_under: Vec<f64>,
    fresh: bool,
    buffers: Buffers,
}

/// Buffers reused by every step: the prediction's blocks (row-major) and the update's
/// products.
struct Buffers {
    /// Jq (nq x nq).
    jq: Vec<f64>,
    /// S = I - h Jv - h^2 Jq (nq x nq), overwritten by its LU factors, and the pivots.
    schur: Vec<f64>,
    pivots: Vec<usize>,
    /// h Jq X_top + X_bottom, then R (nq x 2nq).
    rows: Vec<f64>,
    /// (F P)^T and F P, then F (F P)^T (2nq x 2nq).
    fp_t: Vec<f64>,
    fp: Vec<f64>,
    /// H^T (2nq x m), P H^T (2nq x m), S = H P H^T + R (m x m, then its Cholesky factor), the
    /// gain K (2nq x m), the innovation (m) and the correction δ (2nq).
    ht: DMatrix<f64>,
    pht: DMatrix<f64>,
    s: DMatrix<f64>,
    gain: DMatrix<f64>,
    innovation: DVector<f64>,
    delta: DVector<f64>,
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
        let (nx, m) = (2 * nq, measured.len());
        let process = weights.process_intensity(nx) * step;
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
            rate: DVector::zeros(nx),
            predicted: vec![0.0; m],
            estimated_under: vec![0.0; nu],
            fresh: false,
            buffers: Buffers {
                jq: vec![0.0; nq * nq],
                schur: vec![0.0; nq * nq],
                pivots: vec![0; nq],
                rows: vec![0.0; nq * nx],
                fp_t: vec![0.0; nx * nx],
                fp: vec![0.0; nx * nx],
                ht: DMatrix::zeros(nx, m),
                pht: DMatrix::zeros(nx, m),
                s: DMatrix::zeros(m, m),
                gain: DMatrix::zeros(nx, m),
                innovation: DVector::zeros(m),
                delta: DVector::zeros(nx),
            },
        }
    }

    /// The current estimate [q̂; q̂d].
    pub fn state(&self) -> &DVector<f64> {
        &self.x
    }

    /// Restarts from the estimate `x` with covariance `p` (copied; shapes as at construction).
    pub fn reset(&mut self, x: &DVector<f64>, p: &DMatrix<f64>) {
        self.x.copy_from(x);
        self.p.copy_from(p);
    }

    /// One sample at time `t` (s): writes every model output at the predicted estimate into
    /// `outputs`, corrects the estimate with the measurement `y` (the measured outputs) taken
    /// under model inputs `inputs`, then predicts the estimate at t + step with the inputs held:
    /// [`estimate`](Self::estimate) then [`update`](Self::update) with the same inputs.
    pub fn step(&mut self, t: f64, inputs: &[f64], y: &[f64], outputs: &mut [f64]) -> Result<()> {
        self.estimate(t, inputs, outputs)?;
        self.update(t, inputs, y)
    }

    /// Writes every model output at the predicted estimate x̂⁻ (from the measurements before
    /// this sample) under the model inputs `inputs` at time `t` (s) into `outputs`. A real-time
    /// loop calls it before it computes its control, then [`update`](Self::update).
    pub fn estimate(&mut self, t: f64, inputs: &[f64], outputs: &mut [f64]) -> Result<()> {
        let nq = self.system.info().nq();
        let (q, qd) = self.x.as_slice().split_at(nq);
        let mut qdd = std::mem::take(&mut self.ws.qdd);
        let solved = forward_dynamics(self.system, &mut self.ws, t, q, qd, inputs, &mut qdd);
        self.ws.qdd = qdd;
        solved?;
        let (model, params) = (self.system.model(), self.system.params());
        model.outputs(params, q, qd, &self.ws.qdd, inputs, outputs);
        for (p, &i) in self.predicted.iter_mut().zip(&self.measured) {
            *p = outputs[i];
        }
        self.estimated_under.copy_from_slice(inputs);
        self.fresh = true;
        Ok(())
    }

    /// After [`estimate`](Self::estimate) at the same sample: corrects the estimate with the
    /// measurement `y` taken at time `t` (s) and predicts it at t + step under the model
    /// inputs `inputs` held over the step (those the loop applies after this sample). The
    /// linearization (the state Jacobian, and H through the accelerations) is taken under
    /// these inputs; the forward dynamics of the estimate are reused when they equal the
    /// estimate's.
    pub fn update(&mut self, t: f64, inputs: &[f64], y: &[f64]) -> Result<()> {
        if !self.fresh {
            return Err(Error::Linear(LinearError::Unsolvable {
                what: "EKF update",
                reason: format!("at t = {t} s without an estimate at this sample"),
            }));
        }
        self.fresh = false;
        crate::error::ensure_len("EKF measurement y", self.measured.len(), y.len())?;
        let nq = self.system.info().nq();
        let (q, qd) = self.x.as_slice().split_at(nq);
        if self.estimated_under[..] == inputs[..] {
            let qdd = std::mem::take(&mut self.ws.qdd);
            state_jacobian_after_dynamics(
                self.system,
                &mut self.ws,
                q,
                qd,
                inputs,
                &qdd,
                &mut self.jacobian,
            );
            self.ws.qdd = qdd;
        } else {
            state_jacobian_into(
                self.system,
                &mut self.ws,
                t,
                q,
                qd,
                inputs,
                &mut self.jacobian,
            )?;
        }
        // f(x̂⁻) = [qd; qdd], kept for the prediction.
        self.rate.rows_mut(0, nq).copy_from_slice(qd);
        self.rate.rows_mut(nq, nq).copy_from_slice(&self.ws.qdd);
        self.correct(inputs, y)?;
        self.predict()
    }

    /// The measurement update with H = dy/dx + dy/dqdd dqdd/dx at the prediction and the
    /// predicted measured outputs ŷ of [`estimate`](Self::estimate): K = P H^T (H P H^T + R)^-1,
    /// δ = K (y - ŷ), x += δ, f += J δ, P -= K (P H^T)^T.
    fn correct(&mut self, inputs: &[f64], y: &[f64]) -> Result<()> {
        let (model, params) = (self.system.model(), self.system.params());
        let nq = self.system.info().nq();
        let (q, qd) = self.x.as_slice().split_at(nq);
        let qdd = &self.ws.qdd;
        let [dq, dqd, dqdd, du] = &mut self.dy;
        model.output_jacobians(params, q, qd, qdd, inputs, dq, dqd, dqdd, du);
        let accel = self.jacobian.a.rows(nq, nq);
        let b = &mut self.buffers;
        for (r, &i) in self.measured.iter().enumerate() {
            let (direct_q, direct_qd) = (&dq[i * nq..(i + 1) * nq], &dqd[i * nq..(i + 1) * nq]);
            let mut column = b.ht.column_mut(r);
            for j in 0..nq {
                column[j] = direct_q[j];
                column[nq + j] = direct_qd[j];
            }
            // Through the accelerations, unless the output (a position, say) does not read them.
            let through = &dqdd[i * nq..(i + 1) * nq];
            if through.iter().any(|&d| d != 0.0) {
                column.gemv_tr(1.0, &accel, &DVector::from_column_slice(through), 1.0);
            }
        }
        b.pht.gemm(1.0, &self.p, &b.ht, 0.0);
        b.s.gemm_tr(1.0, &b.ht, &b.pht, 0.0);
        b.s += &self.measurement;
        for ((e, &y), &predicted) in b.innovation.iter_mut().zip(y).zip(&self.predicted) {
            *e = y - predicted;
        }
        // K^T = S^-1 (P H^T)^T: the column-major storage of P H^T (nx x m) read row-major is
        // (P H^T)^T, and the solve leaves K^T row-major, i.e. K column-major (S symmetric).
        let m = self.measured.len();
        cholesky::factor(b.s.as_mut_slice(), m).map_err(|_| {
            Error::Linear(LinearError::Singular {
                what: "EKF innovation covariance",
            })
        })?;
        b.gain.copy_from(&b.pht);
        cholesky::solve(b.s.as_slice(), m, b.gain.as_mut_slice(), 2 * nq);
        let gain = &b.gain;
        let innovation = &b.innovation;
        b.delta.gemv(1.0, gain, innovation, 0.0);
        self.x += &b.delta;
        self.rate.gemv(1.0, &self.jacobian.a, &b.delta, 1.0);
        for (k, pht) in gain.column_iter().zip(b.pht.column_iter()) {
            self.p.ger(-1.0, &k, &pht, 1.0);
        }
        Ok(())
    }

    /// The prediction x += h F f, P = F P F^T + W h, with F in block form (module docs).
    fn predict(&mut self) -> Result<()> {
        let nq = self.system.info().nq();
        let nx = 2 * nq;
        let h = self.step;
        let b = &mut self.buffers;
        let a = &self.jacobian.a;
        for i in 0..nq {
            for k in 0..nq {
                let (jq, jv) = (a[(nq + i, k)], a[(nq + i, nq + k)]);
                b.jq[i * nq + k] = jq;
                let identity = if i == k { 1.0 } else { 0.0 };
                b.schur[i * nq + k] = identity - h * jv - h * h * jq;
            }
        }
        lu::factor(&mut b.schur, nq, &mut b.pivots).map_err(|_| {
            Error::Linear(LinearError::Singular {
                what: "EKF prediction matrix I - h Jv - h^2 Jq",
            })
        })?;

        // x += h F f: F f = [f_top + h r; r], r = S^-1 (h Jq f_top + f_bottom).
        let (top, bottom) = self.rate.as_slice().split_at(nq);
        let r = &mut b.rows[..nq];
        for (i, ri) in r.iter_mut().enumerate() {
            let jq_row = &b.jq[i * nq..(i + 1) * nq];
            *ri = bottom[i] + h * jq_row.iter().zip(top).map(|(j, f)| j * f).sum::<f64>();
        }
        lu::solve(&b.schur, nq, &b.pivots, r, 1);
        let x = self.x.as_mut_slice();
        for i in 0..nq {
            x[i] += h * (top[i] + h * r[i]);
            x[nq + i] += h * r[i];
        }

        // P = F (F P)^T + W h (P symmetric, so its storage reads as row-major).
        transition_times(b, h, nq, self.p.as_slice(), Product::First);
        for i in 0..nx {
            for j in 0..nx {
                b.fp_t[j * nx + i] = b.fp[i * nx + j];
            }
        }
        transition_times(b, h, nq, self.p.as_slice(), Product::Second);
        self.p.as_mut_slice().copy_from_slice(&b.fp);
        for (i, w) in self.process.iter().enumerate() {
            self.p[(i, i)] += w;
        }
        symmetrize(&mut self.p);
        Ok(())
    }
}

/// Which product [`transition_times`] forms.
enum Product {
    /// fp = F P.
    First,
    /// fp = F fp_t.
    Second,
}

/// F X into `b.fp` (row-major) for X = `p` or `b.fp_t`: [X_top + h R; R] with
/// R = S^-1 (h Jq X_top + X_bottom), S factored in `b.schur`.
fn transition_times(b: &mut Buffers, h: f64, nq: usize, p: &[f64], product: Product) {
    let nx = 2 * nq;
    let x = match product {
        Product::First => p,
        Product::Second => &b.fp_t,
    };
    for i in 0..nq {
        let row = &mut b.rows[i * nx..(i + 1) * nx];
        row.copy_from_slice(&x[(nq + i) * nx..(nq + i + 1) * nx]);
        for k in 0..nq {
            let c = h * b.jq[i * nq + k];
            row.iter_mut()
                .zip(&x[k * nx..(k + 1) * nx])
                .for_each(|(r, x)| *r += c * x);
        }
    }
    lu::solve(&b.schur, nq, &b.pivots, &mut b.rows, nx);
    let (top, bottom) = b.fp.split_at_mut(nq * nx);
    for ((f, x), r) in top.iter_mut().zip(&x[..nq * nx]).zip(&b.rows) {
        *f = x + h * r;
    }
    bottom.copy_from_slice(&b.rows);
}

/// P = (P + P^T) / 2, in place.
fn symmetrize(p: &mut DMatrix<f64>) {
    let n = p.nrows();
    let values = p.as_mut_slice();
    for i in 0..n {
        for j in 0..i {
            let mean = 0.5 * (values[i * n + j] + values[j * n + i]);
            values[i * n + j] = mean;
            values[j * n + i] = mean;
        }
    }
}
