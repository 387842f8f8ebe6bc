//! Error control shared by the adaptive methods: the tolerances, the scaled RMS norm of a local
//! error estimate, Hairer's first step and the step-size update after each estimate.

use super::{evaluate, Stats};
use crate::error::{ensure_len, ensure_positive, Error, Result};
use crate::ode::OdeSystem;

/// The smallest factor a step may shrink by after one error estimate.
const SHRINK_LIMIT: f64 = 0.2;
/// The largest factor a step may grow by after one error estimate.
const GROWTH_LIMIT: f64 = 10.0;

/// Absolute error tolerance, in the units of the state components.
#[derive(Debug, Clone, PartialEq)]
pub enum AbsoluteTolerance {
    /// The same for every component.
    Uniform(f64),
    /// One per component.
    PerComponent(Vec<f64>),
}

/// Error control of an adaptive method. A step is accepted when the RMS over components of
/// err_i / (atol_i + rtol max(|x_i|, |x_new_i|)) is at most 1.
#[derive(Debug, Clone, PartialEq)]
pub struct StepControl {
    /// Relative tolerance (dimensionless).
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: AbsoluteTolerance,
    /// Factor (0, 1] on the step size the error estimate asks for.
    pub safety: f64,
    /// Smallest step in s; asking for a shorter one is an error.
    pub min_step: f64,
    /// Largest step in s.
    pub max_step: f64,
    /// First step in s; `None` picks one from the initial derivatives (Hairer's rule).
    pub initial_step: Option<f64>,
    /// Largest number of steps (accepted and rejected) before giving up.
    pub max_steps: usize,
}

impl Default for StepControl {
    /// rtol 1e-6, atol 1e-9 (uniform, in the state's units), safety 0.9, steps from 1e-12 s up
    /// to unbounded, the first by Hairer's rule, at most 100 000 steps.
    fn default() -> Self {
        Self {
            rtol: 1e-6,
            atol: AbsoluteTolerance::Uniform(1e-9),
            safety: 0.9,
            min_step: 1e-12,
            max_step: f64::INFINITY,
            initial_step: None,
            max_steps: 100_000,
        }
    }
}

impl StepControl {
    /// Checks every setting against its range for a system of `n` components.
    pub(super) fn validate(&self, n: usize) -> Result<Tolerance> {
        ensure_positive("rtol", self.rtol)?;
        ensure_positive("min_step", self.min_step)?;
        if !(self.safety > 0.0 && self.safety <= 1.0) {
            return Err(Error::InvalidSetting {
                name: "safety".to_owned(),
                value: self.safety,
                requirement: "must be in (0, 1]",
            });
        }
        if self.max_step.is_nan() || self.max_step < self.min_step {
            return Err(Error::InvalidSetting {
                name: "max_step".to_owned(),
                value: self.max_step,
                requirement: "must be at least min_step",
            });
        }
        if let Some(h) = self.initial_step {
            ensure_positive("initial_step", h)?;
        }
        if self.max_steps == 0 {
            return Err(Error::InvalidSetting {
                name: "max_steps".to_owned(),
                value: 0.0,
                requirement: "must be at least 1",
            });
        }
        let atol = match &self.atol {
            AbsoluteTolerance::Uniform(a) => vec![*a; n],
            AbsoluteTolerance::PerComponent(a) => {
                ensure_len("atol", n, a.len())?;
                a.clone()
            }
        };
        for (i, &a) in atol.iter().enumerate() {
            ensure_positive(&format!("atol[{i}]"), a)?;
        }
        Ok(Tolerance {
            settings: self.clone(),
            atol,
        })
    }
}

/// Validated [`StepControl`] with the absolute tolerance of each component.
pub(super) struct Tolerance {
    pub settings: StepControl,
    pub atol: Vec<f64>,
}

impl Tolerance {
    /// The scaled RMS of the local error `err(i)` of a step from `x` to `x_new`.
    pub fn error_norm(&self, x: &[f64], x_new: &[f64], err: impl Fn(usize) -> f64) -> f64 {
        let rtol = self.settings.rtol;
        scaled_rms(
            (0..x.len()).map(|i| (err(i), self.atol[i] + rtol * x[i].abs().max(x_new[i].abs()))),
        )
    }

    /// The first step (s): `initial_step` if set, else Hairer, Norsett & Wanner, Solving ODEs
    /// I, II.4: a step whose explicit-Euler error and second-derivative estimate are small on
    /// the tolerance scale, for a method whose local error is O(h^(1/exponent)). `f0` holds
    /// F(t0, x0); `x1` and `f1` are scratch. Clamped to [min_step, max_step].
    #[allow(clippy::too_many_arguments)]
    pub fn first_step<S: OdeSystem + ?Sized>(
        &self,
        ode: &mut S,
        t0: f64,
        x0: &[f64],
        f0: &[f64],
        (x1, f1): (&mut [f64], &mut [f64]),
        exponent: f64,
        stats: &mut Stats,
    ) -> Result<f64> {
        let s = &self.settings;
        let h = match s.initial_step {
            Some(h) => h,
            None => {
                let (atol, rtol) = (&self.atol, s.rtol);
                let norm = |v: &[f64]| {
                    scaled_rms(
                        v.iter()
                            .zip(atol.iter().zip(x0))
                            .map(|(&vi, (a, x))| (vi, a + rtol * x.abs())),
                    )
                };
                let d0 = norm(x0);
                let d1 = norm(f0);
                let h0 = if d0 < 1e-5 || d1 < 1e-5 {
                    1e-6
                } else {
                    0.01 * d0 / d1
                }
                .min(s.max_step);
                for ((xi, &x0i), &f0i) in x1.iter_mut().zip(x0).zip(f0) {
                    *xi = x0i + h0 * f0i;
                }
                evaluate(ode, t0 + h0, x1, f1, stats)?;
                // The difference f1 - f0 goes into x1, no longer needed.
                for ((d, a), b) in x1.iter_mut().zip(f1.iter()).zip(f0) {
                    *d = a - b;
                }
                let d2 = norm(x1) / h0;
                let h1 = if d1.max(d2) <= 1e-15 {
                    (h0 * 1e-3).max(1e-6)
                } else {
                    (0.01 / d1.max(d2)).powf(exponent)
                };
                (100.0 * h0).min(h1)
            }
        };
        Ok(h.clamp(s.min_step, s.max_step))
    }
}

/// sqrt(mean((v_i / s_i)^2)) over the pairs (v_i, s_i).
fn scaled_rms(pairs: impl Iterator<Item = (f64, f64)>) -> f64 {
    let (sum, n) = pairs.fold((0.0, 0usize), |(sum, n), (v, s)| {
        (sum + (v / s).powi(2), n + 1)
    });
    (sum / n.max(1) as f64).sqrt()
}

/// The step size between error estimates.
pub(super) struct StepSize {
    /// The next step size to try, s.
    pub h: f64,
    /// Whether the last step tried was rejected.
    rejected_last: bool,
}

impl StepSize {
    pub fn new(h: f64) -> Self {
        Self {
            h,
            rejected_last: false,
        }
    }

    /// The factor on h that the scaled error `err` asks for, with err^(-exponent) the factor
    /// that would make err = 1; an overflow (NaN) shrinks most.
    fn factor(settings: &StepControl, err: f64, exponent: f64) -> f64 {
        if err.is_nan() {
            SHRINK_LIMIT
        } else {
            (settings.safety * err.powf(-exponent)).clamp(SHRINK_LIMIT, GROWTH_LIMIT)
        }
    }

    /// After accepting a step of size `h` with scaled error `err`; `lands` when `h` was cut
    /// short to land on an output time.
    pub fn accept(&mut self, settings: &StepControl, h: f64, err: f64, exponent: f64, lands: bool) {
        let factor = Self::factor(settings, err, exponent);
        // Right after a rejection the step may not grow again.
        let next = h * if self.rejected_last {
            factor.min(1.0)
        } else {
            factor
        };
        // A step cut short to land on t_end says nothing against the longer one.
        self.h = if lands { next.max(self.h) } else { next }.min(settings.max_step);
        self.rejected_last = false;
    }

    /// After rejecting a step of size `h` (s) from `t` (s) with scaled error `err` (NaN when
    /// the step could not be computed); fails when the new step is below `min_step` or too
    /// small to advance t. `state` names the state for the error.
    pub fn reject<S: OdeSystem + ?Sized>(
        &mut self,
        settings: &StepControl,
        (h, err, exponent): (f64, f64, f64),
        ode: &S,
        t: f64,
        x: &[f64],
    ) -> Result<()> {
        self.h = h * Self::factor(settings, err, exponent).min(1.0);
        self.rejected_last = true;
        if self.h < settings.min_step || t + self.h <= t {
            return Err(Error::StepSizeUnderflow {
                t,
                step: self.h,
                min_step: settings.min_step,
                state: super::named_state(ode, x),
            });
        }
        Ok(())
    }
}

/// Fails with [`Error::TooManySteps`] once `stats` counts `max_steps` steps.
pub(super) fn check_budget<S: OdeSystem + ?Sized>(
    settings: &StepControl,
    stats: &Stats,
    ode: &S,
    t: f64,
    x: &[f64],
) -> Result<()> {
    if stats.accepted_steps + stats.rejected_steps >= settings.max_steps {
        return Err(Error::TooManySteps {
            t,
            max_steps: settings.max_steps,
            state: super::named_state(ode, x),
        });
    }
    Ok(())
}
