//! The estimate in the loop, what the paper is for: the controlled crash with the controller
//! reading the true chest acceleration (the ideal loop) or the estimate of the LTI estimator or
//! the EKF from the measured belt displacement, with and without the actuator limits of a car,
//! against the locked retractor with and without a load limiter; on one scenario or over the
//! robustness scenarios (pulses x occupant sizes).
//!
//! The estimators are designed once, on the nominal model (as a car's would be: it does not
//! know the occupant), and run on the scenario's plant; the estimate starts at
//! x* + (1 ± e)(x(t0) - x*) of the plant's settled state (see
//! [`initial_estimate`]).

use occupant_runtime::linear::{design_estimator, Drift, EstimatorDesign, NoiseWeights};
use occupant_runtime::{System, Workspace};

use crate::at_rest::linearize_at_rest;
use crate::crash::{
    check_validity, run_crash, run_sampled_crash, settle, to_g, ActuatorLimits, ActuatorUsage,
    ClosedLoopError, CrashResult, CrashSettings, Feedback, Pulse, Restraint, SampledController,
    Validity, ValidityLimits, TRACKING_START, TYPICAL_LOAD_LIMIT,
};
use crate::cross_model::{Bridge, BridgedObserver};
use crate::estimation::{
    ekf_observer, initial_estimate, EstimationSettings, LtiObserver, Observer, SensorNoise,
};
use crate::identification::{parallel_map, scale_occupant, Scenario, PERCENTILES};

/// What the controller reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reading {
    /// The true chest acceleration, continuously: the paper's loop.
    Truth,
    /// The true chest acceleration sampled at the estimators' rate, the force held between
    /// samples: the loop a real-time controller runs if it could measure the chest, and the
    /// reference the estimate loops are compared with sample for sample (an FMU user's loop).
    SampledTruth,
    /// The paper's LTI estimator's estimate, sampled at its design rate.
    Lti,
    /// The extended Kalman filter's estimate, sampled at the design rate.
    Ekf,
}

impl Reading {
    /// Its name in tables and options.
    pub fn label(self) -> &'static str {
        match self {
            Self::Truth => "ideal (true a_chest)",
            Self::SampledTruth => "ideal, sampled (true a_chest)",
            Self::Lti => "LTI estimate",
            Self::Ekf => "EKF estimate",
        }
    }
}

/// One restraint of the comparison.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LoopCase {
    /// The paper's controller reading `reading` on an actuator with `limits`.
    Controlled {
        reading: Reading,
        limits: ActuatorLimits,
    },
    /// The locked retractor, with a load limiter at the given force (N) or without.
    Locked { load_limit: Option<f64> },
}

impl LoopCase {
    /// The cases of the comparison: the three readings without and with
    /// [`ActuatorLimits::PRODUCTION`], the locked retractor, and with a
    /// [`TYPICAL_LOAD_LIMIT`] load limiter.
    pub fn comparison() -> Vec<Self> {
        let mut cases = Vec::new();
        for limits in [ActuatorLimits::NONE, ActuatorLimits::PRODUCTION] {
            for reading in [Reading::Truth, Reading::Lti, Reading::Ekf] {
                cases.push(Self::Controlled { reading, limits });
            }
        }
        cases.push(Self::Locked { load_limit: None });
        cases.push(Self::Locked {
            load_limit: Some(TYPICAL_LOAD_LIMIT),
        });
        cases
    }

    /// What the controller reads (the truth for a locked retractor, which reads nothing).
    pub fn reading(&self) -> Reading {
        match *self {
            Self::Controlled { reading, .. } => reading,
            Self::Locked { .. } => Reading::Truth,
        }
    }

    /// Its belt-force law.
    pub fn restraint(&self) -> Restraint {
        match *self {
            Self::Controlled { limits, .. } => Restraint::controller(limits),
            Self::Locked { load_limit } => {
                load_limit.map_or_else(Restraint::locked, Restraint::load_limited)
            }
        }
    }

    /// Its name in tables.
    pub fn label(&self) -> String {
        match *self {
            Self::Controlled { reading, limits } => {
                let actuator = if limits == ActuatorLimits::NONE {
                    "no limits"
                } else {
                    "car actuator"
                };
                format!("{}, {actuator}", reading.label())
            }
            Self::Locked { load_limit: None } => "locked retractor".to_owned(),
            Self::Locked {
                load_limit: Some(limit),
            } => format!("load limiter {:.0} kN", limit / 1e3),
        }
    }
}

/// The estimator design the loops read and the system it was designed on (the nominal
/// model), with how the estimate starts and what the sensor adds.
#[derive(Clone, Copy)]
pub struct Estimators<'d, 's, 'a> {
    pub system: &'d System<'a>,
    pub design: &'d EstimatorDesign,
    pub settings: &'s EstimationSettings,
}

/// The paper's estimator for `system`: its LTI model about the settled state of `settings`
/// with w = u = 0 (tau = 0, the operating point the pipeline's scan selects on the design
/// model; without the contacts' friction, see [`at_rest`](crate::at_rest)), the Kalman gain
/// for `weights`, sampled at `step` s.
pub fn paper_design(
    system: &System,
    settings: &CrashSettings,
    weights: NoiseWeights,
    step: f64,
) -> crate::Result<EstimatorDesign> {
    let info = system.info();
    let settling = settle(system, settings)?;
    let channels = crate::roles::linear_channels(info, "the estimator design")?;
    let mut ws = Workspace::new(info);
    let model = linearize_at_rest(system, &mut ws, &channels, 0.0, &settling.q)?;
    Ok(design_estimator(&model, weights, Drift::Dropped, step)?)
}

/// How the estimators of a loop are designed and started: the Kalman weights, and the
/// initial error, seed and sensor noise.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EstimatorOptions {
    /// The Kalman design's weights (default [`NoiseWeights::default`]).
    pub weights: NoiseWeights,
    /// How the estimate starts and what the sensor adds (default
    /// [`EstimationSettings::default`]: 20 % initial error, seed 1, no noise).
    pub estimation: EstimationSettings,
}

/// Runs `case` on `system` under `pulse` on its own: an estimate in the loop reads the
/// paper's estimator for `system` ([`paper_design`] with the options' weights, sampled at the
/// crash's output interval), started as the options say; the ideal loops (continuous and
/// sampled at the crash's output interval) and the locked retractor need none.
pub fn run_with_paper_design(
    system: &System,
    pulse: &Pulse,
    case: LoopCase,
    settings: &CrashSettings,
    options: &EstimatorOptions,
) -> crate::Result<CrashResult> {
    match case.reading() {
        Reading::Truth => return Ok(run_crash(system, pulse, &case.restraint(), settings)?),
        Reading::SampledTruth => {
            let rate = 1.0 / settings.output_interval;
            return Ok(run_sampled_truth(
                system,
                pulse,
                &case.restraint(),
                settings,
                rate,
            )?);
        }
        Reading::Lti | Reading::Ekf => {}
    }
    let design = paper_design(system, settings, options.weights, settings.output_interval)?;
    let estimators = Estimators {
        system,
        design: &design,
        settings: &options.estimation,
    };
    Ok(run_case(system, estimators, pulse, case, settings)?)
}

/// Runs `case` on `plant` under `pulse`: the continuous crash for the ideal loop and the
/// locked retractor, the sampled loop at the design's rate for an estimate and for the sampled
/// ideal loop.
pub fn run_case(
    plant: &System,
    estimators: Estimators,
    pulse: &Pulse,
    case: LoopCase,
    settings: &CrashSettings,
) -> Result<CrashResult, ClosedLoopError> {
    let (reading, restraint) = (case.reading(), case.restraint());
    let Estimators {
        system,
        design,
        settings: estimation,
    } = estimators;
    match reading {
        Reading::Truth => return run_crash(plant, pulse, &restraint, settings),
        Reading::SampledTruth => {
            let rate = 1.0 / design.sampled.step;
            return run_sampled_truth(plant, pulse, &restraint, settings, rate);
        }
        Reading::Lti | Reading::Ekf => {}
    }
    let settling = settle(plant, settings)?;
    // The observer's model's own settled state when it is not the plant's model (the car knows
    // its model, not the occupant), and a bridge to the plant's inputs and measurements.
    let other_model = system.info().name != plant.info().name;
    let (x_true, bridge) = if other_model {
        let own = settle(system, settings)?;
        let bridge =
            Bridge::new(plant, &settling, system, &own).map_err(ClosedLoopError::MissingRole)?;
        (own.state(), Some(bridge))
    } else {
        (settling.state(), None)
    };
    let x0 = initial_estimate(&x_true, &design.model.x_star, estimation);
    let mut lti;
    let mut ekf;
    let observer: &mut dyn Observer = if reading == Reading::Lti {
        lti = LtiObserver::new(system, design, &x0);
        &mut lti
    } else {
        ekf = ekf_observer(system, design, x0, &x_true, estimation);
        &mut ekf
    };
    let mut bridged;
    let (observer, measured): (&mut dyn Observer, &[usize]) = match &bridge {
        Some(bridge) => {
            bridged = BridgedObserver::new(observer, bridge);
            (&mut bridged, &bridge.measured)
        }
        None => (observer, &design.model.channels.y),
    };
    let mut controller = SampledController {
        rate: 1.0 / design.sampled.step,
        feedback: Feedback::Estimate {
            observer,
            measured,
            noise: SensorNoise::new(estimation),
            outputs: system.info().ny(),
            chest: design.model.channels.z[0],
        },
    };
    run_sampled_crash(
        plant,
        pulse,
        &restraint,
        settings,
        settling,
        &mut controller,
    )
}

/// The sampled ideal loop: `restraint` (the controller) reading the true chest deceleration at
/// `rate` (Hz), from the settled state.
fn run_sampled_truth(
    plant: &System,
    pulse: &Pulse,
    restraint: &Restraint,
    settings: &CrashSettings,
    rate: f64,
) -> Result<CrashResult, ClosedLoopError> {
    let settling = settle(plant, settings)?;
    let mut controller = SampledController {
        rate,
        feedback: Feedback::Truth,
    };
    run_sampled_crash(plant, pulse, restraint, settings, settling, &mut controller)
}

/// The criteria of one run (accelerations in g after CFC 180, forces in N), and whether they
/// can be acted on.
#[derive(Debug, Clone, PartialEq)]
pub struct LoopCriteria {
    /// Peak of the CFC 180 chest resultant (g).
    pub peak: f64,
    /// Cumulative a3ms of the CFC 180 chest resultant (g).
    pub a3ms: f64,
    /// The chest's forward excursion relative to the vehicle (m).
    pub excursion: f64,
    /// Peak of the belt force u at the retractor (the actuator's input, not a span's tension)
    /// after CFC 60 (N).
    pub peak_belt_force: f64,
    /// RMS of z - a_ref after [`TRACKING_START`], relative to the plateau.
    pub tracking: f64,
    /// How close the run came to its actuator's limits.
    pub usage: ActuatorUsage,
    /// The energy balance's largest residual relative to the run's energy scale.
    pub energy_error: f64,
    /// The run's flags against [`ValidityLimits::default`] (as the crash checks its runs): a
    /// loop the estimate drives out of the model's range is reported with its figures marked.
    pub validity: Validity,
}

impl LoopCriteria {
    /// The criteria of `run`, and its validity.
    pub fn of(run: &CrashResult) -> Result<Self, ClosedLoopError> {
        Ok(Self {
            peak: to_g(run.chest_peak()?),
            a3ms: to_g(run.chest_a3ms_cumulative()?),
            excursion: run.chest_excursion()?,
            peak_belt_force: run.belt_force_cfc60()?.iter().copied().fold(0.0, f64::max),
            tracking: run.tracking_error(TRACKING_START),
            usage: run.actuator_usage(),
            energy_error: run.energy_balance_error(),
            validity: check_validity(run, &ValidityLimits::default()),
        })
    }
}

/// Why a run of the comparison failed: the message, and the time for a loop that diverged or
/// whose estimator failed (a loop the estimate destabilizes).
#[derive(Debug, Clone, PartialEq)]
pub struct LoopFailure {
    /// When (s), if the run failed during the crash.
    pub time: Option<f64>,
    pub message: String,
}

impl LoopFailure {
    fn of(error: &dyn std::fmt::Display, time: Option<f64>) -> Self {
        Self {
            time,
            message: error.to_string(),
        }
    }
}

/// A run that failed: its message, and its time for a loop that diverged.
impl From<ClosedLoopError> for LoopFailure {
    fn from(error: ClosedLoopError) -> Self {
        Self::of(&error, error.time())
    }
}

/// The failed run's message, which already says when for a loop that diverged.
impl std::fmt::Display for LoopFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for LoopFailure {}

/// One scenario of the comparison: each case's criteria, or why the run failed.
#[derive(Debug, Clone)]
pub struct ScenarioOutcome {
    pub scenario: Scenario,
    pub cases: Vec<(LoopCase, Result<LoopCriteria, LoopFailure>)>,
}

/// Runs every case on every scenario (the plant's occupant scaled to the scenario's size), in
/// parallel on `threads` (0: one per core).
pub fn compare_loops(
    plant: &System,
    estimators: Estimators,
    scenarios: &[Scenario],
    cases: &[LoopCase],
    settings: &CrashSettings,
    threads: usize,
) -> Vec<ScenarioOutcome> {
    let jobs: Vec<(usize, LoopCase)> = (0..scenarios.len())
        .flat_map(|s| cases.iter().map(move |&c| (s, c)))
        .collect();
    let results = parallel_map(&jobs, threads, |&(s, case)| {
        let scenario = &scenarios[s];
        scale_occupant(plant, &scenario.occupant)
            .map_err(|e| LoopFailure::of(&e, None))
            .and_then(|plant| {
                run_case(&plant, estimators, &scenario.pulse, case, settings)
                    .and_then(|run| LoopCriteria::of(&run))
                    .map_err(LoopFailure::from)
            })
    });
    let mut results = results.into_iter();
    scenarios
        .iter()
        .map(|scenario| ScenarioOutcome {
            scenario: scenario.clone(),
            cases: cases
                .iter()
                .map(|&case| (case, results.next().expect("one result per job")))
                .collect(),
        })
        .collect()
}

/// The comparison on one crash: every case of [`LoopCase::comparison`] on the crash's pulse
/// with the nominal occupant and over the scenarios, and the loops with the car's actuator on
/// the crash's pulse as recorded runs.
#[derive(Debug, Clone)]
pub struct LoopComparison {
    /// One outcome per scenario; the first is the crash's pulse with the nominal occupant
    /// (the 50th percentile male, [`PERCENTILES`]`[1]`).
    pub outcomes: Vec<ScenarioOutcome>,
    /// The controlled loop reading each of [`Reading::Truth`], [`Reading::Lti`] and
    /// [`Reading::Ekf`] with [`ActuatorLimits::PRODUCTION`] on the crash's pulse and the plant
    /// as given: the recorded run, or why it failed.
    pub car_actuator_runs: Vec<(LoopCase, Result<CrashResult, LoopFailure>)>,
}

/// Compares the loops on the crash `pulse` (labelled `pulse_label`) and over `scenarios`: the
/// crash's scenario (its pulse, the nominal occupant) first, then every scenario but one of
/// the same label and occupant, each with every case of [`LoopCase::comparison`] (in parallel
/// on `threads`, 0: one per core, see [`compare_loops`]); then the car actuator's loops on the
/// crash's pulse, recorded.
pub fn compare_on_crash(
    plant: &System,
    estimators: Estimators,
    pulse_label: &str,
    pulse: &Pulse,
    scenarios: &[Scenario],
    settings: &CrashSettings,
    threads: usize,
) -> LoopComparison {
    let nominal = PERCENTILES[1];
    let mut all = vec![Scenario {
        pulse_label: pulse_label.to_owned(),
        pulse: pulse.clone(),
        occupant: nominal,
    }];
    all.extend(
        scenarios
            .iter()
            .filter(|s| !(s.pulse_label == pulse_label && s.occupant == nominal))
            .cloned(),
    );
    let outcomes = compare_loops(
        plant,
        estimators,
        &all,
        &LoopCase::comparison(),
        settings,
        threads,
    );
    let car_actuator_runs = [Reading::Truth, Reading::Lti, Reading::Ekf]
        .into_iter()
        .map(|reading| {
            let case = LoopCase::Controlled {
                reading,
                limits: ActuatorLimits::PRODUCTION,
            };
            let run = run_case(plant, estimators, pulse, case, settings).map_err(LoopFailure::from);
            (case, run)
        })
        .collect();
    LoopComparison {
        outcomes,
        car_actuator_runs,
    }
}
