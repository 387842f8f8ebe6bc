//! In-place dense Cholesky factorization A = L L^T and solves with it, on row-major slices and
//! without allocation; meant for the small systems (n up to a few dozen) of generated models.

/// A pivot that was not positive and finite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PivotFailure {
    /// Row (and column) of the pivot.
    pub index: usize,
    /// The pivot: a_jj - sum_k l_jk^2 before its square root.
    pub value: f64,
}

impl core::fmt::Display for PivotFailure {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(
            f,
            "the matrix is not positive definite: pivot {} is {:e}",
            self.index, self.value
        )
    }
}

impl core::error::Error for PivotFailure {}

/// Overwrites the lower triangle of the symmetric n x n matrix `a` with L such that A = L L^T,
/// and the strict upper triangle with L^T (so that solves read columns of L as contiguous
/// rows). Reads only the lower triangle of `a`.
pub fn factor(a: &mut [f64], n: usize) -> Result<(), PivotFailure> {
    for j in 0..n {
        let row_j = j * n;
        let pivot = a[row_j + j] - dot(&a[row_j..row_j + j], &a[row_j..row_j + j]);
        if !(pivot > 0.0 && pivot.is_finite()) {
            return Err(PivotFailure {
                index: j,
                value: pivot,
            });
        }
        let l_jj = libm::sqrt(pivot);
        a[row_j + j] = l_jj;
        let inverse = 1.0 / l_jj;
        for i in j + 1..n {
            let row_i = i * n;
            let s = dot(&a[row_i..row_i + j], &a[row_j..row_j + j]);
            let l_ij = (a[row_i + j] - s) * inverse;
            a[row_i + j] = l_ij;
            a[row_j + i] = l_ij;
        }
    }
    Ok(())
}

/// Solves A X = B in place for the n x `ncols` row-major `b`, given the factor L from
/// [`factor`]. A vector right-hand side is the case `ncols == 1`.
pub fn solve(l: &[f64], n: usize, b: &mut [f64], ncols: usize) {
    match ncols {
        0 => return,
        1 => return solve_vector(l, n, b),
        _ => {}
    }
    // L Y = B, top to bottom.
    for i in 0..n {
        let (done, rest) = b.split_at_mut(i * ncols);
        let row_i = &mut rest[..ncols];
        for (k, row_k) in done.chunks_exact(ncols).enumerate() {
            axpy(-l[i * n + k], row_k, row_i);
        }
        scale(row_i, 1.0 / l[i * n + i]);
    }
    // L^T X = Y, bottom to top.
    for i in (0..n).rev() {
        let (head, done) = b.split_at_mut((i + 1) * ncols);
        let row_i = &mut head[i * ncols..];
        for (k, row_k) in done.chunks_exact(ncols).enumerate() {
            axpy(-l[(i + 1 + k) * n + i], row_k, row_i);
        }
        scale(row_i, 1.0 / l[i * n + i]);
    }
}

/// [`solve`] for one right-hand side, as axpys over contiguous rows: columns of L (rows of
/// the stored L^T) forward, rows of L backward.
fn solve_vector(l: &[f64], n: usize, b: &mut [f64]) {
    // Reciprocals of the pivots depend on L only, so they stay off the chain through b.
    for i in 0..n {
        let x_i = b[i] * (1.0 / l[i * n + i]);
        b[i] = x_i;
        axpy(-x_i, &l[i * n + i + 1..(i + 1) * n], &mut b[i + 1..]);
    }
    for i in (0..n).rev() {
        let x_i = b[i] * (1.0 / l[i * n + i]);
        b[i] = x_i;
        axpy(-x_i, &l[i * n..i * n + i], &mut b[..i]);
    }
}

fn dot(x: &[f64], y: &[f64]) -> f64 {
    x.iter().zip(y).map(|(a, b)| a * b).sum()
}

/// y += alpha x.
fn axpy(alpha: f64, x: &[f64], y: &mut [f64]) {
    for (yi, xi) in y.iter_mut().zip(x) {
        *yi += alpha * xi;
    }
}

fn scale(x: &mut [f64], alpha: f64) {
    for xi in x {
        *xi *= alpha;
    }
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::*;
    use nalgebra::DMatrix;
    use std::{vec, vec::Vec};

    /// A symmetric positive definite n x n matrix, B B^T + n I with B dense.
    fn spd(n: usize) -> DMatrix<f64> {
        let b = DMatrix::from_fn(n, n, |i, j| ((3 * i + 7 * j) as f64 * 0.37).sin());
        &b * b.transpose() + DMatrix::identity(n, n) * n as f64
    }

    fn row_major(m: &DMatrix<f64>) -> Vec<f64> {
        m.transpose().as_slice().to_vec()
    }

    #[test]
    fn factor_and_solve_match_nalgebra() {
        for n in [1, 2, 5, 12, 40] {
            let a = spd(n);
            let rhs = DMatrix::from_fn(n, 3, |i, j| (i as f64 - 2.0 * j as f64).cos());
            let expected = a.clone().cholesky().unwrap().solve(&rhs);
            let mut l = row_major(&a);
            factor(&mut l, n).unwrap();
            let mut x = row_major(&rhs);
            solve(&l, n, &mut x, 3);
            let actual = DMatrix::from_row_slice(n, 3, &x);
            assert!(
                (actual - &expected).amax() <= 1e-12 * expected.amax(),
                "n = {n}"
            );
        }
    }

    #[test]
    fn factor_names_the_failing_pivot() {
        // Singular: the second pivot is 1 - 1 = 0.
        let mut a = vec![1.0, 1.0, 1.0, 1.0];
        assert_eq!(
            factor(&mut a, 2),
            Err(PivotFailure {
                index: 1,
                value: 0.0
            })
        );
        let mut a = vec![f64::NAN];
        assert_eq!(factor(&mut a, 1).unwrap_err().index, 0);
        let mut a = vec![4.0, 0.0, 0.0, -1.0];
        let failure = factor(&mut a, 2).unwrap_err();
        assert_eq!(
            failure,
            PivotFailure {
                index: 1,
                value: -1.0
            }
        );
        assert_eq!(
            std::format!("{failure}"),
            "the matrix is not positive definite: pivot 1 is -1e0"
        );
    }
}
