//! Belts: a path from a driven end over guides and friction pulleys to an anchor, lumped or
//! with elastic spans, in the plane or in space. The tension rises by the capstan factor
//! `exp(beta phi)` over each pulley's wrap angle phi against the direction the webbing slips.

use symbolica::prelude::*;

use super::elements::smooth_sign;
use super::graph::Graph;
use super::placement::{self, axes, dot, norm, Placement};
use super::spatial::cross;
use super::symbols::{symbols, to_atom};
use crate::spec::{Belt, BeltCompliance};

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

/// In the plane, `initial_cross` gives the sign of the belt's turn at each pulley in the initial
/// state: the wrap angle is measured on that side and clamped at zero if the belt straightens
/// beyond. In space (`None`) the wrap angle is the angle between the segments' directions,
/// `atan2(|d_in x d_out|, d_in . d_out)`, never negative.
///
/// A lumped belt stretches in span 0 only and the tension rises by the capstan factor
/// `exp(beta phi s(v))` at each pulley, v the rate of the length downstream. With elastic spans
/// each span j has the stretch `l_j - (L_j + s_j-1 - s_j)`, s_j the webbing slipped through
/// pulley j, and the friction `T_j (exp(beta phi s(s_j')) - 1)` opposes the slip.
pub fn belt(
    k: &dyn Placement,
    graph: &mut Graph,
    belt: &Belt,
    initial_cross: Option<&[f64]>,
) -> BeltForce {
    let s = symbols();
    let points: Vec<Vec<Atom>> = belt.path.iter().map(|p| k.point_of(&p.point)).collect();
    let name = &belt.name;
    // Each segment's vector and length, named: the lengths' derivatives and the wrap angles
    // refer to them instead of repeating the points' positions.
    let vectors: Vec<Vec<Atom>> = points
        .windows(2)
        .enumerate()
        .map(|(i, w)| {
            let d = placement::sub(&w[1], &w[0]);
            axes(d.len())
                .iter()
                .zip(d)
                .map(|(axis, c)| graph.define(&format!("{name}_segment{i}_d{axis}"), c.expand()))
                .collect()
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
        let turn = match initial_cross {
            Some(crosses) => {
                let sign = if crosses[j] < 0.0 { -1 } else { 1 };
                Atom::num(sign) * (&din[0] * &dout[1] - &din[1] * &dout[0])
            }
            None => norm(&cross(din, dout)),
        };
        let cross = graph.define(&format!("{name}_{pulley}_cross"), turn);
        let dot = graph.define(&format!("{name}_{pulley}_dot"), dot(din, dout));
        let angle = s.atan2(cross, dot);
        let wrap = graph.define(
            &format!("{name}_{pulley}_wrap"),
            if initial_cross.is_some() {
                s.max0(angle)
            } else {
                angle
            },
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
