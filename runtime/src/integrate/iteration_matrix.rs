//! The iteration matrix s I - W of the linearly implicit methods, factored with the
//! [`Structure`] of the system: the quadratures left out (their rows are not solved for), the
//! positions of a second-order system eliminated.
//!
//! With x = [q; v; r] (p positions q whose rates are the velocities v, further components r)
//! the rows of q read s y_q - y_v = b_q, so y_q = (b_q + y_v) / s. Substituted into the other
//! rows, with W = [[0, I, 0], [W_zq, W_zz]] for z = [v; r]:
//! (s I - W_zz - W_zq E / s) y_z = b_z + W_zq b_q / s, where E takes z to its v part. The
//! reduced matrix has n - k - p rows instead of n - k, about half as many for a system that is
//! mostly second order: about a tenth of the factorization work and a quarter of each solve's.
//! W_zq / s is kept from the factorization, so that solves do not need W.

use super::dense_lu::DenseLu;
use crate::ode::Structure;

pub(super) struct IterationMatrix {
    /// The system's dimension n: the row stride of W.
    n: usize,
    /// Positions p eliminated.
    p: usize,
    /// Components solved for: n - k.
    len: usize,
    /// s of the last factorization.
    shift: f64,
    /// W_zq / s of the last factorization, transposed (p x (len - p)): column by column for
    /// the right-hand sides.
    coupling: Vec<f64>,
    /// The factors of the reduced matrix, (len - p) square.
    lu: DenseLu,
}

impl IterationMatrix {
    /// For a system of dimension `n` with `structure` (2 p + k <= n, checked by the caller).
    pub fn new(n: usize, structure: Structure) -> Self {
        let len = n - structure.quadratures;
        let p = structure.second_order;
        Self {
            n,
            p,
            len,
            shift: f64::NAN,
            coupling: vec![0.0; p * (len - p)],
            lu: DenseLu::new(len - p),
        }
    }

    /// The components solved for: all but the quadratures.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Factors `shift` I - `w` (W row-major n x n; its position rows are taken as [0 I 0]).
    /// Returns false when the matrix is singular to working precision.
    pub fn factor(&mut self, shift: f64, w: &[f64]) -> bool {
        let (n, p, m) = (self.n, self.p, self.len - self.p);
        self.shift = shift;
        let matrix = self.lu.matrix_mut();
        for (i, row) in matrix.chunks_exact_mut(m).enumerate() {
            let w_row = &w[(p + i) * n..(p + i + 1) * n];
            for (r, &wz) in row.iter_mut().zip(&w_row[p..p + m]) {
                *r = -wz;
            }
            for (l, (r, &wq)) in row[..p].iter_mut().zip(&w_row[..p]).enumerate() {
                let scaled = wq / shift;
                *r -= scaled;
                self.coupling[l * m + i] = scaled;
            }
            row[i] += shift;
        }
        self.lu.factor()
    }

    /// Solves (s I - W) y = b for the first [`len`](Self::len) components of `b`, in place,
    /// with the factors of the last successful [`factor`](Self::factor).
    pub fn solve(&self, b: &mut [f64]) {
        let (p, len) = (self.p, self.len);
        let m = len - p;
        let (q, z) = b[..len].split_at_mut(p);
        for (&ql, column) in q.iter().zip(self.coupling.chunks_exact(m)) {
            for (zi, c) in z.iter_mut().zip(column) {
                *zi += c * ql;
            }
        }
        self.lu.solve(z);
        let inverse = 1.0 / self.shift;
        for (qi, vi) in q.iter_mut().zip(z.iter()) {
            *qi = (*qi + vi) * inverse;
        }
    }
}
