//! Symbolic derivation: kinematics -> T and V -> Lagrange's equations
//! M(q) qdd = k(q, qd) + Q_nc(q, qd, u), outputs, and the Jacobians of all of them.

mod belt;
mod contact;
mod elements;
pub mod graph;
pub mod kinematics;
mod mass_tree;
pub mod placement;
pub mod spatial;
pub mod symbols;

use std::collections::HashMap;

use symbolica::prelude::*;

use crate::spec::drawing::Scalar;
use crate::spec::expr::Expr;
use crate::spec::{
    self, BodyAngle, Component, Derivative, Element, Formulation, Frame, OutputKind, Space, Spec,
};
use kinematics::{vec2, Kinematics};
use placement::{axes, dot, norm, vector, Placement};
use spatial::Spatial;
use symbols::{symbols, to_atom};

/// The equations of one model, as expressions in q, v (= qd), a (= qdd), p and u, with every
/// derivative the generated code evaluates: the emitter only prints.
pub struct Equations {
    pub kinetic: Atom,
    pub potential: Atom,
    /// T and V term by term (per body, per spring), for the report.
    pub energy_terms: EnergyTerms,
    /// M(q), full nq x nq (symmetric).
    pub mass: Vec<Vec<Atom>>,
    /// Each coordinate's path (root first) in the tree along which M factors without fill-in.
    pub mass_paths: Vec<Vec<usize>>,
    /// M(q) a, as the momenta's derivative along the accelerations: O(n) per entry in the
    /// recursive formulation where the sum over M's row would be O(n^2).
    pub inertial: Vec<Atom>,
    /// k(q, qd): Coriolis, centrifugal and conservative forces.
    pub bias: Vec<Atom>,
    /// Q_nc(q, qd, u).
    pub nonconservative: Vec<Atom>,
    /// f = k + Q_nc.
    pub forces: Vec<Atom>,
    /// df/dq, df/dqd, df/du, row-major.
    pub force_jacobians: [Vec<Atom>; 3],
    /// d(M a)/dq, row-major.
    pub inertial_jacobian: Vec<Atom>,
    /// y(q, qd, qdd, u).
    pub outputs: Vec<Atom>,
    /// dy/dq, dy/dqd, dy/dqdd, dy/du, row-major.
    pub output_jacobians: [Vec<Atom>; 4],
    /// g(q, qd, u): what a drawing shows, laid out as [`spec::drawing::drawing`] says.
    pub drawing: Vec<Atom>,
    /// The intermediates the expressions refer to.
    pub graph: graph::Graph,
}

/// T and V as the sums the report prints.
pub struct EnergyTerms {
    pub bodies: Vec<BodyEnergy>,
    /// (label, energy) of each joint spring and point-to-point spring.
    pub springs: Vec<(String, Atom)>,
}

/// One body's share of T and of the gravitational V.
pub struct BodyEnergy {
    pub name: String,
    /// Velocity of the centre of mass in ground axes, m/s: `[x, z]` or `[x, y, z]`.
    pub velocity: Vec<Atom>,
    /// Angular velocity, rad/s: planar `[omega]`, spatial `[x, y, z]` in body axes.
    pub omega: Vec<Atom>,
    /// -m g . r_com, J.
    pub gravity: Atom,
}

/// Derives the equations of motion, their Jacobians and the outputs of a validated spec. The
/// equations of motion and their Jacobians are derived first and the outputs last, so that an
/// added output only adds intermediates: it cannot change those of the dynamics.
pub fn derive(spec: &Spec) -> Equations {
    let s = symbols();
    let nq = spec.coordinates.len();
    let (q, v, a, u) = (
        &s.q[..nq],
        &s.v[..nq],
        &s.a[..nq],
        &s.u[..spec.inputs.len()],
    );
    let mut graph = graph::Graph::new(base_names(spec));
    let frames = crate::timing::stage("kinematics", || match spec.space {
        Space::Planar => Frames::Planar(Kinematics::new(spec, &mut graph)),
        Space::Spatial => Frames::Spatial(Spatial::new(spec, &mut graph)),
    });
    let placement = frames.placement();
    let (kinetic, bodies) = crate::timing::stage("kinetic energy", || match &frames {
        Frames::Planar(k) => kinetic_energy(spec, k, &mut graph),
        Frames::Spatial(k) => spatial_kinetic_energy(spec, k, &mut graph),
    });

    // Potential energy: gravity, joint springs, point-to-point springs.
    let (gravity, field_potential) = elements::mass_potentials(placement, spec);
    let mut potential = gravity;
    let mut springs = Vec::new();
    let mut qnc = vec![Atom::num(0); nq];
    for joint in &spec.joints {
        let single = joint.coordinates.len() == 1;
        for (&i, (stiffness, rest)) in joint.coordinates.iter().zip(&joint.spring) {
            // A multi-coordinate joint's list may leave a coordinate free with a zero.
            if !single && *stiffness == Expr::Number(0.0) {
                continue;
            }
            let stretch = Atom::var(s.q[i]) - to_atom(rest);
            let energy = Atom::num((1, 2)) * to_atom(stiffness) * &stretch * &stretch;
            potential = &potential + &energy;
            let label = if single {
                format!("joint spring {}", joint.name)
            } else {
                format!("joint spring {} ({})", joint.name, spec.coordinates[i].name)
            };
            springs.push((label, energy));
        }
        for (&i, c) in joint.coordinates.iter().zip(&joint.damping) {
            qnc[i] = &qnc[i] - &(to_atom(c) * Atom::var(s.v[i]));
        }
    }
    let mut element_forces = Vec::new();
    let mut friction_powers = Vec::new();
    for spring in &spec.springs {
        let f = elements::spring(placement, &mut graph, spring);
        potential = &potential + &f.energy;
        springs.push((format!("spring {}", spring.name), f.energy.clone()));
        elements::along_gradient(&mut graph, &f.length, &f.damper, &mut qnc);
        element_forces.push((Element::Spring(element_forces.len()), vec![f.tension]));
    }
    let potential = potential.expand();

    // Non-conservative forces: contacts and belts, loads, the acceleration field.
    contacts_and_belts(
        spec,
        &frames,
        &mut graph,
        &mut element_forces,
        &mut friction_powers,
        &mut qnc,
    );
    for load in &spec.loads {
        let r = placement.point_of(&load.point);
        let u = Atom::var(s.u[load.input]);
        let force: Vec<Atom> = vector(&load.direction).iter().map(|d| d * &u).collect();
        elements::point_force(&mut graph, &r, &force, &mut qnc);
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
    let nonzero: Vec<Vec<bool>> = mass
        .iter()
        .map(|row| row.iter().map(|m| !m.is_zero()).collect())
        .collect();
    let mass_paths = mass_tree::paths(&nonzero);
    let bias: Vec<Atom> = crate::timing::stage("bias", || match spec.formulation {
        Formulation::Expanded => (0..nq)
            .map(|i| {
                let e = graph.derivative(&kinetic, s.q[i])
                    - graph.derivative(&potential, s.q[i])
                    - graph.along_velocities(&momenta[i]);
                e.expand()
            })
            .collect(),
        Formulation::Recursive => kane_bias(spec, &frames, &mut graph, &potential),
    });
    let inertial: Vec<Atom> = momenta
        .iter()
        .map(|p| graph.along_accelerations(p))
        .collect();
    let nonconservative = qnc;
    let forces: Vec<Atom> = bias
        .iter()
        .zip(&nonconservative)
        .map(|(k, qnc)| k + qnc)
        .collect();
    let force_jacobians = crate::timing::stage("force Jacobians", || {
        [
            graph.jacobian(&forces, q),
            graph.jacobian(&forces, v),
            graph.jacobian(&forces, u),
        ]
    });
    let inertial_jacobian = graph.jacobian(&inertial, q);

    let outputs: Vec<Atom> = spec
        .outputs
        .iter()
        .map(|o| {
            output(
                spec,
                placement,
                &mut graph,
                &element_forces,
                &friction_powers,
                field_input.as_ref(),
                o,
            )
        })
        .collect();
    let output_jacobians = crate::timing::stage("output Jacobians", || {
        [
            graph.jacobian(&outputs, q),
            graph.jacobian(&outputs, v),
            graph.jacobian(&outputs, a),
            graph.jacobian(&outputs, u),
        ]
    });
    let drawing = crate::timing::stage("drawing", || drawing(spec, &frames, &element_forces));
    Equations {
        drawing,
        graph,
        kinetic,
        potential,
        energy_terms: EnergyTerms { bodies, springs },
        mass,
        mass_paths,
        inertial,
        bias,
        nonconservative,
        forces,
        force_jacobians,
        inertial_jacobian,
        outputs,
        output_jacobians,
    }
}

/// The kinematics of a planar or a spatial model.
enum Frames {
    Planar(Kinematics),
    Spatial(Spatial),
}

impl Frames {
    fn placement(&self) -> &dyn Placement {
        match self {
            Frames::Planar(k) => k,
            Frames::Spatial(k) => k,
        }
    }
}

/// The contacts' and belts' generalized forces, their forces and friction powers for the
/// outputs.
fn contacts_and_belts(
    spec: &Spec,
    frames: &Frames,
    graph: &mut graph::Graph,
    element_forces: &mut Vec<(Element, Vec<Atom>)>,
    friction_powers: &mut Vec<(Element, Atom)>,
    qnc: &mut [Atom],
) {
    for (i, contact) in spec.contacts.iter().enumerate() {
        let f = match frames {
            Frames::Planar(k) => contact::planar(k, graph, contact, qnc),
            Frames::Spatial(k) => contact::spatial(k, graph, contact, qnc),
        };
        elements::along_gradient(graph, &f.penetration, &f.force, qnc);
        element_forces.push((Element::Contact(i), vec![f.force]));
        if let Some(power) = f.friction_power {
            friction_powers.push((Element::Contact(i), power));
        }
    }
    for (i, belt) in spec.belts.iter().enumerate() {
        // In the plane, the side each pulley turns the belt to in the initial state.
        let crosses: Option<Vec<f64>> = matches!(frames, Frames::Planar(_)).then(|| {
            belt.pulleys()
                .iter()
                .map(|&j| {
                    let [a, p, b] =
                        [j - 1, j, j + 1].map(|n| spec::position(spec, &belt.path[n].point));
                    (p[0] - a[0]) * (b[1] - p[1]) - (p[1] - a[1]) * (b[0] - p[0])
                })
                .collect()
        });
        let f = belt::belt(frames.placement(), graph, belt, crosses.as_deref());
        for (length, tension) in &f.pulls {
            elements::along_gradient(graph, length, tension, qnc);
        }
        for (i, friction) in &f.slip_friction {
            qnc[*i] = &qnc[*i] - friction;
        }
        element_forces.push((Element::Belt(i), f.tensions));
        friction_powers.push((Element::Belt(i), f.friction_power));
    }
}

/// The entries of g (see [`spec::drawing`]): each body's cos and sin (planar) or rotation
/// matrix (spatial), the contacts' shape values and the belts' span tensions (those a span's
/// `force` output reads), then the positions of the drawn points.
fn drawing(spec: &Spec, frames: &Frames, element_forces: &[(Element, Vec<Atom>)]) -> Vec<Atom> {
    let layout = spec::drawing::drawing(spec);
    let mut g = Vec::with_capacity(layout.entries());
    let planar = |b: &usize| match frames {
        Frames::Planar(k) => kinematics::cos_sin(k.body_angle(*b)),
        Frames::Spatial(_) => unreachable!("a spatial body's orientation is its rotation"),
    };
    for scalar in &layout.scalars {
        g.push(match scalar {
            Scalar::Cos(b) => planar(b).0,
            Scalar::Sin(b) => planar(b).1,
            Scalar::Rotation { body, entry } => match frames {
                Frames::Spatial(k) => k.rotation_entry(*body, *entry),
                Frames::Planar(_) => unreachable!("a planar body's orientation is its angle"),
            },
            Scalar::Value(e) => to_atom(e),
            Scalar::Tension { belt, span } => element_forces
                .iter()
                .find(|(e, _)| *e == Element::Belt(*belt))
                .map(|(_, f)| f[*span].clone())
                .expect("every belt's tensions are derived"),
        });
    }
    for p in &layout.points {
        g.extend(frames.placement().point(p.body, &vector(&p.local)));
    }
    g
}

/// The centre of mass of a body as the intermediates `{name}_com_x`, (`_y`,) `{name}_com_z`.
fn centre(graph: &mut graph::Graph, name: &str, position: &[Atom]) -> Vec<Atom> {
    axes(position.len())
        .iter()
        .zip(position)
        .map(|(axis, x)| graph.define(&format!("{name}_com_{axis}"), x.expand()))
        .collect()
}

/// k of the recursive formulation, Kane's form of Lagrange's `dT/dq_i - d/dt(dT/dqd_i) -
/// dV/dq_i`: the identities `d v/d q_i = d/dt(d v/d qd_i)` (and the same for the angular
/// velocity) applied body by body cancel the pairs the general form carries, which leaves
/// `k_i = -sum_b [m_b J_b,i . c_b + W_b,i . hdot_b] - dV/dq_i`. `J_b,i = d r_b/d q_i` is the
/// partial velocity of a body's centre `r_b`, `c_b` the centre's acceleration at zero qdd
/// (`{body}_com_x_rate_rate`, ...), N/kg. Spatial bodies add their rotation: `W_b,i =
/// d omega_b/d qd_i` the partial angular velocity in body axes (`{body}_omega_x__d_{q}_dot`) and
/// `hdot_b = I_b alpha_b + omega_b x (I_b omega_b)` the rate of the angular momentum about the
/// centre at zero qdd, in body axes (`{body}_hdot_x`, ..., N m), `alpha_b` the body-axes
/// angular acceleration at zero qdd (`{body}_omega_x_rate`). A planar body's angular velocity
/// is a sum of coordinate rates with constant coefficients, so its rotation adds nothing.
fn kane_bias(
    spec: &Spec,
    frames: &Frames,
    graph: &mut graph::Graph,
    potential: &Atom,
) -> Vec<Atom> {
    let s = symbols();
    let nq = spec.coordinates.len();
    let mut bias: Vec<Atom> = (0..nq)
        .map(|i| -graph.derivative(potential, s.q[i]))
        .collect();
    for (b, body) in spec.bodies.iter().enumerate() {
        let at = frames.placement().point(Some(b), &vector(&body.com));
        let r = centre(graph, &body.name, &at);
        let c: Vec<Atom> = r
            .iter()
            .map(|x| {
                let v = graph.along_velocities(x);
                graph.along_velocities(&v)
            })
            .collect();
        let rotation = match frames {
            Frames::Planar(_) => None,
            Frames::Spatial(k) => {
                let omega = k.omega(b).to_vec();
                let hdot = angular_momentum_rate(graph, body, &omega);
                Some((omega, hdot))
            }
        };
        let m = to_atom(&body.mass);
        for (i, k_i) in bias.iter_mut().enumerate() {
            let mut translation = Atom::num(0);
            for (x, c) in r.iter().zip(&c) {
                let j = graph.derivative(x, s.q[i]);
                if !j.is_zero() {
                    translation += j * c;
                }
            }
            let mut term = &m * translation;
            if let Some((omega, hdot)) = &rotation {
                for (w, h) in omega.iter().zip(hdot) {
                    let partial = graph.derivative(w, s.v[i]);
                    if !partial.is_zero() {
                        term += partial * h;
                    }
                }
            }
            *k_i = &*k_i - &term;
        }
    }
    bias.into_iter().map(|e| e.expand()).collect()
}

/// `I alpha + omega x (I omega)` of a spatial body in its axes at zero qdd, N m: Euler's rate of
/// its angular momentum about the centre, `alpha` the rate of `omega` (body axes, rad/s) along
/// the velocities. Each component is the intermediate `{body}_hdot_x`, ....
fn angular_momentum_rate(graph: &mut graph::Graph, body: &spec::Body, omega: &[Atom]) -> Vec<Atom> {
    let inertia = vector(&body.inertia);
    let alpha: Vec<Atom> = omega.iter().map(|w| graph.along_velocities(w)).collect();
    let turned = spatial::tensor_times(&inertia, &alpha);
    let momentum = spatial::tensor_times(&inertia, omega);
    let gyroscopic = [
        &omega[1] * &momentum[2] - &omega[2] * &momentum[1],
        &omega[2] * &momentum[0] - &omega[0] * &momentum[2],
        &omega[0] * &momentum[1] - &omega[1] * &momentum[0],
    ];
    axes(3)
        .iter()
        .zip(turned.iter().zip(&gyroscopic))
        .map(|(axis, (t, g))| graph.define(&format!("{}_hdot_{axis}", body.name), (t + g).expand()))
        .collect()
}

/// The spec's names of the base symbols, for the names of derivative intermediates:
/// coordinates, their velocities (`x_dot`) and accelerations (`x_ddot`), parameters, inputs.
fn base_names(spec: &Spec) -> HashMap<Symbol, String> {
    let s = symbols();
    let mut names = HashMap::new();
    for (i, c) in spec.coordinates.iter().enumerate() {
        names.insert(s.q[i], c.name.clone());
        names.insert(s.v[i], format!("{}_dot", c.name));
        names.insert(s.a[i], format!("{}_ddot", c.name));
    }
    for (i, p) in spec.parameters.iter().enumerate() {
        names.insert(s.p[i], p.name.clone());
    }
    for (i, input) in spec.inputs.iter().enumerate() {
        names.insert(s.u[i], input.name.clone());
    }
    names
}

/// T: the translation of each centre of mass and the rotation about it. Expanded: from frame sums
/// and angle differences. Recursive: from the centres' velocities, each an intermediate. Also
/// each body's centre velocity, angular velocity and gravitational energy, for the report.
fn kinetic_energy(
    spec: &Spec,
    k: &Kinematics,
    graph: &mut graph::Graph,
) -> (Atom, Vec<BodyEnergy>) {
    let gravity = vec2(&spec.gravity);
    let mut kinetic = Atom::num(0);
    let mut bodies = Vec::new();
    for (b, body) in spec.bodies.iter().enumerate() {
        let com = vec2(&body.com);
        let position = k.position(Some(b), &com);
        let (speed_squared, velocity) = match spec.formulation {
            Formulation::Expanded => {
                let v = k.velocity(&k.body_point(Some(b), &com));
                (k.dot(&v, &v), k.world(&v).to_vec())
            }
            Formulation::Recursive => {
                // The centre `{body}_com_x`, `_z` and its velocity `{body}_com_x_rate`, ...
                let v: Vec<Atom> = centre(graph, &body.name, &position)
                    .iter()
                    .map(|x| graph.along_velocities(x))
                    .collect();
                (dot(&v, &v), v)
            }
        };
        let omega = k.time_derivative(k.body_angle(b));
        let mass = to_atom(&body.mass);
        let translational = &mass * speed_squared;
        let rotational = to_atom(&body.inertia[0]) * &omega * &omega;
        kinetic = &kinetic + &(Atom::num((1, 2)) * (translational + rotational));
        bodies.push(BodyEnergy {
            name: body.name.clone(),
            velocity,
            omega: vec![omega],
            gravity: (-(&mass * &kinematics::dot2(&gravity, &position))).expand(),
        });
    }
    (kinetic.expand(), bodies)
}

/// T of a spatial model: `1/2 m v.v + 1/2 omega . (I omega)` per body, v the velocity of the
/// centre (the rate of `{body}_com_x`, ...), omega the angular velocity in body axes, where the
/// tensor I is constant. Also each body's terms, for the report.
fn spatial_kinetic_energy(
    spec: &Spec,
    k: &Spatial,
    graph: &mut graph::Graph,
) -> (Atom, Vec<BodyEnergy>) {
    let gravity = vector(&spec.gravity);
    let mut kinetic = Atom::num(0);
    let mut bodies = Vec::new();
    for (b, body) in spec.bodies.iter().enumerate() {
        let position = centre(graph, &body.name, &k.point(Some(b), &vector(&body.com)));
        let velocity: Vec<Atom> = position.iter().map(|x| graph.along_velocities(x)).collect();
        let omega = k.omega(b).to_vec();
        let mass = to_atom(&body.mass);
        let translational = &mass * dot(&velocity, &velocity);
        let rotational = spatial::rotational(&vector(&body.inertia), &omega);
        kinetic = &kinetic + &(Atom::num((1, 2)) * (translational + rotational));
        bodies.push(BodyEnergy {
            name: body.name.clone(),
            velocity,
            omega,
            gravity: (-(&mass * &dot(&gravity, &position))).expand(),
        });
    }
    (kinetic.expand(), bodies)
}

fn output(
    spec: &Spec,
    k: &dyn Placement,
    graph: &mut graph::Graph,
    element_forces: &[(Element, Vec<Atom>)],
    friction_powers: &[(Element, Atom)],
    field_input: Option<&Atom>,
    o: &spec::Output,
) -> Atom {
    let s = symbols();
    match &o.kind {
        OutputKind::Coordinate(i) => Atom::var(s.q[*i]),
        OutputKind::Angle { body, angle: which } => {
            angle(graph, &o.name, &k.orientation(*body), *which)
        }
        OutputKind::AngularVelocity {
            body,
            component,
            frame,
        } => {
            let w = k.angular_velocity(*body, *frame == Frame::Body);
            match component {
                None | Some(Component::X) => w[0].clone(),
                Some(Component::Y) => w[1].clone(),
                Some(Component::Z) => w[2].clone(),
                Some(Component::Resultant) => resultant(graph, &o.name, &w),
            }
        }
        OutputKind::FrictionPower { element } => friction_powers
            .iter()
            .find(|(e, _)| e == element)
            .map(|(_, p)| p.clone())
            .expect("every friction's power is derived"),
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
            let mut r = k.point_of(point);
            let steps = match derivative {
                Derivative::Position => 0,
                Derivative::Velocity => 1,
                Derivative::Acceleration => 2,
            };
            let nq = spec.coordinates.len();
            for _ in 0..steps {
                r = r
                    .iter()
                    .map(|x| graph.time_derivative(x, nq).expand())
                    .collect();
            }
            if let (true, Some(w), Some(field)) = (*inertial, field_input, &spec.field) {
                // The field m w d is the inertial force of a frame accelerating by -w d.
                let d = vector(&field.direction);
                r = r.iter().zip(&d).map(|(x, d)| x - &(w * d)).collect();
            }
            if let (Frame::Body, Some(b)) = (frame, point.body) {
                r = k.in_body_axes(b, &r);
            }
            let last = r.len() - 1;
            match component {
                Component::X => r[0].expand(),
                Component::Y => r[1].expand(),
                Component::Z => r[last].expand(),
                Component::Resultant => resultant(graph, &o.name, &r),
            }
        }
    }
}

/// A body's angle from its orientation (`Placement::orientation`): the planar angle itself; in
/// space, for R = Ri(a) Rj(b) Rk(c) with e = +1 for a cyclic sequence (xyz, yzx, zxy) and -1
/// otherwise, a = atan2(-e Rjk, Rkk), b = atan2(e Rik, |(Rjk, Rkk)|), c = atan2(-e Rij, Rii); or
/// the single rotation's angle atan2(|vee(R - R^T)| / 2, (tr R - 1) / 2) (named `name`, its
/// vector `{name}_x`, ...).
fn angle(graph: &mut graph::Graph, name: &str, r: &[Atom], which: BodyAngle) -> Atom {
    let s = symbols();
    let e = |row: usize, column: usize| r[3 * row + column].clone();
    match which {
        BodyAngle::Planar => r[0].clone(),
        BodyAngle::Successive {
            sequence: [i, j, k],
            step,
        } => {
            let sign = Atom::num(if (j + 3 - i) % 3 == 1 { 1 } else { -1 });
            match step {
                0 => s.atan2(-(&sign * e(j, k)), e(k, k)),
                1 => s.atan2(&sign * e(i, k), norm(&[e(j, k), e(k, k)])),
                _ => s.atan2(-(&sign * e(i, j)), e(i, i)),
            }
        }
        BodyAngle::Single => {
            let axis = [e(2, 1) - e(1, 2), e(0, 2) - e(2, 0), e(1, 0) - e(0, 1)];
            let sin = resultant(graph, name, &axis) / Atom::num(2);
            let cos = (e(0, 0) + e(1, 1) + e(2, 2) - Atom::num(1)) / Atom::num(2);
            s.atan2(sin, cos.expand())
        }
    }
}

/// The magnitude of `r`, named `name`, over its components named `{name}_x`, ...: its Jacobian
/// refers to them, and is the zero subgradient where the vector is zero (`norm`).
fn resultant(graph: &mut graph::Graph, name: &str, r: &[Atom]) -> Atom {
    let s = symbols();
    let named: Vec<Atom> = axes(r.len())
        .iter()
        .zip(r)
        .map(|(axis, c)| graph.define(&format!("{name}_{axis}"), c.expand()))
        .collect();
    let length = match named.as_slice() {
        [x, z] => s.norm(x.clone(), z.clone()),
        _ => s.norm3(named[0].clone(), named[1].clone(), named[2].clone()),
    };
    graph.define(name, length)
}
