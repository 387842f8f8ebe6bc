//! The spatial double pendulum (`model-spec/spatial_double_pendulum.yaml`) against MuJoCo, an
//! independent engine: `occupant eval --model spatial_double_pendulum` and MuJoCo's `mj_forward`
//! on the same model (`tests/mujoco/spatial_double_pendulum.xml`, each spherical joint three
//! hinges in one body) at random states must give the same mass matrix, accelerations and tip
//! position to 1e-10 relative. The spec's bungee spring is switched off (`k_bungee = 0`) for the
//! comparison; with it on, the accelerations must differ, so the comparison sees the forces.
//! MuJoCo comes from PyPI (tests/python-requirements.txt) in tests/run's environment.

mod common;

use std::path::Path;
use std::process::Command;

use common::{occupant, scratch};
use serde_json::{json, Value};

const MODEL: &str = "spatial_double_pendulum";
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

/// `eval` of the model at (q, qd) with the bungee's stiffness `k_bungee` (N/m).
fn eval(dir: &Path, q: &[f64], qd: &[f64], k_bungee: f64) -> Value {
    let file = dir.join("state.json");
    let state = json!({"q": q, "qd": qd, "parameters": {"k_bungee": k_bungee}});
    std::fs::write(&file, state.to_string()).unwrap();
    let run = occupant(&["eval", "--model", MODEL, "--state", file.to_str().unwrap()]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    serde_json::from_slice(&run.stdout).expect("eval prints JSON")
}

/// MuJoCo's M, qdd and the tip's position at `states` (tests/mujoco/forward.py); fails with
/// what to install when python3 or mujoco is missing.
fn mujoco(dir: &Path, states: &[Value]) -> Value {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/mujoco");
    let file = dir.join("states.json");
    std::fs::write(&file, Value::Array(states.to_vec()).to_string()).unwrap();
    // The Python of tests/run's environment (MuJoCo installed), else python3.
    let python = std::env::var("OCCUPANT_PYTHON").unwrap_or_else(|_| "python3".to_owned());
    let run = Command::new(&python)
        .arg(root.join("forward.py"))
        .arg(root.join("spatial_double_pendulum.xml"))
        .arg(&file)
        .arg("tip")
        .output()
        .unwrap_or_else(|e| {
            panic!("{python} is needed to run MuJoCo ({e}): run the tests with tests/run, which provisions it")
        });
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(
        !stderr.contains("No module named 'mujoco'"),
        "mujoco is needed for the spatial models' oracle: run the tests with tests/run, which installs it into target/python\n{stderr}"
    );
    assert!(run.status.success(), "forward.py failed:\n{stderr}");
    serde_json::from_slice(&run.stdout).expect("forward.py prints JSON")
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

#[test]
fn spatial_double_pendulum_matches_mujoco() {
    let dir = scratch("mujoco_spatial_double_pendulum");
    let mut rng = Rng(0x5eed_1234_abcd_0001);
    let mut ours = Vec::new();
    let mut states = Vec::new();
    for _ in 0..STATES {
        // Angles within 1.2 rad, clear of the sequences' singular middle angle (pi/2).
        let q: Vec<f64> = (0..6).map(|_| rng.uniform(1.2)).collect();
        let qd: Vec<f64> = (0..6).map(|_| rng.uniform(3.0)).collect();
        let report = eval(&dir, &q, &qd, 0.0);
        states.push(json!({"coordinates": report["coordinates"], "q": q, "qd": qd}));
        ours.push((report, q, qd));
    }
    let theirs = mujoco(&dir, &states);
    let version = theirs["mujoco"].as_str().unwrap_or("?").to_owned();
    let (mut worst_m, mut worst_qdd, mut worst_tip) = (0.0f64, 0.0f64, 0.0f64);
    for ((report, q, qd), mj) in ours.iter().zip(theirs["states"].as_array().unwrap()) {
        let y = &report["outputs"];
        let tip = [&y["tip_x"], &y["tip_y"], &y["tip_z"]].map(|v| v.as_f64().unwrap());
        let m = relative(&numbers(&report["M"]), &numbers(&mj["M"]));
        let qdd = relative(&numbers(&report["qdd"]), &numbers(&mj["qdd"]));
        let at = relative(&tip, &numbers(&mj["site"]));
        assert!(
            m <= TOLERANCE && qdd <= TOLERANCE && at <= TOLERANCE,
            "at q = {q:?}, qd = {qd:?}: M differs by {m:e}, qdd by {qdd:e}, the tip by {at:e} (relative) from MuJoCo {version}"
        );
        worst_m = worst_m.max(m);
        worst_qdd = worst_qdd.max(qdd);
        worst_tip = worst_tip.max(at);
    }
    println!(
        "{MODEL} against MuJoCo {version} at {STATES} random states: M {worst_m:.1e}, qdd \
         {worst_qdd:.1e}, tip position {worst_tip:.1e} (max relative)"
    );

    // The comparison sees the forces: the bungee's pull changes qdd well beyond the tolerance.
    let (_, q, qd) = &ours[0];
    let sprung = eval(&dir, q, qd, 20.0);
    let first = &theirs["states"][0];
    let difference = relative(&numbers(&sprung["qdd"]), &numbers(&first["qdd"]));
    assert!(
        difference > 1e-3,
        "the bungee changes qdd by only {difference:e}"
    );
}
