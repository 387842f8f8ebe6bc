//! `occupant simulate` on the spatial models, checked against what their geometry and physics
//! must satisfy whatever the motion: the heavy top's tip, a point of a rigid body turning about
//! a fixed point, stays 0.08 m from it; T + V of both conservative models stays constant over
//! 1 s of Dormand-Prince (the CSV's energy columns); and the motion is not trivial. At the
//! sequence's singular configuration (the top upright, nutation 0, where precession and spin
//! turn about one axis) `eval` names the joint, its sequence and the state.

mod common;

use common::{occupant, scratch, simulate_tight, stderr};

/// The trajectory `simulate --model model` writes, 1 s of Dormand-Prince at rtol 1e-12.
fn simulate(model: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    simulate_tight(&format!("spatial_cli_{model}"), model, &[])
}

fn column(header: &[String], name: &str) -> usize {
    header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name}"))
}

#[test]
fn simulated_spatial_models_keep_their_geometry_and_energy() {
    for model in ["heavy_top", "spatial_double_pendulum"] {
        let (header, rows) = simulate(model);
        let [kinetic, potential] =
            ["kinetic_energy", "potential_energy"].map(|n| column(&header, n));
        let energy: Vec<f64> = rows.iter().map(|r| r[kinetic] + r[potential]).collect();
        let swing = rows
            .iter()
            .map(|r| r[kinetic])
            .fold(f64::NEG_INFINITY, f64::max)
            - rows
                .iter()
                .map(|r| r[kinetic])
                .fold(f64::INFINITY, f64::min);
        let scale = energy[0].abs().max(swing);
        let drift = energy
            .iter()
            .map(|e| (e - energy[0]).abs() / scale)
            .fold(0.0f64, f64::max);
        println!(
            "{model}: {} samples, T swings by {swing:.4} J, energy drift {drift:.1e}",
            rows.len()
        );
        assert!(swing > 1e-3 * scale, "{model}: the motion is trivial");
        assert!(drift < 1e-9, "{model}: energy drift {drift:e}");
        if model == "heavy_top" {
            tip_stays_on_its_sphere(&header, &rows);
        }
    }
}

/// The top's tip, 0.08 m from the fixed point in the body, stays on the sphere of that radius.
fn tip_stays_on_its_sphere(header: &[String], rows: &[Vec<f64>]) {
    let tip = ["tip_x", "tip_y", "tip_z"].map(|n| column(header, n));
    let worst = rows
        .iter()
        .map(|r| ((tip.map(|c| r[c] * r[c]).iter().sum::<f64>()).sqrt() - 0.08).abs())
        .fold(0.0f64, f64::max);
    let spread = rows
        .iter()
        .map(|r| r[tip[0]])
        .fold(f64::NEG_INFINITY, f64::max)
        - rows.iter().map(|r| r[tip[0]]).fold(f64::INFINITY, f64::min);
    println!("heavy_top: the tip's distance from the fixed point is 0.08 m to {worst:.1e} m");
    assert!(spread > 0.01, "the tip does not move: {spread} m");
    assert!(
        worst < 1e-12,
        "the tip's distance from the fixed point varies by {worst:e} m"
    );
}

#[test]
fn the_singular_configuration_is_reported_with_the_state() {
    let dir = scratch("spatial_cli_singular");
    let state = dir.join("upright.json");
    std::fs::write(&state, r#"{"q": [0.3, 0.0, 0.2], "qd": [1.0, 0.5, 50.0]}"#).unwrap();
    let run = occupant(&[
        "eval",
        "--model",
        "heavy_top",
        "--state",
        state.to_str().unwrap(),
    ]);
    let message = stderr(&run);
    assert!(
        message.contains(
            "joint pivot reaches the singular configuration of its rotation sequence zxz"
        ) && message.contains("q1 (nutation) = 0 rad has |sin| = 0.0e0")
            && message.contains("heavy_top.yaml"),
        "{message}"
    );
    // Precession and spin turn the top about the same (vertical) axis: equal rows of M.
    let report: serde_json::Value = serde_json::from_slice(&run.stdout).expect("eval prints JSON");
    let row = |i: usize| -> Vec<f64> {
        let r = report["M"][i].as_array().unwrap();
        r.iter().map(|x| x.as_f64().unwrap()).collect()
    };
    assert_eq!(row(0), row(2), "M's precession and spin rows at nutation 0");
    assert!(
        report["qdd"][0].is_null(),
        "no accelerations where M is singular"
    );
}
