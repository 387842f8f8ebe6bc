//! `occupant fit`: the design model's uncertain parameters identified on reference responses
//! (section III-C of the paper), open loop on the reference's belt force and pulse: RMS before
//! and after, the fitted values, a figure like the paper's Fig. 6 and a parameter file that the
//! other commands accept (`--params-file`).

use std::fmt::Write as _;
use std::path::PathBuf;

use occupant_analysis::identification::{fit, uncertain_parameters, FitSettings, LmSettings};

use crate::crash_cmd::write_text;
use crate::figures::{self, Curve, Panel, XScale};
use crate::progress::Progress;
use crate::reference_args;
use crate::report::{self, Plot, Report};

/// The fit's page (beside the pipeline's `report.html` when both write into one directory).
pub const REPORT_FILE: &str = "fit_report.html";

/// The fitted values, for `--params-file`.
pub const PARAMETER_FILE: &str = "fit_parameters.txt";

#[derive(clap::Args, Clone)]
pub struct Args {
    #[command(flatten)]
    reference: reference_args::Args,
    /// The model fitted.
    #[arg(long, default_value = "design")]
    model: String,
    /// Start values: a parameter file applied to the model first.
    #[arg(long)]
    params_file: Option<PathBuf>,
    /// Parameters to fit, comma-separated; default: those flagged uncertain in the spec.
    #[arg(long, value_delimiter = ',')]
    parameters: Vec<String>,
    /// Weights of the chest deceleration's and the belt displacement's relative RMS errors.
    #[arg(long, value_delimiter = ',', num_args = 2, default_values_t = [1.0, 1.0])]
    weights: Vec<f64>,
    /// Most Levenberg-Marquardt steps.
    #[arg(long, default_value_t = FitSettings::default().lm.max_iterations)]
    max_iterations: usize,
    /// Threads for the parameter sensitivities (0: one per core).
    #[arg(long, default_value_t = 0)]
    threads: usize,
}

pub fn run(args: &Args) -> Result<(), String> {
    let start = std::time::Instant::now();
    let out = &args.reference.out;
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let (responses, label) = reference_args::responses(&args.reference)?;
    responses
        .write_csv(out.join("reference_responses.csv"))
        .map_err(|e| e.to_string())?;
    let system = crate::parameter_file::system(&args.model, args.params_file.as_deref(), &[])?;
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
                    .ok_or_else(|| format!("model `{}` has no parameter `{name}`", info.name))
            })
            .collect::<Result<_, _>>()?
    };
    let defaults = FitSettings::default();
    let settings = FitSettings {
        weights: [args.weights[0], args.weights[1]],
        lm: LmSettings {
            max_iterations: args.max_iterations,
            ..defaults.lm
        },
        threads: args.threads,
        ..defaults
    };
    eprintln!(
        "fitting {} parameters of `{}` to {label}",
        chosen.len(),
        info.name
    );
    let progress = Progress::new("fit");
    let result = fit(&system, &responses, &chosen, &settings, |it| {
        progress.show(
            it.iteration,
            settings.lm.max_iterations,
            "steps",
            &format!("cost {:.4e} after {} evaluations", it.cost, it.evaluations),
        );
    });
    progress.finish();
    let result = result.map_err(|e| e.to_string())?;
    let seconds = start.elapsed().as_secs_f64();

    let values: Vec<(&str, f64)> = result
        .parameters
        .iter()
        .map(|p| (p.name, p.value))
        .collect();
    crate::parameter_file::write(
        &out.join(PARAMETER_FILE),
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

    let reference = occupant_analysis::identification::compared_responses(&responses)
        .map_err(|e| e.to_string())?;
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
    write_text(&out.join("fit.csv"), &csv)?;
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
    let path = out.join(FIGURE);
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
        &path,
        "Open loop on the reference's F_belt and a_veh (cf. the paper's Fig. 6)",
        "t [ms]",
        XScale::Linear,
        &panels,
    )?;
    eprintln!("wrote {}", path.display());
    let plots = vec![
        Plot::of_panel("Chest deceleration: reference and design model", &panels[0]),
        Plot::of_panel("Belt displacement: reference and design model", &panels[1]),
    ];

    let mut rows = String::new();
    for p in &result.parameters {
        writeln!(
            rows,
            "| {} | {} | {:.4e} | {:.4e} | [{:e}, {:e}] | {} |",
            p.name,
            p.unit,
            p.initial,
            p.value,
            p.min,
            p.max,
            if p.at_bound { "at a bound" } else { "" }
        )
        .map_err(|e| e.to_string())?;
    }
    let summary = format!(
        "# Fit of `{}` to {label}\n\nLevenberg-Marquardt on the weighted RMS error (weights \
         chest {}, belt {}), parameter sensitivities by forward differences in parallel: {} \
         steps, {} replays, {:.1} s, stopped by {}.\n\n\
         | RMS error [% of the reference's peak] | spec values | fitted |\n|---|---|---|\n\
         | chest deceleration (CFC 180) | {:.2} | {:.2} |\n| belt displacement | {:.2} | {:.2} |\n\n\
         | parameter | unit | spec | fitted | bounds | |\n|---|---|---|---|---|---|\n{rows}\n\
         Written to `{}` (use with `--params-file`).\n",
        info.name,
        settings.weights[0],
        settings.weights[1],
        result.iterations,
        result.evaluations,
        seconds,
        result.termination,
        100.0 * result.before.chest_error,
        100.0 * result.after.chest_error,
        100.0 * result.before.belt_error,
        100.0 * result.after.belt_error,
        out.join(PARAMETER_FILE).display()
    );
    print!("{summary}");
    write_text(&out.join("fit.md"), &summary)?;
    report::write(
        out,
        REPORT_FILE,
        &Report {
            title: format!("Fit of the {} model to {label}", info.name),
            animations: Vec::new(),
            plots,
            summary: &summary,
            figures: &[FIGURE],
        },
    )
}

/// The fit's figure (the paper's Fig. 6).
const FIGURE: &str = "fig6_fit.svg";
