//! Contact friction (regularized Coulomb) on `model-spec/rolling_disc.yaml`: it never generates
//! power, its power output is what it dissipates, its Jacobians are the central differences of
//! its forces, and a disc launched sliding ends up rolling at 2/3 of its speed (the closed form
//! for I = m r^2 / 2, whatever mu) after decelerating at mu g.

mod common;

use common::{central_jacobian, jacobian_error, Rng};
use occupant_generated::rolling_disc::{RollingDisc, INFO};
use occupant_generated::Model;
use occupant_runtime::{
    simulate, AbsoluteTolerance, ConstantInputs, Method, Rosenbrock, SimulationSettings,
    StepControl, System,
};

const G: f64 = 9.81;

fn index(list: &[&str], name: &str) -> usize {
    list.iter().position(|n| *n == name).unwrap()
}

fn parameter(name: &str) -> usize {
    index(
        &INFO.parameters.iter().map(|p| p.name).collect::<Vec<_>>(),
        name,
    )
}

fn output(name: &str) -> usize {
    index(
        &INFO.outputs.iter().map(|o| o.name).collect::<Vec<_>>(),
        name,
    )
}

fn defaults() -> Vec<f64> {
    INFO.parameters.iter().map(|p| p.default).collect()
}

fn qnc(p: &[f64], q: &[f64], qd: &[f64]) -> Vec<f64> {
    let mut f = vec![0.0; INFO.nq()];
    RollingDisc.nonconservative_forces(p, q, qd, &[], &mut f);
    f
}

#[test]
fn friction_never_generates_power_and_its_output_is_what_it_dissipates() {
    let mut rng = Rng::new(11);
    let (mu, power) = (parameter("mu"), output("friction_power"));
    let mut sliding = 0;
    for _ in 0..2000 {
        let mut p = defaults();
        p[mu] = rng.uniform(0.0, 1.5);
        // In contact (the centre below 0.1 m) or not, any spin and velocity.
        let q = [
            rng.uniform(-1.0, 1.0),
            rng.uniform(0.09, 0.101),
            rng.uniform(-3.0, 3.0),
        ];
        let qd = rng.vector(3, 2.0);
        let mut frictionless = p.clone();
        frictionless[mu] = 0.0;
        let (with, without) = (qnc(&p, &q, &qd), qnc(&frictionless, &q, &qd));
        let friction_work: f64 = (0..3).map(|i| (with[i] - without[i]) * qd[i]).sum();
        let mut y = vec![0.0; INFO.ny()];
        RollingDisc.outputs(&p, &q, &qd, &[0.0; 3], &[], &mut y);
        assert!(
            y[power] >= 0.0,
            "friction generates {} W at {q:?} {qd:?}",
            -y[power]
        );
        assert!(
            (friction_work + y[power]).abs() <= 1e-12 * (1.0 + y[power]),
            "power output {} W against -Q_f . qd = {} W",
            y[power],
            -friction_work
        );
        sliding += usize::from(y[power] > 1e-3);
    }
    assert!(sliding > 500, "only {sliding} states slide in contact");
}

#[test]
fn friction_jacobians_are_the_central_differences_of_its_forces() {
    let p = defaults();
    let mut rng = Rng::new(5);
    for _ in 0..50 {
        let q = [
            rng.uniform(-1.0, 1.0),
            rng.uniform(0.0995, 0.0999),
            rng.uniform(-3.0, 3.0),
        ];
        let qd = [
            rng.uniform(-2.0, 2.0),
            rng.uniform(-0.1, 0.1),
            rng.uniform(-20.0, 20.0),
        ];
        let (mut dq, mut dqd, mut du) = (vec![0.0; 9], vec![0.0; 9], vec![0.0; 0]);
        RollingDisc.force_jacobians(&p, &q, &qd, &[], &mut dq, &mut dqd, &mut du);
        let force = |q: &[f64], qd: &[f64], f: &mut [f64]| {
            let mut k = vec![0.0; 3];
            RollingDisc.bias_forces(&p, q, qd, &mut k);
            RollingDisc.nonconservative_forces(&p, q, qd, &[], f);
            f.iter_mut().zip(&k).for_each(|(f, k)| *f += k);
        };
        let by_q = central_jacobian(&q, 3, |x, f| force(x, &qd, f));
        let by_qd = central_jacobian(&qd, 3, |x, f| force(&q, x, f));
        for (what, analytic, fd) in [("df/dq", &dq, &by_q), ("df/dqd", &dqd, &by_qd)] {
            let error = jacobian_error(analytic, fd);
            assert!(
                error.row_relative < 1e-6,
                "{what} at {q:?} {qd:?}: {error:?}"
            );
        }
    }
}

#[test]
fn a_disc_launched_sliding_ends_up_rolling_at_two_thirds_of_its_speed() {
    let system = System::new(&RollingDisc);
    let (q0, qd0) = system.initial_state();
    let v0 = qd0[0];
    let mu = defaults()[parameter("mu")];
    let inputs = ConstantInputs::new(&INFO, Vec::new()).unwrap();
    let settings = SimulationSettings {
        duration: 0.6,
        output_interval: 1e-3,
        method: Method::Rosenbrock(Rosenbrock {
            control: StepControl {
                rtol: 1e-8,
                atol: AbsoluteTolerance::Uniform(1e-10),
                ..StepControl::default()
            },
            jacobian_reuse: 1,
        }),
    };
    let run = simulate(&system, &inputs, &q0, &qd0, &settings).unwrap();
    let vx = |k: usize| run.qd(k)[0];
    // Sliding: v falls at mu g; with I = m r^2 / 2, rolling starts at t = v0 / (3 mu g).
    let t_roll = v0 / (3.0 * mu * G);
    let k_half = (0.5 * t_roll / 1e-3).round() as usize;
    let deceleration = (vx(k_half) - vx(k_half + 20)) / 0.020;
    println!(
        "deceleration {deceleration:.4} m/s^2 (mu g = {:.4})",
        mu * G
    );
    assert!((deceleration - mu * G).abs() < 2e-3 * mu * G);
    let last = run.times().len() - 1;
    let (v_end, spin_end) = (vx(last), run.qd(last)[2]);
    println!(
        "after {:.2} s: v {v_end:.6} m/s (2/3 v0 = {:.6}), slip {:.2e} m/s",
        run.times()[last],
        2.0 * v0 / 3.0,
        v_end + 0.1 * spin_end
    );
    assert!((v_end - 2.0 * v0 / 3.0).abs() < 1e-3 * v0);
    assert!((v_end + 0.1 * spin_end).abs() < 2e-3, "still slipping");
}
