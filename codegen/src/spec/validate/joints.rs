//! The `joints:` section: one parent joint per body, the bodies a tree hanging from ground (the
//! joints put in tree order); each joint's kind, locations, coordinates, spring and damper.

use serde_saphyr::Spanned;

use super::super::expr::Expr;
use super::super::model::{
    AxisFrame, Coordinate, CoordinateKind, Formulation, Joint, JointKind, Space, Vector,
};
use super::super::raw;
use super::super::{MAX_COORDINATES, MAX_EXPANDED_WORK, MAX_RECURSIVE_WORK};
use super::{Resolved, Result, Validator};

/// The joints, in tree order, and their coordinates, in spec order.
pub(super) fn joints(
    s: &mut Resolved,
    raw: &[Spanned<raw::RawJoint>],
    bodies: &[Spanned<raw::RawBody>],
) -> Result<()> {
    let mut joints = Vec::new();
    for (j, rj) in raw.iter().enumerate() {
        let joint = joint(s, rj, &format!("joints[{j}]"), &joints)?;
        joints.push(joint);
    }
    every_body_has_a_parent(s, &joints, bodies)?;
    s.spec.joints = tree_order(&s.v, raw, joints)?;
    Ok(())
}

/// A joint: its bodies, locations, kind, coordinates, spring and damper.
fn joint(
    s: &mut Resolved,
    rj: &Spanned<raw::RawJoint>,
    field: &str,
    earlier: &[Joint],
) -> Result<Joint> {
    let jt = &rj.value;
    s.declare(&jt.name, field)?;
    let (parent, child) = ends(s, jt, field, earlier)?;
    let parent_at = joint_location(
        s,
        &jt.parent_point,
        parent,
        &format!("{field}.parent_point"),
    )?;
    let child_at = joint_location(
        s,
        &jt.child_point,
        Some(child),
        &format!("{field}.child_point"),
    )?;
    let kind = kind(&s.v, rj, parent, field)?;
    let coordinates = coordinates(s, jt, &kind, field)?;
    let spring = spring(&s.v, &jt.spring, coordinates.len(), field)?;
    let damping = damper(&s.v, &jt.damping, coordinates.len(), field)?;
    Ok(Joint {
        name: jt.name.value.clone(),
        kind,
        parent,
        child,
        parent_at,
        child_at,
        coordinates,
        spring,
        damping,
    })
}

/// The parent body (`None`: ground) and the child body: a moving body other than the parent,
/// with no earlier parent joint.
fn ends(
    s: &Resolved,
    jt: &raw::RawJoint,
    field: &str,
    earlier: &[Joint],
) -> Result<(Option<usize>, usize)> {
    let parent = s.body_index(&jt.parent, &format!("{field}.parent"))?;
    let child_field = format!("{field}.child");
    let Some(child) = s.body_index(&jt.child, &child_field)? else {
        return Err(s
            .v
            .err(jt.child.referenced, child_field, "ground cannot be a child"));
    };
    if parent == Some(child) {
        return Err(s.v.err(
            jt.child.referenced,
            child_field,
            "a body cannot be its own parent",
        ));
    }
    if let Some(previous) = earlier.iter().find(|j| j.child == child) {
        return Err(s.v.err(
            jt.child.referenced,
            child_field,
            format!(
                "body '{}' already has a parent joint ('{}'): bodies form a tree",
                s.spec.bodies[child].name, previous.name
            ),
        ));
    }
    Ok((parent, child))
}

/// Where the joint is in the frame of `body`: the origin unless given.
fn joint_location(
    s: &Resolved,
    given: &Option<Spanned<raw::Location>>,
    body: Option<usize>,
    field: &str,
) -> Result<Vector> {
    given
        .as_ref()
        .map_or(Ok(s.v.zero()), |loc| s.location(loc, body, field))
}

/// The joint's kind: a prismatic joint has a non-zero axis (and in a planar model only it has
/// one; in a spatial model a revolute joint has one too), a planar joint hangs from ground, a
/// spherical or free joint (spatial only) has a rotation sequence, a universal joint (spatial
/// only) two perpendicular axes.
fn kind(
    v: &Validator,
    rj: &Spanned<raw::RawJoint>,
    parent: Option<usize>,
    field: &str,
) -> Result<JointKind> {
    let jt = &rj.value;
    let spatial = v.space == Space::Spatial;
    let axis = |what: &str| match &jt.axis {
        Some(axis) => v.unit_direction(axis, &format!("{field}.axis")),
        None => Err(v.err(
            rj.referenced,
            format!("{field}.axis"),
            format!("a {what} joint needs an axis"),
        )),
    };
    let sequence = || super::spatial::sequence(v, &jt.sequence, rj.referenced, field);
    let kind = match jt.kind.value {
        raw::JointTypeRaw::Revolute if spatial => JointKind::Revolute {
            axis: Some(axis("spatial revolute")?),
        },
        raw::JointTypeRaw::Revolute => JointKind::Revolute { axis: None },
        raw::JointTypeRaw::Prismatic => {
            let axis = axis("prismatic")?;
            let frame = match jt.axis_frame.as_ref().map(|f| f.value) {
                Some(raw::AxisFrameRaw::Ground) => AxisFrame::Ground,
                _ => AxisFrame::Parent,
            };
            JointKind::Prismatic { axis, frame }
        }
        raw::JointTypeRaw::Planar if spatial => {
            return Err(v.err(
                jt.kind.referenced,
                format!("{field}.type"),
                "a planar joint moves in the plane: a spatial model floats a body on a `free` joint",
            ))
        }
        raw::JointTypeRaw::Planar => {
            if parent.is_some() {
                return Err(v.err(
                    jt.parent.referenced,
                    format!("{field}.parent"),
                    "a planar (floating) joint must hang from ground",
                ));
            }
            JointKind::Planar
        }
        raw::JointTypeRaw::Spherical | raw::JointTypeRaw::Free | raw::JointTypeRaw::Universal
            if !spatial =>
        {
            return Err(v.err(
                jt.kind.referenced,
                format!("{field}.type"),
                "spherical, free and universal joints move in space: declare `space: spatial` at the top of the spec",
            ))
        }
        raw::JointTypeRaw::Spherical => JointKind::Spherical {
            sequence: sequence()?,
        },
        raw::JointTypeRaw::Free => JointKind::Free {
            sequence: sequence()?,
        },
        raw::JointTypeRaw::Universal => JointKind::Universal {
            axes: universal_axes(v, rj, field)?,
        },
    };
    let has_axis = matches!(
        (&kind, spatial),
        (JointKind::Prismatic { .. }, _) | (JointKind::Revolute { .. }, true)
    );
    if let (false, Some(axis)) = (has_axis, &jt.axis) {
        let message = if spatial {
            "only a revolute or prismatic joint has an axis"
        } else {
            "only a prismatic joint has an axis"
        };
        return Err(v.err(axis.referenced, format!("{field}.axis"), message));
    }
    if let (false, Some(given)) = (matches!(kind, JointKind::Universal { .. }), &jt.axes) {
        return Err(v.err(
            given.referenced,
            format!("{field}.axes"),
            "only a universal joint has `axes` (a revolute or prismatic joint has one `axis`)",
        ));
    }
    let has_sequence = matches!(kind, JointKind::Spherical { .. } | JointKind::Free { .. });
    if let (false, Some(given)) = (has_sequence, &jt.sequence) {
        return Err(v.err(
            given.referenced,
            format!("{field}.sequence"),
            "only a spherical or free joint has a rotation sequence",
        ));
    }
    Ok(kind)
}

/// A universal joint's two axes, each non-zero and normalized like a revolute's, perpendicular
/// at the default parameters (to rounding): the joint's cross turns about the first in the
/// parent's axes and the child about the second in the cross's.
fn universal_axes(v: &Validator, rj: &Spanned<raw::RawJoint>, field: &str) -> Result<[Vector; 2]> {
    let field = format!("{field}.axes");
    let Some(given) = &rj.value.axes else {
        return Err(v.err(
            rj.referenced,
            field,
            "a universal joint needs its two perpendicular axes, e.g. `axes: [[1, 0, 0], [0, 1, 0]]` (the first in the parent's axes, the second in the frame the first turned)",
        ));
    };
    let [first, second] = given.value.as_slice() else {
        return Err(v.err(
            given.referenced,
            field,
            format!("a universal joint has two axes, got {}", given.value.len()),
        ));
    };
    let a = v.unit_direction(first, &format!("{field}[0]"))?;
    let b = v.unit_direction(second, &format!("{field}[1]"))?;
    let p = v.defaults();
    let cosine: f64 = a.iter().zip(&b).map(|(x, y)| x.eval(&p) * y.eval(&p)).sum();
    if cosine.abs() > 1e-9 {
        return Err(v.err(
            second.referenced,
            format!("{field}[1]"),
            format!(
                "a universal joint's axes must be perpendicular, but the cosine of their angle is {cosine} at the default parameters"
            ),
        ));
    }
    Ok([a, b])
}

/// The joint's coordinates, added to the spec's: their names (each claimed unless it is the
/// joint's own) and initial values. Returns their indices.
fn coordinates(
    s: &mut Resolved,
    jt: &raw::RawJoint,
    kind: &JointKind,
    field: &str,
) -> Result<Vec<usize>> {
    let (default_names, kinds): (Vec<String>, Vec<CoordinateKind>) =
        default_coordinates(kind, &jt.name.value)
            .into_iter()
            .unzip();
    let n = kinds.len();
    let names = coordinate_names(&s.v, &jt.coordinates, default_names, field)?;
    let q0 = initial_values(
        &s.v,
        &jt.initial_position,
        n,
        &format!("{field}.initial_position"),
    )?;
    let qd0 = initial_values(
        &s.v,
        &jt.initial_velocity,
        n,
        &format!("{field}.initial_velocity"),
    )?;
    let ranges = ranges(&s.v, jt, kind, &names, &kinds, &q0, field)?;
    let mut indices = Vec::new();
    for k in 0..n {
        let at = jt
            .coordinates
            .as_ref()
            .map_or(jt.name.referenced, |c| c.value[k].referenced);
        let coordinate_field = format!("{field}.coordinates[{k}]");
        if names[k] != jt.name.value {
            s.names.claim(&s.v, &names[k], at, &coordinate_field)?;
        }
        if s.spec.coordinates.len() == MAX_COORDINATES {
            return Err(s.v.err(
                at,
                coordinate_field,
                format!(
                    "'{}' is coordinate {}, more than the limit of {MAX_COORDINATES} (the generator's table of coordinate symbols)",
                    names[k],
                    MAX_COORDINATES + 1
                ),
            ));
        }
        indices.push(s.spec.coordinates.len());
        s.spec.coordinates.push(Coordinate {
            name: names[k].clone(),
            kind: kinds[k],
            initial_position: q0[k],
            initial_velocity: qd0[k],
            range: ranges[k],
        });
    }
    Ok(indices)
}

/// The declared ranges `[min, max]` of the joint's coordinates (m or rad), unbounded where
/// none is declared: `range` for a joint of one coordinate, `ranges` by coordinate name for a
/// planar joint. Each bound finite, min < max, and the initial position within.
fn ranges(
    v: &Validator,
    jt: &raw::RawJoint,
    kind: &JointKind,
    names: &[String],
    kinds: &[CoordinateKind],
    q0: &[f64],
    field: &str,
) -> Result<Vec<[f64; 2]>> {
    let mut out = vec![[f64::NEG_INFINITY, f64::INFINITY]; names.len()];
    let mut declared: Vec<(usize, &raw::Pair, String)> = Vec::new();
    match (&jt.range, &jt.ranges, names.len()) {
        (Some(_), Some(given), _) => {
            return Err(v.err(
                given.referenced,
                format!("{field}.ranges"),
                "give `range` (a joint of one coordinate) or `ranges` (a planar joint), not both",
            ))
        }
        (Some(pair), None, 1) => declared.push((0, pair, format!("{field}.range"))),
        (Some(pair), None, _) => {
            return Err(v.err(
                pair.referenced,
                format!("{field}.range"),
                format!(
                    "a {} joint has {} coordinates: declare their ranges by name, `ranges: {{{}: [min, max], ...}}`",
                    kind.label(),
                    names.len(),
                    names[0]
                ),
            ))
        }
        (None, Some(given), 1) => {
            return Err(v.err(
                given.referenced,
                format!("{field}.ranges"),
                "a joint of one coordinate declares its range as `range: [min, max]`",
            ))
        }
        (None, Some(given), _) => {
            for (name, pair) in &given.value.0 {
                let sub = format!("{field}.ranges.{}", name.value);
                let Some(k) = names.iter().position(|n| *n == name.value) else {
                    return Err(v.err(
                        name.referenced,
                        sub,
                        format!(
                            "'{}' is not a coordinate of this joint, whose coordinates are {}",
                            name.value,
                            names.join(", ")
                        ),
                    ));
                };
                if declared.iter().any(|(j, _, _)| *j == k) {
                    return Err(v.err(name.referenced, sub, "a coordinate's range is declared once"));
                }
                declared.push((k, pair, sub));
            }
        }
        (None, None, _) => {}
    }
    for (k, pair, sub) in declared {
        let [min, max] = v.pair(pair, &sub)?;
        let defaults = v.defaults();
        let (min, max) = (min.eval(&defaults), max.eval(&defaults));
        let unit = if kinds[k] == CoordinateKind::Rotation {
            "rad"
        } else {
            "m"
        };
        if min >= max {
            return Err(v.err(
                pair.referenced,
                sub,
                format!("a range is [min, max] with min < max, got [{min}, {max}] {unit}"),
            ));
        }
        if !(min..=max).contains(&q0[k]) {
            return Err(v.err(
                pair.referenced,
                sub,
                format!(
                    "the initial position of '{}', {} {unit}, lies outside the declared range [{min}, {max}]",
                    names[k], q0[k]
                ),
            ));
        }
        out[k] = [min, max];
    }
    Ok(out)
}

/// Refuses a model whose symbolic work, estimated from its tree before any of it is done,
/// exceeds the formulation's budget ([`MAX_EXPANDED_WORK`], [`MAX_RECURSIVE_WORK`]): with d the
/// number of coordinates between ground and a body, Σ d³ for `expanded` and Σ d² for
/// `recursive`. The error is at `formulation` when it is written, else at the deepest body.
pub(super) fn work_budget(
    s: &Resolved,
    raw: &[Spanned<raw::RawJoint>],
    formulation: &Option<Spanned<raw::FormulationRaw>>,
) -> Result<()> {
    let spec = &s.spec;
    // The joints are in tree order: each parent's depth is known before its children's.
    let mut depth = vec![0usize; spec.bodies.len()];
    for joint in &spec.joints {
        depth[joint.child] = joint.parent.map_or(0, |p| depth[p]) + joint.coordinates.len();
    }
    let (power, limit, what) = match spec.formulation {
        Formulation::Expanded => (3, MAX_EXPANDED_WORK, "Σ d³"),
        Formulation::Recursive => (2, MAX_RECURSIVE_WORK, "Σ d²"),
    };
    let work: usize = depth.iter().map(|&d| d.pow(power)).sum();
    if work <= limit {
        return Ok(());
    }
    let chain = (1..)
        .find(|&n| (1..=n).map(|d: usize| d.pow(power)).sum::<usize>() > limit)
        .unwrap_or(1)
        - 1;
    let deepest = (0..depth.len())
        .max_by_key(|&b| (depth[b], usize::MAX - b))
        .unwrap_or(0);
    let advice = match spec.formulation {
        Formulation::Expanded => "write `formulation: recursive`, whose work grows as Σ d² (model-spec/README.md, `formulation`)",
        Formulation::Recursive => "the model is beyond what the generator derives in reasonable time and memory: split it or lump bodies",
    };
    let message = format!(
        "the {} formulation's work for {} bodies, estimated as {what} = {work} over their depths d (the coordinates between ground and each body, {} for the deepest, '{}'), is more than the limit of {limit} (a chain of {chain} bodies): {advice}",
        match spec.formulation {
            Formulation::Expanded => "expanded",
            Formulation::Recursive => "recursive",
        },
        spec.bodies.len(),
        depth[deepest],
        spec.bodies[deepest].name,
    );
    if let Some(f) = formulation {
        return Err(s.v.err(f.referenced, "formulation", message));
    }
    let j = raw
        .iter()
        .position(|rj| rj.value.child.value == spec.bodies[deepest].name)
        .unwrap_or(0);
    Err(s.v.err(
        raw[j].value.child.referenced,
        format!("joints[{j}].child"),
        message,
    ))
}

/// The names and kinds of the coordinates of a joint of `kind` named `joint`, by default.
fn default_coordinates(kind: &JointKind, joint: &str) -> Vec<(String, CoordinateKind)> {
    match kind {
        JointKind::Revolute { .. } => vec![(joint.to_string(), CoordinateKind::Rotation)],
        JointKind::Prismatic { .. } => vec![(joint.to_string(), CoordinateKind::Translation)],
        JointKind::Planar => vec![
            (format!("{joint}_x"), CoordinateKind::Translation),
            (format!("{joint}_z"), CoordinateKind::Translation),
            (format!("{joint}_pitch"), CoordinateKind::Rotation),
        ],
        JointKind::Spherical { sequence } => rotations(joint, sequence),
        JointKind::Universal { .. } => (1..=2)
            .map(|k| (format!("{joint}_r{k}"), CoordinateKind::Rotation))
            .collect(),
        JointKind::Free { sequence } => {
            let mut out: Vec<(String, CoordinateKind)> = ["x", "y", "z"]
                .iter()
                .map(|axis| (format!("{joint}_{axis}"), CoordinateKind::Translation))
                .collect();
            out.extend(rotations(joint, sequence));
            out
        }
    }
}

/// The default names of a rotation sequence's angles: `{joint}_r{axis}` (`ball_rz`), numbered
/// where an axis repeats (`ball_rz1`, `ball_rx`, `ball_rz2` for zxz).
fn rotations(joint: &str, sequence: &[usize; 3]) -> Vec<(String, CoordinateKind)> {
    let letter = |k: usize| ["x", "y", "z"][sequence[k]];
    (0..3)
        .map(|k| {
            let repeats = sequence.iter().filter(|&&a| a == sequence[k]).count() > 1;
            let name = if repeats {
                let nth = sequence[..=k].iter().filter(|&&a| a == sequence[k]).count();
                format!("{joint}_r{}{nth}", letter(k))
            } else {
                format!("{joint}_r{}", letter(k))
            };
            (name, CoordinateKind::Rotation)
        })
        .collect()
}

/// The coordinates' names: as given (one per coordinate, each a name), else the defaults.
fn coordinate_names(
    v: &Validator,
    given: &Option<Spanned<Vec<raw::Name>>>,
    defaults: Vec<String>,
    field: &str,
) -> Result<Vec<String>> {
    let Some(list) = given else {
        return Ok(defaults);
    };
    let n = defaults.len();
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
    Ok(list.value.iter().map(|c| c.value.clone()).collect())
}

/// Initial values of `n` coordinates: one number each (a single number for one), zero unless
/// given.
fn initial_values(
    v: &Validator,
    given: &Option<Spanned<raw::OneOrMany>>,
    n: usize,
    field: &str,
) -> Result<Vec<f64>> {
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
            field,
            format!("expected {n} value(s), got {}", items.len()),
        ));
    }
    items
        .iter()
        .map(|x| v.number(x, given.referenced, field))
        .collect()
}

/// The joint's springs, one per coordinate: non-negative stiffnesses and rest values (zero
/// unless given), each a scalar for a one-coordinate joint, else a list.
fn spring(
    v: &Validator,
    given: &Option<Spanned<raw::RawSpringLaw>>,
    coordinates: usize,
    field: &str,
) -> Result<Vec<(Expr, Expr)>> {
    let Some(law) = given else {
        return Ok(Vec::new());
    };
    let f = format!("{field}.spring.stiffness");
    let stiffnesses = per_coordinate(v, &law.value.stiffness, coordinates, &f)?
        .iter()
        .enumerate()
        .map(|(k, x)| v.non_negative(x, &entry(&f, k, coordinates), "stiffness"))
        .collect::<Result<Vec<Expr>>>()?;
    let rests = match &law.value.rest {
        Some(r) => {
            let f = format!("{field}.spring.rest");
            per_coordinate(v, r, coordinates, &f)?
                .iter()
                .enumerate()
                .map(|(k, x)| v.expr(x, &entry(&f, k, coordinates)))
                .collect::<Result<Vec<Expr>>>()?
        }
        None => vec![Expr::Number(0.0); coordinates],
    };
    Ok(stiffnesses.into_iter().zip(rests).collect())
}

/// The joint's dampers, one per coordinate, non-negative: a scalar for a one-coordinate joint,
/// else a list.
fn damper(
    v: &Validator,
    given: &Option<Spanned<raw::OneOrMany>>,
    coordinates: usize,
    field: &str,
) -> Result<Vec<Expr>> {
    let Some(d) = given else {
        return Ok(Vec::new());
    };
    let f = format!("{field}.damping");
    per_coordinate(v, d, coordinates, &f)?
        .iter()
        .enumerate()
        .map(|(k, x)| v.non_negative(x, &entry(&f, k, coordinates), "damping"))
        .collect()
}

/// The `n` values of a per-coordinate field, in the coordinates' order: a single value for a
/// one-coordinate joint, a list of `n` otherwise; each located where it is written (a single
/// value at its field).
fn per_coordinate(
    v: &Validator,
    given: &Spanned<raw::OneOrMany>,
    n: usize,
    field: &str,
) -> Result<Vec<raw::Value>> {
    let items = match &given.value {
        raw::OneOrMany::One(x) => vec![Spanned {
            value: x.value.clone(),
            referenced: given.referenced,
            defined: given.defined,
        }],
        raw::OneOrMany::Many(xs) => xs.clone(),
    };
    if items.len() != n {
        return Err(v.err(
            given.referenced,
            field,
            format!("expected {n} values, one per coordinate of the joint, in their order"),
        ));
    }
    Ok(items)
}

/// The field of entry `k` of a per-coordinate list (the field itself for one coordinate).
fn entry(field: &str, k: usize, n: usize) -> String {
    if n == 1 {
        field.to_owned()
    } else {
        format!("{field}[{k}]")
    }
}

/// Every body has a parent joint: one without would be a second root beside ground.
fn every_body_has_a_parent(
    s: &Resolved,
    joints: &[Joint],
    bodies: &[Spanned<raw::RawBody>],
) -> Result<()> {
    for (b, body) in s.spec.bodies.iter().enumerate() {
        if !joints.iter().any(|j| j.child == b) {
            return Err(s.v.err(
                bodies[b].value.name.referenced,
                format!("bodies[{b}]"),
                format!(
                    "body '{}' has no parent joint: it would be a second root beside ground",
                    body.name
                ),
            ));
        }
    }
    Ok(())
}

/// Orders joints so that each parent body is placed before its children; reports cycles.
fn tree_order(
    v: &Validator,
    raw: &[Spanned<raw::RawJoint>],
    joints: Vec<Joint>,
) -> Result<Vec<Joint>> {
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
                raw[j].value.parent.referenced,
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

impl Resolved<'_> {
    /// The coordinate `name`.
    pub(super) fn coordinate_index(&self, name: &raw::Name, field: &str) -> Result<usize> {
        self.spec
            .coordinates
            .iter()
            .position(|x| x.name == name.value)
            .ok_or_else(|| {
                self.v.err(
                    name.referenced,
                    field,
                    format!("unknown coordinate '{}'", name.value),
                )
            })
    }
}
