//! The spatial design model's symmetry (`model-spec/design_3d.yaml`): its bodies, joints and
//! contacts are mirror-symmetric about the x-z plane and only the belt, over the left shoulder,
//! is not. With the belt's stiffness and damping at zero, a frontal pulse keeps the occupant in
//! its plane (every lateral coordinate and the chest's and head's y below 1e-9 in 100 ms of
//! throw towards the knee bolster); with the belt it does not (the control of the check). The
//! symmetric variant, `design_3d_harness.yaml` (a belt over each shoulder from one retractor),
//! stays in its plane through the whole controlled crash, settling included, while its straps
//! carry kilonewtons.

mod common;

use occupant_analysis::crash::{
    condition, run_crash, CrashSettings, Pulse, RecordOptions, Restraint,
};
use occupant_generated::design_3d::Design3d;
use occupant_generated::design_3d_harness::Design3dHarness;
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
    lateral_extreme(run.info(), run.len(), |k| run.q(k), |k| run.outputs(k))
}

/// The largest |value| of the lateral coordinates (q at sample k) and outputs (y at sample k)
/// over `samples` samples of a run of the model `info`, and where.
fn lateral_extreme<'r>(
    info: &occupant_generated::ModelInfo,
    samples: usize,
    q: impl Fn(usize) -> &'r [f64],
    y: impl Fn(usize) -> &'r [f64],
) -> (f64, &'static str) {
    let mut worst = (0.0, "-");
    for k in 0..samples {
        for name in LATERAL {
            let i = info
                .coordinates
                .iter()
                .position(|c| c.name == name)
                .unwrap();
            if q(k)[i].abs() > worst.0 {
                worst = (q(k)[i].abs(), name);
            }
        }
        for name in LATERAL_OUTPUTS {
            let i = info.outputs.iter().position(|o| o.name == name).unwrap();
            if y(k)[i].abs() > worst.0 {
                worst = (y(k)[i].abs(), name);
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

/// A belt over each shoulder: the controlled crash on the bundled default pulse (settling,
/// the paper's controller) leaves the occupant in its plane to 1e-9 m and rad, and the two
/// straps carry the same force at every sample, which reaches kilonewtons.
#[test]
fn with_a_belt_over_each_shoulder_the_spatial_occupant_stays_in_its_plane() {
    let system = System::new(&Design3dHarness);
    let (pulse, _) = condition(
        &Pulse::bundled_default().unwrap(),
        &RecordOptions::default(),
    )
    .unwrap();
    let run = run_crash(
        &system,
        &pulse,
        &Restraint::paper_controller(),
        &CrashSettings::default(),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let info = system.info();
    let (lateral, what) = lateral_extreme(info, run.len(), |k| run.q(k), |k| run.outputs(k));
    let output = |name: &str| info.outputs.iter().position(|o| o.name == name).unwrap();
    let (left, right) = (output("F_strap_left"), output("F_strap_right"));
    let (mut peak, mut apart) = (0.0_f64, 0.0_f64);
    for k in 0..run.len() {
        let y = run.outputs(k);
        peak = peak.max(y[left]);
        apart = apart.max((y[left] - y[right]).abs());
    }
    let chest = output("chest_x");
    let excursion = run.outputs(run.len() - 1)[chest] - run.outputs(0)[chest];
    println!(
        "harness, controlled crash: out of the plane at most {lateral:.1e} ({what}); straps up to \
         {peak:.0} N, apart by {apart:.1e} N; chest {excursion:.3} m forward at the end"
    );
    assert!(peak > 1e3, "the straps carry {peak} N");
    assert!(apart <= 1e-9 * peak, "the straps differ by {apart} N");
    assert!(lateral < 1e-9, "{what} left the plane by {lateral}");
}
