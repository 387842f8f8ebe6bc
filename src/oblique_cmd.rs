//! `occupant oblique`: the planar and the spatial design models' estimators and controllers in
//! the spatial reference model's crash at several pulse angles (where the planar method is
//! enough, and where it is not): a table, a CSV and a figure.

use std::fmt::Write as _;
use std::path::PathBuf;

use occupant_analysis::crash::{ActuatorLimits, CrashSettings, RecordOptions, Validity};
use occupant_analysis::estimate_in_loop::{EstimatorOptions, Reading};
use occupant_analysis::oblique::{compare_oblique, Estimate, ObliqueRun};
use occupant_analysis::roles::{self, Role};

use crate::figures::{self, Curve, Panel, XScale};
use crate::output_dir::Outputs;

#[derive(clap::Args, Clone)]
pub struct Args {
    /// The plant: a spatial reference model with roles.pulse_angle.
    #[arg(long, default_value = "reference_3d")]
    reference_model: String,
    /// The design models whose estimators and controllers are compared, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "design,design_3d")]
    models: Vec<String>,
    /// A parameter file for one of the models, MODEL=FILE (repeatable; e.g. what `fit
    /// --model MODEL --reference-model reference_3d` wrote): its estimators are designed on the
    /// model with those values.
    #[arg(long = "params-file", value_name = "MODEL=FILE")]
    params_files: Vec<String>,
    /// The pulse angles (deg, from x towards y), comma-separated.
    #[arg(
        long,
        value_delimiter = ',',
        allow_hyphen_values = true,
        default_value = "0,15,30"
    )]
    angles: Vec<f64>,
    #[command(flatten)]
    kalman: crate::kalman_args::Args,
    /// The crash pulse (as `crash --pulse` takes it), along each angle.
    #[arg(long, default_value = occupant_analysis::crash::BUNDLED_DEFAULT_PATH)]
    pulse: PathBuf,
    /// Output directory.
    #[arg(long, default_value = "out")]
    out: PathBuf,
    /// Threads (0: one per core).
    #[arg(long, default_value_t = 0)]
    threads: usize,
    /// Exit 0 even when a run is flagged (outside the reference model's range or implausible;
    /// the flags are still printed and reported); without it such a run exits with status 3
    /// after writing its files.
    #[arg(long)]
    allow_invalid: bool,
}

/// The figure needs two angles at least.
const FIGURE: &str = "fig_oblique.svg";

pub fn run(args: &Args) -> Result<crate::crash_cmd::Status, String> {
    let start = std::time::Instant::now();
    if args.angles.is_empty() || args.models.is_empty() {
        return Err("--angles and --models: give at least one of each".to_owned());
    }
    for &a in &args.angles {
        if !a.is_finite() {
            return Err(format!(
                "--angles {a}: each angle must be a finite number of degrees"
            ));
        }
    }
    let mut angles = args.angles.clone();
    angles.sort_by(f64::total_cmp);
    angles.dedup();
    let drawn = angles.len() > 1;
    let files: &[&str] = if drawn {
        &["oblique.md", "oblique.csv", FIGURE]
    } else {
        &["oblique.md", "oblique.csv"]
    };
    let out = Outputs::new("--out", &args.out, files)?;
    let reference = crate::parameter_file::system(&args.reference_model, None, &[])?;
    let mut files: Vec<(&str, PathBuf)> = Vec::new();
    for given in &args.params_files {
        let (model, file) = given
            .split_once('=')
            .ok_or_else(|| format!("--params-file {given}: give MODEL=FILE"))?;
        if !args.models.iter().any(|m| m == model) {
            return Err(format!(
                "--params-file {given}: model '{model}' is not one of --models ({})",
                args.models.join(", ")
            ));
        }
        if files.iter().any(|(m, _)| *m == model) {
            return Err(format!(
                "--params-file {given}: a second file for model '{model}'"
            ));
        }
        files.push((model, PathBuf::from(file)));
    }
    let file_of = |model: &str| {
        files
            .iter()
            .find(|(m, _)| *m == model)
            .map(|(_, f)| f.as_path())
    };
    let models = args
        .models
        .iter()
        .map(|m| crate::parameter_file::system(m, file_of(m), &[]))
        .collect::<Result<Vec<_>, _>>()?;
    // Each angle within the bounds of the reference's pulse angle, and of each model's that
    // has one.
    for &a in &angles {
        let turned = |system: &occupant_runtime::System<'static>| {
            crate::pulse_angle::apply(system.clone(), Some(a), &[])
                .map(|_| ())
                .map_err(|e| format!("--angles {a}: model {}: {e}", system.info().name))
        };
        turned(&reference)?;
        for model in &models {
            if roles::index(model.info(), Role::PulseAngle, "").is_ok() {
                turned(model)?;
            }
        }
    }
    let estimators = EstimatorOptions {
        weights: args.kalman.weights()?,
        ..EstimatorOptions::default()
    };
    let pulse = crate::crash_cmd::load_pulse(&args.pulse, &RecordOptions::default())?.pulse;
    let settings = CrashSettings::default();
    let runs = compare_oblique(
        &reference,
        &models,
        &pulse,
        &angles,
        &settings,
        &estimators,
        args.threads,
    )
    .map_err(|e| e.to_string())?;

    // What the controller reads, and its actuator.
    let label = |run: &ObliqueRun| -> (String, &'static str) {
        let estimate = match run.estimate {
            Estimate::Truth => "ideal (true a_chest)".to_owned(),
            Estimate::Model { model, reading } => {
                format!("{} of {}", reading.label(), args.models[model])
            }
        };
        let actuator = if run.limits == ActuatorLimits::NONE {
            "no limits"
        } else {
            "car actuator"
        };
        (estimate, actuator)
    };
    let mut csv = String::from(
        "angle [deg],controller reads,actuator,estimation error [%],peak a_chest [g],a3ms [g],chest excursion [m],head lateral excursion [m],peak belt force [N],belt across the shoulder min [m],max [m],off the shoulder at [ms],flagged\n",
    );
    let mut table = String::new();
    let e = |e: std::fmt::Error| e.to_string();
    let mut labels = Vec::with_capacity(runs.len());
    for run in &runs {
        let (estimate, actuator) = label(run);
        match &run.outcome {
            Ok(c) => {
                let flag = if c.criteria.validity.is_valid() {
                    ""
                } else {
                    " †"
                };
                let head = c.head_lateral.map_or(f64::NAN, |(y, _)| y);
                let (least, most, off) = c
                    .shoulder_belt
                    .map_or((f64::NAN, f64::NAN, None), |b| (b.least, b.most, b.off));
                let off_text = off.map_or("stays".to_owned(), |t| format!("{:.1} ms", 1e3 * t));
                writeln!(
                    csv,
                    "{},{estimate},{actuator},{:.2},{:.2},{:.2},{:.4},{:.4},{:.0},{:.4},{:.4},{},{}",
                    run.angle_degrees,
                    100.0 * c.estimation_error,
                    c.criteria.peak,
                    c.criteria.a3ms,
                    c.criteria.excursion,
                    head,
                    c.criteria.peak_belt_force,
                    least,
                    most,
                    off.map_or(String::new(), |t| format!("{:.1}", 1e3 * t)),
                    if flag.is_empty() { "no" } else { "yes" },
                )
                .map_err(e)?;
                writeln!(
                    table,
                    "| {:+.0} | {estimate} | {actuator} | {:.1} | {:.1}{flag} | {:.3}{flag} | {:+.3}{flag} | {:.0}{flag} | {:+.3} / {:+.3}: {off_text} |",
                    run.angle_degrees,
                    100.0 * c.estimation_error,
                    c.criteria.peak,
                    c.criteria.excursion,
                    head,
                    c.criteria.peak_belt_force,
                    least,
                    most,
                )
                .map_err(e)?;
            }
            Err(failure) => {
                writeln!(
                    csv,
                    "{},{estimate},{actuator},,,,,,,,,,failed: {}",
                    run.angle_degrees,
                    failure.message.replace(',', ";")
                )
                .map_err(e)?;
                writeln!(
                    table,
                    "| {:+.0} | {estimate} | {actuator} | failed: {} | | | | | |",
                    run.angle_degrees,
                    short(&failure.message),
                )
                .map_err(e)?;
            }
        }
        labels.push(format!(
            "{:+.0} deg, {estimate}, {actuator}",
            run.angle_degrees
        ));
    }
    let validities: Vec<(&str, &Validity)> = labels
        .iter()
        .zip(&runs)
        .filter_map(|(l, r)| {
            r.outcome
                .as_ref()
                .ok()
                .map(|c| (l.as_str(), &c.criteria.validity))
        })
        .collect();
    let flagged = runs.iter().any(|r| match &r.outcome {
        Ok(c) => !c.criteria.validity.is_valid(),
        Err(_) => true,
    });
    let summary = format!(
        "# The planar and the spatial method in oblique crashes\n\n\
         The `{reference}` model's crash under the pulse `{pulse}` along each angle, the \
         paper's controller C(s) = 5e5/s reading the reference's true chest acceleration (the \
         ideal loop) or the estimate of the LTI estimator or the EKF designed on each design \
         model ({models}), sampled at {rate:.0} kHz from the measured belt displacement (Kalman weights: position \
         {wp:e}, velocity {wv:e}, measurement {wm:e} m), without \
         and with the car's actuator{fitted}. A design model with roles.pulse_angle is designed at the \
         angle; one without reads the pulse's forward component w cos(angle). Estimation error: \
         RMS of the chest deceleration the controller read minus the reference's true one over \
         the run, in % of the true one's largest magnitude. Peak a_chest: the CFC 180 resultant \
         of the reference's three chest axes (SAE J211). Head lateral excursion: the largest \
         sideways move of the head from its start, to the left positive. Belt across the \
         shoulder: the least and largest position of roles.shoulder_belt and whether it stayed \
         on the shoulder. † marks a flagged run (\"Validity\", below); a failed run's whole \
         message is in `oblique.csv`. {n} runs in parallel, {secs:.1} s.\n\n\
         | angle [deg] | controller reads | actuator | estimation error [%] | peak a_chest [g] | chest excursion [m] | head lateral excursion [m] | peak belt force [N] | belt across the shoulder [m] |\n\
         |---|---|---|---|---|---|---|---|---|\n{table}{validity}",
        reference = args.reference_model,
        pulse = args.pulse.display(),
        models = args.models.join(", "),
        fitted = if files.is_empty() {
            ", every model with its spec's values".to_owned()
        } else {
            let list: Vec<String> = files
                .iter()
                .map(|(m, f)| format!("`{m}` with `{}`", f.display()))
                .collect();
            format!(" ({})", list.join(", "))
        },
        rate = 1e-3 / settings.output_interval,
        wp = estimators.weights.position,
        wv = estimators.weights.velocity,
        wm = estimators.weights.measurement,
        n = runs.len(),
        secs = start.elapsed().as_secs_f64(),
        validity = crate::crash_cmd::validity_section(&validities, args.allow_invalid),
    );
    out.text("oblique.md", &summary)?;
    out.text("oblique.csv", &csv)?;
    crate::console::print(&summary)?;
    if drawn {
        figure(&out, args, &runs)?;
    }
    out.commit()?;
    Ok(crate::crash_cmd::Status::of(flagged, args.allow_invalid))
}

/// A failure's message up to its details (the state, which the CSV keeps).
fn short(message: &str) -> &str {
    message.split(" (").next().unwrap_or(message)
}

/// The EKF loops and the ideal loop with the car's actuator against the angle: the estimation
/// error, the peak chest and the head's lateral excursion.
fn figure(out: &Outputs, args: &Args, runs: &[ObliqueRun]) -> Result<(), String> {
    let car = |r: &&ObliqueRun| r.limits == ActuatorLimits::PRODUCTION;
    let mut series: Vec<(String, Estimate)> = vec![("ideal".to_owned(), Estimate::Truth)];
    for (model, name) in args.models.iter().enumerate() {
        series.push((
            format!("EKF of {name}"),
            Estimate::Model {
                model,
                reading: Reading::Ekf,
            },
        ));
    }
    let columns: Vec<(String, Vec<f64>, [Vec<f64>; 3])> = series
        .into_iter()
        .map(|(label, estimate)| {
            let mut angles = Vec::new();
            let mut values = [Vec::new(), Vec::new(), Vec::new()];
            for run in runs.iter().filter(car).filter(|r| r.estimate == estimate) {
                if let Ok(c) = &run.outcome {
                    angles.push(run.angle_degrees);
                    values[0].push(100.0 * c.estimation_error);
                    values[1].push(c.criteria.peak);
                    values[2].push(c.head_lateral.map_or(f64::NAN, |(y, _)| y));
                }
            }
            (label, angles, values)
        })
        .collect();
    let panels: Vec<Panel> = [
        "estimation error [%]",
        "peak a_chest [g]",
        "head lateral excursion [m]",
    ]
    .iter()
    .enumerate()
    .map(|(k, y_label)| Panel {
        y_label,
        curves: columns
            .iter()
            .map(|(label, x, values)| Curve {
                label,
                x,
                y: &values[k],
                dashed: label == "ideal",
            })
            .collect(),
    })
    .collect();
    figures::write(
        out,
        FIGURE,
        &format!(
            "{}: the controller on the estimate, car actuator",
            args.reference_model
        ),
        "pulse angle [deg]",
        XScale::Linear,
        &panels,
    )
}
