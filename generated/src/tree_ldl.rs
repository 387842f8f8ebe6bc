//! In-place factorization M = L^T D L of a symmetric positive definite matrix whose sparsity
//! follows a tree, and solves with it, on row-major slices and without allocation: the mass
//! matrix of a kinematic tree (Featherstone, "Efficient factorization of the joint-space inertia
//! matrix for branched kinematic trees", IJRR 24(6), 2005).
//!
//! `paths[k]` lists k's ancestors in the tree, root first: lower coordinates, each the parent of
//! the next, the last k's parent. Every nonzero M_ki with i < k must be on it. Eliminating from
//! the last coordinate to the first then creates no fill-in, and the work is about the sum of
//! the squared depths instead of n^3 / 6: the occupant's arms and legs do not couple in M and
//! their rows are not worked on together. A chain, `paths[k] = [0, 1, .., k - 1]`, is the dense
//! case.
//!
//! The factor is kept in M's own array: L_ki (i on k's path) in row k, column i, D_k on the
//! diagonal. This is the general form, over any tree given at run time: the default of
//! [`Model::factor_mass`](crate::Model::factor_mass) and its solves, for models written by hand.
//! A generated model overrides them with the same steps in the same order as straight-line code
//! for its own tree (`codegen/src/emit/mass_factor.rs`), and the two are tested to agree bit for
//! bit (`tests/downstream/tests/mass_matrix.rs`).

/// Overwrites the n x n row-major `a` with the factor of M = L^T D L. Reads and writes only M's
/// diagonal and its lower entries on the paths (the others are zero); the rest of `a` is left
/// as it is. `Err(k)` names the first pivot, from the last coordinate, that is not positive and
/// finite; its value is left at `a[k * n + k]`.
pub fn factor(a: &mut [f64], n: usize, paths: &[&[usize]]) -> Result<(), usize> {
    for k in (0..n).rev() {
        let d = a[k * n + k];
        if !(d > 0.0 && d.is_finite()) {
            return Err(k);
        }
        let inverse = 1.0 / d;
        // Nearest ancestor first: row k's farther entries are still M's when they are used.
        for (m, &i) in paths[k].iter().enumerate().rev() {
            let l_ki = a[k * n + i] * inverse;
            // Row i over its own ancestors, paths[k][..m], and its diagonal.
            a[i * n + i] -= l_ki * a[k * n + i];
            for &j in &paths[k][..m] {
                a[i * n + j] -= l_ki * a[k * n + j];
            }
            a[k * n + i] = l_ki;
        }
    }
    Ok(())
}

/// Solves M X = B in place for the n x `ncols` row-major `b`, given the factor from [`factor`]:
/// X = L^-1 D^-1 L^-T B. A vector right-hand side is the case `ncols == 1`.
pub fn solve(l: &[f64], n: usize, paths: &[&[usize]], b: &mut [f64], ncols: usize) {
    // L^T Z = B, from the leaves to the roots: row k's solution updates its ancestors' rows.
    for k in (0..n).rev() {
        for &i in paths[k] {
            eliminate(b, ncols, i, l[k * n + i], k);
        }
    }
    // Z / D: one vector divides (one rounding, a division a coordinate); many columns multiply
    // by D_k's inverse (a division a row instead of one an entry).
    for k in 0..n {
        let d = l[k * n + k];
        let row = &mut b[k * ncols..(k + 1) * ncols];
        if ncols == 1 {
            row[0] /= d;
        } else {
            let inverse = 1.0 / d;
            for x in row {
                *x *= inverse;
            }
        }
    }
    // L X = Y, from the roots to the leaves: row k takes its ancestors' solutions.
    for k in 0..n {
        for &i in paths[k] {
            eliminate(b, ncols, k, l[k * n + i], i);
        }
    }
}

/// Row `into` of the `ncols`-wide `b` minus `l` times row `from` (another row).
fn eliminate(b: &mut [f64], ncols: usize, into: usize, l: f64, from: usize) {
    for c in 0..ncols {
        b[into * ncols + c] -= l * b[from * ncols + c];
    }
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::*;
    use nalgebra::DMatrix;
    use std::{vec, vec::Vec};

    /// Each coordinate's path, root first, from its parent.
    fn paths(parents: &[Option<usize>]) -> Vec<Vec<usize>> {
        (0..parents.len())
            .map(|k| {
                let mut path = Vec::new();
                let mut i = parents[k];
                while let Some(p) = i {
                    path.insert(0, p);
                    i = parents[p];
                }
                path
            })
            .collect()
    }

    /// A symmetric positive definite matrix with the tree's sparsity: the joint-space inertia
    /// of a tree of random bodies, sum over bodies of J^T J with J nonzero on the body's path.
    fn tree_matrix(paths: &[Vec<usize>]) -> DMatrix<f64> {
        let n = paths.len();
        let mut m = DMatrix::zeros(n, n);
        for (body, path) in paths.iter().enumerate() {
            let jacobian = DMatrix::from_fn(3, n, |r, c| {
                if c == body || path.contains(&c) {
                    ((7 * body + 3 * r + 11 * c) as f64 * 0.41).sin() + 0.3
                } else {
                    0.0
                }
            });
            m += jacobian.transpose() * &jacobian;
        }
        m + DMatrix::identity(n, n) * 0.1
    }

    fn row_major(m: &DMatrix<f64>) -> Vec<f64> {
        m.transpose().as_slice().to_vec()
    }

    /// A single coordinate, a chain (dense), an occupant's shape (a pelvis chain, a spine
    /// with a head and an arm, a leg, a belt spool) and a forest, each factored and solved
    /// against nalgebra's Cholesky, with M's entries off the paths poisoned: they are not read.
    #[test]
    fn factor_and_solve_match_nalgebra() {
        let trees: [&[Option<usize>]; 4] = [
            &[None],
            &[None, Some(0), Some(1), Some(2), Some(3)],
            &[
                None,
                Some(0),
                Some(1),
                Some(2),
                Some(3),
                Some(3),
                Some(1),
                Some(6),
                None,
            ],
            &[None, None, Some(0), Some(1), Some(2), Some(2), Some(5)],
        ];
        for parents in trees {
            let owned = paths(parents);
            let paths: Vec<&[usize]> = owned.iter().map(Vec::as_slice).collect();
            let n = parents.len();
            let m = tree_matrix(&owned);
            let mut l = row_major(&m);
            for k in 0..n {
                for i in 0..k {
                    let on_path = paths[k].contains(&i);
                    assert_eq!(m[(k, i)] != 0.0, on_path, "{parents:?}");
                    if !on_path {
                        l[k * n + i] = f64::NAN;
                        l[i * n + k] = f64::NAN;
                    }
                }
            }
            let rhs = DMatrix::from_fn(n, 3, |i, j| (i as f64 - 2.0 * j as f64).cos());
            let expected = m.clone().cholesky().unwrap().solve(&rhs);
            factor(&mut l, n, &paths).unwrap();
            let mut x = row_major(&rhs);
            solve(&l, n, &paths, &mut x, 3);
            let error = (DMatrix::from_row_slice(n, 3, &x) - &expected).amax();
            assert!(error <= 1e-12 * expected.amax(), "{parents:?}: {error}");
            let mut x: Vec<f64> = rhs.column(1).iter().copied().collect();
            solve(&l, n, &paths, &mut x, 1);
            let column = expected.column(1);
            assert!((DMatrix::from_row_slice(n, 1, &x) - column).amax() <= 1e-12 * column.amax());
        }
    }

    /// L^T D L, read from the factor, rebuilds M.
    #[test]
    fn factor_rebuilds_the_matrix() {
        let owned = paths(&[None, Some(0), Some(1), Some(1), Some(0), Some(4)]);
        let paths: Vec<&[usize]> = owned.iter().map(Vec::as_slice).collect();
        let n = paths.len();
        let m = tree_matrix(&owned);
        let mut a = row_major(&m);
        factor(&mut a, n, &paths).unwrap();
        let mut l = DMatrix::identity(n, n);
        let mut d = DMatrix::zeros(n, n);
        for k in 0..n {
            for &i in paths[k] {
                l[(k, i)] = a[k * n + i];
            }
            d[(k, k)] = a[k * n + k];
        }
        let rebuilt = l.transpose() * d * l;
        assert!((rebuilt - &m).amax() <= 1e-13 * m.amax());
    }

    #[test]
    fn factor_names_the_failing_pivot() {
        // The last pivot is first: 1, then 1 - 1 * 1 / 1 = 0, left on the diagonal.
        let mut a = vec![1.0, 1.0, 1.0, 1.0];
        assert_eq!(factor(&mut a, 2, &[&[], &[0]]), Err(0));
        assert_eq!(a[0], 0.0);
        let mut a = vec![4.0, 0.0, 0.0, -1.0];
        assert_eq!(factor(&mut a, 2, &[&[], &[]]), Err(1));
        assert_eq!(a[3], -1.0);
        let mut a = vec![f64::NAN];
        assert_eq!(factor(&mut a, 1, &[&[]]), Err(0));
    }
}
