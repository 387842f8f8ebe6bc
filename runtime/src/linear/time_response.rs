//! Time responses of a [`LinearModel`] to sampled inputs, with the inputs held between samples
//! (exact zero-order-hold discretization).

use nalgebra::{DMatrix, DVector};

use super::discretize::zero_order_hold;
use super::error::{ensure_len, ensure_shape, LinearResult};
use super::model::{concat_columns, LinearModel};

/// Whether a linear simulation keeps the drift f(x*, w*, u*) that the paper's (3) drops.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Drift {
    /// The paper's form: Δx' = A Δx + B1 Δw + B2 Δu.
    Dropped,
    /// The full first-order expansion: + f(x*, w*, u*).
    Kept,
}

/// Simulates `model` from the absolute state `x0` at the first sample, with inputs `inputs`
/// (one row per sample, columns [w; u] as deviations from the point) spaced `step` s apart.
/// Returns the absolute outputs [z; y] (z* + C1 Δx + ..., one row per sample).
pub fn simulate_linear(
    model: &LinearModel,
    drift: Drift,
    x0: &DVector<f64>,
    inputs: &DMatrix<f64>,
    step: f64,
) -> LinearResult<DMatrix<f64>> {
    let nx = model.nx();
    let b = model.b();
    ensure_shape(
        "inputs [w; u] per sample",
        inputs,
        inputs.nrows(),
        b.ncols(),
    )?;
    ensure_len("x0", x0, nx)?;
    let drift_column = match drift {
        Drift::Dropped => DVector::zeros(nx),
        Drift::Kept => model.drift.clone(),
    };
    // The drift as a constant extra input, discretized with the rest.
    let b_aug = concat_columns(
        &b,
        &DMatrix::from_column_slice(nx, 1, drift_column.as_slice()),
    );
    let sampled = zero_order_hold(&model.a, &b_aug, step)?;
    let (c, d) = (model.c(), model.d());
    let offsets = model.z_star.iter().chain(model.y_star.iter()).copied();
    let offsets = DVector::from_iterator(c.nrows(), offsets);
    let mut dx = x0 - &model.x_star;
    let mut outputs = DMatrix::zeros(inputs.nrows(), c.nrows());
    let mut v = DVector::zeros(b_aug.ncols());
    v[b.ncols()] = 1.0;
    for k in 0..inputs.nrows() {
        let input = inputs.row(k).transpose();
        v.rows_mut(0, b.ncols()).copy_from(&input);
        let out = &offsets + &c * &dx + &d * &input;
        outputs.row_mut(k).copy_from(&out.transpose());
        dx = &sampled.phi * &dx + &sampled.gamma * &v;
    }
    Ok(outputs)
}
