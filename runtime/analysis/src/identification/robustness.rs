//! Robustness of a fitted design model, which the paper left untested: the design model against
//! the reference model on other crash pulses and other occupant sizes, each scenario the
//! reference's controlled crash replayed open loop on the design model.

use occupant_runtime::{Method, System};

use crate::crash::{
    check_validity, run_crash, CrashSettings, LabelledPulse, Pulse, PulseShape, Restraint,
    Validity, ValidityLimits,
};
use crate::roles;

use super::error::{IdentificationError, Result};
use super::parallel::parallel_map_with_progress;
use super::replay::{compare, crash_responses, Comparison};

/// An occupant size as factors on the 50th percentile male's segment masses and lengths.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OccupantScaling {
    pub name: &'static str,
    /// Factor on every segment mass.
    pub mass: f64,
    /// Factor on lengths; the centroidal inertias scale by mass * length^2. The geometry of the
    /// specs (joint locations, contact and belt points) is not parameterized and stays that of
    /// the 50th percentile.
    pub length: f64,
}

/// The Hybrid III family: 5th percentile female 49.0 kg (the NHTSA segment table in lb, summed),
/// 50th male 78.2 kg, 95th male 101.3 kg (approx.); statures 1.51, 1.75, 1.88 m (approx.).
pub const PERCENTILES: [OccupantScaling; 3] = [
    OccupantScaling {
        name: "5th female",
        mass: 49.0 / 78.2,
        length: 1.51 / 1.75,
    },
    OccupantScaling {
        name: "50th male",
        mass: 1.0,
        length: 1.0,
    },
    OccupantScaling {
        name: "95th male",
        mass: 101.3 / 78.2,
        length: 1.88 / 1.75,
    },
];

/// `system` with its occupant (the bodies of role `occupant`) scaled: the parameters of their
/// masses times `scaling.mass`, those only in their inertias times `mass * length^2`. The
/// restraint's bodies (the actuator, the webbing) keep theirs.
pub fn scale_occupant<'a>(system: &System<'a>, scaling: &OccupantScaling) -> Result<System<'a>> {
    let info = system.info();
    let occupant = roles::occupant(info, "the occupant scaling")?;
    let mut params = system.params().to_vec();
    for &i in occupant.masses {
        params[i] *= scaling.mass;
    }
    for &i in occupant.inertias {
        params[i] *= scaling.mass * scaling.length * scaling.length;
    }
    system
        .clone()
        .with_params(&params)
        .map_err(IdentificationError::Simulation)
}

/// One crash scenario: a pulse and an occupant size.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// How the pulse was named (a file or an analytic shape).
    pub pulse_label: String,
    pub pulse: Pulse,
    pub occupant: OccupantScaling,
}

/// The robustness pulses besides the bundled default: delta-v 10-18 m/s, three shapes.
pub const ROBUSTNESS_PULSES: [PulseShape; 6] = [
    PulseShape::HalfSine {
        delta_v: 10.0,
        duration: 0.08,
    },
    PulseShape::HalfSine {
        delta_v: 15.0,
        duration: 0.1,
    },
    PulseShape::Haversine {
        delta_v: 12.0,
        duration: 0.12,
    },
    PulseShape::Haversine {
        delta_v: 18.0,
        duration: 0.11,
    },
    PulseShape::Trapezoid {
        delta_v: 14.0,
        duration: 0.1,
        rise: 0.015,
        fall: 0.03,
    },
    PulseShape::Trapezoid {
        delta_v: 18.0,
        duration: 0.12,
        rise: 0.02,
        fall: 0.02,
    },
];

/// The robustness scenarios, 21 of them: the bundled default pulse
/// ([`LabelledPulse::bundled_default`]) and the [`ROBUSTNESS_PULSES`], each with the three
/// occupant sizes of [`PERCENTILES`] (pulse by pulse, the sizes in their order).
pub fn robustness_scenarios() -> crate::Result<Vec<Scenario>> {
    let mut pulses = vec![LabelledPulse::bundled_default()?];
    for shape in ROBUSTNESS_PULSES {
        pulses.push(LabelledPulse::of(shape)?);
    }
    Ok(pulses
        .into_iter()
        .flat_map(|p| {
            PERCENTILES.map(|occupant| Scenario {
                pulse_label: p.label.clone(),
                pulse: p.pulse.clone(),
                occupant,
            })
        })
        .collect())
}

/// The design models against the reference in one scenario.
#[derive(Debug, Clone)]
pub struct RobustnessRow {
    pub scenario: Scenario,
    /// Whether the reference crash is within the reference model's range and plausible
    /// ([`ValidityLimits::default`]): the replays are scored against it.
    pub validity: Validity,
    /// Each design model's open-loop comparison (in the order given), or why it failed.
    pub comparisons: Vec<std::result::Result<Comparison, String>>,
}

/// Runs every scenario in parallel (`threads`, 0: one per core): the scaled reference model's
/// controlled crash, then each scaled design model replaying it. A failed design replay is
/// reported in its row; a failed reference crash fails the whole analysis. `progress(done,
/// total)` is called as each scenario is finished.
pub fn robustness(
    reference: &System,
    designs: &[System],
    scenarios: &[Scenario],
    settings: &CrashSettings,
    integrator: &Method,
    threads: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Vec<RobustnessRow>> {
    let run = |scenario: &Scenario| {
        let reference = scale_occupant(reference, &scenario.occupant)?;
        let crash = run_crash(
            &reference,
            &scenario.pulse,
            &Restraint::paper_controller(),
            settings,
        )?;
        let validity = check_validity(&crash, &ValidityLimits::default());
        let data = crash_responses(&crash, &scenario.pulse_label)?;
        let comparisons = designs
            .iter()
            .map(|design| {
                scale_occupant(design, &scenario.occupant)
                    .and_then(|d| compare(&d, &data, settings, integrator.clone()))
                    .map_err(|e| e.to_string())
            })
            .collect();
        Ok(RobustnessRow {
            scenario: scenario.clone(),
            validity,
            comparisons,
        })
    };
    parallel_map_with_progress(scenarios, threads, run, progress)
        .into_iter()
        .collect()
}
