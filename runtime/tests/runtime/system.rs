//! Parameters, initial states, constant inputs and dimension checks.

use occupant_runtime::{forward_dynamics, ConstantInputs, Error, System, Workspace};

use crate::models::double_pendulum::{self, DoublePendulum};
use crate::models::oscillator::{self, Oscillator};

#[test]
fn parameters_default_to_the_spec_and_can_be_set_by_name() {
    let system = System::new(&Oscillator);
    assert_eq!(system.params(), &[1.5, 0.8, 40.0]);
    let system = system
        .with_param("k", 55.0)
        .unwrap()
        .with_param("m", 2.0)
        .unwrap();
    assert_eq!(system.params(), &[2.0, 0.8, 55.0]);
    assert_eq!(system.info().name, "oscillator");
}

#[test]
fn an_unknown_parameter_is_an_error_listing_the_known_ones() {
    let error = System::new(&Oscillator)
        .with_param("stiffness", 1.0)
        .err()
        .unwrap();
    assert!(
        matches!(
            error,
            Error::UnknownName {
                what: "parameter",
                ..
            }
        ),
        "{error:?}"
    );
    assert_eq!(
        error.to_string(),
        "model `oscillator` has no parameter `stiffness`; its parameters are: m, c, k"
    );
}

#[test]
fn a_non_finite_parameter_is_an_error() {
    for value in [f64::NAN, f64::INFINITY] {
        let error = System::new(&Oscillator)
            .with_param("k", value)
            .err()
            .unwrap();
        assert!(matches!(error, Error::NonFinite { .. }), "{error:?}");
        assert!(error.to_string().contains("parameter `k`"), "{error}");
    }
}

#[test]
fn the_initial_state_comes_from_the_spec() {
    let (q0, qd0) = System::new(&DoublePendulum).initial_state();
    let coordinates = double_pendulum::INFO.coordinates;
    assert_eq!(
        q0,
        [
            coordinates[0].initial_position,
            coordinates[1].initial_position
        ]
    );
    assert_eq!(
        qd0,
        [
            coordinates[0].initial_velocity,
            coordinates[1].initial_velocity
        ]
    );
}

#[test]
fn constant_inputs_check_count_and_finiteness() {
    let error = ConstantInputs::new(&oscillator::INFO, vec![1.0, 2.0]).unwrap_err();
    assert!(
        matches!(
            error,
            Error::Dimension {
                expected: 1,
                actual: 2,
                ..
            }
        ),
        "{error:?}"
    );
    let error = ConstantInputs::new(&oscillator::INFO, vec![f64::NAN]).unwrap_err();
    assert_eq!(
        error.to_string(),
        "input `F` of model `oscillator` must be finite, got NaN"
    );
}

#[test]
fn wrong_lengths_are_errors_not_panics() {
    let system = System::new(&Oscillator);
    let mut ws = Workspace::new(system.info());
    let mut qdd = [0.0];
    let error = forward_dynamics(&system, &mut ws, 0.0, &[0.0, 1.0], &[0.0], &[0.0], &mut qdd);
    assert!(
        matches!(
            error,
            Err(Error::Dimension {
                what: "q",
                expected: 1,
                actual: 2
            })
        ),
        "{error:?}"
    );
    let mut other = Workspace::new(&double_pendulum::INFO);
    let error = forward_dynamics(&system, &mut other, 0.0, &[0.0], &[0.0], &[0.0], &mut qdd);
    assert!(matches!(error, Err(Error::Dimension { .. })), "{error:?}");
}
