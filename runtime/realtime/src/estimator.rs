//! One sampling step of the LTI state estimator G_estim, Δx̂_{k+1} = Φ Δx̂_k + Γ v_k with
//! v = [Δw; Δu; y - y*; 1] held over the step: the exact sampling of the paper's continuous
//! estimator, stable for any Kalman gain (the last column carries the drift, zero in the paper's
//! form). The estimated outputs come from the nonlinear output equation at x̂ = x* + Δx̂:
//! z = g(q̂, q̂d, qdd(q̂, q̂d, u, w), u, w).

use occupant_generated::Model;

/// Why a step failed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum EstimatorError {
    /// M(q̂) at the estimate is not positive definite: pivot `index` was `value`.
    SingularMassMatrix { index: usize, value: f64 },
    /// Slice `what` has `actual` values instead of `expected`.
    Dimension {
        what: &'static str,
        expected: usize,
        actual: usize,
    },
}

impl core::fmt::Display for EstimatorError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::SingularMassMatrix { index, value } => write!(
                f,
                "M(q) at the estimate is not positive definite (pivot {index} is {value:e})"
            ),
            Self::Dimension {
                what,
                expected,
                actual,
            } => write!(f, "{what} has {actual} values, expected {expected}"),
        }
    }
}

impl core::error::Error for EstimatorError {}

/// The discrete estimator's data, borrowed so that it can live in static or stack memory.
/// Dimensions: nq coordinates, nx = 2 nq states, ni model inputs, nm measured outputs,
/// nd = nw + nu inputs of the LTI model, nv = nd + nm + 1 columns of Γ.
#[derive(Clone, Copy)]
pub struct LtiEstimator<'a> {
    /// The generated model whose output equation gives z.
    pub model: &'a dyn Model,
    /// Its parameter values.
    pub params: &'a [f64],
    /// Φ, nx x nx, column-major (so that the step runs over contiguous columns).
    pub phi: &'a [f64],
    /// Γ, nx x nv, column-major: columns for w, u (model input indices `inputs`), y, and the
    /// drift.
    pub gamma: &'a [f64],
    /// The operating point x* = [q*; qd*], nx.
    pub x_star: &'a [f64],
    /// The model inputs at the point, ni.
    pub inputs_star: &'a [f64],
    /// Model input indices of the columns w, then u, of Γ.
    pub inputs: &'a [usize],
    /// Model output indices of the measured outputs y, nm.
    pub measured: &'a [usize],
    /// The measured outputs at the point, y*, nm.
    pub y_star: &'a [f64],
}

impl LtiEstimator<'_> {
    /// Length of the scratch slice [`step`](Self::step) needs: M, f, qdd, x̂, the next Δx̂, and
    /// v = [Δw; Δu; y - y*; 1].
    pub fn scratch_len(&self) -> usize {
        let nq = self.x_star.len() / 2;
        nq * nq + 6 * nq + self.inputs.len() + self.measured.len() + 1
    }

    /// Writes into `outputs` (all model outputs) the estimate at the current `dx` = Δx̂_k for the
    /// model inputs `inputs` (belt force, pulse, in the model's order) and advances `dx` to
    /// Δx̂_{k+1} with the measurement `y` (nm), the inputs held over the step: [`estimate`]
    /// then [`advance`] with the same inputs. Does not allocate.
    ///
    /// [`estimate`]: Self::estimate
    /// [`advance`]: Self::advance
    pub fn step(
        &self,
        dx: &mut [f64],
        scratch: &mut [f64],
        inputs: &[f64],
        y: &[f64],
        outputs: &mut [f64],
    ) -> Result<(), EstimatorError> {
        self.estimate(dx, scratch, inputs, outputs)?;
        self.advance(dx, scratch, inputs, y)
    }

    /// Writes into `outputs` (all model outputs) the estimate at the current `dx` = Δx̂_k (from
    /// the measurements before this sample) under the model inputs `inputs`: the nonlinear
    /// output equation at x* + Δx̂_k. Does not allocate.
    pub fn estimate(
        &self,
        dx: &[f64],
        scratch: &mut [f64],
        inputs: &[f64],
        outputs: &mut [f64],
    ) -> Result<(), EstimatorError> {
        let nx = self.x_star.len();
        let nq = nx / 2;
        let info = self.model.info();
        self.check(dx, scratch, inputs)?;
        check_len("outputs", info.ny(), outputs.len())?;
        let (mass, rest) = scratch.split_at_mut(nq * nq);
        let (force, rest) = rest.split_at_mut(nq);
        let (qdd, rest) = rest.split_at_mut(nq);
        let x_hat = &mut rest[..nx];
        for ((x, &s), &d) in x_hat.iter_mut().zip(self.x_star).zip(dx) {
            *x = s + d;
        }
        let (q, qd) = x_hat.split_at(nq);
        self.model.dynamics(self.params, q, qd, inputs, mass, force);
        self.model
            .factor_mass(mass)
            .map_err(|index| EstimatorError::SingularMassMatrix {
                index,
                value: mass[index * nq + index],
            })?;
        qdd.copy_from_slice(force);
        self.model.solve_mass(mass, qdd);
        self.model.outputs(self.params, q, qd, qdd, inputs, outputs);
        Ok(())
    }

    /// Advances `dx` from Δx̂_k to Δx̂_{k+1} = Φ Δx̂_k + Γ v_k with the measurement `y` (nm)
    /// taken at this sample and the model inputs `inputs` held over the step. Does not
    /// allocate.
    pub fn advance(
        &self,
        dx: &mut [f64],
        scratch: &mut [f64],
        inputs: &[f64],
        y: &[f64],
    ) -> Result<(), EstimatorError> {
        let nx = self.x_star.len();
        let nq = nx / 2;
        self.check(dx, scratch, inputs)?;
        check_len("measurement y", self.measured.len(), y.len())?;
        let (next, v) = scratch[nq * nq + 2 * nq + nx..].split_at_mut(nx);
        // v = [Δw; Δu; y - y*; 1].
        let nd = self.inputs.len();
        for (vj, &i) in v.iter_mut().zip(self.inputs) {
            *vj = inputs[i] - self.inputs_star[i];
        }
        for (m, vj) in v[nd..nd + self.measured.len()].iter_mut().enumerate() {
            *vj = y[m] - self.y_star[m];
        }
        v[nd + self.measured.len()] = 1.0;
        // next = Φ Δx̂ + Γ v, column by column.
        next.fill(0.0);
        let columns = self.phi.chunks_exact(nx).zip(dx.iter());
        for (column, &x) in columns.chain(self.gamma.chunks_exact(nx).zip(v.iter())) {
            next.iter_mut().zip(column).for_each(|(n, c)| *n += c * x);
        }
        dx.copy_from_slice(next);
        Ok(())
    }

    /// Checks the lengths of the estimate, the scratch and the inputs.
    fn check(&self, dx: &[f64], scratch: &[f64], inputs: &[f64]) -> Result<(), EstimatorError> {
        check_len("estimate dx", self.x_star.len(), dx.len())?;
        check_len("scratch", self.scratch_len(), scratch.len())?;
        check_len("inputs", self.model.info().nu(), inputs.len())
    }
}

fn check_len(what: &'static str, expected: usize, actual: usize) -> Result<(), EstimatorError> {
    if expected == actual {
        Ok(())
    } else {
        Err(EstimatorError::Dimension {
            what,
            expected,
            actual,
        })
    }
}
