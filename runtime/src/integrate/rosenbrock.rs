//! Adaptive linearly implicit Rosenbrock-W integration (ROS34PW2, [`super::w_tableau`]) for
//! stiff systems, with the system's Jacobian (or forward differences) kept over several steps,
//! and cubic Hermite dense output: steps do not land on the output times but are interpolated
//! there, and land only on the last one. The system's [`Structure`] shapes the work: the linear
//! solves eliminate the positions of a second-order system ([`IterationMatrix`]), and
//! quadratures are not integrated through the stages but by Simpson's rule on each accepted
//! step, from their rates at both ends (the ends' full evaluations of F) and at the dense
//! output's midpoint: order 4, above the method's 3, for one evaluation of the rates alone per
//! step instead of four with every stage. They do not enter the error control.

use super::adaptive::{check_budget, StepControl, StepSize, Tolerance};
use super::iteration_matrix::IterationMatrix;
use super::w_tableau::{Transformed, ROS34PW2, STAGES};
use super::{
    evaluate, evaluate_quadratures, evaluate_without_quadratures, jacobian, Advance, Stats,
};
use crate::error::{Error, Result};
use crate::ode::{OdeSystem, Structure};

/// Settings of the adaptive Rosenbrock-W method ROS34PW2.
#[derive(Debug, Clone, PartialEq)]
pub struct Rosenbrock {
    /// Tolerances and step limits. The error estimate is of order 2 (local error O(h^3)), so
    /// dividing both tolerances by 8 about halves the steps.
    pub control: StepControl,
    /// The most steps one Jacobian serves (>= 1; 1 evaluates it at every step). A rejected
    /// step with an older Jacobian evaluates a fresh one. The method's order does not depend
    /// on it; stability on the stiff components does, when they change quickly.
    pub jacobian_reuse: usize,
}

impl Default for Rosenbrock {
    /// [`StepControl::default`] (rtol 1e-6, atol 1e-9, safety 0.9, steps from 1e-12 s, at
    /// most 100 000 steps), a fresh Jacobian at every step (`jacobian_reuse` 1).
    fn default() -> Self {
        Self {
            control: StepControl::default(),
            jacobian_reuse: 1,
        }
    }
}

/// The last accepted step, for the dense output: x and F at both ends.
struct LastStep {
    t0: f64,
    h: f64,
    x0: Vec<f64>,
    f0: Vec<f64>,
}

pub(super) struct Stepper {
    tolerance: Tolerance,
    step: StepSize,
    method: Transformed,
    jacobian_reuse: usize,
    /// The time the steps end on (s): the last output time.
    t_final: f64,
    /// The current time (s), state and F there.
    t: f64,
    x: Vec<f64>,
    f: Vec<f64>,
    last: LastStep,
    /// W (row-major), the steps it has served, and `None` until it is first evaluated.
    jacobian: Vec<f64>,
    jacobian_age: Option<usize>,
    /// The factors of I / (h γ) - W and the h they were made for (NaN when stale).
    lu: IterationMatrix,
    lu_step: f64,
    /// Stage increments u_i, a stage state and its F, the new state (all of length n; the
    /// stages use the first `lu.len()` components, the others are quadratures).
    u: [Vec<f64>; STAGES],
    stage_x: Vec<f64>,
    stage_f: Vec<f64>,
    x_new: Vec<f64>,
    /// The quadratures' rates at the midpoint of the step.
    midpoint_rates: Vec<f64>,
}

impl Stepper {
    /// Evaluates F at the initial state and picks the first step; steps end at `t_final`.
    pub fn start<S: OdeSystem + ?Sized>(
        settings: &Rosenbrock,
        ode: &mut S,
        t0: f64,
        t_final: f64,
        x0: &[f64],
        stats: &mut Stats,
    ) -> Result<Self> {
        let n = x0.len();
        let tolerance = settings.control.validate(n)?;
        if settings.jacobian_reuse == 0 {
            return Err(Error::InvalidSetting {
                name: "jacobian_reuse".to_owned(),
                value: 0.0,
                requirement: "must be at least 1",
            });
        }
        let structure = ode.structure();
        if 2 * structure.second_order + structure.quadratures > n {
            return Err(Error::InvalidSetting {
                name: "structure (2 second_order + quadratures)".to_owned(),
                value: (2 * structure.second_order + structure.quadratures) as f64,
                requirement: "must not exceed the system's dimension",
            });
        }
        let Structure { quadratures, .. } = structure;
        let method = ROS34PW2.transformed();
        let mut f = vec![0.0; n];
        evaluate(ode, t0, x0, &mut f, stats)?;
        let (mut stage_x, mut stage_f) = (vec![0.0; n], vec![0.0; n]);
        // Hairer's rule for a method with local error O(h^4).
        let h = tolerance.first_step(ode, t0, x0, &f, (&mut stage_x, &mut stage_f), 0.25, stats)?;
        Ok(Self {
            tolerance,
            step: StepSize::new(h),
            method,
            jacobian_reuse: settings.jacobian_reuse,
            t_final,
            t: t0,
            x: x0.to_vec(),
            last: LastStep {
                t0,
                h: 0.0,
                x0: x0.to_vec(),
                f0: f.clone(),
            },
            f,
            jacobian: vec![0.0; n * n],
            jacobian_age: None,
            lu: IterationMatrix::new(n, structure),
            lu_step: f64::NAN,
            u: std::array::from_fn(|_| vec![0.0; n]),
            stage_x,
            stage_f,
            x_new: vec![0.0; n],
            midpoint_rates: vec![0.0; quadratures],
        })
    }

    /// Tries one step of size `h` (s) from the current state into `x_new`; returns the scaled
    /// error estimate, NaN when I / (h γ) - W is singular.
    fn try_step<S: OdeSystem + ?Sized>(
        &mut self,
        ode: &mut S,
        h: f64,
        stats: &mut Stats,
    ) -> Result<f64> {
        if self
            .jacobian_age
            .is_none_or(|age| age >= self.jacobian_reuse)
        {
            jacobian::approximate(
                ode,
                self.t,
                &self.x,
                &self.f,
                &mut self.jacobian,
                (&mut self.stage_x, &mut self.stage_f),
                stats,
            )?;
            self.jacobian_age = Some(0);
            self.lu_step = f64::NAN;
        }
        let m = &self.method;
        if self.lu_step != h {
            stats.factorizations += 1;
            if !self.lu.factor(1.0 / (h * m.gamma), &self.jacobian) {
                self.lu_step = f64::NAN;
                return Ok(f64::NAN);
            }
            self.lu_step = h;
        }
        // The stages on the components before the quadratures; the quadratures keep their
        // values in the stage states and in x_new (their rates do not depend on them).
        let len = self.lu.len();
        for i in 0..STAGES {
            let (done, rest) = self.u.split_at_mut(i);
            let u_i = &mut rest[0];
            if i == 0 {
                u_i.copy_from_slice(&self.f);
            } else {
                self.stage_x.copy_from_slice(&self.x);
                for (a, u_j) in m.a[i].iter().zip(done.iter()) {
                    if *a != 0.0 {
                        for (s, d) in self.stage_x[..len].iter_mut().zip(u_j) {
                            *s += a * d;
                        }
                    }
                }
                let t = self.t + m.nodes[i] * h;
                evaluate_without_quadratures(ode, t, &self.stage_x, u_i, len, stats)?;
            }
            for (c, u_j) in m.c[i].iter().zip(done.iter()) {
                let c = c / h;
                if c != 0.0 {
                    for (r, d) in u_i[..len].iter_mut().zip(u_j) {
                        *r += c * d;
                    }
                }
            }
            self.lu.solve(u_i);
        }
        self.x_new.copy_from_slice(&self.x);
        for (mi, u_i) in m.m.iter().zip(&self.u) {
            for (x, d) in self.x_new[..len].iter_mut().zip(u_i) {
                *x += mi * d;
            }
        }
        // The error estimate, filtered by (I - h γ W)^-1 = (I / (h γ) - W)^-1 / (h γ): the
        // embedded solution is not L-stable (|R̂(-∞)| = 0.48), so its difference to the
        // L-stable solution is large on damped stiff components whose error is not; the
        // filter leaves the smooth components and suppresses the stiff ones (Hairer & Wanner,
        // Solving ODEs II, IV.8, as in RADAU5).
        let error = &mut self.stage_x;
        error.fill(0.0);
        for (e, u_i) in m.e.iter().zip(&self.u) {
            for (r, d) in error[..len].iter_mut().zip(u_i) {
                *r += e * d;
            }
        }
        self.lu.solve(error);
        let scale = 1.0 / (h * m.gamma);
        let error = &self.stage_x;
        Ok(self
            .tolerance
            .error_norm(&self.x[..len], &self.x_new[..len], |k| scale * error[k]))
    }

    /// Simpson's rule for the quadratures over the accepted step from the current state to
    /// `x_new` at `t_new` (s), with F at both ends in `f` and `stage_f` and the rates at the
    /// midpoint of the cubic Hermite interpolant; writes them into `x_new`.
    fn integrate_quadratures<S: OdeSystem + ?Sized>(
        &mut self,
        ode: &mut S,
        t_new: f64,
        stats: &mut Stats,
    ) -> Result<()> {
        let len = self.lu.len();
        if len == self.x.len() {
            return Ok(());
        }
        let h = t_new - self.t;
        let (x0, f0, x1, f1) = (&self.x, &self.f, &self.x_new, &self.stage_f);
        // The Hermite interpolant at θ = 1/2; the quadratures' entries do not matter.
        let midpoint = &mut self.stage_x;
        midpoint.copy_from_slice(x0);
        for (i, m) in midpoint[..len].iter_mut().enumerate() {
            *m = 0.5 * (x0[i] + x1[i]) + 0.125 * h * (f0[i] - f1[i]);
        }
        let t_mid = self.t + 0.5 * h;
        evaluate_quadratures(ode, t_mid, midpoint, &mut self.midpoint_rates, stats)?;
        for (k, &mid) in self.midpoint_rates.iter().enumerate() {
            let i = len + k;
            self.x_new[i] = x0[i] + h / 6.0 * (f0[i] + 4.0 * mid + f1[i]);
        }
        Ok(())
    }

    /// Steps until the current time reaches `t_end` (<= `t_final`).
    fn step_to<S: OdeSystem + ?Sized>(
        &mut self,
        ode: &mut S,
        t_end: f64,
        stats: &mut Stats,
    ) -> Result<()> {
        while self.t < t_end {
            let settings = &self.tolerance.settings;
            check_budget(settings, stats, ode, self.t, &self.x)?;
            let lands = self.step.h >= self.t_final - self.t;
            let h = if lands {
                self.t_final - self.t
            } else {
                self.step.h
            };
            let err = self.try_step(ode, h, stats)?;
            let exponent = self.method.exponent;
            if err <= 1.0 {
                let t_new = if lands { self.t_final } else { self.t + h };
                // F at the new state: the dense output's and the next step's first stage.
                evaluate(ode, t_new, &self.x_new, &mut self.stage_f, stats)?;
                self.integrate_quadratures(ode, t_new, stats)?;
                self.last.t0 = self.t;
                self.last.h = t_new - self.t;
                std::mem::swap(&mut self.last.x0, &mut self.x);
                std::mem::swap(&mut self.last.f0, &mut self.f);
                std::mem::swap(&mut self.x, &mut self.x_new);
                std::mem::swap(&mut self.f, &mut self.stage_f);
                self.t = t_new;
                self.jacobian_age = self.jacobian_age.map(|age| age + 1);
                stats.accepted_steps += 1;
                let settings = &self.tolerance.settings;
                self.step.accept(settings, h, err, exponent, lands);
            } else {
                stats.rejected_steps += 1;
                if self.jacobian_age.is_some_and(|age| age > 0) {
                    // A stale W may be what failed: the next try gets a fresh one.
                    self.jacobian_age = None;
                }
                let settings = &self.tolerance.settings;
                self.step
                    .reject(settings, (h, err, exponent), ode, self.t, &self.x)?;
            }
        }
        Ok(())
    }

    /// The cubic Hermite interpolant of the last step at `t` (s) into `out`.
    fn interpolate(&self, t: f64, out: &mut [f64]) {
        let LastStep { t0, h, x0, f0 } = &self.last;
        let theta = (t - t0) / h;
        let (x1, f1) = (&self.x, &self.f);
        for (i, o) in out.iter_mut().enumerate() {
            let dx = x1[i] - x0[i];
            *o = (1.0 - theta) * x0[i]
                + theta * x1[i]
                + theta
                    * (theta - 1.0)
                    * ((1.0 - 2.0 * theta) * dx + (theta - 1.0) * h * f0[i] + theta * h * f1[i]);
        }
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
        self.step_to(ode, t_end, stats)?;
        if self.t == t_end {
            x.copy_from_slice(&self.x);
        } else {
            self.interpolate(t_end, x);
        }
        *t = t_end;
        Ok(())
    }
}
