//! The `roles:` section: what the analyses read of a model, each role resolved to the input,
//! coordinate, output or bodies it names and checked for its kind and unit.

use serde_saphyr::Spanned;

use super::super::model::{CoordinateKind, InputKind, Roles, Space};
use super::super::raw;
use super::{Resolved, Result};

impl Resolved<'_> {
    /// Resolves the roles (the rest of the spec is resolved).
    pub(super) fn roles(&self, r: &Spanned<raw::RawRoles>) -> Result<Roles> {
        let raw = &r.value;
        let input = |name: &Option<raw::Name>, role: &str, kind| {
            name.as_ref()
                .map(|n| self.input_index(n, &format!("roles.{role}"), kind))
                .transpose()
        };
        let single = |name: &Option<raw::Name>, role: &str, unit: &str| {
            name.as_ref()
                .map(|n| self.role_output(n, role, unit))
                .transpose()
        };
        Ok(Roles {
            belt_force: input(&raw.belt_force, "belt_force", InputKind::Force)?,
            crash_pulse: input(&raw.crash_pulse, "crash_pulse", InputKind::Field)?,
            belt_payout: raw
                .belt_payout
                .as_ref()
                .map(|n| self.belt_payout(n))
                .transpose()?,
            belt_displacement: single(&raw.belt_displacement, "belt_displacement", "m")?,
            chest_acceleration: single(&raw.chest_acceleration, "chest_acceleration", "m/s^2")?,
            chest_vertical_acceleration: single(
                &raw.chest_vertical_acceleration,
                "chest_vertical_acceleration",
                "m/s^2",
            )?,
            chest_lateral_acceleration: single(
                &raw.chest_lateral_acceleration,
                "chest_lateral_acceleration",
                "m/s^2",
            )?,
            chest_resultant: single(&raw.chest_resultant, "chest_resultant", "m/s^2")?,
            chest_position: single(&raw.chest_position, "chest_position", "m")?,
            pelvis_height: single(&raw.pelvis_height, "pelvis_height", "m")?,
            head_acceleration: single(&raw.head_acceleration, "head_acceleration", "m/s^2")?,
            head_vertical_acceleration: single(
                &raw.head_vertical_acceleration,
                "head_vertical_acceleration",
                "m/s^2",
            )?,
            pelvis_acceleration: single(&raw.pelvis_acceleration, "pelvis_acceleration", "m/s^2")?,
            pelvis_vertical_acceleration: single(
                &raw.pelvis_vertical_acceleration,
                "pelvis_vertical_acceleration",
                "m/s^2",
            )?,
            head_lateral_position: single(
                &raw.head_lateral_position,
                "head_lateral_position",
                "m",
            )?,
            pulse_angle: raw
                .pulse_angle
                .as_ref()
                .map(|n| self.pulse_angle(n))
                .transpose()?,
            shoulder_belt: raw
                .shoulder_belt
                .as_ref()
                .map(|n| self.shoulder_belt(n))
                .transpose()?,
            seat_forces: self.role_list(&raw.seat_forces, "seat_forces", &|n, role| {
                self.role_output(n, role, "N")
            })?,
            occupant: self.role_list(&raw.occupant, "occupant", &|n, role| {
                self.occupant_body(n, role)
            })?,
        })
    }

    /// The output `name` of role `role`, which must be in `unit`.
    fn role_output(&self, name: &raw::Name, role: &str, unit: &str) -> Result<usize> {
        let field = format!("roles.{role}");
        let outputs = &self.spec.outputs;
        let i = outputs
            .iter()
            .position(|o| o.name == name.value)
            .ok_or_else(|| {
                let message = format!("unknown output '{}'", name.value);
                self.v.err(name.referenced, &field, message)
            })?;
        if outputs[i].unit != unit {
            // `seat_forces[0]` is one of the seat forces.
            let what = role.split('[').next().unwrap_or(role).replace('_', " ");
            let message = format!(
                "output '{}' is in {}; the {what} is in {unit}",
                name.value, outputs[i].unit
            );
            return Err(self.v.err(name.referenced, &field, message));
        }
        Ok(i)
    }

    /// The belt payout: a translation coordinate.
    fn belt_payout(&self, name: &raw::Name) -> Result<usize> {
        let field = "roles.belt_payout";
        let i = self.coordinate_index(name, field)?;
        if self.spec.coordinates[i].kind != CoordinateKind::Translation {
            let message = format!(
                "coordinate '{}' is a rotation; the belt payout is a translation (m)",
                name.value
            );
            return Err(self.v.err(name.referenced, field, message));
        }
        Ok(i)
    }

    /// The belt across the shoulder: a translation coordinate with a declared range (the
    /// shoulder's extent).
    fn shoulder_belt(&self, name: &raw::Name) -> Result<usize> {
        let field = "roles.shoulder_belt";
        let i = self.coordinate_index(name, field)?;
        let c = &self.spec.coordinates[i];
        let message = if c.kind != CoordinateKind::Translation {
            "is a rotation; the belt's position across the shoulder is a translation (m)"
        } else if !c.range.iter().all(|v| v.is_finite()) {
            "declares no range; the range is where the webbing lies on the shoulder (declare it on its joint)"
        } else {
            return Ok(i);
        };
        let message = format!("coordinate '{}' {message}", name.value);
        Err(self.v.err(name.referenced, field, message))
    }

    /// The pulse angle: a parameter in rad, the field's direction `[cos, sin, 0]` of it.
    fn pulse_angle(&self, name: &raw::Name) -> Result<usize> {
        let field = "roles.pulse_angle";
        let spec = &self.spec;
        let Some(i) = spec.parameters.iter().position(|p| p.name == name.value) else {
            let message = format!("unknown parameter '{}'", name.value);
            return Err(self.v.err(name.referenced, field, message));
        };
        if spec.parameters[i].unit != "rad" {
            let message = format!(
                "parameter '{}' is in {}; the pulse angle is in rad",
                name.value, spec.parameters[i].unit
            );
            return Err(self.v.err(name.referenced, field, message));
        }
        // The analyses read the angle as the direction (cos, sin, 0) from x towards y: the
        // field's direction must be that, at any angle (checked at three, the other
        // parameters at their defaults).
        let form = format!(
            "the field's direction must be [cos({0}), sin({0}), 0] in parameter '{0}' (the pulse's angle from x towards y)",
            name.value
        );
        let Some(f) = spec
            .field
            .as_ref()
            .filter(|_| self.v.space == Space::Spatial)
        else {
            let message = format!("{form}: only a spatial model with a field has a pulse angle");
            return Err(self.v.err(name.referenced, field, message));
        };
        let mut p: Vec<f64> = spec.parameters.iter().map(|p| p.default).collect();
        for angle in [0.0, 0.3, -0.5] {
            p[i] = angle;
            let d: Vec<f64> = f.direction.iter().map(|c| c.eval(&p)).collect();
            let want = [angle.cos(), angle.sin(), 0.0];
            if d.iter().zip(want).any(|(d, w)| (d - w).abs() > 1e-12) {
                let message = format!("{form}: at {angle} rad it is {d:?}");
                return Err(self.v.err(name.referenced, field, message));
            }
        }
        Ok(i)
    }

    /// A body of the occupant (not ground).
    fn occupant_body(&self, name: &raw::Name, role: &str) -> Result<usize> {
        let field = format!("roles.{role}");
        self.body_index(name, &field)?.ok_or_else(|| {
            self.v.err(
                name.referenced,
                &field,
                "ground is not a body of the occupant",
            )
        })
    }

    /// A list role: at least one item, each once, each resolved by `resolve`.
    fn role_list(
        &self,
        names: &Option<Spanned<Vec<raw::Name>>>,
        role: &str,
        resolve: &dyn Fn(&raw::Name, &str) -> Result<usize>,
    ) -> Result<Option<Vec<usize>>> {
        let Some(names) = names else { return Ok(None) };
        if names.value.is_empty() {
            let message = "the list is empty: name at least one, or leave the role out";
            return Err(self
                .v
                .err(names.referenced, format!("roles.{role}"), message));
        }
        let mut out = Vec::new();
        for (k, name) in names.value.iter().enumerate() {
            let item = format!("{role}[{k}]");
            let i = resolve(name, &item)?;
            if out.contains(&i) {
                let message = format!("'{}' is listed twice", name.value);
                return Err(self
                    .v
                    .err(name.referenced, format!("roles.{item}"), message));
            }
            out.push(i);
        }
        Ok(Some(out))
    }
}
