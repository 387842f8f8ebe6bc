//! From the spec as written ([`raw`]) to the resolved [`Spec`]: every name looked up, every
//! number checked, the joint tree ordered; each failure names the file, line:column and field.

use std::collections::HashMap;
use std::path::Path;

use serde_saphyr::{Location as Loc, Spanned};

use super::error::SpecError;
use super::expr::Expr;
use super::model::*;
use super::posture;
use super::raw::{self, Scalar};

mod roles;

/// Default penetration rate (m/s) over which a contact's hysteresis switches between loading and
/// unloading.
const DEFAULT_UNLOADING_VELOCITY: f64 = 0.05;

pub(super) type Result<T> = std::result::Result<T, SpecError>;

/// Resolves and checks a parsed spec.
pub fn validate(file: &Path, hash: String, raw: raw::RawSpec) -> Result<Spec> {
    let mut v = Validator {
        file,
        parameters: Vec::new(),
        parameter_index: HashMap::new(),
        derived: HashMap::new(),
    };
    v.check_identifier(&raw.name, "name")?;
    v.parameters(&raw.parameters)?;
    let gravity = match &raw.gravity {
        Some(g) => v.pair(g, "gravity")?,
        None => [Expr::Number(0.0), Expr::Number(-9.81)],
    };
    let mut names = Names::default();
    // Parameter names (duplicates among them were reported by `parameters`) share one namespace
    // with every other name in the spec.
    for rp in &raw.parameters {
        names.seen.insert(rp.value.name.value.clone());
    }

    let mut inputs = Vec::new();
    for (i, ri) in raw.inputs.iter().enumerate() {
        let field = format!("inputs[{i}]");
        v.check_identifier(&ri.value.name, &format!("{field}.name"))?;
        names.claim(
            &v,
            &ri.value.name.value,
            ri.value.name.referenced,
            &format!("{field}.name"),
        )?;
        let kind = match ri.value.kind.value {
            raw::InputKindRaw::Force => InputKind::Force,
            raw::InputKindRaw::Field => InputKind::Field,
        };
        let default_unit = if kind == InputKind::Force {
            "N"
        } else {
            "m/s^2"
        };
        let unit = ri
            .value
            .unit
            .as_ref()
            .map_or(default_unit.to_string(), |u| u.value.clone());
        inputs.push(Input {
            name: ri.value.name.value.clone(),
            unit,
            kind,
        });
    }
    let input_index = |name: &raw::Name, field: &str, kind: InputKind| -> Result<usize> {
        let i = inputs
            .iter()
            .position(|inp| inp.name == name.value)
            .ok_or_else(|| {
                v.err(
                    name.referenced,
                    field,
                    format!("unknown input '{}'", name.value),
                )
            })?;
        if inputs[i].kind != kind {
            let want = if kind == InputKind::Force {
                "force"
            } else {
                "field"
            };
            return Err(v.err(
                name.referenced,
                field,
                format!("input '{}' is not of kind {want}", name.value),
            ));
        }
        Ok(i)
    };

    let field = match &raw.field {
        Some(f) => Some(Field {
            input: input_index(&f.value.input, "field.input", InputKind::Field)?,
            direction: v.unit_direction(&f.value.direction, "field.direction")?,
        }),
        None => None,
    };
    let field_inputs = inputs.iter().filter(|i| i.kind == InputKind::Field).count();
    if field_inputs > 0 && field.is_none() {
        let i = inputs
            .iter()
            .position(|i| i.kind == InputKind::Field)
            .unwrap_or(0);
        return Err(v.err(
            raw.inputs[i].value.kind.referenced,
            format!("inputs[{i}].kind"),
            "a field input needs a `field:` section",
        ));
    }

    // Ground points, then bodies and their points.
    let mut ground_points = Vec::new();
    if let Some(g) = &raw.ground {
        ground_points = v.points(&g.value.points, "ground.points")?;
    }
    let mut bodies = Vec::new();
    for (i, rb) in raw.bodies.iter().enumerate() {
        let b = &rb.value;
        let field = format!("bodies[{i}]");
        v.check_identifier(&b.name, &format!("{field}.name"))?;
        if b.name.value == "ground" {
            return Err(v.err(
                b.name.referenced,
                format!("{field}.name"),
                "'ground' is reserved for the fixed frame",
            ));
        }
        names.claim(
            &v,
            &b.name.value,
            b.name.referenced,
            &format!("{field}.name"),
        )?;
        let mass = v.positive(&b.mass, &format!("{field}.mass"), "mass")?;
        let inertia = v.positive(&b.inertia, &format!("{field}.inertia"), "inertia")?;
        let com = match &b.com {
            Some(c) => v.pair(c, &format!("{field}.com"))?,
            None => [Expr::Number(0.0), Expr::Number(0.0)],
        };
        let points = v.points(&b.points, &format!("{field}.points"))?;
        bodies.push(Body {
            name: b.name.value.clone(),
            mass,
            inertia,
            com,
            points,
        });
    }
    if bodies.is_empty() {
        return Err(v.err(Loc::UNKNOWN, "bodies", "a model needs at least one body"));
    }
    let body_index = |name: &raw::Name, field: &str| -> Result<Option<usize>> {
        if name.value == "ground" {
            return Ok(None);
        }
        bodies
            .iter()
            .position(|b| b.name == name.value)
            .map(Some)
            .ok_or_else(|| {
                v.err(
                    name.referenced,
                    field,
                    format!("unknown body '{}'", name.value),
                )
            })
    };
    let point_ref = |name: &raw::Name, field: &str| -> Result<PointRef> {
        let Some((body, point)) = name.value.split_once('.') else {
            return Err(v.err(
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
        let b = body_index(&body_name, field)?;
        let list = match b {
            None => &ground_points,
            Some(b) => &bodies[b].points,
        };
        let local = match point {
            "origin" => [Expr::Number(0.0), Expr::Number(0.0)],
            "com" if b.is_some() => bodies[b.unwrap_or(0)].com.clone(),
            _ => list
                .iter()
                .find(|(n, _)| n == point)
                .map(|(_, p)| p.clone())
                .ok_or_else(|| {
                    v.err(
                        name.referenced,
                        field,
                        format!("unknown point '{point}' of '{body}'"),
                    )
                })?,
        };
        Ok(PointRef {
            label: name.value.clone(),
            body: b,
            local,
        })
    };

    // Joints: one parent joint per body, a tree hanging from ground.
    let mut coordinates = Vec::new();
    let mut joints_spec_order = Vec::new();
    let mut parent_joint: Vec<Option<usize>> = vec![None; bodies.len()];
    for (j, rj) in raw.joints.iter().enumerate() {
        let jt = &rj.value;
        let field = format!("joints[{j}]");
        v.check_identifier(&jt.name, &format!("{field}.name"))?;
        names.claim(
            &v,
            &jt.name.value,
            jt.name.referenced,
            &format!("{field}.name"),
        )?;
        let parent = body_index(&jt.parent, &format!("{field}.parent"))?;
        let Some(child) = body_index(&jt.child, &format!("{field}.child"))? else {
            return Err(v.err(
                jt.child.referenced,
                format!("{field}.child"),
                "ground cannot be a child",
            ));
        };
        if parent == Some(child) {
            return Err(v.err(
                jt.child.referenced,
                format!("{field}.child"),
                "a body cannot be its own parent",
            ));
        }
        if let Some(previous) = parent_joint[child] {
            return Err(v.err(
                jt.child.referenced,
                format!("{field}.child"),
                format!(
                    "body '{}' already has a parent joint ('{}'): bodies form a tree",
                    bodies[child].name, raw.joints[previous].value.name.value
                ),
            ));
        }
        parent_joint[child] = Some(j);
        let location = |loc: &Option<Spanned<raw::Location>>,
                        body: Option<usize>,
                        sub: &str|
         -> Result<Vec2> {
            let Some(loc) = loc else {
                return Ok([Expr::Number(0.0), Expr::Number(0.0)]);
            };
            let f = format!("{field}.{sub}");
            match &loc.value {
                raw::Location::Coordinates(items) => v.pair_items(items, loc.referenced, &f),
                raw::Location::Point(p) => {
                    let label =
                        format!("{}.{p}", body.map_or("ground", |b| bodies[b].name.as_str()));
                    let name = raw::Name {
                        value: label,
                        referenced: loc.referenced,
                        defined: loc.defined,
                    };
                    Ok(point_ref(&name, &f)?.local)
                }
            }
        };
        let parent_at = location(&jt.parent_point, parent, "parent_point")?;
        let child_at = location(&jt.child_point, Some(child), "child_point")?;
        let (kind, default_names, kinds): (JointKind, Vec<String>, Vec<CoordinateKind>) =
            match jt.kind.value {
                raw::JointTypeRaw::Revolute => (
                    JointKind::Revolute,
                    vec![jt.name.value.clone()],
                    vec![CoordinateKind::Rotation],
                ),
                raw::JointTypeRaw::Prismatic => {
                    let Some(axis) = &jt.axis else {
                        return Err(v.err(
                            rj.referenced,
                            format!("{field}.axis"),
                            "a prismatic joint needs an axis",
                        ));
                    };
                    let axis = v.unit_direction(axis, &format!("{field}.axis"))?;
                    let frame = match jt.axis_frame.as_ref().map(|f| f.value) {
                        Some(raw::AxisFrameRaw::Ground) => AxisFrame::Ground,
                        _ => AxisFrame::Parent,
                    };
                    (
                        JointKind::Prismatic { axis, frame },
                        vec![jt.name.value.clone()],
                        vec![CoordinateKind::Translation],
                    )
                }
                raw::JointTypeRaw::Planar => {
                    if parent.is_some() {
                        return Err(v.err(
                            jt.parent.referenced,
                            format!("{field}.parent"),
                            "a planar (floating) joint must hang from ground",
                        ));
                    }
                    let n = &jt.name.value;
                    (
                        JointKind::Planar,
                        vec![format!("{n}_x"), format!("{n}_z"), format!("{n}_pitch")],
                        vec![
                            CoordinateKind::Translation,
                            CoordinateKind::Translation,
                            CoordinateKind::Rotation,
                        ],
                    )
                }
            };
        if jt.kind.value != raw::JointTypeRaw::Prismatic {
            if let Some(axis) = &jt.axis {
                return Err(v.err(
                    axis.referenced,
                    format!("{field}.axis"),
                    "only a prismatic joint has an axis",
                ));
            }
        }
        let n = default_names.len();
        let coordinate_names = match &jt.coordinates {
            None => default_names,
            Some(list) => {
                if list.value.len() != n {
                    return Err(v.err(
                        list.referenced,
                        format!("{field}.coordinates"),
                        format!(
                            "this joint has {n} coordinate(s), {} named",
                            list.value.len()
                        ),
                    ));
                }
                for (k, c) in list.value.iter().enumerate() {
                    v.check_identifier(c, &format!("{field}.coordinates[{k}]"))?;
                }
                list.value.iter().map(|c| c.value.clone()).collect()
            }
        };
        let initial = |given: &Option<Spanned<raw::OneOrMany>>, sub: &str| -> Result<Vec<f64>> {
            let f = format!("{field}.{sub}");
            let Some(given) = given else {
                return Ok(vec![0.0; n]);
            };
            let items: Vec<&raw::Value> = match &given.value {
                raw::OneOrMany::One(x) => vec![x],
                raw::OneOrMany::Many(xs) => xs.iter().collect(),
            };
            if items.len() != n {
                return Err(v.err(
                    given.referenced,
                    f,
                    format!("expected {n} value(s), got {}", items.len()),
                ));
            }
            items
                .iter()
                .map(|x| v.number(x, given.referenced, &f))
                .collect()
        };
        let q0 = initial(&jt.initial_position, "initial_position")?;
        let qd0 = initial(&jt.initial_velocity, "initial_velocity")?;
        let mut indices = Vec::new();
        for k in 0..n {
            let loc = jt
                .coordinates
                .as_ref()
                .map_or(jt.name.referenced, |c| c.value[k].referenced);
            if coordinate_names[k] != jt.name.value {
                names.claim(
                    &v,
                    &coordinate_names[k],
                    loc,
                    &format!("{field}.coordinates[{k}]"),
                )?;
            }
            indices.push(coordinates.len());
            coordinates.push(Coordinate {
                name: coordinate_names[k].clone(),
                kind: kinds[k],
                initial_position: q0[k],
                initial_velocity: qd0[k],
            });
        }
        let spring = match &jt.spring {
            Some(s) => {
                if n != 1 {
                    return Err(v.err(
                        s.referenced,
                        format!("{field}.spring"),
                        "a planar joint takes no spring",
                    ));
                }
                let k = v.non_negative(
                    &s.value.stiffness,
                    &format!("{field}.spring.stiffness"),
                    "stiffness",
                )?;
                let rest = match &s.value.rest {
                    Some(r) => v.expr(r, &format!("{field}.spring.rest"))?,
                    None => Expr::Number(0.0),
                };
                Some((k, rest))
            }
            None => None,
        };
        let damping = match &jt.damping {
            Some(d) => {
                if n != 1 {
                    return Err(v.err(
                        d.referenced,
                        format!("{field}.damping"),
                        "a planar joint takes no damper",
                    ));
                }
                Some(v.non_negative(d, &format!("{field}.damping"), "damping")?)
            }
            None => None,
        };
        joints_spec_order.push(Joint {
            name: jt.name.value.clone(),
            kind,
            parent,
            child,
            parent_at,
            child_at,
            coordinates: indices,
            spring,
            damping,
        });
    }
    for (b, pj) in parent_joint.iter().enumerate() {
        if pj.is_none() {
            return Err(v.err(
                raw.bodies[b].value.name.referenced,
                format!("bodies[{b}]"),
                format!(
                    "body '{}' has no parent joint: it would be a second root beside ground",
                    bodies[b].name
                ),
            ));
        }
    }
    let joints = tree_order(&v, &raw, joints_spec_order)?;

    let mut spec = Spec {
        name: raw.name.value.clone(),
        description: raw.description.clone(),
        formulation: match raw.formulation {
            raw::FormulationRaw::Expanded => Formulation::Expanded,
            raw::FormulationRaw::Recursive => Formulation::Recursive,
        },
        hash,
        gravity,
        parameters: Vec::new(),
        inputs: inputs.clone(),
        field,
        bodies: bodies.clone(),
        joints,
        coordinates,
        springs: Vec::new(),
        contacts: Vec::new(),
        loads: Vec::new(),
        belts: Vec::new(),
        outputs: Vec::new(),
        roles: Roles::default(),
    };
    spec.parameters = v.parameters.clone();

    for (i, rs) in raw.springs.iter().enumerate() {
        let s = &rs.value;
        let field = format!("springs[{i}]");
        v.check_identifier(&s.name, &format!("{field}.name"))?;
        names.claim(
            &v,
            &s.name.value,
            s.name.referenced,
            &format!("{field}.name"),
        )?;
        let from = point_ref(&s.from, &format!("{field}.from"))?;
        let to = point_ref(&s.to, &format!("{field}.to"))?;
        let stiffness = match &s.stiffness {
            Some(k) => v.non_negative(k, &format!("{field}.stiffness"), "stiffness")?,
            None => Expr::Number(0.0),
        };
        let damping = match &s.damping {
            Some(c) => v.non_negative(c, &format!("{field}.damping"), "damping")?,
            None => Expr::Number(0.0),
        };
        let rest_length = match &s.rest_length {
            Some(r) => v.non_negative(r, &format!("{field}.rest_length"), "rest length")?,
            None => {
                let l = posture::distance(&spec, &from, &to);
                measured_length(&mut spec, &mut names, &v, &s.name, "", "spring", &field, l)?
            }
        };
        spec.springs.push(Spring {
            name: s.name.value.clone(),
            from,
            to,
            stiffness,
            rest_length,
            damping,
        });
    }

    for (i, rc) in raw.contacts.iter().enumerate() {
        let c = &rc.value;
        let field = format!("contacts[{i}]");
        v.check_identifier(&c.name, &format!("{field}.name"))?;
        names.claim(
            &v,
            &c.name.value,
            c.name.referenced,
            &format!("{field}.name"),
        )?;
        let Some(body) = body_index(&c.body, &format!("{field}.body"))? else {
            return Err(v.err(
                c.body.referenced,
                format!("{field}.body"),
                "a contact is between a moving body and the ground",
            ));
        };
        let center = match &c.center.value {
            raw::Location::Coordinates(items) => {
                v.pair_items(items, c.center.referenced, &format!("{field}.center"))?
            }
            raw::Location::Point(p) => {
                let name = raw::Name {
                    value: format!("{}.{p}", spec.bodies[body].name),
                    referenced: c.center.referenced,
                    defined: c.center.defined,
                };
                point_ref(&name, &format!("{field}.center"))?.local
            }
        };
        let shape = match (&c.radius, &c.semi_axes) {
            (Some(r), None) => {
                if let Some(a) = &c.angle {
                    return Err(v.err(
                        a.referenced,
                        format!("{field}.angle"),
                        "a circle takes no angle",
                    ));
                }
                Shape::Circle {
                    radius: v.positive(r, &format!("{field}.radius"), "radius")?,
                }
            }
            (None, Some(axes)) => {
                if axes.value.len() != 2 {
                    return Err(v.err(
                        axes.referenced,
                        format!("{field}.semi_axes"),
                        "expected [a, b]",
                    ));
                }
                let a = v.positive(
                    &axes.value[0],
                    &format!("{field}.semi_axes[0]"),
                    "semi-axis",
                )?;
                let b = v.positive(
                    &axes.value[1],
                    &format!("{field}.semi_axes[1]"),
                    "semi-axis",
                )?;
                let angle = match &c.angle {
                    Some(x) => v.expr(x, &format!("{field}.angle"))?,
                    None => Expr::Number(0.0),
                };
                Shape::Ellipse { a, b, angle }
            }
            _ => {
                return Err(v.err(
                    rc.referenced,
                    field.clone(),
                    "give either `radius` (circle) or `semi_axes` (ellipse)",
                ))
            }
        };
        if c.surface.value.len() != 2 {
            return Err(v.err(
                c.surface.referenced,
                format!("{field}.surface"),
                "a surface is two ground points [from, to]",
            ));
        }
        let mut ends = Vec::new();
        for (k, name) in c.surface.value.iter().enumerate() {
            let p = point_ref(name, &format!("{field}.surface[{k}]"))?;
            if p.body.is_some() {
                return Err(v.err(
                    name.referenced,
                    format!("{field}.surface[{k}]"),
                    "surface points must be ground points",
                ));
            }
            ends.push(p);
        }
        let [a, b]: [PointRef; 2] = ends.try_into().expect("two surface points");
        if posture::distance(&spec, &a, &b) <= 0.0 {
            return Err(v.err(
                c.surface.referenced,
                format!("{field}.surface"),
                "the surface segment has zero length",
            ));
        }
        let elastic = match (&c.stiffness, &c.characteristic) {
            (Some(k), None) => ContactElastic::Linear(v.non_negative(
                k,
                &format!("{field}.stiffness"),
                "stiffness",
            )?),
            (None, Some(table)) => {
                ContactElastic::Table(v.characteristic(table, &format!("{field}.characteristic"))?)
            }
            _ => return Err(v.err(
                rc.referenced,
                field.clone(),
                "give either `stiffness` (linear) or `characteristic` (a force-penetration table)",
            )),
        };
        let damping = v.non_negative(&c.damping, &format!("{field}.damping"), "damping")?;
        let unloading = match (&c.unloading, &c.unloading_velocity) {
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
                Some(Unloading { ratio, velocity })
            }
            (None, Some(e)) => {
                return Err(v.err(
                    e.referenced,
                    format!("{field}.unloading_velocity"),
                    "`unloading_velocity` needs `unloading`",
                ))
            }
            (None, None) => None,
        };
        spec.contacts.push(Contact {
            name: c.name.value.clone(),
            body,
            center,
            shape,
            surface: [a, b],
            elastic,
            damping,
            unloading,
        });
    }

    for (i, rl) in raw.loads.iter().enumerate() {
        let l = &rl.value;
        let field = format!("loads[{i}]");
        v.check_identifier(&l.name, &format!("{field}.name"))?;
        names.claim(
            &v,
            &l.name.value,
            l.name.referenced,
            &format!("{field}.name"),
        )?;
        let input = input_index(&l.input, &format!("{field}.input"), InputKind::Force)?;
        let point = point_ref(&l.point, &format!("{field}.point"))?;
        if point.body.is_none() {
            return Err(v.err(
                l.point.referenced,
                format!("{field}.point"),
                "a load acts on a moving body",
            ));
        }
        let direction = v.unit_direction(&l.direction, &format!("{field}.direction"))?;
        spec.loads.push(Load {
            name: l.name.value.clone(),
            input,
            point,
            direction,
        });
    }

    for (i, rb) in raw.belts.iter().enumerate() {
        let b = &rb.value;
        let field = format!("belts[{i}]");
        v.check_identifier(&b.name, &format!("{field}.name"))?;
        names.claim(
            &v,
            &b.name.value,
            b.name.referenced,
            &format!("{field}.name"),
        )?;
        let n = b.path.value.len();
        if n < 2 {
            return Err(v.err(
                b.path.referenced,
                format!("{field}.path"),
                "a belt path needs at least two points",
            ));
        }
        let elastic_spans = b.strain_stiffness.is_some();
        let mut path = Vec::new();
        for (k, pp) in b.path.value.iter().enumerate() {
            let f = format!("{field}.path[{k}]");
            let point = point_ref(&pp.value.point, &format!("{f}.point"))?;
            let friction = match &pp.value.friction {
                Some(fr) => {
                    if k == 0 || k == n - 1 {
                        return Err(v.err(
                            fr.referenced,
                            format!("{f}.friction"),
                            "the ends of a belt are not pulleys",
                        ));
                    }
                    if point.body.is_some() {
                        return Err(v.err(
                            fr.referenced,
                            format!("{f}.friction"),
                            "a friction pulley is fixed: use a ground point",
                        ));
                    }
                    Some(v.non_negative(fr, &format!("{f}.friction"), "friction coefficient")?)
                }
                None => None,
            };
            let slip = match (&pp.value.slip, friction.is_some(), elastic_spans) {
                (Some(name), true, true) => {
                    let f = format!("{f}.slip");
                    let i = coordinate_index(&v, &spec, name, &f)?;
                    if spec.coordinates[i].kind != CoordinateKind::Translation {
                        return Err(v.err(
                            name.referenced,
                            f,
                            "the slip of webbing is a translation: use a prismatic joint's coordinate",
                        ));
                    }
                    if path.iter().any(|p: &PathPoint| p.slip == Some(i)) {
                        return Err(v.err(
                            name.referenced,
                            f,
                            "each pulley needs its own slip coordinate",
                        ));
                    }
                    Some(i)
                }
                (None, true, true) => {
                    return Err(v.err(
                        pp.referenced,
                        format!("{f}.slip"),
                        "with `strain_stiffness` every span stretches, so every friction pulley needs a `slip` coordinate",
                    ))
                }
                (Some(name), _, _) => {
                    return Err(v.err(
                        name.referenced,
                        format!("{f}.slip"),
                        "`slip` belongs to the friction pulleys of a belt with `strain_stiffness`",
                    ))
                }
                (None, _, _) => None,
            };
            path.push(PathPoint {
                point,
                friction,
                slip,
            });
        }
        if path[0].point.body.is_none() {
            return Err(v.err(
                b.path.value[0].value.point.referenced,
                format!("{field}.path[0].point"),
                "the driven end of a belt is a point on a moving body",
            ));
        }
        let slip_velocity = match &b.slip_velocity {
            Some(s) => v.positive(s, &format!("{field}.slip_velocity"), "slip velocity")?,
            None => Expr::Number(1e-3),
        };
        let compliance = match (&b.stiffness, &b.strain_stiffness) {
            (Some(k), None) => {
                if let Some(c) = &b.strain_damping {
                    return Err(v.err(
                        c.referenced,
                        format!("{field}.strain_damping"),
                        "`strain_damping` goes with `strain_stiffness`; use `damping`",
                    ));
                }
                let stiffness = v.positive(k, &format!("{field}.stiffness"), "stiffness")?;
                let damping = match &b.damping {
                    Some(c) => v.non_negative(c, &format!("{field}.damping"), "damping")?,
                    None => Expr::Number(0.0),
                };
                let rest_length = match &b.rest_length {
                    Some(r) => v.positive(r, &format!("{field}.rest_length"), "rest length")?,
                    None => {
                        let l: f64 = path
                            .windows(2)
                            .map(|w| posture::distance(&spec, &w[0].point, &w[1].point))
                            .sum();
                        measured_length(&mut spec, &mut names, &v, &b.name, "", "belt", &field, l)?
                    }
                };
                BeltCompliance::Lumped {
                    stiffness,
                    damping,
                    rest_length,
                }
            }
            (None, Some(k)) => {
                for (given, name) in [
                    (&b.damping, "damping"),
                    (&b.rest_length, "rest_length"),
                ] {
                    if let Some(x) = given {
                        return Err(v.err(
                            x.referenced,
                            format!("{field}.{name}"),
                            format!("a belt with `strain_stiffness` takes no `{name}`: each span's is its own, measured in the initial state"),
                        ));
                    }
                }
                let strain_stiffness =
                    v.positive(k, &format!("{field}.strain_stiffness"), "strain stiffness")?;
                let strain_damping = match &b.strain_damping {
                    Some(c) => {
                        v.non_negative(c, &format!("{field}.strain_damping"), "strain damping")?
                    }
                    None => Expr::Number(0.0),
                };
                let mut bounds = vec![0];
                bounds.extend((0..n).filter(|&i| path[i].friction.is_some()));
                bounds.push(n - 1);
                let mut rest_lengths = Vec::new();
                for (j, w) in bounds.windows(2).enumerate() {
                    let l: f64 = (w[0]..w[1])
                        .map(|i| posture::distance(&spec, &path[i].point, &path[i + 1].point))
                        .sum();
                    if l <= 0.0 {
                        return Err(v.err(
                            b.path.referenced,
                            format!("{field}.path"),
                            format!("span {j} has zero length in the initial state"),
                        ));
                    }
                    let suffix = format!("_span{j}");
                    rest_lengths.push(measured_length(
                        &mut spec, &mut names, &v, &b.name, &suffix, "belt span", &field, l,
                    )?);
                }
                BeltCompliance::Spans {
                    strain_stiffness,
                    strain_damping,
                    rest_lengths,
                }
            }
            _ => {
                return Err(v.err(
                    rb.referenced,
                    field.clone(),
                    "give either `stiffness` (span 0 elastic) or `strain_stiffness` (every span elastic)",
                ))
            }
        };
        spec.belts.push(Belt {
            name: b.name.value.clone(),
            path,
            compliance,
            slip_velocity,
        });
    }

    for (i, ro) in raw.outputs.iter().enumerate() {
        let o = &ro.value;
        let field = format!("outputs[{i}]");
        v.check_identifier(&o.name, &format!("{field}.name"))?;
        names.claim(
            &v,
            &o.name.value,
            o.name.referenced,
            &format!("{field}.name"),
        )?;
        let need = |x: Option<&raw::Name>, sub: &str| -> Result<raw::Name> {
            x.cloned().ok_or_else(|| {
                v.err(
                    ro.referenced,
                    format!("{field}.{sub}"),
                    format!("missing field `{sub}` for this kind of output"),
                )
            })
        };
        let (kind, unit) = match o.kind.value {
            raw::OutputKindRaw::Acceleration
            | raw::OutputKindRaw::Velocity
            | raw::OutputKindRaw::Position => {
                let point =
                    point_ref(&need(o.point.as_ref(), "point")?, &format!("{field}.point"))?;
                let component = match o.component.as_ref().map(|c| c.value) {
                    Some(raw::ComponentRaw::X) | None => Component::X,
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
                    let loc = o.inertial.as_ref().map_or(ro.referenced, |b| b.referenced);
                    return Err(v.err(
                        loc,
                        format!("{field}.inertial"),
                        "only accelerations can be inertial",
                    ));
                }
                (
                    OutputKind::Point {
                        point,
                        derivative,
                        component,
                        frame,
                        inertial,
                    },
                    unit.to_string(),
                )
            }
            raw::OutputKindRaw::Coordinate => {
                let c = need(o.coordinate.as_ref(), "coordinate")?;
                let index = coordinate_index(&v, &spec, &c, &format!("{field}.coordinate"))?;
                let unit = if spec.coordinates[index].kind == CoordinateKind::Rotation {
                    "rad"
                } else {
                    "m"
                };
                (OutputKind::Coordinate(index), unit.to_string())
            }
            raw::OutputKindRaw::FrictionPower => {
                let e = need(o.element.as_ref(), "element")?;
                let belt = spec
                    .belts
                    .iter()
                    .position(|b| b.name == e.value)
                    .ok_or_else(|| {
                        v.err(
                            e.referenced,
                            format!("{field}.element"),
                            format!("unknown belt '{}'", e.value),
                        )
                    })?;
                (OutputKind::FrictionPower { belt }, "W".to_string())
            }
            raw::OutputKindRaw::Force => {
                let e = need(o.element.as_ref(), "element")?;
                let f = format!("{field}.element");
                let element = if let Some(k) = spec.springs.iter().position(|s| s.name == e.value) {
                    Element::Spring(k)
                } else if let Some(k) = spec.contacts.iter().position(|s| s.name == e.value) {
                    Element::Contact(k)
                } else if let Some(k) = spec.belts.iter().position(|s| s.name == e.value) {
                    Element::Belt(k)
                } else {
                    return Err(v.err(
                        e.referenced,
                        f,
                        format!("unknown spring, contact or belt '{}'", e.value),
                    ));
                };
                let span = o.span.as_ref().map_or(0, |s| s.value);
                let spans = match element {
                    Element::Belt(k) => spec.belts[k].pulleys().len() + 1,
                    _ => 1,
                };
                if span >= spans {
                    let loc = o.span.as_ref().map_or(ro.referenced, |s| s.referenced);
                    return Err(v.err(
                        loc,
                        format!("{field}.span"),
                        format!("element '{}' has {spans} span(s)", e.value),
                    ));
                }
                (OutputKind::Force { element, span }, "N".to_string())
            }
        };
        spec.outputs.push(Output {
            name: o.name.value.clone(),
            unit,
            kind,
        });
    }
    if let Some(r) = &raw.roles {
        spec.roles = roles::roles(&v, r, &spec)?;
    }
    Ok(spec)
}

/// The index of the coordinate `name`.
fn coordinate_index(v: &Validator, spec: &Spec, name: &raw::Name, field: &str) -> Result<usize> {
    spec.coordinates
        .iter()
        .position(|x| x.name == name.value)
        .ok_or_else(|| {
            v.err(
                name.referenced,
                field,
                format!("unknown coordinate '{}'", name.value),
            )
        })
}

/// The generated parameter `<element><part>_rest_length`, defaulting to the element's (or its
/// part's) `length` (m) measured in the initial state.
#[allow(clippy::too_many_arguments)]
fn measured_length(
    spec: &mut Spec,
    names: &mut Names,
    v: &Validator,
    element: &raw::Name,
    part: &str,
    kind: &str,
    field: &str,
    length: f64,
) -> Result<Expr> {
    let name = format!("{}{part}_rest_length", element.value);
    names.claim(v, &name, element.referenced, &format!("{field}.name"))?;
    spec.parameters.push(Parameter {
        name,
        unit: "m".to_string(),
        default: length,
        min: f64::NEG_INFINITY,
        max: f64::INFINITY,
        uncertain: false,
        description: format!("length of {kind} {} in the initial state", element.value),
    });
    Ok(Expr::Parameter(spec.parameters.len() - 1))
}

/// Orders joints so that each parent body is placed before its children; reports cycles.
fn tree_order(v: &Validator, raw: &raw::RawSpec, joints: Vec<Joint>) -> Result<Vec<Joint>> {
    let n = joints.len();
    let mut placed = vec![false; n];
    let mut body_placed = vec![false; joints.iter().map(|j| j.child + 1).max().unwrap_or(0)];
    let mut order = Vec::with_capacity(n);
    while order.len() < n {
        let before = order.len();
        for j in 0..n {
            if !placed[j]
                && joints[j]
                    .parent
                    .is_none_or(|p| body_placed.get(p).copied().unwrap_or(false))
            {
                placed[j] = true;
                body_placed[joints[j].child] = true;
                order.push(j);
            }
        }
        if order.len() == before {
            // An unplaced joint is on a cycle or hangs below one: walk up its parents to the
            // cycle and report the cycle's first joint in spec order.
            let joint_of = |b: usize| joints.iter().position(|jt| jt.child == b);
            let mut j = (0..n).find(|&j| !placed[j]).unwrap_or(0);
            let mut walked = Vec::new();
            while !walked.contains(&j) {
                walked.push(j);
                match joints[j].parent.and_then(joint_of) {
                    Some(up) => j = up,
                    None => break,
                }
            }
            let start = walked.iter().position(|&k| k == j).unwrap_or(0);
            let j = walked[start..].iter().copied().min().unwrap_or(j);
            return Err(v.err(
                raw.joints[j].value.parent.referenced,
                format!("joints[{j}].parent"),
                format!(
                    "joint '{}' is part of a cycle: bodies must form a tree hanging from ground",
                    joints[j].name
                ),
            ));
        }
    }
    let mut slots: Vec<Option<Joint>> = joints.into_iter().map(Some).collect();
    Ok(order
        .into_iter()
        .map(|j| slots[j].take().expect("each joint once"))
        .collect())
}

/// Tracks names so that every body, joint, coordinate, parameter, input, element and output is unique.
#[derive(Default)]
struct Names {
    seen: std::collections::HashSet<String>,
}

impl Names {
    fn claim(&mut self, v: &Validator, name: &str, at: Loc, field: &str) -> Result<()> {
        if !self.seen.insert(name.to_string()) {
            return Err(v.err(at, field, format!("duplicate name '{name}'")));
        }
        Ok(())
    }
}

pub(super) struct Validator<'a> {
    file: &'a Path,
    /// Independent parameters: run-time inputs.
    parameters: Vec<Parameter>,
    parameter_index: HashMap<String, usize>,
    /// Parameters given by expressions: substituted where used.
    derived: HashMap<String, Expr>,
}

impl Validator<'_> {
    pub(super) fn err(
        &self,
        at: Loc,
        field: impl Into<String>,
        message: impl Into<String>,
    ) -> SpecError {
        SpecError::new(self.file, at, field, message)
    }

    fn check_identifier(&self, name: &raw::Name, field: &str) -> Result<()> {
        let s = &name.value;
        let ok = s.chars().next().is_some_and(|c| c.is_ascii_alphabetic())
            && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
            && !s.ends_with('_');
        if !ok {
            return Err(self.err(name.referenced, field, format!("'{s}' is not a name: use letters, digits and inner underscores, starting with a letter")));
        }
        if s == "pi" {
            return Err(self.err(name.referenced, field, "'pi' is reserved"));
        }
        Ok(())
    }

    /// Parameters in order: numbers become run-time parameters, expressions are substituted.
    fn parameters(&mut self, raw: &[Spanned<raw::RawParameter>]) -> Result<()> {
        for (i, rp) in raw.iter().enumerate() {
            let p = &rp.value;
            let field = format!("parameters[{i}]");
            self.check_identifier(&p.name, &format!("{field}.name"))?;
            if self.parameter_index.contains_key(&p.name.value)
                || self.derived.contains_key(&p.name.value)
            {
                return Err(self.err(
                    p.name.referenced,
                    format!("{field}.name"),
                    format!("duplicate name '{}'", p.name.value),
                ));
            }
            let min = p.min.as_ref().map_or(f64::NEG_INFINITY, |m| m.value);
            let max = p.max.as_ref().map_or(f64::INFINITY, |m| m.value);
            for (bound, sub) in [(&p.min, "min"), (&p.max, "max")] {
                if let Some(b) = bound {
                    if !b.value.is_finite() {
                        return Err(self.err(
                            b.referenced,
                            format!("{field}.{sub}"),
                            "bound must be a finite number",
                        ));
                    }
                }
            }
            if min > max {
                return Err(self.err(
                    p.min.as_ref().map_or(rp.referenced, |m| m.referenced),
                    format!("{field}.min"),
                    format!("min {min} exceeds max {max}"),
                ));
            }
            match &p.value.value {
                Scalar::Number(x) => {
                    if !x.is_finite() {
                        return Err(self.err(
                            p.value.referenced,
                            format!("{field}.value"),
                            "value must be a finite number",
                        ));
                    }
                    if *x < min || *x > max {
                        return Err(self.err(
                            p.value.referenced,
                            format!("{field}.value"),
                            format!("value {x} lies outside [{min}, {max}]"),
                        ));
                    }
                    self.parameter_index
                        .insert(p.name.value.clone(), self.parameters.len());
                    self.parameters.push(Parameter {
                        name: p.name.value.clone(),
                        unit: p.unit.value.clone(),
                        default: *x,
                        min,
                        max,
                        uncertain: p.uncertain,
                        description: p.description.clone(),
                    });
                }
                Scalar::Expression(_) => {
                    if p.uncertain || p.min.is_some() || p.max.is_some() {
                        return Err(self.err(p.value.referenced, format!("{field}.value"), "a parameter given by an expression follows others: it takes no bounds and cannot be uncertain"));
                    }
                    let e = self.expr(&p.value, &format!("{field}.value"))?;
                    self.derived.insert(p.name.value.clone(), e);
                }
            }
        }
        Ok(())
    }

    /// An expression over earlier parameters (derived parameters substituted).
    fn expr(&self, value: &raw::Value, field: &str) -> Result<Expr> {
        self.expr_at(value, value.referenced, field)
    }

    fn expr_at(&self, value: &raw::Value, fallback: Loc, field: &str) -> Result<Expr> {
        let at = if value.referenced.line() == 0 {
            fallback
        } else {
            value.referenced
        };
        match &value.value {
            Scalar::Number(x) if x.is_finite() => Ok(Expr::Number(*x)),
            Scalar::Number(x) => Err(self.err(at, field, format!("{x} is not a finite number"))),
            Scalar::Expression(text) => {
                let lookup = |name: &str| match self.parameter_index.get(name) {
                    Some(&i) => Some(Expr::Parameter(i)),
                    None => self.derived.get(name).cloned(),
                };
                let expanded = Expr::parse(text, &lookup)
                    .map_err(|e| self.err(at, field, format!("in expression \"{text}\": {e}")))?;
                let value = expanded.eval(
                    &self
                        .parameters
                        .iter()
                        .map(|p| p.default)
                        .collect::<Vec<_>>(),
                );
                if !value.is_finite() {
                    return Err(self.err(
                        at,
                        field,
                        format!("expression \"{text}\" is not finite at the default parameters"),
                    ));
                }
                Ok(expanded)
            }
        }
    }

    fn number(&self, value: &raw::Value, fallback: Loc, field: &str) -> Result<f64> {
        let e = self.expr_at(value, fallback, field)?;
        Ok(e.eval(
            &self
                .parameters
                .iter()
                .map(|p| p.default)
                .collect::<Vec<_>>(),
        ))
    }

    fn positive(&self, value: &raw::Value, field: &str, what: &str) -> Result<Expr> {
        let e = self.expr(value, field)?;
        let x = e.eval(
            &self
                .parameters
                .iter()
                .map(|p| p.default)
                .collect::<Vec<_>>(),
        );
        if x <= 0.0 {
            return Err(self.err(
                value.referenced,
                field,
                format!("{what} must be positive, got {x}"),
            ));
        }
        Ok(e)
    }

    fn non_negative(&self, value: &raw::Value, field: &str, what: &str) -> Result<Expr> {
        let e = self.expr(value, field)?;
        let x = e.eval(
            &self
                .parameters
                .iter()
                .map(|p| p.default)
                .collect::<Vec<_>>(),
        );
        if x < 0.0 {
            return Err(self.err(
                value.referenced,
                field,
                format!("{what} must not be negative, got {x}"),
            ));
        }
        Ok(e)
    }

    /// A force-penetration table: pairs `[d (m), F (N)]` with d > 0 strictly increasing and
    /// F >= 0 at the default parameters.
    fn characteristic(
        &self,
        table: &Spanned<Vec<raw::Pair>>,
        field: &str,
    ) -> Result<Vec<(Expr, Expr)>> {
        if table.value.is_empty() {
            return Err(self.err(
                table.referenced,
                field,
                "a characteristic needs at least one point [penetration, force]",
            ));
        }
        let mut points = Vec::new();
        let mut previous = 0.0;
        for (k, pair) in table.value.iter().enumerate() {
            let f = format!("{field}[{k}]");
            let [d, force] = self.pair(pair, &f)?;
            let p: Vec<f64> = self.parameters.iter().map(|p| p.default).collect();
            let (dv, fv) = (d.eval(&p), force.eval(&p));
            if dv <= previous {
                return Err(self.err(
                    pair.referenced,
                    format!("{f}[0]"),
                    format!(
                        "penetrations must be positive and strictly increasing: {dv} m after {previous} m"
                    ),
                ));
            }
            if fv < 0.0 {
                return Err(self.err(
                    pair.referenced,
                    format!("{f}[1]"),
                    format!("a contact force must not be negative, got {fv} N"),
                ));
            }
            previous = dv;
            points.push((d, force));
        }
        Ok(points)
    }

    fn pair(&self, pair: &raw::Pair, field: &str) -> Result<Vec2> {
        self.pair_items(&pair.value, pair.referenced, field)
    }

    fn pair_items(&self, items: &[raw::Value], at: Loc, field: &str) -> Result<Vec2> {
        if items.len() != 2 {
            return Err(self.err(
                at,
                field,
                format!("expected a pair [x, z], got {} value(s)", items.len()),
            ));
        }
        Ok([
            self.expr_at(&items[0], at, &format!("{field}[0]"))?,
            self.expr_at(&items[1], at, &format!("{field}[1]"))?,
        ])
    }

    /// A direction, normalized to unit length (must not be zero).
    fn unit_direction(&self, pair: &raw::Pair, field: &str) -> Result<Vec2> {
        let [x, z] = self.pair(pair, field)?;
        let p: Vec<f64> = self.parameters.iter().map(|p| p.default).collect();
        let norm = x.eval(&p).hypot(z.eval(&p));
        if norm == 0.0 {
            return Err(self.err(pair.referenced, field, "direction must not be zero"));
        }
        let length = Expr::Call(
            super::expr::Function::Sqrt,
            Box::new(Expr::Add(
                Box::new(Expr::Mul(Box::new(x.clone()), Box::new(x.clone()))),
                Box::new(Expr::Mul(Box::new(z.clone()), Box::new(z.clone()))),
            )),
        );
        match (&x, &z) {
            (Expr::Number(a), Expr::Number(b)) => {
                Ok([Expr::Number(a / norm), Expr::Number(b / norm)])
            }
            _ => Ok([
                Expr::Div(Box::new(x), Box::new(length.clone())),
                Expr::Div(Box::new(z), Box::new(length)),
            ]),
        }
    }

    fn points(&self, raw: &[Spanned<raw::RawPoint>], field: &str) -> Result<Vec<(String, Vec2)>> {
        let mut out: Vec<(String, Vec2)> = Vec::new();
        for (k, rp) in raw.iter().enumerate() {
            let f = format!("{field}[{k}]");
            self.check_identifier(&rp.value.name, &format!("{f}.name"))?;
            let name = &rp.value.name.value;
            if out.iter().any(|(n, _)| n == name) || name == "origin" || name == "com" {
                return Err(self.err(
                    rp.value.name.referenced,
                    format!("{f}.name"),
                    format!("duplicate point name '{name}' (origin and com are implicit)"),
                ));
            }
            out.push((name.clone(), self.pair(&rp.value.at, &format!("{f}.at"))?));
        }
        Ok(out)
    }
}
