//! The analyses read a model's roles, never its names: the design model with every name
//! translated (`model-spec/ontwerp.yaml`) gives the design model's crash, linearization and
//! estimators; and a model that lacks a role an analysis needs is refused, naming the role, the
//! analysis and where the spec declares its roles.

use std::path::PathBuf;
use std::sync::OnceLock;

use occupant_analysis::crash::settle;
use occupant_analysis::crash::{
    run_crash, to_g, CrashResult, CrashSettings, Pulse, Restraint, TRACKING_START,
};
use occupant_analysis::estimation::{run_ekf, run_lti_estimator, EstimationSettings};
use occupant_analysis::identification::{
    crash_responses, replay_experiment, replay_integrator, scale_occupant,
};
use occupant_analysis::identification::{OccupantScaling, PERCENTILES};
use occupant_analysis::roles::{self, Role};
use occupant_analysis::scan::scan_operating_points;
use occupant_generated::{Model, ModelInfo};
use occupant_runtime::linear::{design_estimator, linearize, Drift, NoiseWeights};
use occupant_runtime::{System, Workspace};

fn pulse() -> Pulse {
    Pulse::read_csv(
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../model-spec/pulses/frontal_15ms.csv"),
    )
    .unwrap()
}

fn model(name: &str) -> &'static (dyn Model + Sync) {
    occupant_generated::model(name).unwrap_or_else(|| panic!("the {name} model is generated"))
}

/// The controlled and the locked crash of a model.
fn crashes(name: &str) -> [CrashResult; 2] {
    let system = System::new(model(name));
    let settings = CrashSettings::default();
    [Restraint::paper_controller(), Restraint::locked()]
        .map(|r| run_crash(&system, &pulse(), &r, &settings).unwrap())
}

fn design_crashes() -> &'static [CrashResult; 2] {
    static RUNS: OnceLock<[CrashResult; 2]> = OnceLock::new();
    RUNS.get_or_init(|| crashes("design"))
}

fn renamed_crashes() -> &'static [CrashResult; 2] {
    static RUNS: OnceLock<[CrashResult; 2]> = OnceLock::new();
    RUNS.get_or_init(|| crashes("ontwerp"))
}

/// The injury criteria, excursion, peak belt force and tracking error of a crash.
fn figures(run: &CrashResult) -> [f64; 6] {
    [
        to_g(run.chest_peak().unwrap()),
        to_g(run.chest_a3ms_cumulative().unwrap()),
        to_g(run.chest_a3ms_single_window().unwrap()),
        run.chest_excursion().unwrap(),
        run.belt_force().iter().fold(0.0f64, |m, f| m.max(*f)) / 1e3,
        run.tracking_error(TRACKING_START),
    ]
}

#[test]
fn every_name_differs_in_the_renamed_model() {
    let (d, r) = (model("design").info(), model("ontwerp").info());
    let names = |i: &ModelInfo| -> Vec<&str> {
        i.coordinates
            .iter()
            .map(|c| c.name)
            .chain(i.parameters.iter().map(|p| p.name))
            .chain(i.inputs.iter().map(|x| x.name))
            .chain(i.outputs.iter().map(|o| o.name))
            .chain(i.elements.iter().map(|e| e.name))
            .chain(i.roles.occupant.unwrap().bodies.iter().copied())
            .collect()
    };
    let (dn, rn) = (names(d), names(r));
    assert_eq!(dn.len(), rn.len());
    for name in &rn {
        assert!(
            !dn.contains(name),
            "'{name}' is a name of the design model too"
        );
    }
    assert_ne!(d.name, r.name);
    // The same roles at the same places: the analyses see the same model.
    assert_eq!(
        (
            d.roles.belt_force,
            d.roles.belt_displacement,
            d.roles.seat_forces
        ),
        (
            r.roles.belt_force,
            r.roles.belt_displacement,
            r.roles.seat_forces
        )
    );
}

/// Both crashes of the renamed model give the design model's figures. The equations are the
/// same but not their rounding (their terms are ordered by name), so the integrator's steps
/// differ at rounding level: the figures agree to well within the crash's documented accuracy
/// (2e-3 g on peak and a3ms).
#[test]
fn renamed_model_gives_the_design_crash() {
    for (case, (d, r)) in ["controlled", "locked"]
        .iter()
        .zip(design_crashes().iter().zip(renamed_crashes()))
    {
        let (fd, fr) = (figures(d), figures(r));
        let labels = [
            "peak [g]",
            "a3ms cumulative [g]",
            "a3ms single [g]",
            "excursion [m]",
            "peak belt force [kN]",
            "tracking error",
        ];
        // Peak and a3ms within twice the crash's accuracy (each run is within 2e-3 g of the
        // converged answer); the tracking error, an RMS of the unfiltered chest signal, moves
        // with the rounding of the belt's slip reversal by a few tenths of a point.
        let tolerances = [4e-3, 4e-3, 4e-3, 1e-4, 0.01, 2e-3];
        for (((label, a), b), tolerance) in labels.iter().zip(fd).zip(fr).zip(tolerances) {
            println!("{case}: {label}: design {a:.6}, renamed {b:.6}");
            assert!(
                (a - b).abs() <= tolerance,
                "{case} {label}: design {a}, renamed {b}"
            );
        }
    }
}

/// The LTI model about the settled state, the scan's choice of operating point and the
/// estimators, both models on the design model's controlled crash (their own crashes differ at
/// rounding level, which the estimators' errors, set by spikes at the belt's slip reversal,
/// would amplify: see the crash's test above).
#[test]
fn renamed_model_gives_the_design_linearization_and_estimators() {
    let mut results = Vec::new();
    for name in ["design", "ontwerp"] {
        let system = System::new(model(name));
        let info = system.info();
        let channels = roles::linear_channels(info, "a test").unwrap();
        let run = &design_crashes()[0];
        let mut ws = Workspace::new(info);
        let lti = linearize(
            &system,
            &mut ws,
            &channels,
            0.0,
            run.q(0),
            &vec![0.0; info.nq()],
            &vec![0.0; info.nu()],
        )
        .unwrap();
        let scan = scan_operating_points(&system, run, &channels, &[0.0, 0.04]).unwrap();
        let design = design_estimator(
            &scan.best().model,
            NoiseWeights::default(),
            Drift::Dropped,
            1e-4,
        )
        .unwrap();
        let settings = EstimationSettings::default();
        let chest = info.roles.chest_resultant.unwrap();
        let score = |e: &occupant_analysis::estimation::Estimate| {
            e.rms_error(chest, 0.02, 0.14).unwrap() / e.peak(chest).unwrap()
        };
        let lti_error = score(&run_lti_estimator(&system, &design, run, &settings).unwrap());
        let ekf_error = score(&run_ekf(&system, &design, run, &settings).unwrap());
        results.push((lti, scan.best().model.time, lti_error, ekf_error));
    }
    let ((a, ta, la, ea), (b, tb, lb, eb)) = (&results[0], &results[1]);
    for (what, x, y) in [
        ("A", a.a.clone(), b.a.clone()),
        ("B", a.b(), b.b()),
        ("C", a.c(), b.c()),
        ("D", a.d(), b.d()),
    ] {
        // D is zero but for rounding (the chest's acceleration does not jump with the inputs).
        let scale = x.amax().max(1.0);
        let difference = (&x - &y).amax() / scale;
        println!("{what}: largest difference {difference:.1e} of the largest entry");
        assert!(difference < 1e-10, "{what} differs by {difference:e}");
    }
    assert_eq!(ta, tb, "the scan selects the same operating point");
    println!("LTI estimator {la:.6} / {lb:.6}, EKF {ea:.6} / {eb:.6}");
    // The two models' code differs in its names and so in the order of some sums: A agrees to
    // rounding (above), which the Riccati solve and the exact sampling of the stiff model
    // amplify to about 3e-9 of the LTI estimator's error.
    assert!((la - lb).abs() < 1e-8 * la && (ea - eb).abs() < 1e-8 * ea);
}

/// The design model with one role taken away.
struct Without {
    info: &'static ModelInfo,
}

impl Without {
    fn role(role: Role) -> Self {
        let mut info = *model("design").info();
        let before = info.roles;
        let r = &mut info.roles;
        match role {
            Role::BeltForce => r.belt_force = None,
            Role::CrashPulse => r.crash_pulse = None,
            Role::BeltPayout => r.belt_payout = None,
            Role::BeltDisplacement => r.belt_displacement = None,
            Role::ChestAcceleration => r.chest_acceleration = None,
            Role::ChestVerticalAcceleration => r.chest_vertical_acceleration = None,
            Role::ChestResultant => r.chest_resultant = None,
            Role::ChestPosition => r.chest_position = None,
            Role::PelvisHeight => r.pelvis_height = None,
            Role::HeadAcceleration => r.head_acceleration = None,
            Role::HeadVerticalAcceleration => r.head_vertical_acceleration = None,
            Role::PelvisAcceleration => r.pelvis_acceleration = None,
            Role::PelvisVerticalAcceleration => r.pelvis_vertical_acceleration = None,
            Role::ChestLateralAcceleration => r.chest_lateral_acceleration = None,
            Role::HeadLateralPosition => r.head_lateral_position = None,
            Role::ShoulderBelt => r.shoulder_belt = None,
            Role::PulseAngle => r.pulse_angle = None,
            Role::SeatForces => r.seat_forces = None,
            Role::Occupant => r.occupant = None,
        }
        assert_ne!(info.roles, before, "design does not declare {role:?}");
        Without {
            info: Box::leak(Box::new(info)),
        }
    }
}

impl Model for Without {
    fn info(&self) -> &'static ModelInfo {
        self.info
    }
    fn mass_matrix(&self, p: &[f64], q: &[f64], m: &mut [f64]) {
        model("design").mass_matrix(p, q, m)
    }
    fn bias_forces(&self, p: &[f64], q: &[f64], qd: &[f64], k: &mut [f64]) {
        model("design").bias_forces(p, q, qd, k)
    }
    fn nonconservative_forces(&self, p: &[f64], q: &[f64], qd: &[f64], u: &[f64], f: &mut [f64]) {
        model("design").nonconservative_forces(p, q, qd, u, f)
    }
    fn dynamics(&self, p: &[f64], q: &[f64], qd: &[f64], u: &[f64], m: &mut [f64], f: &mut [f64]) {
        model("design").dynamics(p, q, qd, u, m, f)
    }
    fn force_jacobians(
        &self,
        p: &[f64],
        q: &[f64],
        qd: &[f64],
        u: &[f64],
        df_dq: &mut [f64],
        df_dqd: &mut [f64],
        df_du: &mut [f64],
    ) {
        model("design").force_jacobians(p, q, qd, u, df_dq, df_dqd, df_du)
    }
    fn mass_matrix_derivative(&self, p: &[f64], q: &[f64], a: &[f64], dma_dq: &mut [f64]) {
        model("design").mass_matrix_derivative(p, q, a, dma_dq)
    }
    fn outputs(&self, p: &[f64], q: &[f64], qd: &[f64], qdd: &[f64], u: &[f64], y: &mut [f64]) {
        model("design").outputs(p, q, qd, qdd, u, y)
    }
    fn output_jacobians(
        &self,
        p: &[f64],
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        u: &[f64],
        dy_dq: &mut [f64],
        dy_dqd: &mut [f64],
        dy_dqdd: &mut [f64],
        dy_du: &mut [f64],
    ) {
        model("design").output_jacobians(p, q, qd, qdd, u, dy_dq, dy_dqd, dy_dqdd, dy_du)
    }
    fn energy(&self, p: &[f64], q: &[f64], qd: &[f64]) -> [f64; 2] {
        model("design").energy(p, q, qd)
    }
}

/// The message names the role, the analysis and the spec's `roles:` section.
fn refused(message: &str, role: Role, analysis: &str) {
    for part in [
        format!("roles.{}", role.key()),
        analysis.to_string(),
        "the `roles:` section of design.yaml".to_string(),
    ] {
        assert!(
            message.contains(&part),
            "the refusal for {role:?} lacks '{part}': {message}"
        );
    }
}

#[test]
fn each_analysis_refuses_a_model_without_a_role_it_needs() {
    let crash_roles = [
        Role::BeltForce,
        Role::CrashPulse,
        Role::BeltPayout,
        Role::ChestAcceleration,
        Role::ChestVerticalAcceleration,
        Role::ChestPosition,
        Role::PelvisHeight,
        Role::SeatForces,
    ];
    // The spatial roles (the chest's lateral axis, the head's lateral position, the pulse
    // angle, the belt across the shoulder) are design_3d's and reference_3d's, whose crashes
    // use them in tests/oblique_cli.rs; design declares every other role.
    let spatial = [
        Role::ChestLateralAcceleration,
        Role::HeadLateralPosition,
        Role::PulseAngle,
        Role::ShoulderBelt,
    ];
    for role in Role::ALL.into_iter().filter(|r| !spatial.contains(r)) {
        let without = Box::leak(Box::new(Without::role(role)));
        let system = System::new(&*without);
        let info = system.info();
        let crash = run_crash(
            &system,
            &pulse(),
            &Restraint::paper_controller(),
            &CrashSettings::default(),
        );
        match (crash_roles.contains(&role), &crash) {
            (true, Err(e)) => refused(&e.to_string(), role, "the crash"),
            (true, Ok(_)) => panic!("the crash ran without {role:?}"),
            (false, Err(e)) => panic!("the crash needs no {role:?} but failed: {e}"),
            (false, Ok(_)) => {}
        }
        let linear = roles::linear_channels(info, "the linearization");
        let linear_roles = [
            Role::BeltForce,
            Role::CrashPulse,
            Role::ChestAcceleration,
            Role::BeltDisplacement,
        ];
        match (linear_roles.contains(&role), linear) {
            (true, Err(e)) => refused(&e.to_string(), role, "the linearization"),
            (true, Ok(_)) => panic!("the linear channels need {role:?}"),
            (false, Err(e)) => panic!("the linear channels need no {role:?}: {e}"),
            (false, Ok(_)) => {}
        }
        let responses = crash_responses(&design_crashes()[0], "the design model").unwrap();
        let settling = settle(&System::new(model("design")), &CrashSettings::default()).unwrap();
        let replay = replay_experiment(&system, &responses, &settling, replay_integrator());
        let replay_roles = [
            Role::BeltForce,
            Role::CrashPulse,
            Role::BeltPayout,
            Role::ChestAcceleration,
            Role::BeltDisplacement,
        ];
        match (replay_roles.contains(&role), replay) {
            (true, Err(e)) => refused(&e.to_string(), role, "the replays"),
            (true, Ok(_)) => panic!("a replay ran without {role:?}"),
            (false, Err(e)) => panic!("a replay needs no {role:?} but failed: {e}"),
            (false, Ok(_)) => {}
        }
        let scaling: &OccupantScaling = &PERCENTILES[0];
        match (role == Role::Occupant, scale_occupant(&system, scaling)) {
            (true, Err(e)) => refused(&e.to_string(), role, "the occupant scaling"),
            (true, Ok(_)) => panic!("the occupant scaled without its bodies"),
            (false, Err(e)) => panic!("scaling needs no {role:?}: {e}"),
            (false, Ok(_)) => {}
        }
    }
}

/// A model whose spec has no `roles:` section is told to add one.
#[test]
fn a_model_without_roles_is_told_where_they_go() {
    let system = System::new(model("double_pendulum"));
    let e = run_crash(
        &system,
        &pulse(),
        &Restraint::locked(),
        &CrashSettings::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("declares no roles.") && e.contains("add a top-level `roles:` section"),
        "{e}"
    );
    assert!(e.contains("double_pendulum.yaml"), "{e}");
}
