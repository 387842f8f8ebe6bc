//! Numeric forward kinematics at the spec's initial coordinates and default parameters, for
//! defaults measured in the initial state (rest lengths) and for validation.

use super::model::{AxisFrame, JointKind, PointRef, Space, Spec};

/// Frame of every body at the initial coordinates: (angle rad, origin [x, z] m).
fn frames(spec: &Spec) -> Vec<(f64, [f64; 2])> {
    let p: Vec<f64> = spec.parameters.iter().map(|p| p.default).collect();
    let q: Vec<f64> = spec
        .coordinates
        .iter()
        .map(|c| c.initial_position)
        .collect();
    let mut frames = vec![(0.0, [0.0, 0.0]); spec.bodies.len()];
    for joint in &spec.joints {
        let (theta_p, o_p) = joint.parent.map_or((0.0, [0.0, 0.0]), |b| frames[b]);
        let at = [joint.parent_at[0].eval(&p), joint.parent_at[1].eval(&p)];
        let mut hinge = add(o_p, rotate(theta_p, at));
        let theta_c = match &joint.kind {
            JointKind::Revolute { .. } => theta_p + q[joint.coordinates[0]],
            JointKind::Prismatic { axis, frame } => {
                let s = q[joint.coordinates[0]];
                let a = [axis[0].eval(&p) * s, axis[1].eval(&p) * s];
                let a = if *frame == AxisFrame::Parent {
                    rotate(theta_p, a)
                } else {
                    a
                };
                hinge = add(hinge, a);
                theta_p
            }
            JointKind::Planar => {
                hinge = add(hinge, [q[joint.coordinates[0]], q[joint.coordinates[1]]]);
                q[joint.coordinates[2]]
            }
            JointKind::Spherical { .. } | JointKind::Free { .. } | JointKind::Universal { .. } => {
                unreachable!("validated: spherical and free joints are spatial")
            }
        };
        let child_at = [joint.child_at[0].eval(&p), joint.child_at[1].eval(&p)];
        let r = rotate(theta_c, child_at);
        frames[joint.child] = (theta_c, [hinge[0] - r[0], hinge[1] - r[1]]);
    }
    frames
}

fn rotate(theta: f64, v: [f64; 2]) -> [f64; 2] {
    let (s, c) = theta.sin_cos();
    [c * v[0] - s * v[1], s * v[0] + c * v[1]]
}

fn add(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] + b[0], a[1] + b[1]]
}

/// A rotation matrix, rows of ground components of the body axes' columns.
type Matrix = [[f64; 3]; 3];

/// Frame of every body of a spatial model at the initial coordinates: (rotation, origin m), as
/// `symbolic::spatial` composes them (model-spec/README.md, "Spatial models").
fn spatial_frames(spec: &Spec) -> Vec<(Matrix, [f64; 3])> {
    let p: Vec<f64> = spec.parameters.iter().map(|p| p.default).collect();
    let q: Vec<f64> = spec
        .coordinates
        .iter()
        .map(|c| c.initial_position)
        .collect();
    let vector = |v: &[super::expr::Expr]| [v[0].eval(&p), v[1].eval(&p), v[2].eval(&p)];
    let identity = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let mut frames = vec![(identity, [0.0; 3]); spec.bodies.len()];
    for joint in &spec.joints {
        let (r_p, o_p) = joint.parent.map_or((identity, [0.0; 3]), |b| frames[b]);
        let c = &joint.coordinates;
        // The joint's rotation and its translation in the parent's axes (or ground's).
        let (rotation, local, ground) = match &joint.kind {
            JointKind::Revolute { axis } => {
                let a = vector(
                    axis.as_deref()
                        .expect("validated: a spatial revolute has an axis"),
                );
                (about(a, q[c[0]]), [0.0; 3], [0.0; 3])
            }
            JointKind::Prismatic { axis, frame } => {
                let a = vector(axis).map(|x| x * q[c[0]]);
                match frame {
                    AxisFrame::Parent => (identity, a, [0.0; 3]),
                    AxisFrame::Ground => (identity, [0.0; 3], a),
                }
            }
            JointKind::Spherical { sequence } => {
                (successive(sequence, &q[c[0]..]), [0.0; 3], [0.0; 3])
            }
            JointKind::Free { sequence } => (
                successive(sequence, &q[c[3]..]),
                [q[c[0]], q[c[1]], q[c[2]]],
                [0.0; 3],
            ),
            JointKind::Universal { axes } => (
                product(
                    &about(vector(&axes[0]), q[c[0]]),
                    &about(vector(&axes[1]), q[c[1]]),
                ),
                [0.0; 3],
                [0.0; 3],
            ),
            JointKind::Planar => unreachable!("validated: a planar joint is planar"),
        };
        let r_c = product(&r_p, &rotation);
        let parent_at = vector(&joint.parent_at);
        let hinge = apply(&r_p, [0, 1, 2].map(|i| parent_at[i] + local[i]));
        let child = apply(&r_c, vector(&joint.child_at));
        frames[joint.child] = (
            r_c,
            [0, 1, 2].map(|i| o_p[i] + hinge[i] + ground[i] - child[i]),
        );
    }
    frames
}

/// The rotation by `angle` (rad) about the unit `axis` (Rodrigues).
fn about(a: [f64; 3], angle: f64) -> Matrix {
    let (s, c) = angle.sin_cos();
    let cross = [[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]];
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            let identity = if i == j { c } else { 0.0 };
            r[i][j] = identity + s * cross[i][j] + (1.0 - c) * a[i] * a[j];
        }
    }
    r
}

/// `E_a(q1) E_b(q2) E_c(q3)`: successive rotations about the axes of the turning frame.
fn successive(sequence: &[usize; 3], angles: &[f64]) -> Matrix {
    let unit = |k: usize| [0, 1, 2].map(|i| if i == k { 1.0 } else { 0.0 });
    let mut r = about(unit(sequence[0]), angles[0]);
    for k in 1..3 {
        r = product(&r, &about(unit(sequence[k]), angles[k]));
    }
    r
}

fn product(a: &Matrix, b: &Matrix) -> Matrix {
    let mut out = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            out[i][j] = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    out
}

fn apply(r: &Matrix, v: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|i| (0..3).map(|k| r[i][k] * v[k]).sum())
}

/// World position of a point in the initial state, m: `[x, z]` or `[x, y, z]`.
pub fn position(spec: &Spec, point: &PointRef) -> Vec<f64> {
    let p: Vec<f64> = spec.parameters.iter().map(|p| p.default).collect();
    let local: Vec<f64> = point.local.iter().map(|c| c.eval(&p)).collect();
    match (point.body, spec.space) {
        (None, _) => local,
        (Some(b), Space::Planar) => {
            let (theta, origin) = frames(spec)[b];
            add(origin, rotate(theta, [local[0], local[1]])).to_vec()
        }
        (Some(b), Space::Spatial) => {
            let (r, origin) = spatial_frames(spec)[b];
            let turned = apply(&r, [local[0], local[1], local[2]]);
            (0..3).map(|i| origin[i] + turned[i]).collect()
        }
    }
}

/// Distance between two points in the initial state, m.
pub fn distance(spec: &Spec, a: &PointRef, b: &PointRef) -> f64 {
    let (pa, pb) = (position(spec, a), position(spec, b));
    match (pa.as_slice(), pb.as_slice()) {
        ([ax, az], [bx, bz]) => (ax - bx).hypot(az - bz),
        _ => pa
            .iter()
            .zip(&pb)
            .map(|(x, y)| (x - y).powi(2))
            .sum::<f64>()
            .sqrt(),
    }
}
