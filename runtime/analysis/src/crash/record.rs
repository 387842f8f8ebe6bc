//! Measured records as a lab delivers them, made into the pulse the crash is driven by: the
//! pre-trigger's zero offset removed, the sign checked (or flipped on request) and the CFC 60
//! filter applied.
//!
//! - **Zero offset** (SAE J211-1 and ISO 6487 practice: a transducer's output before the event
//!   is its zero): when the record has at least [`MIN_PRE_TRIGGER_SAMPLES`] rows before t = 0
//!   (the trigger of the lab's time base), their mean is the offset; it is subtracted from every
//!   row ([`OffsetRemoval::PreTrigger`], the default) or only reported
//!   ([`OffsetRemoval::Keep`]).
//! - **Sign**: a pulse is the vehicle's deceleration, positive while it slows down. A record of
//!   the vehicle's x acceleration in the SAE J211 frame (x forward) is negative in a frontal
//!   crash; its delta-v is then negative and it is refused with how to flip it
//!   ([`PulseSign::Flipped`], the CLI's `--pulse-sign flip`), never taken as a vehicle that
//!   speeds up.
//! - **Filter**: SAE J211 asks CFC 60 for a vehicle acceleration used as a collision
//!   simulation's input ([`PulseFilter::Cfc60`], the default); [`PulseFilter::None`] drives the
//!   occupant with the record as it is (the lab's own prefilter only). The crash window and the
//!   reference a_ref come from the CFC 60 pulse either way.

use super::error::{CrashError, Result};
use super::{FilterConstant, Pulse};

/// The fewest rows before t = 0 from which a zero offset is taken.
pub const MIN_PRE_TRIGGER_SAMPLES: usize = 10;

/// Whether the pre-trigger's mean is removed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum OffsetRemoval {
    /// Subtract the mean of the rows before t = 0 (when there are enough of them); the
    /// default.
    #[default]
    PreTrigger,
    /// Report it only.
    Keep,
}

/// The sign of the record's values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PulseSign {
    /// As recorded: a deceleration, positive while the vehicle slows down; the default.
    #[default]
    AsRecorded,
    /// Negated: the record is the vehicle's x acceleration (SAE J211 sign).
    Flipped,
}

/// What drives the occupant.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PulseFilter {
    /// The record after CFC 60; the default.
    #[default]
    Cfc60,
    /// The record as it is.
    None,
}

impl PulseFilter {
    /// For messages: `CFC 60` or `none`.
    pub fn label(self) -> &'static str {
        match self {
            Self::Cfc60 => "CFC 60",
            Self::None => "none (as recorded)",
        }
    }
}

/// How a record is conditioned. The default is SAE J211 / ISO 6487 practice, what `crash`
/// does with a pulse file unless told otherwise: the pre-trigger mean removed
/// ([`OffsetRemoval::PreTrigger`]), the values as recorded ([`PulseSign::AsRecorded`]), the
/// occupant driven by the record after CFC 60 ([`PulseFilter::Cfc60`]) with SAE J211's filter
/// constant 2.0775 ([`FilterConstant::SaeJ211`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RecordOptions {
    pub offset: OffsetRemoval,
    pub sign: PulseSign,
    pub filter: PulseFilter,
    /// The CFC filter's design constant.
    pub constant: FilterConstant,
}

/// What conditioning found and did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RecordReport {
    /// Rows before t = 0.
    pub pre_trigger_samples: usize,
    /// Their mean (m/s^2, after the sign), when there were at least
    /// [`MIN_PRE_TRIGGER_SAMPLES`].
    pub pre_trigger_mean: Option<f64>,
    /// The offset subtracted from every row (m/s^2; 0 when kept or unknown).
    pub offset_removed: f64,
    /// Whether the pre-trigger's mean was removed (false when kept or too few rows).
    pub removed: bool,
    /// Whether the values were negated.
    pub flipped: bool,
    /// The filter of the pulse that drives the occupant.
    pub filter: PulseFilter,
    /// Delta-v (m/s) of the record as read, and of the pulse that drives the occupant.
    pub delta_v_as_read: f64,
    pub delta_v: f64,
}

/// A record's zero offset: the rows before t = 0, their mean when there are at least
/// [`MIN_PRE_TRIGGER_SAMPLES`], and what `offset` removes (0 when kept or unknown).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZeroOffset {
    pub samples: usize,
    pub mean: Option<f64>,
    pub removed: f64,
}

/// The zero offset of `values` at `times` (s); see the module documentation.
pub fn zero_offset(times: &[f64], values: &[f64], offset: OffsetRemoval) -> ZeroOffset {
    let pre: Vec<f64> = times
        .iter()
        .zip(values)
        .filter(|(t, _)| **t < 0.0)
        .map(|(_, w)| *w)
        .collect();
    let mean =
        (pre.len() >= MIN_PRE_TRIGGER_SAMPLES).then(|| pre.iter().sum::<f64>() / pre.len() as f64);
    let removed = match offset {
        OffsetRemoval::PreTrigger => mean.unwrap_or(0.0),
        OffsetRemoval::Keep => 0.0,
    };
    ZeroOffset {
        samples: pre.len(),
        mean,
        removed,
    }
}

/// The pulse that drives the occupant from `record` (a table; an analytic shape is returned
/// as it is, with no report), conditioned as `options` say; see the module documentation.
/// Fails when the vehicle speeds up (a negative delta-v after the sign), naming the file and
/// what to do.
pub fn condition(record: &Pulse, options: &RecordOptions) -> Result<(Pulse, Option<RecordReport>)> {
    let Some((times, values)) = record.table() else {
        return Ok((record.clone(), None));
    };
    let sign = match options.sign {
        PulseSign::AsRecorded => 1.0,
        PulseSign::Flipped => -1.0,
    };
    let signed: Vec<f64> = values.iter().map(|w| sign * w).collect();
    let ZeroOffset {
        samples,
        mean: pre_trigger_mean,
        removed: offset_removed,
    } = zero_offset(times, &signed, options.offset);
    let zeroed: Vec<f64> = values.iter().map(|w| sign * w - offset_removed).collect();
    let zeroed = record
        .with_values(zeroed, false)
        .expect("a table with as many values as rows");
    let delta_v = zeroed.delta_v();
    if delta_v < 0.0 {
        return Err(CrashError::VehicleSpeedsUp {
            path: record.path().map(ToOwned::to_owned),
            delta_v,
            flipped: options.sign == PulseSign::Flipped,
        });
    }
    let pulse = match options.filter {
        PulseFilter::Cfc60 => zeroed.cfc60(options.constant),
        PulseFilter::None => zeroed,
    };
    let report = RecordReport {
        pre_trigger_samples: samples,
        pre_trigger_mean,
        offset_removed,
        removed: pre_trigger_mean.is_some() && options.offset == OffsetRemoval::PreTrigger,
        flipped: options.sign == PulseSign::Flipped,
        filter: options.filter,
        delta_v_as_read: record.delta_v(),
        delta_v: pulse.delta_v(),
    };
    Ok((pulse, Some(report)))
}
