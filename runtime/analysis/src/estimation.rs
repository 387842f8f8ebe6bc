//! Running the estimators on a recorded closed-loop crash (the paper's Fig. 9): the estimator
//! sees the belt displacement y (optionally noisy), the belt force u and the pulse w at every
//! sample and estimates every output, the chest acceleration among them. The estimate does not
//! feed back into the loop, so running it over the recorded samples is the same as running it
//! inside the loop.

use nalgebra::{DMatrix, DVector};
use occupant_runtime::estimation::{ExtendedKalmanFilter, SplitMix64};
use occupant_runtime::linear::{EstimatorDesign, LinearError};
use occupant_runtime::{Error, Result, System};

use crate::crash::CrashResult;

/// How an estimator run starts and what it measures.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EstimationSettings {
    /// Relative error e of the initial estimate: Δx̂(t0) = (1 ± e)(x(t0) - x*), signs random.
    pub initial_error: f64,
    /// Seed of the signs and the noise.
    pub seed: u64,
    /// Standard deviation of white noise added to each measured sample (output units; 0 for
    /// none).
    pub measurement_noise: f64,
}

impl Default for EstimationSettings {
    /// The paper's 20 % initial error, seed 1, no noise.
    fn default() -> Self {
        Self {
            initial_error: 0.2,
            seed: 1,
            measurement_noise: 0.0,
        }
    }
}

/// Which estimator produced an [`Estimate`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EstimatorKind {
    /// The paper's LTI Kalman estimator with the nonlinear output equation.
    Lti,
    /// The extended Kalman filter.
    Ekf,
}

/// Every model output, estimated and true, at every sample of a run.
#[derive(Debug, Clone)]
pub struct Estimate {
    pub kind: EstimatorKind,
    pub output_names: Vec<&'static str>,
    pub times: Vec<f64>,
    /// n x ny, estimated outputs.
    pub estimated: DMatrix<f64>,
    /// n x ny, the nonlinear run's outputs.
    pub truth: DMatrix<f64>,
}

impl Estimate {
    fn column(&self, j: usize) -> Result<usize> {
        if j < self.output_names.len() {
            Ok(j)
        } else {
            Err(Error::UnknownName {
                model: "estimate",
                what: "output",
                name: format!("#{j}"),
                known: self.output_names.clone(),
            })
        }
    }

    /// Estimated and true values of output `j` (of the model's outputs).
    pub fn output(&self, j: usize) -> Result<(Vec<f64>, Vec<f64>)> {
        let j = self.column(j)?;
        Ok((
            self.estimated.column(j).iter().copied().collect(),
            self.truth.column(j).iter().copied().collect(),
        ))
    }

    /// RMS of the estimation error of output `j` over samples with from <= t <= to (s).
    pub fn rms_error(&self, j: usize, from: f64, to: f64) -> Result<f64> {
        let j = self.column(j)?;
        let (sum, count) = (0..self.times.len())
            .filter(|&k| self.times[k] >= from && self.times[k] <= to)
            .fold((0.0, 0usize), |(s, c), k| {
                let e = self.estimated[(k, j)] - self.truth[(k, j)];
                (s + e * e, c + 1)
            });
        Ok((sum / count.max(1) as f64).sqrt())
    }

    /// The peak |true value| of output `j`.
    pub fn peak(&self, j: usize) -> Result<f64> {
        Ok(self.truth.column(self.column(j)?).amax())
    }

    /// The first time (s) after which the error of output `j` stays within `fraction` of its
    /// peak true magnitude; None if it never settles.
    pub fn convergence_time(&self, j: usize, fraction: f64) -> Result<Option<f64>> {
        let j = self.column(j)?;
        let bound = fraction * self.peak(j)?;
        let last_outside = (0..self.times.len())
            .rev()
            .find(|&k| (self.estimated[(k, j)] - self.truth[(k, j)]).abs() > bound);
        Ok(match last_outside {
            None => Some(self.times[0]),
            Some(k) if k + 1 < self.times.len() => Some(self.times[k + 1]),
            Some(_) => None,
        })
    }
}

/// x* + (1 ± e)(x(t0) - x*) with a random sign per state.
pub fn initial_estimate(
    run: &CrashResult,
    x_star: &DVector<f64>,
    settings: &EstimationSettings,
) -> DVector<f64> {
    let mut rng = SplitMix64::new(settings.seed);
    let x0 = DVector::from_iterator(x_star.len(), run.q(0).iter().chain(run.qd(0)).copied());
    DVector::from_fn(x_star.len(), |i, _| {
        x_star[i] + (1.0 + rng.sign() * settings.initial_error) * (x0[i] - x_star[i])
    })
}

/// The measured outputs of sample `k`, with noise from `rng` when asked.
fn measure(
    run: &CrashResult,
    measured: &[usize],
    k: usize,
    noise: f64,
    rng: &mut SplitMix64,
) -> Vec<f64> {
    measured
        .iter()
        .map(|&i| {
            run.outputs(k)[i]
                + if noise > 0.0 {
                    noise * rng.normal()
                } else {
                    0.0
                }
        })
        .collect()
}

/// Checks that the run is sampled at the design's step.
fn ensure_step(run: &CrashResult, step: f64) -> Result<()> {
    let times = run.times();
    let run_step = times[1] - times[0];
    if (run_step - step).abs() <= 1e-9 * step {
        Ok(())
    } else {
        Err(Error::InvalidSetting {
            name: "crash output interval".to_owned(),
            value: run_step,
            requirement: "equal to the estimator's sampling step",
        })
    }
}

/// Runs the LTI estimator of `design` over `run` (sampled at the design's step).
pub fn run_lti_estimator(
    system: &System,
    design: &EstimatorDesign,
    run: &CrashResult,
    settings: &EstimationSettings,
) -> Result<Estimate> {
    ensure_step(run, design.sampled.step)?;
    let estimator = design.realtime(system);
    let model = &design.model;
    let mut dx: Vec<f64> = (initial_estimate(run, &model.x_star, settings) - &model.x_star)
        .as_slice()
        .to_vec();
    let mut scratch = vec![0.0; estimator.scratch_len()];
    let mut noise = SplitMix64::new(settings.seed ^ 0x5EED);
    let ny = system.info().ny();
    let mut estimated = DMatrix::zeros(run.len(), ny);
    let mut outputs = vec![0.0; ny];
    for k in 0..run.len() {
        let y = measure(
            run,
            &model.channels.y,
            k,
            settings.measurement_noise,
            &mut noise,
        );
        estimator
            .step(&mut dx, &mut scratch, run.inputs(k), &y, &mut outputs)
            .map_err(|e| {
                Error::Linear(LinearError::Unsolvable {
                    what: "LTI estimator step",
                    reason: format!("{e:?} at t = {} s", run.times()[k]),
                })
            })?;
        estimated.row_mut(k).copy_from_slice(&outputs);
    }
    Ok(finish(EstimatorKind::Lti, system, run, estimated))
}

/// Runs the extended Kalman filter over `run` from the same initial estimate and with the same
/// weights and measured outputs as `design`; its initial covariance is diag((e (x(t0) - x*))^2)
/// plus the one-step process noise.
pub fn run_ekf(
    system: &System,
    design: &EstimatorDesign,
    run: &CrashResult,
    settings: &EstimationSettings,
) -> Result<Estimate> {
    let step = design.sampled.step;
    ensure_step(run, step)?;
    let model = &design.model;
    let x0 = initial_estimate(run, &model.x_star, settings);
    let nx = model.nx();
    let x_true = DVector::from_iterator(nx, run.q(0).iter().chain(run.qd(0)).copied());
    let spread = (&x_true - &model.x_star) * settings.initial_error;
    let floor = design.weights.process_intensity(nx) * step;
    let p0 = DMatrix::from_diagonal(&spread.zip_map(&floor, |s, f| s * s + f));
    let mut filter =
        ExtendedKalmanFilter::new(system, &model.channels.y, step, design.weights, x0, p0);
    let mut noise = SplitMix64::new(settings.seed ^ 0x5EED);
    let ny = system.info().ny();
    let mut estimated = DMatrix::zeros(run.len(), ny);
    let mut outputs = vec![0.0; ny];
    for k in 0..run.len() {
        let y = measure(
            run,
            &model.channels.y,
            k,
            settings.measurement_noise,
            &mut noise,
        );
        filter.step(run.times()[k], run.inputs(k), &y, &mut outputs)?;
        estimated.row_mut(k).copy_from_slice(&outputs);
    }
    Ok(finish(EstimatorKind::Ekf, system, run, estimated))
}

fn finish(
    kind: EstimatorKind,
    system: &System,
    run: &CrashResult,
    estimated: DMatrix<f64>,
) -> Estimate {
    let info = system.info();
    let ny = info.ny();
    Estimate {
        kind,
        output_names: info.outputs.iter().map(|o| o.name).collect(),
        times: run.times().to_vec(),
        truth: DMatrix::from_fn(run.len(), ny, |k, j| run.outputs(k)[j]),
        estimated,
    }
}
