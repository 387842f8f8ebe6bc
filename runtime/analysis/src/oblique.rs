//! Where the planar method holds in oblique crashes: the belt-force controller reading the
//! estimate of an estimator designed on the planar design model, or on the spatial one, in the
//! crash of the spatial reference model, at several pulse angles.
//!
//! At each angle the reference model (the plant) is turned to the angle (its role
//! `pulse_angle`); each design model's estimators (the paper's LTI estimator and the EKF) are
//! designed on it at the same angle when it has the role (the spatial model: a car with a
//! two-axis sensor knows the direction) and along its fixed field otherwise (the planar model:
//! it reads the pulse's forward component, see [`cross_model`](crate::cross_model)). Every loop
//! runs with and without the car's actuator, beside the ideal loop reading the reference's true
//! chest acceleration.

use occupant_runtime::System;

use crate::crash::{
    run_crash, ActuatorLimits, CrashResult, CrashSettings, Restraint, ShoulderBelt,
};
use crate::estimate_in_loop::{
    paper_design, run_case, EstimatorOptions, Estimators, LoopCase, LoopCriteria, LoopFailure,
    Reading,
};
use crate::identification::parallel_map;
use crate::roles::{self, Role};

/// What the controller of one run reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Estimate {
    /// The reference's true chest acceleration: the ideal loop.
    Truth,
    /// The `reading` (LTI or EKF) of the estimator designed on design model `model` (an index
    /// into the compared models).
    Model { model: usize, reading: Reading },
}

/// The criteria of one run of the comparison.
#[derive(Debug, Clone, PartialEq)]
pub struct ObliqueCriteria {
    /// The loop's criteria and validity, as the estimate-in-the-loop comparison's.
    pub criteria: LoopCriteria,
    /// RMS of the chest deceleration the controller read minus the reference's true one over
    /// the run, relative to the true one's largest magnitude (0 for the ideal loop).
    pub estimation_error: f64,
    /// The head's lateral excursion (m, to the left positive) and when (s), where the
    /// reference declares the head's lateral position.
    pub head_lateral: Option<(f64, f64)>,
    /// Where the belt lay across the shoulder, where the reference declares it.
    pub shoulder_belt: Option<ShoulderBelt>,
}

impl ObliqueCriteria {
    /// The criteria of `run`.
    pub fn of(run: &CrashResult) -> Result<Self, LoopFailure> {
        let criteria = LoopCriteria::of(run)?;
        let (read, truth) = (run.controller_reading(), run.chest_deceleration());
        let peak = truth.iter().fold(0.0_f64, |m, z| m.max(z.abs()));
        let squares: f64 = read.iter().zip(&truth).map(|(r, z)| (r - z).powi(2)).sum();
        let rms = (squares / truth.len().max(1) as f64).sqrt();
        Ok(Self {
            criteria,
            estimation_error: if peak > 0.0 { rms / peak } else { f64::NAN },
            head_lateral: run.head_lateral_excursion(),
            shoulder_belt: run.shoulder_belt(),
        })
    }
}

/// One run of the comparison: the angle, what the controller reads, the actuator, and the
/// criteria or why the run failed.
#[derive(Debug, Clone)]
pub struct ObliqueRun {
    /// The pulse's angle (deg, from x towards y).
    pub angle_degrees: f64,
    pub estimate: Estimate,
    pub limits: ActuatorLimits,
    pub outcome: Result<ObliqueCriteria, LoopFailure>,
}

/// `system` turned to `degrees` (its `pulse_angle` role's parameter), or as it is when the
/// model has no such role (a planar model, along its fixed field).
fn at_angle<'a>(system: &System<'a>, degrees: f64) -> crate::Result<System<'a>> {
    let info = system.info();
    match roles::index(info, Role::PulseAngle, "the oblique comparison") {
        Ok(i) => Ok(system
            .clone()
            .with_param(info.parameters[i].name, degrees.to_radians())?),
        Err(_) => Ok(system.clone()),
    }
}

/// The runs of the comparison on `reference` (a model with `pulse_angle`) under `pulse` at
/// each of `angles` (deg): for each, the ideal loop and each of `models`' LTI and EKF loops,
/// without and with the car's actuator, in parallel on `threads` (0: one per core). The
/// estimators are designed as [`paper_design`] designs them (the options' weights, sampled at
/// the crash's output interval). Fails when the reference has no `pulse_angle` or a design
/// fails; a run that fails is reported in its outcome.
pub fn compare_oblique(
    reference: &System,
    models: &[System],
    pulse: &crate::crash::Pulse,
    angles: &[f64],
    settings: &CrashSettings,
    options: &EstimatorOptions,
    threads: usize,
) -> crate::Result<Vec<ObliqueRun>> {
    roles::index(reference.info(), Role::PulseAngle, "the oblique comparison")?;
    let plants: Vec<System> = angles
        .iter()
        .map(|&a| at_angle(reference, a))
        .collect::<crate::Result<_>>()?;
    // Each model at each angle, and its estimator design there.
    let pairs: Vec<(usize, usize)> = (0..angles.len())
        .flat_map(|a| (0..models.len()).map(move |m| (a, m)))
        .collect();
    let systems: Vec<System> = pairs
        .iter()
        .map(|&(a, m)| at_angle(&models[m], angles[a]))
        .collect::<crate::Result<_>>()?;
    let designs = parallel_map(&systems, threads, |system| {
        paper_design(system, settings, options.weights, settings.output_interval)
    })
    .into_iter()
    .collect::<crate::Result<Vec<_>>>()?;
    let mut jobs = Vec::new();
    for a in 0..angles.len() {
        for limits in [ActuatorLimits::NONE, ActuatorLimits::PRODUCTION] {
            jobs.push((a, Estimate::Truth, limits));
            for model in 0..models.len() {
                for reading in [Reading::Lti, Reading::Ekf] {
                    jobs.push((a, Estimate::Model { model, reading }, limits));
                }
            }
        }
    }
    let outcomes = parallel_map(&jobs, threads, |&(a, estimate, limits)| {
        let run = match estimate {
            // The ideal loop reads the plant: no estimator.
            Estimate::Truth => {
                run_crash(&plants[a], pulse, &Restraint::controller(limits), settings)
            }
            Estimate::Model { model, reading } => {
                let pair = a * models.len() + model;
                let estimators = Estimators {
                    system: &systems[pair],
                    design: &designs[pair],
                    settings: &options.estimation,
                };
                let case = LoopCase::Controlled { reading, limits };
                run_case(&plants[a], estimators, pulse, case, settings)
            }
        };
        run.map_err(LoopFailure::from)
            .and_then(|run| ObliqueCriteria::of(&run))
    });
    Ok(jobs
        .into_iter()
        .zip(outcomes)
        .map(|((a, estimate, limits), outcome)| ObliqueRun {
            angle_degrees: angles[a],
            estimate,
            limits,
            outcome,
        })
        .collect())
}
