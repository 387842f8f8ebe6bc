//! What the energies, the point-to-point elements, the loads and the outputs read of a model's
//! kinematics, planar ([`super::kinematics::Kinematics`]) or spatial
//! ([`super::spatial::Spatial`]): where a body's point is, and a vector in a body's axes. Vectors
//! have the model's components, `[x, z]` or `[x, y, z]`.

use symbolica::prelude::*;

use super::symbols::{symbols, to_atom};
use crate::spec::expr::Expr;
use crate::spec::PointRef;

pub trait Placement {
    /// Ground components of the point at `local` in the frame of `body` (`None`: ground).
    fn point(&self, body: Option<usize>, local: &[Atom]) -> Vec<Atom>;

    /// The ground-axes vector `v` in the axes of `body` (what a sensor fixed to it reads).
    fn in_body_axes(&self, body: usize, v: &[Atom]) -> Vec<Atom>;

    /// A body's angular velocity, rad/s: planar `[theta']`; spatial `[x, y, z]` in the body's
    /// axes or, unless `in_body_axes`, in ground's.
    fn angular_velocity(&self, body: usize, in_body_axes: bool) -> Vec<Atom>;

    /// A body's orientation relative to ground: planar `[theta]` (rad); spatial its rotation
    /// matrix R (body axes to ground), row by row.
    fn orientation(&self, body: usize) -> Vec<Atom>;

    /// Ground components of a named point.
    fn point_of(&self, p: &PointRef) -> Vec<Atom> {
        self.point(p.body, &vector(&p.local))
    }
}

/// A spec vector as atoms.
pub fn vector(v: &[Expr]) -> Vec<Atom> {
    v.iter().map(to_atom).collect()
}

/// `a . b`.
pub fn dot(a: &[Atom], b: &[Atom]) -> Atom {
    a.iter()
        .zip(b)
        .map(|(x, y)| x * y)
        .reduce(|sum, term| sum + term)
        .unwrap_or_else(|| Atom::num(0))
}

/// `a - b`.
pub fn sub(a: &[Atom], b: &[Atom]) -> Vec<Atom> {
    a.iter().zip(b).map(|(x, y)| x - y).collect()
}

/// |v|: `norm(x, z)` or `norm3(x, y, z)`, whose derivatives are the zero subgradient at v = 0
/// (`symbols.rs`), or for a constant v sqrt(v.v), which is a number.
pub fn norm(v: &[Atom]) -> Atom {
    if v.iter().all(|c| c.get_all_symbols(false).is_empty()) {
        return function!(Symbol::SQRT, dot(v, v).expand());
    }
    let s = symbols();
    match v {
        [x, z] => s.norm(x.expand(), z.expand()),
        _ => s.norm3(v[0].expand(), v[1].expand(), v[2].expand()),
    }
}

/// The names of the components of a vector with `n` of them: `x, z` or `x, y, z`.
pub fn axes(n: usize) -> &'static [&'static str] {
    if n == 2 {
        &["x", "z"]
    } else {
        &["x", "y", "z"]
    }
}
