//! M's factorization M = L^T D L along the coordinates' tree, and the solve with it, emitted as
//! straight-line code for the model's own sparsity (`Equations::mass_paths`): Featherstone's
//! LTDL ("Efficient factorization of the joint-space inertia matrix for branched kinematic
//! trees", IJRR 24(6), 2005) unrolled, so that each call does the multiplications the tree needs
//! and nothing else: no walk over the paths, no index arithmetic, no fill-in. Numbers only:
//! M is factored at run time, never solved symbolically.
//!
//! The factor is kept in M's own array: L_ki (i an ancestor of k) in row k, column i, D_k on the
//! diagonal. Eliminating from the last coordinate to the first, each k's nearest ancestor
//! first, updates row i of each ancestor i over i's own ancestors (a prefix of k's path) and
//! its diagonal, while row k's farther entries are still M's.

use proc_macro2::TokenStream;
use quote::quote;

/// `factor_mass` and `solve_mass` (one right-hand side) for the tree of `paths` (each
/// coordinate's ancestors, root first), with `row(k)` the named index of coordinate k and
/// `entry(k, i)` the index of M's row k, column i in the row-major array.
pub fn functions(
    paths: &[Vec<usize>],
    row: &dyn Fn(usize) -> TokenStream,
    entry: &dyn Fn(usize, usize) -> TokenStream,
) -> TokenStream {
    let n = paths.len();
    let eliminations = (0..n).rev().map(|k| {
        let (kk, coordinate) = (entry(k, k), row(k));
        let steps = paths[k].iter().enumerate().rev().map(|(m, &i)| {
            let (ki, ii) = (entry(k, i), entry(i, i));
            let farther = paths[k][..m].iter().map(|&j| {
                let (ij, kj) = (entry(i, j), entry(k, j));
                quote!(m[#ij] -= l * m[#kj];)
            });
            quote! {
                let l = m[#ki] * inverse;
                m[#ii] -= l * m[#ki];
                #(#farther)*
                m[#ki] = l;
            }
        });
        // A root has no ancestor to scale for.
        let inverse = (!paths[k].is_empty()).then(|| quote!(let inverse = 1.0 / d;));
        quote! {
            {
                let d = m[#kk];
                if !(d > 0.0 && d.is_finite()) {
                    return Err(#coordinate);
                }
                #inverse
                #(#steps)*
            }
        }
    });
    // L^T z = b from the leaves to the roots, z / D (divided, as `tree_ldl::solve` divides one
    // vector), then L x = z from the roots to the leaves.
    let up = (0..n)
        .rev()
        .flat_map(|k| paths[k].iter().map(move |&i| (k, i)))
        .map(|(k, i)| {
            let (ki, rk, ri) = (entry(k, i), row(k), row(i));
            quote!(b[#ri] -= l[#ki] * b[#rk];)
        });
    let scale = (0..n).map(|k| {
        let (kk, rk) = (entry(k, k), row(k));
        quote!(b[#rk] /= l[#kk];)
    });
    let down = (0..n)
        .flat_map(|k| paths[k].iter().map(move |&i| (k, i)))
        .map(|(k, i)| {
            let (ki, rk, ri) = (entry(k, i), row(k), row(i));
            quote!(b[#rk] -= l[#ki] * b[#ri];)
        });
    quote! {
        /// Factors M = L^T D L in place along M's tree (`INFO.mass_paths`): L_ki in row k,
        /// column i for each ancestor i of k, D_k on the diagonal; M's other entries (zero off
        /// the tree) are neither read nor changed. `Err(k)` names the first pivot, from the last
        /// coordinate, that is not positive and finite (its value is left on the diagonal).
        pub fn factor_mass(m: &mut [f64; NQ * NQ]) -> Result<(), usize> {
            #(#eliminations)*
            Ok(())
        }

        /// Solves M x = b in place with the factor from [`factor_mass`]: x = L^-1 D^-1 L^-T b.
        pub fn solve_mass(l: &[f64; NQ * NQ], b: &mut [f64; NQ]) {
            #(#up)*
            #(#scale)*
            #(#down)*
        }
    }
}
