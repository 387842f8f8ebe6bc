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
//! ∫ (w_y cos - w_x sin) dt, which ends at zero and whose largest magnitude during the crash
//! says how far the direction turned.

use super::error::Result;
use super::record::{zero_offset, OffsetRemoval};
use super::Pulse;

/// A two-axis record along its delta-v's direction.
#[derive(Debug, Clone)]
pub struct TwoAxisRecord {
    /// The direction from x towards y (rad).
    pub angle: f64,
    /// The delta-v of each axis (m/s), the zero offsets removed.
    pub delta_v_forward: f64,
    pub delta_v_lateral: f64,
    /// The largest magnitude of the velocity change across the direction during the record
    /// (m/s).
    pub delta_v_across: f64,
    /// The record along the direction, as read (its zero offset not yet removed).
    pub record: Pulse,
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
    let zeroed = |values: &[f64]| -> Result<Pulse> {
        let removed = zero_offset(times, values, offset).removed;
        Pulse::from_table(times.to_vec(), values.iter().map(|v| v - removed).collect())
    };
    let (x, y) = (zeroed(forward)?, zeroed(lateral)?);
    let (delta_v_forward, delta_v_lateral) = (x.delta_v(), y.delta_v());
    let angle = delta_v_lateral.atan2(delta_v_forward);
    let (cos, sin) = (angle.cos(), angle.sin());
    let along = forward
        .iter()
        .zip(lateral)
        .map(|(wx, wy)| wx * cos + wy * sin)
        .collect();
    let across = |t: f64| y.delta_v_until(t) * cos - x.delta_v_until(t) * sin;
    let delta_v_across = times.iter().fold(0.0_f64, |m, &t| m.max(across(t).abs()));
    Ok(TwoAxisRecord {
        angle,
        delta_v_forward,
        delta_v_lateral,
        delta_v_across,
        record: Pulse::from_table(times.to_vec(), along)?,
    })
}
