//! The `loads:` section: a force input acting on a point of a moving body along a direction.

use serde_saphyr::Spanned;

use super::super::model::{InputKind, Load};
use super::super::raw;
use super::{Resolved, Result};

/// The loads, in spec order.
pub(super) fn loads(s: &mut Resolved, raw: &[Spanned<raw::RawLoad>]) -> Result<()> {
    for (i, rl) in raw.iter().enumerate() {
        let load = load(s, &rl.value, &format!("loads[{i}]"))?;
        s.spec.loads.push(load);
    }
    Ok(())
}

/// A load: a force input, a point on a moving body, a non-zero direction.
fn load(s: &mut Resolved, l: &raw::RawLoad, field: &str) -> Result<Load> {
    s.declare(&l.name, field)?;
    let input = s.input_index(&l.input, &format!("{field}.input"), InputKind::Force)?;
    let point = s.point_ref(&l.point, &format!("{field}.point"))?;
    if point.body.is_none() {
        return Err(s.v.err(
            l.point.referenced,
            format!("{field}.point"),
            "a load acts on a moving body",
        ));
    }
    let direction =
        s.v.unit_direction(&l.direction, &format!("{field}.direction"))?;
    Ok(Load {
        name: l.name.value.clone(),
        input,
        point,
        direction,
    })
}
