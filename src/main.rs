//! `occupant`: generate model code from specs, simulate generated models, evaluate their
//! equations at a given state, crash, linearize and estimate (the pipeline, by default), and
//! export a model as an FMU.

use std::path::{Path, PathBuf};

use std::process::ExitCode;

use clap::{Parser, Subcommand, ValueEnum};

mod console;
mod crash_cmd;
mod estimate_loop_report;
mod eval;
mod eval_state;
mod figures;
mod fit_cmd;
mod fmu_cmd;
mod kalman_args;
mod linear_export;
mod linearize_cmd;
mod oblique_cmd;
mod option_check;
mod output_dir;
mod parameter_file;
mod parameter_text;
mod pipeline_cmd;
mod progress;
mod pulse_angle;
mod reference_args;
mod report;
mod robustness_cmd;
mod sensitivity_cmd;
mod simulate_cmd;

#[derive(Parser)]
#[command(
    name = "occupant",
    version,
    about = "Control-oriented occupant and restraint models"
)]
struct Cli {
    /// With no command: `pipeline` on the default model and pulse.
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Regenerate generated/ from specs (what the build step does when a spec changes); needs
    /// the `regenerate` feature, which compiles the generator and Symbolica.
    Generate {
        /// Spec files; default: every model-spec/*.yaml.
        specs: Vec<PathBuf>,
        /// Output crate directory.
        #[arg(long, default_value = "generated")]
        out: PathBuf,
        /// Write nothing; fail if any generated file differs from a fresh generation.
        #[arg(long)]
        check: bool,
    },
    /// Simulate a generated model and write the trajectory as CSV.
    Simulate(simulate_cmd::Args),
    /// The whole paper (the default): crash, linearization scan, Bode, observability, Kalman
    /// design, LTI estimator and EKF, with CSV, SVG figures and a summary.
    Pipeline(pipeline_cmd::Args),
    /// The frontal crash, controlled and uncontrolled: CSV, SVG figures and a summary.
    Crash(crash_cmd::Args),
    /// The LTI model about one instant of the controlled crash, as JSON and CSV.
    Linearize(linearize_cmd::Args),
    /// Sensitivity analysis: every parameter perturbed and every element switched off, open
    /// loop on a reference run's belt force and pulse.
    Sensitivity(sensitivity_cmd::Args),
    /// Fit the design model's uncertain parameters to reference responses.
    Fit(fit_cmd::Args),
    /// The fitted design model against the reference on other pulses and occupant sizes.
    Robustness(robustness_cmd::Args),
    /// The planar and the spatial design models' estimators and controllers in the spatial
    /// reference model's crash at several pulse angles.
    Oblique(oblique_cmd::Args),
    /// The model as an FMI 3.0 FMU, Model Exchange and Co-Simulation (modelDescription.xml and
    /// the library).
    Fmu(fmu_cmd::Args),
    /// Print M, k, Q_nc, qdd, the outputs, the energies and the Jacobians at a state as JSON.
    Eval {
        /// The spec of the model (its generated code must be up to date); or `--model`.
        #[arg(required_unless_present = "model", conflicts_with = "model")]
        spec: Option<PathBuf>,
        /// The generated model, by name, as every other command takes it.
        #[arg(long)]
        model: Option<String>,
        /// JSON file with `q`, `qd`, `u` (arrays or objects by name) and optional `parameters`.
        #[arg(long)]
        state: PathBuf,
    },
}

/// The exit status of a run whose results are flagged (README, "Validity of a result"); 1 is
/// an error, 2 a usage error.
const FLAGGED: u8 = 3;

/// Integrators the CLI offers.
#[derive(Clone, Copy, ValueEnum)]
pub enum Integrator {
    /// Fixed-step classic Runge-Kutta 4.
    Rk4,
    /// Adaptive Dormand-Prince 5(4).
    Dopri,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let command = cli
        .command
        .unwrap_or_else(|| Command::Pipeline(pipeline_cmd::Args::default()));
    let valid = |result: Result<(), String>| result.map(|()| crash_cmd::Status::Valid);
    let result = match command {
        Command::Pipeline(args) => pipeline_cmd::run(&args),
        Command::Crash(args) => crash_cmd::run(&args),
        Command::Linearize(args) => linearize_cmd::run(&args),
        Command::Sensitivity(args) => sensitivity_cmd::run(&args),
        Command::Fit(args) => fit_cmd::run(&args),
        Command::Robustness(args) => robustness_cmd::run(&args),
        Command::Oblique(args) => oblique_cmd::run(&args),
        Command::Generate { specs, out, check } => valid(generate(specs, &out, check)),
        Command::Simulate(args) => valid(simulate_cmd::run(&args)),
        Command::Fmu(args) => valid(fmu_cmd::run(&args)),
        Command::Eval { spec, model, state } => {
            valid(eval::run(spec.as_deref(), model.as_deref(), &state))
        }
    };
    match result {
        Ok(crash_cmd::Status::Valid) => ExitCode::SUCCESS,
        Ok(crash_cmd::Status::Flagged) => {
            console::note(format_args!(
                "flagged: some results are outside the model's range or implausible (see \
                 \"Validity\" in the summary); exit status {FLAGGED} (--allow-invalid exits 0)"
            ));
            ExitCode::from(FLAGGED)
        }
        Err(message) => {
            console::note(format_args!("error: {}", with_roles_line(message)));
            ExitCode::FAILURE
        }
    }
}

/// A missing role's message with the line where the role goes in the spec: that of its
/// `roles:` section, or the spec's last line when it has none. The generated metadata names the
/// spec's file but carries no line numbers (an edit elsewhere in the spec would change them), so
/// the line is read here from `model-spec/`, where the CLI's models come from.
fn with_roles_line(message: String) -> String {
    let Some(start) = message.find("declares no roles.") else {
        return message;
    };
    let Some(file) = message[start..]
        .split(|c: char| c.is_whitespace() || c == ',' || c == '(' || c == ')')
        .find(|w| w.ends_with(".yaml"))
    else {
        return message;
    };
    let Ok(text) = std::fs::read_to_string(Path::new("model-spec").join(file)) else {
        return message;
    };
    match text.lines().position(|l| l.starts_with("roles:")) {
        Some(n) => format!("{message} (model-spec/{file}, `roles:` on line {})", n + 1),
        None => format!(
            "{message} (model-spec/{file} ends on line {})",
            text.lines().count()
        ),
    }
}

#[cfg(feature = "regenerate")]
fn generate(specs: Vec<PathBuf>, out: &Path, check: bool) -> Result<(), String> {
    let changed = occupant_codegen::run(&specs, out, check).map_err(|e| e.to_string())?;
    for path in &changed {
        console::note(format_args!("wrote {}", path.display()));
    }
    if check {
        console::note(format_args!("{} is up to date", out.display()));
    }
    Ok(())
}

/// Without the generator: the command that builds it.
#[cfg(not(feature = "regenerate"))]
fn generate(_: Vec<PathBuf>, _: &Path, _: bool) -> Result<(), String> {
    Err(
        "generate: this build of the CLI has no generator (it needs Symbolica): run `cargo run \
         --release --features regenerate -- generate ...` (it compiles Symbolica the first \
         time, about 10 minutes on 2 cores), or `cargo run --release -p occupant-codegen --bin \
         generate -- ...`"
            .to_owned(),
    )
}

#[cfg(test)]
mod tests {
    /// clap's own consistency checks of every command (they run only in debug builds otherwise,
    /// on first use).
    #[test]
    fn command_line_is_consistent() {
        use clap::CommandFactory;
        super::Cli::command().debug_assert();
    }
}
