//! `occupant fmu`: a generated model as an FMI 3.0 FMU (Model Exchange and Co-Simulation).

use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Model name (the spec's `name`), e.g. design.
    #[arg(long)]
    model: String,
    /// Where to write the FMU; default `out/MODEL.fmu`. A regular file there is replaced.
    #[arg(long)]
    out: Option<PathBuf>,
    /// The FMU library to package (`liboccupant_fmu.so`, the `occupant-fmu` crate's cdylib);
    /// default: the one built beside this executable, in its cargo profile's folder.
    #[arg(long)]
    library: Option<PathBuf>,
}

pub fn run(args: &Args) -> Result<(), String> {
    let model = crate::parameter_file::system(&args.model, None, &[])
        .map_err(|e| format!("--model: {e}"))?
        .model();
    let library = match &args.library {
        Some(path) => path.clone(),
        None => {
            let exe = std::env::current_exe().map_err(|e| {
                format!("cannot locate this executable to find the FMU library: {e}")
            })?;
            let dir = exe.parent().unwrap_or(&exe);
            occupant_fmu::locate_library(dir).map_err(|e| e.to_string())?
        }
    };
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(format!("{}.fmu", args.model)));
    occupant_fmu::write_fmu(model, &library, &out).map_err(|e| match e {
        occupant_fmu::Error::Io {
            action: occupant_fmu::READ_LIBRARY,
            ..
        } if args.library.is_some() => format!("--library: {e}"),
        _ => e.to_string(),
    })?;
    let info = model.info();
    crate::console::note(format_args!(
        "wrote {} (FMI 3.0 Model Exchange and Co-Simulation: {} continuous states, {} inputs, {} outputs, {} tunable parameters; binary for {} from {})",
        out.display(),
        2 * info.nq(),
        info.nu(),
        info.ny(),
        info.np(),
        occupant_fmu::platform_tuple(),
        library.display()
    ));
    Ok(())
}
