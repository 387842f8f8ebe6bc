//! Adaptive Dormand-Prince 5(4) with local error control, first-same-as-last stages and steps
//! shortened to land exactly on each output time.

use super::adaptive::{check_budget, AbsoluteTolerance, StepControl, StepSize, Tolerance};
use super::tableau::{Stages, DORMAND_PRINCE, DORMAND_PRINCE_ERROR};
use super::{evaluate, Advance, Stats};
use crate::error::Result;
use crate::ode::OdeSystem;

/// The error of a 4th-order estimate is O(h^5): err^(-1/5) is the factor that makes it 1.
const EXPONENT: f64 = 0.2;

/// Settings of the adaptive Dormand-Prince 5(4) method (the fields of [`StepControl`]). A step
/// is accepted when the RMS over components of err_i / (atol_i + rtol max(|x_i|, |x_new_i|))
/// is at most 1.
#[derive(Debug, Clone, PartialEq)]
pub struct DormandPrince {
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

impl Default for DormandPrince {
    /// The defaults of [`StepControl`]: rtol 1e-6, atol 1e-9 (uniform, in the state's units),
    /// safety 0.9, steps from 1e-12 s up to unbounded, the first by Hairer's rule, at most
    /// 100 000 steps.
    fn default() -> Self {
        let StepControl {
            rtol,
            atol,
            safety,
            min_step,
            max_step,
            initial_step,
            max_steps,
        } = StepControl::default();
        Self {
            rtol,
            atol,
            safety,
            min_step,
            max_step,
            initial_step,
            max_steps,
        }
    }
}

impl DormandPrince {
    /// The same settings as a [`StepControl`].
    pub fn control(&self) -> StepControl {
        StepControl {
            rtol: self.rtol,
            atol: self.atol.clone(),
            safety: self.safety,
            min_step: self.min_step,
            max_step: self.max_step,
            initial_step: self.initial_step,
            max_steps: self.max_steps,
        }
    }
}

pub(super) struct Stepper {
    tolerance: Tolerance,
    step: StepSize,
    /// `k[0]` holds F at the current state.
    stages: Stages,
}

impl Stepper {
    /// Evaluates F at the initial state and picks the first step.
    pub fn start<S: OdeSystem + ?Sized>(
        settings: &DormandPrince,
        ode: &mut S,
        t0: f64,
        x0: &[f64],
        stats: &mut Stats,
    ) -> Result<Self> {
        let tolerance = settings.control().validate(x0.len())?;
        let mut stages = Stages::new(&DORMAND_PRINCE, x0.len());
        evaluate(ode, t0, x0, &mut stages.k[0], stats)?;
        let (first, rest) = stages.k.split_at_mut(1);
        let h = tolerance.first_step(
            ode,
            t0,
            x0,
            &first[0],
            (&mut stages.x, &mut rest[0]),
            EXPONENT,
            stats,
        )?;
        Ok(Self {
            tolerance,
            step: StepSize::new(h),
            stages,
        })
    }

    /// RMS of the scaled local error of the step of size `h` (s) from `x` to `self.stages.x`.
    fn error_norm(&self, x: &[f64], h: f64) -> f64 {
        let k = &self.stages.k;
        self.tolerance.error_norm(x, &self.stages.x, |i| {
            h * DORMAND_PRINCE_ERROR
                .iter()
                .zip(k)
                .map(|(e, kj)| e * kj[i])
                .sum::<f64>()
        })
    }
}

impl Advance for Stepper {
    fn advance<S: OdeSystem + ?Sized>(
        &mut self,
        ode: &mut S,
        t: &mut f64,
        x: &mut [f64],
        t_end: f64,
        stats: &mut Stats,
    ) -> Result<()> {
        let settings = &self.tolerance.settings;
        while *t < t_end {
            check_budget(settings, stats, ode, *t, x)?;
            let lands = self.step.h >= t_end - *t;
            let h = if lands { t_end - *t } else { self.step.h };
            self.stages
                .evaluate(&DORMAND_PRINCE, ode, *t, x, h, stats)?;
            let err = self.error_norm(x, h);
            if err <= 1.0 {
                *t = if lands { t_end } else { *t + h };
                x.copy_from_slice(&self.stages.x);
                self.stages.k.swap(0, DORMAND_PRINCE.c.len() - 1);
                stats.accepted_steps += 1;
                self.step.accept(settings, h, err, EXPONENT, lands);
            } else {
                stats.rejected_steps += 1;
                self.step.reject(settings, (h, err, EXPONENT), ode, *t, x)?;
            }
        }
        Ok(())
    }
}
