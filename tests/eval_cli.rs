//! `occupant eval` as a reference for other tools: numbers read and written exactly, the
//! Jacobians it prints against central differences of its own values (at rest too, where a
//! resultant takes its zero subgradient), and the entries of a state where the model is not
//! defined reported as undefined with the rest printed. No Symbolica here (`eval` only parses
//! the spec).

use std::path::PathBuf;

use serde_json::{json, Value};

mod common;
use common::{occupant, scratch};

/// Runs `eval` of `spec` at `state`: the JSON printed, or the error message.
fn eval(spec: &str, state: &Value, file: &PathBuf) -> Result<Value, String> {
    std::fs::write(file, serde_json::to_string(state).unwrap()).unwrap();
    let run = occupant(&["eval", spec, "--state", file.to_str().unwrap()]);
    if run.status.success() {
        Ok(serde_json::from_slice(&run.stdout).expect("JSON"))
    } else {
        Err(String::from_utf8_lossy(&run.stderr).into_owned())
    }
}

fn vector(value: &Value) -> Vec<f64> {
    value
        .as_array()
        .expect("an array")
        .iter()
        .map(|v| v.as_f64().expect("a number"))
        .collect()
}

fn matrix(value: &Value) -> Vec<Vec<f64>> {
    value.as_array().expect("rows").iter().map(vector).collect()
}

/// A deterministic stream of doubles in [lo, hi) with all 52 bits of mantissa used.
struct Numbers(u64);

impl Numbers {
    fn next(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
}

#[test]
fn numbers_come_back_bit_for_bit() {
    let dir = scratch("eval_roundtrip");
    let mut numbers = Numbers(7);
    let mut count = 0;
    for run in 0..30 {
        let q: Vec<f64> = (0..11).map(|_| numbers.next(-0.05, 0.05)).collect();
        let qd: Vec<f64> = (0..11).map(|_| numbers.next(-1.0, 1.0)).collect();
        let u: Vec<f64> = (0..2).map(|_| numbers.next(0.0, 100.0)).collect();
        let state = json!({"q": q, "qd": qd, "u": u});
        let out = eval(
            "model-spec/design.yaml",
            &state,
            &dir.join(format!("{run}.json")),
        )
        .expect("eval runs");
        assert_eq!(vector(&out["q"]), q);
        assert_eq!(vector(&out["qd"]), qd);
        let echoed: Vec<f64> = out["inputs"]
            .as_array()
            .unwrap()
            .iter()
            .map(|name| out["u"][name.as_str().unwrap()].as_f64().unwrap())
            .collect();
        assert_eq!(echoed, u);
        count += q.len() + qd.len() + u.len();
    }
    assert_eq!(count, 720);
}

#[test]
fn the_printed_jacobians_match_central_differences_of_the_printed_values() {
    cart_pole_jacobians_match_central_differences(
        "eval_jacobians",
        &[0.3, -0.7],
        &[0.4, 1.1],
        &[2.5],
    );
}

/// At rest the pole tip's speed, a resultant, is |0|: its derivatives are the zero subgradient
/// (exactly what central differences of |v| give at v = 0, the resultant being even in qd), and
/// every other entry is defined and agrees with central differences as anywhere else.
#[test]
fn at_rest_a_resultant_has_the_zero_subgradient_and_every_entry_is_defined() {
    let base = cart_pole_jacobians_match_central_differences(
        "eval_rest",
        &[0.1, 0.3],
        &[0.0, 0.0],
        &[0.0],
    );
    assert_eq!(base["undefined"], json!([]));
    assert_eq!(base["outputs"]["tip_speed"], json!(0.0));
    let row = |quantity: &str| matrix(&base["jacobians"][quantity])[2].clone();
    for quantity in ["dy_dq", "dy_dqd", "dy_dqdd"] {
        assert!(
            row(quantity).iter().all(|&v| v == 0.0),
            "{quantity}: {:?}",
            row(quantity)
        );
    }
    // The tip's acceleration, not at rest, has non-zero derivatives there.
    assert!(matrix(&base["jacobians"]["dy_dqdd"])[1]
        .iter()
        .any(|&v| v != 0.0));
}

/// Evaluates cart_pole at (`q`, `qd`, `u`) in the scratch folder `name`, checks every printed
/// Jacobian against central differences of the printed values, and returns the evaluation.
// The column indexes the perturbed variable in several matrices at once.
#[allow(clippy::needless_range_loop)]
fn cart_pole_jacobians_match_central_differences(
    name: &str,
    q: &[f64],
    qd: &[f64],
    u: &[f64],
) -> Value {
    let dir = scratch(name);
    let file = dir.join("state.json");
    let (q, qd, u) = (q.to_vec(), qd.to_vec(), u.to_vec());
    let at = |q: &[f64], qd: &[f64], u: &[f64]| {
        eval(
            "model-spec/cart_pole.yaml",
            &json!({"q": q, "qd": qd, "u": u}),
            &file,
        )
        .unwrap()
    };
    let base = at(&q, &qd, &u);
    let jac = &base["jacobians"];
    let output_values = |v: &Value| -> Vec<f64> {
        v["output_names"]
            .as_array()
            .unwrap()
            .iter()
            .map(|n| v["outputs"][n.as_str().unwrap()].as_f64().unwrap())
            .collect()
    };
    let force = |v: &Value| -> Vec<f64> {
        vector(&v["k"])
            .iter()
            .zip(vector(&v["Q_nc"]))
            .map(|(k, q)| k + q)
            .collect()
    };
    let (df_dq, df_dqd, df_du) = (
        matrix(&jac["df_dq"]),
        matrix(&jac["df_dqd"]),
        matrix(&jac["df_du"]),
    );
    let (a, b) = (matrix(&jac["A"]), matrix(&jac["B"]));
    let (dy_dq, dy_dqd, dy_dqdd) = (
        matrix(&jac["dy_dq"]),
        matrix(&jac["dy_dqd"]),
        matrix(&jac["dy_dqdd"]),
    );
    let h = 1e-6;
    let nq = q.len();
    // Each column: perturb one of q, qd, u and difference f, qdd and the outputs.
    for column in 0..2 * nq + 1 {
        let shifted = |sign: f64| {
            let (mut q, mut qd, mut u) = (q.clone(), qd.clone(), u.clone());
            match column {
                j if j < nq => q[j] += sign * h,
                j if j < 2 * nq => qd[j - nq] += sign * h,
                _ => u[0] += sign * h,
            }
            at(&q, &qd, &u)
        };
        let (plus, minus) = (shifted(1.0), shifted(-1.0));
        let diff = |f: &dyn Fn(&Value) -> Vec<f64>| -> Vec<f64> {
            f(&plus)
                .iter()
                .zip(f(&minus))
                .map(|(p, m)| (p - m) / (2.0 * h))
                .collect()
        };
        let close = |analytic: f64, numeric: f64, what: &str| {
            assert!(
                (analytic - numeric).abs() <= 1e-6 * (1.0 + numeric.abs()),
                "{what}, column {column}: analytic {analytic}, differences {numeric}"
            );
        };
        let df = diff(&force);
        let dqdd = diff(&|v| vector(&v["qdd"]));
        let dy = diff(&output_values);
        for i in 0..nq {
            let analytic = match column {
                j if j < nq => df_dq[i][j],
                j if j < 2 * nq => df_dqd[i][j - nq],
                _ => df_du[i][0],
            };
            close(analytic, df[i], "df");
            let analytic = if column < 2 * nq {
                a[nq + i][column]
            } else {
                b[nq + i][0]
            };
            close(analytic, dqdd[i], "dqdd");
        }
        // The outputs' total derivative: the partials plus dy/dqdd through qdd.
        for (r, &numeric) in dy.iter().enumerate() {
            let through: f64 = (0..nq).map(|l| dy_dqdd[r][l] * dqdd[l]).sum();
            let partial = match column {
                j if j < nq => dy_dq[r][j],
                j if j < 2 * nq => dy_dqd[r][j - nq],
                _ => matrix(&jac["dy_du"])[r][0],
            };
            close(partial + through, numeric, "dy");
        }
    }
    // d(M a)/dq at a = qdd against differences of M qdd with qdd held.
    let dma = matrix(&jac["dMa_dq"]);
    let qdd = vector(&base["qdd"]);
    for j in 0..nq {
        let m_times_a = |sign: f64| {
            let mut q = q.clone();
            q[j] += sign * h;
            let m = matrix(&at(&q, &qd, &u)["M"]);
            m.iter()
                .map(|row| row.iter().zip(&qdd).map(|(m, a)| m * a).sum::<f64>())
                .collect::<Vec<f64>>()
        };
        let (plus, minus) = (m_times_a(1.0), m_times_a(-1.0));
        for i in 0..nq {
            let numeric = (plus[i] - minus[i]) / (2.0 * h);
            assert!(
                (dma[i][j] - numeric).abs() <= 1e-6 * (1.0 + numeric.abs()),
                "dMa_dq[{i}][{j}]"
            );
        }
    }
    base
}

/// Where an entry has no value the others are still printed: the belt of belt_pulley with its
/// driven end on the pulley (x_act = -0.3) has no wrap angle's derivative there (atan2 at the
/// origin), so the force Jacobians' columns of the positions that move those points are NaN,
/// while M, k, Q_nc, qdd and the remaining entries are numbers.
#[test]
fn entries_undefined_at_a_state_are_null_and_named_and_the_rest_is_printed() {
    let dir = scratch("eval_undefined");
    let file = dir.join("state.json");
    let state = json!({"q": [-0.3, -1.3, 0.2], "qd": [0.0, 0.0, 0.0], "u": [0.0]});
    std::fs::write(&file, state.to_string()).unwrap();
    let run = occupant(&[
        "eval",
        "--model",
        "belt_pulley",
        "--state",
        file.to_str().unwrap(),
    ]);
    assert!(run.status.success(), "{}", common::stderr(&run));
    let out: Value = serde_json::from_slice(&run.stdout).unwrap();
    for quantity in ["k", "Q_nc", "qdd"] {
        assert_eq!(vector(&out[quantity]).len(), 3, "{quantity}");
    }
    assert_eq!(matrix(&out["M"]).len(), 3);
    let undefined = out["undefined"].as_array().unwrap();
    let entry = json!({"quantity": "df_dq", "row": "swing", "column": "x_act", "value": "NaN"});
    assert!(undefined.contains(&entry), "{undefined:?}");
    // Each listed entry is null where it is printed, and only those are.
    let coordinates = ["x_act", "swing", "z_load"];
    let mut nulls = 0;
    for (i, row) in out["jacobians"]["df_dq"]
        .as_array()
        .unwrap()
        .iter()
        .enumerate()
    {
        for (j, value) in row.as_array().unwrap().iter().enumerate() {
            let listed = undefined.contains(&json!({"quantity": "df_dq", "row": coordinates[i],
                "column": coordinates[j], "value": "NaN"}));
            assert_eq!(value.is_null(), listed, "df_dq[{i}][{j}] = {value}");
            nulls += usize::from(listed);
        }
    }
    assert!(nulls > 0);
    assert!(undefined
        .iter()
        .all(|u| u["quantity"] != "M" && u["quantity"] != "qdd"));
    let stderr = common::stderr(&run);
    assert!(stderr.contains("df_dq[swing, x_act] = NaN"), "{stderr}");
    // An overflow is reported the same way: k grows as qd^2.
    let state = json!({"q": [0.0, 0.1], "qd": [1e200, 1e200], "u": [0.0]});
    let out = eval("model-spec/cart_pole.yaml", &state, &file).unwrap();
    assert!(out["k"][1].is_null(), "{}", out["k"]);
    assert!(matrix(&out["M"]).iter().flatten().all(|m| m.is_finite()));
    let listed = out["undefined"].as_array().unwrap();
    assert!(
        listed
            .iter()
            .any(|u| u["quantity"] == "k" && u["row"] == "phi"),
        "{listed:?}"
    );
}

#[test]
fn eval_takes_the_model_by_name_as_every_command_does() {
    let dir = scratch("eval_model");
    let file = dir.join("rest.json");
    std::fs::write(&file, r#"{"q": [0.1, 0.2, 0.3], "qd": [0, 0, 0], "u": []}"#).unwrap();
    let state = file.to_str().unwrap();
    let by_spec = occupant(&["eval", "model-spec/chain3.yaml", "--state", state]);
    let by_name = occupant(&["eval", "--model", "chain3", "--state", state]);
    assert!(by_spec.status.success() && by_name.status.success());
    assert_eq!(by_spec.stdout, by_name.stdout);
    let unknown = occupant(&["eval", "--model", "nosuch", "--state", state]);
    common::refused(&unknown, &["unknown model 'nosuch'", "chain3", "design"]);
    let both = occupant(&[
        "eval",
        "model-spec/chain3.yaml",
        "--model",
        "chain3",
        "--state",
        state,
    ]);
    assert_eq!(both.status.code(), Some(2));
}

/// `eval SPEC` finds the model generated from those bytes (by SHA-256, as the build step
/// compares them), wherever the spec lies; an edited copy is refused as stale, naming its
/// model, and a spec no model was generated from is refused as such.
#[test]
fn eval_of_a_spec_matches_it_with_its_generated_model_by_hash() {
    let dir = scratch("eval_spec_hash");
    let file = dir.join("rest.json");
    std::fs::write(&file, r#"{"q": [0.1, 0.2, 0.3], "qd": [0, 0, 0], "u": []}"#).unwrap();
    let state = file.to_str().unwrap();
    let text = std::fs::read_to_string("model-spec/chain3.yaml").unwrap();
    let moved = dir.join("elsewhere.yaml");
    std::fs::write(&moved, &text).unwrap();
    let by_copy = occupant(&["eval", moved.to_str().unwrap(), "--state", state]);
    let by_name = occupant(&["eval", "--model", "chain3", "--state", state]);
    assert!(by_copy.status.success(), "{}", common::stderr(&by_copy));
    assert_eq!(by_copy.stdout, by_name.stdout);
    let edited = dir.join("chain3.yaml");
    std::fs::write(&edited, format!("{text}# an edit\n")).unwrap();
    let stale = occupant(&["eval", edited.to_str().unwrap(), "--state", state]);
    common::refused(
        &stale,
        &[
            "'chain3' is stale",
            "chain3.yaml changed",
            "--features regenerate",
        ],
    );
    std::fs::write(&moved, format!("{text}# an edit\n")).unwrap();
    let unknown = occupant(&["eval", moved.to_str().unwrap(), "--state", state]);
    common::refused(
        &unknown,
        &["elsewhere.yaml", "no generated model comes from this spec"],
    );
}
