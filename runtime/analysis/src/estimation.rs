//! The estimators as [`Observer`]s, and running them on a recorded closed-loop crash (the
//! paper's Fig. 9): the estimator sees the belt displacement y (optionally noisy), the belt
//! force u and the pulse w at every sample and estimates every output, the chest acceleration
//! among them. On a recorded run the estimate does not feed back; the sampled loop of
//! [`crash::sampled`](crate::crash::sampled) steps the same observers inside the loop, where
//! the controller reads their estimate.

use nalgebra::{DMatrix, DVector};
use occupant_realtime::LtiEstimator;
use occupant_runtime::estimation::{ExtendedKalmanFilter, SplitMix64};
use occupant_runtime::linear::EstimatorDesign;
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
    /// `initial_error` 0.2 (the paper's 20 %: Δx̂(t0) = (1 ± 0.2)(x(t0) - x*)), `seed` 1,
    /// `measurement_noise` 0 (none).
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

impl EstimatorKind {
    /// Its name in tables: `LTI (paper)` or `EKF`.
    pub fn label(self) -> &'static str {
        match self {
            Self::Lti => "LTI (paper)",
            Self::Ekf => "EKF",
        }
    }
}

/// A state estimator stepped once per sample, as a real-time loop runs it: at each sample
/// first [`estimate`](Observer::estimate) (the outputs at the estimate from the measurements
/// before this one, which the controller may read), then [`update`](Observer::update) with
/// this sample's measurement and the inputs held until the next. Neither allocates.
pub trait Observer {
    /// Writes every model output at the current estimate under the model inputs `inputs`
    /// (those in effect at the sample) at time `t` (s) into `outputs`.
    fn estimate(&mut self, t: f64, inputs: &[f64], outputs: &mut [f64]) -> Result<()>;
    /// Takes the measured outputs `y` of the sample at `t` (s) and advances the estimate to
    /// the next sample with the model inputs `inputs` held over the step.
    fn update(&mut self, t: f64, inputs: &[f64], y: &[f64]) -> Result<()>;
}

/// The paper's LTI estimator as an [`Observer`]: its real-time step and its state Δx̂.
pub struct LtiObserver<'d> {
    estimator: LtiEstimator<'d>,
    dx: Vec<f64>,
    scratch: Vec<f64>,
}

impl<'d> LtiObserver<'d> {
    /// The estimator of `design` for its model `system`, from the estimate `x0` = [q̂; q̂d].
    pub fn new(system: &'d System, design: &'d EstimatorDesign, x0: &DVector<f64>) -> Self {
        let estimator = design.realtime(system);
        Self {
            dx: (x0 - &design.model.x_star).as_slice().to_vec(),
            scratch: vec![0.0; estimator.scratch_len()],
            estimator,
        }
    }
}

/// An LTI estimator's failure as the runtime's error, with the sample's time `t` (s).
fn lti_error(t: f64) -> impl Fn(occupant_realtime::EstimatorError) -> Error {
    move |error| Error::Estimator { t: Some(t), error }
}

impl Observer for LtiObserver<'_> {
    fn estimate(&mut self, t: f64, inputs: &[f64], outputs: &mut [f64]) -> Result<()> {
        self.estimator
            .estimate(&self.dx, &mut self.scratch, inputs, outputs)
            .map_err(lti_error(t))
    }

    fn update(&mut self, t: f64, inputs: &[f64], y: &[f64]) -> Result<()> {
        self.estimator
            .advance(&mut self.dx, &mut self.scratch, inputs, y)
            .map_err(lti_error(t))
    }
}

impl Observer for ExtendedKalmanFilter<'_, '_> {
    fn estimate(&mut self, t: f64, inputs: &[f64], outputs: &mut [f64]) -> Result<()> {
        ExtendedKalmanFilter::estimate(self, t, inputs, outputs)
    }

    fn update(&mut self, t: f64, inputs: &[f64], y: &[f64]) -> Result<()> {
        ExtendedKalmanFilter::update(self, t, inputs, y)
    }
}

/// The extended Kalman filter for `system` with the weights, measured outputs and sampling
/// step of `design`, from the estimate `x0`; its initial covariance is
/// diag((e (x_true - x*))^2) plus the one-step process noise, with e the settings' initial
/// error and `x_true` the true initial state.
pub fn ekf_observer<'s, 'a>(
    system: &'s System<'a>,
    design: &EstimatorDesign,
    x0: DVector<f64>,
    x_true: &DVector<f64>,
    settings: &EstimationSettings,
) -> ExtendedKalmanFilter<'s, 'a> {
    let model = &design.model;
    let step = design.sampled.step;
    let spread = (x_true - &model.x_star) * settings.initial_error;
    let floor = design.weights.process_intensity(model.nx()) * step;
    let p0 = DMatrix::from_diagonal(&spread.zip_map(&floor, |s, f| s * s + f));
    ExtendedKalmanFilter::new(system, &model.channels.y, step, design.weights, x0, p0)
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

    /// The ISO/TS 18571 rating ([`rating`](crate::rating::rating), the standard's settings) of
    /// the estimate of output `j` against the truth over the samples with from <= t <= to (s).
    pub fn rating(&self, j: usize, from: f64, to: f64) -> crate::Result<crate::rating::Rating> {
        let (estimated, truth) = self.output(j)?;
        let inside: Vec<usize> = (0..self.times.len())
            .filter(|&k| self.times[k] >= from && self.times[k] <= to)
            .collect();
        let pick = |v: &[f64]| inside.iter().map(|&k| v[k]).collect::<Vec<f64>>();
        Ok(crate::rating::rating(
            &pick(&self.times),
            &pick(&truth),
            &pick(&estimated),
            &crate::rating::RatingSettings::default(),
        )?)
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

/// x* + (1 ± e)(x(t0) - x*) with a random sign per state, for the true initial state `x0`.
pub fn initial_estimate(
    x0: &DVector<f64>,
    x_star: &DVector<f64>,
    settings: &EstimationSettings,
) -> DVector<f64> {
    let mut rng = SplitMix64::new(settings.seed);
    DVector::from_fn(x_star.len(), |i, _| {
        x_star[i] + (1.0 + rng.sign() * settings.initial_error) * (x0[i] - x_star[i])
    })
}

/// The seeded noise of the measured outputs: white, with standard deviation `sigma` (output
/// units; 0 for none), from the settings' seed.
pub struct SensorNoise {
    sigma: f64,
    rng: SplitMix64,
}

impl SensorNoise {
    /// The noise of `settings` (its `measurement_noise` and seed).
    pub fn new(settings: &EstimationSettings) -> Self {
        Self {
            sigma: settings.measurement_noise,
            rng: SplitMix64::new(settings.seed ^ 0x5EED),
        }
    }

    /// Writes the outputs `measured` of `outputs` with noise into `y`.
    pub fn measure(&mut self, outputs: &[f64], measured: &[usize], y: &mut [f64]) {
        for (yi, &i) in y.iter_mut().zip(measured) {
            *yi = outputs[i]
                + if self.sigma > 0.0 {
                    self.sigma * self.rng.normal()
                } else {
                    0.0
                };
        }
    }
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
    let x0 = initial_estimate(&run.settling().state(), &design.model.x_star, settings);
    let mut observer = LtiObserver::new(system, design, &x0);
    run_observer(
        EstimatorKind::Lti,
        system,
        design,
        &mut observer,
        run,
        settings,
    )
}

/// Runs the extended Kalman filter over `run` from the same initial estimate and with the same
/// weights and measured outputs as `design` (see [`ekf_observer`]).
pub fn run_ekf(
    system: &System,
    design: &EstimatorDesign,
    run: &CrashResult,
    settings: &EstimationSettings,
) -> Result<Estimate> {
    let x_true = run.settling().state();
    let x0 = initial_estimate(&x_true, &design.model.x_star, settings);
    let mut observer = ekf_observer(system, design, x0, &x_true, settings);
    run_observer(
        EstimatorKind::Ekf,
        system,
        design,
        &mut observer,
        run,
        settings,
    )
}

/// Steps `observer` over the samples of `run` (at the design's step) with the recorded inputs
/// and the measured outputs of `design`, with the settings' noise.
fn run_observer(
    kind: EstimatorKind,
    system: &System,
    design: &EstimatorDesign,
    observer: &mut dyn Observer,
    run: &CrashResult,
    settings: &EstimationSettings,
) -> Result<Estimate> {
    ensure_step(run, design.sampled.step)?;
    let measured = &design.model.channels.y;
    let mut noise = SensorNoise::new(settings);
    let ny = system.info().ny();
    let mut estimated = DMatrix::zeros(run.len(), ny);
    let (mut outputs, mut y) = (vec![0.0; ny], vec![0.0; measured.len()]);
    for k in 0..run.len() {
        let t = run.times()[k];
        noise.measure(run.outputs(k), measured, &mut y);
        observer.estimate(t, run.inputs(k), &mut outputs)?;
        observer.update(t, run.inputs(k), &y)?;
        estimated.row_mut(k).copy_from_slice(&outputs);
    }
    Ok(finish(kind, system, run, estimated))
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
