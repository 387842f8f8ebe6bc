//! Symbolic derivation: kinematics -> T and V -> Lagrange's equations
//! M(q) qdd = k(q, qd) + Q_nc(q, qd, u), outputs, and the Jacobians of all of them.

mod elements;
pub mod graph;
pub mod kinematics;
pub mod symbols;

use symbolica::prelude::*;

use crate::spec::{self, Component, Derivative, Element, Formulation, Frame, OutputKind, Spec};
use kinematics::{vec2, Kinematics};
use symbols::{symbols, to_atom};

/// The equations of one model, as expressions in q, v (= qd), a (= qdd), p and u.
pub struct Equations {
    pub kinetic: Atom,
    pub potential: Atom,
    /// M(q), full nq x nq (symmetric).
    pub mass: Vec<Vec<Atom>>,
    /// M(q) a, as the momenta's derivative along the accelerations: O(n) per entry in the
    /// recursive formulation where the sum over M's row would be O(n^2).
    pub inertial: Vec<Atom>,
    /// k(q, qd): Coriolis, centrifugal and conservative forces.
    pub bias: Vec<Atom>,
    /// Q_nc(q, qd, u).
    pub nonconservative: Vec<Atom>,
    /// y(q, qd, qdd, u).
    pub outputs: Vec<Atom>,
    /// The intermediates that Q_nc and the outputs refer to.
    pub graph: graph::Graph,
}

/// Derives the equations of motion and outputs of a validated spec.
pub fn derive(spec: &Spec) -> Equations {
    let s = symbols();
    let nq = spec.coordinates.len();
    let mut graph = graph::Graph::default();
    let k = crate::timing::stage("kinematics", || Kinematics::new(spec, &mut graph));
    let kinetic = crate::timing::stage("kinetic energy", || kinetic_energy(spec, &k, &mut graph));

    // Potential energy: gravity, joint springs, point-to-point springs.
    let (gravity, field_potential) = elements::mass_potentials(&k, spec);
    let mut potential = gravity;
    let mut qnc = vec![Atom::num(0); nq];
    for joint in &spec.joints {
        let i = joint.coordinates[0];
        if let Some((stiffness, rest)) = &joint.spring {
            let stretch = Atom::var(s.q[i]) - to_atom(rest);
            potential =
                &potential + &(Atom::num((1, 2)) * to_atom(stiffness) * &stretch * &stretch);
        }
        if let Some(c) = &joint.damping {
            qnc[i] = &qnc[i] - &(to_atom(c) * Atom::var(s.v[i]));
        }
    }
    let mut element_forces = Vec::new();
    let mut friction_powers = Vec::new();
    for spring in &spec.springs {
        let f = elements::spring(&k, &mut graph, spring, nq);
        potential = &potential + &f.energy;
        elements::along_gradient(&mut graph, &f.length, &f.damper, &mut qnc);
        element_forces.push((Element::Spring(element_forces.len()), vec![f.tension]));
    }
    let potential = potential.expand();

    // Non-conservative forces: contacts, belts, loads, the acceleration field.
    for (i, contact) in spec.contacts.iter().enumerate() {
        let f = elements::contact(&k, &mut graph, contact, nq);
        elements::along_gradient(&mut graph, &f.penetration, &f.force, &mut qnc);
        element_forces.push((Element::Contact(i), vec![f.force]));
    }
    for (i, belt) in spec.belts.iter().enumerate() {
        let crosses: Vec<f64> = belt
            .pulleys()
            .iter()
            .map(|&j| {
                let [a, p, b] =
                    [j - 1, j, j + 1].map(|n| spec::position(spec, &belt.path[n].point));
                (p[0] - a[0]) * (b[1] - p[1]) - (p[1] - a[1]) * (b[0] - p[0])
            })
            .collect();
        let f = elements::belt(&k, &mut graph, belt, &crosses, nq);
        for (length, tension) in &f.pulls {
            elements::along_gradient(&mut graph, length, tension, &mut qnc);
        }
        for (i, friction) in &f.slip_friction {
            qnc[*i] = &qnc[*i] - friction;
        }
        element_forces.push((Element::Belt(i), f.tensions));
        friction_powers.push(f.friction_power);
    }
    for load in &spec.loads {
        let r = k.position_of(&load.point);
        let d = vec2(&load.direction);
        let u = Atom::var(s.u[load.input]);
        elements::point_force(&mut graph, &r, &[&d[0] * &u, &d[1] * &u], &mut qnc);
    }
    let field_input = spec.field.as_ref().map(|f| Atom::var(s.u[f.input]));
    if let Some(w) = &field_input {
        for (i, qi) in qnc.iter_mut().enumerate() {
            let d = graph.derivative(&field_potential, s.q[i]);
            if !d.is_zero() {
                *qi = &*qi + &(w * &d);
            }
        }
    }

    // Lagrange: M_ij = d2T/dv_i dv_j; k_i = dT/dq_i - sum_j d2T/dv_i dq_j v_j - dV/dq_i.
    let momenta: Vec<Atom> = crate::timing::stage("momenta", || {
        (0..nq)
            .map(|i| graph.derivative(&kinetic, s.v[i]).expand())
            .collect()
    });
    let mass: Vec<Vec<Atom>> = crate::timing::stage("mass", || {
        (0..nq)
            .map(|i| {
                (0..nq)
                    .map(|j| graph.derivative(&momenta[i], s.v[j]).expand())
                    .collect()
            })
            .collect()
    });
    let bias: Vec<Atom> = crate::timing::stage("bias", || {
        (0..nq)
            .map(|i| {
                let e = graph.derivative(&kinetic, s.q[i])
                    - graph.derivative(&potential, s.q[i])
                    - graph.along_velocities(&momenta[i]);
                e.expand()
            })
            .collect()
    });
    let inertial = momenta
        .iter()
        .map(|p| graph.along_accelerations(p))
        .collect();
    let nonconservative = qnc;

    let outputs = spec
        .outputs
        .iter()
        .map(|o| {
            output(
                spec,
                &k,
                &mut graph,
                &element_forces,
                &friction_powers,
                field_input.as_ref(),
                o,
            )
        })
        .collect();
    Equations {
        graph,
        kinetic,
        potential,
        mass,
        inertial,
        bias,
        nonconservative,
        outputs,
    }
}

/// T: the translation of each centre of mass and the rotation about it. Expanded: from frame sums
/// and angle differences. Recursive: from the centres' velocities, each an intermediate.
fn kinetic_energy(spec: &Spec, k: &Kinematics, graph: &mut graph::Graph) -> Atom {
    let mut kinetic = Atom::num(0);
    for (b, body) in spec.bodies.iter().enumerate() {
        let com = vec2(&body.com);
        let speed_squared = match spec.formulation {
            Formulation::Expanded => {
                let v = k.velocity(&k.body_point(Some(b), &com));
                k.dot(&v, &v)
            }
            Formulation::Recursive => {
                let v = k.position(Some(b), &com).map(|x| {
                    let rate = graph.along_velocities(&x);
                    graph.define(rate)
                });
                kinematics::dot2(&v, &v)
            }
        };
        let omega = k.time_derivative(k.body_angle(b));
        let translational = to_atom(&body.mass) * speed_squared;
        let rotational = to_atom(&body.inertia) * &omega * &omega;
        kinetic = &kinetic + &(Atom::num((1, 2)) * (translational + rotational));
    }
    kinetic.expand()
}

fn output(
    spec: &Spec,
    k: &Kinematics,
    graph: &mut graph::Graph,
    element_forces: &[(Element, Vec<Atom>)],
    friction_powers: &[Atom],
    field_input: Option<&Atom>,
    o: &spec::Output,
) -> Atom {
    let s = symbols();
    match &o.kind {
        OutputKind::Coordinate(i) => Atom::var(s.q[*i]),
        OutputKind::FrictionPower { belt } => friction_powers[*belt].clone(),
        OutputKind::Force { element, span } => element_forces
            .iter()
            .find(|(e, _)| e == element)
            .map(|(_, f)| f[*span].clone())
            .expect("every element's force is derived"),
        OutputKind::Point {
            point,
            derivative,
            component,
            frame,
            inertial,
        } => {
            let mut r = k.position_of(point);
            let steps = match derivative {
                Derivative::Position => 0,
                Derivative::Velocity => 1,
                Derivative::Acceleration => 2,
            };
            let nq = spec.coordinates.len();
            for _ in 0..steps {
                r = r.map(|x| graph.time_derivative(&x, nq).expand());
            }
            if let (true, Some(w), Some(field)) = (*inertial, field_input, &spec.field) {
                // The field m w d is the inertial force of a frame accelerating by -w d.
                let d = vec2(&field.direction);
                r = [&r[0] - &(w * &d[0]), &r[1] - &(w * &d[1])];
            }
            if let (Frame::Body, Some(b)) = (frame, point.body) {
                r = kinematics::rotate(&(-k.body_angle(b)), &r);
            }
            match component {
                Component::X => r[0].expand(),
                Component::Z => r[1].expand(),
                Component::Resultant => {
                    function!(Symbol::SQRT, (&r[0] * &r[0] + &r[1] * &r[1]).expand())
                }
            }
        }
    }
}
