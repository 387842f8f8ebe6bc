//! The tree along which M(q) factors without fill-in, from M's symbolic sparsity: the
//! elimination tree of its pattern, eliminated from the last coordinate to the first (the
//! order of the runtime's L^T D L factorization). On a kinematic tree listed parents first it is
//! the tree of the coordinates: the occupant's arms, legs and head are branches off the spine.

use std::collections::BTreeSet;

/// For each coordinate k of the symmetric n x n pattern `nonzero`, its path to the root of the
/// elimination tree, root first and k excluded: every coordinate below k that row k couples to,
/// with the fill-in of the factorization, lies on it.
pub fn paths(nonzero: &[Vec<bool>]) -> Vec<Vec<usize>> {
    let parents = elimination_tree(nonzero);
    (0..parents.len())
        .map(|k| {
            let mut path = Vec::new();
            let mut i = parents[k];
            while let Some(p) = i {
                path.push(p);
                i = parents[p];
            }
            path.reverse();
            path
        })
        .collect()
}

/// For each coordinate k of the symmetric n x n pattern `nonzero`, its parent: the highest
/// coordinate below k that row k couples to once the rows after it are eliminated (with the
/// fill-in they leave), or `None` for a root.
fn elimination_tree(nonzero: &[Vec<bool>]) -> Vec<Option<usize>> {
    let n = nonzero.len();
    let mut below: Vec<BTreeSet<usize>> = (0..n)
        .map(|k| (0..k).filter(|&i| nonzero[k][i] || nonzero[i][k]).collect())
        .collect();
    let mut parents = vec![None; n];
    for k in (0..n).rev() {
        let row = std::mem::take(&mut below[k]);
        if let Some(&parent) = row.last() {
            parents[k] = Some(parent);
            // Eliminating k couples all of its row; the parent's row carries that on.
            below[parent].extend(row.range(..parent));
        }
    }
    parents
}

#[cfg(test)]
mod tests {
    use super::{elimination_tree, paths};

    fn pattern(n: usize, pairs: &[(usize, usize)]) -> Vec<Vec<bool>> {
        let mut p: Vec<Vec<bool>> = (0..n).map(|i| (0..n).map(|j| i == j).collect()).collect();
        for &(i, j) in pairs {
            p[i][j] = true;
            p[j][i] = true;
        }
        p
    }

    #[test]
    fn a_kinematic_tree_is_its_own_elimination_tree() {
        // 0 - 1 - 2 (a head on 1) and 1 - 3 (an arm), with 3 coupled to 0 and 1, its ancestors;
        // 4 on its own (a belt spool).
        let p = pattern(5, &[(0, 1), (0, 2), (1, 2), (0, 3), (1, 3)]);
        assert_eq!(
            elimination_tree(&p),
            vec![None, Some(0), Some(1), Some(1), None]
        );
        let expected: [&[usize]; 5] = [&[], &[0], &[0, 1], &[0, 1], &[]];
        assert_eq!(paths(&p), expected);
    }

    #[test]
    fn a_dense_matrix_is_a_chain() {
        let p = vec![vec![true; 4]; 4];
        assert_eq!(elimination_tree(&p), vec![None, Some(0), Some(1), Some(2)]);
    }

    #[test]
    fn fill_in_joins_a_child_listed_before_its_parent() {
        // 2 couples to 0 and 1, which do not couple to each other: eliminating 2 couples them,
        // so 1's parent is 0 and 0, 1, 2 form one path.
        let p = pattern(3, &[(0, 2), (1, 2)]);
        assert_eq!(elimination_tree(&p), vec![None, Some(0), Some(1)]);
        // Without 2, nothing joins them.
        let p = pattern(3, &[(1, 2)]);
        assert_eq!(elimination_tree(&p), vec![None, None, Some(1)]);
    }
}
