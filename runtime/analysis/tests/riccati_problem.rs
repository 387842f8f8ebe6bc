//! The 22-state Kalman filter problem of `occupant-runtime`'s `tests/riccati.rs`: the design
//! model linearized at the settled state of the default crash, written to
//! `tests/data/riccati/design_22.json` (see the README there). Run by hand with
//! `cargo test -p occupant-analysis --release --test riccati_problem -- --ignored
//! dump_design_problem`, then regenerate the golden P with
//! `python3 tests/data/riccati/care_golden.py`.

use std::path::PathBuf;

use nalgebra::DMatrix;
use occupant_analysis::crash::{run_crash, CrashSettings, Pulse, Restraint};
use occupant_runtime::{state_jacobian, System, Workspace};

fn data_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/riccati")
}

/// A JSON array of rows.
fn to_json(m: &DMatrix<f64>) -> serde_json::Value {
    (0..m.nrows())
        .map(|i| m.row(i).iter().copied().collect::<Vec<_>>())
        .collect()
}

/// Writes tests/data/riccati/design_22.json: A of the design model linearized at the settled
/// state of the default crash (retractor locked, belt force u held, w = 0, qd = 0), C selecting
/// the belt payout, and the noise intensities W and V (see the README there).
#[test]
#[ignore = "regenerates tests/data/riccati/design_22.json"]
fn dump_design_problem() {
    let model = occupant_generated::model("design").unwrap();
    let system = System::new(model);
    let info = system.info();
    let pulse = Pulse::read_csv(
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../model-spec/pulses/frontal_15ms.csv"),
    )
    .unwrap();
    let run = run_crash(
        &system,
        &pulse,
        &Restraint::locked(),
        &CrashSettings::default(),
    )
    .unwrap();
    let settled = run.settling();
    assert!(settled.equilibrium);
    let inputs = [settled.belt_force, 0.0];
    let mut ws = Workspace::new(info);
    let a = state_jacobian(&system, &mut ws, 0.0, &settled.q, &settled.qd, &inputs)
        .unwrap()
        .a;
    let nq = info.nq();
    let belt = info.roles.belt_payout.unwrap();
    let mut c = DMatrix::zeros(1, 2 * nq);
    c[(0, belt)] = 1.0;
    let w = DMatrix::from_fn(2 * nq, 2 * nq, |i, j| match (i == j, i < nq) {
        (false, _) => 0.0,
        (true, true) => 1e-6,
        (true, false) => 1e-2,
    });
    let v = DMatrix::from_element(1, 1, 1e-8);
    let states: Vec<String> = (0..2 * nq)
        .map(|i| match i < nq {
            true => info.coordinates[i].name.to_owned(),
            false => format!("{}_rate", info.coordinates[i - nq].name),
        })
        .collect();
    let json = serde_json::json!({
        "description": "design model linearized at the settled state of the default crash",
        "states": states,
        "q": settled.q,
        "u": inputs,
        "a": to_json(&a),
        "c": to_json(&c),
        "w": to_json(&w),
        "v": to_json(&v),
    });
    let text = serde_json::to_string_pretty(&json).unwrap() + "\n";
    std::fs::write(data_dir().join("design_22.json"), text).unwrap();
}
