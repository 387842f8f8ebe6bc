//! The `belts:` section: a path from a driven end on a moving body over guides and friction
//! pulleys fixed in ground, elastic in its first span or in every span, with rest lengths
//! measured in the initial state unless given.

use serde_saphyr::Spanned;

use super::super::expr::Expr;
use super::super::model::{Belt, BeltCompliance, CoordinateKind, PathPoint, PointRef, Spec};
use super::super::posture;
use super::super::raw;
use super::{Resolved, Result, Validator};

/// The belts, in spec order.
pub(super) fn belts(s: &mut Resolved, raw: &[Spanned<raw::RawBelt>]) -> Result<()> {
    for (i, rb) in raw.iter().enumerate() {
        let belt = belt(s, rb, &format!("belts[{i}]"))?;
        s.spec.belts.push(belt);
    }
    Ok(())
}

/// A belt: its path, a positive slip velocity and either compliance.
fn belt(s: &mut Resolved, rb: &Spanned<raw::RawBelt>, field: &str) -> Result<Belt> {
    let b = &rb.value;
    s.declare(&b.name, field)?;
    let path = path(s, b, field)?;
    let slip_velocity = match &b.slip_velocity {
        Some(v) => {
            s.v.positive(v, &format!("{field}.slip_velocity"), "slip velocity")?
        }
        None => Expr::Number(1e-3),
    };
    let compliance = match (&b.stiffness, &b.strain_stiffness) {
        (Some(k), None) => lumped(s, b, k, &path, field)?,
        (None, Some(k)) => spans(s, b, k, &path, field)?,
        _ => return Err(s.v.err(
            rb.referenced,
            field,
            "give either `stiffness` (span 0 elastic) or `strain_stiffness` (every span elastic)",
        )),
    };
    Ok(Belt {
        name: b.name.value.clone(),
        path,
        compliance,
        slip_velocity,
    })
}

/// The path: at least two points, the driven end on a moving body.
fn path(s: &Resolved, b: &raw::RawBelt, field: &str) -> Result<Vec<PathPoint>> {
    let n = b.path.value.len();
    if n < 2 {
        return Err(s.v.err(
            b.path.referenced,
            format!("{field}.path"),
            "a belt path needs at least two points",
        ));
    }
    let elastic_spans = b.strain_stiffness.is_some();
    let mut path = Vec::new();
    for (k, pp) in b.path.value.iter().enumerate() {
        let f = format!("{field}.path[{k}]");
        let point = s.point_ref(&pp.value.point, &format!("{f}.point"))?;
        let end = k == 0 || k == n - 1;
        let friction = friction(&s.v, &pp.value.friction, &point, end, &f)?;
        let pulley_slips = friction.is_some() && elastic_spans;
        let slip = slip(s, pp, pulley_slips, &path, &f)?;
        path.push(PathPoint {
            point,
            friction,
            slip,
        });
    }
    if path[0].point.body.is_none() {
        return Err(s.v.err(
            b.path.value[0].value.point.referenced,
            format!("{field}.path[0].point"),
            "the driven end of a belt is a point on a moving body",
        ));
    }
    Ok(path)
}

/// A friction pulley's non-negative coefficient: not at an `end`, at a ground point.
fn friction(
    v: &Validator,
    given: &Option<raw::Value>,
    point: &PointRef,
    end: bool,
    field: &str,
) -> Result<Option<Expr>> {
    let Some(fr) = given else { return Ok(None) };
    if end {
        return Err(v.err(
            fr.referenced,
            format!("{field}.friction"),
            "the ends of a belt are not pulleys",
        ));
    }
    if point.body.is_some() {
        return Err(v.err(
            fr.referenced,
            format!("{field}.friction"),
            "a friction pulley is fixed: use a ground point",
        ));
    }
    Ok(Some(v.non_negative(
        fr,
        &format!("{field}.friction"),
        "friction coefficient",
    )?))
}

/// A path point's slip coordinate: exactly where the webbing slips (at the friction pulleys of a
/// belt with elastic spans), a translation not taken by an `earlier` pulley.
fn slip(
    s: &Resolved,
    pp: &Spanned<raw::RawPathPoint>,
    slips: bool,
    earlier: &[PathPoint],
    field: &str,
) -> Result<Option<usize>> {
    let f = format!("{field}.slip");
    match (&pp.value.slip, slips) {
        (Some(name), true) => {
            let i = s.coordinate_index(name, &f)?;
            if s.spec.coordinates[i].kind != CoordinateKind::Translation {
                return Err(s.v.err(
                    name.referenced,
                    f,
                    "the slip of webbing is a translation: use a prismatic joint's coordinate",
                ));
            }
            if earlier.iter().any(|p| p.slip == Some(i)) {
                return Err(s.v.err(
                    name.referenced,
                    f,
                    "each pulley needs its own slip coordinate",
                ));
            }
            Ok(Some(i))
        }
        (None, true) => Err(s.v.err(
            pp.referenced,
            f,
            "with `strain_stiffness` every span stretches, so every friction pulley needs a `slip` coordinate",
        )),
        (Some(name), false) => Err(s.v.err(
            name.referenced,
            f,
            "`slip` belongs to the friction pulleys of a belt with `strain_stiffness`",
        )),
        (None, false) => Ok(None),
    }
}

/// Span 0 elastic: a positive `stiffness`, a non-negative damping and a positive rest length of
/// the whole belt.
fn lumped(
    s: &mut Resolved,
    b: &raw::RawBelt,
    stiffness: &raw::Value,
    path: &[PathPoint],
    field: &str,
) -> Result<BeltCompliance> {
    if let Some(c) = &b.strain_damping {
        return Err(s.v.err(
            c.referenced,
            format!("{field}.strain_damping"),
            "`strain_damping` goes with `strain_stiffness`; use `damping`",
        ));
    }
    let stiffness =
        s.v.positive(stiffness, &format!("{field}.stiffness"), "stiffness")?;
    let damping =
        s.v.non_negative_or_zero(&b.damping, &format!("{field}.damping"), "damping")?;
    span_lengths(s, b, path, field)?;
    let rest_length = match &b.rest_length {
        Some(r) => {
            s.v.positive(r, &format!("{field}.rest_length"), "rest length")?
        }
        None => {
            let length = length(&s.spec, path);
            s.measured_length(&b.name, "", "belt", field, length)?
        }
    };
    Ok(BeltCompliance::Lumped {
        stiffness,
        damping,
        rest_length,
    })
}

/// The length in the initial state of each span, from end or pulley to the next; two path
/// points that coincide are an error (the segment's direction, and so the belt's force, would
/// be 0/0), and with them a span of zero length.
fn span_lengths(
    s: &Resolved,
    b: &raw::RawBelt,
    path: &[PathPoint],
    field: &str,
) -> Result<Vec<f64>> {
    let n = path.len();
    for i in 1..n {
        if posture::distance(&s.spec, &path[i - 1].point, &path[i].point) <= 0.0 {
            return Err(s.v.err(
                b.path.value[i].referenced,
                format!("{field}.path[{i}]"),
                format!(
                    "path points {} and {i} coincide in the initial state: a segment of zero length has no direction",
                    i - 1
                ),
            ));
        }
    }
    let mut bounds = vec![0];
    bounds.extend((0..n).filter(|&i| path[i].friction.is_some()));
    bounds.push(n - 1);
    let mut lengths = Vec::new();
    for (j, w) in bounds.windows(2).enumerate() {
        let length = length(&s.spec, &path[w[0]..=w[1]]);
        if length <= 0.0 {
            return Err(s.v.err(
                b.path.referenced,
                format!("{field}.path"),
                format!("span {j} has zero length in the initial state"),
            ));
        }
        lengths.push(length);
    }
    Ok(lengths)
}

/// Every span elastic: a positive `strain_stiffness`, a non-negative strain damping, and each
/// span, from end or pulley to the next, of positive length in the initial state, its rest length.
fn spans(
    s: &mut Resolved,
    b: &raw::RawBelt,
    strain_stiffness: &raw::Value,
    path: &[PathPoint],
    field: &str,
) -> Result<BeltCompliance> {
    for (given, name) in [(&b.damping, "damping"), (&b.rest_length, "rest_length")] {
        if let Some(x) = given {
            return Err(s.v.err(
                x.referenced,
                format!("{field}.{name}"),
                format!("a belt with `strain_stiffness` takes no `{name}`: each span's is its own, measured in the initial state"),
            ));
        }
    }
    let strain_stiffness = s.v.positive(
        strain_stiffness,
        &format!("{field}.strain_stiffness"),
        "strain stiffness",
    )?;
    let strain_damping = s.v.non_negative_or_zero(
        &b.strain_damping,
        &format!("{field}.strain_damping"),
        "strain damping",
    )?;
    let mut rest_lengths = Vec::new();
    for (j, length) in span_lengths(s, b, path, field)?.into_iter().enumerate() {
        let part = format!("_span{j}");
        rest_lengths.push(s.measured_length(&b.name, &part, "belt span", field, length)?);
    }
    Ok(BeltCompliance::Spans {
        strain_stiffness,
        strain_damping,
        rest_lengths,
    })
}

/// The length (m) of a stretch of path in the initial state.
fn length(spec: &Spec, path: &[PathPoint]) -> f64 {
    path.windows(2)
        .map(|w| posture::distance(spec, &w[0].point, &w[1].point))
        .sum()
}
