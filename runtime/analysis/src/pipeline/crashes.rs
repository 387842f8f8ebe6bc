//! The pipeline's crashes (the paper's Figs. 2 and 4): the crash with the uncontrolled and
//! with the controlled restraint, each with its validity.

use std::time::{Duration, Instant};

use occupant_runtime::System;

use crate::crash::{check_validity, CrashResult, CrashSettings, Pulse, Validity, ValidityLimits};
use crate::estimate_in_loop::{run_with_paper_design, EstimatorOptions, LoopCase};

use super::error::{PipelineError, PipelineStep};

/// One crash run.
#[derive(Debug, Clone)]
pub struct CrashRun {
    /// Its name: `uncontrolled` or `controlled` (the CLI's file stems and curve labels).
    pub name: &'static str,
    /// Its restraint.
    pub case: LoopCase,
    pub result: CrashResult,
    /// Whether its results are within the model's range and plausible.
    pub validity: Validity,
    /// The wall-clock time the crash took.
    pub elapsed: Duration,
}

/// The pipeline's two crashes.
#[derive(Debug, Clone)]
pub struct Crashes {
    pub uncontrolled: CrashRun,
    pub controlled: CrashRun,
}

impl Crashes {
    /// Both, the uncontrolled first.
    pub fn both(&self) -> [&CrashRun; 2] {
        [&self.uncontrolled, &self.controlled]
    }

    /// Whether either crash's results were flagged ([`Validity`]).
    pub fn flagged(&self) -> bool {
        self.both().iter().any(|run| !run.validity.is_valid())
    }
}

/// Runs the crash `name` with the restraint `case` on `system` under `pulse`
/// ([`run_with_paper_design`]: an estimate in the loop reads the paper's estimator designed
/// and started as `estimators` say) and checks its results against `validity`.
pub fn run_named_crash(
    name: &'static str,
    case: LoopCase,
    system: &System,
    pulse: &Pulse,
    settings: &CrashSettings,
    estimators: &EstimatorOptions,
    validity: &ValidityLimits,
) -> Result<CrashRun, PipelineError> {
    let start = Instant::now();
    let result = run_with_paper_design(system, pulse, case, settings, estimators)
        .map_err(PipelineError::at(PipelineStep::Crash { name, case }))?;
    let elapsed = start.elapsed();
    Ok(CrashRun {
        name,
        case,
        validity: check_validity(&result, validity),
        result,
        elapsed,
    })
}
