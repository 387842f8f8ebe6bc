//! Crash responses sampled at common times: what a design model is compared with and fitted to,
//! whether they come from the reference model's crash, another simulator or a sled test.

use std::fmt;

use super::error::{IdentificationError, Result};

/// The signals of one crash, SI units, on one strictly increasing time base.
#[derive(Debug, Clone, PartialEq)]
pub struct Responses {
    /// Where they come from (a file path or a model run), for reports.
    pub source: String,
    /// Sample times (s), strictly increasing.
    pub time: Vec<f64>,
    /// The chest's forward deceleration (m/s^2): minus the inertial forward chest acceleration,
    /// positive in a frontal crash like the vehicle's deceleration.
    pub chest: Vec<f64>,
    /// Belt paid out of the retractor since the first sample (m).
    pub belt_displacement: Vec<f64>,
    /// Belt force at the retractor (N), the input u.
    pub belt_force: Vec<f64>,
    /// Vehicle deceleration (m/s^2), the crash pulse w: positive when the vehicle slows down.
    pub vehicle: Vec<f64>,
}

impl Responses {
    /// The signals in field order with their names, for checks and messages.
    fn signals(&self) -> [(&'static str, &[f64]); 4] {
        [
            ("chest", &self.chest),
            ("belt_displacement", &self.belt_displacement),
            ("belt_force", &self.belt_force),
            ("vehicle", &self.vehicle),
        ]
    }

    /// Checks what every [`Responses`] must satisfy, for ones built in code as for the writer:
    /// at least two samples, every signal as long as `time`, all values finite, times strictly
    /// increasing. Fails with [`IdentificationError::Responses`] naming `source`, the signal and
    /// the sample. (The loader's rejections come with the file's line instead.)
    pub fn check(&self) -> Result<()> {
        let fail = |problem| {
            Err(IdentificationError::Responses {
                what: self.source.clone(),
                problem,
            })
        };
        let n = self.time.len();
        for (signal, values) in self.signals() {
            if values.len() != n {
                return fail(ResponsesProblem::LengthMismatch {
                    signal,
                    len: values.len(),
                    time_len: n,
                });
            }
        }
        if n < 2 {
            return fail(ResponsesProblem::TooFewSamples { found: n });
        }
        for (signal, values) in [("time", &self.time[..])].into_iter().chain(self.signals()) {
            if let Some(index) = values.iter().position(|v| !v.is_finite()) {
                return fail(ResponsesProblem::NonFinite {
                    signal,
                    index,
                    value: values[index],
                });
            }
        }
        if let Some(i) = self.time.windows(2).position(|w| w[1] <= w[0]) {
            return fail(ResponsesProblem::NonIncreasingTime {
                index: i + 1,
                previous: self.time[i],
                time: self.time[i + 1],
            });
        }
        Ok(())
    }
}

/// What is wrong with [`Responses`] held in memory, in [`IdentificationError::Responses`].
/// Indices count samples from 0; times are in s.
#[derive(Debug, Clone, PartialEq)]
pub enum ResponsesProblem {
    /// A signal (named by its field) with another length than `time`.
    LengthMismatch {
        signal: &'static str,
        len: usize,
        time_len: usize,
    },
    /// Fewer than two samples.
    TooFewSamples { found: usize },
    /// A NaN or infinite sample; `signal` is `time` or a field name.
    NonFinite {
        signal: &'static str,
        index: usize,
        value: f64,
    },
    /// A time not greater than the one before it.
    NonIncreasingTime {
        index: usize,
        previous: f64,
        time: f64,
    },
    /// A time step more than [`GAP_FACTOR`](crate::crash::GAP_FACTOR) median steps: the file
    /// [`Responses::write_csv`] would write would not read back, so it refuses.
    Gap {
        index: usize,
        previous: f64,
        time: f64,
        median_step: f64,
    },
}

impl fmt::Display for ResponsesProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::LengthMismatch {
                signal,
                len,
                time_len,
            } => write!(f, "{signal} has {len} samples but time has {time_len}"),
            Self::TooFewSamples { found } => {
                write!(f, "{found} samples; responses need at least 2")
            }
            Self::NonFinite {
                signal,
                index,
                value,
            } => write!(f, "{signal} sample {index} is {value}, not finite"),
            Self::NonIncreasingTime {
                index,
                previous,
                time,
            } => write!(
                f,
                "time sample {index} ({time} s) does not increase past the previous {previous} s"
            ),
            Self::Gap {
                index,
                previous,
                time,
                median_step,
            } => write!(
                f,
                "gap before time sample {index}: the step from {previous} s to {time} s is more \
                 than {} times the median step {median_step} s, which the CSV loader rejects",
                crate::crash::GAP_FACTOR
            ),
        }
    }
}
