//! The `ground:` points and the `bodies:` with their mass, inertia, centre of mass and points;
//! and the lookups of a body, a `body.point` and a location in a body by name.

use serde_saphyr::{Location as Loc, Spanned};

use super::super::model::{Body, PointRef, Space, Vector};
use super::super::raw;
use super::{Resolved, Result};

/// The named points of ground, if any.
pub(super) fn ground(s: &mut Resolved, raw: &Option<Spanned<raw::RawGround>>) -> Result<()> {
    if let Some(g) = raw {
        s.ground = s.v.points(&g.value.points, "ground.points")?;
    }
    Ok(())
}

/// The bodies: at least one.
pub(super) fn bodies(s: &mut Resolved, raw: &[Spanned<raw::RawBody>]) -> Result<()> {
    for (i, rb) in raw.iter().enumerate() {
        let body = body(s, &rb.value, &format!("bodies[{i}]"))?;
        s.spec.bodies.push(body);
    }
    if s.spec.bodies.is_empty() {
        return Err(s
            .v
            .err(Loc::UNKNOWN, "bodies", "a model needs at least one body"));
    }
    Ok(())
}

/// A body not named `ground`, with a positive mass and inertia (planar: a moment; spatial: a
/// tensor, [`super::spatial::inertia_tensor`]).
fn body(s: &mut Resolved, b: &raw::RawBody, field: &str) -> Result<Body> {
    if b.name.value == "ground" {
        return Err(s.v.err(
            b.name.referenced,
            format!("{field}.name"),
            "'ground' is reserved for the fixed frame",
        ));
    }
    s.declare(&b.name, field)?;
    let mass = s.v.positive(&b.mass, &format!("{field}.mass"), "mass")?;
    let inertia_field = format!("{field}.inertia");
    let inertia = match (&b.inertia.value, s.v.space) {
        (raw::RawInertia::Moment(moment), Space::Planar) => {
            let moment = Spanned {
                value: moment.clone(),
                referenced: b.inertia.referenced,
                defined: b.inertia.defined,
            };
            vec![s.v.positive(&moment, &inertia_field, "inertia")?]
        }
        (raw::RawInertia::Tensor(tensor), Space::Spatial) => {
            super::spatial::inertia_tensor(&s.v, tensor, b.inertia.referenced, &inertia_field)?
        }
        (raw::RawInertia::Tensor(_), Space::Planar) => {
            return Err(s.v.err(
                b.inertia.referenced,
                inertia_field,
                "a planar body's inertia is one moment about the axis normal to the plane (kg m^2); a tensor {xx, yy, zz, ...} needs `space: spatial`",
            ))
        }
        (raw::RawInertia::Moment(_), Space::Spatial) => {
            return Err(s.v.err(
                b.inertia.referenced,
                inertia_field,
                "a spatial body's inertia is its tensor about the centre of mass in body axes, {xx: ..., yy: ..., zz: ..., xy: ..., xz: ..., yz: ...} (kg m^2; the products default to 0)",
            ))
        }
    };
    let com = match &b.com {
        Some(c) => s.v.vector(c, &format!("{field}.com"))?,
        None => s.v.zero(),
    };
    let points = s.v.points(&b.points, &format!("{field}.points"))?;
    Ok(Body {
        name: b.name.value.clone(),
        mass,
        inertia,
        com,
        points,
    })
}

impl Resolved<'_> {
    /// The body `name`, `None` for ground.
    pub(super) fn body_index(&self, name: &raw::Name, field: &str) -> Result<Option<usize>> {
        if name.value == "ground" {
            return Ok(None);
        }
        self.spec
            .bodies
            .iter()
            .position(|b| b.name == name.value)
            .map(Some)
            .ok_or_else(|| {
                self.v.err(
                    name.referenced,
                    field,
                    format!("unknown body '{}'", name.value),
                )
            })
    }

    /// The point `body.point`: one of the body's (or ground's) named points, its `origin` or a
    /// body's `com`.
    pub(super) fn point_ref(&self, name: &raw::Name, field: &str) -> Result<PointRef> {
        let Some((body, point)) = name.value.split_once('.') else {
            return Err(self.v.err(
                name.referenced,
                field,
                format!("'{}' is not of the form body.point", name.value),
            ));
        };
        let body_name = raw::Name {
            value: body.to_string(),
            referenced: name.referenced,
            defined: name.defined,
        };
        let b = self.body_index(&body_name, field)?;
        let local = match (b, point) {
            (_, "origin") => self.v.zero(),
            (Some(b), "com") => self.spec.bodies[b].com.clone(),
            _ => {
                let points = match b {
                    None => &self.ground,
                    Some(b) => &self.spec.bodies[b].points,
                };
                points
                    .iter()
                    .find(|(n, _)| n == point)
                    .map(|(_, p)| p.clone())
                    .ok_or_else(|| {
                        self.v.err(
                            name.referenced,
                            field,
                            format!("unknown point '{point}' of '{body}'"),
                        )
                    })?
            }
        };
        Ok(PointRef {
            label: name.value.clone(),
            body: b,
            local,
        })
    }

    /// A location in the frame of `body` (`None`: ground): coordinates, or one of its points.
    pub(super) fn location(
        &self,
        loc: &Spanned<raw::Location>,
        body: Option<usize>,
        field: &str,
    ) -> Result<Vector> {
        match &loc.value {
            raw::Location::Coordinates(items) => self.v.vector_items(items, loc.referenced, field),
            raw::Location::Point(p) => {
                let owner = body.map_or("ground", |b| self.spec.bodies[b].name.as_str());
                let name = raw::Name {
                    value: format!("{owner}.{p}"),
                    referenced: loc.referenced,
                    defined: loc.defined,
                };
                Ok(self.point_ref(&name, field)?.local)
            }
        }
    }
}
