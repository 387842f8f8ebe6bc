//! Trajectory CSV files: they read back exactly as signals, and are replaced atomically.

use std::fs;

use occupant_runtime::{
    simulate, ConstantInputs, Error, Method, Rk4, Signal, SimulationSettings, System, Trajectory,
};

use crate::models::double_pendulum::DoublePendulum;
use crate::scratch;

fn pendulum_trajectory() -> Trajectory {
    let system = System::new(&DoublePendulum);
    // A tiny torque exercises the scientific number format.
    let inputs = ConstantInputs::new(system.info(), vec![2.5e-7]).unwrap();
    let settings = SimulationSettings {
        duration: 0.5,
        output_interval: 0.05,
        method: Method::Rk4(Rk4 { step: 0.01 }),
    };
    let (q0, qd0) = system.initial_state();
    simulate(&system, &inputs, &q0, &qd0, &settings).unwrap()
}

#[test]
fn a_trajectory_file_reads_back_exactly_as_a_signal() {
    let trajectory = pendulum_trajectory();
    let path = scratch::dir("round_trip").join("trajectory.csv");
    trajectory.write_csv(&path).unwrap();
    let signal = Signal::read_csv(&path).unwrap();

    assert_eq!((signal.time().name(), signal.time().unit()), ("t", "s"));
    assert_eq!(signal.time().values(), trajectory.times());
    let header: Vec<String> = signal
        .columns()
        .iter()
        .map(|c| format!("{} [{}]", c.name(), c.unit()))
        .collect();
    assert_eq!(
        header,
        [
            "theta1 [rad]",
            "theta2 [rad]",
            "d_theta1 [rad/s]",
            "d_theta2 [rad/s]",
            "dd_theta1 [rad/s^2]",
            "dd_theta2 [rad/s^2]",
            "tip_height [m]",
            "tau [N m]",
            "kinetic_energy [J]",
            "potential_energy [J]",
        ]
    );
    for k in 0..trajectory.len() {
        let expected = [
            trajectory.q(k),
            trajectory.qd(k),
            trajectory.qdd(k),
            trajectory.outputs(k),
            trajectory.inputs(k),
            &trajectory.energy()[k],
        ]
        .concat();
        let read: Vec<f64> = signal.columns().iter().map(|c| c.values()[k]).collect();
        assert_eq!(read, expected, "sample {k}");
    }
}

#[test]
fn writing_replaces_the_file_whole_and_leaves_no_temporary() {
    let dir = scratch::dir("replace");
    let path = dir.join("out.csv");
    fs::write(
        &path,
        "old contents that are longer than nothing\n".repeat(1000),
    )
    .unwrap();
    let trajectory = pendulum_trajectory();
    trajectory.write_csv(&path).unwrap();
    let text = fs::read_to_string(&path).unwrap();
    assert!(text.starts_with("t [s],theta1 [rad],"), "{text}");
    assert_eq!(text.lines().count(), 1 + trajectory.len());
    let names: Vec<_> = fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, ["out.csv"]);
}

#[test]
fn a_failed_write_is_an_error_and_leaves_nothing_behind() {
    let dir = scratch::dir("failed_write");
    let path = dir.join("missing").join("out.csv");
    let error = pendulum_trajectory().write_csv(&path).unwrap_err();
    assert!(
        matches!(
            error,
            Error::Io {
                action: "write",
                ..
            }
        ),
        "{error:?}"
    );
    assert!(
        error
            .to_string()
            .starts_with(&format!("cannot write {}: ", path.display())),
        "{error}"
    );
    assert_eq!(fs::read_dir(&dir).unwrap().count(), 0);

    // A directory in the way: refused before anything is written, and left as it was.
    let blocked = dir.join("blocked");
    fs::create_dir(&blocked).unwrap();
    fs::write(blocked.join("inner"), "x").unwrap();
    let error = pendulum_trajectory().write_csv(&blocked).unwrap_err();
    assert!(
        matches!(
            error,
            Error::NotAFile {
                kind: "a directory",
                ..
            }
        ),
        "{error:?}"
    );
    assert_eq!(fs::read_to_string(blocked.join("inner")).unwrap(), "x");
    let names: Vec<_> = fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, ["blocked"]);
}
