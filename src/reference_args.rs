//! Where the reference responses of `sensitivity` and `fit` come from: a CSV file of another
//! simulator or a sled test, or by default the reference model's controlled crash.

use std::path::PathBuf;

use occupant_analysis::crash::{run_crash, Restraint};
use occupant_analysis::identification::{crash_responses, Responses};

use crate::crash_cmd::{self, DEFAULT_PULSE};

#[derive(clap::Args, Clone)]
#[group(skip)]
pub struct Args {
    /// Reference responses from a CSV file (`t`, `a_chest`, `x_belt`, `F_belt`, `a_vehicle`
    /// with units in the header); default: the reference model's controlled crash.
    #[arg(long)]
    pub reference_data: Option<PathBuf>,
    /// The model whose controlled crash is the reference (without `--reference-data`).
    #[arg(long, default_value = "reference")]
    pub reference_model: String,
    /// Crash pulse of the reference crash (as `crash --pulse`).
    #[arg(long, default_value = DEFAULT_PULSE)]
    pub pulse: PathBuf,
    /// Output directory.
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
}

/// The reference responses `args` name, and a label for reports.
pub fn responses(args: &Args) -> Result<(Responses, String), String> {
    if let Some(path) = &args.reference_data {
        let responses = Responses::read_csv(path).map_err(|e| e.to_string())?;
        return Ok((responses, format!("`{}`", path.display())));
    }
    let system = crate::parameter_file::system(&args.reference_model, None, &[])?;
    let pulse = crash_cmd::pulse(&args.pulse)?;
    let crash = run_crash(
        &system,
        &pulse,
        &Restraint::paper_controller(),
        &Default::default(),
    )
    .map_err(|e| format!("reference crash: {e}"))?;
    let label = format!(
        "the `{}` model's controlled crash on `{}`",
        args.reference_model,
        args.pulse.display()
    );
    let responses = crash_responses(&crash, &label).map_err(|e| e.to_string())?;
    Ok((responses, label))
}
