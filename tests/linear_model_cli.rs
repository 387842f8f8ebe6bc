//! The exported linear model reproduced as an outside tool would: from nothing but
//! `linear_model_*.json` and `occupant eval`, central differences at the exported point and
//! parameters give every matrix, A, B1, B2, C1, C2 and the D's, for the paper's point [q(t); 0]
//! (the contacts' friction left out, which the file says) and for the crash's whole state.

use std::path::{Path, PathBuf};

use serde_json::{json, Map, Value};

mod common;
use common::{occupant, occupant_into, scratch, stderr};

/// What `eval` gives at one state: f = [qd; qdd] and the outputs, by name.
struct Evaluation {
    f: Vec<f64>,
    outputs: Map<String, Value>,
}

fn numbers(value: &Value) -> Vec<f64> {
    serde_json::from_value(value.clone()).expect("an array of numbers")
}

/// `eval --model` at x = [q; qd] with the model inputs and parameters given by name.
fn eval(
    model: &str,
    x: &[f64],
    inputs: &Map<String, Value>,
    parameters: &Value,
    file: &Path,
) -> Evaluation {
    let (q, qd) = x.split_at(x.len() / 2);
    let state = json!({"q": q, "qd": qd, "u": inputs, "parameters": parameters});
    std::fs::write(file, state.to_string()).unwrap();
    let run = occupant(&["eval", "--model", model, "--state", file.to_str().unwrap()]);
    assert!(run.status.success(), "{}", stderr(&run));
    let out: Value = serde_json::from_slice(&run.stdout).expect("JSON");
    let f = qd.iter().copied().chain(numbers(&out["qdd"])).collect();
    let outputs = out["outputs"].as_object().expect("outputs by name").clone();
    Evaluation { f, outputs }
}

/// The largest difference between `exported` and `numeric` (row-major, rows x columns), and the
/// largest entry of `exported`.
fn largest_difference(exported: &[Vec<f64>], numeric: &[Vec<f64>]) -> (f64, f64) {
    let scale = exported
        .iter()
        .flatten()
        .fold(0.0f64, |m, v| m.max(v.abs()));
    let worst = exported
        .iter()
        .flatten()
        .zip(numeric.iter().flatten())
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    (worst, scale)
}

/// Linearizes the bundled design model's controlled crash at 40 ms (`extra` options) into the
/// scratch directory `name`: the exported file, and the directory.
fn linearized(name: &str, extra: &[&str]) -> (Value, PathBuf) {
    let dir = scratch(name);
    let mut args = vec!["linearize", "--time", "0.04"];
    args.extend(extra);
    let run = occupant_into(&args, &dir);
    assert!(run.status.success(), "{}", stderr(&run));
    let text = std::fs::read_to_string(dir.join("linear_model_40.0ms.json")).unwrap();
    (serde_json::from_str(&text).unwrap(), dir)
}

/// Every exported matrix of `file` against central differences of `eval` at its point with
/// `parameters`: the matrix's name, the largest difference and the largest exported entry.
fn differences(file: &Value, parameters: &Value, dir: &Path) -> Vec<(&'static str, f64, f64)> {
    let model = file["model"].as_str().unwrap();
    let x_star = numbers(&file["x_star"]);
    let inputs = file["inputs_star"]
        .as_object()
        .expect("the inputs by name")
        .clone();
    let names = |key: &str| -> Vec<String> { serde_json::from_value(file[key].clone()).unwrap() };
    let (input_names, output_names) = (names("inputs_w_u"), names("outputs_z_y"));
    let nx = x_star.len();
    let state_file = dir.join("state.json");

    // Central differences of f and of the kept outputs along one direction of [x; w; u].
    let difference = |perturb: &dyn Fn(f64) -> (Vec<f64>, Map<String, Value>), h: f64| {
        let [plus, minus] = [h, -h].map(|s| {
            let (x, inputs) = perturb(s);
            eval(model, &x, &inputs, parameters, &state_file)
        });
        let f: Vec<f64> = (0..nx)
            .map(|i| (plus.f[i] - minus.f[i]) / (2.0 * h))
            .collect();
        let y: Vec<f64> = output_names
            .iter()
            .map(|n| {
                let value = |e: &Evaluation| e.outputs[n].as_f64().unwrap();
                (value(&plus) - value(&minus)) / (2.0 * h)
            })
            .collect();
        (f, y)
    };
    let state_columns: Vec<(Vec<f64>, Vec<f64>)> = (0..nx)
        .map(|j| {
            let h = 1e-6 * x_star[j].abs().max(1.0);
            let perturb = |s: f64| {
                let mut x = x_star.clone();
                x[j] += s;
                (x, inputs.clone())
            };
            difference(&perturb, h)
        })
        .collect();
    let input_columns: Vec<(Vec<f64>, Vec<f64>)> = input_names
        .iter()
        .map(|n| {
            let star = inputs[n].as_f64().unwrap();
            // The inputs are of order 1e2 (m/s^2) and 1e3 (N).
            let h = 1e-4 * star.abs().max(1.0);
            let perturb = |s: f64| {
                let mut moved = inputs.clone();
                moved.insert(n.clone(), json!(star + s));
                (x_star.clone(), moved)
            };
            difference(&perturb, h)
        })
        .collect();

    // Rows of f (or of the outputs) against the exported matrices' column blocks.
    let (nw, nz) = (
        numbers(&file["B1"][0]).len(),
        file["C1"].as_array().unwrap().len(),
    );
    let block = |columns: &[(Vec<f64>, Vec<f64>)], rows: std::ops::Range<usize>, of_f: bool| {
        rows.map(|i| {
            columns
                .iter()
                .map(|(f, y)| if of_f { f[i] } else { y[i] })
                .collect::<Vec<f64>>()
        })
        .collect::<Vec<_>>()
    };
    let ny = output_names.len();
    let (w_columns, u_columns) = input_columns.split_at(nw);
    let checks = [
        ("A", block(&state_columns, 0..nx, true)),
        ("B1", block(w_columns, 0..nx, true)),
        ("B2", block(u_columns, 0..nx, true)),
        ("C1", block(&state_columns, 0..nz, false)),
        ("C2", block(&state_columns, nz..ny, false)),
        ("D11", block(w_columns, 0..nz, false)),
        ("D12", block(u_columns, 0..nz, false)),
        ("D21", block(w_columns, nz..ny, false)),
        ("D22", block(u_columns, nz..ny, false)),
    ];
    checks
        .into_iter()
        .map(|(matrix, numeric)| {
            let exported: Vec<Vec<f64>> = serde_json::from_value(file[matrix].clone()).unwrap();
            let (worst, scale) = largest_difference(&exported, &numeric);
            (matrix, worst, scale)
        })
        .collect()
}

/// Asserts that every matrix of `file` is reproduced with its own parameters.
fn reproduced(name: &str, file: &Value, dir: &Path) {
    for (matrix, worst, scale) in differences(file, &file["parameters"], dir) {
        // Relative to the matrix's largest entry, and absolute for its zeros: the rounding of
        // outputs of order 1e2 differenced over h = 1e-4 is about 1e-9.
        assert!(
            worst <= 1e-5 * scale + 1e-7,
            "{name}: {matrix} differs from central differences of eval by {worst:e} (its largest \
             entry {scale:e})"
        );
    }
}

#[test]
fn the_paper_point_is_reproduced_with_the_left_out_friction_named() {
    let (file, dir) = linearized("linear_model_at_rest", &[]);
    reproduced("at rest", &file, &dir);
    let left_out = file["left_out"].as_array().expect("left_out");
    assert!(
        !left_out.is_empty(),
        "the design model's seat friction is left out"
    );
    for law in left_out {
        let zeroed = law["parameters_set_to_zero"].as_object().unwrap();
        for (parameter, crash_value) in zeroed {
            assert_eq!(file["parameters"][parameter], json!(0.0), "{parameter}");
            assert!(
                crash_value.as_f64().unwrap() > 0.0,
                "{parameter} in the crash"
            );
        }
        assert!(law["why"].as_str().unwrap().contains("regulariz"));
    }
    assert!(numbers(&file["x_star"])[11..].iter().all(|&v| v == 0.0));

    // What the file says is what was left out: with the crash's friction the differences of
    // eval see the regularization's slope in the velocity columns of A.
    let mut crash_parameters = file["parameters"].clone();
    for law in left_out {
        for (parameter, value) in law["parameters_set_to_zero"].as_object().unwrap() {
            crash_parameters[parameter] = value.clone();
        }
    }
    let (_, worst, scale) = differences(&file, &crash_parameters, &dir)[0];
    assert!(
        worst > 1e-3 * scale,
        "A with the friction: {worst:e} of {scale:e}"
    );
}

#[test]
fn the_crash_state_is_reproduced_with_every_law() {
    let (file, dir) = linearized("linear_model_full_state", &["--full-state"]);
    reproduced("the crash's state", &file, &dir);
    assert_eq!(file["left_out"], json!([]));
    // At 40 ms the occupant moves and the belt pulls: a point away from rest.
    assert!(numbers(&file["x_star"])[11..]
        .iter()
        .any(|&v| v.abs() > 0.1));
    assert!(file["inputs_star"]["u"].as_f64().unwrap() > 100.0);
}
