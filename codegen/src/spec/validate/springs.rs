//! The `springs:` section: springs between two points with their stiffness, damping and rest
//! length, measured in the initial state unless given.

use serde_saphyr::Spanned;

use super::super::model::Spring;
use super::super::posture;
use super::super::raw;
use super::{Resolved, Result};

/// The springs, in spec order.
pub(super) fn springs(s: &mut Resolved, raw: &[Spanned<raw::RawSpring>]) -> Result<()> {
    for (i, rs) in raw.iter().enumerate() {
        let spring = spring(s, &rs.value, &format!("springs[{i}]"))?;
        s.spec.springs.push(spring);
    }
    Ok(())
}

/// A spring: stiffness and damping non-negative (zero unless given), the rest length too.
fn spring(s: &mut Resolved, sp: &raw::RawSpring, field: &str) -> Result<Spring> {
    s.declare(&sp.name, field)?;
    let from = s.point_ref(&sp.from, &format!("{field}.from"))?;
    let to = s.point_ref(&sp.to, &format!("{field}.to"))?;
    let stiffness =
        s.v.non_negative_or_zero(&sp.stiffness, &format!("{field}.stiffness"), "stiffness")?;
    let damping =
        s.v.non_negative_or_zero(&sp.damping, &format!("{field}.damping"), "damping")?;
    let rest_length = match &sp.rest_length {
        Some(r) => {
            s.v.non_negative(r, &format!("{field}.rest_length"), "rest length")?
        }
        None => {
            let length = posture::distance(&s.spec, &from, &to);
            s.measured_length(&sp.name, "", "spring", field, length)?
        }
    };
    Ok(Spring {
        name: sp.name.value.clone(),
        from,
        to,
        stiffness,
        rest_length,
        damping,
    })
}
