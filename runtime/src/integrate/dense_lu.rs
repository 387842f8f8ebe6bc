//! In-place LU factorization with partial pivoting of a small dense matrix: row-major,
//! allocated once.

/// The factors L U = P A of an n x n matrix A, row-major: U on and above the diagonal, the
/// multipliers of L (unit diagonal) below it.
pub(super) struct DenseLu {
    n: usize,
    lu: Vec<f64>,
    /// Row swapped with row k at elimination step k.
    pivots: Vec<usize>,
    /// 1 / U_kk: the solves multiply instead of dividing on their chain of dependent updates.
    inverse_pivots: Vec<f64>,
}

impl DenseLu {
    pub fn new(n: usize) -> Self {
        Self {
            n,
            lu: vec![0.0; n * n],
            pivots: vec![0; n],
            inverse_pivots: vec![0.0; n],
        }
    }

    /// The matrix A to fill (row-major n x n) before [`factor`](Self::factor).
    pub fn matrix_mut(&mut self) -> &mut [f64] {
        &mut self.lu
    }

    /// Factors the matrix filled in through [`matrix_mut`](Self::matrix_mut) in place. Returns
    /// false when a pivot is zero or not finite: A is singular to working precision (the
    /// factors are then unusable).
    pub fn factor(&mut self) -> bool {
        let n = self.n;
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
            let inverse = 1.0 / pivot;
            self.inverse_pivots[k] = inverse;
            let (upper, lower) = self.lu.split_at_mut((k + 1) * n);
            let row_k = &upper[k * n + k + 1..(k + 1) * n];
            for row in lower.chunks_exact_mut(n) {
                let factor = row[k] * inverse;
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

    /// Solves A y = b in place of `b` (length n) with the factors of the last successful
    /// [`factor`](Self::factor). Column by column (axpy), not by dot products: the updates of
    /// one column are independent, where a dot product is a chain of dependent additions.
    pub fn solve(&self, b: &mut [f64]) {
        let n = self.n;
        for k in 0..n {
            b.swap(k, self.pivots[k]);
        }
        for k in 0..n {
            let y = b[k];
            if y != 0.0 {
                for (bi, row) in b[k + 1..]
                    .iter_mut()
                    .zip(self.lu[(k + 1) * n..].chunks_exact(n))
                {
                    *bi -= row[k] * y;
                }
            }
        }
        for k in (0..n).rev() {
            b[k] *= self.inverse_pivots[k];
            let y = b[k];
            if y != 0.0 {
                for (bi, row) in b[..k].iter_mut().zip(self.lu.chunks_exact(n)) {
                    *bi -= row[k] * y;
                }
            }
        }
    }
}
