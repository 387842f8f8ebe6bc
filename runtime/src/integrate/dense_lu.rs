//! In-place LU factorization with partial pivoting of the iteration matrix s I - J of the
//! linearly implicit methods: dense, row-major, allocated once.

/// The factors L U = P (s I - J) of an n x n matrix, row-major: U on and above the diagonal, the
/// multipliers of L (unit diagonal) below it.
pub(super) struct DenseLu {
    n: usize,
    lu: Vec<f64>,
    /// Row swapped with row k at elimination step k.
    pivots: Vec<usize>,
}

impl DenseLu {
    pub fn new(n: usize) -> Self {
        Self {
            n,
            lu: vec![0.0; n * n],
            pivots: vec![0; n],
        }
    }

    /// Factors `shift` I - `jacobian` (row-major n x n). Returns false when a pivot is zero or
    /// not finite: the matrix is singular to working precision (the factors are then unusable).
    pub fn factor_shifted(&mut self, shift: f64, jacobian: &[f64]) -> bool {
        let n = self.n;
        for (l, &j) in self.lu.iter_mut().zip(jacobian) {
            *l = -j;
        }
        for i in 0..n {
            self.lu[i * n + i] += shift;
        }
        for k in 0..n {
            let pivot_row = (k..n)
                .max_by(|&a, &b| {
                    self.lu[a * n + k]
                        .abs()
                        .total_cmp(&self.lu[b * n + k].abs())
                })
                .unwrap_or(k);
            self.pivots[k] = pivot_row;
            if pivot_row != k {
                for j in 0..n {
                    self.lu.swap(k * n + j, pivot_row * n + j);
                }
            }
            let pivot = self.lu[k * n + k];
            if pivot == 0.0 || !pivot.is_finite() {
                return false;
            }
            let (upper, lower) = self.lu.split_at_mut((k + 1) * n);
            let row_k = &upper[k * n + k + 1..(k + 1) * n];
            for row in lower.chunks_exact_mut(n) {
                let factor = row[k] / pivot;
                row[k] = factor;
                if factor != 0.0 {
                    for (r, &u) in row[k + 1..].iter_mut().zip(row_k) {
                        *r -= factor * u;
                    }
                }
            }
        }
        true
    }

    /// Solves (s I - J) y = b in place of `b` with the factors of the last successful
    /// [`factor_shifted`](Self::factor_shifted).
    pub fn solve(&self, b: &mut [f64]) {
        let n = self.n;
        for k in 0..n {
            b.swap(k, self.pivots[k]);
        }
        for i in 0..n {
            let row = &self.lu[i * n..i * n + i];
            let sum: f64 = row.iter().zip(&b[..i]).map(|(l, y)| l * y).sum();
            b[i] -= sum;
        }
        for i in (0..n).rev() {
            let row = &self.lu[i * n..(i + 1) * n];
            let sum: f64 = row[i + 1..]
                .iter()
                .zip(&b[i + 1..])
                .map(|(u, y)| u * y)
                .sum();
            b[i] = (b[i] - sum) / row[i];
        }
    }
}
