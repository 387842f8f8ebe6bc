//! The `roles:` section: what the analyses read of a model, each role resolved to the input,
//! coordinate, output or bodies it names and checked for its kind and unit.

use serde_saphyr::Spanned;

use super::super::model::{CoordinateKind, InputKind, Roles, Spec};
use super::super::raw;
use super::{Result, Validator};

/// Resolves the roles of `spec` (fully validated otherwise).
pub(super) fn roles(v: &Validator, r: &Spanned<raw::RawRoles>, spec: &Spec) -> Result<Roles> {
    let raw = &r.value;
    let input = |name: &Option<raw::Name>, role: &str, kind: InputKind| -> Result<Option<usize>> {
        let Some(name) = name else { return Ok(None) };
        let field = format!("roles.{role}");
        let i = spec
            .inputs
            .iter()
            .position(|i| i.name == name.value)
            .ok_or_else(|| {
                v.err(
                    name.referenced,
                    &field,
                    format!("unknown input '{}'", name.value),
                )
            })?;
        if spec.inputs[i].kind != kind {
            let want = match kind {
                InputKind::Force => "force",
                InputKind::Field => "field",
            };
            return Err(v.err(
                name.referenced,
                &field,
                format!("input '{}' is not of kind {want}", name.value),
            ));
        }
        Ok(Some(i))
    };
    let output = |name: &raw::Name, role: &str, unit: &str| -> Result<usize> {
        let field = format!("roles.{role}");
        let i = spec
            .outputs
            .iter()
            .position(|o| o.name == name.value)
            .ok_or_else(|| {
                v.err(
                    name.referenced,
                    &field,
                    format!("unknown output '{}'", name.value),
                )
            })?;
        if spec.outputs[i].unit != unit {
            return Err(v.err(
                name.referenced,
                &field,
                format!(
                    "output '{}' is in {}; the {} is in {unit}",
                    name.value,
                    spec.outputs[i].unit,
                    role.replace('_', " ")
                ),
            ));
        }
        Ok(i)
    };
    let single = |name: &Option<raw::Name>, role: &str, unit: &str| -> Result<Option<usize>> {
        name.as_ref().map(|n| output(n, role, unit)).transpose()
    };
    let belt_payout = match &raw.belt_payout {
        None => None,
        Some(name) => {
            let field = "roles.belt_payout";
            let i = spec
                .coordinates
                .iter()
                .position(|c| c.name == name.value)
                .ok_or_else(|| {
                    v.err(
                        name.referenced,
                        field,
                        format!("unknown coordinate '{}'", name.value),
                    )
                })?;
            if spec.coordinates[i].kind != CoordinateKind::Translation {
                return Err(v.err(
                    name.referenced,
                    field,
                    format!(
                        "coordinate '{}' is a rotation; the belt payout is a translation (m)",
                        name.value
                    ),
                ));
            }
            Some(i)
        }
    };
    let list = |names: &Option<Spanned<Vec<raw::Name>>>,
                role: &str,
                resolve: &dyn Fn(&raw::Name, &str) -> Result<usize>|
     -> Result<Option<Vec<usize>>> {
        let Some(names) = names else { return Ok(None) };
        if names.value.is_empty() {
            return Err(v.err(
                names.referenced,
                format!("roles.{role}"),
                "the list is empty: name at least one, or leave the role out",
            ));
        }
        let mut out = Vec::new();
        for (k, name) in names.value.iter().enumerate() {
            let i = resolve(name, &format!("{role}[{k}]"))?;
            if out.contains(&i) {
                return Err(v.err(
                    name.referenced,
                    format!("roles.{role}[{k}]"),
                    format!("'{}' is listed twice", name.value),
                ));
            }
            out.push(i);
        }
        Ok(Some(out))
    };
    let seat_force = |name: &raw::Name, role: &str| output(name, role, "N");
    let body = |name: &raw::Name, role: &str| -> Result<usize> {
        spec.bodies
            .iter()
            .position(|b| b.name == name.value)
            .ok_or_else(|| {
                v.err(
                    name.referenced,
                    format!("roles.{role}"),
                    format!("unknown body '{}'", name.value),
                )
            })
    };
    Ok(Roles {
        belt_force: input(&raw.belt_force, "belt_force", InputKind::Force)?,
        crash_pulse: input(&raw.crash_pulse, "crash_pulse", InputKind::Field)?,
        belt_payout,
        belt_displacement: single(&raw.belt_displacement, "belt_displacement", "m")?,
        chest_acceleration: single(&raw.chest_acceleration, "chest_acceleration", "m/s^2")?,
        chest_resultant: single(&raw.chest_resultant, "chest_resultant", "m/s^2")?,
        chest_position: single(&raw.chest_position, "chest_position", "m")?,
        pelvis_height: single(&raw.pelvis_height, "pelvis_height", "m")?,
        seat_forces: list(&raw.seat_forces, "seat_forces", &seat_force)?,
        occupant: list(&raw.occupant, "occupant", &body)?,
        line: Some(r.referenced.line()),
    })
}
