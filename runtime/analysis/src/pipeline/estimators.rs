//! The estimators beside the loop (the paper's Fig. 10): the LTI estimator and the EKF over the
//! recorded controlled crash, scored on the chest's resultant acceleration and the belt
//! displacement, and the same design over crashes under other pulses.

use occupant_generated::ModelInfo;
use occupant_runtime::linear::EstimatorDesign;
use occupant_runtime::System;

use crate::crash::{run_crash, ClosedLoopError, CrashResult, LabelledPulse, Restraint};
use crate::estimation::{run_ekf, run_lti_estimator, Estimate, EstimatorKind};
use crate::rating::Rating;
use crate::roles::{self, MissingRole, Role};

use super::error::{PipelineError, PipelineStep};
use super::settings::PipelineSettings;
use super::ANALYSIS;

/// The outputs the estimators are scored on, by the model's roles: the chest's resultant
/// acceleration (estimated through the nonlinear output equation) and the belt displacement.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ScoredOutputs {
    /// The output of role `chest_resultant`.
    pub chest: usize,
    /// The output of role `belt_displacement`.
    pub belt: usize,
}

impl ScoredOutputs {
    /// The outputs of `info`'s roles.
    pub fn of(info: &ModelInfo) -> Result<Self, MissingRole> {
        Ok(Self {
            chest: roles::index(info, Role::ChestResultant, ANALYSIS)?,
            belt: roles::index(info, Role::BeltDisplacement, ANALYSIS)?,
        })
    }
}

/// The window (s) of the chest errors: from the settings' `error_start` after the crash
/// window's trigger, when the estimators have converged, to the window's end.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ErrorWindow {
    pub from: f64,
    pub to: f64,
}

impl ErrorWindow {
    /// The window of `run`, starting `start` (s) after its trigger.
    pub fn of(run: &CrashResult, start: f64) -> Self {
        let window = run.window();
        Self {
            from: window.trigger + start,
            to: window.end,
        }
    }
}

/// How well one estimate follows a crash.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EstimatorScores {
    /// The RMS error of the chest's resultant acceleration over the [`ErrorWindow`] (m/s^2).
    pub chest_rms: f64,
    /// `chest_rms` relative to the peak of the unfiltered chest resultant.
    pub chest: f64,
    /// `chest_rms` relative to the peak of the crash's CFC 180 chest resultant (its criterion).
    pub chest_cfc180: f64,
    /// From when (s) the belt displacement's error stays within the settings'
    /// `belt_convergence` of its peak; `None` if it never does.
    pub belt_convergence: Option<f64>,
}

/// Scores `estimate` of `run`.
fn scores(
    estimate: &Estimate,
    run: &CrashResult,
    outputs: &ScoredOutputs,
    settings: &PipelineSettings,
) -> crate::Result<EstimatorScores> {
    let window = ErrorWindow::of(run, settings.error_start);
    let chest_rms = estimate.rms_error(outputs.chest, window.from, window.to)?;
    Ok(EstimatorScores {
        chest_rms,
        chest: chest_rms / estimate.peak(outputs.chest)?,
        chest_cfc180: chest_rms / run.chest_peak()?,
        belt_convergence: estimate.convergence_time(outputs.belt, settings.belt_convergence)?,
    })
}

/// One estimator over the controlled crash.
#[derive(Debug, Clone)]
pub struct EstimatorRun {
    /// Every output, estimated and true, at every sample.
    pub estimate: Estimate,
    pub scores: EstimatorScores,
    /// The ISO/TS 18571 rating of the chest resultant's estimate against the truth over the
    /// [`ErrorWindow`].
    pub rating: Rating,
}

/// Both estimators over the controlled crash.
#[derive(Debug, Clone)]
pub struct EstimatorRuns {
    /// The window of the chest errors and ratings.
    pub window: ErrorWindow,
    /// The peak of the unfiltered chest resultant (m/s^2), set by the spikes at the belt's
    /// slip reversals: the first normalization of the chest errors.
    pub chest_peak: f64,
    /// The peak of the CFC 180 chest resultant (m/s^2), the crash's criterion: the second.
    pub chest_peak_cfc180: f64,
    /// The paper's LTI estimator.
    pub lti: EstimatorRun,
    /// The extended Kalman filter.
    pub ekf: EstimatorRun,
}

/// Runs the estimator `kind` of `design` over `run` and scores it.
fn estimate_and_score(
    kind: EstimatorKind,
    system: &System,
    design: &EstimatorDesign,
    run: &CrashResult,
    outputs: &ScoredOutputs,
    settings: &PipelineSettings,
) -> crate::Result<(Estimate, EstimatorScores)> {
    let estimation = &settings.estimators.estimation;
    let estimate = match kind {
        EstimatorKind::Lti => run_lti_estimator(system, design, run, estimation),
        EstimatorKind::Ekf => run_ekf(system, design, run, estimation),
    }?;
    let scores = scores(&estimate, run, outputs, settings)?;
    Ok((estimate, scores))
}

/// Runs both estimators of `design` over the controlled crash `run` of `system` and scores
/// and rates them.
pub fn run_estimators(
    system: &System,
    design: &EstimatorDesign,
    run: &CrashResult,
    outputs: &ScoredOutputs,
    settings: &PipelineSettings,
) -> Result<EstimatorRuns, PipelineError> {
    let window = ErrorWindow::of(run, settings.error_start);
    let one = |kind| -> Result<EstimatorRun, PipelineError> {
        let (estimate, scores) = estimate_and_score(kind, system, design, run, outputs, settings)
            .map_err(PipelineError::at(PipelineStep::Estimator(kind)))?;
        let rating = estimate
            .rating(outputs.chest, window.from, window.to)
            .map_err(PipelineError::at(PipelineStep::Rating(kind)))?;
        Ok(EstimatorRun {
            estimate,
            scores,
            rating,
        })
    };
    let lti = one(EstimatorKind::Lti)?;
    let ekf = one(EstimatorKind::Ekf)?;
    let peaks = || -> crate::Result<(f64, f64)> {
        Ok((lti.estimate.peak(outputs.chest)?, run.chest_peak()?))
    };
    let (chest_peak, chest_peak_cfc180) = peaks().map_err(PipelineError::at(
        PipelineStep::Estimator(EstimatorKind::Lti),
    ))?;
    Ok(EstimatorRuns {
        window,
        chest_peak,
        chest_peak_cfc180,
        lti,
        ekf,
    })
}

/// The estimators' scores on the controlled crash under another pulse.
#[derive(Debug, Clone, PartialEq)]
pub struct OtherPulseScores {
    /// The pulse's label.
    pub label: String,
    pub lti: EstimatorScores,
    pub ekf: EstimatorScores,
}

/// Runs the paper's controlled crash (no actuator limits) of `system` under `pulse` and both
/// estimators of `design` over it, and scores them.
pub fn other_pulse(
    system: &System,
    design: &EstimatorDesign,
    pulse: &LabelledPulse,
    outputs: &ScoredOutputs,
    settings: &PipelineSettings,
) -> Result<OtherPulseScores, PipelineError> {
    let step = |estimator| PipelineStep::OtherPulse {
        label: pulse.label.clone(),
        estimator,
    };
    let run = run_crash(
        system,
        &pulse.pulse,
        &Restraint::paper_controller(),
        &settings.crash,
    )
    .map_err(PipelineError::at::<ClosedLoopError>(step(None)))?;
    let score = |kind| {
        estimate_and_score(kind, system, design, &run, outputs, settings)
            .map(|(_, scores)| scores)
            .map_err(PipelineError::at(step(Some(kind))))
    };
    Ok(OtherPulseScores {
        label: pulse.label.clone(),
        lti: score(EstimatorKind::Lti)?,
        ekf: score(EstimatorKind::Ekf)?,
    })
}
