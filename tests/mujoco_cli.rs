//! The spatial models against MuJoCo, an independent engine: `occupant eval --model NAME` and
//! MuJoCo's `mj_forward` on the same model (`tests/mujoco/NAME.xml`: each spherical joint three
//! hinges in one body, a free joint three slides and three hinges) at random states must give the
//! same mass matrix, accelerations and a point's position to 1e-10 relative.
//! `spatial_double_pendulum` (full inertia tensors, zyx and xyz spherical joints) is compared with
//! its bungee spring switched off (`k_bungee = 0`; MuJoCo has no such spring), and its motion
//! over 1 s like the chain's (below);
//! `spatial_slider_arm` (a free joint, a revolute about a tilted axis with a spring and damper,
//! a prismatic along a tilted axis) with everything; `spatial_chain10` (ten links on hinges
//! about alternating axes) with everything, and its motion over 1 s from the spec's initial state
//! (`occupant simulate`, Dormand-Prince at rtol 1e-12) against MuJoCo's RK4 at a 0.1 ms step;
//! `universal_pendulum` (two universal joints, each two hinges in one body) with everything;
//! `tumbling_ellipsoid` in contact with its floor, the contact's force applied in MuJoCo at the
//! support point (`tests/mujoco/contact.py`), and its 1 s of bouncing off the floor (`simulate
//! --method rk4` against the same RK4 over MuJoCo's forward dynamics with that force). A
//! spoiled parameter (the bungee on, the hinge's spring off, gravity changed) must make the
//! accelerations differ, so the comparison sees the forces.
//! MuJoCo comes from PyPI (tests/python-requirements.txt) in tests/run's environment.

mod common;

use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::Command;

use common::{occupant, scratch, simulate_tight};
use serde_json::{json, Value};

/// The largest difference allowed, relative to the largest entry of each array.
const TOLERANCE: f64 = 1e-10;
/// Random states compared.
const STATES: usize = 8;

/// xorshift64*: uniform numbers in [-r, r), reproducible.
struct Rng(u64);

impl Rng {
    fn uniform(&mut self, r: f64) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let unit = (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64;
        r * (2.0 * unit - 1.0)
    }
}

/// A model compared: its MJCF's site at the point whose `x`, `y`, `z` outputs are named (the
/// first of them), the parameters set for the comparison, and the ones that must spoil it;
/// `forces`: whether the MJCF has the model's forces, so that qdd compares too (else M and the
/// point only, and the spoiled parameters must change M).
struct Comparison {
    model: &'static str,
    coordinates: usize,
    site: &'static str,
    point: &'static [&'static str],
    parameters: Value,
    spoiled: Value,
    forces: bool,
}

/// `eval` of `model` at (q, qd) with the `parameters` (an object by name).
fn eval(dir: &Path, model: &str, q: &[f64], qd: &[f64], parameters: &Value) -> Value {
    let file = dir.join("state.json");
    let state = json!({"q": q, "qd": qd, "parameters": parameters});
    std::fs::write(&file, state.to_string()).unwrap();
    let run = occupant(&["eval", "--model", model, "--state", file.to_str().unwrap()]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    serde_json::from_slice(&run.stdout).expect("eval prints JSON")
}

/// MuJoCo's M, qdd and the site's position at `states` (tests/mujoco/forward.py).
fn mujoco(dir: &Path, c: &Comparison, states: &[Value]) -> Value {
    let file = dir.join("states.json");
    std::fs::write(&file, Value::Array(states.to_vec()).to_string()).unwrap();
    let model = mujoco_model(c.model);
    python(
        "forward.py",
        &[model.as_os_str(), file.as_os_str(), c.site.as_ref()],
    )
}

/// The MJCF of `model`.
fn mujoco_model(model: &str) -> PathBuf {
    mujoco_dir().join(format!("{model}.xml"))
}

fn mujoco_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/mujoco")
}

/// The JSON that the script `tests/mujoco/{script}` prints when run with `args`; fails with
/// what to install when python3 or mujoco is missing.
fn python(script: &str, args: &[&OsStr]) -> Value {
    // The Python of tests/run's environment (MuJoCo installed), else python3.
    let python = std::env::var("OCCUPANT_PYTHON").unwrap_or_else(|_| "python3".to_owned());
    let run = Command::new(&python)
        .arg(mujoco_dir().join(script))
        .args(args)
        .output()
        .unwrap_or_else(|e| {
            panic!("{python} is needed to run MuJoCo ({e}): run the tests with tests/run, which provisions it")
        });
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(
        !stderr.contains("No module named 'mujoco'"),
        "mujoco is needed for the spatial models' oracle: run the tests with tests/run, which installs it into target/python\n{stderr}"
    );
    assert!(run.status.success(), "{script} failed:\n{stderr}");
    serde_json::from_slice(&run.stdout).unwrap_or_else(|e| panic!("{script} prints JSON: {e}"))
}

fn numbers(v: &Value) -> Vec<f64> {
    match v {
        Value::Array(items) => items.iter().flat_map(numbers).collect(),
        Value::Number(x) => vec![x.as_f64().unwrap()],
        other => panic!("not a number: {other}"),
    }
}

/// max |a - b| / max |b|.
fn relative(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = b.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let worst = a
        .iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    worst / scale
}

fn compare(c: &Comparison) {
    let dir = scratch(&format!("mujoco_{}", c.model));
    let mut rng = Rng(0x5eed_1234_abcd_0001);
    let mut ours = Vec::new();
    let mut states = Vec::new();
    for _ in 0..STATES {
        // Angles (and translations, m) within 1.2, clear of the sequences' singular middle
        // angle (pi/2).
        let q: Vec<f64> = (0..c.coordinates).map(|_| rng.uniform(1.2)).collect();
        let qd: Vec<f64> = (0..c.coordinates).map(|_| rng.uniform(3.0)).collect();
        let report = eval(&dir, c.model, &q, &qd, &c.parameters);
        states.push(json!({"coordinates": report["coordinates"], "q": q, "qd": qd}));
        ours.push((report, q, qd));
    }
    let theirs = mujoco(&dir, c, &states);
    let version = theirs["mujoco"].as_str().unwrap_or("?").to_owned();
    let (mut worst_m, mut worst_qdd, mut worst_point) = (0.0f64, 0.0f64, 0.0f64);
    for ((report, q, qd), mj) in ours.iter().zip(theirs["states"].as_array().unwrap()) {
        let y = &report["outputs"];
        let point: Vec<f64> = c.point.iter().map(|n| y[n].as_f64().unwrap()).collect();
        let m = relative(&numbers(&report["M"]), &numbers(&mj["M"]));
        let qdd = if c.forces {
            relative(&numbers(&report["qdd"]), &numbers(&mj["qdd"]))
        } else {
            0.0
        };
        let at = relative(&point, &numbers(&mj["site"])[..point.len()]);
        assert!(
            m <= TOLERANCE && qdd <= TOLERANCE && at <= TOLERANCE,
            "{}: at q = {q:?}, qd = {qd:?}: M differs by {m:e}, qdd by {qdd:e}, the point by {at:e} (relative) from MuJoCo {version}",
            c.model
        );
        worst_m = worst_m.max(m);
        worst_qdd = worst_qdd.max(qdd);
        worst_point = worst_point.max(at);
    }
    let qdd = if c.forces {
        format!("qdd {worst_qdd:.1e}")
    } else {
        "qdd not compared".to_owned()
    };
    println!(
        "{} against MuJoCo {version} at {STATES} random states: M {worst_m:.1e}, {qdd}, {} \
         position {worst_point:.1e} (max relative)",
        c.model, c.site
    );

    // The comparison sees the forces (or the inertia): the spoiled parameters change qdd (or M)
    // beyond the tolerance.
    let (_, q, qd) = &ours[0];
    let spoiled = eval(&dir, c.model, q, qd, &c.spoiled);
    let first = &theirs["states"][0];
    let seen = if c.forces { "qdd" } else { "M" };
    let difference = relative(&numbers(&spoiled[seen]), &numbers(&first[seen]));
    assert!(
        difference > 1e-3,
        "{}: {} changes {seen} by only {difference:e}",
        c.model,
        c.spoiled
    );
}

#[test]
fn spatial_double_pendulum_matches_mujoco() {
    compare(&Comparison {
        model: "spatial_double_pendulum",
        coordinates: 6,
        site: "tip",
        point: &["tip_x", "tip_y", "tip_z"],
        parameters: json!({"k_bungee": 0.0}),
        spoiled: json!({"k_bungee": 20.0}),
        forces: true,
    });
}

#[test]
fn spatial_slider_arm_matches_mujoco() {
    compare(&Comparison {
        model: "spatial_slider_arm",
        coordinates: 8,
        site: "com",
        point: &["slider_x", "slider_y", "slider_z"],
        parameters: json!({}),
        spoiled: json!({"k_arm": 0.0}),
        forces: true,
    });
}

#[test]
fn spatial_chain10_matches_mujoco() {
    compare(&Comparison {
        model: "spatial_chain10",
        coordinates: 10,
        site: "tip",
        point: &["tip_x", "tip_y", "tip_z"],
        parameters: json!({}),
        spoiled: json!({"g": 9.0}),
        forces: true,
    });
}

/// The spatial occupant's rigid-body tree (tests/mujoco/design_3d.xml): M and the chest
/// accelerometer's x and y (its outputs chest_x, chest_y). Its contacts, belt and joint springs
/// are not in the MJCF, so qdd is not compared.
#[test]
fn design_3d_mass_matrix_matches_mujoco() {
    compare(&Comparison {
        model: "design_3d",
        coordinates: 18,
        site: "accelerometer",
        point: &["chest_x", "chest_y"],
        parameters: json!({}),
        spoiled: json!({"m_head": 5.0}),
        forces: false,
    });
}

#[test]
fn universal_pendulum_matches_mujoco() {
    compare(&Comparison {
        model: "universal_pendulum",
        coordinates: 4,
        site: "tip",
        point: &["tip_x", "tip_y", "tip_z"],
        parameters: json!({}),
        spoiled: json!({"g": 9.0}),
        forces: true,
    });
}

/// MuJoCo's fixed step for the pendulums' trajectories, s: its RK4's error over 1 s is then far
/// below the tolerance.
const RK4_STEP: f64 = 1e-4;
/// The coordinates along the two trajectories stay within this, rad or m. The two engines'
/// accelerations agree to 1e-13 relative or better at any state; over 1 s the motion amplifies
/// that rounding to 2e-12 (the pendulums) and 2e-13 (the ellipsoid's bounces): this leaves
/// fifty times the largest.
const TRAJECTORY_TOLERANCE: f64 = 1e-10;

/// 1 s of `spatial_chain10` from the spec's initial state (every hinge turned, at rest): the
/// coordinates that `occupant simulate` records every 0.1 s against MuJoCo's RK4 at 0.1 ms.
#[test]
fn spatial_chain10_moves_as_in_mujoco() {
    let names: Vec<String> = (1..=10).map(|i| format!("hinge{i}")).collect();
    moves_as_in_mujoco(&Motion::pendulum("spatial_chain10", names, &[]));
}

#[test]
fn spatial_double_pendulum_moves_as_in_mujoco() {
    let names: Vec<String> = [
        "shoulder_rz",
        "shoulder_ry",
        "shoulder_rx",
        "elbow_rx",
        "elbow_ry",
        "elbow_rz",
    ]
    .map(str::to_owned)
    .to_vec();
    moves_as_in_mujoco(&Motion::pendulum(
        "spatial_double_pendulum",
        names,
        &["--param", "k_bungee=0"],
    ));
}

/// A model's motion over 1 s from the spec's initial state: `occupant simulate` against
/// `tests/mujoco/trajectory.py` from the same state, compared at every `interval` in the
/// coordinates `names` (MuJoCo's joints of the same names).
struct Motion {
    model: &'static str,
    names: Vec<String>,
    /// `simulate`'s arguments after 1 s of Dormand-Prince at rtol 1e-12 ([`simulate_tight`]):
    /// parameters, another method.
    extra: Vec<String>,
    interval: f64,
    /// MuJoCo's fixed step, s.
    step: f64,
    /// The floor contact's law (as `tests/mujoco/contact.py` takes it): MuJoCo's motion is then
    /// trajectory.py's classical RK4 over `mj_forward` with the contact's force at each stage.
    /// Without, MuJoCo's own RK4.
    law: Option<Value>,
}

impl Motion {
    /// Dormand-Prince at rtol 1e-12 against MuJoCo's RK4 at [`RK4_STEP`], every 0.1 s.
    fn pendulum(model: &'static str, names: Vec<String>, extra: &[&str]) -> Self {
        Motion {
            model,
            names,
            extra: extra.iter().map(|&a| a.to_owned()).collect(),
            interval: 0.1,
            step: RK4_STEP,
            law: None,
        }
    }
}

/// What [`moves_as_in_mujoco`] compared: our samples (`simulate`'s columns by name) and MuJoCo's
/// (trajectory.py's JSON), and the largest difference in the coordinates.
struct Moved {
    header: Vec<String>,
    rows: Vec<Vec<f64>>,
    theirs: Value,
    worst: f64,
}

impl Moved {
    fn column(&self, name: &str) -> Vec<f64> {
        let i = self
            .header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name}"));
        self.rows.iter().map(|r| r[i]).collect()
    }
}

/// Asserts that the coordinates of the motion `m` stay within [`TRAJECTORY_TOLERANCE`] of
/// MuJoCo's at every sample and that they travel more than 0.5 (rad or m).
fn moves_as_in_mujoco(m: &Motion) -> Moved {
    let model = m.model;
    let interval = m.interval.to_string();
    let mut args = vec!["--output-interval", &interval];
    args.extend(m.extra.iter().map(String::as_str));
    let (header, rows) = simulate_tight(&format!("mujoco_trajectory_{model}"), model, &args);
    let mut moved = Moved {
        header,
        rows,
        theirs: Value::Null,
        worst: 0.0,
    };
    let columns: Vec<Vec<f64>> = m.names.iter().map(|n| moved.column(n)).collect();
    let q: Vec<Vec<f64>> = (0..moved.rows.len())
        .map(|k| columns.iter().map(|c| c[k]).collect())
        .collect();
    let qd: Vec<f64> = m
        .names
        .iter()
        .map(|n| moved.column(&format!("d_{n}"))[0])
        .collect();
    let times = moved.column("t");
    let samples = (1.0 / m.interval).round() as usize + 1;
    assert!(
        (times[times.len() - 1] - 1.0).abs() < 1e-12 && times.len() == samples,
        "simulate recorded {times:?}"
    );
    let file = scratch(&format!("mujoco_rk4_{model}")).join("run.json");
    let mut run =
        json!({"coordinates": m.names, "q": q[0], "qd": qd, "step": m.step, "times": times});
    if let Some(law) = &m.law {
        run["law"] = law.clone();
    }
    std::fs::write(&file, run.to_string()).unwrap();
    let xml = mujoco_model(model);
    moved.theirs = python("trajectory.py", &[xml.as_os_str(), file.as_os_str()]);
    let version = moved.theirs["mujoco"].as_str().unwrap_or("?").to_owned();
    let mut travel = 0.0f64;
    for ((t, ours), mj) in times
        .iter()
        .zip(&q)
        .zip(moved.theirs["q"].as_array().unwrap())
    {
        let mj = numbers(mj);
        let difference = ours
            .iter()
            .zip(&mj)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        assert!(
            difference <= TRAJECTORY_TOLERANCE,
            "{model} at t = {t} s: q differs from MuJoCo {version}'s by {difference:e}"
        );
        moved.worst = moved.worst.max(difference);
        travel = travel.max(
            ours.iter()
                .zip(&q[0])
                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs())),
        );
    }
    let theirs = match m.law {
        None => "RK4",
        Some(_) => "forward dynamics with the contact (RK4)",
    };
    println!(
        "{model} over 1 s against MuJoCo {version}'s {theirs} at {} s: q within {:.1e} (the \
         coordinates travel up to {travel:.2} rad or m)",
        m.step, moved.worst
    );
    assert!(travel > 0.5, "{model} hardly moved ({travel})");
    moved
}

/// The ellipsoid's floor contact against MuJoCo: at random states in contact (random
/// orientations within 1.2 rad, the centre 0.03 to 0.15 m above the floor, which the ellipsoid
/// reaches 0.05 to 0.15 m below it by its orientation, random velocities; states out of contact
/// are drawn again), `eval`'s qdd and normal force against MuJoCo's qacc with the contact's force,
/// evaluated by `tests/mujoco/contact.py` from MuJoCo's kinematics, applied at the support point:
/// the generalized forces of the normal force and of the tangent-plane friction, and their sum
/// with the inertial and gravitational ones, by another engine. Without friction the two must
/// differ, so the comparison sees the friction.
#[test]
fn tumbling_ellipsoid_contact_matches_mujoco() {
    let model = "tumbling_ellipsoid";
    let dir = scratch("mujoco_contact");
    let mut rng = Rng(0x5eed_c0de_e111_0001);
    let (mut ours, mut states) = (Vec::new(), Vec::new());
    while ours.len() < STATES {
        let mut q: Vec<f64> = (0..6).map(|_| rng.uniform(1.2)).collect();
        q[2] = 0.09 + rng.uniform(0.06);
        let qd: Vec<f64> = (0..6).map(|_| rng.uniform(2.0)).collect();
        let report = eval(&dir, model, &q, &qd, &json!({}));
        if report["outputs"]["floor_force"].as_f64().unwrap() <= 0.0 {
            continue;
        }
        states.push(json!({"coordinates": report["coordinates"], "q": q, "qd": qd}));
        ours.push((report, q, qd));
    }
    let file = dir.join("states.json");
    std::fs::write(&file, Value::Array(states).to_string()).unwrap();
    let law = dir.join("law.json");
    let parameter = |name: &str| ours[0].0["parameters"][name].as_f64().unwrap();
    std::fs::write(&law, ellipsoid_law(&ours[0].0).to_string()).unwrap();
    let theirs = python(
        "contact.py",
        &[
            mujoco_model(model).as_os_str(),
            file.as_os_str(),
            law.as_os_str(),
        ],
    );
    let version = theirs["mujoco"].as_str().unwrap_or("?").to_owned();
    let (mut worst_qdd, mut worst_force, mut deepest) = (0.0f64, 0.0f64, 0.0f64);
    for ((report, q, qd), mj) in ours.iter().zip(theirs["states"].as_array().unwrap()) {
        let force = report["outputs"]["floor_force"].as_f64().unwrap();
        let normal = mj["normal"].as_f64().unwrap();
        let qdd = relative(&numbers(&report["qdd"]), &numbers(&mj["qdd"]));
        let f = (force - normal).abs() / normal;
        assert!(
            qdd <= TOLERANCE && f <= TOLERANCE,
            "at q = {q:?}, qd = {qd:?}: qdd differs by {qdd:e}, the normal force ({force} N) by \
             {f:e} (relative) from MuJoCo {version} with the contact applied"
        );
        worst_qdd = worst_qdd.max(qdd);
        worst_force = worst_force.max(f);
        deepest = deepest.max(normal / parameter("k_floor"));
    }
    println!(
        "{model} in contact against MuJoCo {version} at {STATES} random states (up to {:.1} mm \
         deep): qdd {worst_qdd:.1e}, normal force {worst_force:.1e} (max relative)",
        deepest * 1e3
    );
    let (_, q, qd) = &ours[0];
    let frictionless = eval(&dir, model, q, qd, &json!({"mu_floor": 0.0}));
    let difference = relative(
        &numbers(&frictionless["qdd"]),
        &numbers(&theirs["states"][0]["qdd"]),
    );
    assert!(
        difference > 1e-3,
        "without friction qdd changes by only {difference:e}"
    );
}

/// The regularization of the ellipsoid's friction, m/s: the spec's `friction_velocity` (its
/// default).
const FRICTION_VELOCITY: f64 = 0.01;

/// `tumbling_ellipsoid`'s floor contact as tests/mujoco/contact.py takes it, from the parameters
/// that an `eval` `report` lists.
fn ellipsoid_law(report: &Value) -> Value {
    let parameter = |name: &str| report["parameters"][name].as_f64().unwrap();
    let semi_axes = ["a_body", "b_body", "c_body"].map(parameter);
    json!({
        "body": "body",
        "semi_axes": semi_axes,
        "k": parameter("k_floor"),
        "mu": parameter("mu_floor"),
        "eps": FRICTION_VELOCITY,
    })
}

/// The fixed step of the ellipsoid's trajectory, ours and MuJoCo's, s. Against Dormand-Prince
/// at rtol 1e-12, RK4 is 5.5e-5 m off at this step and 4.9e-4 m at 0.1 ms (the force's kink at
/// touchdown leaves it about second order), but that error is the method's and the same in both
/// runs: the two agree to 1.6e-14 at this step, 1.8e-13 at 0.1 ms and 7.6e-14 at 25 us, rounding
/// amplified through the bounces (no trend with the step), far below the tolerance at each.
const CONTACT_STEP: f64 = 5e-5;

/// 1 s of `tumbling_ellipsoid` from the spec's initial state (the centre 0.2 m up, tilted,
/// sliding at 0.89 m/s, its angles turning at 1, -2 and 3 rad/s): it falls onto the floor and
/// bounces off it four times (no damping), rubbing each time, the friction slowing its slide. Ours is `simulate --method
/// rk4`, MuJoCo's the same RK4 at the same steps over its forward dynamics with the contact's
/// force from contact.py's law at each stage (MuJoCo's own contacts unused). Compared every 1 ms
/// in the coordinates and the normal force (to [`TOLERANCE`] of its largest). So that the check
/// cannot pass without the contact: the floor pushes at 20 samples (20 ms) or more, the slip in
/// contact (MuJoCo's) ranges over more than 0.1 m/s, and the centre's horizontal velocity, which
/// only the friction changes, changes by more than 0.1 m/s.
#[test]
fn tumbling_ellipsoid_moves_as_in_mujoco() {
    let model = "tumbling_ellipsoid";
    let report = eval(
        &scratch("mujoco_contact_law"),
        model,
        &[0.0; 6],
        &[0.0; 6],
        &json!({}),
    );
    let names = ["x", "y", "z", "yaw", "pitch", "roll"]
        .map(str::to_owned)
        .to_vec();
    let step = CONTACT_STEP.to_string();
    let moved = moves_as_in_mujoco(&Motion {
        model,
        names,
        extra: ["--method", "rk4", "--step", &step]
            .map(str::to_owned)
            .to_vec(),
        interval: 1e-3,
        step: CONTACT_STEP,
        law: Some(ellipsoid_law(&report)),
    });
    let force = moved.column("floor_force");
    let normal = numbers(&moved.theirs["normal"]);
    let difference = relative(&force, &normal);
    assert!(
        difference <= TOLERANCE,
        "{model}: the normal force along the trajectory differs from MuJoCo's by {difference:e} \
         of its largest"
    );
    let pushing = force.iter().filter(|&&f| f > 0.0).count();
    let peak = force.iter().fold(0.0f64, |m, &f| m.max(f));
    let (vx, vy) = (moved.column("d_x"), moved.column("d_y"));
    let last = vx.len() - 1;
    let braked = (vx[last] - vx[0]).hypot(vy[last] - vy[0]);
    let slip = numbers(&moved.theirs["slip"]);
    let slips = slip
        .iter()
        .zip(&normal)
        .filter(|(_, &n)| n > 0.0)
        .map(|(&s, _)| s);
    let (slowest, fastest) = slips.fold((f64::MAX, 0.0f64), |(lo, hi), s| (lo.min(s), hi.max(s)));
    println!(
        "{model}: the floor pushes at {pushing} of {} samples, up to {peak:.0} N (to \
         {difference:.1e} of it), the slip in contact from {slowest:.4} to {fastest:.2} m/s, \
         the friction changes the slide by {braked:.2} m/s",
        force.len()
    );
    assert!(
        pushing >= 20 && fastest - slowest > 0.1 && braked > 0.1,
        "{model}: the contact hardly acted (the floor pushes at {pushing} samples, the slip \
         from {slowest} to {fastest} m/s, the friction changes the slide by {braked} m/s)"
    );
}
