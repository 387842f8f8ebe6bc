//! `occupant linearize`: the LTI model (3) about one instant of the controlled crash, written as
//! JSON and CSV: the paper's point x* = [q(t); 0] with w* = u* = 0 (without the contacts'
//! friction, as the pipeline's scan), or (`--full-state`) the crash's whole state and inputs at t.

use occupant_analysis::at_rest::linearize_at_rest;
use occupant_analysis::crash::crash_times;
use occupant_analysis::estimate_in_loop::EstimatorOptions;
use occupant_analysis::scan::{sample_at, sample_index};
use occupant_runtime::linear::linearize;
use occupant_runtime::Workspace;

use crate::crash_cmd::{self, Case};
use crate::linear_export::write_linear_model;
use crate::output_dir::Outputs;

#[derive(clap::Args, Clone)]
pub struct Args {
    #[command(flatten)]
    crash: crash_cmd::Args,
    /// Instant of the controlled crash (s, on its 0.1 ms sample grid).
    #[arg(long, default_value_t = 0.04)]
    time: f64,
    /// Linearize about the crash's state and inputs at that instant instead of [q(t); 0].
    #[arg(long)]
    full_state: bool,
}

/// Exits flagged, as `crash` does, when the crash linearized is: its summary (`summary.md`, with
/// the "Validity" section) says why.
pub fn run(args: &Args) -> Result<crash_cmd::Status, String> {
    if matches!(args.crash.case, Case::Uncontrolled) {
        return Err("--case uncontrolled: linearize takes the controlled crash".to_owned());
    }
    let crash_args = crash_cmd::Args {
        case: Case::Controlled,
        ..args.crash.clone()
    };
    // The time is checked against the crash's samples before the crash runs.
    let settings = crash_cmd::settings(&args.crash)?;
    let times = crash_times(&args.crash.pulse()?.pulse, &settings);
    sample_index(&times, args.time).map_err(|_| {
        format!(
            "--time {}: not a sample time of the crash (every {} s from {} s to {} s)",
            args.time,
            settings.output_interval,
            times[0],
            times[times.len() - 1]
        )
    })?;
    let stem = format!("linear_model_{:.1}ms", args.time * 1e3);
    let mut names = crash_cmd::files(Case::Controlled);
    let (json, csv) = (format!("{stem}.json"), format!("{stem}.csv"));
    names.extend([json.as_str(), csv.as_str(), "summary.md"]);
    let out = Outputs::new("--out", &args.crash.out, &names)?;
    let crash = crash_cmd::execute(&crash_args, &EstimatorOptions::default(), &out)?;
    let (system, run) = (&crash.system, &crash.runs[0].result);
    let e = |e: occupant_runtime::Error| e.to_string();
    let channels = occupant_analysis::roles::linear_channels(system.info(), "the linearization")
        .map_err(|e| e.to_string())?;
    let k = sample_at(run, args.time).map_err(e)?;
    let mut ws = Workspace::new(system.info());
    let model = if args.full_state {
        let (qd, inputs) = (run.qd(k), run.inputs(k));
        linearize(system, &mut ws, &channels, args.time, run.q(k), qd, inputs)
    } else {
        linearize_at_rest(system, &mut ws, &channels, args.time, run.q(k))
    }
    .map_err(e)?;
    write_linear_model(&out, &stem, &model, None)?;
    out.text("summary.md", &crash.summary)?;
    crate::console::print(format_args!(
        "linearized about t = {} s ({}): |f(x*, w*, u*)| = {:.3e}\n",
        args.time,
        if args.full_state {
            "the crash's state and inputs"
        } else {
            "[q(t); 0], w* = u* = 0"
        },
        model.drift.norm()
    ))?;
    out.commit()?;
    Ok(crash_cmd::Status::of(
        crash.flagged(),
        args.crash.allow_invalid,
    ))
}
