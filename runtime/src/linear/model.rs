//! The LTI model of the paper's (3): a first-order Taylor expansion of the generated equations
//! about an operating point, split into the disturbance w (B1, D11, D21) and the control u (B2,
//! D12, D22) for the performance outputs z (C1) and the measured outputs y (C2).

use nalgebra::{DMatrix, DVector};
use occupant_generated::{InputKind, ModelInfo};

use crate::dynamics::{forward_dynamics, state_jacobian};
use crate::error::{Error, Result};
use crate::naming::state_label;
use crate::system::{System, Workspace};

/// Which model inputs and outputs the LTI model keeps, as indices into the model's arrays.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LinearChannels {
    /// Disturbance inputs w (the acceleration-field inputs, e.g. a base acceleration).
    pub w: Vec<usize>,
    /// Control inputs u (the force inputs, e.g. an actuator force).
    pub u: Vec<usize>,
    /// Performance outputs z (e.g. an acceleration to keep small).
    pub z: Vec<usize>,
    /// Measured outputs y (e.g. a displacement at a sensor).
    pub y: Vec<usize>,
}

impl LinearChannels {
    /// w = every acceleration-field input, u = every force input, z and y the outputs named.
    pub fn by_name(info: &'static ModelInfo, z: &[&str], y: &[&str]) -> Result<Self> {
        let inputs = |kind: InputKind| {
            (0..info.nu())
                .filter(|&i| info.inputs[i].kind == kind)
                .collect::<Vec<_>>()
        };
        let outputs = |names: &[&str]| {
            names
                .iter()
                .map(|&name| {
                    info.outputs
                        .iter()
                        .position(|o| o.name == name)
                        .ok_or_else(|| Error::UnknownName {
                            model: info.name,
                            what: "output",
                            name: name.to_owned(),
                            known: info.outputs.iter().map(|o| o.name).collect(),
                        })
                })
                .collect::<Result<Vec<_>>>()
        };
        Ok(Self {
            w: inputs(InputKind::Field),
            u: inputs(InputKind::Force),
            z: outputs(z)?,
            y: outputs(y)?,
        })
    }
}

/// Δx' = A Δx + B1 Δw + B2 Δu + drift, z = z* + C1 Δx + D11 Δw + D12 Δu,
/// y = y* + C2 Δx + D21 Δw + D22 Δu, with Δx = x - x*, x = [q; qd] and the inputs at the point
/// (the paper's w* = u* = 0). The paper's (3) drops `drift` = f(x*, w*, u*) and the output
/// values at the point; they are kept here so that callers can choose.
#[derive(Debug, Clone)]
pub struct LinearModel {
    /// The model's dimensions and names.
    pub info: &'static ModelInfo,
    /// The channels kept.
    pub channels: LinearChannels,
    /// Time (s) of the trajectory sample the point was taken from (a label).
    pub time: f64,
    /// The operating point x* = [q*; qd*].
    pub x_star: DVector<f64>,
    /// All model inputs at the point, in the model's order.
    pub inputs_star: Vec<f64>,
    /// d[qd; qdd]/dx, 2nq x 2nq.
    pub a: DMatrix<f64>,
    /// d[qd; qdd]/dw, 2nq x nw.
    pub b1: DMatrix<f64>,
    /// d[qd; qdd]/du, 2nq x nu.
    pub b2: DMatrix<f64>,
    /// dz/dx, nz x 2nq.
    pub c1: DMatrix<f64>,
    /// dy/dx, ny x 2nq.
    pub c2: DMatrix<f64>,
    /// dz/dw, dz/du, dy/dw, dy/du.
    pub d11: DMatrix<f64>,
    pub d12: DMatrix<f64>,
    pub d21: DMatrix<f64>,
    pub d22: DMatrix<f64>,
    /// f(x*, w*, u*) = [qd*; qdd*]: the state derivative at the point, which (3) drops.
    pub drift: DVector<f64>,
    /// z and y at the point.
    pub z_star: DVector<f64>,
    pub y_star: DVector<f64>,
    /// The parameter values the model was expanded with, in the model's order: those of the
    /// system given to [`linearize`]. With them, the generated equations at x* and the inputs at
    /// the point reproduce every matrix above by finite differences.
    pub params: Vec<f64>,
    /// The force laws left out of the expansion: set to zero in [`params`](Self::params) by the
    /// caller that linearized a reduced model (empty from [`linearize`] itself).
    pub left_out: Vec<LeftOut>,
}

/// A force law left out of a linearization, by setting its parameters to zero.
#[derive(Debug, Clone, PartialEq)]
pub struct LeftOut {
    /// The force element, as the model names it.
    pub element: &'static str,
    /// Indices into the model's parameters that were set to zero.
    pub parameters: Vec<usize>,
    /// Their values in the system the caller was given, in the order of `parameters`.
    pub values: Vec<f64>,
    /// Why the law is left out.
    pub why: &'static str,
}

/// The full first-order Taylor expansion of `system` about an arbitrary point: positions `q`,
/// velocities `qd` and model inputs `inputs` (all the model's inputs, in its order), from the
/// generated analytic Jacobians, every force element included; `t` (s) labels the point and
/// errors. For a state of a trajectory with its velocities and inputs (the CLI's `linearize
/// --full-state`) or any state of your own.
///
/// Not the paper's LTI model (3) of the pipeline: about a state at rest (qd = 0) of a model
/// with contact friction, A keeps the friction's regularization slope mu F_n / eps (about 3e4
/// N s/m under the design model's pelvis), a damping no sliding occupant has, which glues the
/// occupant to the seat. `occupant_analysis::at_rest::linearize_at_rest` (crate
/// `occupant-analysis`) is this function about [q; 0] with w = u = 0 without that slope: on the
/// design model's settled state the spectral abscissa of A is -0.035 1/s here and -0.214 1/s
/// there.
pub fn linearize(
    system: &System,
    ws: &mut Workspace,
    channels: &LinearChannels,
    t: f64,
    q: &[f64],
    qd: &[f64],
    inputs: &[f64],
) -> Result<LinearModel> {
    let info = system.info();
    let (nq, nu) = (info.nq(), info.nu());
    let jacobian = state_jacobian(system, ws, t, q, qd, inputs)?;
    let mut qdd = vec![0.0; nq];
    forward_dynamics(system, ws, t, q, qd, inputs, &mut qdd)?;

    // Outputs y(q, qd, qdd(q, qd, u), u): the chain rule through the accelerations.
    let (p, ny) = (system.params(), info.ny());
    let mut outputs = vec![0.0; ny];
    system.model().outputs(p, q, qd, &qdd, inputs, &mut outputs);
    let (mut dq, mut dqd) = (vec![0.0; ny * nq], vec![0.0; ny * nq]);
    let (mut dqdd, mut du) = (vec![0.0; ny * nq], vec![0.0; ny * nu]);
    system.model().output_jacobians(
        p, q, qd, &qdd, inputs, &mut dq, &mut dqd, &mut dqdd, &mut du,
    );
    let dy_dx = DMatrix::from_fn(ny, 2 * nq, |i, j| {
        if j < nq {
            dq[i * nq + j]
        } else {
            dqd[i * nq + j - nq]
        }
    });
    let dy_dqdd = DMatrix::from_row_slice(ny, nq, &dqdd);
    let accel_rows = jacobian.a.rows(nq, nq);
    let output_x = dy_dx + &dy_dqdd * accel_rows;
    let output_u = DMatrix::from_row_slice(ny, nu, &du) + &dy_dqdd * jacobian.b.rows(nq, nq);

    let rows = |m: &DMatrix<f64>, r: &[usize]| m.select_rows(r);
    let cols = |m: &DMatrix<f64>, c: &[usize]| m.select_columns(c);
    let sub = |m: &DMatrix<f64>, r: &[usize], c: &[usize]| m.select_rows(r).select_columns(c);
    let x_star = DVector::from_iterator(2 * nq, q.iter().chain(qd).copied());
    let drift = DVector::from_iterator(2 * nq, qd.iter().chain(&qdd).copied());
    let values = DVector::from_column_slice(&outputs);
    let model = LinearModel {
        info,
        time: t,
        x_star,
        inputs_star: inputs.to_vec(),
        b1: cols(&jacobian.b, &channels.w),
        b2: cols(&jacobian.b, &channels.u),
        c1: rows(&output_x, &channels.z),
        c2: rows(&output_x, &channels.y),
        d11: sub(&output_u, &channels.z, &channels.w),
        d12: sub(&output_u, &channels.z, &channels.u),
        d21: sub(&output_u, &channels.y, &channels.w),
        d22: sub(&output_u, &channels.y, &channels.u),
        a: jacobian.a,
        drift,
        z_star: values.select_rows(&channels.z),
        y_star: values.select_rows(&channels.y),
        channels: channels.clone(),
        params: p.to_vec(),
        left_out: Vec::new(),
    };
    Ok(model)
}

impl LinearModel {
    /// Number of states, 2 nq.
    pub fn nx(&self) -> usize {
        self.a.nrows()
    }

    /// The stacked input matrix [B1 B2] for [w; u].
    pub fn b(&self) -> DMatrix<f64> {
        concat_columns(&self.b1, &self.b2)
    }

    /// The stacked output matrix [C1; C2] for [z; y].
    pub fn c(&self) -> DMatrix<f64> {
        concat_rows(&self.c1, &self.c2)
    }

    /// The stacked feedthrough [[D11 D12]; [D21 D22]].
    pub fn d(&self) -> DMatrix<f64> {
        concat_rows(
            &concat_columns(&self.d11, &self.d12),
            &concat_columns(&self.d21, &self.d22),
        )
    }

    /// Names of the states (`q3 (lumbar)`, `qd3 (d_lumbar)`), in state order.
    pub fn state_names(&self) -> Vec<String> {
        (0..self.nx()).map(|i| state_label(self.info, i)).collect()
    }

    /// Names of [w; u] and of [z; y], in the order of [`b`](Self::b) and [`c`](Self::c).
    pub fn input_names(&self) -> Vec<&'static str> {
        let c = &self.channels;
        c.w.iter()
            .chain(&c.u)
            .map(|&i| self.info.inputs[i].name)
            .collect()
    }

    /// Names of [z; y], in the order of [`c`](Self::c).
    pub fn output_names(&self) -> Vec<&'static str> {
        let c = &self.channels;
        c.z.iter()
            .chain(&c.y)
            .map(|&i| self.info.outputs[i].name)
            .collect()
    }

    /// The model inputs (in the model's order) for deviations `w` and `u` from the point.
    pub fn model_inputs(&self, w: &[f64], u: &[f64]) -> Vec<f64> {
        let mut inputs = self.inputs_star.clone();
        for (&i, v) in self.channels.w.iter().zip(w) {
            inputs[i] += v;
        }
        for (&i, v) in self.channels.u.iter().zip(u) {
            inputs[i] += v;
        }
        inputs
    }
}

/// [a b] side by side.
pub(crate) fn concat_columns(a: &DMatrix<f64>, b: &DMatrix<f64>) -> DMatrix<f64> {
    let mut m = DMatrix::zeros(a.nrows(), a.ncols() + b.ncols());
    m.columns_mut(0, a.ncols()).copy_from(a);
    m.columns_mut(a.ncols(), b.ncols()).copy_from(b);
    m
}

/// [a; b] stacked.
pub(crate) fn concat_rows(a: &DMatrix<f64>, b: &DMatrix<f64>) -> DMatrix<f64> {
    let mut m = DMatrix::zeros(a.nrows() + b.nrows(), a.ncols());
    m.rows_mut(0, a.nrows()).copy_from(a);
    m.rows_mut(a.nrows(), b.nrows()).copy_from(b);
    m
}
