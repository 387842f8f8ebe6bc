//! First-order systems x' = F(t, x), the interface the integrators work on.

use crate::error::{Error, Result};

/// The shape of F that the linearly implicit integrators exploit; the explicit ones ignore it.
/// With p = `second_order` and k = `quadratures`, x = [positions (p); the rest; quadratures
/// (k)], 2 p + k <= n. The default, p = k = 0, claims no structure: every integrator treats F
/// as a general first-order system.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Structure {
    /// p: x_i' = x_{p+i} exactly for i < p (positions followed by their velocities), so the
    /// Jacobian's first p rows are [0 I 0]. The linear solves eliminate the positions: an
    /// (n - k - p)-square factorization instead of an (n - k)-square one.
    pub second_order: usize,
    /// k: the last k components are quadratures, x_e' = g_e(t, x) with no component's rate
    /// depending on any x_e (energy accounts, running costs). Their rates come from
    /// [`OdeSystem::quadrature_rates`]; the linearly implicit integrators integrate them by
    /// Simpson's rule on each accepted step instead of through the stages, and leave them out
    /// of the error control.
    pub quadratures: usize,
}

/// A first-order system x' = F(t, x) of fixed dimension.
pub trait OdeSystem {
    /// Number of state components.
    fn dimension(&self) -> usize;

    /// Writes F(t, x) into `dxdt`; both slices have [`dimension`](Self::dimension) components,
    /// `t` is in s.
    fn rhs(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<()>;

    /// Writes the Jacobian dF/dx at (`t`, `x`) into `jacobian`, row-major (`jacobian[i * n +
    /// j]` = dF_i/dx_j, n = [`dimension`](Self::dimension)), and returns true; returns false
    /// (the default) when the system has none, and the linearly implicit integrators then use
    /// finite differences. Their W-method tolerates an approximation (e.g. one that leaves out
    /// weak couplings), at the price of stability only where it misses stiff terms. With a
    /// [`Structure`], the position rows and the quadratures' rows and columns are not read.
    fn jacobian(&mut self, _t: f64, _x: &[f64], _jacobian: &mut [f64]) -> Result<bool> {
        Ok(false)
    }

    /// The structure of F; none (the default) unless the system declares it.
    fn structure(&self) -> Structure {
        Structure::default()
    }

    /// F(t, x) without the quadratures: like [`rhs`](Self::rhs) on the first n - k components
    /// of `dxdt` (k = [`Structure::quadratures`]), leaving the last k unspecified. The default
    /// is [`rhs`](Self::rhs); a system with quadratures saves their cost here.
    fn rhs_without_quadratures(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<()> {
        self.rhs(t, x, dxdt)
    }

    /// The rates of the k quadratures at (`t`, `x`) into `rates` (length k): the last k
    /// components of F. Required when [`Structure::quadratures`] is not zero; the default
    /// fails.
    fn quadrature_rates(&mut self, _t: f64, _x: &[f64], rates: &mut [f64]) -> Result<()> {
        Err(Error::InvalidSetting {
            name: "quadratures".to_owned(),
            value: rates.len() as f64,
            requirement: "a system with quadratures must provide their rates",
        })
    }

    /// The name of component `i` in error messages; `x{i}` unless overridden.
    fn component_name(&self, i: usize) -> String {
        format!("x{i}")
    }
}
