//! The selected LTI model in frequency (the paper's Figs. 7 and 8): the Bode diagrams of its
//! four channels, the open loop L = -C(s) G12(s) of the paper's controller with its margins,
//! and the closed loop's eigenvalues.

use nalgebra::Complex;
use occupant_runtime::linear::{
    bode, eigenvalues, frequency_response, integral_closed_loop, integral_loop, integral_loop_gain,
    log_frequencies, loop_margins, LinearModel, LinearResult, LoopMargins,
};

use crate::crash::PAPER_GAIN;

use super::settings::FrequencyGrid;

/// A frequency response as a Bode diagram.
#[derive(Debug, Clone, PartialEq)]
pub struct Bode {
    /// |G| (dB) at each frequency of the grid.
    pub magnitude_db: Vec<f64>,
    /// arg G (deg) at each frequency of the grid.
    pub phase_deg: Vec<f64>,
}

impl Bode {
    fn of(values: &[Complex<f64>]) -> Self {
        let (magnitude_db, phase_deg) = bode(values);
        Self {
            magnitude_db,
            phase_deg,
        }
    }
}

/// One channel G_ij of the LTI model: from input j ([w; u]) to output i ([z; y]).
#[derive(Debug, Clone, PartialEq)]
pub struct Channel {
    /// `G11` (w -> z), `G12` (u -> z), `G21` (w -> y) or `G22` (u -> y).
    pub name: &'static str,
    pub bode: Bode,
}

/// The channels by name, output and input index, in the order of [`FrequencyAnalysis::channels`].
pub const CHANNELS: [(&str, usize, usize); 4] =
    [("G11", 0, 0), ("G12", 0, 1), ("G21", 1, 0), ("G22", 1, 1)];

/// The closed loop of the paper's controller on the LTI model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClosedLoopSpectrum {
    /// Eigenvalues at the origin (within [`ORIGIN_TOLERANCE`] of the largest magnitude): the
    /// integrator's pole, cancelled by the zero of G12 at s = 0 (a static belt force gives no
    /// static chest acceleration).
    pub at_origin: usize,
    /// The largest real part of the other eigenvalues (1/s): negative when the loop is stable
    /// apart from the cancelled integrator.
    pub max_real_part: f64,
}

/// An eigenvalue is at the origin within this fraction of the largest eigenvalue's magnitude.
pub const ORIGIN_TOLERANCE: f64 = 1e-9;

/// The frequency analysis of the selected model.
#[derive(Debug, Clone, PartialEq)]
pub struct FrequencyAnalysis {
    /// The grid (Hz).
    pub frequencies: Vec<f64>,
    /// G11, G12, G21, G22 ([`CHANNELS`]).
    pub channels: Vec<Channel>,
    /// The open loop L = -C(s) G12(s), C(s) = [`PAPER_GAIN`] / s.
    pub open_loop: Bode,
    /// Its crossover and margins, refined between the grid's points.
    pub margins: LoopMargins,
    pub closed_loop: ClosedLoopSpectrum,
}

/// The frequency analysis of `model` on `grid`.
pub fn frequency_analysis(
    model: &LinearModel,
    grid: &FrequencyGrid,
) -> LinearResult<FrequencyAnalysis> {
    let f = log_frequencies(grid.from, grid.to, grid.count);
    let response = frequency_response(&model.a, &model.b(), &model.c(), &model.d(), &f)?;
    let channels = CHANNELS
        .iter()
        .map(|&(name, output, input)| Channel {
            name,
            bode: Bode::of(&response.channel(output, input)),
        })
        .collect();
    // The open loop on the grid from the G12 channel already computed; the margins' refinement
    // evaluates it between grid points.
    let open: Vec<_> = response
        .channel(0, 1)
        .iter()
        .zip(&f)
        .map(|(&g, &f)| integral_loop(g, PAPER_GAIN, f))
        .collect();
    let gain = |f: f64| integral_loop_gain(model, PAPER_GAIN, f).unwrap_or(f64::NAN.into());
    let margins = loop_margins(gain, &f);
    let values = eigenvalues("closed loop", &integral_closed_loop(model, PAPER_GAIN))?;
    let origin = ORIGIN_TOLERANCE * values.iter().map(|l| l.norm()).fold(0.0, f64::max);
    let closed_loop = ClosedLoopSpectrum {
        at_origin: values.iter().filter(|l| l.norm() <= origin).count(),
        max_real_part: values
            .iter()
            .filter(|l| l.norm() > origin)
            .map(|l| l.re)
            .fold(f64::NEG_INFINITY, f64::max),
    };
    Ok(FrequencyAnalysis {
        frequencies: f,
        channels,
        open_loop: Bode::of(&open),
        margins,
        closed_loop,
    })
}
