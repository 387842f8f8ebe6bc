//! `occupant sensitivity`: the paper's sensitivity analysis (section III-A) on a model, open
//! loop on a reference run's belt force and pulse: every parameter perturbed and every element
//! switched off in turn, as a table, a CSV and a bar figure.

use std::fmt::Write as _;
use std::path::PathBuf;

use occupant_analysis::crash::CrashSettings;
use occupant_analysis::identification::{
    replay_integrator, sensitivity, settled_replay, SensitivitySettings, Variation,
};

use crate::figures;
use crate::output_dir::Outputs;
use crate::progress::Progress;
use crate::reference_args;

/// Bars in the figure: the largest changes.
const FIGURE_ROWS: usize = 40;

#[derive(clap::Args, Clone)]
pub struct Args {
    #[command(flatten)]
    reference: reference_args::Args,
    /// The model analysed (the paper: the reference model).
    #[arg(long, default_value = "reference")]
    model: String,
    /// A parameter file applied to the model first.
    #[arg(long)]
    params_file: Option<PathBuf>,
    /// Relative perturbation of every parameter.
    #[arg(long, default_value_t = SensitivitySettings::default().perturbation)]
    perturbation: f64,
    /// Relative change of a response above which a variation is flagged.
    #[arg(long, default_value_t = SensitivitySettings::default().threshold)]
    threshold: f64,
    /// Threads (0: one per core).
    #[arg(long, default_value_t = 0)]
    threads: usize,
}

pub fn run(args: &Args) -> Result<crate::crash_cmd::Status, String> {
    let start = std::time::Instant::now();
    // Every option before the reference (a crash, or a file) is read.
    crate::option_check::positive("--perturbation", args.perturbation, 1.0, "")?;
    crate::option_check::positive("--threshold", args.threshold, f64::MAX, "")?;
    let system = crate::pulse_angle::system(
        &args.model,
        args.params_file.as_deref(),
        args.reference.pulse_angle,
    )?;
    let out = Outputs::new(
        "--out",
        &args.reference.out,
        &["sensitivity.csv", "fig_sensitivity.svg", "sensitivity.md"],
    )?;
    let reference_run = reference_args::responses(&args.reference)?;
    let (responses, label) = (&reference_run.responses, &reference_run.label);
    let settings = SensitivitySettings {
        perturbation: args.perturbation,
        threshold: args.threshold,
        threads: args.threads,
    };
    let crash = CrashSettings::default();
    let progress = Progress::new("sensitivity");
    let analysis = sensitivity(
        &system,
        |s| settled_replay(s, responses, &crash, replay_integrator()),
        &settings,
        &|done, total| progress.show(done, total, "variations", ""),
    );
    progress.finish();
    let analysis = analysis.map_err(|e| e.to_string())?;

    let percent = |c: Option<[f64; 2]>, k: usize| c.map_or(f64::NAN, |c| 100.0 * c[k]);
    let mut csv = String::from("variation,kind,chest change [%],belt change [%],flagged,failure\n");
    let mut table = String::new();
    for row in &analysis.rows {
        let kind = match row.variation {
            Variation::Parameter { .. } => "parameter",
            Variation::ElementOff { .. } => "element off",
        };
        let failure = row.failure.as_deref().unwrap_or("");
        writeln!(
            csv,
            "{},{kind},{},{},{},\"{}\"",
            row.label,
            percent(row.change, 0),
            percent(row.change, 1),
            row.flagged,
            failure.replace('"', "'")
        )
        .map_err(|e| e.to_string())?;
        if row.flagged {
            writeln!(
                table,
                "| {} | {kind} | {:.1} | {:.1} | {} |",
                row.label,
                percent(row.change, 0),
                percent(row.change, 1),
                if failure.is_empty() { "" } else { "run failed" }
            )
            .map_err(|e| e.to_string())?;
        }
    }
    out.text("sensitivity.csv", &csv)?;

    let mut ranked: Vec<_> = analysis.rows.iter().collect();
    let size = |c: Option<[f64; 2]>| c.map_or(f64::INFINITY, |c| c[0].max(c[1]));
    ranked.sort_by(|a, b| size(b.change).total_cmp(&size(a.change)));
    ranked.truncate(FIGURE_ROWS);
    let labels: Vec<String> = ranked.iter().map(|r| r.label.clone()).collect();
    figures::write_bars(
        &out,
        "fig_sensitivity.svg",
        &format!(
            "Sensitivity of `{}` (the {} largest; +{:.0} % per parameter)",
            args.model,
            ranked.len(),
            100.0 * args.perturbation
        ),
        &labels,
        &[
            (
                "chest deceleration",
                ranked.iter().map(|r| percent(r.change, 0)).collect(),
            ),
            (
                "belt displacement",
                ranked.iter().map(|r| percent(r.change, 1)).collect(),
            ),
        ],
        100.0 * args.threshold,
    )?;

    let flagged = analysis.rows.iter().filter(|r| r.flagged).count();
    let summary = format!(
        "# Sensitivity analysis of `{}`\n\nOpen loop on the belt force and pulse of {label}, \
         each variation from its own settled state. Change: RMS difference from the nominal run \
         relative to the nominal peak (chest deceleration after CFC 180, belt displacement). \
         {} variations ({} parameters +{:.0} %, elements switched off), {flagged} above {:.0} % \
         (`sensitivity.csv` has them all; `fig_sensitivity.svg` the largest), in {:.1} s.\n\n\
         | variation | kind | chest [%] | belt [%] | |\n|---|---|---|---|---|\n{table}",
        args.model,
        analysis.rows.len(),
        analysis
            .rows
            .iter()
            .filter(|r| matches!(r.variation, Variation::Parameter { .. }))
            .count(),
        100.0 * args.perturbation,
        100.0 * args.threshold,
        start.elapsed().as_secs_f64()
    ) + reference_run.validity_section().as_str();
    out.text("sensitivity.md", &summary)?;
    // Printed before the files are moved in: a failed print (a full device; a closed pipe is
    // not a failure) leaves the output directory as it was.
    crate::console::print(&summary)?;
    out.commit()?;
    Ok(reference_run.status())
}
