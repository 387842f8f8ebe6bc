//! Frontal-crash inputs and outputs: the crash pulse w(t) that drives an occupant model (a
//! record, or an analytic [`PulseShape`]; with the label tables show it by, a
//! [`LabelledPulse`]), the SAE J211 / ISO 6487 channel frequency class filters for its
//! signals, and the injury criteria computed from them (peak, a3ms, forward excursion). SI
//! units throughout; every failure is a [`CrashError`] value that names the file and line, the
//! sample or the parameter.
//!
//! The closed loop of van der Laan et al. (ACC 2007, Fig. 3) on top of them: the optimal
//! reference chest deceleration a_ref ([`ReferenceDeceleration`]), the belt-force laws at the
//! retractor ([`Restraint`]: the integral controller or a locked retractor), the occupant model
//! in that loop as an [`OdeSystem`](occupant_runtime::OdeSystem) ([`ClosedLoop`]), and a whole
//! crash run ([`run_crash`] returning a [`CrashResult`]); their failures are [`ClosedLoopError`]
//! values.

mod actuator;
mod cfc;
mod chest_axes;
mod closed_loop;
mod error;
mod injury;
mod pulse;
mod pulse_csv;
mod pulse_shape;
mod record;
mod reference;
mod restraint;
pub mod sampled;
mod scenario;
mod series;
mod two_axis;
mod validity;
mod window;

pub use actuator::{ActuatorLimits, ActuatorUsage, STOP_DAMPING, STOP_STIFFNESS};
pub use cfc::{
    cfc_filter, cfc_filter_with, CfcFilter, ChannelFrequencyClass, FilterConstant,
    SectionCoefficients, MIN_FILTER_SAMPLES,
};
pub use chest_axes::ChestAxes;
pub use closed_loop::{
    Channels, ClosedLoop, ClosedLoopError, ClosedLoopResult, LoopSignals, Powers, StateLayout,
    ENERGY_ACCOUNTS, EXTRA_STATES,
};
pub(crate) use error::require;
pub use error::{CrashError, PulseFileProblem, Result, SeriesProblem};
pub use injury::{
    a3ms_cumulative, a3ms_single_window, cumulative_level, forward_excursion, from_g, peak,
    single_window_level, to_g, A3MS_WINDOW,
};
pub use pulse::{
    Pulse, BUNDLED_DEFAULT_PATH, MAX_PULSE_DURATION, MAX_PULSE_SAMPLES, MIN_PULSE_DURATION,
};
pub use pulse_csv::GAP_FACTOR;
pub use pulse_shape::{LabelledPulse, PulseShape};
pub use record::{
    condition, zero_offset, OffsetRemoval, PulseFilter, PulseSign, RecordOptions, RecordReport,
    ZeroOffset, MIN_PRE_TRIGGER_SAMPLES,
};
pub use reference::{
    ReferenceDeceleration, ReferenceSettings, DEFAULT_AVAILABLE_TRAVEL, DEFAULT_GRID_STEP,
};
pub use restraint::{Restraint, LOCKED_DAMPING, LOCKED_STIFFNESS, PAPER_GAIN, TYPICAL_LOAD_LIMIT};
pub use sampled::{run_sampled_crash, Feedback, SampledController, DEFAULT_SAMPLE_RATE};
pub use scenario::{
    crash_times, default_integrator, run_crash, settle, settle_from, CrashResult, CrashSettings,
    MinForce, SeatCheck, Settling, ShoulderBelt, DEFAULT_OUTPUT_INTERVAL, DEFAULT_SETTLE_DRAG,
    DEFAULT_SETTLE_DURATION, DIVERGENCE_ROTATION, DIVERGENCE_SPEED, DIVERGENCE_TRANSLATION,
    EQUILIBRIUM_TOLERANCE, TRACKING_START,
};
pub use series::UNIFORM_STEP_TOLERANCE;
pub(crate) use series::{check_series, interpolate, uniform_step};
pub use two_axis::{along_delta_v, TwoAxisRecord, TURN_LIMIT};
pub use validity::{check as check_validity, Flag, Validity, ValidityLimits, ENERGY_FLOOR};
pub use window::{CrashWindow, END_DELTA_V_FRACTION, END_FRACTION, TRIGGER_FRACTION};

/// Standard gravity g (m/s^2), the unit `g` of pulse files and of [`to_g`].
pub const STANDARD_GRAVITY: f64 = 9.80665;
