//! The spatial models against closed forms, conservation laws and each other: the heavy
//! symmetric top (`model-spec/heavy_top.yaml`) started in steady precession keeps its nutation
//! and precesses at the closed form's rate, for both roots (slow and fast precession), and a
//! start off that rate nutates; the conservative spatial models (the top, the spatial double
//! pendulum with its spring, the ten-link chain, the pendulum on universal joints) keep T + V
//! over 1 s of Dormand-Prince; the recursive formulation of the double pendulum gives the
//! expanded one's equations; and a free body spun about its intermediate axis
//! (`tennis_racket`) flips over while T and its angular momentum in ground axes stay constant.

mod common;

use common::{defaults, max_abs, max_abs_diff, random_point, sampling, Rng};
use nalgebra::{DMatrix, DVector};
use occupant_generated::heavy_top::HeavyTop;
use occupant_generated::spatial_chain10::SpatialChain10;
use occupant_generated::spatial_double_pendulum::SpatialDoublePendulum;
use occupant_generated::spatial_double_pendulum_expanded::SpatialDoublePendulumExpanded;
use occupant_generated::tennis_racket::TennisRacket;
use occupant_generated::universal_pendulum::UniversalPendulum;
use occupant_generated::Model;
use occupant_runtime::{
    simulate, AbsoluteTolerance, ConstantInputs, DormandPrince, Method, SimulationSettings, System,
    Trajectory,
};

/// Simulated time, s.
const DURATION: f64 = 1.0;
/// The top's nutation and precession rate stay within this of steady precession (rad, relative).
const STEADY: f64 = 1e-9;
/// T + V stays within this of its start, relative to the energy's scale.
const CONSERVED: f64 = 1e-9;
/// Gravity of the specs, m/s^2.
const G: f64 = 9.81;

/// A parameter's default.
fn parameter(model: &dyn Model, name: &str) -> f64 {
    common::param(model.info(), name)
}

/// The spec's initial positions and velocities.
fn initial_state(model: &dyn Model) -> (Vec<f64>, Vec<f64>) {
    let c = model.info().coordinates;
    (
        c.iter().map(|c| c.initial_position).collect(),
        c.iter().map(|c| c.initial_velocity).collect(),
    )
}

fn coordinate(model: &dyn Model, name: &str) -> usize {
    let c = model.info().coordinates.iter().position(|c| c.name == name);
    c.unwrap_or_else(|| panic!("no coordinate {name}"))
}

/// `duration` s of Dormand-Prince at tight tolerances from (q0, qd0), no inputs.
fn run(model: &'static (dyn Model + Sync), q0: &[f64], qd0: &[f64], duration: f64) -> Trajectory {
    let system = System::new(model);
    let inputs = ConstantInputs::new(system.info(), Vec::new()).unwrap();
    let settings = SimulationSettings {
        duration,
        output_interval: 0.01,
        method: Method::DormandPrince(DormandPrince {
            rtol: 1e-13,
            atol: AbsoluteTolerance::Uniform(1e-13),
            max_steps: 1_000_000,
            ..DormandPrince::default()
        }),
    };
    simulate(&system, &inputs, q0, qd0, &settings).unwrap()
}

/// The steady precession rates (rad/s) of a heavy symmetric top on a fixed point with its centre
/// of mass at `l` along the symmetry axis above it, at nutation `theta` and axial spin `w3`
/// (rad/s): Lagrange's theta equation with theta'' = theta' = 0 leaves
/// `I1 cos(theta) Omega^2 - I3 w3 Omega + m g l = 0`, I1 about a transverse axis through the
/// fixed point. Slow root first.
fn precession_rates(m: f64, l: f64, i3: f64, i1: f64, theta: f64, w3: f64) -> [f64; 2] {
    let (a, b, c) = (i1 * theta.cos(), -i3 * w3, m * G * l);
    let root = (b * b - 4.0 * a * c).sqrt();
    assert!(root.is_finite(), "no steady precession at this spin");
    [(-b - root) / (2.0 * a), (-b + root) / (2.0 * a)]
}

/// Over the run from steady precession at `omega`: the largest |theta - theta0| (rad) and
/// |psi' - omega| / omega, and psi(T) against omega T, relative.
fn precession(theta: f64, w3: f64, omega: f64) -> (f64, f64, f64) {
    let model: &'static (dyn Model + Sync) = &HeavyTop;
    let [psi, nutation, spin] = ["precession", "nutation", "spin"].map(|n| coordinate(model, n));
    let mut q0 = vec![0.0; 3];
    let mut qd0 = vec![0.0; 3];
    q0[nutation] = theta;
    qd0[psi] = omega;
    qd0[spin] = w3 - omega * theta.cos();
    let run = run(model, &q0, &qd0, DURATION);
    let (mut drift, mut rate) = (0.0f64, 0.0f64);
    for k in 0..run.len() {
        drift = drift.max((run.q(k)[nutation] - theta).abs());
        rate = rate.max((run.qd(k)[psi] - omega).abs() / omega);
    }
    let last = run.len() - 1;
    let angle = (run.q(last)[psi] - omega * run.times()[last]).abs() / (omega * DURATION);
    (drift, rate, angle)
}

#[test]
fn heavy_top_precesses_steadily_at_the_closed_form_rate() {
    let model = &HeavyTop;
    let [m, l, i3, i_com] =
        ["m_top", "l_top", "i_axial", "i_transverse"].map(|n| parameter(model, n));
    let i1 = i_com + m * l * l;
    let (theta, w3) = (0.5, 100.0);
    for (which, omega) in ["slow", "fast"]
        .iter()
        .zip(precession_rates(m, l, i3, i1, theta, w3))
    {
        let (drift, rate, angle) = precession(theta, w3, omega);
        println!(
            "heavy_top, {which} precession {omega:.6} rad/s at nutation {theta} rad, spin {w3} \
             rad/s: nutation drift {drift:.1e} rad, precession rate error {rate:.1e}, angle \
             error {angle:.1e} (relative) over {DURATION} s"
        );
        assert!(
            drift <= STEADY && rate <= STEADY && angle <= STEADY,
            "{which} precession: nutation drift {drift:e} rad, rate error {rate:e}, angle error {angle:e}"
        );
    }
    // Off the closed form's rate by 0.1 %, the top nutates: the check sees the rate.
    let slow = precession_rates(m, l, i3, i1, theta, w3)[0];
    let (drift, _, _) = precession(theta, w3, slow * 1.001);
    assert!(
        drift > 1e-6,
        "0.1 % off the steady rate nutates by only {drift:e} rad"
    );
}

#[test]
fn conservative_spatial_models_keep_their_energy() {
    let models: [&'static (dyn Model + Sync); 4] = [
        &HeavyTop,
        &SpatialDoublePendulum,
        &SpatialChain10,
        &UniversalPendulum,
    ];
    for model in models {
        let info = model.info();
        let (q0, qd0) = initial_state(model);
        let run = run(model, &q0, &qd0, DURATION);
        let energy = run.energy();
        let total = |e: &[f64; 2]| e[0] + e[1];
        let e0 = total(&energy[0]);
        let kinetic: Vec<f64> = energy.iter().map(|e| e[0]).collect();
        let swing = kinetic.iter().fold(f64::NEG_INFINITY, |a, &b| a.max(b))
            - kinetic.iter().fold(f64::INFINITY, |a, &b| a.min(b));
        let scale = e0.abs().max(swing);
        let drift = energy
            .iter()
            .map(|e| (total(e) - e0).abs() / scale)
            .fold(0.0f64, f64::max);
        let stats = run.stats();
        println!(
            "{}: E0 = {e0:.6} J, T swings by {swing:.4} J, max |E - E0| / {scale:.4} J = \
             {drift:.1e} over {DURATION} s ({} steps)",
            info.name, stats.accepted_steps
        );
        assert!(swing > 1e-3 * scale, "{}: the motion is trivial", info.name);
        assert!(drift <= CONSERVED, "{}: energy drift {drift:e}", info.name);
    }
}

/// States at which the two formulations are compared.
const FORMULATION_STATES: usize = 200;
/// The two formulations agree to this, relative to the largest entry of each array (rounding:
/// they sum the same terms in different orders).
const SAME_EQUATIONS: f64 = 1e-12;

/// The recursive formulation (Kane's k) against the expanded one (Lagrange's general form) of
/// the same spec, `spatial_double_pendulum` and its twin `spatial_double_pendulum_expanded`, at
/// random states: M, f = k + Q_nc, qdd = M^-1 f, the force Jacobians, d(M a)/dq, the outputs
/// and the energies.
#[test]
fn recursive_and_expanded_formulations_agree() {
    let (recursive, expanded): (&dyn Model, &dyn Model) =
        (&SpatialDoublePendulum, &SpatialDoublePendulumExpanded);
    let info = recursive.info();
    let nq = info.nq();
    let p = defaults(recursive);
    assert_eq!(p, defaults(expanded), "the twins' parameters differ");
    let s = sampling(info);
    let mut rng = Rng::new(2401);
    let mut worst: Vec<(&str, f64)> = Vec::new();
    for _ in 0..FORMULATION_STATES {
        let x = random_point(info, &s, &mut rng);
        let [a, b] = [recursive, expanded].map(|model| {
            let (mut m, mut f) = (vec![0.0; nq * nq], vec![0.0; nq]);
            model.dynamics(&p, &x.q, &x.qd, &x.u, &mut m, &mut f);
            let mass = DMatrix::from_row_slice(nq, nq, &m);
            let qdd = mass
                .cholesky()
                .expect("M is positive definite")
                .solve(&DVector::from_column_slice(&f));
            let (mut df_dq, mut df_dqd, mut df_du) =
                (vec![0.0; nq * nq], vec![0.0; nq * nq], vec![]);
            model.force_jacobians(&p, &x.q, &x.qd, &x.u, &mut df_dq, &mut df_dqd, &mut df_du);
            let mut dma_dq = vec![0.0; nq * nq];
            model.mass_matrix_derivative(&p, &x.q, &x.qdd, &mut dma_dq);
            let mut y = vec![0.0; info.ny()];
            model.outputs(&p, &x.q, &x.qd, &x.qdd, &x.u, &mut y);
            let energy = model.energy(&p, &x.q, &x.qd).to_vec();
            [
                ("M", m),
                ("f", f),
                ("qdd", qdd.as_slice().to_vec()),
                ("df_dq", df_dq),
                ("df_dqd", df_dqd),
                ("dMa_dq", dma_dq),
                ("outputs", y),
                ("energy", energy),
            ]
        });
        for (k, ((name, ours), (_, theirs))) in a.iter().zip(&b).enumerate() {
            let difference = max_abs_diff(ours, theirs) / max_abs(theirs);
            assert!(
                difference <= SAME_EQUATIONS,
                "{name} of the recursive formulation differs from the expanded one's by {difference:e} (relative) at q = {:?}, qd = {:?}",
                x.q,
                x.qd
            );
            match worst.get_mut(k) {
                Some((_, w)) => *w = w.max(difference),
                None => worst.push((name, difference)),
            }
        }
    }
    let shown: Vec<String> = worst.iter().map(|(n, w)| format!("{n} {w:.1e}")).collect();
    println!(
        "spatial_double_pendulum, recursive against expanded at {FORMULATION_STATES} states (max relative): {}",
        shown.join(", ")
    );
}

/// The twins' specs are one model: equal but for the header comments, `name` and
/// `formulation`.
#[test]
fn the_expanded_twin_is_the_same_spec() {
    let body = |file: &str| -> Vec<String> {
        let path = format!("{}/../../model-spec/{file}", env!("CARGO_MANIFEST_DIR"));
        let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
        text.lines()
            .filter(|l| {
                !(l.starts_with('#') || l.starts_with("name:") || l.starts_with("formulation:"))
            })
            .map(str::to_owned)
            .collect()
    };
    let recursive = body("spatial_double_pendulum.yaml");
    assert!(recursive.len() > 40, "the spec was not read");
    assert_eq!(
        recursive,
        body("spatial_double_pendulum_expanded.yaml"),
        "spatial_double_pendulum_expanded.yaml is no longer spatial_double_pendulum.yaml in the expanded formulation"
    );
}

/// The box's flips are watched over this long, s (the first comes after about 0.8 s).
const FLIPPING: f64 = 3.0;

/// The tennis-racket theorem: `tennis_racket` spun at 10 rad/s about its intermediate axis
/// (body y) with 0.1 rad/s about the other two flips over, the body-axes rate about y reversing
/// to nearly its opposite, while T and the angular momentum in ground axes, `L = R I omega`,
/// stay within 1e-9 (relative) of their starts over 3 s of Dormand-Prince. R and omega (body
/// axes) are read from the model's outputs: R's columns are the positions of the points one
/// metre along the body axes less the centre's, and omega's components the body-axes velocities
/// of those points relative to the centre's (`omega x e_y` has z component omega_x, ...). I is
/// the box's closed form, `m (b^2 + c^2) / 12`, ....
#[test]
fn tennis_racket_flips_keeping_its_energy_and_angular_momentum() {
    let model: &'static (dyn Model + Sync) = &TennisRacket;
    let info = model.info();
    let [m, a, b, c] = ["m_box", "a_box", "b_box", "c_box"].map(|n| parameter(model, n));
    let inertia = [b * b + c * c, a * a + c * c, a * a + b * b].map(|s| m * s / 12.0);
    let output = |name: &str| {
        info.outputs
            .iter()
            .position(|o| o.name == name)
            .unwrap_or_else(|| panic!("no output {name}"))
    };
    let at = |names: [&str; 3]| names.map(output);
    let centre = at(["com_x", "com_y", "com_z"]);
    let axes = [
        at(["ex_x", "ex_y", "ex_z"]),
        at(["ey_x", "ey_y", "ey_z"]),
        at(["ez_x", "ez_y", "ez_z"]),
    ];
    let [vx, vy, vz] = ["com_v_body_x", "com_v_body_y", "com_v_body_z"].map(output);
    let [ey_vz, ez_vx, ex_vy] = ["ey_v_body_z", "ez_v_body_x", "ex_v_body_y"].map(output);
    // (omega in body axes, L in ground axes, I omega in body axes) at a sample's outputs.
    let state = |y: &[f64]| {
        let omega = [y[ey_vz] - y[vz], y[ez_vx] - y[vx], y[ex_vy] - y[vy]];
        let momentum: [f64; 3] = [0, 1, 2].map(|k| inertia[k] * omega[k]);
        let column = |k: usize| [0, 1, 2].map(|i| y[axes[k][i]] - y[centre[i]]);
        let r = [column(0), column(1), column(2)];
        let ground = [0, 1, 2].map(|i| (0..3).map(|k| r[k][i] * momentum[k]).sum::<f64>());
        (omega, ground, momentum)
    };
    let (q0, qd0) = initial_state(model);
    let run = run(model, &q0, &qd0, FLIPPING);
    let norm = |v: &[f64; 3]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    let (omega0, l0, body0) = state(run.outputs(0));
    let t0 = run.energy()[0][0];
    let (mut lowest, mut first_reversal) = (f64::INFINITY, None);
    let (mut drift_l, mut drift_t, mut turned) = (0.0f64, 0.0f64, 0.0f64);
    for k in 0..run.len() {
        let (omega, l, body) = state(run.outputs(k));
        lowest = lowest.min(omega[1]);
        if omega[1] < 0.0 && first_reversal.is_none() {
            first_reversal = Some(run.times()[k]);
        }
        let difference = [0, 1, 2].map(|i| l[i] - l0[i]);
        drift_l = drift_l.max(norm(&difference) / norm(&l0));
        drift_t = drift_t.max((run.energy()[k][0] - t0).abs() / t0);
        let moved = [0, 1, 2].map(|i| body[i] - body0[i]);
        turned = turned.max(norm(&moved) / norm(&body0));
    }
    println!(
        "tennis_racket over {FLIPPING} s: omega_y from {:.3} to {lowest:.3} rad/s, first reversal at {first_reversal:?} s; |L - L0| / |L0| <= {drift_l:.1e}, |T - T0| / T0 <= {drift_t:.1e}; I omega in body axes moves by up to {turned:.2} |L0|",
        omega0[1]
    );
    assert!(
        (omega0[1] - 10.0).abs() < 1e-12,
        "the outputs give omega_y = {} at the start, not the spec's 10 rad/s",
        omega0[1]
    );
    assert!(
        lowest < -0.9 * omega0[1],
        "the intermediate-axis rate reached only {lowest} rad/s: no flip"
    );
    assert!(
        first_reversal.is_some_and(|t| t > 0.3),
        "omega_y reversed at {first_reversal:?} s, sooner than a slow instability can"
    );
    assert!(drift_l <= CONSERVED, "angular momentum drift {drift_l:e}");
    assert!(drift_t <= CONSERVED, "kinetic energy drift {drift_t:e}");
    // What is conserved is L in ground axes, not in the body's: there it reverses.
    assert!(
        turned > 1.5,
        "I omega in body axes moved by only {turned} |L0|"
    );
}
