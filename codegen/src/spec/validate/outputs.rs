//! The `outputs:` section: a point's position, velocity or acceleration, a coordinate, a body's
//! angle or angular velocity, an element's force or a belt's friction power, each with its unit.

use serde_saphyr::Spanned;

use super::super::model::{
    BodyAngle, Component, Derivative, Element, Frame, Output, OutputKind, Space,
};
use super::super::raw;
use super::{Resolved, Result, Validator};

/// The outputs, in spec order.
pub(super) fn outputs(s: &mut Resolved, raw: &[Spanned<raw::RawOutput>]) -> Result<()> {
    for (i, ro) in raw.iter().enumerate() {
        let output = output(s, ro, &format!("outputs[{i}]"))?;
        s.spec.outputs.push(output);
    }
    Ok(())
}

/// An output: what it measures, by kind, and its unit.
fn output(s: &mut Resolved, ro: &Spanned<raw::RawOutput>, field: &str) -> Result<Output> {
    let o = &ro.value;
    s.declare(&o.name, field)?;
    let (kind, unit) = match o.kind.value {
        raw::OutputKindRaw::Acceleration
        | raw::OutputKindRaw::Velocity
        | raw::OutputKindRaw::Position => point_output(s, ro, field)?,
        raw::OutputKindRaw::Coordinate => coordinate_output(s, ro, field)?,
        raw::OutputKindRaw::Angle | raw::OutputKindRaw::AngularVelocity => {
            body_output(s, ro, field)?
        }
        raw::OutputKindRaw::FrictionPower => friction_power_output(s, ro, field)?,
        raw::OutputKindRaw::Force => force_output(s, ro, field)?,
    };
    Ok(Output {
        name: o.name.value.clone(),
        unit: unit.to_string(),
        kind,
        description: s
            .v
            .description(&o.description, &format!("{field}.description"))?,
    })
}

/// The field `sub`, which this kind of output needs.
fn required<'r>(
    v: &Validator,
    given: &'r Option<raw::Name>,
    ro: &Spanned<raw::RawOutput>,
    field: &str,
    sub: &str,
) -> Result<&'r raw::Name> {
    given.as_ref().ok_or_else(|| {
        v.err(
            ro.referenced,
            format!("{field}.{sub}"),
            format!("missing field `{sub}` for this kind of output"),
        )
    })
}

/// A point's position (m), velocity (m/s) or acceleration (m/s^2): a component in ground or body
/// axes, inertial only if an acceleration.
fn point_output(
    s: &Resolved,
    ro: &Spanned<raw::RawOutput>,
    field: &str,
) -> Result<(OutputKind, &'static str)> {
    let o = &ro.value;
    let name = required(&s.v, &o.point, ro, field, "point")?;
    let point = s.point_ref(name, &format!("{field}.point"))?;
    let component = match o.component.as_ref().map(|c| c.value) {
        Some(raw::ComponentRaw::X) | None => Component::X,
        Some(raw::ComponentRaw::Y) if s.v.space == Space::Planar => {
            let at = o.component.as_ref().map_or(ro.referenced, |c| c.referenced);
            return Err(s.v.err(
                at,
                format!("{field}.component"),
                "a planar model lives in the x-z plane and has no y component",
            ));
        }
        Some(raw::ComponentRaw::Y) => Component::Y,
        Some(raw::ComponentRaw::Z) => Component::Z,
        Some(raw::ComponentRaw::Resultant) => Component::Resultant,
    };
    let frame = match o.frame.as_ref().map(|f| f.value) {
        Some(raw::FrameRaw::Body) => Frame::Body,
        _ => Frame::Ground,
    };
    let (derivative, unit) = match o.kind.value {
        raw::OutputKindRaw::Acceleration => (Derivative::Acceleration, "m/s^2"),
        raw::OutputKindRaw::Velocity => (Derivative::Velocity, "m/s"),
        _ => (Derivative::Position, "m"),
    };
    let inertial = o
        .inertial
        .as_ref()
        .map_or(derivative == Derivative::Acceleration, |b| b.value);
    if inertial && derivative != Derivative::Acceleration {
        let at = o.inertial.as_ref().map_or(ro.referenced, |b| b.referenced);
        return Err(s.v.err(
            at,
            format!("{field}.inertial"),
            "only accelerations can be inertial",
        ));
    }
    let kind = OutputKind::Point {
        point,
        derivative,
        component,
        frame,
        inertial,
    };
    Ok((kind, unit))
}

/// A moving body's angle (rad) or angular velocity (rad/s). In the plane: its angle or the angle's
/// rate (no component, frame or sequence). In space: a component (`x`, `y`, `z` or `resultant`);
/// an angular velocity in ground axes or, with `frame: body`, in the body's; an angle relative
/// to ground's axes (no frame), about an axis of a declared `sequence` or, as `resultant`, the
/// single rotation's.
fn body_output(
    s: &Resolved,
    ro: &Spanned<raw::RawOutput>,
    field: &str,
) -> Result<(OutputKind, &'static str)> {
    let o = &ro.value;
    let angle = o.kind.value == raw::OutputKindRaw::Angle;
    let name = required(&s.v, &o.body, ro, field, "body")?;
    let Some(body) = s.body_index(name, &format!("{field}.body"))? else {
        return Err(s.v.err(
            name.referenced,
            format!("{field}.body"),
            "the ground does not turn: name a moving body",
        ));
    };
    let (what, unit) = if angle {
        ("angle", "rad")
    } else {
        ("angular velocity", "rad/s")
    };
    let refuse = |at, sub: &str, why: &str| Err(s.v.err(at, format!("{field}.{sub}"), why));
    if let (true, Some(f)) = (angle, &o.frame) {
        return refuse(
            f.referenced,
            "frame",
            "a body's angle is its orientation relative to ground's axes: it has no frame",
        );
    }
    if let (false, Some(q)) = (angle, &o.sequence) {
        return refuse(
            q.referenced,
            "sequence",
            "only a body's angle has a rotation sequence",
        );
    }
    let component = if s.v.space == Space::Planar {
        let planar_only = [
            ("component", o.component.as_ref().map(|c| c.referenced)),
            ("frame", o.frame.as_ref().map(|f| f.referenced)),
            ("sequence", o.sequence.as_ref().map(|q| q.referenced)),
        ];
        if let Some((sub, at)) = planar_only
            .into_iter()
            .find_map(|(sub, at)| at.map(|at| (sub, at)))
        {
            let is = if angle {
                "one angle"
            } else {
                "the rate of its angle"
            };
            return refuse(
                at,
                sub,
                &format!(
                    "a planar body turns about the plane's normal only: its {what} is {is}, with no component, frame or sequence"
                ),
            );
        }
        None
    } else {
        Some(match o.component.as_ref().map(|c| c.value) {
            Some(raw::ComponentRaw::X) => Component::X,
            Some(raw::ComponentRaw::Y) => Component::Y,
            Some(raw::ComponentRaw::Z) => Component::Z,
            Some(raw::ComponentRaw::Resultant) => Component::Resultant,
            None => {
                return refuse(
                    ro.referenced,
                    "component",
                    &format!(
                    "missing field `component` (x, y, z or resultant) for a spatial body's {what}"
                ),
                )
            }
        })
    };
    if !angle {
        let frame = match o.frame.as_ref().map(|f| f.value) {
            Some(raw::FrameRaw::Body) => Frame::Body,
            _ => Frame::Ground,
        };
        let kind = OutputKind::AngularVelocity {
            body,
            component,
            frame,
        };
        return Ok((kind, unit));
    }
    let angle = match component {
        None => BodyAngle::Planar,
        Some(Component::Resultant) => match &o.sequence {
            Some(q) => {
                return refuse(
                    q.referenced,
                    "sequence",
                    "the resultant angle is the single rotation's, which has no sequence",
                )
            }
            None => BodyAngle::Single,
        },
        Some(c) => {
            let axis = match c {
                Component::X => 0,
                Component::Y => 1,
                _ => 2,
            };
            let Some(given) = &o.sequence else {
                return refuse(
                    ro.referenced,
                    "sequence",
                    "missing field `sequence` for the angle about an axis: the successive rotations it is one of, e.g. `sequence: yxz` (about y, then x, then z: three different axes)",
                );
            };
            let mut letters: Vec<char> = given.value.chars().collect();
            letters.sort_unstable();
            letters.dedup();
            if letters.len() != given.value.chars().count() {
                return refuse(
                    given.referenced,
                    "sequence",
                    &format!(
                        "'{}' repeats an axis: a body's angles turn about three different axes (xyz, yxz, zyx, ...)",
                        given.value
                    ),
                );
            }
            // Three different letters: what is left to check is that they are axes.
            let sequence = super::spatial::sequence(&s.v, &o.sequence, ro.referenced, field)?;
            let step = sequence
                .iter()
                .position(|&a| a == axis)
                .expect("three axes");
            BodyAngle::Successive { sequence, step }
        }
    };
    Ok((OutputKind::Angle { body, angle }, unit))
}

/// A coordinate, in rad or m.
fn coordinate_output(
    s: &Resolved,
    ro: &Spanned<raw::RawOutput>,
    field: &str,
) -> Result<(OutputKind, &'static str)> {
    let name = required(&s.v, &ro.value.coordinate, ro, field, "coordinate")?;
    let index = s.coordinate_index(name, &format!("{field}.coordinate"))?;
    Ok((
        OutputKind::Coordinate(index),
        s.spec.coordinates[index].unit(),
    ))
}

/// The friction power of a belt, in W.
fn friction_power_output(
    s: &Resolved,
    ro: &Spanned<raw::RawOutput>,
    field: &str,
) -> Result<(OutputKind, &'static str)> {
    let e = required(&s.v, &ro.value.element, ro, field, "element")?;
    let spec = &s.spec;
    let element = if let Some(k) = spec.belts.iter().position(|b| b.name == e.value) {
        Element::Belt(k)
    } else if let Some(k) = spec.contacts.iter().position(|c| c.name == e.value) {
        if spec.contacts[k].friction.is_none() {
            return Err(s.v.err(
                e.referenced,
                format!("{field}.element"),
                format!("contact '{}' has no friction", e.value),
            ));
        }
        Element::Contact(k)
    } else {
        return Err(s.v.err(
            e.referenced,
            format!("{field}.element"),
            format!("unknown belt or contact '{}'", e.value),
        ));
    };
    Ok((OutputKind::FrictionPower { element }, "W"))
}

/// The force of a spring, contact or belt (of one of its spans), in N.
fn force_output(
    s: &Resolved,
    ro: &Spanned<raw::RawOutput>,
    field: &str,
) -> Result<(OutputKind, &'static str)> {
    let o = &ro.value;
    let e = required(&s.v, &o.element, ro, field, "element")?;
    let spec = &s.spec;
    let element = if let Some(k) = spec.springs.iter().position(|x| x.name == e.value) {
        Element::Spring(k)
    } else if let Some(k) = spec.contacts.iter().position(|x| x.name == e.value) {
        Element::Contact(k)
    } else if let Some(k) = spec.belts.iter().position(|x| x.name == e.value) {
        Element::Belt(k)
    } else {
        return Err(s.v.err(
            e.referenced,
            format!("{field}.element"),
            format!("unknown spring, contact or belt '{}'", e.value),
        ));
    };
    let span = o.span.as_ref().map_or(0, |x| x.value);
    let spans = match element {
        Element::Belt(k) => spec.belts[k].pulleys().len() + 1,
        _ => 1,
    };
    if span >= spans {
        let at = o.span.as_ref().map_or(ro.referenced, |x| x.referenced);
        return Err(s.v.err(
            at,
            format!("{field}.span"),
            format!("element '{}' has {spans} span(s)", e.value),
        ));
    }
    Ok((OutputKind::Force { element, span }, "N"))
}
