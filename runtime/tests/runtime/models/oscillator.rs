//! m x'' + c x' + k x = F: a spring-mass-damper with closed-form responses.

use occupant_generated::{Input, InputKind, Model, ModelInfo, Output};

use super::{parameter, translation};

pub struct Oscillator;

pub static INFO: ModelInfo = ModelInfo {
    name: "oscillator",
    spec_hash: "none",
    generator: "hand-written test model",
    coordinates: &[translation("x", 0.1, -0.2)],
    parameters: &[
        parameter("m", "kg", 1.5),
        parameter("c", "N s/m", 0.8),
        parameter("k", "N/m", 40.0),
    ],
    inputs: &[Input {
        name: "F",
        unit: "N",
        kind: InputKind::Force,
        description: "force on the mass along x",
    }],
    outputs: &[
        Output {
            name: "spring_force",
            unit: "N",
            description: "k x, positive stretched",
        },
        Output {
            name: "acceleration",
            unit: "m/s^2",
            description: "x''",
        },
    ],
    elements: &[],
    spec_file: "(hand-written)",
    roles: occupant_generated::Roles::NONE,
    drawing: occupant_generated::Drawing::NONE,
    singularities: &[],
    mass_paths: &[&[]],
};

/// Position (m) and velocity (m/s) at time `t` (s) of the underdamped oscillator with mass `m`,
/// damping `c` and stiffness `k` under the constant force `f`, from `x0`, `v0`.
pub fn step_response(m: f64, c: f64, k: f64, f: f64, x0: f64, v0: f64, t: f64) -> (f64, f64) {
    let wn = (k / m).sqrt();
    let zeta = c / (2.0 * (k * m).sqrt());
    assert!(zeta < 1.0, "underdamped only");
    let sigma = zeta * wn;
    let wd = wn * (1.0 - zeta * zeta).sqrt();
    let a = x0 - f / k;
    let b = (v0 + sigma * a) / wd;
    let (s, co, decay) = ((wd * t).sin(), (wd * t).cos(), (-sigma * t).exp());
    let x = f / k + decay * (a * co + b * s);
    let v = decay * ((-sigma * a + wd * b) * co + (-sigma * b - wd * a) * s);
    (x, v)
}

/// Position (m) and velocity (m/s) at time `t` (s) of the undamped oscillator at rest at 0
/// under the ramp force F = `rate` t (`rate` in N/s).
pub fn ramp_response(m: f64, k: f64, rate: f64, t: f64) -> (f64, f64) {
    let w = (k / m).sqrt();
    let x = rate / k * (t - (w * t).sin() / w);
    let v = rate / k * (1.0 - (w * t).cos());
    (x, v)
}

impl Model for Oscillator {
    fn info(&self) -> &'static ModelInfo {
        &INFO
    }
    fn mass_matrix(&self, p: &[f64], _q: &[f64], m: &mut [f64]) {
        m[0] = p[0];
    }
    fn bias_forces(&self, p: &[f64], q: &[f64], _qd: &[f64], k: &mut [f64]) {
        k[0] = -p[2] * q[0];
    }
    fn nonconservative_forces(
        &self,
        p: &[f64],
        _q: &[f64],
        qd: &[f64],
        u: &[f64],
        qnc: &mut [f64],
    ) {
        qnc[0] = -p[1] * qd[0] + u[0];
    }
    fn dynamics(&self, p: &[f64], q: &[f64], qd: &[f64], u: &[f64], m: &mut [f64], f: &mut [f64]) {
        m[0] = p[0];
        f[0] = -p[2] * q[0] - p[1] * qd[0] + u[0];
    }
    fn force_jacobians(
        &self,
        p: &[f64],
        _q: &[f64],
        _qd: &[f64],
        _u: &[f64],
        df_dq: &mut [f64],
        df_dqd: &mut [f64],
        df_du: &mut [f64],
    ) {
        df_dq[0] = -p[2];
        df_dqd[0] = -p[1];
        df_du[0] = 1.0;
    }
    fn mass_matrix_derivative(&self, _p: &[f64], _q: &[f64], _a: &[f64], dma_dq: &mut [f64]) {
        dma_dq[0] = 0.0;
    }
    fn outputs(&self, p: &[f64], q: &[f64], _qd: &[f64], qdd: &[f64], _u: &[f64], y: &mut [f64]) {
        y[0] = p[2] * q[0];
        y[1] = qdd[0];
    }
    fn output_jacobians(
        &self,
        p: &[f64],
        _q: &[f64],
        _qd: &[f64],
        _qdd: &[f64],
        _u: &[f64],
        dy_dq: &mut [f64],
        dy_dqd: &mut [f64],
        dy_dqdd: &mut [f64],
        dy_du: &mut [f64],
    ) {
        dy_dq.copy_from_slice(&[p[2], 0.0]);
        dy_dqd.copy_from_slice(&[0.0, 0.0]);
        dy_dqdd.copy_from_slice(&[0.0, 1.0]);
        dy_du.copy_from_slice(&[0.0, 0.0]);
    }
    fn energy(&self, p: &[f64], q: &[f64], qd: &[f64]) -> [f64; 2] {
        [0.5 * p[0] * qd[0] * qd[0], 0.5 * p[2] * q[0] * q[0]]
    }
}
