//! The extended Kalman filter on a spatial model: `belt_3d` (a spherical pendulum held by a belt
//! over a D-ring) simulated from its initial state is the truth; the filter measures the bob's
//! position (x, y, z) and the belt's tension at the bob, each with a pseudo-random noise of
//! standard deviation 1e-4 (m, N), every millisecond, from an estimate whose three angles are
//! off by 0.05 to 0.1 rad and whose rates by 0.5 rad/s. Over the second half of the 1 s run
//! every angle and rate must be within a tenth of its initial error (angles) or 15 % (rates).
//! The tension is needed: the bob lies on the arm's axis, so its position does not show the
//! turn about that axis, which the belt, anchored off the axis, does (measured: from the
//! position alone the estimate drifts 0.7 rad away).

use nalgebra::{DMatrix, DVector};
use occupant_generated::belt_3d::Belt3d;
use occupant_generated::Model;
use occupant_runtime::estimation::ExtendedKalmanFilter;
use occupant_runtime::linear::NoiseWeights;
use occupant_runtime::{
    simulate, AbsoluteTolerance, ConstantInputs, DormandPrince, Method, SimulationSettings, System,
};

/// The sampling step of the measurement and the filter, s.
const STEP: f64 = 1e-3;
/// The measurement noise's standard deviation, m.
const SIGMA: f64 = 1e-4;

#[test]
fn the_ekf_estimates_a_spatial_pendulums_state_from_its_bob_and_belt() {
    let model: &'static (dyn Model + Sync) = &Belt3d;
    let system = System::new(model);
    let info = system.info();
    let (q0, qd0) = system.initial_state();
    let inputs = ConstantInputs::new(info, Vec::new()).unwrap();
    let settings = SimulationSettings {
        duration: 1.0,
        output_interval: STEP,
        method: Method::DormandPrince(DormandPrince {
            rtol: 1e-11,
            atol: AbsoluteTolerance::Uniform(1e-12),
            max_steps: 1_000_000,
            ..DormandPrince::default()
        }),
    };
    let truth = simulate(&system, &inputs, &q0, &qd0, &settings).unwrap();
    let measured: Vec<usize> = ["bob_x", "bob_y", "bob_z", "bob_span_tension"]
        .iter()
        .map(|n| info.outputs.iter().position(|o| o.name == *n).unwrap())
        .collect();
    let error0 = [0.05, -0.05, 0.1, 0.5, -0.5, 0.5];
    let x0 = DVector::from_iterator(
        6,
        (0..6).map(|i| [q0.as_slice(), qd0.as_slice()].concat()[i] + error0[i]),
    );
    let p0 = DMatrix::from_diagonal(&DVector::from_iterator(6, error0.iter().map(|e| e * e)));
    let weights = NoiseWeights {
        position: 1e-6,
        velocity: 1e-2,
        measurement: SIGMA,
    };
    let mut ekf = ExtendedKalmanFilter::new(&system, &measured, STEP, weights, x0, p0);
    // A reproducible uniform noise of standard deviation SIGMA (xorshift64*).
    let mut seed: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut noise = || {
        seed ^= seed >> 12;
        seed ^= seed << 25;
        seed ^= seed >> 27;
        let unit = (seed.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64;
        SIGMA * 3f64.sqrt() * (2.0 * unit - 1.0)
    };
    let mut outputs = vec![0.0; info.ny()];
    let mut worst_late = [0.0f64; 6];
    for k in 0..truth.len() {
        let t = truth.times()[k];
        let y: Vec<f64> = measured
            .iter()
            .map(|&i| truth.outputs(k)[i] + noise())
            .collect();
        let estimate = ekf.state().clone();
        if t >= 0.5 {
            let actual = [truth.q(k), truth.qd(k)].concat();
            for i in 0..6 {
                worst_late[i] = worst_late[i].max((estimate[i] - actual[i]).abs());
            }
        }
        ekf.step(t, &[], &y, &mut outputs).unwrap();
    }
    println!(
        "belt_3d EKF from the bob's position and the belt's tension: largest error over 0.5 to 1 s: angles {:.1e}, \
         {:.1e}, {:.1e} rad, rates {:.1e}, {:.1e}, {:.1e} rad/s (initial {error0:?})",
        worst_late[0], worst_late[1], worst_late[2], worst_late[3], worst_late[4], worst_late[5]
    );
    for i in 0..6 {
        let fraction = if i < 3 { 0.1 } else { 0.15 };
        assert!(
            worst_late[i] < fraction * error0[i].abs(),
            "state {i}: error {} after 0.5 s, initially {}",
            worst_late[i],
            error0[i]
        );
    }
}
