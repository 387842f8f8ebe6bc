//! A planar double pendulum of point masses with absolute angles from the downward vertical,
//! viscous damping and a torque at the first joint: q-dependent M, Coriolis forces and
//! conserved energy when undamped.

use occupant_generated::{Input, InputKind, Model, ModelInfo, Output};

use super::{parameter, rotation};

pub struct DoublePendulum;

pub static INFO: ModelInfo = ModelInfo {
    name: "double_pendulum",
    spec_hash: "none",
    generator: "hand-written test model",
    coordinates: &[rotation("theta1", 1.2, 0.0), rotation("theta2", -0.4, 1.5)],
    parameters: &[
        parameter("m1", "kg", 1.2),
        parameter("m2", "kg", 0.8),
        parameter("l1", "m", 0.9),
        parameter("l2", "m", 0.6),
        parameter("g", "m/s^2", 9.81),
        parameter("c", "N m s/rad", 0.05),
    ],
    inputs: &[Input {
        name: "tau",
        unit: "N m",
        kind: InputKind::Force,
        description: "torque at the shoulder",
    }],
    outputs: &[Output {
        name: "tip_height",
        unit: "m",
        description: "the tip's height",
    }],
    elements: &[],
    spec_file: "(hand-written)",
    roles: occupant_generated::Roles::NONE,
    drawing: occupant_generated::Drawing::NONE,
    singularities: &[],
    mass_paths: &[&[], &[0]],
};

struct Terms {
    /// m2 l1 l2 cos(theta1 - theta2), m2 l1 l2 sin(theta1 - theta2).
    ac: f64,
    as_: f64,
}

fn terms(p: &[f64], q: &[f64]) -> Terms {
    let a = p[1] * p[2] * p[3];
    let d = q[0] - q[1];
    Terms {
        ac: a * d.cos(),
        as_: a * d.sin(),
    }
}

impl Model for DoublePendulum {
    fn info(&self) -> &'static ModelInfo {
        &INFO
    }
    fn mass_matrix(&self, p: &[f64], q: &[f64], m: &mut [f64]) {
        let Terms { ac, .. } = terms(p, q);
        m.copy_from_slice(&[(p[0] + p[1]) * p[2] * p[2], ac, ac, p[1] * p[3] * p[3]]);
    }
    fn bias_forces(&self, p: &[f64], q: &[f64], qd: &[f64], k: &mut [f64]) {
        let Terms { as_, .. } = terms(p, q);
        k[0] = -as_ * qd[1] * qd[1] - (p[0] + p[1]) * p[4] * p[2] * q[0].sin();
        k[1] = as_ * qd[0] * qd[0] - p[1] * p[4] * p[3] * q[1].sin();
    }
    fn nonconservative_forces(
        &self,
        p: &[f64],
        _q: &[f64],
        qd: &[f64],
        u: &[f64],
        qnc: &mut [f64],
    ) {
        qnc[0] = u[0] - p[5] * qd[0];
        qnc[1] = -p[5] * qd[1];
    }
    fn dynamics(&self, p: &[f64], q: &[f64], qd: &[f64], u: &[f64], m: &mut [f64], f: &mut [f64]) {
        self.mass_matrix(p, q, m);
        let mut k = [0.0; 2];
        self.bias_forces(p, q, qd, &mut k);
        self.nonconservative_forces(p, q, qd, u, f);
        f[0] += k[0];
        f[1] += k[1];
    }
    fn force_jacobians(
        &self,
        p: &[f64],
        q: &[f64],
        qd: &[f64],
        _u: &[f64],
        df_dq: &mut [f64],
        df_dqd: &mut [f64],
        df_du: &mut [f64],
    ) {
        let Terms { ac, as_ } = terms(p, q);
        let (w1, w2) = (qd[0] * qd[0], qd[1] * qd[1]);
        df_dq.copy_from_slice(&[
            -ac * w2 - (p[0] + p[1]) * p[4] * p[2] * q[0].cos(),
            ac * w2,
            ac * w1,
            -ac * w1 - p[1] * p[4] * p[3] * q[1].cos(),
        ]);
        df_dqd.copy_from_slice(&[-p[5], -2.0 * as_ * qd[1], 2.0 * as_ * qd[0], -p[5]]);
        df_du.copy_from_slice(&[1.0, 0.0]);
    }
    fn mass_matrix_derivative(&self, p: &[f64], q: &[f64], a: &[f64], dma_dq: &mut [f64]) {
        let Terms { as_, .. } = terms(p, q);
        dma_dq.copy_from_slice(&[-as_ * a[1], as_ * a[1], -as_ * a[0], as_ * a[0]]);
    }
    fn outputs(&self, p: &[f64], q: &[f64], _qd: &[f64], _qdd: &[f64], _u: &[f64], y: &mut [f64]) {
        y[0] = -p[2] * q[0].cos() - p[3] * q[1].cos();
    }
    fn output_jacobians(
        &self,
        p: &[f64],
        q: &[f64],
        _qd: &[f64],
        _qdd: &[f64],
        _u: &[f64],
        dy_dq: &mut [f64],
        dy_dqd: &mut [f64],
        dy_dqdd: &mut [f64],
        dy_du: &mut [f64],
    ) {
        dy_dq.copy_from_slice(&[p[2] * q[0].sin(), p[3] * q[1].sin()]);
        dy_dqd.fill(0.0);
        dy_dqdd.fill(0.0);
        dy_du.fill(0.0);
    }
    fn energy(&self, p: &[f64], q: &[f64], qd: &[f64]) -> [f64; 2] {
        let Terms { ac, .. } = terms(p, q);
        let kinetic = 0.5 * (p[0] + p[1]) * p[2] * p[2] * qd[0] * qd[0]
            + 0.5 * p[1] * p[3] * p[3] * qd[1] * qd[1]
            + ac * qd[0] * qd[1];
        let potential = -(p[0] + p[1]) * p[4] * p[2] * q[0].cos() - p[1] * p[4] * p[3] * q[1].cos();
        [kinetic, potential]
    }
}
