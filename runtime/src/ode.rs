//! First-order systems x' = F(t, x), the interface the integrators work on.

use crate::error::Result;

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
    /// weak couplings), at the price of stability only where it misses stiff terms.
    fn jacobian(&mut self, _t: f64, _x: &[f64], _jacobian: &mut [f64]) -> Result<bool> {
        Ok(false)
    }

    /// The name of component `i` in error messages; `x{i}` unless overridden.
    fn component_name(&self, i: usize) -> String {
        format!("x{i}")
    }
}
