//! SAE J211 / ISO 6487 channel frequency class (CFC) filters for uniformly sampled signals.
//!
//! The filter is the 4-pole phaseless Butterworth of SAE J211: one 2-pole low-pass section run
//! forward over the samples, then the same section run backward over its output. With sample
//! time T (s):
//!
//! ```text
//! wd = 2 pi CFC c                 (rad/s; c = 2.0775 in SAE J211, 25/12 in ISO 6487)
//! wa = tan(wd T / 2)
//! a0 = wa^2 / (1 + sqrt2 wa + wa^2),  a1 = 2 a0,  a2 = a0
//! b1 = -2 (wa^2 - 1) / (1 + sqrt2 wa + wa^2)
//! b2 = (-1 + sqrt2 wa - wa^2) / (1 + sqrt2 wa + wa^2)
//! y[n] = a0 x[n] + a1 x[n-1] + a2 x[n-2] + b1 y[n-1] + b2 y[n-2]
//! ```
//!
//! The section is the bilinear transform of a 2-pole Butterworth with its corner prewarped to
//! c CFC Hz, so the two passes together have the gain
//! 1 / (1 + (tan(pi f T) / tan(pi c CFC T))^4) at f Hz (-3 dB near 1.667 CFC) and no phase
//! shift. The two standards' constants differ by 0.28 % ([`FilterConstant`]); SAE J211's is
//! the default. Each pass starts in the steady state of its first input sample (the past inputs and
//! outputs equal to it; the section's DC gain is 1), so a signal that begins and ends flat, as a
//! crash pulse at rest does, has no start-up transient. Padding (e.g. ISO 6487's mirroring) is
//! left to the caller.

use std::f64::consts::{PI, SQRT_2};

use super::error::{require, CrashError, Result};
use super::series::{check_series, check_values, uniform_step};

/// The factor between the CFC and the design (prewarping) frequency of the 2-pole section.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash)]
pub enum FilterConstant {
    /// SAE J211-1: 2.0775; the default.
    #[default]
    SaeJ211,
    /// ISO 6487: 25/12 (2.08333...).
    Iso6487,
}

impl FilterConstant {
    /// The factor c: the design frequency is c x CFC.
    pub fn factor(self) -> f64 {
        match self {
            Self::SaeJ211 => 2.0775,
            Self::Iso6487 => 25.0 / 12.0,
        }
    }

    /// Its name in messages and summaries.
    pub fn label(self) -> &'static str {
        match self {
            Self::SaeJ211 => "SAE J211 (2.0775)",
            Self::Iso6487 => "ISO 6487 (25/12)",
        }
    }
}

/// The fewest samples a filter accepts: the 2-pole recursion reaches two samples back.
pub const MIN_FILTER_SAMPLES: usize = 3;

/// The channel frequency classes of SAE J211 / ISO 6487 (the -3 dB frequency is near
/// 1.667 x CFC: 100, 300, 1000, 1650 Hz).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ChannelFrequencyClass {
    /// CFC 60: vehicle structure, belt forces.
    Cfc60,
    /// CFC 180: thoracic spine acceleration, signals integrated to velocity or displacement.
    Cfc180,
    /// CFC 600: chest deflection.
    Cfc600,
    /// CFC 1000: head acceleration.
    Cfc1000,
}

impl ChannelFrequencyClass {
    /// All classes, lowest first.
    pub const ALL: [Self; 4] = [Self::Cfc60, Self::Cfc180, Self::Cfc600, Self::Cfc1000];

    /// The class numbered `cfc` (60, 180, 600 or 1000).
    pub fn from_number(cfc: u32) -> Result<Self> {
        Self::ALL
            .into_iter()
            .find(|class| class.number() == cfc)
            .ok_or(CrashError::InvalidParameter {
                name: "channel frequency class",
                value: f64::from(cfc),
                requirement: "must be 60, 180, 600 or 1000",
            })
    }

    /// The class number CFC (60, 180, 600 or 1000).
    pub fn number(self) -> u32 {
        match self {
            Self::Cfc60 => 60,
            Self::Cfc180 => 180,
            Self::Cfc600 => 600,
            Self::Cfc1000 => 1000,
        }
    }

    /// The design frequency c x CFC (Hz) to which the 2-pole section is prewarped.
    pub fn design_frequency(self, constant: FilterConstant) -> f64 {
        constant.factor() * f64::from(self.number())
    }

    /// The lowest sample rate (Hz, exclusive) the filter can be built for: twice the design
    /// frequency, where wa = tan(wd T / 2) would be infinite.
    pub fn min_sample_rate(self, constant: FilterConstant) -> f64 {
        2.0 * self.design_frequency(constant)
    }
}

/// The coefficients of the 2-pole section, in the recursion of the module documentation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionCoefficients {
    pub a0: f64,
    pub a1: f64,
    pub a2: f64,
    pub b1: f64,
    pub b2: f64,
}

/// A CFC filter for one class and sample time: build once, apply to any number of signals.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CfcFilter {
    class: ChannelFrequencyClass,
    dt: f64,
    c: SectionCoefficients,
}

impl CfcFilter {
    /// The filter of `class` for samples `dt` seconds apart with SAE J211's constant; see
    /// [`with_constant`](Self::with_constant).
    pub fn new(class: ChannelFrequencyClass, dt: f64) -> Result<Self> {
        Self::with_constant(class, dt, FilterConstant::SaeJ211)
    }

    /// The filter of `class` for samples `dt` seconds apart (finite, > 0) with the design
    /// constant `constant`; fails when the sample rate 1/dt does not exceed
    /// [`ChannelFrequencyClass::min_sample_rate`].
    pub fn with_constant(
        class: ChannelFrequencyClass,
        dt: f64,
        constant: FilterConstant,
    ) -> Result<Self> {
        require(
            "sample time",
            dt,
            dt.is_finite() && dt > 0.0,
            "must be finite and > 0 s",
        )?;
        let sample_rate = 1.0 / dt;
        let minimum = class.min_sample_rate(constant);
        if sample_rate <= minimum {
            return Err(CrashError::SampleRateTooLow {
                cfc: class.number(),
                sample_rate,
                minimum,
            });
        }
        let wd = 2.0 * PI * class.design_frequency(constant);
        let wa = (wd * dt / 2.0).tan();
        let den = 1.0 + SQRT_2 * wa + wa * wa;
        let a0 = wa * wa / den;
        let c = SectionCoefficients {
            a0,
            a1: 2.0 * a0,
            a2: a0,
            b1: -2.0 * (wa * wa - 1.0) / den,
            b2: (-1.0 + SQRT_2 * wa - wa * wa) / den,
        };
        Ok(Self { class, dt, c })
    }

    /// The class.
    pub fn class(&self) -> ChannelFrequencyClass {
        self.class
    }

    /// The sample time (s).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The 2-pole section's coefficients.
    pub fn coefficients(&self) -> SectionCoefficients {
        self.c
    }

    /// The filtered samples of `values` (uniformly sampled `dt` apart, any unit; at least
    /// [`MIN_FILTER_SAMPLES`], all finite): the forward pass, then the backward pass.
    pub fn apply(&self, values: &[f64]) -> Result<Vec<f64>> {
        check_values("CFC filter input", values, MIN_FILTER_SAMPLES)?;
        let mut out = values.to_vec();
        self.pass(&mut out);
        out.reverse();
        self.pass(&mut out);
        out.reverse();
        Ok(out)
    }

    /// One pass of the section over `x` in place, from the steady state of `x[0]`.
    fn pass(&self, x: &mut [f64]) {
        let SectionCoefficients { a0, a1, a2, b1, b2 } = self.c;
        let (mut x1, mut x2) = (x[0], x[0]);
        let (mut y1, mut y2) = (x[0], x[0]);
        for v in x.iter_mut() {
            let x0 = *v;
            let y0 = a0 * x0 + a1 * x1 + a2 * x2 + b1 * y1 + b2 * y2;
            (x2, x1) = (x1, x0);
            (y2, y1) = (y1, y0);
            *v = y0;
        }
    }
}

/// Filters `values` sampled at `times` (s) with the CFC `class` and SAE J211's constant; see
/// [`cfc_filter_with`].
pub fn cfc_filter(class: ChannelFrequencyClass, times: &[f64], values: &[f64]) -> Result<Vec<f64>> {
    cfc_filter_with(class, FilterConstant::SaeJ211, times, values)
}

/// Filters `values` sampled at `times` (s) with the CFC `class` and `constant`: checks that
/// the times are finite, strictly increasing and uniform (every step within
/// [`UNIFORM_STEP_TOLERANCE`](super::UNIFORM_STEP_TOLERANCE) of the median step; the mean step
/// becomes the sample time), then applies [`CfcFilter`].
pub fn cfc_filter_with(
    class: ChannelFrequencyClass,
    constant: FilterConstant,
    times: &[f64],
    values: &[f64],
) -> Result<Vec<f64>> {
    check_series("CFC filter input", times, values, MIN_FILTER_SAMPLES)?;
    let dt = uniform_step("CFC filter input", times)?;
    CfcFilter::with_constant(class, dt, constant)?.apply(values)
}
