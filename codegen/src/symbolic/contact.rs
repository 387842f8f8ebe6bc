//! Kelvin contacts of a body-fixed shape against a ground surface: a circle or ellipse against a
//! segment in the plane, a sphere or ellipsoid against a parallelogram in space. Both press along
//! the surface's normal at the shape's support point (the point deepest below the surface) with
//! the same normal law, and rub with the same regularized Coulomb friction, along the segment in
//! the plane and in the tangent plane in space.
//!
//! The normal force `max0(f(d) h(d') + c d') * gate` never pulls; `gate` is 1 while the shape
//! penetrates (d > 0) and its centre projects onto the surface, else 0. f is linear or tabulated,
//! h the unloading factor (1 without hysteresis). Its generalized force is `-N dd/dq`: the
//! penetration's gradient is the support point's normal motion (the shape is convex), so this is
//! the force N n acting at the support point.
//!
//! The friction force `-mu N v_t / sqrt(|v_t|^2 + eps^2)` acts at the support point against that
//! material point's sliding velocity v_t (its velocity in the surface's tangent plane), so its
//! power `-F_t . v_t` is never positive: the contact's `friction_power` output is its negative.

use symbolica::prelude::*;

use super::elements::{along_gradient, smooth_sign};
use super::graph::Graph;
use super::kinematics::{dot2, rotate, sub2, vec2, Kinematics, V2};
use super::placement::{self, dot, norm, vector, Placement};
use super::spatial::{cross, Spatial};
use super::symbols::{symbols, to_atom};
use crate::spec::expr::Expr;
use crate::spec::{Contact, ContactElastic, Shape, Surface};

/// What a contact contributes besides its generalized forces.
pub struct ContactForce {
    pub penetration: Atom,
    /// The normal force, N.
    pub force: Atom,
    /// The power dissipated by the contact's friction (W), if it has friction.
    pub friction_power: Option<Atom>,
}

/// A planar contact: a circle or ellipse against a ground segment, the gate open while the
/// centre projects onto the segment (0 < xi < L, xi its distance along it).
///
/// With friction, the support point (at the offset d from the centre) slides along the
/// segment's tangent t at v_t = t . v_centre + omega t . rot90(d), and the friction force acts
/// there: its generalized force is added to `q`.
pub fn planar(k: &Kinematics, graph: &mut Graph, c: &Contact, q: &mut [Atom]) -> ContactForce {
    let s = symbols();
    let Surface::Segment([from, to]) = &c.surface else {
        unreachable!("validated: a planar contact's surface is a segment")
    };
    let a = vec2(&from.local);
    let b = vec2(&to.local);
    let ab = sub2(&b, &a);
    let length = norm(&ab);
    let t = [&ab[0] / &length, &ab[1] / &length];
    let n: V2 = [-&t[1], t[0].clone()];
    let center = k.position(Some(c.body), &vec2(&c.center));
    let rel = sub2(&center, &a);
    let distance = dot2(&n, &rel);
    let name = &c.name;
    let along = graph.define(&format!("{name}_along"), dot2(&t, &rel).expand());
    // The reach of the shape along -n, and the offset of its support point from the centre.
    let (reach, offset): (Atom, V2) = match &c.shape {
        Shape::Circle { radius } => {
            let r = to_atom(radius);
            let offset = [-(&r * &n[0]), -(&r * &n[1])];
            (r, offset)
        }
        Shape::Ellipse {
            a: ra,
            b: rb,
            angle,
        } => {
            let theta = k.body_angle(c.body) + &to_atom(angle);
            let e1 = rotate(&theta, &[Atom::num(1), Atom::num(0)]);
            let e2 = rotate(&theta, &[Atom::num(0), Atom::num(1)]);
            let (n1, n2) = (dot2(&n, &e1), dot2(&n, &e2));
            let (a2, b2) = (to_atom(ra) * to_atom(ra), to_atom(rb) * to_atom(rb));
            let reach = function!(Symbol::SQRT, (&a2 * &n1 * &n1 + &b2 * &n2 * &n2).expand());
            let offset = [0, 1].map(|i| -((&a2 * &n1 * &e1[i] + &b2 * &n2 * &e2[i]) / &reach));
            (reach, offset)
        }
        Shape::Sphere { .. } | Shape::Ellipsoid { .. } => {
            unreachable!("validated: a planar contact's shape is a circle or an ellipse")
        }
    };
    let penetration = graph.define(
        &format!("{name}_penetration"),
        (&reach - &distance).expand(),
    );
    let gate = s.step(penetration.clone()) * s.step(along.clone()) * s.step(&length - &along);
    let force = normal_force(graph, c, &penetration, gate);
    let friction_power = c.friction.as_ref().map(|friction| {
        let angle = k.body_angle(c.body).clone();
        // t . rot90(d): how far the contact point moves along t per radian of the body.
        let lever = graph.define(
            &format!("{name}_friction_lever"),
            (&t[1] * &offset[0] - &t[0] * &offset[1]).expand(),
        );
        let slip = graph.along_velocities(&along) + graph.along_velocities(&angle) * &lever;
        let slip = graph.define(&format!("{name}_slip_rate"), slip);
        let (mu, eps) = (to_atom(&friction.coefficient), to_atom(&friction.velocity));
        let tangential = graph.define(
            &format!("{name}_friction"),
            -(mu * &force * smooth_sign(&slip, &eps)),
        );
        // Q += F_t (d along/dq + lever d angle/dq): along_gradient adds -f dl/dq.
        along_gradient(graph, &along, &-&tangential, q);
        along_gradient(graph, &angle, &-(&tangential * &lever), q);
        graph.define(&format!("{name}_friction_power"), -(&tangential * &slip))
    });
    ContactForce {
        force,
        penetration,
        friction_power,
    }
}

/// A spatial contact: a sphere or an ellipsoid (semi-axes a, b, c along its body's axes)
/// against a ground parallelogram with corner c0 and edges e1 = c1 - c0, e2 = c2 - c0, normal
/// n = e1 x e2 / |e1 x e2|. The gate is open while the centre projects into the patch: its
/// fractions `xi = (r - c0) . (e2 x n) / (e1 . (e2 x n))` along e1 and `eta` along e2 are in
/// (0, 1).
///
/// The support point's offset from the centre is `-r n` for a sphere and, for an ellipsoid with
/// the normal `m = R^T n` in body axes, `-R D^2 m / sqrt(m . D^2 m)` (D = diag(a, b, c)), whose
/// reach `sqrt(m . D^2 m)` along -n replaces the sphere's radius. With friction, the support
/// point's material velocity `v_centre + R (omega x d)` (omega and d in body axes) less its
/// normal part is the slip v_t, and the force `F = -mu N v_t / sqrt(v_t . v_t + eps^2)` adds
/// `F . dv_t/dqd_i` to each Q_i (its generalized force: the point's partial velocities).
pub fn spatial(k: &Spatial, graph: &mut Graph, c: &Contact, q: &mut [Atom]) -> ContactForce {
    let s = symbols();
    let Surface::Patch([c0, c1, c2]) = &c.surface else {
        unreachable!("validated: a spatial contact's surface is a patch")
    };
    let corner = vector(&c0.local);
    let e1 = placement::sub(&vector(&c1.local), &corner);
    let e2 = placement::sub(&vector(&c2.local), &corner);
    let normal = cross(&e1, &e2);
    let area = norm(&normal);
    let n: Vec<Atom> = normal.iter().map(|x| (x / &area).expand()).collect();
    let name = &c.name;
    let center: Vec<Atom> = k
        .point(Some(c.body), &vector(&c.center))
        .into_iter()
        .zip(["x", "y", "z"])
        .map(|(x, axis)| graph.define(&format!("{name}_center_{axis}"), x))
        .collect();
    let rel = placement::sub(&center, &corner);
    // The patch's dual basis: rel . (e2 x n) / (e1 . (e2 x n)) is the fraction along e1.
    let fraction = |graph: &mut Graph, edge: &[Atom], other: &[Atom], label: &str| {
        let dual = cross(other, &n);
        let scale = dot(edge, &dual);
        let dual: Vec<Atom> = dual.iter().map(|x| (x / &scale).expand()).collect();
        graph.define(&format!("{name}_{label}"), dot(&rel, &dual).expand())
    };
    let along1 = fraction(graph, &e1, &e2, "along1");
    // (e1 x n) / (e2 . (e1 x n)) = (n x e1) / (e2 . (n x e1)): the same closure serves e2.
    let along2 = fraction(graph, &e2, &e1, "along2");
    // The reach of the shape along -n and its support point's offset from the centre, in body
    // axes.
    let (reach, offset): (Atom, Vec<Atom>) = match &c.shape {
        Shape::Sphere { radius } => {
            let r = to_atom(radius);
            let m = k.in_body_axes(c.body, &n);
            let offset = m.iter().map(|x| -(&r * x)).collect();
            (r, offset)
        }
        Shape::Ellipsoid { semi_axes } => {
            let m: Vec<Atom> = k
                .in_body_axes(c.body, &n)
                .into_iter()
                .zip(["x", "y", "z"])
                .map(|(x, axis)| graph.define(&format!("{name}_normal_{axis}"), x))
                .collect();
            let squares: Vec<Atom> = semi_axes.iter().map(|a| to_atom(a) * to_atom(a)).collect();
            let support = (0..3)
                .map(|i| &squares[i] * &m[i] * &m[i])
                .reduce(|sum, x| sum + x)
                .expect("three axes");
            let reach = graph.define(
                &format!("{name}_reach"),
                function!(Symbol::SQRT, support.expand()),
            );
            let offset = (0..3).map(|i| -(&squares[i] * &m[i] / &reach)).collect();
            (reach, offset)
        }
        Shape::Circle { .. } | Shape::Ellipse { .. } => {
            unreachable!("validated: a spatial contact's shape is a sphere or an ellipsoid")
        }
    };
    let penetration = graph.define(
        &format!("{name}_penetration"),
        (&reach - &dot(&n, &rel)).expand(),
    );
    let gate = s.step(penetration.clone())
        * s.step(along1.clone())
        * s.step(Atom::num(1) - &along1)
        * s.step(along2.clone())
        * s.step(Atom::num(1) - &along2);
    let force = normal_force(graph, c, &penetration, gate);
    let friction_power = c.friction.as_ref().map(|friction| {
        let spin = k.to_ground(c.body, &cross(k.omega(c.body), &offset));
        let velocity: Vec<Atom> = (0..3)
            .map(|i| graph.along_velocities(&center[i]) + &spin[i])
            .collect();
        let normal_rate = dot(&n, &velocity);
        let slip: Vec<Atom> = (0..3)
            .zip(["x", "y", "z"])
            .map(|(i, axis)| {
                graph.define(
                    &format!("{name}_slip_{axis}"),
                    (&velocity[i] - &(&normal_rate * &n[i])).expand(),
                )
            })
            .collect();
        let (mu, eps) = (to_atom(&friction.coefficient), to_atom(&friction.velocity));
        // -mu N / sqrt(v_t . v_t + eps^2), N s/m: the friction force is this times v_t.
        let factor = graph.define(
            &format!("{name}_friction_factor"),
            -(mu * &force / function!(Symbol::SQRT, dot(&slip, &slip) + &eps * &eps)),
        );
        for (i, qi) in q.iter_mut().enumerate() {
            let rate = s.v[i];
            let partial: Vec<Atom> = slip.iter().map(|x| graph.derivative(x, rate)).collect();
            if partial.iter().any(|x| !x.is_zero()) {
                *qi = &*qi + &(&factor * &dot(&slip, &partial));
            }
        }
        graph.define(
            &format!("{name}_friction_power"),
            -(&factor * &dot(&slip, &slip)),
        )
    });
    ContactForce {
        force,
        penetration,
        friction_power,
    }
}

/// The normal law `max0(f(d) h(d') + c d') * gate`, named `{contact}_force`; with unloading, the
/// penetration rate and the elastic force are named too.
fn normal_force(graph: &mut Graph, c: &Contact, penetration: &Atom, gate: Atom) -> Atom {
    let s = symbols();
    let name = &c.name;
    let mut rate = graph.along_velocities(penetration);
    let mut elastic = match &c.elastic {
        ContactElastic::Linear(k) => to_atom(k) * penetration,
        ContactElastic::Table(points) => characteristic(penetration, points),
    };
    if let Some(unloading) = &c.unloading {
        // The rate appears twice, in the unloading factor and the damper.
        rate = graph.define(&format!("{name}_penetration_rate"), rate);
        let (r, eps) = (to_atom(&unloading.ratio), to_atom(&unloading.velocity));
        let direction = smooth_sign(&rate, &eps);
        let half = Atom::num((1, 2));
        elastic = graph.define(&format!("{name}_elastic_force"), elastic)
            * (&half * (Atom::num(1) + &r) + &half * (Atom::num(1) - &r) * direction);
    }
    let law = s.max0(elastic + to_atom(&c.damping) * &rate);
    graph.define(&format!("{name}_force"), law * gate)
}

/// The piecewise-linear force through (0, 0) and `points` (d_i, F_i) at penetration `d`, as a
/// sum of ramps: `s_1 max0(d) + sum_i (s_i - s_i-1) max0(d - d_i-1)` with `s_i` the slope of
/// segment i; beyond the last point the last slope continues.
fn characteristic(d: &Atom, points: &[(Expr, Expr)]) -> Atom {
    let s = symbols();
    let mut force = Atom::num(0);
    let (mut d0, mut f0, mut slope0) = (Atom::num(0), Atom::num(0), Atom::num(0));
    for (di, fi) in points {
        let (di, fi) = (to_atom(di), to_atom(fi));
        let slope = (&fi - &f0) / (&di - &d0);
        force += (&slope - &slope0) * s.max0(d - &d0);
        (d0, f0, slope0) = (di, fi, slope);
    }
    force
}
