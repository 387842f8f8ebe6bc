//! Where the reference responses of `sensitivity` and `fit` come from: a CSV file of another
//! simulator or a sled test, or by default the reference model's controlled crash, whose
//! validity is checked as `crash` checks its runs (a flagged reference exits with status 3).

use std::path::PathBuf;

use occupant_analysis::crash::{
    check_validity, run_crash, ChannelFrequencyClass, FilterConstant, RecordOptions, Restraint,
    Validity, ValidityLimits,
};
use occupant_analysis::identification::{crash_responses, Responses};

use occupant_analysis::iso_mme::{reference_responses, ResponseCodes, Test};
use occupant_analysis::AnalysisError;

use crate::crash_cmd::{self, SignArg, Status, DEFAULT_PULSE};

#[derive(clap::Args, Clone)]
#[group(skip)]
pub struct Args {
    /// Reference responses from a CSV file (`t`, `a_chest`, `x_belt`, `F_belt`, `a_vehicle`
    /// with units in the header); default: the reference model's controlled crash.
    #[arg(long, conflicts_with_all = ["reference_model", "pulse"])]
    pub reference_data: Option<PathBuf>,
    /// The model whose controlled crash is the reference (without `--reference-data`).
    #[arg(long, default_value = "reference")]
    pub reference_model: String,
    /// Crash pulse of the reference crash (as `crash --pulse`).
    #[arg(long, default_value = DEFAULT_PULSE)]
    pub pulse: PathBuf,
    /// The sign of a pulse file's values (as `crash --pulse-sign`): `as-recorded` (a
    /// deceleration, positive while the vehicle slows down) or `flip` (the vehicle's x
    /// acceleration, SAE J211 sign).
    #[arg(long, value_enum, default_value_t = SignArg::AsRecorded, conflicts_with = "reference_data")]
    pub pulse_sign: SignArg,
    /// The crash pulse's direction, degrees from x (forward) towards y (left), as `crash
    /// --pulse-angle`: set in the reference model (its crash) and in the model replayed on it;
    /// both must declare roles.pulse_angle.
    #[arg(long, value_name = "DEG", allow_hyphen_values = true)]
    pub pulse_angle: Option<f64>,
    /// Exit 0 even when the reference crash is flagged as outside the reference model's range
    /// or implausible (the flags are still printed and reported); without it such a run exits
    /// with status 3 after writing its files.
    #[arg(long)]
    pub allow_invalid: bool,
    /// Output directory.
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
}

/// The reference responses of a run, what they are, and whether they can be acted on.
pub struct Reference {
    pub responses: Responses,
    /// What they are, for reports.
    pub label: String,
    /// The reference crash's validity (none for responses read from a file: the model's range
    /// says nothing of them).
    pub validity: Option<Validity>,
    /// Whether flagged results exit 0 (`--allow-invalid`).
    allowed: bool,
}

impl Reference {
    /// The reference crash's validity, as the summary's section (empty for a file).
    pub fn validity_section(&self) -> String {
        self.validity.as_ref().map_or_else(String::new, |v| {
            crash_cmd::validity_section(&[("reference crash", v)], self.allowed)
        })
    }

    /// How the run ends: flagged (exit 3) when the reference crash is, unless allowed.
    pub fn status(&self) -> Status {
        let flagged = self.validity.as_ref().is_some_and(|v| !v.is_valid());
        Status::of(flagged, self.allowed)
    }
}

/// The reference responses `args` name.
pub fn responses(args: &Args) -> Result<Reference, String> {
    let allowed = args.allow_invalid;
    if let Some(path) = &args.reference_data {
        let iso_mme = path.is_dir()
            || path
                .extension()
                .is_some_and(|e| e.eq_ignore_ascii_case("mme") || e.eq_ignore_ascii_case("zip"));
        let responses = if iso_mme {
            // An ISO-MME test: the channels the project's crash writes (`crash`'s
            // `*_iso.zip`).
            Test::open(path)
                .map_err(AnalysisError::from)
                .and_then(|test| reference_responses(&test, &ResponseCodes::PROJECT))
        } else {
            Responses::read_csv(path).map_err(AnalysisError::from)
        }
        .map_err(|e| e.to_string())?;
        check_scorable(&responses).map_err(|e| format!("{}: {e}", path.display()))?;
        return Ok(Reference {
            responses,
            label: format!("`{}`", path.display()),
            validity: None,
            allowed,
        });
    }
    let system = crate::pulse_angle::system(&args.reference_model, None, args.pulse_angle)?;
    let options = RecordOptions {
        sign: crash_cmd::pulse_sign(args.pulse_sign),
        ..RecordOptions::default()
    };
    let pulse = crash_cmd::load_pulse(&args.pulse, &options)?.pulse;
    let crash = run_crash(
        &system,
        &pulse,
        &Restraint::paper_controller(),
        &Default::default(),
    )
    .map_err(|e| format!("reference crash: {e}"))?;
    let validity = check_validity(&crash, &ValidityLimits::default());
    let label = format!(
        "the `{}` model's controlled crash on `{}`{}",
        args.reference_model,
        args.pulse.display(),
        args.pulse_angle
            .map_or(String::new(), |a| format!(" at {a:+.1} deg"))
    );
    let responses = crash_responses(&crash, &label).map_err(|e| e.to_string())?;
    Ok(Reference {
        responses,
        label,
        validity: Some(validity),
        allowed,
    })
}

/// Refuses reference responses from a file that the fit and the sensitivity analysis cannot
/// score: fewer than three samples, or samples too far apart for the chest's CFC 180 filter
/// (with either filter constant), or a chest deceleration or belt displacement that is zero
/// throughout (their errors are relative to their peaks).
fn check_scorable(r: &Responses) -> Result<(), String> {
    if r.time.len() < 3 {
        return Err(format!(
            "{} samples; the CFC filters need at least 3",
            r.time.len()
        ));
    }
    let rate = 1.0 / occupant_runtime::csv_io::median_step(&r.time);
    let min = ChannelFrequencyClass::Cfc180.min_sample_rate(FilterConstant::Iso6487);
    if rate <= min {
        return Err(format!(
            "samples at {rate:.4} Hz (the median step); the chest's CFC 180 filter needs more \
             than {min:.0} Hz"
        ));
    }
    for (column, values) in [("a_chest", &r.chest), ("x_belt", &r.belt_displacement)] {
        if values.iter().all(|&v| v == 0.0) {
            return Err(format!(
                "column `{column}` is zero on every row: the errors are relative to its peak"
            ));
        }
    }
    Ok(())
}
