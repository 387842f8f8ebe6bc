//! x'' = sqrt(1 - x): from rest at x = 0 the mass accelerates past x = 1 m, where the force
//! becomes NaN.

use occupant_generated::{Model, ModelInfo};

use super::translation;

pub struct NanForce;

pub static INFO: ModelInfo = ModelInfo {
    name: "nan_force",
    spec_hash: "none",
    generator: "hand-written test model",
    coordinates: &[translation("x", 0.0, 0.0)],
    parameters: &[],
    inputs: &[],
    outputs: &[],
    elements: &[],
    spec_file: "(hand-written)",
    roles: occupant_generated::Roles::NONE,
    drawing: occupant_generated::Drawing::NONE,
    singularities: &[],
    mass_paths: &[&[]],
};

impl Model for NanForce {
    fn info(&self) -> &'static ModelInfo {
        &INFO
    }
    fn mass_matrix(&self, _p: &[f64], _q: &[f64], m: &mut [f64]) {
        m[0] = 1.0;
    }
    fn bias_forces(&self, _p: &[f64], q: &[f64], _qd: &[f64], k: &mut [f64]) {
        k[0] = (1.0 - q[0]).sqrt();
    }
    fn nonconservative_forces(
        &self,
        _p: &[f64],
        _q: &[f64],
        _qd: &[f64],
        _u: &[f64],
        qnc: &mut [f64],
    ) {
        qnc[0] = 0.0;
    }
    fn dynamics(
        &self,
        _p: &[f64],
        q: &[f64],
        _qd: &[f64],
        _u: &[f64],
        m: &mut [f64],
        f: &mut [f64],
    ) {
        m[0] = 1.0;
        f[0] = (1.0 - q[0]).sqrt();
    }
    fn force_jacobians(
        &self,
        _p: &[f64],
        q: &[f64],
        _qd: &[f64],
        _u: &[f64],
        df_dq: &mut [f64],
        df_dqd: &mut [f64],
        _df_du: &mut [f64],
    ) {
        df_dq[0] = -0.5 / (1.0 - q[0]).sqrt();
        df_dqd[0] = 0.0;
    }
    fn mass_matrix_derivative(&self, _p: &[f64], _q: &[f64], _a: &[f64], dma_dq: &mut [f64]) {
        dma_dq[0] = 0.0;
    }
    fn outputs(
        &self,
        _p: &[f64],
        _q: &[f64],
        _qd: &[f64],
        _qdd: &[f64],
        _u: &[f64],
        _y: &mut [f64],
    ) {
    }
    fn output_jacobians(
        &self,
        _p: &[f64],
        _q: &[f64],
        _qd: &[f64],
        _qdd: &[f64],
        _u: &[f64],
        _dy_dq: &mut [f64],
        _dy_dqd: &mut [f64],
        _dy_dqdd: &mut [f64],
        _dy_du: &mut [f64],
    ) {
    }
    fn energy(&self, _p: &[f64], q: &[f64], qd: &[f64]) -> [f64; 2] {
        [0.5 * qd[0] * qd[0], (2.0 / 3.0) * (1.0 - q[0]).powf(1.5)]
    }
}
