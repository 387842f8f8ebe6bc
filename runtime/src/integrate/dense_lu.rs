//! The integrators' owner of one small dense LU factorization ([`occupant_realtime::lu`]):
//! the matrix and its pivots, allocated once.

use occupant_realtime::lu;

/// The factors L U = P A of an n x n matrix A, row-major (see [`lu::factor`]).
pub(super) struct DenseLu {
    n: usize,
    lu: Vec<f64>,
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

    /// The matrix A to fill (row-major n x n) before [`factor`](Self::factor).
    pub fn matrix_mut(&mut self) -> &mut [f64] {
        &mut self.lu
    }

    /// Factors the matrix filled in through [`matrix_mut`](Self::matrix_mut) in place. Returns
    /// false when a pivot is zero or not finite: A is singular to working precision (the
    /// factors are then unusable).
    pub fn factor(&mut self) -> bool {
        lu::factor(&mut self.lu, self.n, &mut self.pivots).is_ok()
    }

    /// Solves A y = b in place of `b` (length n) with the factors of the last successful
    /// [`factor`](Self::factor).
    pub fn solve(&self, b: &mut [f64]) {
        lu::solve(&self.lu, self.n, &self.pivots, b, 1);
    }
}
