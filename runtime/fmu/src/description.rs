//! The FMI 3.0 `modelDescription.xml` of a generated model, from its [`ModelInfo`] and the
//! value references of [`Layout`].

use std::collections::BTreeSet;
use std::fmt::Write;

use occupant_generated::ModelInfo;

use crate::error::{Error, Result};
use crate::layout::{Layout, Variable};
use crate::units::base_unit;

/// The instantiation token of `info`'s model: its name and the SHA-256 of its spec, so that a
/// library generated from another version of the spec refuses the model description.
pub fn instantiation_token(info: &ModelInfo) -> String {
    format!("{{occupant:{}:{}}}", info.name, info.spec_hash)
}

/// The model description of `info`'s model, for Model Exchange and Co-Simulation, with
/// `info.name` as the model identifier of both (the library's file name in `binaries/`). Fails when the name is not a C identifier or when two
/// variables would share a name.
pub fn model_description(info: &'static ModelInfo) -> Result<String> {
    let layout = Layout::new(info);
    check_names(&layout)?;
    let mut xml = String::new();
    let tool = format!(
        "occupant-fmu {} (equations by {})",
        env!("CARGO_PKG_VERSION"),
        info.generator
    );
    let description = format!(
        "Generated multibody model `{}` from {} (SHA-256 {}): M(q) qdd = k(q, qd) + Q_nc(q, qd, u)",
        info.name, info.spec_file, info.spec_hash
    );
    // Writing into a String cannot fail.
    let _ = writeln!(xml, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        xml,
        r#"<fmiModelDescription fmiVersion="3.0" modelName="{}" instantiationToken="{}" description="{}" generationTool="{}">"#,
        escape(info.name),
        escape(&instantiation_token(info)),
        escape(&description),
        escape(&tool)
    );
    let _ = writeln!(
        xml,
        r#"  <ModelExchange modelIdentifier="{}" needsCompletedIntegratorStep="false" canGetAndSetFMUState="false" canSerializeFMUState="false" providesDirectionalDerivatives="true" providesAdjointDerivatives="true"/>"#,
        escape(info.name)
    );
    let _ = writeln!(
        xml,
        r#"  <CoSimulation modelIdentifier="{}" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="false" canSerializeFMUState="false" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" hasEventMode="false"/>"#,
        escape(info.name)
    );
    write_units(&mut xml, &layout);
    xml.push_str("  <LogCategories>\n");
    xml.push_str(
        "    <Category name=\"logStatusError\" description=\"Errors: failed evaluations, \
         calls in the wrong mode, unknown value references\"/>\n",
    );
    xml.push_str("  </LogCategories>\n  <ModelVariables>\n");
    for variable in layout.variables() {
        write_variable(&mut xml, &layout, variable);
    }
    xml.push_str("  </ModelVariables>\n  <ModelStructure>\n");
    write_structure(&mut xml, &layout);
    xml.push_str("  </ModelStructure>\n</fmiModelDescription>\n");
    Ok(xml)
}

/// Fails unless the model name is a C identifier and the variables' names are distinct.
fn check_names(layout: &Layout) -> Result<()> {
    let info = layout.info();
    let mut chars = info.name.chars();
    let identifier = chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_');
    if !identifier {
        return Err(Error::ModelIdentifier {
            model: info.name.to_owned(),
        });
    }
    let mut seen = BTreeSet::new();
    for variable in layout.variables() {
        let name = layout.name(variable);
        if !seen.insert(name.clone()) {
            return Err(Error::DuplicateName {
                model: info.name,
                name,
            });
        }
    }
    Ok(())
}

/// `<UnitDefinitions>`: every unit the variables use, with its SI base units.
fn write_units(xml: &mut String, layout: &Layout) {
    let units: BTreeSet<String> = layout.variables().filter_map(|v| layout.unit(v)).collect();
    xml.push_str("  <UnitDefinitions>\n");
    for unit in &units {
        match base_unit(unit) {
            Some(base) => {
                let _ = writeln!(
                    xml,
                    r#"    <Unit name="{}"><BaseUnit{}/></Unit>"#,
                    escape(unit),
                    base.attributes()
                );
            }
            None => {
                let _ = writeln!(xml, r#"    <Unit name="{}"/>"#, escape(unit));
            }
        }
    }
    xml.push_str("  </UnitDefinitions>\n");
}

/// One `<Float64>` element, or the `<Boolean>` of `start_settled`.
fn write_variable(xml: &mut String, layout: &Layout, variable: Variable) {
    let info = layout.info();
    let nq = info.nq();
    let vr = layout.value_reference(variable);
    let number = |x: f64| format!("{x:?}");
    let (attributes, description) = match variable {
        Variable::Time => (
            r#"causality="independent" variability="continuous""#.to_owned(),
            "Time".to_owned(),
        ),
        Variable::State(i) => {
            let coordinate = &info.coordinates[i % nq];
            let start = if i < nq {
                coordinate.initial_position
            } else {
                coordinate.initial_velocity
            };
            let what = if i < nq { "coordinate" } else { "velocity" };
            // A model that settles may replace the start values at initialization.
            let initial = if layout.settling().is_some() {
                "approx"
            } else {
                "exact"
            };
            (
                format!(
                    r#"causality="local" variability="continuous" initial="{initial}" start="{}""#,
                    number(start)
                ),
                format!("Continuous state {i}: generalized {what} {}", i % nq),
            )
        }
        Variable::Derivative(i) => (
            format!(
                r#"causality="local" variability="continuous" derivative="{}""#,
                layout.value_reference(Variable::State(i))
            ),
            format!("Time derivative of continuous state {i}"),
        ),
        // What the generator says of each input and output: its meaning and sign convention.
        Variable::Input(k) => (
            r#"causality="input" variability="continuous" start="0.0""#.to_owned(),
            info.inputs[k].description.to_owned(),
        ),
        Variable::Output(k) => (
            r#"causality="output" variability="continuous""#.to_owned(),
            info.outputs[k].description.to_owned(),
        ),
        Variable::Parameter(k) => {
            let p = &info.parameters[k];
            let mut attributes = format!(
                r#"causality="parameter" variability="tunable" start="{}""#,
                number(p.default)
            );
            if p.min.is_finite() {
                let _ = write!(attributes, r#" min="{}""#, number(p.min));
            }
            if p.max.is_finite() {
                let _ = write!(attributes, r#" max="{}""#, number(p.max));
            }
            let description = if p.uncertain {
                "Run-time parameter, uncertain (a candidate for identification)"
            } else {
                "Run-time parameter"
            };
            (attributes, description.to_owned())
        }
        Variable::SettledBeltForce => (
            r#"causality="calculatedParameter" variability="fixed" initial="calculated""#
                .to_owned(),
            "Belt force the locked retractor holds in the settled state (see start_settled), \
             computed at initialization with the parameters' values then: feed it as the belt \
             force to keep the occupant at rest there; the crash command's restraints start \
             from it"
                .to_owned(),
        ),
        Variable::StartSettled => return write_start_settled(xml, layout),
    };
    let _ = writeln!(
        xml,
        r#"    <Float64 name="{}" valueReference="{vr}" description="{}" {attributes} unit="{}"/>"#,
        escape(&layout.name(variable)),
        escape(&description),
        escape(&layout.unit(variable).unwrap_or_default()),
    );
}

/// The `<Boolean>` parameter `start_settled` of a model that settles.
fn write_start_settled(xml: &mut String, layout: &Layout) {
    let _ = writeln!(
        xml,
        r#"    <Boolean name="start_settled" valueReference="{}" description="{}" causality="parameter" variability="fixed" start="false"/>"#,
        layout.value_reference(Variable::StartSettled),
        escape(&format!(
            "true: start from the settled state. At initialization the occupant settles on the \
             seat from the states' values (their start values unless set), with no inputs and \
             the retractor locked, as the crash command settles it before the crash (0.3 s with \
             a numerical drag, then Newton's method on the static equilibrium, without the \
             seat's friction, which vanishes at rest), with the parameters' values at \
             initialization; the states become that equilibrium (velocities 0), and {} is the \
             belt force that holds it. false: the states' values are the initial state.",
            layout.name(Variable::SettledBeltForce)
        )),
    );
}

/// `<ModelStructure>`: the outputs, the state derivatives in state order (which fixes the
/// order of the continuous-state vector) and the initial unknowns. der(q_i) = qd_i depends on
/// qd_i alone; every other unknown depends on all knowns (no `dependencies` attribute).
fn write_structure(xml: &mut String, layout: &Layout) {
    let info = layout.info();
    let (nq, nx) = (info.nq(), layout.nx());
    let outputs: Vec<u32> = (0..info.ny())
        .map(|k| layout.value_reference(Variable::Output(k)))
        .collect();
    let unknown = |xml: &mut String, element: &str, variable: Variable| {
        let vr = layout.value_reference(variable);
        match variable {
            Variable::Derivative(i) if i < nq => {
                let velocity = layout.value_reference(Variable::State(nq + i));
                let _ = writeln!(
                    xml,
                    r#"    <{element} valueReference="{vr}" dependencies="{velocity}" dependenciesKind="constant"/>"#
                );
            }
            _ => {
                let _ = writeln!(xml, r#"    <{element} valueReference="{vr}"/>"#);
            }
        }
    };
    for vr in &outputs {
        let _ = writeln!(xml, r#"    <Output valueReference="{vr}"/>"#);
    }
    for i in 0..nx {
        unknown(xml, "ContinuousStateDerivative", Variable::Derivative(i));
    }
    // In value-reference order: a model that settles computes its states (initial="approx")
    // and the settled belt force at initialization.
    let settles = layout.settling().is_some();
    if settles {
        for i in 0..nx {
            unknown(xml, "InitialUnknown", Variable::State(i));
        }
    }
    for i in 0..nx {
        unknown(xml, "InitialUnknown", Variable::Derivative(i));
    }
    for k in 0..info.ny() {
        unknown(xml, "InitialUnknown", Variable::Output(k));
    }
    if settles {
        unknown(xml, "InitialUnknown", Variable::SettledBeltForce);
    }
}

/// `text` with the five XML special characters escaped, for attribute values.
fn escape(text: &str) -> String {
    let mut escaped = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => escaped.push_str("&amp;"),
            '<' => escaped.push_str("&lt;"),
            '>' => escaped.push_str("&gt;"),
            '"' => escaped.push_str("&quot;"),
            '\'' => escaped.push_str("&apos;"),
            _ => escaped.push(c),
        }
    }
    escaped
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_bundled_model_has_a_description() {
        for model in occupant_generated::MODELS {
            let xml = model_description(model.info())
                .unwrap_or_else(|e| panic!("{}: {e}", model.info().name));
            let info = model.info();
            let count = |needle: &str| xml.matches(needle).count();
            // A model that settles: start_settled, the settled belt force, and its states
            // computed at initialization.
            let settles = usize::from(Layout::new(info).settling().is_some());
            assert_eq!(
                count("<Float64 "),
                1 + 4 * info.nq() + info.nu() + info.ny() + info.np() + settles
            );
            assert_eq!(count("<Boolean "), settles);
            assert_eq!(count(r#"initial="approx""#), settles * 2 * info.nq());
            assert_eq!(count(r#"causality="calculatedParameter""#), settles);
            assert_eq!(count("<ContinuousStateDerivative "), 2 * info.nq());
            assert_eq!(
                count("<InitialUnknown "),
                (2 + 2 * settles) * info.nq() + info.ny() + settles
            );
            assert_eq!(count(r#"variability="tunable""#), info.np());
            assert_eq!(count(" derivative=\""), 2 * info.nq());
            assert_eq!(count("<ModelExchange modelIdentifier="), 1);
            assert_eq!(count("<CoSimulation modelIdentifier="), 1);
        }
    }

    #[test]
    fn a_parameter_carries_its_unit_default_and_bounds() {
        let info = occupant_generated::model("design").unwrap().info();
        let xml = model_description(info).unwrap();
        let p = info.parameters.iter().find(|p| p.min.is_finite()).unwrap();
        let vr = Layout::new(info).value_reference(Variable::Parameter(
            info.parameters
                .iter()
                .position(|q| q.name == p.name)
                .unwrap(),
        ));
        let line = xml
            .lines()
            .find(|l| l.contains(&format!(r#"name="{}""#, p.name)))
            .unwrap();
        for attribute in [
            format!(r#"valueReference="{vr}""#),
            format!(r#"start="{:?}""#, p.default),
            format!(r#"min="{:?}""#, p.min),
            format!(r#"max="{:?}""#, p.max),
            format!(r#"unit="{}""#, escape(p.unit)),
        ] {
            assert!(line.contains(&attribute), "{attribute} not in {line}");
        }
    }

    /// Each input and output is described by the generator's sentence of its meaning and sign
    /// (the design FMU's signs are checked through FMPy in tests/fmu_cli.rs).
    #[test]
    fn inputs_and_outputs_carry_the_generated_descriptions() {
        for model in occupant_generated::MODELS {
            let info = model.info();
            let xml = model_description(info).unwrap();
            let described = info
                .inputs
                .iter()
                .map(|i| (i.name, i.description))
                .chain(info.outputs.iter().map(|o| (o.name, o.description)));
            for (name, description) in described {
                let line = xml
                    .lines()
                    .find(|l| l.contains(&format!(r#"<Float64 name="{name}""#)))
                    .unwrap_or_else(|| panic!("{}: no variable {name}", info.name));
                let attribute = format!(r#"description="{}""#, escape(description));
                assert!(
                    line.contains(&attribute),
                    "{}: {attribute} not in {line}",
                    info.name
                );
                assert!(!description.is_empty(), "{}: {name}", info.name);
            }
        }
    }

    #[test]
    fn special_characters_are_escaped() {
        assert_eq!(escape(r#"a<b & "c"'"#), "a&lt;b &amp; &quot;c&quot;&apos;");
    }
}
