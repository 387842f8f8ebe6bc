//! `occupant fit`: the design model's uncertain parameters identified on reference responses
//! (section III-C of the paper), open loop on the reference's belt force and pulse, from many
//! starts over the bounds: RMS before and after (over the crash, its first 25 ms and 10 ms
//! windows), the fitted values with their claimed tolerance, the spread of the local optima,
//! which parameters the data determine, a figure like the paper's Fig. 6 and a parameter file
//! that the other commands accept (`--params-file`).

use std::fmt::Write as _;
use std::path::PathBuf;

use occupant_analysis::identification::{
    compared_responses, departure_time, fit, uncertain_parameters, window_relative_rms, Fit,
    FitSettings, LmSettings, LocalOptimum, Progress, Stage, IDENTIFIABILITY_COST_RISE,
};

use occupant_generated::ModelInfo;

use crate::figures::{self, Curve, Panel, XScale};
use crate::output_dir::Outputs;
use crate::progress;
use crate::reference_args;
use crate::report::{self, Plot, Report};

/// The fit's page (beside the pipeline's `report.html` when both write into one directory).
pub const REPORT_FILE: &str = "fit_report.html";

/// The fitted values, for `--params-file`.
pub const PARAMETER_FILE: &str = "fit_parameters.txt";

/// The early part of the crash in which the paper's design model agrees best with its reference
/// (s).
const EARLY: f64 = 0.025;
/// The windows of the error table (s).
const WINDOW: f64 = 0.010;
/// Where the model departs: the first time the chest's RMS error over the trailing
/// `DEPARTURE_WINDOW` (s) exceeds `DEPARTURE_LEVEL` of the reference's peak.
const DEPARTURE_WINDOW: f64 = 0.005;
const DEPARTURE_LEVEL: f64 = 0.10;

#[derive(clap::Args, Clone)]
pub struct Args {
    #[command(flatten)]
    reference: reference_args::Args,
    /// The model fitted.
    #[arg(long, default_value = "design")]
    model: String,
    /// Start values: a parameter file applied to the model first (the first start, and the
    /// scale of the parameters).
    #[arg(long)]
    params_file: Option<PathBuf>,
    /// Parameters to fit, comma-separated; default: those flagged uncertain in the spec.
    #[arg(long, value_delimiter = ',')]
    parameters: Vec<String>,
    /// Weights of the chest deceleration's and the belt displacement's relative RMS errors.
    #[arg(long, value_delimiter = ',', num_args = 2, default_values_t = [1.0, 1.0])]
    weights: Vec<f64>,
    /// Starts: the model's values and a Latin hypercube over the bounds (1: the model's values
    /// alone, a single-start fit).
    #[arg(long, default_value_t = FitSettings::default().starts as u64,
          value_parser = clap::value_parser!(u64).range(1..=1000))]
    starts: u64,
    /// Seed of the starts' Latin hypercube.
    #[arg(long, default_value_t = FitSettings::default().seed)]
    seed: u64,
    /// How many of the explored starts, the best, are refined to convergence.
    #[arg(long, default_value_t = FitSettings::default().refined as u64,
          value_parser = clap::value_parser!(u64).range(1..=1000))]
    refined: u64,
    /// Most Levenberg-Marquardt steps of each start's exploration.
    #[arg(long, default_value_t = FitSettings::default().explore.lm.max_iterations as u64,
          value_parser = clap::value_parser!(u64).range(..=1000))]
    explore_iterations: u64,
    /// Most Levenberg-Marquardt steps of each refinement.
    #[arg(long, default_value_t = FitSettings::default().refine.lm.max_iterations as u64,
          value_parser = clap::value_parser!(u64).range(..=1000))]
    max_iterations: u64,
    /// Threads for the starts and the parameter sensitivities (0: one per core).
    #[arg(long, default_value_t = 0)]
    threads: usize,
}

pub fn run(args: &Args) -> Result<crate::crash_cmd::Status, String> {
    let start = std::time::Instant::now();
    // Every option before the reference (a crash, or a file) is read.
    let [chest_weight, belt_weight] = args.weights[..] else {
        return Err(format!(
            "--weights: expected two weights (chest,belt), got {}: {:?}",
            args.weights.len(),
            args.weights
        ));
    };
    for weight in [chest_weight, belt_weight] {
        crate::option_check::non_negative("--weights", weight, f64::MAX, "")?;
    }
    if chest_weight + belt_weight == 0.0 {
        return Err("--weights: at least one weight must be positive".to_owned());
    }
    if args.max_iterations == 0 {
        return Err("--max-iterations: must be at least 1".to_owned());
    }
    let system = crate::pulse_angle::system(
        &args.model,
        args.params_file.as_deref(),
        args.reference.pulse_angle,
    )?;
    let info = system.info();
    let chosen = if args.parameters.is_empty() {
        uncertain_parameters(&system)
    } else {
        args.parameters
            .iter()
            .map(|name| {
                info.parameters
                    .iter()
                    .position(|p| p.name == name.trim())
                    .ok_or_else(|| {
                        format!(
                            "--parameters: model `{}` has no parameter `{name}`",
                            info.name
                        )
                    })
            })
            .collect::<Result<Vec<usize>, _>>()?
    };
    if let Some(k) = (1..chosen.len()).find(|&k| chosen[..k].contains(&chosen[k])) {
        return Err(format!(
            "--parameters: `{}` is named twice",
            info.parameters[chosen[k]].name
        ));
    }
    let out = Outputs::new(
        "--out",
        &args.reference.out,
        &[
            "reference_responses.csv",
            "fit.csv",
            FIGURE,
            "fit.md",
            REPORT_FILE,
            PARAMETER_FILE,
        ],
    )?;
    let reference_run = reference_args::responses(&args.reference)?;
    let (responses, label) = (&reference_run.responses, &reference_run.label);
    responses
        .write_csv(out.path("reference_responses.csv")?)
        .map_err(|e| e.to_string())?;
    let defaults = FitSettings::default();
    let stage = |stage: Stage, max_iterations: usize| Stage {
        lm: LmSettings {
            max_iterations,
            ..stage.lm
        },
        ..stage
    };
    let settings = FitSettings {
        weights: [chest_weight, belt_weight],
        // At most 1000 each (the options' ranges).
        starts: args.starts as usize,
        seed: args.seed,
        refined: args.refined as usize,
        explore: stage(defaults.explore.clone(), args.explore_iterations as usize),
        refine: stage(defaults.refine.clone(), args.max_iterations as usize),
        threads: args.threads,
        ..defaults
    };
    crate::console::note(format_args!(
        "fitting {} parameters of `{}` to {label} from {} starts (seed {})",
        chosen.len(),
        info.name,
        settings.starts,
        settings.seed
    ));
    let line = progress::Progress::new("fit");
    let explored = std::sync::atomic::AtomicUsize::new(0);
    let report = |event: Progress<'_>| match event {
        Progress::Explored {
            starts, outcome, ..
        } => {
            let done = 1 + explored.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            let detail = match outcome {
                Ok(o) => format!("last cost {:.4e}", o.cost),
                Err(e) => format!("last failed: {e}"),
            };
            line.show(done, starts, "starts explored", &detail);
        }
        Progress::Refining {
            start: k,
            iteration,
        } => line.show(
            iteration.iteration,
            settings.refine.lm.max_iterations,
            "refinement steps",
            &format!("start {}, cost {:.4e}", k + 1, iteration.cost),
        ),
        Progress::Refined { .. } => {}
    };
    let result = fit(&system, responses, &chosen, &settings, &report);
    line.finish();
    let result = result.map_err(|e| e.to_string())?;
    let seconds = start.elapsed().as_secs_f64();

    let values: Vec<(&str, f64)> = result
        .parameters
        .iter()
        .map(|p| (p.name, p.value))
        .collect();
    crate::parameter_file::write(
        &out,
        PARAMETER_FILE,
        &[
            format!("model {}: fitted to {label} by `occupant fit`", info.name),
            format!(
                "RMS error before/after: chest {:.2} / {:.2} %, belt {:.2} / {:.2} %",
                100.0 * result.before.chest_error,
                100.0 * result.after.chest_error,
                100.0 * result.before.belt_error,
                100.0 * result.after.belt_error
            ),
        ],
        &values,
    )?;

    let reference = compared_responses(responses).map_err(|e| e.to_string())?;
    let mut csv = String::from(
        "t [s],chest reference [m/s^2],chest before [m/s^2],chest after [m/s^2],belt reference [m],belt before [m],belt after [m]\n",
    );
    for (k, t) in responses.time.iter().enumerate() {
        writeln!(
            csv,
            "{t},{},{},{},{},{},{}",
            reference[0][k],
            result.before.chest[k],
            result.after.chest[k],
            reference[1][k],
            result.before.belt_displacement[k],
            result.after.belt_displacement[k]
        )
        .map_err(|e| e.to_string())?;
    }
    out.text("fit.csv", &csv)?;
    let ms: Vec<f64> = responses.time.iter().map(|t| 1e3 * t).collect();
    let mm = |v: &[f64]| v.iter().map(|x| 1e3 * x).collect::<Vec<f64>>();
    let (belt_ref, belt_before, belt_after) = (
        mm(&reference[1]),
        mm(&result.before.belt_displacement),
        mm(&result.after.belt_displacement),
    );
    fn curves<'a>(x: &'a [f64], r: &'a [f64], b: &'a [f64], a: &'a [f64]) -> Vec<Curve<'a>> {
        vec![
            Curve {
                label: "reference",
                x,
                y: r,
                dashed: true,
            },
            Curve {
                label: "design, spec values",
                x,
                y: b,
                dashed: false,
            },
            Curve {
                label: "design, fitted",
                x,
                y: a,
                dashed: false,
            },
        ]
    }
    let panels = [
        Panel {
            y_label: "chest deceleration, CFC 180 [m/s^2]",
            curves: curves(
                &ms,
                &reference[0],
                &result.before.chest,
                &result.after.chest,
            ),
        },
        Panel {
            y_label: "belt displacement [mm]",
            curves: curves(&ms, &belt_ref, &belt_before, &belt_after),
        },
    ];
    figures::write(
        &out,
        "fig6_fit.svg",
        "Open loop on the reference's F_belt and a_veh (cf. the paper's Fig. 6)",
        "t [ms]",
        XScale::Linear,
        &panels,
    )?;
    let plots = vec![
        Plot::of_panel("Chest deceleration: reference and design model", &panels[0]),
        Plot::of_panel("Belt displacement: reference and design model", &panels[1]),
    ];

    let summary = summary(
        &result,
        &settings,
        &responses.time,
        &reference,
        label,
        info,
        seconds,
        &out.destination(PARAMETER_FILE).display().to_string(),
    )
    .map_err(|e| e.to_string())?
        + reference_run.validity_section().as_str();
    out.text("fit.md", &summary)?;
    report::write(
        &out,
        REPORT_FILE,
        &Report {
            title: format!("Fit of the {} model to {label}", info.name),
            animations: Vec::new(),
            plots,
            summary: &summary,
            figures: &[FIGURE],
        },
    )?;
    // Printed before the files are moved in: a failed print (a full device; a closed pipe is
    // not a failure) leaves the output directory as it was.
    crate::console::print(&summary)?;
    out.commit()?;
    Ok(reference_run.status())
}

/// The names of the parameters an optimum ends on a bound of, comma-separated.
fn at_bounds(optimum: &LocalOptimum, chosen: &[usize], info: &ModelInfo) -> String {
    chosen
        .iter()
        .zip(&optimum.at_bound)
        .filter(|(_, &b)| b)
        .map(|(&i, _)| info.parameters[i].name)
        .collect::<Vec<_>>()
        .join(", ")
}

/// `fit.md`: the errors (whole crash, first 25 ms, 10 ms windows, where the model departs),
/// the fitted parameters with their tolerance and width, the spread of the local optima and the
/// identifiability.
#[allow(clippy::too_many_arguments)]
fn summary(
    result: &Fit,
    settings: &FitSettings,
    time: &[f64],
    reference: &[Vec<f64>; 2],
    label: &str,
    info: &ModelInfo,
    seconds: f64,
    parameter_file: &str,
) -> Result<String, std::fmt::Error> {
    let chosen: Vec<usize> = result.parameters.iter().map(|p| p.index).collect();
    let names: Vec<&str> = result.parameters.iter().map(|p| p.name).collect();
    let mut s = String::new();
    writeln!(s, "# Fit of `{}` to {label}\n", info.name)?;
    writeln!(
        s,
        "Multi-start Levenberg-Marquardt on the weighted RMS error (weights chest {}, belt {}): \
         {} starts (the spec's values and a Latin hypercube over the bounds, seed {}), each \
         explored by at most {} steps, the best {} refined by at most {}; {} replays, {:.1} s.\n",
        settings.weights[0],
        settings.weights[1],
        settings.starts,
        settings.seed,
        settings.explore.lm.max_iterations,
        settings.refined,
        settings.refine.lm.max_iterations,
        result.evaluations,
        seconds
    )?;
    let t0 = time.first().copied().unwrap_or(0.0);
    let t_end = time.last().copied().unwrap_or(0.0);
    let pct = |model: &[f64], k: usize, from: f64, to: f64| {
        100.0 * window_relative_rms(time, model, &reference[k], from, to)
    };
    let (before, after) = (&result.before, &result.after);
    let early_end = t0 + EARLY;
    writeln!(
        s,
        "| RMS error [% of the reference's peak] | spec values | fitted |\n|---|---|---|\n\
         | chest deceleration (CFC 180) | {:.2} | {:.2} |\n\
         | chest, first {:.0} ms | {:.2} | {:.2} |\n\
         | belt displacement | {:.2} | {:.2} |\n\
         | belt, first {:.0} ms | {:.2} | {:.2} |\n\
         | cost `(w_c e_c^2 + w_b e_b^2) / 2` | {:.4e} | {:.4e} (reproducible within {:.2e}) |\n",
        100.0 * before.chest_error,
        100.0 * after.chest_error,
        1e3 * EARLY,
        pct(&before.chest, 0, t0, early_end),
        pct(&after.chest, 0, t0, early_end),
        100.0 * before.belt_error,
        100.0 * after.belt_error,
        1e3 * EARLY,
        pct(&before.belt_displacement, 1, t0, early_end),
        pct(&after.belt_displacement, 1, t0, early_end),
        result.cost_before,
        result.cost_after,
        result.cost_tolerance,
    )?;
    let rate = |model: &[f64], k: usize| match occupant_analysis::rating::rating(
        time,
        &reference[k],
        model,
        &occupant_analysis::rating::RatingSettings::default(),
    ) {
        Ok(r) => format!(
            "{:.3} / {:.3} / {:.3} / {:.3} | {:.3} ({})",
            r.corridor, r.phase, r.magnitude, r.slope, r.overall, r.grade
        ),
        Err(e) => format!("- ({e}) | -"),
    };
    writeln!(
        s,
        "ISO/TS 18571 rating of the model against the reference (the standard's settings; 1 = \
         identical; above 0.94 excellent, 0.8 good, 0.58 fair):\n\n\
         | channel | parameters | corridor / phase / magnitude / slope | overall (grade) |\n\
         |---|---|---|---|\n\
         | chest deceleration (CFC 180) | spec values | {} |\n\
         | chest deceleration (CFC 180) | fitted | {} |\n\
         | belt displacement | spec values | {} |\n\
         | belt displacement | fitted | {} |\n",
        rate(&before.chest, 0),
        rate(&after.chest, 0),
        rate(&before.belt_displacement, 1),
        rate(&after.belt_displacement, 1),
    )?;
    let departs = |model: &[f64]| {
        departure_time(
            time,
            model,
            &reference[0],
            DEPARTURE_WINDOW,
            DEPARTURE_LEVEL,
        )
        .map_or("never".to_owned(), |t| format!("at {:.1} ms", 1e3 * t))
    };
    writeln!(
        s,
        "Where the model departs from the reference: the chest's RMS error over the last {:.0} ms \
         first exceeds {:.0} % of the peak {} with the spec's values, {} fitted. The errors by \
         window (RMS over the window, % of the whole run's peak):\n",
        1e3 * DEPARTURE_WINDOW,
        100.0 * DEPARTURE_LEVEL,
        departs(&before.chest),
        departs(&after.chest),
    )?;
    writeln!(
        s,
        "| window [ms] | chest, spec | chest, fitted | belt, spec | belt, fitted |\n|---|---|---|---|---|"
    )?;
    let mut from = t0;
    while from < t_end {
        let to = (from + WINDOW).min(t_end + WINDOW);
        writeln!(
            s,
            "| {:.0}-{:.0} | {:.2} | {:.2} | {:.2} | {:.2} |",
            1e3 * (from - t0),
            1e3 * (to - t0),
            pct(&before.chest, 0, from, to),
            pct(&after.chest, 0, from, to),
            pct(&before.belt_displacement, 1, from, to),
            pct(&after.belt_displacement, 1, from, to),
        )?;
        from = to;
    }
    writeln!(
        s,
        "\nThe fitted parameters: the tolerance within which the fit claims the value \
         reproducible (the largest distance of the {} refined optima's values from the best's; \
         with one, the width), and the width: the change that raises the cost by {:.0} % with \
         the others refitted (linearized at the optimum; `not determined` when the data do not \
         fix it).\n",
        result.refined.len(),
        100.0 * IDENTIFIABILITY_COST_RISE,
    )?;
    writeln!(
        s,
        "| parameter | unit | spec | fitted | tolerance | width | bounds | |\n|---|---|---|---|---|---|---|---|"
    )?;
    let amount = |x: f64| {
        if x.is_finite() {
            format!("{x:.3e}")
        } else {
            "not determined".to_owned()
        }
    };
    for p in &result.parameters {
        writeln!(
            s,
            "| {} | {} | {:.4e} | {:.4e} | {} | {} | [{:e}, {:e}] | {} |",
            p.name,
            p.unit,
            p.initial,
            p.value,
            amount(p.tolerance),
            amount(p.width),
            p.min,
            p.max,
            if p.at_bound { "at a bound" } else { "" }
        )?;
    }
    writeln!(
        s,
        "\nWritten to `{parameter_file}` (use with `--params-file`).\n\n\
         ## The local optima\n\nEvery start's exploration, and the refinement of the best \
         (cost `(w_c e_c^2 + w_b e_b^2) / 2`; the values where each ended):\n"
    )?;
    writeln!(
        s,
        "| start | start cost | explored | refined | {} | at bounds |",
        names.join(" | ")
    )?;
    writeln!(s, "|{}", "---|".repeat(names.len() + 5))?;
    for (k, outcome) in result.explored.iter().enumerate() {
        let refined = result.refined.iter().find(|(j, _)| *j == k).map(|(_, o)| o);
        match outcome {
            Ok(explored) => {
                let end = refined.unwrap_or(explored);
                let values: Vec<String> = end.values.iter().map(|v| format!("{v:.3e}")).collect();
                writeln!(
                    s,
                    "| {}{} | {:.4e} | {:.4e} | {} | {} | {} |",
                    k + 1,
                    if k == 0 { " (spec)" } else { "" },
                    explored.start_cost,
                    explored.cost,
                    refined.map_or(String::new(), |o| format!("{:.4e}", o.cost)),
                    values.join(" | "),
                    at_bounds(end, &chosen, info),
                )?;
            }
            Err(e) => writeln!(s, "| {} | failed: {e} |", k + 1)?,
        }
    }
    let id = &result.identifiability;
    writeln!(
        s,
        "\n## What the data determine\n\nSingular values of the residuals' Jacobian with \
         respect to the parameters scaled by their spec values, at the optimum, and the \
         parameters that make up each one's direction (components above 0.3 in magnitude). A \
         small singular value is a direction along which the cost hardly changes: a step of \
         length d along it raises the cost by about sigma^2 d^2 / 2.\n\n\
         | singular value | direction |\n|---|---|"
    )?;
    for (sigma, v) in id.singular_values.iter().zip(&id.directions) {
        let mut parts: Vec<(f64, &str)> = v
            .iter()
            .zip(&names)
            .filter(|(c, _)| c.abs() > 0.3)
            .map(|(c, n)| (*c, *n))
            .collect();
        parts.sort_by(|a, b| b.0.abs().total_cmp(&a.0.abs()));
        let sign = if parts.first().is_some_and(|p| p.0 < 0.0) {
            -1.0
        } else {
            1.0
        };
        let direction: Vec<String> = parts
            .iter()
            .map(|(c, n)| format!("{:+.2} {n}", sign * c))
            .collect();
        writeln!(s, "| {sigma:.3e} | {} |", direction.join(", "))?;
    }
    Ok(s)
}

/// The fit's figure (the paper's Fig. 6).
const FIGURE: &str = "fig6_fit.svg";
