//! A spherical joint driven into the singular configuration of its rotation sequence stops the
//! simulation with an error that names the joint, the sequence, the time and the state, never a
//! NaN: the heavy top (`model-spec/heavy_top.yaml`, sequence zxz) started just off upright with
//! its nutation falling reaches nutation 0 at about the closed form's time.

use occupant_generated::heavy_top::HeavyTop;
use occupant_generated::Model;
use occupant_runtime::{
    simulate, AbsoluteTolerance, ConstantInputs, DormandPrince, Error, Method, SimulationSettings,
    SingularJoint, System, SINGULAR_CLEARANCE,
};

/// The top at nutation `theta0` (rad) falling towards upright at `rate` rad/s (negative), for
/// `duration` s.
fn fall(theta0: f64, rate: f64, duration: f64) -> occupant_runtime::Result<f64> {
    let model: &'static (dyn Model + Sync) = &HeavyTop;
    let system = System::new(model);
    let inputs = ConstantInputs::new(system.info(), Vec::new()).unwrap();
    let settings = SimulationSettings {
        duration,
        output_interval: 1e-4,
        method: Method::DormandPrince(DormandPrince {
            rtol: 1e-10,
            atol: AbsoluteTolerance::Uniform(1e-12),
            ..DormandPrince::default()
        }),
    };
    let run = simulate(
        &system,
        &inputs,
        &[0.0, theta0, 0.0],
        &[0.0, rate, 10.0],
        &settings,
    )?;
    let last = run.len() - 1;
    assert!(run
        .q(last)
        .iter()
        .chain(run.qd(last))
        .all(|x| x.is_finite()));
    Ok(run.q(last)[1])
}

#[test]
fn a_spherical_joint_at_its_singular_configuration_is_reported_by_name() {
    let (theta0, rate) = (0.02, -1.0);
    // Nutation 0 comes at about theta0 / |rate| = 20 ms (gravity and the spin bend the path
    // little over so short a time); the check stops the run within 1e-3 rad of it.
    let before = fall(theta0, rate, 0.015).expect("15 ms is short of the singularity");
    assert!(
        before > 0.0 && before < theta0,
        "nutation {before} rad at 15 ms"
    );
    let error = fall(theta0, rate, 0.05).expect_err("the top reaches upright");
    let message = error.to_string();
    println!("{message}");
    let Error::SingularJoint(singular) = error else {
        panic!("not a singular joint: {message}");
    };
    let SingularJoint {
        t,
        singularity,
        angle,
        clearance,
        ..
    } = *singular;
    let (joint, sequence) = (singularity.joint, singularity.sequence);
    assert_eq!((joint, sequence), ("pivot", "zxz"));
    assert!(clearance < SINGULAR_CLEARANCE && angle.abs() < 1.1 * SINGULAR_CLEARANCE);
    let expected = theta0 / -rate;
    assert!(
        (t - expected).abs() < 0.1 * expected,
        "reported at t = {t} s, expected near {expected} s"
    );
    assert!(
        message.contains("joint pivot") && message.contains("heavy_top.yaml"),
        "{message}"
    );
}
