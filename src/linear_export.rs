//! The LTI model (3) as files: JSON with every matrix and the names of states, inputs and
//! outputs, and CSV in long form (one matrix entry per row, with its row and column names).

use std::fmt::Write as _;
use std::path::Path;

use nalgebra::DMatrix;
use occupant_runtime::linear::LinearModel;
use serde_json::{json, Value};

use crate::crash_cmd::write_text;

/// The model's matrices with the names of their rows and columns, in export order.
fn matrices(m: &LinearModel) -> Vec<(&'static str, &DMatrix<f64>, Vec<String>, Vec<String>)> {
    let names = |list: &[usize], of: fn(&LinearModel, usize) -> &'static str| {
        list.iter()
            .map(|&i| of(m, i).to_owned())
            .collect::<Vec<_>>()
    };
    let input = |m: &LinearModel, i: usize| m.info.inputs[i].name;
    let output = |m: &LinearModel, i: usize| m.info.outputs[i].name;
    let (x, c) = (m.state_names(), &m.channels);
    let (w, u) = (names(&c.w, input), names(&c.u, input));
    let (z, y) = (names(&c.z, output), names(&c.y, output));
    vec![
        ("A", &m.a, x.clone(), x.clone()),
        ("B1", &m.b1, x.clone(), w.clone()),
        ("B2", &m.b2, x.clone(), u.clone()),
        ("C1", &m.c1, z.clone(), x.clone()),
        ("C2", &m.c2, y.clone(), x.clone()),
        ("D11", &m.d11, z.clone(), w.clone()),
        ("D12", &m.d12, z.clone(), u.clone()),
        ("D21", &m.d21, y.clone(), w),
        ("D22", &m.d22, y, u),
    ]
}

fn rows(m: &DMatrix<f64>) -> Value {
    json!((0..m.nrows())
        .map(|i| m.row(i).iter().copied().collect::<Vec<_>>())
        .collect::<Vec<_>>())
}

/// Writes `stem.json` and `stem.csv` for `model` into `dir`.
pub fn write_linear_model(dir: &Path, stem: &str, model: &LinearModel) -> Result<(), String> {
    let mut object = serde_json::Map::new();
    object.insert("model".into(), json!(model.info.name));
    object.insert("time_s".into(), json!(model.time));
    object.insert("states".into(), json!(model.state_names()));
    object.insert("inputs_w_u".into(), json!(model.input_names()));
    object.insert("outputs_z_y".into(), json!(model.output_names()));
    object.insert("x_star".into(), json!(model.x_star.as_slice()));
    object.insert("drift".into(), json!(model.drift.as_slice()));
    object.insert("z_star".into(), json!(model.z_star.as_slice()));
    object.insert("y_star".into(), json!(model.y_star.as_slice()));
    let mut csv = String::from("matrix,row,column,value\n");
    for (name, m, row_names, column_names) in matrices(model) {
        object.insert(name.into(), rows(m));
        for (i, row) in row_names.iter().enumerate() {
            for (j, column) in column_names.iter().enumerate() {
                writeln!(csv, "{name},{row},{column},{:e}", m[(i, j)]).expect("a String");
            }
        }
    }
    let text = serde_json::to_string_pretty(&Value::Object(object)).map_err(|e| e.to_string())?;
    write_text(&dir.join(format!("{stem}.json")), &text)?;
    write_text(&dir.join(format!("{stem}.csv")), &csv)
}
