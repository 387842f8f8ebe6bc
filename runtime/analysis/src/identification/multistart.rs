//! The multi-start fit: the RMS error of the design model against the reference is a rough
//! function of the parameters with local minima (the belt's slip reversal at the D-ring changes
//! character with them), so one descent from the spec's values ends where rounding sends it.
//! Here many short descents start spread over the bounds, the best few are refined to
//! convergence, and the spread of the refined optima says how far the result can be trusted.
//!
//! The starts are the system's values and a Latin hypercube over the box in the scaled
//! parameters (logarithmic in a parameter whose lower bound is positive: the bounds span
//! decades), drawn from a seeded generator so that a fit is repeatable. Each start descends by
//! a few LM steps with a cheaper integrator (the exploration stage; all starts in parallel, one
//! per thread), which also stops the hopeless ones early; the best `refined` of them descend on
//! to convergence with the accurate integrator (their finite differences in parallel). The
//! result is the best refined optimum, and it is claimed reproducible only within the spread
//! of the refined optima (the best few local optima found): rounding-level changes of the
//! equations or another seed make the short descents end elsewhere on the rough cost, and the
//! best optimum found moves among the deep ones. With one refined optimum there is no spread,
//! and the claim is the linearized width of a 1 % rise of the cost.

use nalgebra::DMatrix;
use occupant_runtime::System;

use crate::crash::CrashSettings;

use super::error::{IdentificationError, Result};
use super::fit::{LocalOptimum, Problem, Stage};
use super::levenberg_marquardt::{Bounds, Iteration, LmSettings, Scaling};
use super::parallel::parallel_map;
use super::replay::{compare, integrator_at, Comparison};
use super::responses::Responses;

/// How the multi-start fit runs.
#[derive(Debug, Clone, PartialEq)]
pub struct FitSettings {
    /// Weights of the chest deceleration's and the belt displacement's relative RMS errors.
    pub weights: [f64; 2],
    /// The settling before every replay.
    pub crash: CrashSettings,
    /// Starts (at least 1): the system's values, then a Latin hypercube over the bounds.
    pub starts: usize,
    /// The seed of the Latin hypercube.
    pub seed: u64,
    /// The short descents from every start.
    pub explore: Stage,
    /// How many of the explored starts, the best by cost, are refined (at least 1).
    pub refined: usize,
    /// The descents to convergence; the comparison, the spread and the identifiability use
    /// its integrator and difference step.
    pub refine: Stage,
    /// Threads (0: one per core): the explored starts, then the refinements' finite
    /// differences.
    pub threads: usize,
}

impl Default for FitSettings {
    /// Equal weights; the crash's settling; 24 starts (seed 1) explored by 5 LM steps at rtol
    /// 1e-3 with a 2e-2 difference step (the cost's ripples finer than that are not followed),
    /// the best 3 refined at rtol 1e-5 with a 1e-2 step by at most 25 steps, until a step
    /// lowers the cost by less than 0.1 % (on the rough cost the descent creeps on by such
    /// steps, far below the spread of the optima); LM with unit scaling (the parameters are
    /// scaled by the system's values), gradient, step and cost tolerances 1e-8, 1e-7 and
    /// 1e-9 (dimensionless) and otherwise [`LmSettings::default`]; one thread per core
    /// (`threads` 0).
    fn default() -> Self {
        let lm = LmSettings {
            gradient_tolerance: 1e-8,
            step_tolerance: 1e-7,
            cost_tolerance: 1e-9,
            scaling: Scaling::Unit,
            ..LmSettings::default()
        };
        Self {
            weights: [1.0, 1.0],
            crash: CrashSettings::default(),
            starts: 24,
            seed: 1,
            explore: Stage {
                lm: LmSettings {
                    max_iterations: 5,
                    fd_step: 2e-2,
                    ..lm.clone()
                },
                integrator: integrator_at(1e-3),
            },
            refined: 3,
            refine: Stage {
                lm: LmSettings {
                    max_iterations: 25,
                    cost_tolerance: 1e-3,
                    fd_step: 1e-2,
                    ..lm
                },
                integrator: integrator_at(1e-5),
            },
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
    /// The claimed reproducibility (in the parameter's unit): the largest distance of a refined
    /// optimum's value from the best's, or, with one refined optimum or for a parameter no
    /// replay sees (then left at the system's value), the [`width`](Self::width).
    pub tolerance: f64,
    /// The change of this parameter (in its unit) that raises the cost by
    /// [`IDENTIFIABILITY_COST_RISE`] of its value with the other parameters refitted, from the
    /// Gauss-Newton Hessian at the optimum; infinite when the data do not determine it.
    pub width: f64,
}

/// The outcome of a multi-start fit.
#[derive(Debug, Clone, PartialEq)]
pub struct Fit {
    /// At the best optimum.
    pub parameters: Vec<FittedParameter>,
    /// Open-loop comparison with the system's values and with the fitted ones.
    pub before: Comparison,
    pub after: Comparison,
    /// The weighted cost `(w_c e_c^2 + w_b e_b^2) / 2` with the system's and the fitted values.
    pub cost_before: f64,
    pub cost_after: f64,
    /// Every start's short descent, in start order (a failed one with its error).
    pub explored: Vec<std::result::Result<LocalOptimum, String>>,
    /// The refined optima by increasing cost, each with the index of its start.
    pub refined: Vec<(usize, LocalOptimum)>,
    /// The claimed reproducibility of the cost: the refined optima's cost spread, or, with one
    /// refined optimum, [`IDENTIFIABILITY_COST_RISE`] of the cost.
    pub cost_tolerance: f64,
    pub identifiability: Identifiability,
    /// Replays run (each with its settling).
    pub evaluations: usize,
}

/// The cost rise of which [`FittedParameter::width`] is the parameter change: 1 %.
pub const IDENTIFIABILITY_COST_RISE: f64 = 0.01;

/// What the data determine at the optimum: the singular value decomposition of the residuals'
/// Jacobian with respect to the scaled parameters (value / the system's value), whose
/// Gauss-Newton Hessian `J^T J` is the cost's curvature.
#[derive(Debug, Clone, PartialEq)]
pub struct Identifiability {
    /// The singular values, decreasing.
    pub singular_values: Vec<f64>,
    /// The right singular vector of each (unit, components in parameter order): the direction
    /// in the scaled parameters that the singular value's curvature acts along.
    pub directions: Vec<Vec<f64>>,
}

impl Identifiability {
    /// The singular value decomposition of `j` (residuals x parameters). With fewer residuals
    /// than parameters, `j` is padded with zero rows (which leave `J^T J` as it is) so that
    /// every parameter direction is there, the ones the data cannot see with singular value 0.
    pub fn of(j: DMatrix<f64>) -> Self {
        let n = j.ncols();
        let rows = j.nrows().max(n);
        let svd = j.resize_vertically(rows, 0.0).svd(false, true);
        let v_t = svd.v_t.expect("requested");
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&a, &b| svd.singular_values[b].total_cmp(&svd.singular_values[a]));
        Self {
            singular_values: order.iter().map(|&k| svd.singular_values[k]).collect(),
            directions: order
                .iter()
                .map(|&k| v_t.row(k).iter().copied().collect())
                .collect(),
        }
    }

    /// The change of scaled parameter `i` that raises `cost` by `rise` times itself with the
    /// others refitted: `sqrt(2 rise cost (J^T J)^-1_ii)`, infinite when a direction the
    /// parameter takes part in has no curvature (a singular value below 1e-12 of the largest).
    pub fn width(&self, i: usize, cost: f64, rise: f64) -> f64 {
        let largest = self.singular_values.first().copied().unwrap_or(0.0);
        let mut inverse = 0.0;
        for (s, v) in self.singular_values.iter().zip(&self.directions) {
            if *s <= 1e-12 * largest {
                if v[i].abs() > 1e-6 {
                    return f64::INFINITY;
                }
            } else {
                inverse += (v[i] / s).powi(2);
            }
        }
        (2.0 * rise * cost * inverse).sqrt()
    }
}

/// What the fit reports while it runs (from the exploring threads too).
#[derive(Debug)]
pub enum Progress<'a> {
    /// A start's short descent ended (or failed).
    Explored {
        start: usize,
        starts: usize,
        outcome: &'a std::result::Result<LocalOptimum, String>,
    },
    /// An accepted step of the refinement of the descent from `start`.
    Refining {
        start: usize,
        iteration: &'a Iteration<'a>,
    },
    /// The refinement from `start` converged or stopped.
    Refined {
        start: usize,
        optimum: &'a LocalOptimum,
    },
}

/// The starts: `first` (scaled parameters inside `bounds`), then `count - 1` points of a
/// Latin hypercube over `bounds` drawn with `seed`, uniform in the logarithm of a parameter
/// whose lower bound is positive and uniform in the parameter otherwise. Fails when more than
/// one start is asked for and a bound is not finite.
pub fn start_design(
    bounds: &Bounds,
    first: &[f64],
    count: usize,
    seed: u64,
) -> Result<Vec<Vec<f64>>> {
    let n = first.len();
    let extra = count.saturating_sub(1);
    if extra > 0 {
        if let Some(i) =
            (0..n).find(|&i| !(bounds.lower[i].is_finite() && bounds.upper[i].is_finite()))
        {
            return Err(IdentificationError::InvalidSetting {
                name: "fit starts".to_owned(),
                requirement: format!(
                    "more than one start spreads over the bounds: fit parameter {} has none",
                    i + 1
                ),
            });
        }
    }
    let mut random = SplitMix64(seed);
    // One random permutation of the strata per parameter.
    let strata: Vec<Vec<usize>> = (0..n)
        .map(|_| {
            let mut p: Vec<usize> = (0..extra).collect();
            for k in (1..extra).rev() {
                p.swap(k, (random.next_u64() % (k as u64 + 1)) as usize);
            }
            p
        })
        .collect();
    let mut starts = vec![first.to_vec()];
    starts.extend((0..extra).map(|k| {
        (0..n)
            .map(|i| {
                let x = (strata[i][k] as f64 + random.next_unit()) / extra as f64;
                let (lo, hi) = (bounds.lower[i], bounds.upper[i]);
                if lo > 0.0 {
                    (lo.ln() + x * (hi.ln() - lo.ln())).exp().clamp(lo, hi)
                } else {
                    lo + x * (hi - lo)
                }
            })
            .collect::<Vec<f64>>()
    }));
    Ok(starts)
}

/// Steele, Lea and Flood's SplitMix64: a small, fast generator good enough for a design of
/// experiments, seeded by any u64.
struct SplitMix64(u64);

impl SplitMix64 {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    fn next_unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Fits the parameters `parameters` (indices) of `system` to `responses` from many starts;
/// `progress` sees every explored start and every refinement step. Fails on an empty or
/// repeated choice, invalid settings, a start outside the bounds, every start failing, or a
/// failed refinement or comparison.
pub fn fit(
    system: &System,
    responses: &Responses,
    parameters: &[usize],
    settings: &FitSettings,
    progress: &(dyn Fn(Progress<'_>) + Sync),
) -> Result<Fit> {
    let invalid = |name: &str, requirement: &str| IdentificationError::InvalidSetting {
        name: name.to_owned(),
        requirement: requirement.to_owned(),
    };
    if settings.starts == 0 {
        return Err(invalid("fit starts", "at least 1"));
    }
    if settings.refined == 0 {
        return Err(invalid("refined starts", "at least 1"));
    }
    let problem = Problem::new(
        system,
        responses,
        parameters,
        settings.weights,
        &settings.crash,
    )?;
    let first = problem.scaled(
        &parameters
            .iter()
            .map(|&i| system.params()[i])
            .collect::<Vec<_>>(),
    );
    let starts = start_design(&problem.bounds, &first, settings.starts, settings.seed)?;

    // Exploration: every start on its own thread, its finite differences in turn.
    let indices: Vec<usize> = (0..starts.len()).collect();
    let explored: Vec<std::result::Result<LocalOptimum, String>> =
        parallel_map(&indices, settings.threads, |&k| {
            let outcome = problem
                .descend(&starts[k], &settings.explore, 1, |_| {})
                .map_err(|e| e.to_string());
            progress(Progress::Explored {
                start: k,
                starts: starts.len(),
                outcome: &outcome,
            });
            outcome
        });
    let mut evaluations: usize = explored
        .iter()
        .map(|o| o.as_ref().map_or(1, |o| o.evaluations))
        .sum();
    let mut ranked: Vec<(usize, &LocalOptimum)> = explored
        .iter()
        .enumerate()
        .filter_map(|(k, o)| o.as_ref().ok().map(|o| (k, o)))
        .collect();
    if ranked.is_empty() {
        let message = explored[0].as_ref().err().cloned().unwrap_or_default();
        return Err(invalid(
            "fit starts",
            &format!("at least one start must replay: the first failed with {message}"),
        ));
    }
    ranked.sort_by(|a, b| a.1.cost.total_cmp(&b.1.cost));

    // Refinement of the best, one after another, each with its finite differences in parallel.
    let mut refined = Vec::new();
    for &(k, optimum) in ranked.iter().take(settings.refined) {
        let result = problem.descend(
            &problem.scaled(&optimum.values),
            &settings.refine,
            settings.threads,
            |iteration| {
                progress(Progress::Refining {
                    start: k,
                    iteration,
                })
            },
        )?;
        progress(Progress::Refined {
            start: k,
            optimum: &result,
        });
        evaluations += result.evaluations;
        refined.push((k, result));
    }
    refined.sort_by(|a, b| a.1.cost.total_cmp(&b.1.cost));
    let best = &refined[0].1;

    let theta = problem.scaled(&best.values);
    let (_, jacobian) = problem.jacobian_at(&theta, &settings.refine, settings.threads)?;
    evaluations += 1 + parameters.len();
    // A parameter no replay sees (a zero column: a contact never touched) keeps the system's
    // value rather than its start's, which was drawn at random; the responses are the same.
    let unseen: Vec<bool> = jacobian
        .column_iter()
        .map(|c| c.iter().all(|&v| v == 0.0))
        .collect();
    let mut values = best.values.clone();
    for (k, &i) in parameters.iter().enumerate() {
        if unseen[k] {
            values[k] = system.params()[i];
        }
    }
    let theta = problem.scaled(&values);
    let identifiability = Identifiability::of(jacobian);

    let info = system.info();
    let spread = refined.len() > 1;
    let cost_tolerance = match spread {
        false => IDENTIFIABILITY_COST_RISE * best.cost,
        true => refined
            .iter()
            .map(|(_, o)| o.cost - best.cost)
            .fold(0.0, f64::max),
    };
    let fitted: Vec<FittedParameter> = parameters
        .iter()
        .enumerate()
        .map(|(k, &i)| {
            let scale = problem.scales[k];
            let width = scale * identifiability.width(k, best.cost, IDENTIFIABILITY_COST_RISE);
            let tolerance = match spread && !unseen[k] {
                false => width,
                true => refined
                    .iter()
                    .map(|(_, o)| (o.values[k] - best.values[k]).abs())
                    .fold(0.0, f64::max),
            };
            FittedParameter {
                index: i,
                name: info.parameters[i].name,
                unit: info.parameters[i].unit,
                initial: system.params()[i],
                value: values[k],
                min: info.parameters[i].min,
                max: info.parameters[i].max,
                at_bound: best.at_bound[k] && !unseen[k],
                tolerance,
                width,
            }
        })
        .collect();
    let compare_with = |s: &System| {
        compare(
            s,
            responses,
            &settings.crash,
            settings.refine.integrator.clone(),
        )
    };
    let before = compare_with(system)?;
    let after = compare_with(&problem.system_at(&theta)?)?;
    evaluations += 2;
    let cost = |c: &Comparison| {
        0.5 * (settings.weights[0] * c.chest_error.powi(2)
            + settings.weights[1] * c.belt_error.powi(2))
    };
    Ok(Fit {
        parameters: fitted,
        cost_before: cost(&before),
        cost_after: best.cost,
        before,
        after,
        explored,
        cost_tolerance,
        identifiability,
        evaluations,
        refined,
    })
}
