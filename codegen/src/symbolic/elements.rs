//! Force elements as generalized forces: point-to-point spring-dampers, input loads and the
//! acceleration field, and what the contacts (`contact.rs`) and belts (`belt.rs`) share.
//!
//! Element scalars (lengths, penetrations, tensions) are named intermediates of the [`Graph`],
//! so that forces and Jacobians refer to them instead of repeating them. Non-smooth laws use
//! `max0` and `step` (see `symbols.rs`); model-spec/README.md defines them and the Jacobians at a
//! switch.

use symbolica::prelude::*;

use super::graph::Graph;
use super::placement::{self, norm, Placement};
use super::symbols::{symbols, to_atom};
use crate::spec::{Spec, Spring};

/// Adds the generalized force `-f * dl/dq` of a force `f` acting to shorten the length `l`.
pub fn along_gradient(graph: &mut Graph, l: &Atom, f: &Atom, q: &mut [Atom]) {
    let s = symbols();
    for (i, qi) in q.iter_mut().enumerate() {
        let dl = graph.derivative(l, s.q[i]);
        if !dl.is_zero() {
            *qi = &*qi - &(f * &dl);
        }
    }
}

/// Length, tension (k (l - l0) + c l') and spring energy of a point-to-point spring-damper.
pub struct SpringForce {
    pub length: Atom,
    pub tension: Atom,
    pub energy: Atom,
    /// The damper's part of the tension, c l': non-conservative.
    pub damper: Atom,
}

pub fn spring(k: &dyn Placement, graph: &mut Graph, s: &Spring) -> SpringForce {
    let d = placement::sub(&k.point_of(&s.to), &k.point_of(&s.from));
    let name = &s.name;
    // The energy in the named length: V's derivatives are chain-ruled through it, as the
    // length's derivatives (the zero subgradient at zero length, `norm`).
    let length = graph.define(&format!("{name}_length"), norm(&d));
    let stretch = &length - &to_atom(&s.rest_length);
    let stiffness = to_atom(&s.stiffness);
    let energy = Atom::num((1, 2)) * &stiffness * &stretch * &stretch;
    let rate = graph.along_velocities(&length);
    let damper = graph.define(&format!("{name}_damper_force"), to_atom(&s.damping) * rate);
    let tension = graph.define(
        &format!("{name}_tension"),
        stiffness * (&length - &to_atom(&s.rest_length)) + &damper,
    );
    SpringForce {
        length,
        tension,
        energy,
        damper,
    }
}

/// `v / sqrt(v^2 + eps^2)`: a smooth sign, |s| < 1, s(eps) = 0.71.
pub fn smooth_sign(v: &Atom, eps: &Atom) -> Atom {
    v / &function!(Symbol::SQRT, v * v + eps * eps)
}

/// Generalized force of a force (ground axes) applied at a point.
pub fn point_force(graph: &mut Graph, position: &[Atom], force: &[Atom], q: &mut [Atom]) {
    let s = symbols();
    for (i, qi) in q.iter_mut().enumerate() {
        for c in 0..position.len() {
            let d = graph.derivative(&position[c], s.q[i]);
            if !d.is_zero() {
                *qi = &*qi + &(&force[c] * &d);
            }
        }
    }
}

/// Gravity's potential -sum m g.r and the field's potential sum m d.r (times w).
pub fn mass_potentials(k: &dyn Placement, spec: &Spec) -> (Atom, Atom) {
    let gravity = placement::vector(&spec.gravity);
    let direction = spec.field.as_ref().map(|f| placement::vector(&f.direction));
    let mut v = Atom::num(0);
    let mut phi = Atom::num(0);
    for (b, body) in spec.bodies.iter().enumerate() {
        let r = k.point(Some(b), &placement::vector(&body.com));
        let m = to_atom(&body.mass);
        v = &v - &(&m * &placement::dot(&gravity, &r));
        if let Some(d) = &direction {
            phi = &phi + &(&m * &placement::dot(d, &r));
        }
    }
    (v.expand(), phi.expand())
}
