//! Exact zero-order-hold discretization of x' = A x + B v: the sampled-data form that the linear
//! simulations and the real-time estimator step use.

use nalgebra::DMatrix;

use super::error::{ensure_finite, ensure_shape, LinearError, LinearResult};

/// x_{k+1} = phi x_k + gamma v_k: x' = A x + B v with v held constant over each step (s).
#[derive(Debug, Clone, PartialEq)]
pub struct Discretized {
    /// e^(A h), n x n.
    pub phi: DMatrix<f64>,
    /// (∫_0^h e^(A s) ds) B, n x m.
    pub gamma: DMatrix<f64>,
    /// The step h (s).
    pub step: f64,
}

/// Van Loan's block exponential: exp([[A, B], [0, 0]] h) = [[phi, gamma], [0, I]].
pub fn zero_order_hold(a: &DMatrix<f64>, b: &DMatrix<f64>, step: f64) -> LinearResult<Discretized> {
    let n = a.nrows();
    ensure_shape("A", a, n, n)?;
    ensure_shape("B", b, n, b.ncols())?;
    ensure_finite("A", a)?;
    ensure_finite("B", b)?;
    if !(step > 0.0 && step.is_finite()) {
        return Err(LinearError::Unsolvable {
            what: "zero-order-hold discretization",
            reason: format!("the step must be positive and finite, is {step} s"),
        });
    }
    let m = b.ncols();
    let mut block = DMatrix::zeros(n + m, n + m);
    block.view_mut((0, 0), (n, n)).copy_from(&(a * step));
    block.view_mut((0, n), (n, m)).copy_from(&(b * step));
    let e = block.exp();
    ensure_finite("exp([[A, B], [0, 0]] h)", &e)?;
    Ok(Discretized {
        phi: e.view((0, 0), (n, n)).into_owned(),
        gamma: e.view((0, n), (n, m)).into_owned(),
        step,
    })
}
