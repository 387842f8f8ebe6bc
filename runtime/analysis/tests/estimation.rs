//! The estimators about an operating point of the controlled crash, against independent
//! oracles: convergence on the linear model itself, the real-time step against the sampled
//! design with the nonlinear outputs, the paper's accuracy claims on the nonlinear design model,
//! and the linear simulation from the operating point. The LTI model's own oracles (finite
//! differences, closed forms, the PBH test) are in `occupant-runtime`'s `tests/linear.rs`.
//!
//! The controlled default crash is run once and shared; slow in debug builds (a few seconds).

use std::path::PathBuf;
use std::sync::OnceLock;

use nalgebra::{DMatrix, DVector};
use occupant_analysis::crash::{run_crash, CrashResult, CrashSettings, Pulse, Restraint};
use occupant_analysis::estimation::{run_ekf, run_lti_estimator, Estimate, EstimationSettings};
use occupant_analysis::scan::{sample_at, scan_operating_points};
use occupant_generated::design::Design;
use occupant_runtime::estimation::SplitMix64;
use occupant_runtime::linear::{
    design_estimator, linearize, simulate_linear, zero_order_hold, Drift, LinearChannels,
    LinearModel, NoiseWeights,
};
use occupant_runtime::{forward_dynamics, System, Workspace};

fn system() -> System<'static> {
    System::new(&Design)
}

/// The paper's channels, with the chest's resultant as a second z.
fn channels() -> LinearChannels {
    let mut channels =
        occupant_analysis::roles::linear_channels(system().info(), "a test").unwrap();
    channels
        .z
        .push(system().info().roles.chest_resultant.unwrap());
    channels
}

/// The outputs the estimators are scored on: the chest's resultant, the belt displacement.
fn scored() -> (usize, usize) {
    let roles = system().info().roles;
    (
        roles.chest_resultant.unwrap(),
        roles.belt_displacement.unwrap(),
    )
}

/// The paper's controlled crash of `system` on the default pulse.
fn controlled_crash_of(system: &System) -> CrashResult {
    let pulse = Pulse::read_csv(
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../model-spec/pulses/frontal_15ms.csv"),
    )
    .unwrap();
    run_crash(
        system,
        &pulse,
        &Restraint::paper_controller(),
        &CrashSettings::default(),
    )
    .unwrap()
}

fn controlled_crash() -> &'static CrashResult {
    static RUN: OnceLock<CrashResult> = OnceLock::new();
    RUN.get_or_init(|| controlled_crash_of(&system()))
}

/// The paper's LTI model about [q(tau); 0] of the controlled crash.
fn paper_model(tau: f64) -> LinearModel {
    let run = controlled_crash();
    let k = sample_at(run, tau).unwrap();
    let system = system();
    let nq = system.info().nq();
    let mut ws = Workspace::new(system.info());
    linearize(
        &system,
        &mut ws,
        &channels(),
        tau,
        run.q(k),
        &vec![0.0; nq],
        &[0.0, 0.0],
    )
    .unwrap()
}

/// [qd; qdd] and all outputs at x = [q; qd] under model inputs `inputs`.
fn nonlinear(system: &System, x: &[f64], inputs: &[f64]) -> (DVector<f64>, DVector<f64>) {
    let info = system.info();
    let nq = info.nq();
    let (q, qd) = x.split_at(nq);
    let mut ws = Workspace::new(info);
    let mut qdd = vec![0.0; nq];
    forward_dynamics(system, &mut ws, 0.0, q, qd, inputs, &mut qdd).unwrap();
    let mut y = vec![0.0; info.ny()];
    system
        .model()
        .outputs(system.params(), q, qd, &qdd, inputs, &mut y);
    (
        DVector::from_iterator(2 * nq, qd.iter().chain(&qdd).copied()),
        DVector::from_vec(y),
    )
}

/// The final estimation error, after `duration` s, of the sampled estimator (step `step`)
/// on the LTI model itself as the plant, simulated exactly with inputs changing every 1e-4 s.
fn linear_plant_error(model: &LinearModel, step: f64, duration: f64) -> (f64, f64) {
    // Returns the error and the plant state's norm at the end.
    let design = design_estimator(model, NoiseWeights::default(), Drift::Dropped, step).unwrap();
    let plant = zero_order_hold(&model.a, &model.b(), step).unwrap();
    let mut rng = SplitMix64::new(3);
    let mut dx = DVector::from_fn(model.nx(), |_, _| 0.01 * (rng.uniform() - 0.5));
    let mut dx_hat = DVector::zeros(model.nx());
    let substeps = (1e-4 / step).round() as usize;
    let d2 = model.d().rows(model.c1.nrows(), 1).into_owned();
    for k in 0..(duration / step).round() as usize {
        let t = (k / substeps) as f64 * 1e-4;
        let v = DVector::from_vec(vec![
            -200.0 * (30.0 * t).sin(),
            500.0 * (1.0 + (50.0 * t).cos()),
        ]);
        let y = &model.c2 * &dx + &d2 * &v;
        let mut input = DVector::zeros(v.len() + 2);
        input.rows_mut(0, 2).copy_from(&v);
        input[2] = y[0];
        dx_hat = &design.sampled.phi * &dx_hat + &design.sampled.gamma * &input;
        dx = &plant.phi * &dx + &plant.gamma * &v;
    }
    ((dx_hat - &dx).norm(), dx.norm())
}

#[test]
fn sampled_estimator_converges_on_the_linear_model() {
    // The plant is the LTI model itself. The estimate converges to its state up to the error
    // of holding y over a sample, which is of first order in the step: halving the step halves
    // it. 8 s are about 15 time constants of the slowest mode of A - K C2 (-1.9 1/s).
    let model = paper_model(0.0);
    let (coarse, state) = linear_plant_error(&model, 1e-4, 8.0);
    let (fine, _) = linear_plant_error(&model, 5e-5, 8.0);
    println!("estimation error {coarse:e} (h = 0.1 ms), {fine:e} (0.05 ms), state {state:e}");
    assert!(
        coarse <= 1e-2 * state,
        "error {coarse:e} for a state of {state:e}"
    );
    let ratio = fine / coarse;
    assert!(
        (0.4..=0.6).contains(&ratio),
        "halving the step scales the error by {ratio}"
    );
}

#[test]
fn realtime_step_is_the_sampled_design_with_the_nonlinear_outputs() {
    let system = system();
    let info = system.info();
    let model = paper_model(0.0);
    let design = design_estimator(&model, NoiseWeights::default(), Drift::Kept, 1e-4).unwrap();
    let estimator = design.realtime(&system);
    let mut rng = SplitMix64::new(11);
    let mut dx: Vec<f64> = (0..model.nx())
        .map(|_| 1e-3 * (rng.uniform() - 0.5))
        .collect();
    let mut scratch = vec![0.0; estimator.scratch_len()];
    let mut outputs = vec![0.0; info.ny()];
    for k in 0..5 {
        let (w, u) = (-100.0 * k as f64, 300.0 + 50.0 * k as f64);
        let inputs = model.model_inputs(&[w], &[u]);
        let y = model.y_star[0] + 1e-3 * k as f64;
        let before = DVector::from_column_slice(&dx);
        estimator
            .step(&mut dx, &mut scratch, &inputs, &[y], &mut outputs)
            .unwrap();
        let v = DVector::from_vec(vec![w, u, y - model.y_star[0], 1.0]);
        let expected = &design.sampled.phi * &before + &design.sampled.gamma * v;
        assert!((DVector::from_column_slice(&dx) - &expected).norm() <= 1e-12 * expected.norm());
        let x_hat: Vec<f64> = (&model.x_star + &before).iter().copied().collect();
        let (_, y_nonlinear) = nonlinear(&system, &x_hat, &inputs);
        for (a, b) in outputs.iter().zip(y_nonlinear.iter()) {
            assert!((a - b).abs() <= 1e-9 * b.abs().max(1.0), "{a} vs {b}");
        }
    }
    // Wrong slice lengths are errors, not panics.
    assert!(estimator
        .step(
            &mut dx[..3],
            &mut scratch,
            &[0.0, 0.0],
            &[0.0],
            &mut outputs
        )
        .is_err());
}

/// The LTI estimator of the pipeline (the scan's best of tau = 0 and 40 ms, the default weights)
/// and the EKF over the controlled crash of `system`: the belt's convergence time (s) and both
/// chest RMS errors over 20-140 ms relative to the unfiltered peak.
fn estimator_errors(system: &System, run: &CrashResult) -> (f64, f64, f64) {
    let scan = scan_operating_points(system, run, &channels(), &[0.0, 0.04]).unwrap();
    let model = &scan.best().model;
    let design = design_estimator(model, NoiseWeights::default(), Drift::Dropped, 1e-4).unwrap();
    let settings = EstimationSettings::default();
    let (chest, belt) = scored();
    let error = |e: &Estimate| e.rms_error(chest, 0.02, 0.14).unwrap() / e.peak(chest).unwrap();
    let lti = run_lti_estimator(system, &design, run, &settings).unwrap();
    let ekf = run_ekf(system, &design, run, &settings).unwrap();
    let converged = lti.convergence_time(belt, 0.01).unwrap().unwrap();
    (converged, error(&lti), error(&ekf))
}

/// The paper's claim, on the paper's design model (whose seat has no friction): the LTI
/// estimator's chest error within 15 %, its belt error within 1 % after 10 ms; the EKF does
/// better.
#[test]
fn lti_estimator_meets_the_paper_on_the_frictionless_design_model() {
    let system = system().with_param("mu_seat", 0.0).unwrap();
    let run = controlled_crash_of(&system);
    let (converged, lti, ekf) = estimator_errors(&system, &run);
    println!(
        "without seat friction: chest RMS error 20-140 ms LTI {:.1} %, EKF {:.1} % of peak; belt within 1 % after {:.1} ms",
        100.0 * lti,
        100.0 * ekf,
        1e3 * converged
    );
    assert!(
        converged <= 0.010,
        "belt error within 1 % after {converged} s"
    );
    assert!(lti <= 0.15, "LTI chest RMS error {lti}");
    assert!(ekf < lti, "EKF {ekf} vs LTI {lti}");
}

/// With the seat's friction (the default), which the LTI model leaves out (it is linearized at
/// rest), the LTI estimator's chest error grows to about 40 %; the EKF, which carries the
/// friction, stays within 5 %.
#[test]
fn with_seat_friction_the_ekf_stays_accurate_and_the_lti_estimator_does_not() {
    let system = system();
    let (converged, lti, ekf) = estimator_errors(&system, controlled_crash());
    println!(
        "with seat friction: chest RMS error 20-140 ms LTI {:.1} %, EKF {:.1} % of peak; belt within 1 % after {:.1} ms",
        100.0 * lti,
        100.0 * ekf,
        1e3 * converged
    );
    assert!(
        converged <= 0.010,
        "belt error within 1 % after {converged} s"
    );
    assert!(ekf <= 0.05, "EKF chest RMS error {ekf}");
    assert!(lti > 0.15 && lti < 0.6, "LTI chest RMS error {lti}");
}

#[test]
fn linear_simulation_reproduces_the_operating_point() {
    // Started at x* with zero inputs and the drift kept, the outputs start at z*, y* and move
    // with the drift: the first sample is exactly the point's outputs.
    let model = paper_model(0.04);
    let inputs = DMatrix::zeros(3, 2);
    let outputs = simulate_linear(&model, Drift::Kept, &model.x_star, &inputs, 1e-4).unwrap();
    let expected: Vec<f64> = model
        .z_star
        .iter()
        .chain(model.y_star.iter())
        .copied()
        .collect();
    for (j, v) in expected.iter().enumerate() {
        assert!((outputs[(0, j)] - v).abs() <= 1e-12 * v.abs().max(1.0));
    }
    // Without the drift, x* is an equilibrium of the linear model: the outputs stay.
    let still = simulate_linear(&model, Drift::Dropped, &model.x_star, &inputs, 1e-4).unwrap();
    for j in 0..expected.len() {
        assert!((still[(2, j)] - expected[j]).abs() <= 1e-12 * expected[j].abs().max(1.0));
    }
    // A time off the crash's sample grid is an error, not a silent rounding.
    assert!(sample_at(controlled_crash(), 0.04 + 3e-5).is_err());
}
