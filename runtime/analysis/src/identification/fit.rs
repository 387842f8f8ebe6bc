//! Identification of a design model's uncertain parameters (van der Laan et al., section III-C):
//! Levenberg-Marquardt on the weighted RMS error between the model's open-loop responses and
//! the reference's, within the parameters' bounds.
//!
//! The residuals are `sqrt(w_c) (z - z_ref) / (peak|z_ref| sqrt(N))` and likewise for the belt
//! displacement, so half their squared norm is `(w_c e_c^2 + w_b e_b^2) / 2` with e the relative
//! RMS errors of [`Comparison`]. Every evaluation settles the model first (its equilibrium on the
//! seat moves with the parameters) and replays the reference's inputs. The generated Jacobians
//! are with respect to the state, not the parameters, so the parameter sensitivities are forward
//! differences, one replay per parameter, run in parallel. The parameters are scaled by their
//! defaults, so LM sees values of order 1.

use occupant_runtime::{Method, System};

use crate::crash::CrashSettings;

use super::error::{IdentificationError, Result};
use super::experiment::{peak_abs, run, ResponsePair};
use super::levenberg_marquardt::{
    levenberg_marquardt, Bounds, Iteration, LmSettings, Residuals, Scaling, Termination,
};
use super::parallel::parallel_map;
use super::replay::{compare, compared_responses, replay_integrator, settled_replay, Comparison};
use super::responses::Responses;

/// How the fit runs.
#[derive(Debug, Clone, PartialEq)]
pub struct FitSettings {
    /// Weights of the chest deceleration's and the belt displacement's relative RMS errors.
    pub weights: [f64; 2],
    /// The optimizer; `fd_step` is the relative step of the parameter sensitivities.
    pub lm: LmSettings,
    /// The settling before every replay.
    pub crash: CrashSettings,
    /// The replays' integrator.
    pub integrator: Method,
    /// Threads for the finite differences (0: one per core).
    pub threads: usize,
}

impl Default for FitSettings {
    /// Equal weights; LM with unit scaling (the parameters are scaled by their defaults), a
    /// 1e-3 relative difference step (the replays are accurate to about 1e-6) and at most 50
    /// steps; the crash's settling; [`replay_integrator`].
    fn default() -> Self {
        Self {
            weights: [1.0, 1.0],
            lm: LmSettings {
                max_iterations: 50,
                gradient_tolerance: 1e-8,
                step_tolerance: 1e-7,
                cost_tolerance: 1e-9,
                fd_step: 1e-3,
                scaling: Scaling::Unit,
                ..LmSettings::default()
            },
            crash: CrashSettings::default(),
            integrator: replay_integrator(),
            threads: 0,
        }
    }
}

/// One fitted parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct FittedParameter {
    pub index: usize,
    pub name: &'static str,
    pub unit: &'static str,
    /// Its value before the fit (the system's).
    pub initial: f64,
    pub value: f64,
    pub min: f64,
    pub max: f64,
    /// The fit ended on a bound.
    pub at_bound: bool,
}

/// The outcome of a fit.
#[derive(Debug, Clone, PartialEq)]
pub struct Fit {
    pub parameters: Vec<FittedParameter>,
    /// Open-loop comparison before and after.
    pub before: Comparison,
    pub after: Comparison,
    /// The weighted cost `(w_c e_c^2 + w_b e_b^2) / 2` before and after.
    pub cost_before: f64,
    pub cost_after: f64,
    pub iterations: usize,
    /// Replays run (each with its settling).
    pub evaluations: usize,
    pub termination: Termination,
}

/// The indices of the parameters flagged uncertain in the spec.
pub fn uncertain_parameters(system: &System) -> Vec<usize> {
    let info = system.info();
    (0..info.np())
        .filter(|&i| info.parameters[i].uncertain)
        .collect()
}

/// Fits the parameters `parameters` (indices) of `system` to `responses`; `progress` sees every
/// accepted step. Fails on an empty or repeated choice, a start outside the bounds, a failed
/// nominal replay, or an optimizer failure.
pub fn fit(
    system: &System,
    responses: &Responses,
    parameters: &[usize],
    settings: &FitSettings,
    progress: impl FnMut(&Iteration<'_>),
) -> Result<Fit> {
    let info = system.info();
    let invalid = |requirement: String| IdentificationError::InvalidSetting {
        name: "fit parameters".to_owned(),
        requirement,
    };
    if parameters.is_empty() {
        return Err(invalid("choose at least one parameter".to_owned()));
    }
    for (k, &i) in parameters.iter().enumerate() {
        if i >= info.np() || parameters[..k].contains(&i) {
            return Err(invalid(format!(
                "parameter index {i} is unknown or repeated"
            )));
        }
    }
    responses.check()?;
    let scales: Vec<f64> = parameters
        .iter()
        .map(|&i| match system.params()[i].abs() {
            0.0 => 1.0,
            s => s,
        })
        .collect();
    let bounds = Bounds {
        lower: parameters
            .iter()
            .zip(&scales)
            .map(|(&i, s)| info.parameters[i].min / s)
            .collect(),
        upper: parameters
            .iter()
            .zip(&scales)
            .map(|(&i, s)| info.parameters[i].max / s)
            .collect(),
    };
    let references = compared_responses(responses)?;
    let mut problem = Problem {
        system,
        responses,
        references: &references,
        parameters,
        scales: &scales,
        settings,
        norms: [0, 1].map(|k| {
            let r = &references[k];
            let peak = peak_abs(r);
            settings.weights[k].sqrt() / (peak.max(f64::MIN_POSITIVE) * (r.len() as f64).sqrt())
        }),
        evaluations: 0,
    };
    let start: Vec<f64> = parameters
        .iter()
        .zip(&scales)
        .map(|(&i, s)| system.params()[i] / s)
        .collect();
    let solution = levenberg_marquardt(&mut problem, &start, &bounds, &settings.lm, progress)
        .map_err(IdentificationError::Fit)?;
    let fitted: Vec<FittedParameter> = parameters
        .iter()
        .enumerate()
        .map(|(k, &i)| FittedParameter {
            index: i,
            name: info.parameters[i].name,
            unit: info.parameters[i].unit,
            initial: system.params()[i],
            value: solution.p[k] * scales[k],
            min: info.parameters[i].min,
            max: info.parameters[i].max,
            at_bound: solution.at_lower[k] || solution.at_upper[k],
        })
        .collect();
    let mut params = system.params().to_vec();
    for p in &fitted {
        params[p.index] = p.value;
    }
    let fitted_system = with_params(system, &params)?;
    let compare_with =
        |s: &System| compare(s, responses, &settings.crash, settings.integrator.clone());
    let fit = Fit {
        before: compare_with(system)?,
        after: compare_with(&fitted_system)?,
        parameters: fitted,
        cost_before: solution.initial_cost,
        cost_after: solution.cost,
        iterations: solution.iterations,
        evaluations: problem.evaluations + 2,
        termination: solution.termination,
    };
    Ok(fit)
}

/// The least-squares problem in the scaled parameters.
struct Problem<'r, 's> {
    system: &'r System<'s>,
    responses: &'r Responses,
    /// The reference's responses as compared.
    references: &'r ResponsePair,
    parameters: &'r [usize],
    scales: &'r [f64],
    settings: &'r FitSettings,
    /// sqrt(w_k) / (peak_k sqrt(N)) for the chest and the belt residuals.
    norms: [f64; 2],
    evaluations: usize,
}

impl Problem<'_, '_> {
    /// The residuals at the scaled parameters `theta`.
    fn evaluate(&self, theta: &[f64], r: &mut [f64]) -> Result<()> {
        let mut params = self.system.params().to_vec();
        for ((&i, s), t) in self.parameters.iter().zip(self.scales).zip(theta) {
            params[i] = t * s;
        }
        let system = with_params(self.system, &params)?;
        let experiment = settled_replay(
            &system,
            self.responses,
            &self.settings.crash,
            self.settings.integrator.clone(),
        )?;
        let responses = run(&system, &experiment)?;
        let n = self.responses.time.len();
        for k in 0..2 {
            for (j, (m, reference)) in responses[k].iter().zip(&self.references[k]).enumerate() {
                r[k * n + j] = self.norms[k] * (m - reference);
            }
        }
        Ok(())
    }
}

impl Residuals for Problem<'_, '_> {
    type Error = Box<IdentificationError>;

    fn residual_count(&self) -> usize {
        2 * self.responses.time.len()
    }

    fn residuals(&mut self, p: &[f64], r: &mut [f64]) -> std::result::Result<(), Self::Error> {
        self.evaluations += 1;
        self.evaluate(p, r).map_err(Box::new)
    }

    /// The finite-difference columns' replays, in parallel.
    fn residuals_at(
        &mut self,
        points: &[Vec<f64>],
        out: &mut [Vec<f64>],
    ) -> std::result::Result<(), Self::Error> {
        let this = &*self;
        let values = parallel_map(points, self.settings.threads, |x| {
            let mut r = vec![0.0; this.residual_count()];
            this.evaluate(x, &mut r).map(|()| r)
        });
        self.evaluations += points.len();
        for (o, v) in out.iter_mut().zip(values) {
            *o = v.map_err(Box::new)?;
        }
        Ok(())
    }
}

fn with_params<'a>(system: &System<'a>, params: &[f64]) -> Result<System<'a>> {
    system
        .clone()
        .with_params(params)
        .map_err(IdentificationError::Simulation)
}
