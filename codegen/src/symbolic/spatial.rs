//! Spatial tree kinematics: each body's rotation matrix (body axes to ground), origin and
//! angular velocity (in body axes), composed from its parent's through its joint, every entry a
//! named intermediate (`link1_rot_xz`, `link1_x`, `link1_omega_y`), so that a point of a deep
//! body costs a few terms instead of the product of every rotation above it written out.
//!
//! A joint turns its child by `R_j` and moves it by a translation `d` in the parent's axes (or
//! `g` in ground's, a prismatic axis fixed in ground):
//! `R_C = R_P R_j`, `O_C = O_P + R_P (parent_point + d) + g - R_C child_point`, and
//! `omega_C = R_j^T omega_P + omega_j`, with `omega_j` the joint's own angular velocity in the
//! child's axes. Revolute: `R_j` the rotation by q about the unit axis a (Rodrigues),
//! `omega_j = a q'`. Spherical with sequence (a, b, c): `R_j = E_a(q1) E_b(q2) E_c(q3)`,
//! `omega_j = E_c^T E_b^T e_a q1' + E_c^T e_b q2' + e_c q3'`. Free: three translations `d`, then
//! a spherical. Universal about the unit axes (a1, a2): `R_j = E(a1, q1) E(a2, q2)`,
//! `omega_j = E(a2, q2)^T a1 q1' + a2 q2'`. Prismatic: `R_j = I`, `d = a s` (or `g = a s`).

use symbolica::prelude::*;

use super::graph::Graph;
use super::placement::{axes, dot, vector, Placement};
use super::symbols::symbols;
use crate::spec::{AxisFrame, JointKind, Spec};

/// A spatial vector of expressions `[x, y, z]`.
type V3 = [Atom; 3];
/// A rotation matrix: `m[i][j]` is the ground component i of body axis j.
type M3 = [[Atom; 3]; 3];

/// Frames of all bodies as intermediates in the coordinates and their rates.
pub struct Spatial {
    rotations: Vec<M3>,
    origins: Vec<V3>,
    /// Angular velocities in body axes, rad/s.
    omegas: Vec<V3>,
}

impl Spatial {
    /// The frames of `spec`, defined in `graph` in the joints' tree order.
    pub fn new(spec: &Spec, graph: &mut Graph) -> Spatial {
        let s = symbols();
        let nb = spec.bodies.len();
        let mut k = Spatial {
            rotations: vec![identity(); nb],
            origins: vec![zero(); nb],
            omegas: vec![zero(); nb],
        };
        for joint in &spec.joints {
            let (r_p, o_p, w_p) = match joint.parent {
                Some(b) => (
                    k.rotations[b].clone(),
                    k.origins[b].clone(),
                    k.omegas[b].clone(),
                ),
                None => (identity(), zero(), zero()),
            };
            let c = &joint.coordinates;
            let q = |i: usize| Atom::var(s.q[c[i]]);
            let v = |i: usize| Atom::var(s.v[c[i]]);
            // The joint's rotation, its angular velocity in the child's axes, and its
            // translations in the parent's axes and in ground's.
            let (rotation, omega, local, ground) = match &joint.kind {
                JointKind::Revolute { axis } => {
                    let a = three(
                        axis.as_deref()
                            .expect("validated: a spatial revolute's axis"),
                    );
                    let omega = a.clone().map(|x| x * v(0));
                    (about(&a, &q(0)), omega, zero(), zero())
                }
                JointKind::Prismatic { axis, frame } => {
                    let d = three(axis).map(|x| x * q(0));
                    match frame {
                        AxisFrame::Parent => (identity(), zero(), d, zero()),
                        AxisFrame::Ground => (identity(), zero(), zero(), d),
                    }
                }
                JointKind::Spherical { sequence } => {
                    let (r, w) = successive(sequence, [q(0), q(1), q(2)], [v(0), v(1), v(2)]);
                    (r, w, zero(), zero())
                }
                JointKind::Free { sequence } => {
                    let (r, w) = successive(sequence, [q(3), q(4), q(5)], [v(3), v(4), v(5)]);
                    (r, w, [q(0), q(1), q(2)], zero())
                }
                JointKind::Universal { axes } => {
                    // The cross turns about a1, the child about a2 in the cross's axes:
                    // omega_j = E(a2, q2)^T a1 q1' + a2 q2'.
                    let [a1, a2] = [three(&axes[0]), three(&axes[1])];
                    let (first, second) = (about(&a1, &q(0)), about(&a2, &q(1)));
                    let carried = apply(&transpose(&second), &a1.map(|x| x * v(0)));
                    let omega = [0, 1, 2].map(|i| (&carried[i] + &(&a2[i] * v(1))).expand());
                    (product(&first, &second), omega, zero(), zero())
                }
                JointKind::Planar => unreachable!("validated: a planar joint is planar"),
            };
            let name = &spec.bodies[joint.child].name;
            let letters = axes(3);
            let r_c = product(&r_p, &rotation);
            let r_c: M3 = [0, 1, 2].map(|i| {
                [0, 1, 2].map(|j| {
                    let entry = format!("{name}_rot_{}{}", letters[i], letters[j]);
                    graph.define(&entry, r_c[i][j].expand())
                })
            });
            let parent_at = three(&joint.parent_at);
            let hinge = apply(&r_p, &[0, 1, 2].map(|i| &parent_at[i] + &local[i]));
            let child_at = apply(&r_c, &three(&joint.child_at));
            let origin = [0, 1, 2].map(|i| {
                let x = &o_p[i] + &hinge[i] + &ground[i] - &child_at[i];
                graph.define(&format!("{name}_{}", letters[i]), x.expand())
            });
            let carried = apply(&transpose(&rotation), &w_p);
            let omega = [0, 1, 2].map(|i| {
                let w = &carried[i] + &omega[i];
                graph.define(&format!("{name}_omega_{}", letters[i]), w.expand())
            });
            k.rotations[joint.child] = r_c;
            k.origins[joint.child] = origin;
            k.omegas[joint.child] = omega;
        }
        k
    }

    /// A body's angular velocity in its own axes, rad/s.
    pub fn omega(&self, body: usize) -> &[Atom] {
        &self.omegas[body]
    }

    /// Entry `3 i + j` of a body's rotation matrix: the ground component i of its axis j.
    pub fn rotation_entry(&self, body: usize, entry: usize) -> Atom {
        self.rotations[body][entry / 3][entry % 3].clone()
    }

    /// The body-axes vector `v` in ground axes, `R v`.
    pub fn to_ground(&self, body: usize, v: &[Atom]) -> Vec<Atom> {
        apply(&self.rotations[body], &[0, 1, 2].map(|i| v[i].clone())).to_vec()
    }
}

impl Placement for Spatial {
    fn point(&self, body: Option<usize>, local: &[Atom]) -> Vec<Atom> {
        match body {
            None => local.to_vec(),
            Some(b) => {
                let turned = apply(&self.rotations[b], &[0, 1, 2].map(|i| local[i].clone()));
                (0..3)
                    .map(|i| (&self.origins[b][i] + &turned[i]).expand())
                    .collect()
            }
        }
    }

    fn orientation(&self, body: usize) -> Vec<Atom> {
        (0..9).map(|e| self.rotation_entry(body, e)).collect()
    }

    fn angular_velocity(&self, body: usize, in_body_axes: bool) -> Vec<Atom> {
        if in_body_axes {
            self.omegas[body].to_vec()
        } else {
            self.to_ground(body, &self.omegas[body])
                .into_iter()
                .map(|x| x.expand())
                .collect()
        }
    }

    fn in_body_axes(&self, body: usize, v: &[Atom]) -> Vec<Atom> {
        let v = [0, 1, 2].map(|i| v[i].clone());
        apply(&transpose(&self.rotations[body]), &v)
            .into_iter()
            .map(|x| x.expand())
            .collect()
    }
}

/// `omega . (I omega)` for the tensor `[xx, yy, zz, xy, xz, yz]` in the axes of omega.
pub fn rotational(inertia: &[Atom], omega: &[Atom]) -> Atom {
    dot(omega, &tensor_times(inertia, omega))
}

/// `I w` for the tensor `[xx, yy, zz, xy, xz, yz]` and a vector `w` in the same axes.
pub fn tensor_times(inertia: &[Atom], w: &[Atom]) -> Vec<Atom> {
    let [xx, yy, zz, xy, xz, yz] = [0, 1, 2, 3, 4, 5].map(|k| &inertia[k]);
    let tensor = [[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]];
    (0..3)
        .map(|i| dot(&tensor[i].map(|x| x.clone()), w))
        .collect()
}

fn three(v: &[crate::spec::expr::Expr]) -> V3 {
    let v = vector(v);
    [v[0].clone(), v[1].clone(), v[2].clone()]
}

fn zero() -> V3 {
    [Atom::num(0), Atom::num(0), Atom::num(0)]
}

fn identity() -> M3 {
    [0, 1, 2].map(|i| [0, 1, 2].map(|j| Atom::num(i64::from(i == j))))
}

/// The rotation by `angle` about the unit vector `a`:
/// `R = cos(angle) I + sin(angle) [a]x + (1 - cos(angle)) a a^T`.
fn about(a: &V3, angle: &Atom) -> M3 {
    let (c, s) = (
        function!(Symbol::COS, angle.clone()),
        function!(Symbol::SIN, angle.clone()),
    );
    let zero = Atom::num(0);
    let cross = [
        [zero.clone(), -&a[2], a[1].clone()],
        [a[2].clone(), zero.clone(), -&a[0]],
        [-&a[1], a[0].clone(), zero],
    ];
    [0, 1, 2].map(|i| {
        [0, 1, 2].map(|j| {
            let diagonal = if i == j { c.clone() } else { Atom::num(0) };
            (diagonal + &s * &cross[i][j] + (Atom::num(1) - &c) * &a[i] * &a[j]).expand()
        })
    })
}

/// The rotation of a sequence (a, b, c) and its angular velocity in the turned frame's axes:
/// `E_a(q1) E_b(q2) E_c(q3)` and `E_c^T E_b^T e_a v1 + E_c^T e_b v2 + e_c v3`.
fn successive(sequence: &[usize; 3], q: [Atom; 3], v: [Atom; 3]) -> (M3, V3) {
    let unit = |k: usize| [0, 1, 2].map(|i| Atom::num(i64::from(i == k)));
    let turns: Vec<M3> = (0..3).map(|k| about(&unit(sequence[k]), &q[k])).collect();
    let rotation = product(&product(&turns[0], &turns[1]), &turns[2]);
    let mut omega = zero();
    for k in 0..3 {
        // The k-th axis seen from the final frame: turned back through the later rotations.
        let mut axis = unit(sequence[k]).map(|x| x * &v[k]);
        for later in &turns[k + 1..] {
            axis = apply(&transpose(later), &axis);
        }
        omega = [0, 1, 2].map(|i| &omega[i] + &axis[i]);
    }
    (rotation, omega.map(|x| x.expand()))
}

/// `a x b`.
pub fn cross(a: &[Atom], b: &[Atom]) -> Vec<Atom> {
    vec![
        &a[1] * &b[2] - &a[2] * &b[1],
        &a[2] * &b[0] - &a[0] * &b[2],
        &a[0] * &b[1] - &a[1] * &b[0],
    ]
}

fn product(a: &M3, b: &M3) -> M3 {
    [0, 1, 2].map(|i| {
        [0, 1, 2]
            .map(|j| (&a[i][0] * &b[0][j] + &a[i][1] * &b[1][j] + &a[i][2] * &b[2][j]).expand())
    })
}

fn transpose(m: &M3) -> M3 {
    [0, 1, 2].map(|i| [0, 1, 2].map(|j| m[j][i].clone()))
}

fn apply(m: &M3, v: &V3) -> V3 {
    [0, 1, 2].map(|i| &m[i][0] * &v[0] + &m[i][1] * &v[1] + &m[i][2] * &v[2])
}
