//! The coefficients of a Rosenbrock-W method and their transformed form for implementation.
//!
//! A W-method with s stages solves, for i = 1..s,
//! (I - h γ W) k_i = h F(t + α_i h, x + Σ_{j<i} α_ij k_j) + h W Σ_{j<i} γ_ij k_j, and steps to
//! x + Σ b_i k_i (error estimate Σ (b_i - b̂_i) k_i). Its order conditions hold for any matrix
//! W, not only the Jacobian dF/dx: W may be approximate, frozen over several steps, or leave
//! out dF/dt. Only the stability on stiff components needs W close to dF/dx there.
//!
//! With u_i = Σ_{j<=i} γ_ij k_j (Hairer & Wanner, Solving ODEs II, IV.7 (7.25)) no product
//! with W is needed: (I / (h γ) - W) u_i = F(t + α_i h, x + Σ_{j<i} a_ij u_j) + Σ_{j<i}
//! (c_ij / h) u_j, x_new = x + Σ m_i u_i, with a = (α_ij) Γ^-1, c_ij = -(Γ^-1)_ij (j < i),
//! m = b Γ^-1.

/// Stages of [`ROS34PW2`].
pub(super) const STAGES: usize = 4;

/// A Rosenbrock-W method in the classical form.
pub(super) struct WMethod {
    /// The diagonal γ of Γ.
    pub gamma: f64,
    /// α_ij (j < i), row by row.
    pub alpha: [[f64; STAGES]; STAGES],
    /// γ_ij (j < i), row by row.
    pub gamma_off: [[f64; STAGES]; STAGES],
    /// Weights b_i of the solution.
    pub b: [f64; STAGES],
    /// Weights b̂_i of the embedded solution of one order less.
    pub b_hat: [f64; STAGES],
    /// The order of the embedded solution: its local error is O(h^(order + 1)).
    pub embedded_order: u32,
}

/// ROS34PW2 of Rang & Angermann (BIT 45, 2005): 4 stages, order 3 as a W-method (any W),
/// embedded order 2, L-stable and stiffly accurate (the last stage is the solution), so it
/// damps the stiff components completely and keeps order near switches of the right-hand side.
// The coefficients as published, to 17 significant digits.
#[allow(clippy::excessive_precision)]
pub(super) const ROS34PW2: WMethod = WMethod {
    gamma: 4.358_665_215_084_590e-1,
    alpha: [
        [0.0; 4],
        [8.717_330_430_169_180e-1, 0.0, 0.0, 0.0],
        [
            8.445_706_001_536_942e-1,
            -1.129_906_423_648_418e-1,
            0.0,
            0.0,
        ],
        [0.0, 0.0, 1.0, 0.0],
    ],
    gamma_off: [
        [0.0; 4],
        [-8.717_330_430_169_180e-1, 0.0, 0.0, 0.0],
        [
            -9.033_805_701_304_408e-1,
            5.418_067_238_809_533e-2,
            0.0,
            0.0,
        ],
        [
            2.421_238_070_609_535e-1,
            -1.223_250_583_904_515,
            5.452_602_553_351_021e-1,
            0.0,
        ],
    ],
    b: [
        2.421_238_070_609_535e-1,
        -1.223_250_583_904_515,
        1.545_260_255_335_102,
        4.358_665_215_084_590e-1,
    ],
    b_hat: [
        3.781_090_314_581_937e-1,
        -9.604_229_221_242_318e-2,
        0.5,
        2.179_332_607_542_295e-1,
    ],
    embedded_order: 2,
};

/// The transformed coefficients of a [`WMethod`] (see the module documentation).
pub(super) struct Transformed {
    pub gamma: f64,
    /// Nodes α_i = Σ_j α_ij, fractions of the step.
    pub nodes: [f64; STAGES],
    /// a_ij (j < i).
    pub a: [[f64; STAGES]; STAGES],
    /// c_ij (j < i).
    pub c: [[f64; STAGES]; STAGES],
    /// m_i: x_new = x + Σ m_i u_i.
    pub m: [f64; STAGES],
    /// m_i - m̂_i: the error estimate Σ (m_i - m̂_i) u_i.
    pub e: [f64; STAGES],
    /// err^(-exponent) is the step factor that makes the scaled error 1.
    pub exponent: f64,
}

impl WMethod {
    pub fn transformed(&self) -> Transformed {
        // Γ^-1 of the lower triangular Γ by forward substitution, row by row:
        // (Γ^-1)_ij = (δ_ij - Σ_{k<i} γ_ik (Γ^-1)_kj) / γ.
        let mut inverse = [[0.0; STAGES]; STAGES];
        for i in 0..STAGES {
            let mut row = [0.0; STAGES];
            row[i] = 1.0;
            for (k, previous) in inverse[..i].iter().enumerate() {
                for (r, p) in row.iter_mut().zip(previous) {
                    *r -= self.gamma_off[i][k] * p;
                }
            }
            inverse[i] = row.map(|r| r / self.gamma);
        }
        let times_inverse = |row: &[f64; STAGES]| {
            let mut out = [0.0; STAGES];
            for (j, o) in out.iter_mut().enumerate() {
                *o = (j..STAGES).map(|k| row[k] * inverse[k][j]).sum();
            }
            out
        };
        let mut a = [[0.0; STAGES]; STAGES];
        let mut c = [[0.0; STAGES]; STAGES];
        let mut nodes = [0.0; STAGES];
        for i in 0..STAGES {
            a[i] = times_inverse(&self.alpha[i]);
            nodes[i] = self.alpha[i].iter().sum();
            for j in 0..i {
                c[i][j] = -inverse[i][j];
            }
        }
        let m = times_inverse(&self.b);
        let m_hat = times_inverse(&self.b_hat);
        let mut e = [0.0; STAGES];
        for ((e, m), m_hat) in e.iter_mut().zip(m).zip(m_hat) {
            *e = m - m_hat;
        }
        Transformed {
            gamma: self.gamma,
            nodes,
            a,
            c,
            m,
            e,
            exponent: 1.0 / f64::from(self.embedded_order + 1),
        }
    }
}
