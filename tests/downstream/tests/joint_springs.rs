//! Joint springs and dampers per coordinate of a spherical joint (`model-spec/neck_bushing.yaml`):
//! upright and at rest, the head's three angles are damped oscillators, so the state Jacobian's
//! six eigenvalues are the closed form's roots of `I s^2 + c s + k_eff` per angle, with
//! `k_eff = k - m g l` in pitch and roll (the head's weight above the joint) and `k` in yaw, and
//! I the head's moment about the joint: `I_xx + m l^2`, `I_yy + m l^2`, `I_zz`.

mod common;

use nalgebra::DMatrix;
use occupant_generated::neck_bushing::NeckBushing;
use occupant_generated::Model;
use occupant_runtime::{state_jacobian, System, Workspace};

/// Gravity of the spec, m/s^2.
const G: f64 = 9.81;

/// A parameter's default.
fn parameter(model: &dyn Model, name: &str) -> f64 {
    common::param(model.info(), name)
}

/// The roots of `i s^2 + c s + k` (complex: underdamped here), as (re, im) with im >= 0.
fn roots(i: f64, c: f64, k: f64) -> (f64, f64) {
    let re = -c / (2.0 * i);
    let discriminant = k / i - re * re;
    assert!(discriminant > 0.0, "overdamped");
    (re, discriminant.sqrt())
}

#[test]
fn a_spherical_joints_springs_and_dampers_act_per_coordinate() {
    let model: &'static (dyn Model + Sync) = &NeckBushing;
    let p = |n: &str| parameter(model, n);
    let (m, l) = (p("m_head"), p("l_head"));
    // The spec's inertia tensor about the centre of mass: xx 0.022, yy 0.024, zz 0.016.
    let (ixx, iyy, izz) = (0.022 + m * l * l, 0.024 + m * l * l, 0.016);
    let mut expected = vec![
        roots(izz, p("c_yaw"), p("k_yaw")),
        roots(iyy, p("c_pitch"), p("k_pitch") - m * G * l),
        roots(ixx, p("c_roll"), p("k_roll") - m * G * l),
    ];
    let system = System::new(model);
    let mut ws = Workspace::new(system.info());
    let jacobian = state_jacobian(&system, &mut ws, 0.0, &[0.0; 3], &[0.0; 3], &[]).unwrap();
    let a = DMatrix::from_iterator(6, 6, jacobian.a.iter().cloned());
    let eigenvalues = a.complex_eigenvalues();
    let mut found: Vec<(f64, f64)> = eigenvalues
        .iter()
        .filter(|z| z.im > 0.0)
        .map(|z| (z.re, z.im))
        .collect();
    let by_frequency = |x: &(f64, f64), y: &(f64, f64)| x.1.total_cmp(&y.1);
    found.sort_by(by_frequency);
    expected.sort_by(by_frequency);
    println!("neck_bushing: eigenvalues {found:?}, closed form {expected:?}");
    assert_eq!(found.len(), 3, "{eigenvalues}");
    for (f, e) in found.iter().zip(&expected) {
        let error = (f.0 - e.0).hypot(f.1 - e.1) / e.0.hypot(e.1);
        assert!(
            error < 1e-10,
            "eigenvalue {f:?}, closed form {e:?}: {error:e}"
        );
    }
}
