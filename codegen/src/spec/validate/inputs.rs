//! The `inputs:` section, each input a force or the acceleration field's magnitude with its unit,
//! and the `field:` section, which a field input needs: its input and direction.

use serde_saphyr::Spanned;

use super::super::model::{Field, Input, InputKind};
use super::super::raw;
use super::super::MAX_INPUTS;
use super::{Resolved, Result};

/// The inputs: each a force (in N unless a unit is given) or a field (in m/s^2 unless given).
pub(super) fn inputs(s: &mut Resolved, raw: &[Spanned<raw::RawInput>]) -> Result<()> {
    for (i, ri) in raw.iter().enumerate() {
        let ri = &ri.value;
        s.declare(&ri.name, &format!("inputs[{i}]"))?;
        if i == MAX_INPUTS {
            return Err(s.v.err(
                ri.name.referenced,
                format!("inputs[{i}].name"),
                format!(
                    "this is input {}, more than the limit of {MAX_INPUTS} (the generator's table of input symbols)",
                    i + 1
                ),
            ));
        }
        let (kind, default_unit) = match ri.kind.value {
            raw::InputKindRaw::Force => (InputKind::Force, "N"),
            raw::InputKindRaw::Field => (InputKind::Field, "m/s^2"),
        };
        let unit = ri
            .unit
            .as_ref()
            .map_or(default_unit.to_string(), |u| u.value.clone());
        let description =
            s.v.description(&ri.description, &format!("inputs[{i}].description"))?;
        s.spec.inputs.push(Input {
            name: ri.name.value.clone(),
            unit,
            kind,
            description,
        });
    }
    Ok(())
}

/// The acceleration field, driven by a field input; required once there is one.
pub(super) fn field(
    s: &mut Resolved,
    raw: &Option<Spanned<raw::RawField>>,
    inputs: &[Spanned<raw::RawInput>],
) -> Result<()> {
    s.spec.field = match raw {
        Some(f) => Some(Field {
            input: s.input_index(&f.value.input, "field.input", InputKind::Field)?,
            direction: s.v.unit_direction(&f.value.direction, "field.direction")?,
        }),
        None => None,
    };
    let first_field_input = s
        .spec
        .inputs
        .iter()
        .position(|i| i.kind == InputKind::Field);
    if let (None, Some(i)) = (&s.spec.field, first_field_input) {
        return Err(s.v.err(
            inputs[i].value.kind.referenced,
            format!("inputs[{i}].kind"),
            "a field input needs a `field:` section",
        ));
    }
    Ok(())
}

impl Resolved<'_> {
    /// The input `name`, which must be of `kind`.
    pub(super) fn input_index(
        &self,
        name: &raw::Name,
        field: &str,
        kind: InputKind,
    ) -> Result<usize> {
        let i = self
            .spec
            .inputs
            .iter()
            .position(|inp| inp.name == name.value)
            .ok_or_else(|| {
                self.v.err(
                    name.referenced,
                    field,
                    format!("unknown input '{}'", name.value),
                )
            })?;
        if self.spec.inputs[i].kind != kind {
            let want = match kind {
                InputKind::Force => "force",
                InputKind::Field => "field",
            };
            return Err(self.v.err(
                name.referenced,
                field,
                format!("input '{}' is not of kind {want}", name.value),
            ));
        }
        Ok(i)
    }
}
