//! Planar tree kinematics: positions and velocities of body points as sums of body-fixed
//! vectors rotated by absolute frame angles, `r = sum_k R(theta_k) v_k`.
//!
//! Keeping the frame of each term lets [`Kinematics::dot`] form dot products from angle
//! *differences* (cos(q2) rather than cos(q1) cos(q1 + q2) + ...), which gives the textbook
//! mass matrix directly. Angles are measured counterclockwise from the ground x axis towards z.
//!
//! In the recursive formulation positions are instead built from graph intermediates: the cos
//! and sin of every frame and the origin of every body from its parent's, so that a point of the
//! n-th body of a chain costs O(1) rather than n terms.

use symbolica::prelude::*;

use super::graph::Graph;
use super::placement::Placement;
use super::symbols::{symbols, to_atom};
use crate::spec::expr::Expr;
use crate::spec::{AxisFrame, Formulation, JointKind, PointRef, Spec};

/// A planar vector of expressions `[x, z]`.
pub type V2 = [Atom; 2];

/// `sum_k R(angle_k) v_k`: vectors grouped by the frame (angle id) they are fixed in.
#[derive(Debug, Clone, Default)]
pub struct FrameSum {
    pub terms: Vec<(usize, V2)>,
}

impl FrameSum {
    fn add_term(&mut self, frame: usize, v: V2) {
        match self.terms.iter_mut().find(|(f, _)| *f == frame) {
            Some((_, w)) => {
                w[0] = &w[0] + &v[0];
                w[1] = &w[1] + &v[1];
            }
            None => self.terms.push((frame, v)),
        }
    }

    pub fn plus(&self, other: &FrameSum) -> FrameSum {
        let mut out = self.clone();
        for (f, v) in &other.terms {
            out.add_term(*f, v.clone());
        }
        out
    }
}

/// Frames of all bodies as functions of the coordinates.
pub struct Kinematics {
    /// Absolute angle of each distinct frame; frame 0 is ground (angle 0).
    pub angles: Vec<Atom>,
    /// Frame id of each body.
    pub body_frame: Vec<usize>,
    /// Origin of each body.
    pub body_origin: Vec<FrameSum>,
    /// The recursive formulation's intermediates; `None` for the expanded one.
    recursive: Option<Recursive>,
    nq: usize,
}

/// Positions as graph intermediates.
struct Recursive {
    /// (cos, sin) of each frame's angle.
    rotations: Vec<(Atom, Atom)>,
    /// Origin of each body in ground axes.
    origins: Vec<V2>,
}

pub fn vec2(v: &[Expr]) -> V2 {
    [to_atom(&v[0]), to_atom(&v[1])]
}

impl Kinematics {
    /// The frames of `spec`; the recursive formulation defines its intermediates in `graph`.
    pub fn new(spec: &Spec, graph: &mut Graph) -> Kinematics {
        let s = symbols();
        let nb = spec.bodies.len();
        let mut k = Kinematics {
            angles: vec![Atom::num(0)],
            body_frame: vec![0; nb],
            body_origin: vec![FrameSum::default(); nb],
            recursive: (spec.formulation == Formulation::Recursive).then(|| Recursive {
                rotations: vec![(Atom::num(1), Atom::num(0))],
                origins: vec![[Atom::num(0), Atom::num(0)]; nb],
            }),
            nq: spec.coordinates.len(),
        };
        for joint in &spec.joints {
            let parent_frame = joint.parent.map_or(0, |b| k.body_frame[b]);
            // O_C - O_P: R_P parent_point (+ s A or [x, z]) - R_C child_point.
            let mut offset = FrameSum::default();
            offset.add_term(parent_frame, vec2(&joint.parent_at));
            let child_frame = match &joint.kind {
                JointKind::Revolute { .. } => {
                    let q = Atom::var(s.q[joint.coordinates[0]]);
                    k.angles.push((&k.angles[parent_frame] + &q).expand());
                    k.angles.len() - 1
                }
                JointKind::Prismatic { axis, frame } => {
                    let q = Atom::var(s.q[joint.coordinates[0]]);
                    let a = vec2(axis);
                    let axis_frame = if *frame == AxisFrame::Parent {
                        parent_frame
                    } else {
                        0
                    };
                    offset.add_term(axis_frame, [&a[0] * &q, &a[1] * &q]);
                    parent_frame
                }
                JointKind::Planar => {
                    let c = &joint.coordinates;
                    offset.add_term(0, [Atom::var(s.q[c[0]]), Atom::var(s.q[c[1]])]);
                    k.angles.push(Atom::var(s.q[c[2]]));
                    k.angles.len() - 1
                }
                JointKind::Spherical { .. }
                | JointKind::Free { .. }
                | JointKind::Universal { .. } => {
                    unreachable!("validated: spherical and free joints are spatial")
                }
            };
            let child_at = vec2(&joint.child_at);
            offset.add_term(child_frame, [-&child_at[0], -&child_at[1]]);
            let parent_origin = joint
                .parent
                .map_or_else(FrameSum::default, |b| k.body_origin[b].clone());
            k.body_frame[joint.child] = child_frame;
            k.body_origin[joint.child] = parent_origin.plus(&offset);
            if let Some(r) = &mut k.recursive {
                let name = &spec.bodies[joint.child].name;
                r.place(graph, name, &k.angles, joint.parent, joint.child, &offset);
            }
        }
        k
    }

    /// Ground coordinates of the point at `local` in the frame of `body` (`None`: ground).
    pub fn position(&self, body: Option<usize>, local: &V2) -> V2 {
        let p = match (&self.recursive, body) {
            (None, _) => return self.world(&self.body_point(body, local)),
            (Some(_), None) => local.clone(),
            (Some(r), Some(b)) => add2(&r.origins[b], &r.rotate(self.body_frame[b], local)),
        };
        p.map(|x| x.expand())
    }

    /// Ground coordinates of a named point.
    pub fn position_of(&self, p: &PointRef) -> V2 {
        self.position(p.body, &vec2(&p.local))
    }

    /// The point at `local` in the frame of `body` (`None`: ground).
    pub fn body_point(&self, body: Option<usize>, local: &V2) -> FrameSum {
        match body {
            None => FrameSum {
                terms: vec![(0, local.clone())],
            },
            Some(b) => {
                let mut out = self.body_origin[b].clone();
                out.add_term(self.body_frame[b], local.clone());
                out
            }
        }
    }

    /// Absolute angle of a body's frame.
    pub fn body_angle(&self, body: usize) -> &Atom {
        &self.angles[self.body_frame[body]]
    }

    /// Ground components of a frame sum.
    pub fn world(&self, r: &FrameSum) -> V2 {
        let mut out = [Atom::num(0), Atom::num(0)];
        for (f, v) in &r.terms {
            let w = rotate(&self.angles[*f], v);
            out[0] = &out[0] + &w[0];
            out[1] = &out[1] + &w[1];
        }
        [out[0].expand(), out[1].expand()]
    }

    /// d/dt of a frame sum of positions: each term R(theta) v gives R(theta) (theta' J v + v').
    pub fn velocity(&self, r: &FrameSum) -> FrameSum {
        let mut out = FrameSum::default();
        for (f, v) in &r.terms {
            let omega = self.time_derivative(&self.angles[*f]);
            let w = [
                (&self.time_derivative(&v[0]) - &(&omega * &v[1])).expand(),
                (&self.time_derivative(&v[1]) + &(&omega * &v[0])).expand(),
            ];
            out.add_term(*f, w);
        }
        out
    }

    /// d/dt of an expression in q and v: sum_i (d/dq_i) v_i + (d/dv_i) a_i.
    pub fn time_derivative(&self, e: &Atom) -> Atom {
        let s = symbols();
        let mut out = Atom::num(0);
        for i in 0..self.nq {
            if e.contains_symbol(s.q[i]) {
                out = &out + &(e.derivative(s.q[i]) * Atom::var(s.v[i]));
            }
            if e.contains_symbol(s.v[i]) {
                out = &out + &(e.derivative(s.v[i]) * Atom::var(s.a[i]));
            }
        }
        out.expand()
    }

    /// The dot product of two frame sums, using cos and sin of angle differences.
    pub fn dot(&self, a: &FrameSum, b: &FrameSum) -> Atom {
        let mut out = Atom::num(0);
        for (fa, va) in &a.terms {
            for (fb, vb) in &b.terms {
                let delta = (&self.angles[*fb] - &self.angles[*fa]).expand();
                let parallel = &va[0] * &vb[0] + &va[1] * &vb[1];
                let term = if delta.is_zero() {
                    parallel
                } else {
                    let perpendicular = &va[1] * &vb[0] - &va[0] * &vb[1];
                    let (c, s) = cos_sin(&delta);
                    parallel * c + perpendicular * s
                };
                out = &out + &term;
            }
        }
        out.expand()
    }
}

/// cos(theta) and sin(theta), with the sign of theta chosen canonically (cos(-x) = cos(x),
/// sin(-x) = -sin(x)) so that equal terms written with opposite angles combine.
pub fn cos_sin(theta: &Atom) -> (Atom, Atom) {
    let theta = theta.expand();
    let negated = (-&theta).expand();
    // Prefer the form with fewer minus signs (theta2 over -theta2), then the smaller string.
    let key = |a: &Atom| {
        let text = a.to_canonical_string();
        (text.matches('-').count(), text)
    };
    if key(&negated) < key(&theta) {
        (
            function!(Symbol::COS, negated.clone()),
            -function!(Symbol::SIN, negated),
        )
    } else {
        (
            function!(Symbol::COS, theta.clone()),
            function!(Symbol::SIN, theta),
        )
    }
}

impl Recursive {
    /// Defines the cos and sin of frames not yet seen (named after `name`, the child body whose
    /// joint introduces them), then the child's origin from its parent's and the joint's
    /// `offset` (O_C - O_P).
    fn place(
        &mut self,
        graph: &mut Graph,
        name: &str,
        angles: &[Atom],
        parent: Option<usize>,
        child: usize,
        offset: &FrameSum,
    ) {
        for angle in &angles[self.rotations.len()..] {
            let (c, s) = cos_sin(angle);
            let c = graph.define(&format!("{name}_cos"), c);
            let s = graph.define(&format!("{name}_sin"), s);
            self.rotations.push((c, s));
        }
        let mut origin = parent.map_or([Atom::num(0), Atom::num(0)], |b| self.origins[b].clone());
        for (frame, v) in &offset.terms {
            origin = add2(&origin, &self.rotate(*frame, v));
        }
        let [x, z] = origin;
        self.origins[child] = [
            graph.define(&format!("{name}_x"), x.expand()),
            graph.define(&format!("{name}_z"), z.expand()),
        ];
    }

    /// R(theta_frame) v from the frame's cos and sin intermediates.
    fn rotate(&self, frame: usize, v: &V2) -> V2 {
        let (c, s) = &self.rotations[frame];
        [c * &v[0] - s * &v[1], s * &v[0] + c * &v[1]]
    }
}

/// R(theta) v.
pub fn rotate(theta: &Atom, v: &V2) -> V2 {
    if theta.is_zero() {
        return v.clone();
    }
    let (c, s) = cos_sin(theta);
    [&c * &v[0] - &s * &v[1], &s * &v[0] + &c * &v[1]]
}

pub fn dot2(a: &V2, b: &V2) -> Atom {
    &a[0] * &b[0] + &a[1] * &b[1]
}

pub fn add2(a: &V2, b: &V2) -> V2 {
    [&a[0] + &b[0], &a[1] + &b[1]]
}

pub fn sub2(a: &V2, b: &V2) -> V2 {
    [&a[0] - &b[0], &a[1] - &b[1]]
}

impl Placement for Kinematics {
    fn point(&self, body: Option<usize>, local: &[Atom]) -> Vec<Atom> {
        self.position(body, &[local[0].clone(), local[1].clone()])
            .to_vec()
    }

    fn in_body_axes(&self, body: usize, v: &[Atom]) -> Vec<Atom> {
        rotate(&(-self.body_angle(body)), &[v[0].clone(), v[1].clone()]).to_vec()
    }

    fn orientation(&self, body: usize) -> Vec<Atom> {
        vec![self.body_angle(body).clone()]
    }

    fn angular_velocity(&self, body: usize, _in_body_axes: bool) -> Vec<Atom> {
        vec![self.time_derivative(self.body_angle(body))]
    }
}
