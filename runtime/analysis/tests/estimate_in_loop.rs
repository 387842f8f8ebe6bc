//! The estimate in the loop on the design model and the default pulse: the sampled loop's
//! plumbing against an oracle that estimates the true state, the LTI and EKF loops' stability,
//! the actuator limits at every sample with the energy balance, and the sampled controller's
//! convergence to the continuous one.
//!
//! Run with `cargo test -p occupant-analysis --release --test estimate_in_loop -- --nocapture`
//! to see the numbers.

use std::sync::OnceLock;

use occupant_analysis::crash::{
    run_crash, run_sampled_crash, settle, ActuatorLimits, ClosedLoopError, CrashResult,
    CrashSettings, Feedback, Pulse, Restraint, SampledController, PAPER_GAIN, STOP_STIFFNESS,
};
use occupant_analysis::estimate_in_loop::{
    paper_design, run_case, Estimators, LoopCase, LoopCriteria, Reading,
};
use occupant_analysis::estimation::{EstimationSettings, Observer, SensorNoise};
use occupant_analysis::roles;
use occupant_generated::design::Design;
use occupant_runtime::linear::{EstimatorDesign, NoiseWeights};
use occupant_runtime::{forward_dynamics, Result, System, Workspace};

fn default_pulse() -> Pulse {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../model-spec/pulses/frontal_15ms.csv"
    );
    Pulse::read_csv(path).expect("the default pulse")
}

fn system() -> System<'static> {
    System::new(&Design)
}

/// The paper's estimator: the LTI model about the settled state with w = u = 0, the default
/// weights, sampled at 10 kHz.
fn design() -> &'static EstimatorDesign {
    static DESIGN: OnceLock<EstimatorDesign> = OnceLock::new();
    DESIGN.get_or_init(|| {
        paper_design(
            &system(),
            &CrashSettings::default(),
            NoiseWeights::default(),
            1e-4,
        )
        .expect("designs")
    })
}

/// The paper's estimator and the default estimation settings (20 % initial error, no noise).
fn estimators<'d>(system: &'d System<'static>) -> Estimators<'d, 'static, 'static> {
    static ESTIMATION: OnceLock<EstimationSettings> = OnceLock::new();
    Estimators {
        system,
        design: design(),
        settings: ESTIMATION.get_or_init(EstimationSettings::default),
    }
}

/// The sampled loop on the true chest acceleration at `rate` Hz.
fn sampled_truth(system: &System, pulse: &Pulse, rate: f64) -> CrashResult {
    let settings = CrashSettings::default();
    let settling = settle(system, &settings).expect("settles");
    let mut controller = SampledController {
        rate,
        feedback: Feedback::Truth,
    };
    run_sampled_crash(
        system,
        pulse,
        &Restraint::paper_controller(),
        &settings,
        settling,
        &mut controller,
    )
    .expect("the sampled loop runs")
}

/// An "estimator" that knows the true state: the recorded states of a run at its samples.
struct Oracle<'s, 'a> {
    system: &'s System<'a>,
    run: &'s CrashResult,
    ws: Workspace,
    qdd: Vec<f64>,
}

impl Observer for Oracle<'_, '_> {
    fn estimate(&mut self, t: f64, inputs: &[f64], outputs: &mut [f64]) -> Result<()> {
        let k = self
            .run
            .times()
            .iter()
            .position(|&s| s == t)
            .expect("a sample time of the run");
        let (q, qd) = (self.run.q(k), self.run.qd(k));
        forward_dynamics(self.system, &mut self.ws, t, q, qd, inputs, &mut self.qdd)?;
        let (model, p) = (self.system.model(), self.system.params());
        model.outputs(p, q, qd, &self.qdd, inputs, outputs);
        Ok(())
    }

    fn update(&mut self, _: f64, _: &[f64], _: &[f64]) -> Result<()> {
        Ok(())
    }
}

#[test]
fn an_estimator_that_knows_the_true_state_reproduces_the_ideal_sampled_loop_exactly() {
    let (system, pulse) = (system(), default_pulse());
    let ideal = sampled_truth(&system, &pulse, 1e4);
    let settings = CrashSettings::default();
    let mut oracle = Oracle {
        system: &system,
        run: &ideal,
        ws: Workspace::new(system.info()),
        qdd: vec![0.0; system.info().nq()],
    };
    let measured =
        [roles::index(system.info(), roles::Role::BeltDisplacement, "the test").unwrap()];
    let mut controller = SampledController {
        rate: 1e4,
        feedback: Feedback::Estimate {
            observer: &mut oracle,
            measured: &measured,
            noise: SensorNoise::new(&EstimationSettings::default()),
            outputs: system.info().ny(),
            chest: roles::index(system.info(), roles::Role::ChestAcceleration, "the test").unwrap(),
        },
    };
    let settling = settle(&system, &settings).unwrap();
    let through_estimator = run_sampled_crash(
        &system,
        &pulse,
        &Restraint::paper_controller(),
        &settings,
        settling,
        &mut controller,
    )
    .expect("runs");
    assert_eq!(through_estimator.len(), ideal.len());
    for k in 0..ideal.len() {
        assert_eq!(through_estimator.state(k), ideal.state(k), "sample {k}");
    }
    assert_eq!(
        through_estimator.controller_reading(),
        ideal.controller_reading()
    );
    assert_eq!(through_estimator.belt_force(), ideal.belt_force());
    // And the sampled truth reads the true value.
    assert_eq!(ideal.controller_reading(), ideal.chest_deceleration());
}

/// The RMS of the controller's reading minus the true chest deceleration over the crash,
/// relative to the reference's plateau.
fn reading_error(run: &CrashResult) -> f64 {
    let (read, truth) = (run.controller_reading(), run.chest_deceleration());
    let sum: f64 = read.iter().zip(&truth).map(|(r, z)| (r - z).powi(2)).sum();
    (sum / read.len() as f64).sqrt() / run.reference().plateau()
}

/// Both estimate loops stay stable on the default pulse, with and without the actuator limits.
/// The EKF's follows the ideal loop (its model is the plant); the paper's LTI estimator's is
/// bounded but off: linearized about the seated occupant without the seat's friction, its
/// estimate errs by about 40 % of the plateau without limits, and the controller acts on the
/// error.
#[test]
fn the_estimate_loops_are_stable_on_the_default_pulse() {
    let (system, pulse) = (system(), default_pulse());
    let settings = CrashSettings::default();
    let estimators = estimators(&system);
    for limits in [ActuatorLimits::NONE, ActuatorLimits::PRODUCTION] {
        let ideal = run_crash(&system, &pulse, &Restraint::controller(limits), &settings).unwrap();
        let ideal = LoopCriteria::of(&ideal).unwrap();
        for reading in [Reading::Ekf, Reading::Lti] {
            let case = LoopCase::Controlled { reading, limits };
            let run = run_case(&system, estimators, &pulse, case, &settings)
                .unwrap_or_else(|e| panic!("{}: {e}", case.label()));
            let criteria = LoopCriteria::of(&run).unwrap();
            let error = reading_error(&run);
            println!(
                "{}: peak {:.2} g (ideal {:.2}), a3ms {:.2} g, excursion {:.3} m (ideal {:.3}), tracking {:.1} %, estimate RMS error {:.1} % of the plateau",
                case.label(),
                criteria.peak,
                ideal.peak,
                criteria.a3ms,
                criteria.excursion,
                ideal.excursion,
                100.0 * criteria.tracking,
                100.0 * error
            );
            // Stable: the whole crash, the chest within the travel the interior leaves.
            assert!(
                criteria.peak.is_finite() && criteria.excursion < 0.45,
                "{criteria:?}"
            );
            match reading {
                Reading::Ekf => {
                    assert!((criteria.peak - ideal.peak).abs() < 0.05 * ideal.peak);
                    assert!((criteria.excursion - ideal.excursion).abs() < 0.01);
                    assert!(error < 0.05, "{error}");
                }
                _ => {
                    assert!(criteria.peak < 2.5 * ideal.peak, "{criteria:?}");
                    // Without limits the controller holds the estimate near the truth; with
                    // the car's it cannot, and the estimate runs off (by over 4 plateaus) while
                    // the limits bound the plant.
                    if limits == ActuatorLimits::NONE {
                        assert!(error < 1.0, "{error}");
                    }
                }
            }
        }
    }
}

/// A loop that the estimate destabilizes is reported as such, with the time: without the
/// seat's friction the occupant slides further than with it, the paper's LTI estimator (the
/// same design: it is linearized without the friction) loses the chest when the belt's load
/// reverses, and the unlimited controller reels in metres of webbing.
#[test]
fn a_loop_the_estimate_destabilizes_is_reported_diverged_with_the_time() {
    let (nominal, pulse) = (system(), default_pulse());
    let plant = nominal.clone().with_param("mu_seat", 0.0).unwrap();
    let settings = CrashSettings::default();
    let estimators = Estimators {
        system: &plant,
        ..estimators(&nominal)
    };
    let unlimited = LoopCase::Controlled {
        reading: Reading::Lti,
        limits: ActuatorLimits::NONE,
    };
    match run_case(&plant, estimators, &pulse, unlimited, &settings) {
        Err(error @ ClosedLoopError::Diverged { .. }) => {
            let t = error.time().expect("a divergence has its time");
            println!("{}: {error}", unlimited.label());
            assert!((0.05..0.14).contains(&t), "{t}");
            assert!(error.to_string().contains(&format!("t = {t}")), "{error}");
        }
        Ok(run) => panic!("stable after all: {:?}", LoopCriteria::of(&run)),
        Err(e) => panic!("{e}"),
    }
}

#[test]
fn actuator_limits_hold_at_every_sample_and_the_energy_balance_closes() {
    let (system, pulse) = (system(), default_pulse());
    let settings = CrashSettings::default();
    let estimators = estimators(&system);
    let limits = ActuatorLimits::PRODUCTION;
    for reading in [Reading::Truth, Reading::Lti, Reading::Ekf] {
        let case = LoopCase::Controlled { reading, limits };
        let run = run_case(&system, estimators, &pulse, case, &settings).expect("runs");
        let (times, command, payout) = (run.times(), run.command(), run.payout_since_start());
        let usage = run.actuator_usage();
        println!(
            "{reading:?}: force {:.0} N, rate {:.3e} N/s, stroke {:.4} m; fractions {:?}; energy {:.1e}",
            usage.peak_force,
            usage.peak_force_rate,
            usage.peak_stroke,
            usage.fractions(),
            run.energy_balance_error()
        );
        for k in 0..run.len() {
            assert!(command[k] <= limits.force, "{k}: {}", command[k]);
            assert!(run.belt_force()[k] <= command[k] + 1e-9);
            // The end stop gives by its compliance: the force limit over its stiffness
            // statically (6 mm), more when the spool hits it at speed.
            assert!(-payout[k] <= limits.stroke + 2.0 * limits.force / STOP_STIFFNESS);
            // Exact for the sampled controller (forward Euler of the clamped rate). For the
            // continuous one the rate between samples is the integrator's: xi carries its
            // absolute tolerance (1e-7 m/s), which the gain turns into 5e-2 N and a difference
            // over a sample into 2 x 5e-2 N / 1e-4 s = 1e3 N/s; twice that is allowed.
            if k > 0 {
                let dt = times[k] - times[k - 1];
                let slack = if reading == Reading::Truth {
                    4.0 * PAPER_GAIN * 1e-7 / dt
                } else {
                    1e-9 * limits.force_rate
                };
                let rate = (command[k] - command[k - 1]).abs() / dt;
                assert!(rate <= limits.force_rate + slack, "{k}: {rate}");
            }
        }
        assert!(run.energy_balance_error() < 1e-3);
    }
}

#[test]
fn the_sampled_controller_converges_to_the_continuous_one() {
    let (system, pulse) = (system(), default_pulse());
    let continuous = run_crash(
        &system,
        &pulse,
        &Restraint::paper_controller(),
        &CrashSettings::default(),
    )
    .unwrap();
    let reference = continuous.belt_force();
    let peak = reference.iter().copied().fold(0.0, f64::max);
    let errors: Vec<f64> = [1e4, 4e4, 1.6e5]
        .iter()
        .map(|&rate| {
            let run = sampled_truth(&system, &pulse, rate);
            let force = run.belt_force();
            let rms = (force
                .iter()
                .zip(&reference)
                .map(|(a, b)| (a - b).powi(2))
                .sum::<f64>()
                / force.len() as f64)
                .sqrt();
            println!(
                "{rate:.0} Hz: belt force RMS difference {:.1} N ({:.3} % of the peak)",
                rms,
                100.0 * rms / peak
            );
            rms / peak
        })
        .collect();
    // First order in the period: a quarter of the period, about a quarter of the difference.
    assert!(errors[1] < 0.5 * errors[0], "{errors:?}");
    assert!(errors[2] < 0.5 * errors[1], "{errors:?}");
    assert!(errors[2] < 0.01, "{errors:?}");
}

/// The bridge of an estimator designed on another model than the plant
/// (`occupant_analysis::cross_model`), from a model to itself, is the identity (every input
/// read once with factor 1, no offset, the design's own measured output), and the EKF loop
/// behind it is the EKF loop without it, sample for sample: the bridge adds nothing but the
/// mapping.
#[test]
fn the_bridge_from_a_model_to_itself_changes_nothing() {
    use occupant_analysis::cross_model::{Bridge, BridgedObserver};
    use occupant_analysis::estimation::{ekf_observer, initial_estimate};
    let (system, pulse) = (system(), default_pulse());
    let settings = CrashSettings::default();
    let settling = settle(&system, &settings).unwrap();
    let bridge = Bridge::new(&system, &settling, &system, &settling).unwrap();
    let info = system.info();
    let identity: Vec<(usize, f64)> = (0..info.nu()).map(|i| (i, 1.0)).collect();
    assert_eq!(bridge.inputs, identity);
    assert_eq!(bridge.offsets, vec![0.0; bridge.measured.len()]);
    assert_eq!(bridge.measured, design().model.channels.y);

    let case = LoopCase::Controlled {
        reading: Reading::Ekf,
        limits: ActuatorLimits::NONE,
    };
    let plain = run_case(&system, estimators(&system), &pulse, case, &settings).unwrap();
    let x_true = settling.state();
    let estimation = EstimationSettings::default();
    let x0 = initial_estimate(&x_true, &design().model.x_star, &estimation);
    let mut ekf = ekf_observer(&system, design(), x0, &x_true, &estimation);
    let mut bridged = BridgedObserver::new(&mut ekf, &bridge);
    let chest = roles::index(info, roles::Role::ChestAcceleration, "the test").unwrap();
    let mut controller = SampledController {
        rate: 1e4,
        feedback: Feedback::Estimate {
            observer: &mut bridged,
            measured: &bridge.measured,
            noise: SensorNoise::new(&estimation),
            outputs: info.ny(),
            chest,
        },
    };
    let through = run_sampled_crash(
        &system,
        &pulse,
        &Restraint::controller(ActuatorLimits::NONE),
        &settings,
        settle(&system, &settings).unwrap(),
        &mut controller,
    )
    .unwrap();
    assert_eq!(through.controller_reading(), plain.controller_reading());
    assert_eq!(through.len(), plain.len());
    for k in 0..plain.len() {
        assert_eq!(through.state(k), plain.state(k), "sample {k}");
    }
}
