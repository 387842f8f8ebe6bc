//! The paper's open-loop comparison (Fig. 6): an occupant model driven by a reference run's belt
//! force F_belt and pulse a_veh, from its own settled state, against the reference's chest
//! deceleration and belt displacement.

use occupant_runtime::{AbsoluteTolerance, Method, Rosenbrock, StepControl, System};

use crate::crash::{settle, ChannelFrequencyClass, Channels, CrashResult, CrashSettings, Settling};
use crate::roles::{self, Role};

use super::error::Result;
use super::experiment::{filter, relative_rms, run, Channel, Experiment, ResponsePair};
use super::responses::Responses;

/// The chest deceleration is compared after CFC 180, as the injury criteria read it: unfiltered,
/// single samples at the switches of the belt friction dominate an RMS error.
pub const CHEST_FILTER: ChannelFrequencyClass = ChannelFrequencyClass::Cfc180;

/// The reference's chest deceleration after [`CHEST_FILTER`] and its belt displacement: what a
/// replay's responses are compared with.
pub fn compared_responses(responses: &Responses) -> Result<ResponsePair> {
    Ok([
        filter(CHEST_FILTER, &responses.time, &responses.chest)?,
        responses.belt_displacement.clone(),
    ])
}

/// The integrator of replays: ROS34PW2 with the analytic Jacobian at rtol 1e-6, atol 1e-9,
/// tighter than the crash's so that finite differences of the fit's residuals see the
/// parameters rather than the step-size control.
pub fn replay_integrator() -> Method {
    integrator_at(1e-6)
}

/// ROS34PW2 with the analytic Jacobian at relative tolerance `rtol` and absolute tolerance
/// `rtol / 1000` (in the states' units: m, rad and their rates).
pub fn integrator_at(rtol: f64) -> Method {
    Method::Rosenbrock(Rosenbrock {
        control: StepControl {
            rtol,
            atol: AbsoluteTolerance::Uniform(1e-3 * rtol),
            min_step: 1e-14,
            max_steps: 10_000_000,
            ..StepControl::default()
        },
        jacobian_reuse: 1,
    })
}

/// The responses of a closed-loop crash: the chest deceleration (minus the output of role
/// `chest_acceleration`), the belt paid out since the first sample (role `belt_displacement`),
/// the belt force and the pulse.
pub fn crash_responses(crash: &CrashResult, source: &str) -> Result<Responses> {
    let belt = roles::index(
        crash.info(),
        Role::BeltDisplacement,
        "the reference responses",
    )?;
    let payout = crash.output(belt);
    let responses = Responses {
        source: source.to_owned(),
        time: crash.times().to_vec(),
        chest: crash.chest_deceleration(),
        belt_displacement: payout.iter().map(|s| s - payout[0]).collect(),
        belt_force: crash.belt_force(),
        vehicle: crash.pulse(),
    };
    responses.check()?;
    Ok(responses)
}

/// The open-loop experiment of `system` on `responses`' belt force and pulse from `settling`'s
/// state, recording the chest deceleration and the belt displacement.
pub fn replay_experiment(
    system: &System,
    responses: &Responses,
    settling: &Settling,
    integrator: Method,
) -> Result<Experiment> {
    responses.check()?;
    let info = system.info();
    const ANALYSIS: &str = "the replays";
    let channels = Channels::resolve(info, ANALYSIS)?;
    let belt = roles::index(info, Role::BeltDisplacement, ANALYSIS)?;
    let mut inputs = vec![vec![0.0; responses.time.len()]; info.nu()];
    inputs[channels.belt_force].clone_from(&responses.belt_force);
    inputs[channels.pulse].clone_from(&responses.vehicle);
    Ok(Experiment {
        time: responses.time.clone(),
        inputs,
        q0: settling.q.clone(),
        qd0: settling.qd.clone(),
        channels: [
            Channel {
                output: channels.chest_forward_acceleration,
                scale: -1.0,
                relative: false,
                filter: Some(CHEST_FILTER),
            },
            Channel {
                output: belt,
                scale: 1.0,
                relative: true,
                filter: None,
            },
        ],
        integrator,
    })
}

/// Settles `system` (the crash's settling phase, `settings`) and builds its replay experiment.
pub fn settled_replay(
    system: &System,
    responses: &Responses,
    settings: &CrashSettings,
    integrator: Method,
) -> Result<Experiment> {
    let settling = settle(system, settings)?;
    replay_experiment(system, responses, &settling, integrator)
}

/// A model's open-loop responses next to the reference's, with the RMS errors relative to the
/// reference's peaks.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    /// Chest deceleration (m/s^2, after [`CHEST_FILTER`]) of the model.
    pub chest: Vec<f64>,
    /// Belt displacement (m) of the model.
    pub belt_displacement: Vec<f64>,
    /// RMS error of the filtered chest deceleration / peak of the reference's.
    pub chest_error: f64,
    /// RMS error of the belt displacement / peak of the reference's.
    pub belt_error: f64,
}

/// Replays `responses` on `system` (settled first) and compares.
pub fn compare(
    system: &System,
    responses: &Responses,
    settings: &CrashSettings,
    integrator: Method,
) -> Result<Comparison> {
    let experiment = settled_replay(system, responses, settings, integrator)?;
    let [chest, belt_displacement] = run(system, &experiment)?;
    let [chest_reference, belt_reference] = compared_responses(responses)?;
    Ok(Comparison {
        chest_error: relative_rms(&chest, &chest_reference),
        belt_error: relative_rms(&belt_displacement, &belt_reference),
        chest,
        belt_displacement,
    })
}
