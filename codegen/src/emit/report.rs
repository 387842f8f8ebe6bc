//! The Markdown equation report of a model: coordinates, parameters, T, V, the entries of M and
//! the force terms in readable form, so that a reviewer sees in a diff what a spec change did.

use serde::Serialize;
use symbolica::prelude::*;

use crate::spec::{CoordinateKind, Spec};
use crate::symbolic::Equations;
use crate::{Error, GENERATOR};

const TEMPLATE: &str = include_str!("../../templates/report.md.tera");

/// Longest expression printed in full; longer ones are summarized by their size.
const MAX_PRINTED: usize = 6000;

#[derive(Serialize)]
struct Row {
    name: String,
    value: String,
}

#[derive(Serialize)]
struct Entry {
    label: String,
    expression: String,
}

pub fn report(spec: &Spec, eq: &Equations, file_name: &str) -> Result<String, Error> {
    let names = Names::new(spec);
    let coordinates: Vec<Row> = spec
        .coordinates
        .iter()
        .map(|c| Row {
            name: c.name.clone(),
            value: format!(
                "{}, initial {} {u}, {} {u}/s",
                if c.kind == CoordinateKind::Rotation {
                    "rotation"
                } else {
                    "translation"
                },
                c.initial_position,
                c.initial_velocity,
                u = if c.kind == CoordinateKind::Rotation {
                    "rad"
                } else {
                    "m"
                }
            ),
        })
        .collect();
    let parameters: Vec<Row> = spec
        .parameters
        .iter()
        .map(|p| {
            let bounds = if p.min.is_finite() || p.max.is_finite() {
                format!(", bounds [{}, {}]", p.min, p.max)
            } else {
                String::new()
            };
            let uncertain = if p.uncertain { ", uncertain" } else { "" };
            Row {
                name: p.name.clone(),
                value: format!("{} {}{bounds}{uncertain}", p.default, p.unit),
            }
        })
        .collect();
    let nq = spec.coordinates.len();
    let coordinate = |i: usize| spec.coordinates[i].name.clone();
    let mass: Vec<Entry> = (0..nq)
        .flat_map(|i| (i..nq).map(move |j| (i, j)))
        .map(|(i, j)| Entry {
            label: format!("M[{}, {}]", coordinate(i), coordinate(j)),
            expression: names.print(&eq.mass[i][j]),
        })
        .collect();
    let vector = |v: &[Atom], prefix: &str| -> Vec<Entry> {
        v.iter()
            .enumerate()
            .map(|(i, e)| Entry {
                label: format!("{prefix}[{}]", coordinate(i)),
                expression: names.print(e),
            })
            .collect()
    };
    let outputs: Vec<Entry> = spec
        .outputs
        .iter()
        .zip(&eq.outputs)
        .map(|(o, e)| Entry {
            label: format!("{} [{}]", o.name, o.unit),
            expression: names.print(e),
        })
        .collect();
    // The intermediates the printed expressions refer to, in definition order.
    let printed: Vec<Atom> = eq
        .mass
        .iter()
        .flatten()
        .chain(&eq.bias)
        .chain(&eq.nonconservative)
        .chain(&eq.outputs)
        .chain([&eq.kinetic, &eq.potential])
        .cloned()
        .collect();
    let definitions = eq.graph.definitions();
    let intermediates: Vec<Entry> = eq
        .graph
        .closure(&printed)
        .into_iter()
        .map(|k| Entry {
            label: format!("z{k}"),
            expression: names.print(&definitions[k].1),
        })
        .collect();
    let mut context = tera::Context::new();
    context.insert("name", &spec.name);
    context.insert("description", &spec.description);
    context.insert("file", file_name);
    context.insert("hash", &spec.hash);
    context.insert("generator", GENERATOR);
    context.insert("coordinates", &coordinates);
    context.insert("parameters", &parameters);
    context.insert(
        "inputs",
        &spec
            .inputs
            .iter()
            .map(|i| Row {
                name: i.name.clone(),
                value: i.unit.clone(),
            })
            .collect::<Vec<_>>(),
    );
    context.insert("kinetic", &names.print(&eq.kinetic));
    context.insert("potential", &names.print(&eq.potential));
    context.insert("mass", &mass);
    context.insert("bias", &vector(&eq.bias, "k"));
    context.insert("nonconservative", &vector(&eq.nonconservative, "Q_nc"));
    context.insert("outputs", &outputs);
    context.insert("intermediates", &intermediates);
    tera::Tera::one_off(TEMPLATE, &context, false)
        .map_err(|e| Error::Symbolic(format!("report template: {e}")))
}

/// Maps the generator's symbols (q3, v3, a3, p7, u1) back to the spec's names.
struct Names {
    q: Vec<String>,
    p: Vec<String>,
    u: Vec<String>,
}

impl Names {
    fn new(spec: &Spec) -> Self {
        Names {
            q: spec.coordinates.iter().map(|c| c.name.clone()).collect(),
            p: spec.parameters.iter().map(|p| p.name.clone()).collect(),
            u: spec.inputs.iter().map(|i| i.name.clone()).collect(),
        }
    }

    fn print(&self, e: &Atom) -> String {
        let text = e
            .printer(PrintOptions {
                hide_all_namespaces: true,
                ..PrintOptions::default()
            })
            .to_string();
        if text.len() > MAX_PRINTED {
            return format!(
                "({} characters, not printed: see the generated code)",
                text.len()
            );
        }
        let mut out = String::with_capacity(text.len());
        let mut word = String::new();
        for c in text.chars().chain(std::iter::once('\0')) {
            if c.is_ascii_alphanumeric() || c == '_' {
                word.push(c);
                continue;
            }
            if !word.is_empty() {
                out.push_str(&self.rename(&word));
                word.clear();
            }
            if c != '\0' {
                out.push(c);
            }
        }
        out
    }

    fn rename(&self, word: &str) -> String {
        let (prefix, index) = word.split_at(1);
        let Ok(i) = index.parse::<usize>() else {
            return word.to_string();
        };
        let pick = |list: &[String]| list.get(i).cloned();
        match prefix {
            "q" => pick(&self.q),
            "v" => pick(&self.q).map(|n| format!("{n}'")),
            "a" => pick(&self.q).map(|n| format!("{n}''")),
            "p" => pick(&self.p),
            "u" => pick(&self.u),
            _ => None,
        }
        .unwrap_or_else(|| word.to_string())
    }
}
