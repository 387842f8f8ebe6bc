//! The paper's pipeline on one model and pulse, as data (what the CLI's default command
//! renders): the crash without and with control (Figs. 2 and 4), the linearization scan over
//! tau_k and its selected point, the selected LTI model's Bode diagrams, open-loop margins and
//! closed loop (Figs. 7 and 8), observability, the Kalman design, the LTI estimator and the
//! EKF over the controlled crash with their errors and ISO/TS 18571 ratings (Fig. 10), the same
//! design over crashes under other pulses, and the estimate in the loop over the scenarios.
//!
//! Everything is read through the model's roles (the belt force, the pulse, the chest, the
//! belt displacement): a model that lacks one is refused with the role and the spec's file.
//! [`PipelineSettings::default`] is the paper's pipeline as the CLI runs it.

mod crashes;
mod error;
mod estimators;
mod frequency;
mod observability;
mod settings;

pub use crashes::{run_named_crash, CrashRun, Crashes};
pub use error::{PipelineError, PipelineStep};
pub use estimators::{
    other_pulse, run_estimators, ErrorWindow, EstimatorRun, EstimatorRuns, EstimatorScores,
    OtherPulseScores, ScoredOutputs,
};
pub use frequency::{
    frequency_analysis, Bode, Channel, ClosedLoopSpectrum, FrequencyAnalysis, CHANNELS,
    ORIGIN_TOLERANCE,
};
pub use observability::{observability, Observability};
pub use settings::{FrequencyGrid, ObservabilitySettings, PipelineSettings, OTHER_PULSES};

use occupant_runtime::linear::{design_estimator, EstimatorDesign, LinearModel};
use occupant_runtime::System;

use crate::crash::{ClosedLoopError, LabelledPulse};
use crate::estimate_in_loop::{compare_on_crash, Estimators, LoopComparison};
use crate::roles::{self, MissingRole};
use crate::scan::{scan_operating_points, LinearizationScan};

/// What needs the model's roles here, in messages.
const ANALYSIS: &str = "the pipeline";

/// Everything the pipeline computed.
#[derive(Debug, Clone)]
pub struct PipelineResult {
    /// The crash without and with control.
    pub crashes: Crashes,
    /// The outputs the estimators are scored on.
    pub outputs: ScoredOutputs,
    /// The LTI models about the operating times of the controlled crash; the selected one
    /// ([`LinearizationScan::best`], see [`PipelineResult::model`]) is the best detectable, and
    /// [`LinearizationScan::undetectable`] those skipped.
    pub scan: LinearizationScan,
    /// The selected model in frequency.
    pub frequency: FrequencyAnalysis,
    /// The selected model's observability over the controlled crash.
    pub observability: Observability,
    /// The Kalman design on the selected model (its gains, covariance, weights and sampled
    /// estimator), sampled at the controlled crash's recording step.
    pub design: EstimatorDesign,
    /// The LTI estimator and the EKF over the controlled crash.
    pub estimators: EstimatorRuns,
    /// The same design over the controlled crash under each of the settings' other pulses.
    pub other_pulses: Vec<OtherPulseScores>,
    /// The estimate in the loop, on the crash's pulse and over the settings' scenarios.
    pub estimate_in_loop: LoopComparison,
}

impl PipelineResult {
    /// The selected LTI model.
    pub fn model(&self) -> &LinearModel {
        &self.scan.best().model
    }
}

/// Runs the pipeline on `system` under `pulse` as `settings` say.
pub fn run_pipeline(
    system: &System,
    pulse: &LabelledPulse,
    settings: &PipelineSettings,
) -> Result<PipelineResult, PipelineError> {
    let crash = |name, case| {
        run_named_crash(
            name,
            case,
            system,
            &pulse.pulse,
            &settings.crash,
            &settings.estimators,
            &settings.validity,
        )
    };
    let crashes = Crashes {
        uncontrolled: crash("uncontrolled", settings.uncontrolled)?,
        controlled: crash("controlled", settings.controlled)?,
    };
    let controlled = &crashes.controlled.result;
    let info = system.info();
    let roles = || -> Result<_, MissingRole> {
        Ok((
            roles::linear_channels(info, ANALYSIS)?,
            ScoredOutputs::of(info)?,
        ))
    };
    let (channels, outputs) = roles().map_err(|missing| {
        PipelineError::at(PipelineStep::Roles)(ClosedLoopError::MissingRole(missing))
    })?;
    let scan = scan_operating_points(system, controlled, &channels, &settings.operating_times)
        .map_err(PipelineError::at(PipelineStep::Scan))?;
    let model = &scan.best().model;
    let frequency = frequency_analysis(model, &settings.frequencies)
        .map_err(PipelineError::at(PipelineStep::Frequency))?;
    let observability = observability(model, controlled, &settings.observability)
        .map_err(PipelineError::at(PipelineStep::Observability))?;
    let step = controlled.times()[1] - controlled.times()[0];
    let design = design_estimator(model, settings.estimators.weights, settings.drift, step)
        .map_err(PipelineError::at(PipelineStep::Design))?;
    let estimators = run_estimators(system, &design, controlled, &outputs, settings)?;
    let other_pulses = settings
        .other_pulses
        .iter()
        .map(|other| other_pulse(system, &design, other, &outputs, settings))
        .collect::<Result<_, _>>()?;
    let estimate_in_loop = compare_on_crash(
        system,
        Estimators {
            system,
            design: &design,
            settings: &settings.estimators.estimation,
        },
        &pulse.label,
        &pulse.pulse,
        &settings.loop_scenarios,
        &settings.crash,
        settings.threads,
    );
    Ok(PipelineResult {
        crashes,
        outputs,
        scan,
        frequency,
        observability,
        design,
        estimators,
        other_pulses,
        estimate_in_loop,
    })
}
