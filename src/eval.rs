//! `occupant eval SPEC --state FILE.json` (or `eval --model NAME`): the generated equations at one state, as JSON, for
//! checking them against other tools: M, k, Q_nc, qdd, the outputs and the energies, and the
//! Jacobians (row-major, rows of the differentiated quantity): `df_dq`, `df_dqd`, `df_du` of
//! f = k + Q_nc, `dMa_dq` = d(M(q) a)/dq at a = qdd, the outputs' `dy_dq`, `dy_dqd`,
//! `dy_dqdd`, `dy_du` (partial, at fixed qdd), and the state Jacobian of [qd; qdd]: `A`
//! (d/d[q; qd]) and `B` (d/du). Numbers are read and written exactly (shortest round-trip
//! decimal forms). An entry that is not finite at the state (the model is not defined there,
//! or it overflows) is `null`, listed under `undefined` with its quantity, row and column
//! names (and on stderr), and every other entry is printed: a state is never refused for one
//! entry.

use std::path::Path;

use occupant_runtime::{forward_dynamics, state_jacobian, System, Workspace};
use serde_json::{json, Value};

use crate::eval_state::State;

/// The generated model whose spec is the text at `spec_path`: the one generated from these
/// bytes (its SHA-256, as the build step compares them), else a refusal that says whether the
/// spec changed since its model was generated or was never generated.
fn generated_from(
    spec_path: &Path,
) -> Result<&'static (dyn occupant_generated::Model + Sync), String> {
    use sha2::{Digest, Sha256};

    let text = occupant_runtime::input_file::read_text(spec_path)
        .map_err(|e| format!("{}: {e}", spec_path.display()))?;
    let hash: String = Sha256::digest(text.as_bytes())
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    let models = occupant_generated::MODELS;
    if let Some(model) = models.iter().find(|m| m.info().spec_hash == hash) {
        return Ok(*model);
    }
    let file = spec_path.file_name().unwrap_or_default().to_string_lossy();
    Err(match models.iter().find(|m| m.info().spec_file == file) {
        Some(model) => format!(
            "generated code for '{}' is stale ({} changed since it was generated): regenerate \
             (`cargo run --release --features regenerate`)",
            model.info().name,
            spec_path.display()
        ),
        None => format!(
            "{}: no generated model comes from this spec: add it to model-spec/ and regenerate \
             (`cargo run --release --features regenerate`)",
            spec_path.display()
        ),
    })
}

/// `eval` of the model of the spec at `spec_path` (checked against its generated code) or of
/// the generated model `model` by name, at the state in `state_path`.
pub fn run(spec_path: Option<&Path>, model: Option<&str>, state_path: &Path) -> Result<(), String> {
    let model = match (spec_path, model) {
        (_, Some(name)) => crate::parameter_file::system(name, None, &[])?.model(),
        (Some(spec_path), None) => generated_from(spec_path)?,
        (None, None) => return Err("eval: give a spec or --model NAME".to_owned()),
    };
    let info = model.info();
    let text = occupant_runtime::input_file::read_text(state_path)
        .map_err(|e| format!("{}: {e}", state_path.display()))?;
    // A byte-order mark before the JSON, as the CSV and parameter files allow it.
    let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
    let State { q, qd, u, p } = State::parse(text, info, state_path)?;
    let coordinate_names: Vec<&str> = info.coordinates.iter().map(|c| c.name).collect();
    let input_names: Vec<&str> = info.inputs.iter().map(|i| i.name).collect();
    let parameter_names: Vec<&str> = info.parameters.iter().map(|p| p.name).collect();
    let mut system = System::new(model);
    for (name, value) in parameter_names.iter().zip(&p) {
        system = system.with_param(name, *value).map_err(|e| e.to_string())?;
        crate::parameter_file::physically_valid(info, name, *value)
            .map_err(|e| format!("{}: field `parameters`: {e}", state_path.display()))?;
    }

    let named = |names: &[&str], values: &[f64]| -> Value {
        Value::Object(
            names
                .iter()
                .zip(values)
                .map(|(n, v)| (n.to_string(), json!(v)))
                .collect(),
        )
    };
    let (nq, nu, ny) = (info.nq(), info.nu(), info.ny());
    let mut m = vec![0.0; nq * nq];
    let (mut k, mut qnc, mut qdd, mut y) =
        (vec![0.0; nq], vec![0.0; nq], vec![0.0; nq], vec![0.0; ny]);
    model.mass_matrix(&p, &q, &mut m);
    model.bias_forces(&p, &q, &qd, &mut k);
    model.nonconservative_forces(&p, &q, &qd, &u, &mut qnc);
    let mut ws = Workspace::new(info);
    // Where M cannot be factored, qdd and what depends on it are undefined (NaN): the rest is
    // still printed.
    if let Err(e) = forward_dynamics(&system, &mut ws, 0.0, &q, &qd, &u, &mut qdd) {
        crate::console::note(format_args!("eval: no accelerations at this state: {e}"));
        qdd.fill(f64::NAN);
    }
    model.outputs(&p, &q, &qd, &qdd, &u, &mut y);
    let [kinetic, potential] = model.energy(&p, &q, &qd);
    let (mut df_dq, mut df_dqd, mut df_du) =
        (vec![0.0; nq * nq], vec![0.0; nq * nq], vec![0.0; nq * nu]);
    model.force_jacobians(&p, &q, &qd, &u, &mut df_dq, &mut df_dqd, &mut df_du);
    let mut dma_dq = vec![0.0; nq * nq];
    model.mass_matrix_derivative(&p, &q, &qdd, &mut dma_dq);
    let (mut dy_dq, mut dy_dqd, mut dy_dqdd, mut dy_du) = (
        vec![0.0; ny * nq],
        vec![0.0; ny * nq],
        vec![0.0; ny * nq],
        vec![0.0; ny * nu],
    );
    model.output_jacobians(
        &p,
        &q,
        &qd,
        &qdd,
        &u,
        &mut dy_dq,
        &mut dy_dqd,
        &mut dy_dqdd,
        &mut dy_du,
    );
    // Row-major (nalgebra stores by columns); undefined with qdd.
    let (a, b) = match state_jacobian(&system, &mut ws, 0.0, &q, &qd, &u) {
        Ok(state) => (
            state.a.transpose().as_slice().to_vec(),
            state.b.transpose().as_slice().to_vec(),
        ),
        Err(_) => (vec![f64::NAN; 4 * nq * nq], vec![f64::NAN; 2 * nq * nu]),
    };

    let output_names: Vec<&str> = info.outputs.iter().map(|o| o.name).collect();
    let suffixed = |suffix: &str| -> Vec<String> {
        coordinate_names
            .iter()
            .map(|c| format!("{c}{suffix}"))
            .collect()
    };
    let owned = |names: &[&str]| -> Vec<String> { names.iter().map(|n| n.to_string()).collect() };
    let (coordinates, velocities, accelerations) = (
        owned(&coordinate_names),
        suffixed("_dot"),
        suffixed("_ddot"),
    );
    let (inputs, outputs) = (owned(&input_names), owned(&output_names));
    let states: Vec<String> = coordinates.iter().chain(&velocities).cloned().collect();
    let energies = owned(&["kinetic", "potential"]);
    let mut undefined = Vec::new();
    let mut table = |quantity: &'static str, values: &[f64], rows: &[String], shape: Shape| {
        Table {
            quantity,
            values,
            rows,
            shape,
        }
        .json(&mut undefined)
    };
    let mut report = json!({
        "model": info.name,
        "spec_hash": info.spec_hash,
        "coordinates": coordinate_names,
        "inputs": input_names,
        "output_names": output_names,
        "q": q,
        "qd": qd,
        "u": named(&input_names, &u),
        "parameters": named(&parameter_names, &p),
        "M": table("M", &m, &coordinates, Shape::Matrix(&coordinates)),
        "k": table("k", &k, &coordinates, Shape::List),
        "Q_nc": table("Q_nc", &qnc, &coordinates, Shape::List),
        "qdd": table("qdd", &qdd, &coordinates, Shape::List),
        "outputs": table("outputs", &y, &outputs, Shape::ByName),
        "energy": table("energy", &[kinetic, potential], &energies, Shape::ByName),
        "jacobians": {
            "df_dq": table("df_dq", &df_dq, &coordinates, Shape::Matrix(&coordinates)),
            "df_dqd": table("df_dqd", &df_dqd, &coordinates, Shape::Matrix(&velocities)),
            "df_du": table("df_du", &df_du, &coordinates, Shape::Matrix(&inputs)),
            "dMa_dq": table("dMa_dq", &dma_dq, &coordinates, Shape::Matrix(&coordinates)),
            "dy_dq": table("dy_dq", &dy_dq, &outputs, Shape::Matrix(&coordinates)),
            "dy_dqd": table("dy_dqd", &dy_dqd, &outputs, Shape::Matrix(&velocities)),
            "dy_dqdd": table("dy_dqdd", &dy_dqdd, &outputs, Shape::Matrix(&accelerations)),
            "dy_du": table("dy_du", &dy_du, &outputs, Shape::Matrix(&inputs)),
            "A": table("A", &a, &states, Shape::Matrix(&states)),
            "B": table("B", &b, &states, Shape::Matrix(&inputs)),
        },
    });
    if !undefined.is_empty() {
        crate::console::note(format_args!(
            "eval: {} entries are not finite at this state (null in the JSON, listed under \
             `undefined`): {}",
            undefined.len(),
            undefined
                .iter()
                .map(Undefined::label)
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    report["undefined"] = Value::Array(undefined.iter().map(Undefined::json).collect());
    let json = serde_json::to_string_pretty(&report).map_err(|e| e.to_string())?;
    crate::console::print(format_args!("{json}\n"))?;
    Ok(())
}

/// How a quantity is printed: a vector as an array or as an object by its rows' names, or a
/// row-major matrix, as rows, with these column names.
enum Shape<'a> {
    List,
    ByName,
    Matrix(&'a [String]),
}

/// A quantity that `eval` prints, with the names of its rows.
struct Table<'a> {
    quantity: &'static str,
    values: &'a [f64],
    rows: &'a [String],
    shape: Shape<'a>,
}

impl Table<'_> {
    /// The quantity as JSON, each entry that is not finite (JSON has no NaN) `null` and added
    /// to `undefined`.
    fn json(&self, undefined: &mut Vec<Undefined>) -> Value {
        let columns = match self.shape {
            Shape::Matrix(columns) => columns,
            Shape::List | Shape::ByName => &[],
        };
        let mut entry = |i: usize| -> Value {
            let value = self.values[i];
            if value.is_finite() {
                return json!(value);
            }
            let (row, column) = match columns.len() {
                0 => (i, None),
                n => (i / n, Some(columns[i % n].clone())),
            };
            undefined.push(Undefined {
                quantity: self.quantity,
                row: self.rows[row].clone(),
                column,
                value,
            });
            Value::Null
        };
        match self.shape {
            Shape::List => Value::Array((0..self.values.len()).map(&mut entry).collect()),
            Shape::ByName => Value::Object(
                (0..self.values.len())
                    .map(|i| (self.rows[i].clone(), entry(i)))
                    .collect(),
            ),
            // A matrix without columns (df/du of a model without inputs) has no rows.
            Shape::Matrix(columns) => {
                let n = columns.len();
                Value::Array(
                    (0..self.values.len() / n.max(1))
                        .map(|r| Value::Array((r * n..(r + 1) * n).map(&mut entry).collect()))
                        .collect(),
                )
            }
        }
    }
}

/// An entry that is not a finite number at the state: the model is not defined there (a NaN,
/// 0/0 where no subgradient is generated) or overflows.
struct Undefined {
    quantity: &'static str,
    row: String,
    column: Option<String>,
    value: f64,
}

impl Undefined {
    /// `dy_dq[tip_speed, phi] = NaN`.
    fn label(&self) -> String {
        match &self.column {
            Some(column) => format!("{}[{}, {column}] = {}", self.quantity, self.row, self.value),
            None => format!("{}[{}] = {}", self.quantity, self.row, self.value),
        }
    }

    fn json(&self) -> Value {
        json!({
            "quantity": self.quantity,
            "row": self.row,
            "column": self.column,
            "value": self.value.to_string(),
        })
    }
}
