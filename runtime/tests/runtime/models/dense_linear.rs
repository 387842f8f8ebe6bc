//! M qdd + C qd + K q = B u with dense constant matrices: forward dynamics and the state
//! Jacobian have closed forms in terms of M^-1.

use nalgebra::DMatrix;
use occupant_generated::{Input, InputKind, Model, ModelInfo};

use super::translation;

pub const NQ: usize = 5;
pub const NU: usize = 2;

pub static INFO: ModelInfo = ModelInfo {
    name: "dense_linear",
    spec_hash: "none",
    generator: "hand-written test model",
    coordinates: &[
        translation("s0", 0.1, 0.0),
        translation("s1", -0.2, 0.3),
        translation("s2", 0.0, 0.0),
        translation("s3", 0.05, -0.1),
        translation("s4", 0.0, 0.2),
    ],
    parameters: &[],
    inputs: &[
        Input {
            name: "u0",
            unit: "N",
            kind: InputKind::Force,
            description: "first force",
        },
        Input {
            name: "u1",
            unit: "N",
            kind: InputKind::Force,
            description: "second force",
        },
    ],
    outputs: &[],
    elements: &[],
    spec_file: "(hand-written)",
    roles: occupant_generated::Roles::NONE,
    drawing: occupant_generated::Drawing::NONE,
    singularities: &[],
    mass_paths: &[&[], &[0], &[0, 1], &[0, 1, 2], &[0, 1, 2, 3]],
};

/// The matrices, as nalgebra matrices for oracles.
pub struct DenseLinear {
    /// Symmetric positive definite, kg.
    pub m: DMatrix<f64>,
    /// Not symmetric, N s/m.
    pub c: DMatrix<f64>,
    /// Symmetric, N/m.
    pub k: DMatrix<f64>,
    /// NQ x NU.
    pub b: DMatrix<f64>,
}

impl DenseLinear {
    pub fn new() -> Self {
        let a = DMatrix::from_fn(NQ, NQ, |i, j| ((2 * i + 5 * j) as f64 * 0.71).sin());
        let s = DMatrix::from_fn(NQ, NQ, |i, j| ((i * j) as f64 * 0.3 + 0.2).cos());
        Self {
            m: &a * a.transpose() + DMatrix::identity(NQ, NQ),
            c: DMatrix::from_fn(NQ, NQ, |i, j| 0.1 * (i as f64 - 0.5 * j as f64)),
            k: &s * s.transpose() + DMatrix::identity(NQ, NQ) * 10.0,
            b: DMatrix::from_fn(NQ, NU, |i, j| (i + 2 * j) as f64 * 0.25 - 0.5),
        }
    }
}

/// matrix v for a slice v.
fn times(matrix: &DMatrix<f64>, v: &[f64]) -> DMatrix<f64> {
    matrix * DMatrix::from_column_slice(v.len(), 1, v)
}

/// Writes `matrix` row-major into `out`.
fn write_row_major(matrix: &DMatrix<f64>, out: &mut [f64]) {
    out.copy_from_slice(matrix.transpose().as_slice());
}

impl Model for DenseLinear {
    fn info(&self) -> &'static ModelInfo {
        &INFO
    }
    fn mass_matrix(&self, _p: &[f64], _q: &[f64], m: &mut [f64]) {
        write_row_major(&self.m, m);
    }
    fn bias_forces(&self, _p: &[f64], q: &[f64], _qd: &[f64], k: &mut [f64]) {
        k.copy_from_slice((-times(&self.k, q)).as_slice());
    }
    fn nonconservative_forces(
        &self,
        _p: &[f64],
        _q: &[f64],
        qd: &[f64],
        u: &[f64],
        qnc: &mut [f64],
    ) {
        qnc.copy_from_slice((times(&self.b, u) - times(&self.c, qd)).as_slice());
    }
    fn dynamics(&self, _p: &[f64], q: &[f64], qd: &[f64], u: &[f64], m: &mut [f64], f: &mut [f64]) {
        write_row_major(&self.m, m);
        f.copy_from_slice((times(&self.b, u) - times(&self.c, qd) - times(&self.k, q)).as_slice());
    }
    fn force_jacobians(
        &self,
        _p: &[f64],
        _q: &[f64],
        _qd: &[f64],
        _u: &[f64],
        df_dq: &mut [f64],
        df_dqd: &mut [f64],
        df_du: &mut [f64],
    ) {
        write_row_major(&-&self.k, df_dq);
        write_row_major(&-&self.c, df_dqd);
        write_row_major(&self.b, df_du);
    }
    fn mass_matrix_derivative(&self, _p: &[f64], _q: &[f64], _a: &[f64], dma_dq: &mut [f64]) {
        dma_dq.fill(0.0);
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
        [
            0.5 * times(&self.m, qd).dot(&DMatrix::from_column_slice(NQ, 1, qd)),
            0.5 * times(&self.k, q).dot(&DMatrix::from_column_slice(NQ, 1, q)),
        ]
    }
}
