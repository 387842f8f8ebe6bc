//! `occupant robustness`: the fitted design model against the reference model on other pulses
//! and occupant sizes (the paper left this untested), all scenarios in parallel, as an RMS table.

use std::fmt::Write as _;
use std::path::PathBuf;

use occupant_analysis::crash::{CrashSettings, Validity};
use occupant_analysis::identification::{replay_integrator, robustness, robustness_scenarios};

use crate::fit_cmd::PARAMETER_FILE;
use crate::output_dir::Outputs;
use crate::progress::Progress;
use crate::report::{self, Report};

#[derive(clap::Args, Clone)]
pub struct Args {
    /// The fitted design model's parameters (what `fit` wrote).
    #[arg(long, default_value = "out/fit_parameters.txt")]
    params_file: PathBuf,
    /// The design model.
    #[arg(long, default_value = "design")]
    model: String,
    /// The reference model.
    #[arg(long, default_value = "reference")]
    reference_model: String,
    /// The crash pulses' direction, degrees from x (forward) towards y (left), as `crash
    /// --pulse-angle`: set in the reference model and in the design model (with and without
    /// the fitted parameters); both must declare roles.pulse_angle.
    #[arg(long, value_name = "DEG", allow_hyphen_values = true)]
    pulse_angle: Option<f64>,
    /// Output directory.
    #[arg(long, default_value = "out")]
    out: PathBuf,
    /// Threads (0: one per core).
    #[arg(long, default_value_t = 0)]
    threads: usize,
    /// Exit 0 even when a scenario's reference crash is flagged as outside the reference
    /// model's range or implausible (the flags are still printed and reported); without it such
    /// a run exits with status 3 after writing its files.
    #[arg(long)]
    allow_invalid: bool,
}

pub fn run(args: &Args) -> Result<crate::crash_cmd::Status, String> {
    let start = std::time::Instant::now();
    if !args.params_file.exists() {
        return Err(format!(
            "{}: no fitted parameters; run `occupant fit` first (it writes {PARAMETER_FILE}) or \
             pass --params-file",
            args.params_file.display()
        ));
    }
    if crate::parameter_file::read(&args.params_file)?.is_empty() {
        return Err(format!(
            "{}: no parameter in it; robustness compares a fit (`occupant fit` writes \
             {PARAMETER_FILE}) with the spec's values",
            args.params_file.display()
        ));
    }
    let out = Outputs::new(
        "--out",
        &args.out,
        &["robustness.csv", "robustness.md", REPORT_FILE],
    )?;
    let angle = args.pulse_angle;
    let reference = crate::pulse_angle::system(&args.reference_model, None, angle)?;
    let fitted = crate::pulse_angle::system(&args.model, Some(&args.params_file), angle)?;
    let nominal = crate::pulse_angle::system(&args.model, None, angle)?;
    let scenarios = robustness_scenarios().map_err(|e| e.to_string())?;
    let progress = Progress::new("robustness");
    let rows = robustness(
        &reference,
        &[fitted, nominal],
        &scenarios,
        &CrashSettings::default(),
        &replay_integrator(),
        args.threads,
        &|done, total| progress.show(done, total, "scenarios", ""),
    );
    progress.finish();
    let rows = rows.map_err(|e| e.to_string())?;

    let mut csv = String::from(
        "pulse,occupant,chest fitted [%],belt fitted [%],chest spec [%],belt spec [%],reference flagged\n",
    );
    let mut table = String::new();
    for row in &rows {
        let s = &row.scenario;
        let errors = (0..2).flat_map(|k| {
            (0..2).map(move |which| match &row.comparisons[k] {
                Ok(c) => format!("{:.1}", 100.0 * [c.chest_error, c.belt_error][which]),
                Err(_) => "failed".to_owned(),
            })
        });
        let flagged = if row.validity.is_valid() { "no" } else { "yes" };
        let cells: Vec<String> = [s.pulse_label.clone(), s.occupant.name.to_owned()]
            .into_iter()
            .chain(errors)
            .chain([flagged.to_owned()])
            .collect();
        writeln!(csv, "{}", cells.join(",")).map_err(|e| e.to_string())?;
        writeln!(table, "| `{}` | {} |", cells[0], cells[1..].join(" | "))
            .map_err(|e| e.to_string())?;
    }
    let failures: Vec<String> = rows
        .iter()
        .flat_map(|r| {
            r.comparisons.iter().filter_map(move |c| {
                c.as_ref().err().map(|e| {
                    format!(
                        "- `{}`, {}: {e}\n",
                        r.scenario.pulse_label, r.scenario.occupant.name
                    )
                })
            })
        })
        .collect();
    out.text("robustness.csv", &csv)?;
    let labels: Vec<String> = rows
        .iter()
        .map(|r| format!("`{}`, {}", r.scenario.pulse_label, r.scenario.occupant.name))
        .collect();
    let validities: Vec<(&str, &Validity)> = labels
        .iter()
        .zip(&rows)
        .map(|(label, r)| (label.as_str(), &r.validity))
        .collect();
    let flagged = rows.iter().any(|r| !r.validity.is_valid());
    let summary = format!(
        "# Robustness of the fitted `{}` model\n\nEach scenario: the `{}` model's controlled \
         crash{}, replayed open loop on the design model with the fitted parameters \
         (`{}`) and with the spec's. Occupant sizes scale the segment masses and inertias of \
         both models (the geometry stays the 50th percentile's). {} scenarios in parallel, \
         {:.1} s. RMS error in % of the reference's peak (chest deceleration after CFC 180, \
         belt displacement); \"reference flagged\": the reference crash left the reference \
         model's range or is implausible (\"Validity\", below).\n\n\
         | pulse | occupant | chest, fitted | belt, fitted | chest, spec | belt, spec | reference flagged |\n\
         |---|---|---|---|---|---|---|\n{table}{}{}",
        args.model,
        args.reference_model,
        angle.map_or(String::new(), |a| format!(" with the pulse at {a:+.1} deg")),
        args.params_file.display(),
        rows.len(),
        start.elapsed().as_secs_f64(),
        if failures.is_empty() {
            String::new()
        } else {
            format!("\nFailed replays:\n\n{}", failures.concat())
        },
        crate::crash_cmd::validity_section(&validities, args.allow_invalid),
    );
    out.text("robustness.md", &summary)?;
    report::write(
        &out,
        REPORT_FILE,
        &Report {
            title: format!("Robustness of the fitted {} model", args.model),
            animations: Vec::new(),
            plots: Vec::new(),
            summary: &summary,
            figures: &[],
        },
    )?;
    // Printed before the files are moved in: a failed print (a full device; a closed pipe is
    // not a failure) leaves the output directory as it was.
    crate::console::print(&summary)?;
    out.commit()?;
    Ok(crate::crash_cmd::Status::of(flagged, args.allow_invalid))
}

/// The robustness page (beside the pipeline's `report.html` and the fit's page).
pub const REPORT_FILE: &str = "robustness_report.html";
