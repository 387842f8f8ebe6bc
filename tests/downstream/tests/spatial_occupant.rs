//! The spatial design model's symmetry (`model-spec/design_3d.yaml`): its bodies, joints and
//! contacts are mirror-symmetric about the x-z plane and only the belt, over the left shoulder,
//! is not. With the belt's stiffness and damping at zero, a frontal pulse keeps the occupant in
//! its plane (every lateral coordinate and the chest's and head's y below 1e-9 in 100 ms of
//! throw towards the knee bolster); with the belt it does not (the control of the check). The
//! issue's variant with a belt over both shoulders is not built: it would be a second model of
//! design_3d's size.

mod common;

use occupant_generated::design_3d::Design3d;
use occupant_generated::Model;
use occupant_runtime::{
    simulate, AbsoluteTolerance, ConstantInputs, DormandPrince, Method, SimulationSettings, System,
    Trajectory,
};

/// The coordinates that leave the plane, and the outputs that measure it (m).
const LATERAL: [&str; 7] = [
    "y_pelvis",
    "roll_pelvis",
    "yaw_pelvis",
    "lumbar_bending",
    "lumbar_twist",
    "neck_bending",
    "neck_twist",
];
const LATERAL_OUTPUTS: [&str; 2] = ["chest_y", "head_y"];

/// `duration` s under a constant frontal pulse of 150 m/s^2 (15 g), no belt force input.
fn throw(system: &System, duration: f64) -> Trajectory {
    let (q0, qd0) = system.initial_state();
    let inputs = ConstantInputs::new(system.info(), vec![0.0, 150.0]).unwrap();
    let settings = SimulationSettings {
        duration,
        output_interval: 1e-3,
        method: Method::DormandPrince(DormandPrince {
            rtol: 1e-9,
            atol: AbsoluteTolerance::Uniform(1e-12),
            max_steps: 5_000_000,
            ..DormandPrince::default()
        }),
    };
    simulate(system, &inputs, &q0, &qd0, &settings).unwrap_or_else(|e| panic!("{e}"))
}

/// The largest |value| of the lateral coordinates and outputs over the run, and where.
fn out_of_plane(run: &Trajectory) -> (f64, &'static str) {
    let info = run.info();
    let mut worst = (0.0, "-");
    for k in 0..run.len() {
        for name in LATERAL {
            let i = info
                .coordinates
                .iter()
                .position(|c| c.name == name)
                .unwrap();
            if run.q(k)[i].abs() > worst.0 {
                worst = (run.q(k)[i].abs(), name);
            }
        }
        for name in LATERAL_OUTPUTS {
            let i = info.outputs.iter().position(|o| o.name == name).unwrap();
            if run.outputs(k)[i].abs() > worst.0 {
                worst = (run.outputs(k)[i].abs(), name);
            }
        }
    }
    worst
}

#[test]
fn without_its_belt_the_spatial_occupant_stays_in_its_plane() {
    let model: &'static (dyn Model + Sync) = &Design3d;
    let unbelted = System::new(model)
        .with_param("k_belt", 0.0)
        .and_then(|s| s.with_param("c_belt", 0.0))
        .unwrap();
    let run = throw(&unbelted, 0.1);
    let x = run
        .info()
        .coordinates
        .iter()
        .position(|c| c.name == "x_pelvis")
        .unwrap();
    let forward = run.q(run.len() - 1)[x];
    let (lateral, what) = out_of_plane(&run);
    println!(
        "unbelted: pelvis {forward:.3} m forward, out of the plane at most {lateral:.1e} ({what})"
    );
    assert!(
        forward > 0.1,
        "the occupant did not move forward: {forward} m"
    );
    assert!(lateral < 1e-9, "{what} left the plane by {lateral}");

    // With the belt and no retractor (u = 0) the webbing runs out freely: 40 ms, before the
    // actuator reaches the D-ring.
    let belted = throw(&System::new(model), 0.04);
    let (lateral, what) = out_of_plane(&belted);
    println!(
        "belted over the left shoulder: out of the plane up to {lateral:.1e} ({what}) in 40 ms"
    );
    assert!(
        lateral > 1e-4,
        "the diagonal belt should pull the torso sideways: {lateral}"
    );
}
