//! The pipeline's error: the step that failed and the analysis error, its message prefixed
//! with the step where the error alone would not say which run it was.

use std::fmt;

use crate::estimate_in_loop::LoopCase;
use crate::estimation::EstimatorKind;
use crate::AnalysisError;

/// A step of the pipeline.
#[derive(Debug, Clone, PartialEq)]
pub enum PipelineStep {
    /// One of the two crashes, by name (`uncontrolled`, `controlled`), with its restraint.
    Crash { name: &'static str, case: LoopCase },
    /// Finding the outputs of the model's roles that the pipeline reads.
    Roles,
    /// The linearization scan.
    Scan,
    /// The frequency responses, the open loop's margins and the closed loop's eigenvalues.
    Frequency,
    /// The observability tests.
    Observability,
    /// The Kalman design on the selected model.
    Design,
    /// An estimator over the controlled crash, or its scores.
    Estimator(EstimatorKind),
    /// The ISO/TS 18571 rating of an estimator's chest estimate.
    Rating(EstimatorKind),
    /// The controlled crash under one of the other pulses (by label), or an estimator over it.
    OtherPulse {
        label: String,
        estimator: Option<EstimatorKind>,
    },
}

/// A failed step of the pipeline and why (the analysis error boxed, so that the pipeline's
/// `Result`s stay small).
#[derive(Debug)]
pub struct PipelineError {
    pub step: PipelineStep,
    pub source: Box<AnalysisError>,
}

impl PipelineError {
    /// A function that wraps an error of `step`, for `map_err`.
    pub(crate) fn at<E: Into<AnalysisError>>(step: PipelineStep) -> impl FnOnce(E) -> Self {
        move |error| Self {
            step,
            source: Box::new(error.into()),
        }
    }
}

impl fmt::Display for PipelineError {
    /// The source's message, after the run it is about for a crash, a rating or another pulse.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let source = &self.source;
        match &self.step {
            PipelineStep::Crash { name, case } => {
                write!(f, "{name} crash ({}): {source}", case.label())
            }
            PipelineStep::Rating(kind) => write!(
                f,
                "the ISO/TS 18571 rating of the {} estimate: {source}",
                kind.label()
            ),
            PipelineStep::OtherPulse {
                label,
                estimator: None,
            } => write!(f, "controlled crash under {label}: {source}"),
            PipelineStep::OtherPulse { label, .. } => write!(f, "{label}: {source}"),
            _ => write!(f, "{source}"),
        }
    }
}

impl std::error::Error for PipelineError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        Some(self.source.as_ref())
    }
}
