//! What the pipeline runs and how: the crashes, the scan's operating times, the Bode grid, the
//! observability Gramian, the Kalman design, the estimators' error window, the other pulses
//! and the scenarios of the estimate in the loop. Every default is the paper's, or the CLI's
//! where the paper gives none.

use occupant_runtime::linear::Drift;

use crate::crash::{ActuatorLimits, CrashSettings, LabelledPulse, PulseShape, ValidityLimits};
use crate::estimate_in_loop::{EstimatorOptions, LoopCase, Reading};
use crate::identification::{robustness_scenarios, Scenario, ROBUSTNESS_PULSES};
use crate::scan::{paper_operating_times, DETECTABILITY_TOLERANCE};

/// The other pulses the estimators run on, their design unchanged: three of the
/// [`ROBUSTNESS_PULSES`], a 15 m/s half-sine of 100 ms, a 12 m/s haversine of 120 ms and an
/// 18 m/s trapezoid of 120 ms (20 ms rise and fall).
pub const OTHER_PULSES: [PulseShape; 3] = [
    ROBUSTNESS_PULSES[1],
    ROBUSTNESS_PULSES[2],
    ROBUSTNESS_PULSES[5],
];

/// The frequencies of the Bode diagrams: `count` points spaced logarithmically from `from` to
/// `to` (Hz), both included.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrequencyGrid {
    pub from: f64,
    pub to: f64,
    pub count: usize,
}

impl Default for FrequencyGrid {
    /// 1000 points from 0.1 Hz to 10 kHz.
    fn default() -> Self {
        Self {
            from: 0.1,
            to: 1e4,
            count: 1000,
        }
    }
}

/// How observability is judged.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObservabilitySettings {
    /// The finite-horizon Gramian sums the system sampled at T / 2^`doublings` (T the
    /// controlled crash's duration; default 12: T / 4096).
    pub doublings: u32,
    /// The fraction of the largest square root of the Gramian's eigenvalues that a dominant one
    /// reaches (default 0.01).
    pub dominant_threshold: f64,
    /// The PBH test's relative rank tolerance (default [`DETECTABILITY_TOLERANCE`], 1e-9, the
    /// scan's).
    pub pbh_tolerance: f64,
}

impl Default for ObservabilitySettings {
    /// T / 4096, 1 % of the largest, the scan's PBH tolerance.
    fn default() -> Self {
        Self {
            doublings: 12,
            dominant_threshold: 0.01,
            pbh_tolerance: DETECTABILITY_TOLERANCE,
        }
    }
}

/// The pipeline's settings; [`Default`] gives the paper's pipeline as the CLI's default
/// `pipeline` runs it (every field's default in its documentation).
#[derive(Debug, Clone)]
pub struct PipelineSettings {
    /// How the crashes are run (default [`CrashSettings::default`]). Its `output_interval`
    /// ([`DEFAULT_OUTPUT_INTERVAL`](crate::crash::DEFAULT_OUTPUT_INTERVAL), 1e-4 s) is also the estimators' sampling step: they are
    /// designed at the controlled crash's recording step and run over its samples.
    pub crash: CrashSettings,
    /// The restraint of the uncontrolled crash (default: the locked retractor, no load
    /// limiter).
    pub uncontrolled: LoopCase,
    /// The restraint of the controlled crash, the one linearized and estimated (default: the
    /// paper's controller on the true chest acceleration, no actuator limits).
    pub controlled: LoopCase,
    /// What makes a crash's results valid (default [`ValidityLimits::default`]).
    pub validity: ValidityLimits,
    /// The operating times tau_k of the linearization scan (s, sample times of the controlled
    /// crash; default [`paper_operating_times`]: 0 to 140 ms every 10 ms).
    pub operating_times: Vec<f64>,
    /// The Bode diagrams' frequencies (default [`FrequencyGrid::default`]).
    pub frequencies: FrequencyGrid,
    /// The observability tests (default [`ObservabilitySettings::default`]).
    pub observability: ObservabilitySettings,
    /// The Kalman weights and how the estimators start (default
    /// [`EstimatorOptions::default`]); also those of a controlled crash that reads an
    /// estimate.
    pub estimators: EstimatorOptions,
    /// Whether the Kalman design on the scan's selected model keeps the drift f(x*, 0, 0)
    /// (default [`Drift::Dropped`], the paper's form (3)).
    pub drift: Drift,
    /// The chest errors are taken from this long (s) after the crash window's trigger, when
    /// the estimators have converged, to the window's end (default 0.020).
    pub error_start: f64,
    /// The belt displacement's error counts as converged once it stays within this fraction of
    /// the displacement's peak (default 0.01).
    pub belt_convergence: f64,
    /// The other pulses the estimators run on, their design unchanged (default
    /// [`OTHER_PULSES`]).
    pub other_pulses: Vec<LabelledPulse>,
    /// The scenarios of the estimate in the loop besides the crash's own (default
    /// [`robustness_scenarios`]: the bundled default pulse and six others, three occupant
    /// sizes each).
    pub loop_scenarios: Vec<Scenario>,
    /// Threads of the estimate in the loop's comparison (default 0: one per core).
    pub threads: usize,
}

impl Default for PipelineSettings {
    /// The paper's pipeline; see each field.
    fn default() -> Self {
        let pulses = "the bundled and the built-in pulses are valid";
        Self {
            crash: CrashSettings::default(),
            uncontrolled: LoopCase::Locked { load_limit: None },
            controlled: LoopCase::Controlled {
                reading: Reading::Truth,
                limits: ActuatorLimits::NONE,
            },
            validity: ValidityLimits::default(),
            operating_times: paper_operating_times(),
            frequencies: FrequencyGrid::default(),
            observability: ObservabilitySettings::default(),
            estimators: EstimatorOptions::default(),
            drift: Drift::Dropped,
            error_start: 0.020,
            belt_convergence: 0.01,
            other_pulses: OTHER_PULSES
                .into_iter()
                .map(|shape| LabelledPulse::of(shape).expect(pulses))
                .collect(),
            loop_scenarios: robustness_scenarios().expect(pulses),
            threads: 0,
        }
    }
}
