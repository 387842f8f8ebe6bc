//! The `contacts:` section: a circle or ellipse on a moving body against a ground segment (a
//! sphere or ellipsoid against a ground parallelogram in a spatial model), with a linear or
//! tabulated elastic law, damping, optional unloading hysteresis and optional friction.

use serde_saphyr::Spanned;

use super::super::expr::Expr;
use super::super::model::{
    Contact, ContactElastic, ContactFriction, PointRef, Shape, Space, Surface, Unloading,
};
use super::super::posture;
use super::super::raw;
use super::{Resolved, Result, Validator};

/// Default penetration rate (m/s) over which a contact's hysteresis switches between loading and
/// unloading.
const DEFAULT_UNLOADING_VELOCITY: f64 = 0.05;

/// Default sliding velocity (m/s) over which a contact's friction force reaches 71 % of mu N.
const DEFAULT_FRICTION_VELOCITY: f64 = 0.01;

/// The contacts, in spec order.
pub(super) fn contacts(s: &mut Resolved, raw: &[Spanned<raw::RawContact>]) -> Result<()> {
    for (i, rc) in raw.iter().enumerate() {
        let contact = contact(s, rc, &format!("contacts[{i}]"))?;
        s.spec.contacts.push(contact);
    }
    Ok(())
}

/// A contact: a moving body, its shape and centre, a ground surface and the force law.
fn contact(s: &mut Resolved, rc: &Spanned<raw::RawContact>, field: &str) -> Result<Contact> {
    let c = &rc.value;
    s.declare(&c.name, field)?;
    let Some(body) = s.body_index(&c.body, &format!("{field}.body"))? else {
        return Err(s.v.err(
            c.body.referenced,
            format!("{field}.body"),
            "a contact is between a moving body and the ground",
        ));
    };
    let center = s.location(&c.center, Some(body), &format!("{field}.center"))?;
    let shape = shape(&s.v, rc, field)?;
    let surface = surface(s, &c.surface, field)?;
    let elastic = elastic(&s.v, rc, field)?;
    let damping =
        s.v.non_negative(&c.damping, &format!("{field}.damping"), "damping")?;
    let unloading = unloading(&s.v, c, field)?;
    let friction = friction(&s.v, c, field)?;
    Ok(Contact {
        name: c.name.value.clone(),
        body,
        center,
        shape,
        surface,
        elastic,
        damping,
        unloading,
        friction,
    })
}

/// The optional friction law: a coefficient >= 0 and its regularization velocity > 0.
fn friction(v: &Validator, c: &raw::RawContact, field: &str) -> Result<Option<ContactFriction>> {
    match (&c.friction, &c.friction_velocity) {
        (Some(mu), velocity) => {
            let coefficient =
                v.non_negative(mu, &format!("{field}.friction"), "friction coefficient")?;
            let velocity = match velocity {
                Some(e) => v.positive(
                    e,
                    &format!("{field}.friction_velocity"),
                    "friction velocity",
                )?,
                None => Expr::Number(DEFAULT_FRICTION_VELOCITY),
            };
            Ok(Some(ContactFriction {
                coefficient,
                velocity,
            }))
        }
        (None, Some(e)) => Err(v.err(
            e.referenced,
            format!("{field}.friction_velocity"),
            "`friction_velocity` needs `friction`",
        )),
        (None, None) => Ok(None),
    }
}

/// The shape: planar, a circle (a positive radius, no angle) or an ellipse (two positive
/// semi-axes, an angle); spatial, a sphere (a radius) or an ellipsoid (three semi-axes along
/// the body's axes, no angle).
fn shape(v: &Validator, rc: &Spanned<raw::RawContact>, field: &str) -> Result<Shape> {
    let c = &rc.value;
    let spatial = v.space == Space::Spatial;
    if let (Some(a), true) = (&c.angle, spatial || c.radius.is_some()) {
        let why = if spatial {
            "a sphere or an ellipsoid takes no angle: an ellipsoid's semi-axes are along its body's x, y and z axes"
        } else {
            "a circle takes no angle"
        };
        return Err(v.err(a.referenced, format!("{field}.angle"), why));
    }
    match (&c.radius, &c.semi_axes) {
        (Some(r), None) => {
            let radius = v.positive(r, &format!("{field}.radius"), "radius")?;
            Ok(if spatial {
                Shape::Sphere { radius }
            } else {
                Shape::Circle { radius }
            })
        }
        (None, Some(axes)) => {
            let n = if spatial { 3 } else { 2 };
            if axes.value.len() != n {
                let expected = if spatial { "[a, b, c]" } else { "[a, b]" };
                return Err(v.err(
                    axes.referenced,
                    format!("{field}.semi_axes"),
                    format!("expected {expected}"),
                ));
            }
            let semi_axes = axes
                .value
                .iter()
                .enumerate()
                .map(|(k, a)| v.positive(a, &format!("{field}.semi_axes[{k}]"), "semi-axis"))
                .collect::<Result<Vec<Expr>>>()?;
            if spatial {
                let semi_axes: [Expr; 3] = semi_axes.try_into().expect("three semi-axes");
                return Ok(Shape::Ellipsoid { semi_axes });
            }
            let [a, b]: [Expr; 2] = semi_axes.try_into().expect("two semi-axes");
            let angle = match &c.angle {
                Some(x) => v.expr(x, &format!("{field}.angle"))?,
                None => Expr::Number(0.0),
            };
            Ok(Shape::Ellipse { a, b, angle })
        }
        _ => Err(v.err(
            rc.referenced,
            field,
            if spatial {
                "give either `radius` (sphere) or `semi_axes` (ellipsoid)"
            } else {
                "give either `radius` (circle) or `semi_axes` (ellipse)"
            },
        )),
    }
}

/// The ground surface: planar, a segment of two distinct points [from, to]; spatial, a
/// parallelogram patch of three points [corner, edge end, edge end] that are not collinear.
fn surface(s: &Resolved, surface: &Spanned<Vec<raw::Name>>, field: &str) -> Result<Surface> {
    let spatial = s.v.space == Space::Spatial;
    let n = if spatial { 3 } else { 2 };
    if surface.value.len() != n {
        return Err(s.v.err(
            surface.referenced,
            format!("{field}.surface"),
            if spatial {
                "a surface is three ground points [corner, edge end, edge end]: the parallelogram with edges corner -> edge end, its free side along the edges' cross product"
            } else {
                "a surface is two ground points [from, to]"
            },
        ));
    }
    let mut points = Vec::new();
    for (k, name) in surface.value.iter().enumerate() {
        let p = s.point_ref(name, &format!("{field}.surface[{k}]"))?;
        if p.body.is_some() {
            return Err(s.v.err(
                name.referenced,
                format!("{field}.surface[{k}]"),
                "surface points must be ground points",
            ));
        }
        points.push(p);
    }
    if !spatial {
        let [a, b]: [PointRef; 2] = points.try_into().expect("two surface points");
        if posture::distance(&s.spec, &a, &b) <= 0.0 {
            return Err(s.v.err(
                surface.referenced,
                format!("{field}.surface"),
                "the surface segment has zero length",
            ));
        }
        return Ok(Surface::Segment([a, b]));
    }
    let [c0, c1, c2]: [PointRef; 3] = points.try_into().expect("three surface points");
    let at = |p: &PointRef| posture::position(&s.spec, p);
    let (o, e1, e2) = (at(&c0), at(&c1), at(&c2));
    let (e1, e2) = (
        [0, 1, 2].map(|i| e1[i] - o[i]),
        [0, 1, 2].map(|i| e2[i] - o[i]),
    );
    let normal = [
        e1[1] * e2[2] - e1[2] * e2[1],
        e1[2] * e2[0] - e1[0] * e2[2],
        e1[0] * e2[1] - e1[1] * e2[0],
    ];
    let area = normal.iter().map(|x| x * x).sum::<f64>().sqrt();
    let scale = |e: &[f64; 3]| e.iter().map(|x| x * x).sum::<f64>().sqrt();
    // Relative to the edges' lengths: a sliver of a patch is as degenerate as a point.
    if area <= 1e-12 * scale(&e1) * scale(&e2) {
        return Err(s.v.err(
            surface.referenced,
            format!("{field}.surface"),
            "the surface patch has zero area: its three points are collinear (or two coincide)",
        ));
    }
    Ok(Surface::Patch([c0, c1, c2]))
}

/// The elastic law: a non-negative stiffness or a force-penetration table.
fn elastic(v: &Validator, rc: &Spanned<raw::RawContact>, field: &str) -> Result<ContactElastic> {
    let c = &rc.value;
    match (&c.stiffness, &c.characteristic) {
        (Some(k), None) => Ok(ContactElastic::Linear(v.non_negative(
            k,
            &format!("{field}.stiffness"),
            "stiffness",
        )?)),
        (None, Some(table)) => Ok(ContactElastic::Table(
            v.characteristic(table, &format!("{field}.characteristic"))?,
        )),
        _ => Err(v.err(
            rc.referenced,
            field,
            "give either `stiffness` (linear) or `characteristic` (a force-penetration table)",
        )),
    }
}

/// The hysteresis: an unloading ratio in (0, 1] and a positive switching velocity, which only
/// goes with a ratio.
fn unloading(v: &Validator, c: &raw::RawContact, field: &str) -> Result<Option<Unloading>> {
    match (&c.unloading, &c.unloading_velocity) {
        (Some(r), velocity) => {
            let f = format!("{field}.unloading");
            let ratio = v.positive(r, &f, "unloading ratio")?;
            if v.number(r, r.referenced, &f)? > 1.0 {
                return Err(v.err(
                    r.referenced,
                    f,
                    "the unloading ratio is at most 1 (1: no hysteresis)",
                ));
            }
            let velocity = match velocity {
                Some(e) => v.positive(
                    e,
                    &format!("{field}.unloading_velocity"),
                    "unloading velocity",
                )?,
                None => Expr::Number(DEFAULT_UNLOADING_VELOCITY),
            };
            Ok(Some(Unloading { ratio, velocity }))
        }
        (None, Some(e)) => Err(v.err(
            e.referenced,
            format!("{field}.unloading_velocity"),
            "`unloading_velocity` needs `unloading`",
        )),
        (None, None) => Ok(None),
    }
}
