//! The crate's one error type: each module's error converts into [`AnalysisError`] by `?`, and
//! the wrapped error's message and source are kept.

use std::error::Error as _;

use occupant_analysis::crash::{Channels, ClosedLoopError, CrashError, Pulse};
use occupant_analysis::identification::{IdentificationError, Responses, ResponsesProblem};
use occupant_analysis::roles::{self, MissingRole, Role};
use occupant_analysis::{AnalysisError, Result};
use occupant_generated::double_pendulum::{self, DoublePendulum};
use occupant_realtime::{EstimatorError, LtiEstimator};
use occupant_runtime::linear::LinearChannels;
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

/// The massless double pendulum (m1 = m2 = 0, unit lengths), whose mass matrix is zero, under
/// a real-time estimator that measures `tip_ax` and keeps its estimate (Φ = I, Γ = 0).
struct Massless {
    params: [f64; 4],
    phi: [f64; 16],
    gamma: [f64; 8],
    zeros: [f64; 4],
}

impl Massless {
    fn new() -> Self {
        let mut phi = [0.0; 16];
        phi.iter_mut().step_by(5).for_each(|d| *d = 1.0);
        Self {
            params: [0.0, 0.0, 1.0, 1.0],
            phi,
            gamma: [0.0; 8],
            zeros: [0.0; 4],
        }
    }

    fn estimator(&self) -> LtiEstimator<'_> {
        LtiEstimator {
            model: &DoublePendulum,
            params: &self.params,
            phi: &self.phi,
            gamma: &self.gamma,
            x_star: &self.zeros,
            inputs_star: &[],
            inputs: &[],
            measured: &[0],
            y_star: &self.zeros[..1],
        }
    }
}

/// What a downstream function does with the analyses and the real-time estimator: `?` on a
/// missing role and on the estimator's step, into [`AnalysisError`].
fn channels_then_estimate(
    info: &occupant_generated::ModelInfo,
    massless: &Massless,
) -> Result<LinearChannels> {
    let channels = roles::linear_channels(info, "a downstream estimator")?;
    let estimator = massless.estimator();
    let mut scratch = vec![0.0; estimator.scratch_len()];
    let mut outputs = [0.0; double_pendulum::NY];
    estimator.estimate(&massless.zeros, &mut scratch, &[], &mut outputs)?;
    Ok(channels)
}

/// The same in a `Box<dyn Error>` function, the realtime crate's error taken directly.
fn boxed(massless: &Massless) -> std::result::Result<(), Box<dyn std::error::Error>> {
    let estimator = massless.estimator();
    let mut scratch = vec![0.0; estimator.scratch_len()];
    estimator.advance(&mut [0.0; 3], &mut scratch, &[], &[0.0])?;
    Ok(())
}

#[test]
fn a_missing_role_and_the_realtime_estimator_combine_by_question_mark() {
    let massless = Massless::new();
    let missing = channels_then_estimate(&double_pendulum::INFO, &massless).unwrap_err();
    let AnalysisError::MissingRole(role) = &missing else {
        panic!("a missing role, got {missing:?}");
    };
    assert_eq!(
        *role,
        MissingRole {
            model: "double_pendulum",
            spec_file: "double_pendulum.yaml",
            has_roles: false,
            role: Role::CrashPulse,
            analysis: "a downstream estimator",
        }
    );
    assert_eq!(
        missing.to_string(),
        "model 'double_pendulum' declares no roles.crash_pulse (the field input of the vehicle's deceleration), which \
         a downstream estimator needs: add a top-level `roles:` section with `crash_pulse: ...` \
         to double_pendulum.yaml (model-spec/README.md, `roles`)"
    );

    // The design model declares every role; its massless stand-in's M(q) = 0 fails the
    // factorization at its first pivot, the last coordinate's.
    let info = occupant_generated::design::INFO;
    let singular = channels_then_estimate(&info, &massless).unwrap_err();
    let message = "the LTI estimator's step failed: M(q) at the estimate is not positive \
                   definite (pivot 1 is 0e0)";
    assert_eq!(singular.to_string(), message);
    let runtime = singular.source().expect("the runtime's error");
    assert_eq!(runtime.to_string(), message);
    let realtime = runtime.source().expect("the estimator's error");
    assert_eq!(
        realtime.downcast_ref::<EstimatorError>(),
        Some(&EstimatorError::SingularMassMatrix {
            index: 1,
            value: 0.0
        })
    );

    let dimension = boxed(&massless).unwrap_err();
    assert_eq!(
        dimension.to_string(),
        "estimate dx has 3 values, expected 4"
    );
    assert!(dimension.downcast_ref::<EstimatorError>().is_some());

    // An observer knows the sample's time and says it.
    let timed = occupant_runtime::Error::Estimator {
        t: Some(0.0123),
        error: EstimatorError::SingularMassMatrix {
            index: 2,
            value: -1.5,
        },
    };
    assert_eq!(
        timed.to_string(),
        "the LTI estimator's step failed at t = 0.0123 s: M(q) at the estimate is not \
         positive definite (pivot 2 is -1.5e0)"
    );
}
