//! Force elements as generalized forces: point-to-point spring-dampers, Kelvin contacts,
//! belts through capstan pulleys, input loads and the acceleration field.
//!
//! Element scalars (lengths, penetrations, tensions) are named intermediates of the [`Graph`],
//! so that forces and Jacobians refer to them instead of repeating them. Non-smooth laws use
//! `max0` and `step` (see `symbols.rs`); model-spec/README.md defines them and the Jacobians at a
//! switch.

use symbolica::prelude::*;

use super::graph::Graph;
use super::kinematics::{dot2, rotate, sub2, vec2, Kinematics, V2};
use super::placement::{self, norm, Placement};
use super::symbols::{symbols, to_atom};
use crate::spec::expr::Expr;
use crate::spec::{Belt, BeltCompliance, Contact, ContactElastic, Shape, Spec, Spring};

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

/// Penetration and normal force of a Kelvin contact between a body-fixed circle or ellipse and
/// a ground segment. The force `max0(f(d) h(d') + c d') * step(d) * step(xi) * step(L - xi)` never
/// pulls, and acts only while the centre projects onto the segment (0 < xi < L); f is linear or
/// tabulated, h the unloading factor (1 without hysteresis).
///
/// With friction, the contact point of the shape (its support point towards the surface, at
/// the offset d from the centre) slides along the surface's tangent t at
/// v_t = t . v_centre + omega t . rot90(d), and the friction force `-mu N v_t / sqrt(v_t^2 +
/// eps^2)` along t acts there: its generalized force is added to `q`, its power `-F_t v_t`
/// (never negative) is returned.
pub struct ContactForce {
    pub penetration: Atom,
    pub force: Atom,
    /// The power dissipated by the contact's friction (W), if it has friction.
    pub friction_power: Option<Atom>,
}

pub fn contact(k: &Kinematics, graph: &mut Graph, c: &Contact, q: &mut [Atom]) -> ContactForce {
    let s = symbols();
    let a = vec2(&c.surface[0].local);
    let b = vec2(&c.surface[1].local);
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
    };
    let penetration = graph.define(
        &format!("{name}_penetration"),
        (&reach - &distance).expand(),
    );
    let mut rate = graph.along_velocities(&penetration);
    let mut elastic = match &c.elastic {
        ContactElastic::Linear(k) => to_atom(k) * &penetration,
        ContactElastic::Table(points) => characteristic(&penetration, points),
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
    let gate = s.step(penetration.clone()) * s.step(along.clone()) * s.step(&length - &along);
    let force = graph.define(&format!("{name}_force"), law * gate);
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

/// `v / sqrt(v^2 + eps^2)`: a smooth sign, |s| < 1, s(eps) = 0.71.
fn smooth_sign(v: &Atom, eps: &Atom) -> Atom {
    v / &function!(Symbol::SQRT, v * v + eps * eps)
}

/// A belt: span tensions, what each pulls on, and the friction at its pulleys.
pub struct BeltForce {
    /// Per span, a length whose gradient the span's tension pulls along (`Q_nc -= T dl/dq`):
    /// the span's length for a lumped belt, its stretch (slip included) for elastic spans.
    pub pulls: Vec<(Atom, Atom)>,
    /// Span tensions T_0 .. T_m (N).
    pub tensions: Vec<Atom>,
    /// Friction forces (N) against the slip coordinates of elastic spans: `Q_nc[i] -= F`.
    pub slip_friction: Vec<(usize, Atom)>,
    /// Power dissipated by friction (W): each pulley's term is non-negative because the
    /// friction force opposes the slip.
    pub friction_power: Atom,
}

/// `initial_cross` gives the sign of the belt's turn at each pulley in the initial state: the
/// wrap angle is measured on that side and clamped at zero if the belt straightens beyond.
///
/// A lumped belt stretches in span 0 only and the tension rises by the capstan factor
/// `exp(beta phi s(v))` at each pulley, v the rate of the length downstream. With elastic spans
/// each span j has the stretch `l_j - (L_j + s_j-1 - s_j)`, s_j the webbing slipped through
/// pulley j, and the friction `T_j (exp(beta phi s(s_j')) - 1)` opposes the slip.
pub fn belt(k: &Kinematics, graph: &mut Graph, belt: &Belt, initial_cross: &[f64]) -> BeltForce {
    let s = symbols();
    let points: Vec<V2> = belt.path.iter().map(|p| k.position_of(&p.point)).collect();
    let name = &belt.name;
    // Each segment's vector and length, named: the lengths' derivatives and the wrap angles
    // refer to them instead of repeating the points' positions.
    let vectors: Vec<V2> = points
        .windows(2)
        .enumerate()
        .map(|(i, w)| {
            let [dx, dz] = sub2(&w[1], &w[0]).map(|c| c.expand());
            [
                graph.define(&format!("{name}_segment{i}_dx"), dx),
                graph.define(&format!("{name}_segment{i}_dz"), dz),
            ]
        })
        .collect();
    let segments: Vec<Atom> = vectors
        .iter()
        .enumerate()
        .map(|(i, d)| graph.define(&format!("{name}_segment{i}_length"), norm(d)))
        .collect();
    let pulleys = belt.pulleys();
    // Span j runs from pulley j-1 (or the driven end) to pulley j (or the anchor).
    let mut bounds = vec![0];
    bounds.extend(pulleys.iter().copied());
    bounds.push(points.len() - 1);
    let sum = |items: &[Atom]| items.iter().fold(Atom::num(0), |acc, l| acc + l);
    let span_lengths: Vec<Atom> = bounds
        .windows(2)
        .map(|w| sum(&segments[w[0]..w[1]]))
        .collect();
    // beta_j phi_j: friction coefficient times wrap angle of pulley j.
    let grip = |graph: &mut Graph, j: usize| {
        let i = pulleys[j];
        let pulley = pulley_name(belt, i);
        let (din, dout) = (&vectors[i - 1], &vectors[i]);
        let sign = if initial_cross[j] < 0.0 { -1 } else { 1 };
        let cross = graph.define(
            &format!("{name}_{pulley}_cross"),
            Atom::num(sign) * (&din[0] * &dout[1] - &din[1] * &dout[0]),
        );
        let dot = graph.define(&format!("{name}_{pulley}_dot"), dot2(din, dout));
        let wrap = graph.define(
            &format!("{name}_{pulley}_wrap"),
            s.max0(s.atan2(cross, dot)),
        );
        let beta = belt.path[i].friction.as_ref().map_or(Atom::num(0), to_atom);
        beta * wrap
    };
    let eps = to_atom(&belt.slip_velocity);
    let tension = |graph: &mut Graph, span: usize, stretch: &Atom, k: Atom, c: Atom| {
        let rate = graph.along_velocities(stretch);
        graph.define(
            &format!("{name}_span{span}_tension"),
            s.max0(k * stretch + c * rate) * s.step(stretch.clone()),
        )
    };
    let mut friction_power = Atom::num(0);
    match &belt.compliance {
        BeltCompliance::Lumped {
            stiffness,
            damping,
            rest_length,
        } => {
            let stretch = graph.define(
                &format!("{name}_stretch"),
                sum(&segments) - to_atom(rest_length),
            );
            let mut tensions = vec![tension(
                graph,
                0,
                &stretch,
                to_atom(stiffness),
                to_atom(damping),
            )];
            for j in 0..pulleys.len() {
                let grip = grip(graph, j);
                let pulley = pulley_name(belt, pulleys[j]);
                let slip = graph.along_velocities(&sum(&span_lengths[j + 1..]));
                let slip = graph.define(&format!("{name}_{pulley}_slip_rate"), slip);
                let factor = function!(Symbol::EXP, grip * smooth_sign(&slip, &eps));
                let next = graph.define(
                    &format!("{name}_span{}_tension", j + 1),
                    &tensions[j] * &factor,
                );
                friction_power += (&next - &tensions[j]) * &slip;
                tensions.push(next);
            }
            BeltForce {
                pulls: span_lengths.into_iter().zip(tensions.clone()).collect(),
                tensions,
                slip_friction: Vec::new(),
                friction_power,
            }
        }
        BeltCompliance::Spans {
            strain_stiffness,
            strain_damping,
            rest_lengths,
        } => {
            let slips: Vec<usize> = pulleys
                .iter()
                .map(|&i| belt.path[i].slip.expect("validated: every pulley slips"))
                .collect();
            let mut pulls = Vec::new();
            for (j, (length, rest)) in span_lengths.iter().zip(rest_lengths).enumerate() {
                let mut unstretched = to_atom(rest);
                if j > 0 {
                    unstretched += Atom::var(s.q[slips[j - 1]]);
                }
                if j < slips.len() {
                    unstretched -= Atom::var(s.q[slips[j]]);
                }
                let stretch =
                    graph.define(&format!("{name}_span{j}_stretch"), length - &unstretched);
                let (k, c) = (
                    to_atom(strain_stiffness) / to_atom(rest),
                    to_atom(strain_damping) / to_atom(rest),
                );
                let t = tension(graph, j, &stretch, k, c);
                pulls.push((stretch, t));
            }
            let tensions: Vec<Atom> = pulls.iter().map(|(_, t)| t.clone()).collect();
            let mut slip_friction = Vec::new();
            for (j, &slip) in slips.iter().enumerate() {
                let grip = grip(graph, j);
                let v = Atom::var(s.v[slip]);
                let factor = function!(Symbol::EXP, grip * smooth_sign(&v, &eps));
                let friction = graph.define(
                    &format!("{name}_{}_friction", pulley_name(belt, pulleys[j])),
                    &tensions[j] * &(factor - Atom::num(1)),
                );
                friction_power += &friction * &v;
                slip_friction.push((slip, friction));
            }
            BeltForce {
                pulls,
                tensions,
                slip_friction,
                friction_power,
            }
        }
    }
}

/// The name of the point of path entry `i` (`dring` of `ground.dring`).
fn pulley_name(belt: &Belt, i: usize) -> &str {
    let label = &belt.path[i].point.label;
    label.rsplit('.').next().unwrap_or(label)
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
