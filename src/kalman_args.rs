//! The Kalman design's weights as options (`pipeline`, `oblique`): the process noise on the
//! positions and velocities and the belt displacement's measurement noise.

use occupant_runtime::linear::NoiseWeights;

use crate::option_check::positive;

#[derive(clap::Args, Clone)]
#[group(skip)]
pub struct Args {
    /// Kalman design: process noise intensity on each position state ((m or rad)^2/s).
    #[arg(long, default_value_t = NoiseWeights::default().position)]
    position_noise: f64,
    /// Kalman design: process noise intensity on each velocity state ((m/s or rad/s)^2/s).
    #[arg(long, default_value_t = NoiseWeights::default().velocity)]
    velocity_noise: f64,
    /// Kalman design: standard deviation of the belt-displacement noise per sample (m).
    #[arg(long, default_value_t = NoiseWeights::default().measurement)]
    measurement_noise: f64,
}

impl Args {
    /// The weights, each checked and named by its option.
    pub fn weights(&self) -> Result<NoiseWeights, String> {
        positive(
            "--position-noise",
            self.position_noise,
            f64::MAX,
            "(m or rad)^2/s",
        )?;
        positive(
            "--velocity-noise",
            self.velocity_noise,
            f64::MAX,
            "(m/s or rad/s)^2/s",
        )?;
        // The belt displacement is measured in m and stays below a metre: a noise above that
        // measures nothing.
        positive("--measurement-noise", self.measurement_noise, 1.0, "m")?;
        Ok(NoiseWeights {
            position: self.position_noise,
            velocity: self.velocity_noise,
            measurement: self.measurement_noise,
        })
    }
}
