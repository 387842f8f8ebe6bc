//! The crate's one error type: each module's error converts into [`AnalysisError`] by `?`, and
//! the wrapped error's message and source are kept.

use std::error::Error as _;

use occupant_analysis::crash::{Channels, ClosedLoopError, CrashError, Pulse};
use occupant_analysis::identification::{IdentificationError, Responses, ResponsesProblem};
use occupant_analysis::{AnalysisError, Result};
use occupant_generated::double_pendulum::DoublePendulum;
use occupant_runtime::System;

fn pulse(peak: f64) -> Result<Pulse> {
    Ok(Pulse::half_sine(peak, 0.1)?)
}

#[test]
fn each_error_converts_with_its_message() {
    let crash = Pulse::half_sine(f64::NAN, 0.1).unwrap_err();
    let message = crash.to_string();
    let wrapped = pulse(f64::NAN).unwrap_err();
    assert!(matches!(
        wrapped,
        AnalysisError::Crash(CrashError::InvalidParameter { .. })
    ));
    assert_eq!(wrapped.to_string(), message);
    assert_eq!(wrapped.source().unwrap().to_string(), message);

    let Err(runtime) = System::new(&DoublePendulum).with_param("no_such_parameter", 1.0) else {
        panic!("an unknown parameter is an error");
    };
    let message = runtime.to_string();
    let wrapped = AnalysisError::from(runtime);
    assert!(matches!(wrapped, AnalysisError::Runtime(_)));
    assert_eq!(wrapped.to_string(), message);

    let closed_loop =
        Channels::resolve(&occupant_generated::double_pendulum::INFO, "a test").unwrap_err();
    assert!(matches!(closed_loop, ClosedLoopError::MissingRole(_)));
    let message = closed_loop.to_string();
    let wrapped = AnalysisError::from(closed_loop);
    assert!(matches!(wrapped, AnalysisError::ClosedLoop(_)));
    assert_eq!(wrapped.to_string(), message);

    let responses = Responses {
        source: "a test".to_owned(),
        time: vec![0.0],
        chest: vec![0.0],
        belt_displacement: vec![0.0],
        belt_force: vec![0.0],
        vehicle: vec![0.0],
    };
    let identification = responses.check().unwrap_err();
    let message = identification.to_string();
    let wrapped = AnalysisError::from(identification);
    assert!(matches!(
        wrapped,
        AnalysisError::Identification(IdentificationError::Responses {
            problem: ResponsesProblem::TooFewSamples { found: 1 },
            ..
        })
    ));
    assert_eq!(wrapped.to_string(), message);
}
