//! Spatial contacts and belts against closed forms and energy balances:
//! - a ball launched sliding with side spin (`model-spec/rolling_ball.yaml`) slips at a constant
//!   deceleration until it rolls at the closed form's velocity, keeps its spin about the
//!   vertical, and loses exactly the kinetic energy its friction dissipates;
//! - a tumbling ellipsoid on a rough floor without damping (`tumbling_ellipsoid.yaml`) presses
//!   with the depth a search over its surface finds, and T + V + (1/2) k d^2 changes only by
//!   the friction's dissipated energy;
//! - a belt over a D-ring in 3D (`belt_3d.yaml`) obeys the capstan law with the angle between
//!   its segments' directions, and T + V + (1/2) k stretch^2 changes only by the D-ring's
//!   dissipated energy; with elastic spans slipping through the ring (`belt_3d_spans.yaml`) each
//!   span's tension is its law's and the energy balances likewise.

mod common;

use occupant_generated::belt_3d::Belt3d;
use occupant_generated::belt_3d_spans::Belt3dSpans;
use occupant_generated::rolling_ball::RollingBall;
use occupant_generated::tumbling_ellipsoid::TumblingEllipsoid;
use occupant_generated::Model;
use occupant_runtime::{
    simulate, AbsoluteTolerance, ConstantInputs, DormandPrince, Method, SimulationSettings, System,
    Trajectory,
};

/// Gravity of the specs, m/s^2.
const G: f64 = 9.81;

/// A parameter's default.
fn parameter(model: &dyn Model, name: &str) -> f64 {
    common::param(model.info(), name)
}

fn output(run: &Trajectory, name: &str) -> Vec<f64> {
    let i = run.info().outputs.iter().position(|o| o.name == name);
    let i = i.unwrap_or_else(|| panic!("no output {name}"));
    (0..run.len()).map(|k| run.outputs(k)[i]).collect()
}

/// Dormand-Prince at tight tolerances from the spec's initial state, no inputs, sampled every
/// `interval` s.
fn run(model: &'static (dyn Model + Sync), duration: f64, interval: f64) -> Trajectory {
    let system = System::new(model);
    let (q0, qd0) = system.initial_state();
    let inputs = ConstantInputs::new(system.info(), Vec::new()).unwrap();
    let settings = SimulationSettings {
        duration,
        output_interval: interval,
        method: Method::DormandPrince(DormandPrince {
            rtol: 1e-11,
            atol: AbsoluteTolerance::Uniform(1e-12),
            max_steps: 5_000_000,
            ..DormandPrince::default()
        }),
    };
    simulate(&system, &inputs, &q0, &qd0, &settings).unwrap()
}

/// The trapezoidal integral of the samples `y` at `t`, running from 0.
fn cumulative(t: &[f64], y: &[f64]) -> Vec<f64> {
    let mut sum = vec![0.0];
    for k in 1..t.len() {
        sum.push(sum[k - 1] + 0.5 * (y[k] + y[k - 1]) * (t[k] - t[k - 1]));
    }
    sum
}

/// The largest |E(t) + dissipated(t) - E(0)| relative to the largest |E - E(0)| swing of the
/// kinetic energy, where E = T + V + `stored` (the contact's or belt's elastic energy).
fn energy_balance(run: &Trajectory, stored: &[f64], power: &[f64]) -> (f64, f64) {
    let dissipated = cumulative(run.times(), power);
    let total: Vec<f64> = (0..run.len())
        .map(|k| run.energy()[k][0] + run.energy()[k][1] + stored[k])
        .collect();
    let kinetic: Vec<f64> = run.energy().iter().map(|e| e[0]).collect();
    let swing = kinetic.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
        - kinetic.iter().cloned().fold(f64::INFINITY, f64::min);
    let error = (0..run.len())
        .map(|k| (total[k] + dissipated[k] - total[0]).abs())
        .fold(0.0, f64::max);
    (error / swing, dissipated[run.len() - 1])
}

#[test]
fn a_ball_launched_sliding_rolls_at_the_closed_form_velocity() {
    let model = &RollingBall;
    let [m, r, mu] = ["m_ball", "r_ball", "mu_floor"].map(|n| parameter(model, n));
    let inertia = 0.4 * m * r * r;
    let (_, qd0) = System::new(model).initial_state();
    // At zero angles the rates of (roll, tilt, yaw) about (y, x, z) are the ground components.
    let (v0, w0) = ([qd0[0], qd0[1]], [qd0[4], qd0[3], qd0[5]]);
    let slip = |v: [f64; 2], w: [f64; 3]| [v[0] - r * w[1], v[1] + r * w[0]];
    let s0 = slip(v0, w0);
    let s0_speed = s0[0].hypot(s0[1]);
    // Slip decelerates at 7/2 mu g: t_s = 2 |s0| / (7 mu g); then v = 5/7 v0 + 2/7 r w0 x z.
    let t_s = 2.0 * s0_speed / (7.0 * mu * G);
    let rolling = [
        5.0 / 7.0 * v0[0] + 2.0 / 7.0 * r * w0[1],
        5.0 / 7.0 * v0[1] - 2.0 / 7.0 * r * w0[0],
    ];
    // The kinetic energy lost: the rolling ball turns at |v| / r about the horizontal and keeps
    // its vertical spin.
    let kinetic = |v: [f64; 2], w_horizontal_squared: f64| {
        0.5 * m * (v[0] * v[0] + v[1] * v[1])
            + 0.5 * inertia * (w_horizontal_squared + w0[2] * w0[2])
    };
    let lost = kinetic(v0, w0[0] * w0[0] + w0[1] * w0[1])
        - kinetic(
            rolling,
            (rolling[0] * rolling[0] + rolling[1] * rolling[1]) / (r * r),
        );
    let run = run(model, 0.6, 5e-4);
    let t = run.times();
    let [vx, vy, wx, wy, wz, power] = [
        "ball_vx",
        "ball_vy",
        "ball_wx",
        "ball_wy",
        "ball_wz",
        "floor_friction_power",
    ]
    .map(|n| output(&run, n));
    let slips: Vec<[f64; 2]> = (0..run.len())
        .map(|k| slip([vx[k], vy[k]], [wx[k], wy[k], wz[k]]))
        .collect();
    let speed = |s: &[f64; 2]| s[0].hypot(s[1]);
    // Half way through the sliding phase: half the slip, in its first direction.
    let half = t.iter().position(|&x| x >= 0.5 * t_s).unwrap();
    let at_half = speed(&slips[half]) / (s0_speed * (1.0 - t[half] / t_s));
    let turn = (slips[half][1].atan2(slips[half][0]) - s0[1].atan2(s0[0])).abs();
    // Rolling from t_s: the first sample below 1 % of the initial slip.
    let onset = t[slips
        .iter()
        .position(|s| speed(s) < 0.01 * s0_speed)
        .unwrap()];
    let last = run.len() - 1;
    let velocity_error = (vx[last] - rolling[0]).hypot(vy[last] - rolling[1]) / v0[0].hypot(v0[1]);
    let spin_drift = wz.iter().map(|w| (w - w0[2]).abs()).fold(0.0, f64::max);
    let z: Vec<f64> = (0..run.len()).map(|k| run.q(k)[2]).collect();
    let sink = z.iter().map(|h| (h - z[0]).abs()).fold(0.0, f64::max);
    let (balance, dissipated) = energy_balance(&run, &vec![0.0; run.len()], &power);
    println!(
        "rolling_ball: slip {s0_speed:.4} m/s, t_s {t_s:.5} s, onset {onset:.5} s; slip at t_s/2 \
         {at_half:.6} of the closed form, turned by {turn:.1e} rad; final velocity off by \
         {velocity_error:.1e} of v0; vertical spin drift {spin_drift:.1e} rad/s; height drift \
         {sink:.1e} m; energy balance {balance:.1e}, dissipated {dissipated:.6} J (closed form \
         {lost:.6} J)"
    );
    assert!((at_half - 1.0).abs() < 1e-3, "slip at t_s/2: {at_half}");
    assert!(turn < 1e-3, "the slip turned by {turn} rad while sliding");
    assert!(
        (onset - t_s).abs() < 0.01 * t_s,
        "rolling from {onset} s, closed form {t_s} s"
    );
    assert!(
        velocity_error < 1e-4,
        "rolling velocity off by {velocity_error}"
    );
    assert!(
        spin_drift < 1e-8,
        "vertical spin drifted by {spin_drift} rad/s"
    );
    assert!(sink < 1e-8, "the ball's height moved by {sink} m");
    assert!(balance < 1e-5, "energy balance off by {balance}");
    assert!(
        (dissipated - lost).abs() < 1e-5 * lost,
        "dissipated {dissipated} J, closed form {lost} J"
    );
}

/// The lowest height of the ellipsoid with semi-axes `axes` centred at `centre` and turned by
/// `rotation` (rows: ground components of the body axes' columns), found by a search over the
/// surface (polar angle and azimuth), refined around the best point.
fn lowest_point(rotation: &[[f64; 3]; 3], centre: f64, axes: [f64; 3]) -> f64 {
    let height = |theta: f64, phi: f64| {
        let local = [
            axes[0] * theta.sin() * phi.cos(),
            axes[1] * theta.sin() * phi.sin(),
            axes[2] * theta.cos(),
        ];
        centre + (0..3).map(|j| rotation[2][j] * local[j]).sum::<f64>()
    };
    let (mut best, mut at) = (f64::INFINITY, (0.0, 0.0));
    let (mut span_theta, mut span_phi) = (std::f64::consts::PI, 2.0 * std::f64::consts::PI);
    let mut centre_at = (std::f64::consts::FRAC_PI_2, std::f64::consts::PI);
    for _ in 0..12 {
        for i in 0..=40 {
            for j in 0..=40 {
                let theta = centre_at.0 + span_theta * (i as f64 / 40.0 - 0.5);
                let phi = centre_at.1 + span_phi * (j as f64 / 40.0 - 0.5);
                let h = height(theta, phi);
                if h < best {
                    (best, at) = (h, (theta, phi));
                }
            }
        }
        centre_at = at;
        span_theta /= 5.0;
        span_phi /= 5.0;
    }
    best
}

#[test]
fn a_tumbling_ellipsoid_presses_at_its_support_point_and_balances_its_energy() {
    let model = &TumblingEllipsoid;
    let k = parameter(model, "k_floor");
    let axes = ["a_body", "b_body", "c_body"].map(|n| parameter(model, n));
    let run = run(model, 0.8, 5e-5);
    let [force, power] = ["floor_force", "floor_friction_power"].map(|n| output(&run, n));
    let depth: Vec<f64> = force.iter().map(|f| f / k).collect();
    // The depth against the surface search, at every tenth sample in contact.
    let (mut worst, mut checked, mut deepest) = (0.0f64, 0, 0.0f64);
    for i in (0..run.len()).step_by(4) {
        let q = run.q(i);
        let rotation = rotation([2, 1, 0], &q[3..6]);
        let searched = -lowest_point(&rotation, q[2], axes);
        if searched > 1e-5 {
            worst = worst.max((depth[i] - searched).abs() / searched);
            checked += 1;
            deepest = deepest.max(searched);
        } else if searched < -1e-5 {
            assert_eq!(force[i], 0.0, "a force {} N out of contact", force[i]);
        }
    }
    let stored: Vec<f64> = depth.iter().map(|d| 0.5 * k * d * d).collect();
    let (balance, dissipated) = energy_balance(&run, &stored, &power);
    let pitch = (0..run.len())
        .map(|i| run.q(i)[4].abs())
        .fold(0.0, f64::max);
    println!(
        "tumbling_ellipsoid: depth against the surface search within {worst:.1e} (relative) at \
         {checked} samples, deepest {deepest:.2e} m; energy balance {balance:.1e}, dissipated \
         {dissipated:.4} J; largest |pitch| {pitch:.2} rad"
    );
    assert!(checked > 50, "only {checked} samples in contact");
    assert!(worst < 1e-6, "depth off the surface search by {worst}");
    assert!(dissipated > 0.01, "friction dissipated only {dissipated} J");
    assert!(balance < 1e-5, "energy balance off by {balance}");
}

fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    (0..3).map(|i| (a[i] - b[i]).powi(2)).sum::<f64>().sqrt()
}

/// The belt's path in belt_3d and belt_3d_spans at sample i: the bob (from its outputs), the
/// D-ring and the anchor on the arm (turned by the pivot's zxy rotation).
fn belt_path(run: &Trajectory, bob: &[Vec<f64>; 3], i: usize) -> [[f64; 3]; 3] {
    let (dring, anchor_local) = ([0.1, 0.3, 0.6], [0.15, 0.0, -0.3]);
    let rotation = rotation([2, 0, 1], &run.q(i)[0..3]);
    let anchor = [0, 1, 2].map(|r| (0..3).map(|c| rotation[r][c] * anchor_local[c]).sum());
    [[bob[0][i], bob[1][i], bob[2][i]], dring, anchor]
}

/// The belt models' outputs: the bob's position, and the two spans' tensions and the ring's
/// friction power.
fn belt_outputs(run: &Trajectory) -> ([Vec<f64>; 3], [Vec<f64>; 3]) {
    (
        ["bob_x", "bob_y", "bob_z"].map(|n| output(run, n)),
        [
            "bob_span_tension",
            "anchor_span_tension",
            "ring_friction_power",
        ]
        .map(|n| output(run, n)),
    )
}

#[test]
fn a_belt_over_a_3d_path_obeys_the_capstan_law_and_balances_its_energy() {
    let model = &Belt3d;
    let [k, beta] = ["k_belt", "beta_ring"].map(|n| parameter(model, n));
    let rest = 1.88;
    let run = run(model, 1.0, 5e-5);
    let (bob, [t0, t1, power]) = belt_outputs(&run);
    let mut stored = Vec::new();
    let (mut worst, mut checked) = (0.0f64, 0);
    let mut previous: Option<f64> = None;
    for i in 0..run.len() {
        let [end, dring, anchor] = belt_path(&run, &bob, i);
        let (din, dout) = (
            [0, 1, 2].map(|c| dring[c] - end[c]),
            [0, 1, 2].map(|c| anchor[c] - dring[c]),
        );
        let downstream = distance(dring, anchor);
        let stretch = distance(end, dring) + downstream - rest;
        stored.push(0.5 * k * stretch.max(0.0).powi(2));
        // While the webbing slips fast through the ring (|rate| over 100 slip velocities) and
        // the belt is taut: T1 / T0 = exp(beta phi sign(rate)).
        if let Some(before) = previous {
            let rate = (downstream - before) / (run.times()[i] - run.times()[i - 1]);
            if rate.abs() > 0.1 && t0[i] > 1.0 {
                let cross = [
                    din[1] * dout[2] - din[2] * dout[1],
                    din[2] * dout[0] - din[0] * dout[2],
                    din[0] * dout[1] - din[1] * dout[0],
                ];
                let norm = (0..3).map(|c| cross[c] * cross[c]).sum::<f64>().sqrt();
                let dot: f64 = (0..3).map(|c| din[c] * dout[c]).sum();
                let phi = norm.atan2(dot);
                let expected = (beta * phi * rate.signum()).exp();
                worst = worst.max((t1[i] / t0[i] - expected).abs() / expected);
                checked += 1;
            }
        }
        previous = Some(downstream);
    }
    let (balance, dissipated) = energy_balance(&run, &stored, &power);
    println!(
        "belt_3d: capstan ratio within {worst:.1e} at {checked} slipping samples; energy \
         balance {balance:.1e}, dissipated {dissipated:.4} J"
    );
    assert!(checked > 100, "only {checked} slipping samples");
    // The slip rate here is a finite difference of the samples, and the law's smooth sign is
    // 1 - O((eps / rate)^2) = 1 - 5e-5 at 100 slip velocities.
    assert!(worst < 1e-3, "capstan ratio off by {worst}");
    assert!(
        dissipated > 0.01,
        "the D-ring dissipated only {dissipated} J"
    );
    assert!(balance < 1e-5, "energy balance off by {balance}");
}

/// Elastic spans in 3D: each span j stretches by `l_j - (L_j + s_(j-1) - s_j)` with the slip s
/// of the webbing through the D-ring, its tension `(EA / L_j) stretch_j` while taut; without
/// damping T + V + sum_j (1/2) (EA / L_j) max0(stretch_j)^2 changes only by the friction's
/// power on the slip, and each span's tension output is its law's.
#[test]
fn a_belt_of_elastic_spans_over_a_3d_path_balances_its_energy() {
    let model = &Belt3dSpans;
    let ea = parameter(model, "ea_belt");
    let rests = ["belt_span0_rest_length", "belt_span1_rest_length"].map(|n| parameter(model, n));
    let slip = model
        .info()
        .coordinates
        .iter()
        .position(|c| c.name == "slip_ring")
        .expect("the slip coordinate");
    let run = run(model, 1.0, 5e-5);
    let (bob, [t0, t1, power]) = belt_outputs(&run);
    let (mut stored, mut worst, mut taut) = (Vec::new(), 0.0f64, 0);
    for i in 0..run.len() {
        let [end, dring, anchor] = belt_path(&run, &bob, i);
        let s = run.q(i)[slip];
        let stretches = [
            distance(end, dring) - (rests[0] - s),
            distance(dring, anchor) - (rests[1] + s),
        ];
        let tensions = [0, 1].map(|j| (ea / rests[j] * stretches[j]).max(0.0));
        for (law, output) in tensions.iter().zip([t0[i], t1[i]]) {
            worst = worst.max((law - output).abs() / ea);
            taut += usize::from(*law > 1.0);
        }
        stored.push(
            (0..2)
                .map(|j| 0.5 * tensions[j] * stretches[j].max(0.0))
                .sum(),
        );
    }
    let (balance, dissipated) = energy_balance(&run, &stored, &power);
    println!(
        "belt_3d_spans: span tensions against the law within {worst:.1e} of EA at {taut} taut \
         span samples; energy balance {balance:.1e}, dissipated {dissipated:.4} J"
    );
    assert!(taut > 1000, "only {taut} taut span samples");
    assert!(
        worst < 1e-12,
        "a span's tension off its law by {worst} of EA"
    );
    assert!(
        dissipated > 0.01,
        "the D-ring dissipated only {dissipated} J"
    );
    assert!(balance < 1e-5, "energy balance off by {balance}");
}

/// The rotation of a sequence: `E_a(q1) E_b(q2) E_c(q3)` for the axes `sequence` (0 = x).
fn rotation(sequence: [usize; 3], q: &[f64]) -> [[f64; 3]; 3] {
    let turn = |k: usize| rotation_about(sequence[k], q[k]);
    product(&product(&turn(0), &turn(1)), &turn(2))
}

fn rotation_about(axis: usize, angle: f64) -> [[f64; 3]; 3] {
    let (s, c) = angle.sin_cos();
    let (i, j) = ((axis + 1) % 3, (axis + 2) % 3);
    let mut m = [[0.0; 3]; 3];
    m[axis][axis] = 1.0;
    m[i][i] = c;
    m[j][j] = c;
    m[i][j] = -s;
    m[j][i] = s;
    m
}

fn product(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    [0, 1, 2].map(|i| [0, 1, 2].map(|j| (0..3).map(|k| a[i][k] * b[k][j]).sum()))
}
