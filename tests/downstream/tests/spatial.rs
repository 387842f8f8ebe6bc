//! The spatial models against closed forms and conservation laws: the heavy symmetric top
//! (`model-spec/heavy_top.yaml`) started in steady precession keeps its nutation and precesses at
//! the closed form's rate, for both roots (slow and fast precession), and a start off that rate
//! nutates; the conservative spatial models (the top, the spatial double pendulum with its
//! spring) keep T + V over 1 s of Dormand-Prince.

mod common;

use occupant_generated::heavy_top::HeavyTop;
use occupant_generated::spatial_double_pendulum::SpatialDoublePendulum;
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

fn parameter(model: &dyn Model, name: &str) -> f64 {
    let p = model.info().parameters.iter().find(|p| p.name == name);
    p.unwrap_or_else(|| panic!("no parameter {name}")).default
}

fn coordinate(model: &dyn Model, name: &str) -> usize {
    let c = model.info().coordinates.iter().position(|c| c.name == name);
    c.unwrap_or_else(|| panic!("no coordinate {name}"))
}

/// Dormand-Prince at tight tolerances from (q0, qd0), no inputs.
fn run(model: &'static (dyn Model + Sync), q0: &[f64], qd0: &[f64]) -> Trajectory {
    let system = System::new(model);
    let inputs = ConstantInputs::new(system.info(), Vec::new()).unwrap();
    let settings = SimulationSettings {
        duration: DURATION,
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
    let run = run(model, &q0, &qd0);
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
    let models: [&'static (dyn Model + Sync); 2] = [&HeavyTop, &SpatialDoublePendulum];
    for model in models {
        let info = model.info();
        let q0: Vec<f64> = info
            .coordinates
            .iter()
            .map(|c| c.initial_position)
            .collect();
        let qd0: Vec<f64> = info
            .coordinates
            .iter()
            .map(|c| c.initial_velocity)
            .collect();
        let run = run(model, &q0, &qd0);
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
