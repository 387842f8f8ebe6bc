//! The LTI model (3), its discretization and observability against independent oracles:
//! central finite differences of the nonlinear design model (and of the cart-pole at rest, a
//! resultant output at its non-differentiable zero), closed-form exponentials and
//! Gramians, and the PBH test on systems built to fail it. The estimators about an operating
//! point of a crash are tested in `occupant-analysis` (`runtime/analysis/tests/estimation.rs`).

use nalgebra::{DMatrix, DVector};
use occupant_generated::cart_pole::CartPole;
use occupant_generated::design::Design;
use occupant_runtime::estimation::SplitMix64;
use occupant_runtime::linear::{
    design_estimator, linearize, observability_energy, pbh_detectability, zero_order_hold, Drift,
    LinearChannels, LinearModel, NoiseWeights,
};
use occupant_runtime::{forward_dynamics, System, Workspace};

fn system() -> System<'static> {
    System::new(&Design)
}

fn channels() -> LinearChannels {
    LinearChannels::by_name(system().info(), &["a_chest_x", "a_chest"], &["x_belt"]).unwrap()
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

/// ||actual - expected|| relative to ||expected|| + 1: the 1 (in the matrix's units) covers D,
/// which is zero analytically (the belt force drives the actuator mass and the pulse every body
/// alike, neither moves the chest or the belt directly) where finite differences leave ~1e-8.
fn relative_error(actual: &DMatrix<f64>, expected: &DMatrix<f64>) -> f64 {
    (actual - expected).norm() / (expected.norm() + 1.0)
}

#[test]
fn linear_model_matches_central_finite_differences() {
    let system = system();
    let info = system.info();
    let nq = info.nq();
    let c = channels();
    let mut rng = SplitMix64::new(7);
    let (q0, _) = system.initial_state();
    // Perturbed seated states with velocities and inputs, away from the contact switches.
    for trial in 0..4 {
        let q: Vec<f64> = q0
            .iter()
            .map(|v| v + 0.01 * (rng.uniform() - 0.5))
            .collect();
        let qd: Vec<f64> = (0..nq).map(|_| 0.5 * (rng.uniform() - 0.5)).collect();
        let inputs = [1500.0 * rng.uniform(), -200.0 * rng.uniform()];
        let mut ws = Workspace::new(info);
        let model = linearize(&system, &mut ws, &c, 0.0, &q, &qd, &inputs).unwrap();
        let x: Vec<f64> = q.iter().chain(&qd).copied().collect();
        let (f0, _) = nonlinear(&system, &x, &inputs);
        assert!(
            (&model.drift - &f0).norm() <= 1e-12 * f0.norm(),
            "drift, trial {trial}"
        );

        let expected = central_differences(&system, &c, &x, &inputs);
        assert_matches(&model, expected, &format!("trial {trial}"));
    }
}

/// [A, [B1 B2], [C1; C2], [D11 D12; D21 D22]] by central differences of the nonlinear model
/// at x = [q; qd] under `inputs`.
fn central_differences(
    system: &System,
    c: &LinearChannels,
    x: &[f64],
    inputs: &[f64],
) -> [DMatrix<f64>; 4] {
    let n = x.len();
    let zy: Vec<usize> = c.z.iter().chain(&c.y).copied().collect();
    let (mut a_fd, mut c_fd) = (DMatrix::zeros(n, n), DMatrix::zeros(zy.len(), n));
    for j in 0..n {
        let h = 1e-6 * x[j].abs().max(1e-2);
        let (mut plus, mut minus) = (x.to_vec(), x.to_vec());
        plus[j] += h;
        minus[j] -= h;
        let ((fp, yp), (fm, ym)) = (
            nonlinear(system, &plus, inputs),
            nonlinear(system, &minus, inputs),
        );
        a_fd.set_column(j, &((fp - fm) / (2.0 * h)));
        for (r, &i) in zy.iter().enumerate() {
            c_fd[(r, j)] = (yp[i] - ym[i]) / (2.0 * h);
        }
    }
    let columns = c.w.len() + c.u.len();
    let (mut b_fd, mut d_fd) = (
        DMatrix::zeros(n, columns),
        DMatrix::zeros(zy.len(), columns),
    );
    for (col, &i) in c.w.iter().chain(&c.u).enumerate() {
        let h = 1e-6 * inputs[i].abs().max(1.0);
        let (mut plus, mut minus) = (inputs.to_vec(), inputs.to_vec());
        plus[i] += h;
        minus[i] -= h;
        let ((fp, yp), (fm, ym)) = (nonlinear(system, x, &plus), nonlinear(system, x, &minus));
        b_fd.set_column(col, &((fp - fm) / (2.0 * h)));
        for (r, &o) in zy.iter().enumerate() {
            d_fd[(r, col)] = (yp[o] - ym[o]) / (2.0 * h);
        }
    }
    [a_fd, b_fd, c_fd, d_fd]
}

/// Asserts that `model`'s matrices match `expected` ([`central_differences`]) to 1e-6.
fn assert_matches(model: &LinearModel, expected: [DMatrix<f64>; 4], label: &str) {
    let [a_fd, b_fd, c_fd, d_fd] = expected;
    for (name, actual, expected) in [
        ("A", model.a.clone(), a_fd),
        ("[B1 B2]", model.b(), b_fd),
        ("[C1; C2]", model.c(), c_fd),
        ("[D11 D12; D21 D22]", model.d(), d_fd),
    ] {
        let error = relative_error(&actual, &expected);
        assert!(error <= 1e-6, "{name}, {label}: relative error {error:e}");
    }
}

/// The cart-pole at rest in its equilibrium (cart at the spring's rest, pole upright), where
/// the pole tip's speed, a resultant output, is |0| and has no derivative: its rows of the
/// linear model are the zero subgradient, as central differences of |v| give there, the other
/// rows agree with central differences, and the Kalman design measuring the cart's position and
/// the tip's speed converges (with 0/0 in C2 it had nothing to work on).
#[test]
fn a_model_with_a_resultant_linearizes_and_designs_its_estimator_at_rest() {
    let system = System::new(&CartPole);
    let info = system.info();
    let c = LinearChannels::by_name(info, &["tip_ax"], &["cart_x", "tip_speed"]).unwrap();
    let (q, qd, inputs) = ([0.0, 0.0], [0.0, 0.0], [0.0]);
    let mut ws = Workspace::new(info);
    let model = linearize(&system, &mut ws, &c, 0.0, &q, &qd, &inputs).unwrap();
    assert!(
        model.drift.iter().all(|&v| v == 0.0),
        "not at rest: {}",
        model.drift
    );
    assert_eq!(model.y_star[1], 0.0);
    assert!(model.c2.row(1).iter().all(|&v| v == 0.0), "{}", model.c2);
    assert!(model.d22.row(1).iter().all(|&v| v == 0.0), "{}", model.d22);
    let x: Vec<f64> = q.iter().chain(&qd).copied().collect();
    assert_matches(
        &model,
        central_differences(&system, &c, &x, &inputs),
        "at rest",
    );
    let design = design_estimator(&model, NoiseWeights::default(), Drift::Dropped, 1e-3).unwrap();
    assert!(
        design.filter.max_real_part < 0.0,
        "{}",
        design.filter.max_real_part
    );
    assert!(design.sampled.phi.iter().all(|v| v.is_finite()));
}

#[test]
fn zero_order_hold_matches_the_scalar_closed_form() {
    let (a, b, h) = (-3.0, 2.0, 0.01);
    let sampled = zero_order_hold(
        &DMatrix::from_element(1, 1, a),
        &DMatrix::from_element(1, 1, b),
        h,
    )
    .unwrap();
    let phi = (a * h).exp();
    assert!((sampled.phi[(0, 0)] - phi).abs() <= 1e-15);
    assert!((sampled.gamma[(0, 0)] - (phi - 1.0) / a * b).abs() <= 1e-15);
    assert!(zero_order_hold(&DMatrix::zeros(1, 1), &DMatrix::zeros(1, 1), 0.0).is_err());
}

#[test]
fn finite_horizon_gramian_matches_the_closed_form() {
    // x' = a x, y = c x: W(T) = c^2 (e^(2 a T) - 1) / (2 a), scaled by s^2; a > 0 on purpose.
    let (a, c, s, horizon) = (0.7, 2.0, 3.0, 0.5);
    let energy = observability_energy(
        &DMatrix::from_element(1, 1, a),
        &DMatrix::from_element(1, 1, c),
        &DVector::from_element(1, s),
        horizon,
        20,
        0.01,
    )
    .unwrap();
    let exact = s * s * c * c * ((2.0 * a * horizon).exp() - 1.0) / (2.0 * a);
    // The doubling sums 2^20 left-endpoint steps: relative error about a h.
    let error = (energy.gramian[(0, 0)] - exact).abs() / exact;
    assert!(error <= 1e-6, "relative error {error:e}");
    assert_eq!(energy.dominant, 1);
}

#[test]
fn pbh_test_finds_an_unobservable_unstable_mode() {
    // Two decoupled modes, +1 (unstable) and -2; y sees only the stable one.
    let a = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, -2.0]);
    let blind = DMatrix::from_row_slice(1, 2, &[0.0, 1.0]);
    let seeing = DMatrix::from_row_slice(1, 2, &[1.0, 0.0]);
    assert!(!pbh_detectability(&a, &blind, 1e-9).unwrap().detectable);
    let seen = pbh_detectability(&a, &seeing, 1e-9).unwrap();
    assert!(seen.detectable);
    // The stable mode need not be seen: only Re >= 0 is tested.
    assert_eq!(seen.modes.len(), 1);
}
