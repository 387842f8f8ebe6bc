//! In-place dense LU factorization with partial pivoting and solves with it, on row-major
//! slices and without allocation; for the small non-symmetric systems of the estimators.

/// A pivot column with no nonzero entry at or below the diagonal: the matrix is singular.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SingularPivot {
    pub index: usize,
}

impl core::fmt::Display for SingularPivot {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(
            f,
            "the matrix is singular: column {} has no nonzero pivot at or below the diagonal",
            self.index
        )
    }
}

impl core::error::Error for SingularPivot {}

/// P A = L U in place for the n x n row-major `a`: L below the diagonal (unit diagonal
/// implied), U on and above it; `pivots` (n entries) receives the row exchanges.
pub fn factor(a: &mut [f64], n: usize, pivots: &mut [usize]) -> Result<(), SingularPivot> {
    for k in 0..n {
        let mut p = k;
        for i in k + 1..n {
            if a[i * n + k].abs() > a[p * n + k].abs() {
                p = i;
            }
        }
        let pivot = a[p * n + k];
        if pivot == 0.0 || !pivot.is_finite() {
            return Err(SingularPivot { index: k });
        }
        pivots[k] = p;
        swap_rows(a, n, k, p);
        let inverse = 1.0 / pivot;
        let (top, bottom) = a.split_at_mut((k + 1) * n);
        let row_k = &top[k * n..];
        for row_i in bottom.chunks_exact_mut(n) {
            let l = row_i[k] * inverse;
            row_i[k] = l;
            if l != 0.0 {
                axpy(-l, &row_k[k + 1..], &mut row_i[k + 1..]);
            }
        }
    }
    Ok(())
}

/// Solves A X = B in place for the n x `ncols` row-major `b`, given the factors and pivots
/// from [`factor`].
pub fn solve(lu: &[f64], n: usize, pivots: &[usize], b: &mut [f64], ncols: usize) {
    for (k, &p) in pivots.iter().enumerate() {
        swap_rows(b, ncols, k, p);
    }
    if ncols == 1 {
        return solve_vector(lu, n, b);
    }
    // L Y = P B, top to bottom.
    for i in 0..n {
        let (done, rest) = b.split_at_mut(i * ncols);
        let row_i = &mut rest[..ncols];
        for (k, row_k) in done.chunks_exact(ncols).enumerate() {
            axpy(-lu[i * n + k], row_k, row_i);
        }
    }
    // U X = Y, bottom to top.
    for i in (0..n).rev() {
        let (head, done) = b.split_at_mut((i + 1) * ncols);
        let row_i = &mut head[i * ncols..];
        for (k, row_k) in done.chunks_exact(ncols).enumerate() {
            axpy(-lu[i * n + i + 1 + k], row_k, row_i);
        }
        let d = 1.0 / lu[i * n + i];
        row_i.iter_mut().for_each(|x| *x *= d);
    }
}

/// [`solve`] for one (already permuted) right-hand side, column by column: the updates of one
/// column are independent, where a dot product would be a chain of dependent additions, and
/// the pivot reciprocals stay off the chain through `b`.
fn solve_vector(lu: &[f64], n: usize, b: &mut [f64]) {
    for k in 0..n {
        let y = b[k];
        if y != 0.0 {
            for (bi, row) in b[k + 1..].iter_mut().zip(lu[(k + 1) * n..].chunks_exact(n)) {
                *bi -= row[k] * y;
            }
        }
    }
    for k in (0..n).rev() {
        let y = b[k] * (1.0 / lu[k * n + k]);
        b[k] = y;
        if y != 0.0 {
            for (bi, row) in b[..k].iter_mut().zip(lu.chunks_exact(n)) {
                *bi -= row[k] * y;
            }
        }
    }
}

fn swap_rows(a: &mut [f64], ncols: usize, i: usize, j: usize) {
    if i != j {
        for c in 0..ncols {
            a.swap(i * ncols + c, j * ncols + c);
        }
    }
}

/// y += alpha x.
fn axpy(alpha: f64, x: &[f64], y: &mut [f64]) {
    y.iter_mut().zip(x).for_each(|(y, x)| *y += alpha * x);
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::*;
    use std::vec;

    #[test]
    fn solves_a_system_needing_pivots() {
        // A zero leading pivot forces a row exchange; two right-hand sides.
        let n = 3;
        let original = [0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 4.0];
        let x = [1.0, -2.0, 0.5, 3.0, 2.0, -1.0];
        let mut b = vec![0.0; 6];
        for i in 0..n {
            for c in 0..2 {
                b[i * 2 + c] = (0..n).map(|k| original[i * n + k] * x[k * 2 + c]).sum();
            }
        }
        let (mut a, mut pivots) = (original, vec![0; n]);
        factor(&mut a, n, &mut pivots).unwrap();
        solve(&a, n, &pivots, &mut b, 2);
        for (got, want) in b.iter().zip(x) {
            assert!((got - want).abs() <= 1e-14, "{got} vs {want}");
        }
        // One right-hand side takes the column-oriented path.
        let mut first: std::vec::Vec<f64> = (0..n)
            .map(|i| (0..n).map(|k| original[i * n + k] * x[k * 2]).sum())
            .collect();
        solve(&a, n, &pivots, &mut first, 1);
        for (i, got) in first.iter().enumerate() {
            assert!((got - x[i * 2]).abs() <= 1e-14, "{got} vs {}", x[i * 2]);
        }
        // The second row is twice the first: nothing is left below the second pivot.
        let mut singular = [1.0, 2.0, 2.0, 4.0];
        let failure = factor(&mut singular, 2, &mut pivots).unwrap_err();
        assert_eq!(failure, SingularPivot { index: 1 });
        assert_eq!(
            std::format!("{failure}"),
            "the matrix is singular: column 1 has no nonzero pivot at or below the diagonal"
        );
    }
}
