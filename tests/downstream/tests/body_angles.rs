//! Body angles as outputs (`kind: angle`), against rotations built here from the joints'
//! coordinates: `neck_bushing`'s head turns on a spherical joint whose angles are z-y-x (yaw,
//! pitch, roll), and its outputs are the x-y-z and y-x-z angles (a cyclic sequence and one that
//! is not) and the single rotation's angle, so each is checked by rebuilding the joint's
//! rotation from it; `double_pendulum`'s outer rod's angle
//! is the sum of its two hinge angles.

mod common;

use common::{defaults, Rng};
use occupant_generated::double_pendulum::DoublePendulum;
use occupant_generated::neck_bushing::NeckBushing;
use occupant_generated::Model;

type Matrix = [[f64; 3]; 3];

fn product(a: &Matrix, b: &Matrix) -> Matrix {
    let mut c = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            c[i][j] = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    c
}

/// The rotation by `angle` about the unit `axis` (Rodrigues).
fn about(axis: [f64; 3], angle: f64) -> Matrix {
    let (s, c) = angle.sin_cos();
    let [x, y, z] = axis;
    let skew = [[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]];
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            let outer = axis[i] * axis[j];
            r[i][j] = c * f64::from(u8::from(i == j)) + s * skew[i][j] + (1.0 - c) * outer;
        }
    }
    r
}

const X: [f64; 3] = [1.0, 0.0, 0.0];
const Y: [f64; 3] = [0.0, 1.0, 0.0];
const Z: [f64; 3] = [0.0, 0.0, 1.0];

fn difference(a: &Matrix, b: &Matrix) -> f64 {
    (0..9).fold(0.0, |m, e| m.max((a[e / 3][e % 3] - b[e / 3][e % 3]).abs()))
}

/// The outputs at a state (velocities and accelerations play no part in angles).
fn outputs(model: &dyn Model, q: &[f64]) -> Vec<f64> {
    let info = model.info();
    let zeros = vec![0.0; info.nq()];
    let mut y = vec![0.0; info.ny()];
    let u = vec![0.0; info.nu()];
    model.outputs(&defaults(model), q, &zeros, &zeros, &u, &mut y);
    y
}

fn output(model: &dyn Model, y: &[f64], name: &str) -> f64 {
    let i = model.info().outputs.iter().position(|o| o.name == name);
    y[i.unwrap_or_else(|| panic!("no output {name}"))]
}

#[test]
fn a_spatial_bodys_angles_rebuild_its_rotation() {
    let model = &NeckBushing;
    let mut rng = Rng::new(0xa11e);
    let (mut worst_xyz, mut worst_single) = (0.0f64, 0.0f64);
    let mut largest = 0.0f64;
    for _ in 0..2000 {
        // Yaw and roll anywhere; pitch clear of +-pi/2, where the joint itself is singular.
        let q = [
            rng.uniform(-3.1, 3.1),
            rng.uniform(-1.5, 1.5),
            rng.uniform(-3.1, 3.1),
        ];
        let joint = product(&product(&about(Z, q[0]), &about(Y, q[1])), &about(X, q[2]));
        let y = outputs(model, &q);
        // Each sequence's three angles, in its order, and its axes.
        let sequences = [
            (["head_roll", "head_pitch", "head_yaw"], [X, Y, Z]),
            (["head_flexion", "head_bending", "head_twist"], [Y, X, Z]),
        ];
        for (names, axes) in sequences {
            let [a, b, c] = names.map(|n| output(model, &y, n));
            assert!(
                b.abs() <= std::f64::consts::FRAC_PI_2,
                "{} {b} at {q:?}",
                names[1]
            );
            let rebuilt = product(
                &product(&about(axes[0], a), &about(axes[1], b)),
                &about(axes[2], c),
            );
            worst_xyz = worst_xyz.max(difference(&rebuilt, &joint));
        }
        // The single rotation: its axis is the eigenvector of R for the eigenvalue 1, which the
        // antisymmetric part of R points along for angles below pi.
        let angle = output(model, &y, "head_rotation");
        assert!((0.0..=std::f64::consts::PI).contains(&angle), "{angle}");
        let r = joint;
        let v = [r[2][1] - r[1][2], r[0][2] - r[2][0], r[1][0] - r[0][1]];
        let n = v.iter().map(|c| c * c).sum::<f64>().sqrt();
        if n > 1e-3 {
            let single = about(v.map(|c| c / n), angle);
            worst_single = worst_single.max(difference(&single, &joint));
            largest = largest.max(angle);
        }
    }
    println!(
        "neck_bushing: x-y-z and y-x-z angles rebuild R to {worst_xyz:.1e}, the single rotation to \
         {worst_single:.1e} (angles up to {largest:.3} rad)"
    );
    assert!(worst_xyz < 1e-12, "{worst_xyz}");
    assert!(worst_single < 1e-12, "{worst_single}");
    assert!(largest > 3.0, "the sampling reached only {largest} rad");
}

#[test]
fn a_planar_bodys_angle_is_the_sum_of_its_hinges() {
    let model = &DoublePendulum;
    let mut rng = Rng::new(0xa11f);
    for _ in 0..100 {
        let q = rng.vector(2, 6.0);
        let angle = output(model, &outputs(model, &q), "rod2_angle");
        assert!((angle - (q[0] + q[1])).abs() < 1e-15, "{angle} at {q:?}");
    }
}
