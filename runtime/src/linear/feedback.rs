//! The paper's loop on the LTI model (Fig. 8): the integral controller C(s) = gain / s acting on
//! the tracking error r + z of a demanded value r of -z (z = C1 Δx + D12 u, the first
//! performance output), u = C(s) (r + z). With negative feedback, the loop gain is
//! L(s) = -C(s) G12(s).

use std::f64::consts::TAU;

use nalgebra::{Complex, DMatrix};

use super::error::LinearResult;
use super::frequency::frequency_response;
use super::model::LinearModel;

/// L(j 2 pi f) = -(gain / (j 2 pi f)) G12(j 2 pi f) at `f` Hz, for the first z and first u.
pub fn integral_loop_gain(model: &LinearModel, gain: f64, f: f64) -> LinearResult<Complex<f64>> {
    let g12 = frequency_response(&model.a, &model.b2, &model.c1, &model.d12, &[f])?.at(0)[(0, 0)];
    Ok(integral_loop(g12, gain, f))
}

/// L = -(gain / (j 2 pi f)) G12 from G12 at `f` Hz, e.g. a channel of a computed response.
pub fn integral_loop(g12: Complex<f64>, gain: f64, f: f64) -> Complex<f64> {
    -g12 * gain / Complex::new(0.0, TAU * f)
}

/// The closed loop's state matrix for [Δx; xi] (xi the controller's integral, u = gain xi):
/// [[A, B2 gain], [C1, D12 gain]], first z and first u.
pub fn integral_closed_loop(model: &LinearModel, gain: f64) -> DMatrix<f64> {
    let n = model.nx();
    let mut m = DMatrix::zeros(n + 1, n + 1);
    m.view_mut((0, 0), (n, n)).copy_from(&model.a);
    m.view_mut((0, n), (n, 1))
        .copy_from(&(model.b2.column(0) * gain));
    m.view_mut((n, 0), (1, n)).copy_from(&model.c1.row(0));
    m[(n, n)] = model.d12[(0, 0)] * gain;
    m
}
