//! The Markdown equation report of a model: coordinates, parameters, T and V term by term, the
//! entries of M, k, Q_nc and the outputs, and the intermediates they refer to, printed in the
//! factored form and with the names of the generated code (without its `p.` and `q.`), so that
//! a reviewer reads in the report's diff what a spec change did to the code.

use std::collections::{HashMap, HashSet};

use proc_macro2::TokenStream;
use quote::quote;
use serde::Serialize;
use symbolica::prelude::*;

use super::expression::{ident, Printer, Scope};
use crate::spec::{BodyAngle, Component, CoordinateKind, OutputKind, Space, Spec};
use crate::symbolic::symbols::to_atom;
use crate::symbolic::Equations;
use crate::{Error, GENERATOR};

const TEMPLATE: &str = include_str!("../../templates/report.md.tera");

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
    let names = eq.graph.names();
    let tokens: HashMap<Symbol, TokenStream> = names
        .iter()
        .map(|(s, n)| {
            let n = ident(n);
            (*s, quote!(#n))
        })
        .collect();
    let intermediates: HashSet<Symbol> = eq.graph.definitions().iter().map(|d| d.symbol).collect();
    let mut printer = Printer::new(
        Scope {
            symbols: &tokens,
            intermediates: &intermediates,
            hoisted_ref: None,
        },
        names.clone(),
    );
    let mut print =
        |e: &Atom| -> Result<String, Error> { Ok(format_expression(printer.print(e)?)) };

    let coordinates: Vec<Row> = spec
        .coordinates
        .iter()
        .map(|c| {
            let unit = c.unit();
            let kind = if c.kind == CoordinateKind::Rotation {
                "rotation"
            } else {
                "translation"
            };
            // The declared range, where there is one: the report shows a range edit.
            let range = if c.range[0].is_finite() || c.range[1].is_finite() {
                format!(", range [{}, {}] {unit}", c.range[0], c.range[1])
            } else {
                String::new()
            };
            Row {
                name: c.name.clone(),
                value: format!(
                    "{kind}, initial {} {unit}, {} {unit}/s{range}",
                    c.initial_position, c.initial_velocity
                ),
            }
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

    let mut kinetic = Vec::new();
    let mut potential = Vec::new();
    for (b, body) in eq.energy_terms.bodies.iter().zip(&spec.bodies) {
        // A factor in parentheses unless it is one name or number.
        let factor = |text: String| {
            if text
                .chars()
                .all(|c| c.is_alphanumeric() || c == '_' || c == '.')
            {
                text
            } else {
                format!("({text})")
            }
        };
        let m = factor(print(&to_atom(&body.mass))?);
        let inertia = body
            .inertia
            .iter()
            .map(|x| print(&to_atom(x)).map(factor))
            .collect::<Result<Vec<String>, Error>>()?;
        let mut components = |vector: &[Atom], names: &[&str]| -> Result<Vec<String>, Error> {
            names
                .iter()
                .zip(vector)
                .map(|(name, x)| Ok(format!("{name} = {}", print(x)?)))
                .collect()
        };
        let (label, lines) = match spec.space {
            Space::Planar => (
                format!("1/2 {m} (vx^2 + vz^2) + 1/2 {} omega^2", inertia[0]),
                [
                    components(&b.velocity, &["vx", "vz"])?,
                    components(&b.omega, &["omega"])?,
                ]
                .concat(),
            ),
            Space::Spatial => (
                format!(
                    "1/2 {m} (vx^2 + vy^2 + vz^2) + 1/2 omega . (I omega), I = [[{xx}, {xy}, {xz}], [{xy}, {yy}, {yz}], [{xz}, {yz}, {zz}]] in body axes",
                    xx = inertia[0],
                    yy = inertia[1],
                    zz = inertia[2],
                    xy = inertia[3],
                    xz = inertia[4],
                    yz = inertia[5]
                ),
                [
                    components(&b.velocity, &["vx", "vy", "vz"])?,
                    components(&b.omega, &["omega_x", "omega_y", "omega_z"])?,
                ]
                .concat(),
            ),
        };
        kinetic.push(Entry {
            label: format!("{}: {label}, with", b.name),
            expression: lines.join("\n  "),
        });
        potential.push(Entry {
            label: format!("{}: gravity, -m g . r", b.name),
            expression: print(&b.gravity)?,
        });
    }
    for (label, energy) in &eq.energy_terms.springs {
        potential.push(Entry {
            label: label.clone(),
            expression: print(energy)?,
        });
    }
    let mut mass = Vec::new();
    for i in 0..nq {
        for j in i..nq {
            mass.push(Entry {
                label: format!("M[{}, {}]", coordinate(i), coordinate(j)),
                expression: print(&eq.mass[i][j])?,
            });
        }
    }
    let mut vector = |v: &[Atom], prefix: &str| -> Result<Vec<Entry>, Error> {
        v.iter()
            .enumerate()
            .map(|(i, e)| {
                Ok(Entry {
                    label: format!("{prefix}[{}]", coordinate(i)),
                    expression: print(e)?,
                })
            })
            .collect()
    };
    let bias = vector(&eq.bias, "k")?;
    let nonconservative = vector(&eq.nonconservative, "Q_nc")?;
    let mut outputs = Vec::new();
    for (o, e) in spec.outputs.iter().zip(&eq.outputs) {
        outputs.push(Entry {
            label: format!("{} [{}]: {}", o.name, o.unit, o.description),
            expression: print(e)?,
        });
    }
    // The non-zero entries of the Jacobians, row-major.
    let input = |i: usize| spec.inputs[i].name.clone();
    let output = |i: usize| spec.outputs[i].name.clone();
    let mut jacobian = |entries: &[Atom],
                        columns: usize,
                        label: &dyn Fn(usize, usize) -> String|
     -> Result<Vec<Entry>, Error> {
        let mut out = Vec::new();
        for (n, e) in entries.iter().enumerate().filter(|(_, e)| !e.is_zero()) {
            out.push(Entry {
                label: label(n / columns.max(1), n % columns.max(1)),
                expression: print(e)?,
            });
        }
        Ok(out)
    };
    let nu = spec.inputs.len();
    let mut force_jacobians = jacobian(&eq.force_jacobians[0], nq, &|i, j| {
        format!("d f[{}] / d {}", coordinate(i), coordinate(j))
    })?;
    force_jacobians.extend(jacobian(&eq.force_jacobians[1], nq, &|i, j| {
        format!("d f[{}] / d {}_dot", coordinate(i), coordinate(j))
    })?);
    force_jacobians.extend(jacobian(&eq.force_jacobians[2], nu, &|i, j| {
        format!("d f[{}] / d {}", coordinate(i), input(j))
    })?);
    let inertial_jacobian = jacobian(&eq.inertial_jacobian, nq, &|i, j| {
        format!("d (M qdd)[{}] / d {}", coordinate(i), coordinate(j))
    })?;
    let mut output_jacobians = Vec::new();
    for (k, suffix) in ["", "_dot", "_ddot"].iter().enumerate() {
        output_jacobians.extend(jacobian(&eq.output_jacobians[k], nq, &|i, j| {
            format!("d {} / d {}{suffix}", output(i), coordinate(j))
        })?);
    }
    output_jacobians.extend(jacobian(&eq.output_jacobians[3], nu, &|i, j| {
        format!("d {} / d {}", output(i), input(j))
    })?);
    // The intermediates the printed expressions refer to, in definition order.
    let printed: Vec<&Atom> = eq
        .mass
        .iter()
        .flatten()
        .chain(&eq.bias)
        .chain(&eq.nonconservative)
        .chain(&eq.outputs)
        .chain(eq.force_jacobians.iter().flatten())
        .chain(&eq.inertial_jacobian)
        .chain(eq.output_jacobians.iter().flatten())
        .chain(
            eq.energy_terms
                .bodies
                .iter()
                .flat_map(|b| b.velocity.iter().chain(&b.omega)),
        )
        .chain(eq.energy_terms.springs.iter().map(|(_, e)| e))
        .collect();
    let definitions = eq.graph.definitions();
    let mut defined = Vec::new();
    for k in eq.graph.closure(printed) {
        defined.push(Entry {
            label: definitions[k].name.clone(),
            expression: print(&definitions[k].value)?,
        });
    }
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
                value: format!("[{}]: {}", i.unit, i.description),
            })
            .collect::<Vec<_>>(),
    );
    context.insert("spatial", &(spec.space == Space::Spatial));
    context.insert("kinetic", &kinetic);
    context.insert("potential", &potential);
    context.insert("mass", &mass);
    context.insert("bias", &bias);
    context.insert("nonconservative", &nonconservative);
    context.insert("outputs", &outputs);
    context.insert("force_jacobians", &force_jacobians);
    context.insert("inertial_jacobian", &inertial_jacobian);
    context.insert("output_jacobians", &output_jacobians);
    context.insert("intermediates", &defined);
    context.insert("non_smooth", &non_smooth(spec));
    tera::Tera::one_off(TEMPLATE, &context, false)
        .map_err(|e| Error::Symbolic(format!("report template: {e}")))
}

/// Where this model's equations are not differentiable and what the generated Jacobians are
/// there (model-spec/README.md, "Non-smooth laws and their Jacobians"), one item per kind of
/// point the model has.
fn non_smooth(spec: &Spec) -> Vec<String> {
    let names = |items: Vec<&str>| {
        items
            .iter()
            .map(|n| format!("`{n}`"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut lengths = Vec::new();
    if !spec.springs.is_empty() {
        lengths.push(format!(
            "the springs' ({})",
            names(spec.springs.iter().map(|s| s.name.as_str()).collect())
        ));
    }
    if !spec.belts.is_empty() {
        lengths.push(format!(
            "the segments' of belts {}",
            names(spec.belts.iter().map(|b| b.name.as_str()).collect())
        ));
    }
    let resultants: Vec<&str> = spec
        .outputs
        .iter()
        .filter(|o| {
            matches!(
                o.kind,
                OutputKind::Point {
                    component: Component::Resultant,
                    ..
                } | OutputKind::AngularVelocity {
                    component: Some(Component::Resultant),
                    ..
                } | OutputKind::Angle {
                    angle: BodyAngle::Single,
                    ..
                }
            )
        })
        .map(|o| o.name.as_str())
        .collect();
    if !resultants.is_empty() {
        lengths.push(format!("the resultant outputs' ({})", names(resultants)));
    }
    let mut items = Vec::new();
    if !lengths.is_empty() {
        items.push(format!(
            "Lengths `norm(x, z)`, {}: at a zero vector, where a length has no derivative, its \
             derivatives are the zero subgradient (`div0(x, 0) = 0`), so a resultant of a \
             velocity or acceleration at rest has zero Jacobian rows; elsewhere they are exact.",
            lengths.join(", ")
        ));
    }
    let successive: Vec<&str> = spec
        .outputs
        .iter()
        .filter(|o| {
            matches!(
                o.kind,
                OutputKind::Angle {
                    angle: BodyAngle::Successive { .. },
                    ..
                }
            )
        })
        .map(|o| o.name.as_str())
        .collect();
    if !successive.is_empty() {
        items.push(format!(
            "Body angles {} of a rotation sequence: the first and the third jump by 2 pi where \
             they pass +-pi (atan2's cut), and where the middle one is +-pi/2 the other two are \
             undefined and their derivatives divide zero by zero; elsewhere they are exact.",
            names(successive)
        ));
    }
    if !spec.contacts.is_empty() {
        items.push(format!(
            "Contacts {}: at exactly zero penetration, and with the centre at an end of the \
             surface, the force and its Jacobians are the inactive side's (zero); near there \
             they are the derivatives of the side the state is on (one-sided).",
            names(spec.contacts.iter().map(|c| c.name.as_str()).collect())
        ));
    }
    let frictions: Vec<&str> = spec
        .contacts
        .iter()
        .filter(|c| c.friction.is_some())
        .map(|c| c.name.as_str())
        .collect();
    if !frictions.is_empty() {
        items.push(format!(
            "Contact friction of {}: smooth (regularized over `friction_velocity` eps); at \
             zero slip dF_t/dv_t = -mu F / eps is the regularization's slope, where Coulomb's \
             law has none (it is set-valued there).",
            names(frictions)
        ));
    }
    if !spec.belts.is_empty() {
        items.push(format!(
            "Belts {}: at exactly zero stretch a span's tension and its Jacobians are the slack \
             side's (zero), and a wrap angle at a straightened pulley is zero and one-sided the \
             same way; the capstan friction is smooth (`slip_velocity` eps, slope 1/eps at zero \
             slip). A wrap angle at two coincident path points has no derivative: its Jacobians \
             are NaN there (`occupant eval` reports them undefined).",
            names(spec.belts.iter().map(|b| b.name.as_str()).collect())
        ));
    }
    items
}

/// An expression laid out as the generated code lays it out (prettyplease), so that a change
/// spans about as many lines in the report as in the code.
fn format_expression(e: TokenStream) -> String {
    let file = quote!(fn f() { let x = #e; });
    let Ok(parsed) = syn::parse2::<syn::File>(file) else {
        return e.to_string();
    };
    let text = prettyplease::unparse(&parsed);
    let body: Vec<&str> = text
        .lines()
        .skip(1)
        .take_while(|l| *l != "}")
        .map(|l| l.strip_prefix("    ").unwrap_or(l))
        .collect();
    let joined = body.join("\n  ");
    joined
        .strip_prefix("let x = ")
        .unwrap_or(&joined)
        .trim_end_matches(';')
        .to_string()
}
