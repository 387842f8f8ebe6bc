//! A two-axis record (the vehicle's forward and lateral accelerations, as an oblique crash
//! test measures them) as the one pulse a model with `pulse_angle` is driven by: a fixed
//! direction and the deceleration along it.
//!
//! In the model's axes (x forward, y left) the occupant is thrown, relative to the vehicle,
//! along (w_x, w_y): w_x the vehicle's forward deceleration and w_y its acceleration to the
//! right (SAE J211's y acceleration, as recorded). The direction is that of the record's
//! delta-v, angle = atan2(Δv_y, Δv_x) from x towards y, each axis's zero offset removed as
//! [`condition`](super::condition) removes it; the pulse is the record along it,
//! w = w_x cos(angle) + w_y sin(angle), which [`condition`](super::condition) then conditions
//! as any record. What the fixed direction leaves out is the velocity change across it,
//! ∫ (w_y cos - w_x sin) dt (of the axes after CFC 180, SAE J211's class for integration), which
//! ends at zero and whose largest magnitude during the crash says how far the direction turned.
//! Past [`TURN_LIMIT`] of the delta-v the record is flagged: a vehicle that yawed or spun (NHTSA
//! 07292's bullet car is thrown at +20 deg in its first 60 ms and ends at -20 deg) is not one
//! direction, and a crash driven along one is not a result to act on.

use super::error::Result;
use super::record::{zero_offset, OffsetRemoval};
use super::validity::{Flag, Validity};
use super::{cfc_filter, ChannelFrequencyClass, Pulse};

/// The largest velocity change across a two-axis record's fixed direction, as a fraction of its
/// delta-v, before the record is flagged: 0.25, a turn of about 14 deg (engineering value; a
/// record at one direction has none).
pub const TURN_LIMIT: f64 = 0.25;

/// A two-axis record along its delta-v's direction.
#[derive(Debug, Clone)]
pub struct TwoAxisRecord {
    /// The direction from x towards y (rad).
    pub angle: f64,
    /// The delta-v of each axis (m/s), the zero offsets removed.
    pub delta_v_forward: f64,
    pub delta_v_lateral: f64,
    /// The largest magnitude of the velocity change across the direction during the record,
    /// from the axes after CFC 180 (m/s).
    pub delta_v_across: f64,
    /// The record along the direction, as read (its zero offset not yet removed).
    pub record: Pulse,
    /// Flagged when the velocity change across the direction passes [`TURN_LIMIT`] of the
    /// delta-v.
    pub validity: Validity,
}

/// The two-axis record of `forward` (the vehicle's forward deceleration, m/s^2) and `lateral`
/// (its acceleration to the right, m/s^2) at `times` (s), with the zero offsets `offset` says.
/// Fails as [`Pulse::from_table`] does on the times or values.
pub fn along_delta_v(
    times: &[f64],
    forward: &[f64],
    lateral: &[f64],
    offset: OffsetRemoval,
) -> Result<TwoAxisRecord> {
    // Each axis with its offset removed, and the same after CFC 180 (SAE J211's class for
    // integrating a vehicle's acceleration) for the velocity change across the direction: the
    // raw channels' ringing would count as turning. A record the filter cannot take (not
    // uniform, too short) is used as it is. The filtered axis is kept as its velocity change at
    // every row.
    let zeroed = |values: &[f64]| -> Result<(Pulse, Vec<f64>)> {
        let removed = zero_offset(times, values, offset).removed;
        let values: Vec<f64> = values.iter().map(|v| v - removed).collect();
        let smooth = cfc_filter(ChannelFrequencyClass::Cfc180, times, &values)
            .unwrap_or_else(|_| values.clone());
        let smooth = Pulse::from_table(times.to_vec(), smooth)?
            .delta_v_at_rows()
            .expect("a table has rows");
        Ok((Pulse::from_table(times.to_vec(), values)?, smooth))
    };
    let ((x, x_smooth), (y, y_smooth)) = (zeroed(forward)?, zeroed(lateral)?);
    let (delta_v_forward, delta_v_lateral) = (x.delta_v(), y.delta_v());
    let angle = delta_v_lateral.atan2(delta_v_forward);
    let (cos, sin) = (angle.cos(), angle.sin());
    let along = forward
        .iter()
        .zip(lateral)
        .map(|(wx, wy)| wx * cos + wy * sin)
        .collect();
    let across: Vec<f64> = y_smooth
        .iter()
        .zip(&x_smooth)
        .map(|(vy, vx)| vy * cos - vx * sin)
        .collect();
    let (extreme, extreme_time) =
        across
            .iter()
            .zip(times)
            .fold((0.0_f64, times[0]), |(m, tm), (&a, &t)| {
                if a.abs() > m.abs() {
                    (a, t)
                } else {
                    (m, tm)
                }
            });
    let bound = TURN_LIMIT * delta_v_forward.hypot(delta_v_lateral);
    let first = across.iter().position(|a| a.abs() > bound);
    let flags = first
        .map(|i| Flag {
            quantity: "the record's velocity change across its direction".to_owned(),
            time: times[i],
            value: across[i],
            bound: bound.copysign(across[i]),
            unit: "m/s",
            extreme,
            extreme_time,
            after_window: false,
            meaning: "the record turned: the vehicle yawed or spun, and a pulse held in one \
                      direction misrepresents it",
        })
        .into_iter()
        .collect();
    Ok(TwoAxisRecord {
        angle,
        delta_v_forward,
        delta_v_lateral,
        delta_v_across: extreme.abs(),
        record: Pulse::from_table(times.to_vec(), along)?,
        validity: Validity { flags },
    })
}
