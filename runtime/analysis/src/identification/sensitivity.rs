//! The sensitivity analysis of van der Laan et al. (section III-A): every parameter perturbed
//! and every force element switched off in turn, each run open loop on the same inputs, and the
//! relative change of the two responses compared with a threshold (10 %: elements above it are
//! kept in the design model).

use occupant_generated::ElementKind;
use occupant_runtime::System;

use super::error::{IdentificationError, Result};
use super::experiment::{relative_rms, run, Experiment, ResponsePair};
use super::parallel::parallel_map_with_progress;

/// How the analysis perturbs and what it flags.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensitivitySettings {
    /// Relative perturbation of each parameter: p -> p (1 + perturbation).
    pub perturbation: f64,
    /// A change of either response above this fraction flags the variation.
    pub threshold: f64,
    /// Threads (0: one per core).
    pub threads: usize,
}

impl Default for SensitivitySettings {
    /// `perturbation` 0.2 (+20 % on each parameter), `threshold` 0.1 (the paper's 10 %),
    /// `threads` 0 (one per core).
    fn default() -> Self {
        Self {
            perturbation: 0.2,
            threshold: 0.1,
            threads: 0,
        }
    }
}

/// One variation of the nominal model.
#[derive(Debug, Clone, PartialEq)]
pub enum Variation {
    /// Parameter `index` multiplied by `factor`.
    Parameter { index: usize, factor: f64 },
    /// Element `index` of [`ModelInfo::elements`](occupant_generated::ModelInfo) switched off:
    /// the parameters of its force law set to zero.
    ElementOff { index: usize },
}

/// The outcome of one variation.
#[derive(Debug, Clone, PartialEq)]
pub struct SensitivityRow {
    pub variation: Variation,
    /// What was varied: a parameter name, or an element name with its kind.
    pub label: String,
    /// RMS change of each response relative to the nominal response's peak; `None` when the
    /// run failed.
    pub change: Option<[f64; 2]>,
    /// Why the run failed (diverged, say): such a variation counts as flagged.
    pub failure: Option<String>,
    /// A change above the threshold, or a failure.
    pub flagged: bool,
}

/// The whole analysis: the nominal responses and one row per parameter, then per element.
#[derive(Debug, Clone, PartialEq)]
pub struct Sensitivity {
    pub nominal: ResponsePair,
    pub rows: Vec<SensitivityRow>,
    pub settings: SensitivitySettings,
}

/// Runs the analysis of `system`. `experiment` builds the open-loop run of a (varied) system:
/// e.g. settles it and drives it by a reference run's inputs. Parameters whose default is zero
/// are not perturbed (a relative change leaves them), and elements without parameters cannot
/// be switched off; neither gets a row. Fails when the nominal run fails. `progress(done,
/// total)` is called as each variation is finished.
pub fn sensitivity(
    system: &System,
    experiment: impl Fn(&System) -> Result<Experiment> + Sync,
    settings: &SensitivitySettings,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Sensitivity> {
    for (name, value) in [
        ("perturbation", settings.perturbation),
        ("threshold", settings.threshold),
    ] {
        if !(value.is_finite() && value > 0.0) {
            return Err(IdentificationError::InvalidSetting {
                name: format!("sensitivity {name}"),
                requirement: format!("must be finite and > 0, got {value}"),
            });
        }
    }
    let info = system.info();
    let nominal = run(system, &experiment(system)?)?;
    let mut variations: Vec<(Variation, String)> = Vec::new();
    for (index, p) in info.parameters.iter().enumerate() {
        if system.params()[index] != 0.0 {
            let factor = 1.0 + settings.perturbation;
            variations.push((Variation::Parameter { index, factor }, p.name.to_owned()));
        }
    }
    for (index, e) in info.elements.iter().enumerate() {
        if !e.parameters.is_empty() {
            let label = format!("{} ({} off)", e.name, kind_name(e.kind));
            variations.push((Variation::ElementOff { index }, label));
        }
    }
    let run_one = |(variation, label): &(Variation, String)| {
        let outcome = varied(system, variation).and_then(|varied| {
            let responses = run(&varied, &experiment(&varied)?)?;
            Ok([0, 1].map(|k| relative_rms(&responses[k], &nominal[k])))
        });
        let (change, failure) = match outcome {
            Ok(change) => (Some(change), None),
            Err(e) => (None, Some(e.to_string())),
        };
        SensitivityRow {
            flagged: change.is_none_or(|c| c.iter().any(|&x| x.is_nan() || x > settings.threshold)),
            variation: variation.clone(),
            label: label.clone(),
            change,
            failure,
        }
    };
    let rows = parallel_map_with_progress(&variations, settings.threads, run_one, progress);
    Ok(Sensitivity {
        nominal,
        rows,
        settings: *settings,
    })
}

/// `system` with `variation` applied.
fn varied<'a>(system: &System<'a>, variation: &Variation) -> Result<System<'a>> {
    let info = system.info();
    let mut params = system.params().to_vec();
    match *variation {
        Variation::Parameter { index, factor } => params[index] *= factor,
        Variation::ElementOff { index } => {
            for &p in info.elements[index].parameters {
                params[p] = 0.0;
            }
        }
    }
    system
        .clone()
        .with_params(&params)
        .map_err(IdentificationError::Simulation)
}

/// The element kind in words, for labels.
pub fn kind_name(kind: ElementKind) -> &'static str {
    match kind {
        ElementKind::JointSpring => "joint spring",
        ElementKind::Spring => "spring",
        ElementKind::Contact => "contact",
        ElementKind::ContactFriction => "contact friction",
        ElementKind::Belt => "belt elasticity",
        ElementKind::Pulley => "pulley friction",
    }
}
