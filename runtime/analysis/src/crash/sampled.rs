//! The controller as a real-time loop runs it: sampled, reading the true chest acceleration or
//! an estimate of it, its force held between samples.
//!
//! The paper estimates the chest acceleration because a car cannot measure it: the controller
//! is meant to act on the estimate. At each sample t_k (every 1 / rate s):
//!
//! 1. the sensors read the loop at t_k, with the force held since the last sample: the
//!    measured outputs (the belt displacement) with the sensor noise, and for the ideal loop
//!    the true chest acceleration;
//! 2. the controller reads the chest deceleration z_k: the true one ([`Feedback::Truth`]) or
//!    that of the observer's estimate from the measurements before t_k
//!    ([`Observer::estimate`] under the inputs held until t_k);
//! 3. it integrates the error by forward Euler, xi_{k+1} = xi_k + h xi'(xi_k, a_ref(t_k) - z_k)
//!    with the continuous controller's anti-windup and force-rate clamp
//!    ([`Restraint::integrator_rate`]), which sets the command u_c = clamp(gain xi, 0, limit)
//!    held until t_{k+1};
//! 4. the observer takes the measurement and the held inputs ([`Observer::update`]);
//! 5. the loop runs to t_{k+1} with xi held ([`ClosedLoop::with_sampled_controller`]; the end
//!    stop of the stroke limit still acts continuously: it is mechanical).
//!
//! The output interval must be a whole number of sample periods; the run is recorded at the
//! output times. As the rate grows, the sampled controller on the true chest acceleration
//! converges to the continuous one (first order in the period).

use occupant_runtime::{integrate, Error, Method, NamedValues, System};

use super::closed_loop::{ClosedLoop, ClosedLoopError, ClosedLoopResult};
use super::error::CrashError;
use super::restraint::Restraint;
use super::scenario::{crash_from, CrashResult, CrashSettings, Recorder, Settling};
use super::Pulse;
use crate::estimation::{Observer, SensorNoise};

/// Default sample rate of the controller and the estimators (Hz): 10 kHz, the paper's.
pub const DEFAULT_SAMPLE_RATE: f64 = 1e4;

/// What the sampled controller reads.
pub enum Feedback<'o> {
    /// The model's true chest deceleration at each sample: the ideal loop.
    Truth,
    /// The estimate of `observer`, which measures the model outputs `measured` (indices of the
    /// plant's outputs; the belt displacement) with `noise`, and estimates the `outputs`
    /// outputs of its model, of which `chest` is the chest's forward acceleration (the
    /// plant's own count and index when the observer is of the plant's model).
    Estimate {
        observer: &'o mut dyn Observer,
        measured: &'o [usize],
        noise: SensorNoise,
        outputs: usize,
        chest: usize,
    },
}

/// A sampled controller: its rate and what it reads.
pub struct SampledController<'o> {
    /// Samples per second (Hz, finite, > 0).
    pub rate: f64,
    pub feedback: Feedback<'o>,
}

/// The controlled crash of `system` under `pulse` with `restraint` (the controller) sampled by
/// `controller`, from `settling` (from [`settle`](super::settle) with the same `settings`:
/// the observers start from what it gives). The crash's recording, criteria and checks are
/// those of [`run_crash`](super::run_crash). Fails as that does, on an observer's failure or a
/// non-finite reading (with the time), and on a rate whose period does not divide the output
/// interval.
pub fn run_sampled_crash(
    system: &System,
    pulse: &Pulse,
    restraint: &Restraint,
    settings: &CrashSettings,
    settling: Settling,
    controller: &mut SampledController,
) -> ClosedLoopResult<CrashResult> {
    if !restraint.is_controlled() {
        return Err(ClosedLoopError::Crash(CrashError::InvalidParameter {
            name: "sampled restraint",
            value: f64::NAN,
            requirement: "must be the controller, not a locked retractor",
        }));
    }
    crash_from(
        system,
        pulse,
        restraint,
        settings,
        settling,
        Some(controller),
    )
}

/// The number of controller samples per output interval `interval` (s) at `rate` (Hz).
fn samples_per_output(interval: f64, rate: f64) -> ClosedLoopResult<usize> {
    let ratio = interval * rate;
    let whole = ratio.round();
    if rate.is_finite() && rate > 0.0 && whole >= 1.0 && (ratio - whole).abs() <= 1e-9 * whole {
        Ok(whole as usize)
    } else {
        Err(ClosedLoopError::Crash(CrashError::InvalidParameter {
            name: "controller sample rate",
            value: rate,
            requirement: "must be a whole multiple of the output rate (1 / output interval)",
        }))
    }
}

/// The sampled loop over the output `times` from the closed-loop state `x` (see the module
/// documentation), recorded by `recorder`; the state at the last time.
pub(super) fn run(
    controller: &mut SampledController,
    mut ode: ClosedLoop,
    recorder: &mut Recorder,
    integrator: &Method,
    times: &[f64],
    mut x: Vec<f64>,
) -> ClosedLoopResult<Vec<f64>> {
    let interval = times[1] - times[0];
    let per_output = samples_per_output(interval, controller.rate)?;
    let h = interval / per_output as f64;
    let (restraint, layout, channels) = (ode.restraint(), ode.layout(), ode.channels());
    let lock = ode.lock_position();
    let info = recorder.result.info();
    let mut held = vec![0.0; info.nu()];
    let (mut y, mut estimate) = match &controller.feedback {
        Feedback::Truth => (Vec::new(), Vec::new()),
        Feedback::Estimate {
            measured, outputs, ..
        } => (vec![0.0; measured.len()], vec![0.0; *outputs]),
    };
    let samples = (times.len() - 1) * per_output;
    // Sample k: the output time it follows plus whole periods, so that the output times are hit
    // exactly and each interval ends where the next begins.
    let sample_time = |k: usize| times[k / per_output] + (k % per_output) as f64 * h;
    for k in 0..=samples {
        let t = sample_time(k);
        // 1. The sensors, with the force held since the last sample.
        let signals = if k % per_output == 0 {
            recorder.record(t, &x)
        } else {
            recorder
                .check(t, &x)
                .and_then(|()| recorder.probe.evaluate(t, &x, true))
        }
        .map_err(|e| recorder.failure(e))?;
        // 2. What the controller reads.
        let reading = match &mut controller.feedback {
            Feedback::Truth => signals.z,
            Feedback::Estimate {
                observer,
                measured,
                noise,
                chest,
                ..
            } => {
                noise.measure(recorder.probe.outputs(), measured, &mut y);
                observer
                    .estimate(t, recorder.probe.inputs(), &mut estimate)
                    .map_err(|error| ClosedLoopError::Estimator { t, error })?;
                -estimate[*chest]
            }
        };
        if !reading.is_finite() {
            return Err(ClosedLoopError::Estimator {
                t,
                error: Error::NonFiniteState {
                    t,
                    state: NamedValues::new(&[reading], |_| {
                        "estimated chest deceleration".to_owned()
                    }),
                },
            });
        }
        if k % per_output == 0 {
            recorder.set_reading(reading);
        }
        if k == samples {
            break;
        }
        // 3. The control, held until the next sample.
        let xi = layout.xi();
        let payout = x[channels.payout] - lock;
        if ode.controller_active(t) {
            x[xi] += h * restraint.integrator_rate(x[xi], signals.a_ref - reading, payout);
        }
        // 4. The observer's update under the inputs it will be held at.
        if let Feedback::Estimate { observer, .. } = &mut controller.feedback {
            ode.inputs_at(t, &x, &mut held);
            observer
                .update(t, &held, &y)
                .map_err(|error| ClosedLoopError::Estimator { t, error })?;
        }
        // 5. The loop to the next sample.
        let stats = integrate(
            &mut ode,
            integrator,
            &[t, sample_time(k + 1)],
            &mut x,
            |_, _| Ok(()),
        )
        .map_err(|e| recorder.failure(e))?;
        recorder.result.add_stats(stats);
    }
    Ok(x)
}
