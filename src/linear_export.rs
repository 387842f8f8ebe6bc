//! The LTI model (3) as files: JSON with every matrix and the names of states, inputs and
//! outputs, and CSV in long form (one matrix entry per row, with its row and column names);
//! with a Kalman design also its gain K, error covariance P and the noise intensities W and V
//! of the filter Riccati equation A P + P A^T - P C2^T V^-1 C2 P + W = 0 (V = sigma^2 h: the
//! per-sample standard deviation sigma of the measurement at the sample time h, as a
//! continuous intensity).
//!
//! The JSON also holds what reproduces the matrices from the nonlinear model: the point (`x_star`,
//! `inputs_star` for every model input by name) and the `parameters` the model was expanded
//! with, in which the force laws listed in `left_out` (with their values in the crash, and why)
//! are zero. `occupant eval` at those parameters, at x* +- h and the inputs +- h, gives A, B, C
//! and D by central differences (tests/linear_model_cli.rs does exactly that).

use std::fmt::Write as _;

use nalgebra::DMatrix;
use occupant_runtime::linear::{EstimatorDesign, LinearModel};
use serde_json::{json, Value};

use crate::output_dir::Outputs;

/// One exported matrix: its name, values and the names of its rows and columns.
struct Named<'m> {
    name: &'static str,
    values: &'m DMatrix<f64>,
    rows: Vec<String>,
    columns: Vec<String>,
}

/// The model's matrices, in export order, then the design's.
fn matrices<'m>(m: &'m LinearModel, design: Option<&'m Design>) -> Vec<Named<'m>> {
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
    let named = |name, values, rows: &Vec<String>, columns: &Vec<String>| Named {
        name,
        values,
        rows: rows.clone(),
        columns: columns.clone(),
    };
    let mut list = vec![
        named("A", &m.a, &x, &x),
        named("B1", &m.b1, &x, &w),
        named("B2", &m.b2, &x, &u),
        named("C1", &m.c1, &z, &x),
        named("C2", &m.c2, &y, &x),
        named("D11", &m.d11, &z, &w),
        named("D12", &m.d12, &z, &u),
        named("D21", &m.d21, &y, &w),
        named("D22", &m.d22, &y, &u),
    ];
    if let Some(d) = design {
        list.extend([
            named("K", &d.gain, &x, &y),
            named("P", &d.p, &x, &x),
            named("W", &d.w, &x, &x),
            named("V", &d.v, &y, &y),
        ]);
    }
    list
}

/// The Kalman design's matrices.
struct Design {
    gain: DMatrix<f64>,
    p: DMatrix<f64>,
    w: DMatrix<f64>,
    v: DMatrix<f64>,
}

impl Design {
    fn of(design: &EstimatorDesign) -> Self {
        let nx = design.model.nx();
        let ny = design.model.c2.nrows();
        Self {
            gain: design.filter.gain.clone(),
            p: design.filter.p.clone(),
            w: DMatrix::from_diagonal(&design.weights.process_intensity(nx)),
            v: design
                .weights
                .measurement_intensity(ny, design.sampled.step),
        }
    }
}

fn rows(m: &DMatrix<f64>) -> Value {
    json!((0..m.nrows())
        .map(|i| m.row(i).iter().copied().collect::<Vec<_>>())
        .collect::<Vec<_>>())
}

/// Stages `stem.json` and `stem.csv` for `model` in `out`, with the matrices of the Kalman
/// `design` of the model when given (with its sample time `step_s` and `measurement_sigma`).
pub fn write_linear_model(
    out: &Outputs,
    stem: &str,
    model: &LinearModel,
    design: Option<&EstimatorDesign>,
) -> Result<(), String> {
    let matrices_of_design = design.map(Design::of);
    let mut object = serde_json::Map::new();
    object.insert("model".into(), json!(model.info.name));
    object.insert("time_s".into(), json!(model.time));
    object.insert("states".into(), json!(model.state_names()));
    object.insert("inputs_w_u".into(), json!(model.input_names()));
    object.insert("outputs_z_y".into(), json!(model.output_names()));
    object.insert("x_star".into(), json!(model.x_star.as_slice()));
    object.insert("drift".into(), json!(model.drift.as_slice()));
    let info = model.info;
    let by_name = |names: &mut dyn Iterator<Item = &'static str>, values: &[f64]| {
        Value::Object(
            names
                .zip(values)
                .map(|(n, v)| (n.to_owned(), json!(v)))
                .collect(),
        )
    };
    object.insert(
        "inputs_star".into(),
        by_name(&mut info.inputs.iter().map(|i| i.name), &model.inputs_star),
    );
    object.insert(
        "parameters".into(),
        by_name(&mut info.parameters.iter().map(|p| p.name), &model.params),
    );
    let left_out = model.left_out.iter().map(|l| {
        let names = l.parameters.iter().map(|&p| info.parameters[p].name);
        json!({
            "element": l.element,
            "parameters_set_to_zero": by_name(&mut names.clone(), &l.values),
            "why": l.why,
        })
    });
    object.insert("left_out".into(), json!(left_out.collect::<Vec<_>>()));
    object.insert("z_star".into(), json!(model.z_star.as_slice()));
    object.insert("y_star".into(), json!(model.y_star.as_slice()));
    if let Some(d) = design {
        object.insert("step_s".into(), json!(d.sampled.step));
        object.insert("measurement_sigma".into(), json!(d.weights.measurement));
    }
    let mut csv = String::from("matrix,row,column,value\n");
    for m in matrices(model, matrices_of_design.as_ref()) {
        object.insert(m.name.into(), rows(m.values));
        for (i, row) in m.rows.iter().enumerate() {
            for (j, column) in m.columns.iter().enumerate() {
                writeln!(csv, "{},{row},{column},{:e}", m.name, m.values[(i, j)])
                    .expect("a String");
            }
        }
    }
    let text = serde_json::to_string(&Value::Object(object)).map_err(|e| e.to_string())?;
    out.text(&format!("{stem}.json"), &text)?;
    out.text(&format!("{stem}.csv"), &csv)
}
