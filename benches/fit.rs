//! The multi-start fit of the design model's ten uncertain parameters to the reference model's
//! controlled crash on the default pulse, as `occupant fit` runs it, on 2 threads (the budget of
//! issue 17: within 2 minutes on 2 cores). One fit is minutes of work, too long for criterion's
//! ten samples: this harness runs it `OCCUPANT_BENCH_FIT_RUNS` times (default 1) and prints the
//! wall time of each with the replays run and the result.

use std::path::PathBuf;
use std::time::Instant;

use occupant_analysis::crash::{run_crash, CrashSettings, Pulse, Restraint};
use occupant_analysis::identification::{crash_responses, fit, uncertain_parameters, FitSettings};
use occupant_runtime::System;

fn main() {
    // `cargo bench` passes `--bench`; a filter that names another benchmark skips this one.
    if std::env::args()
        .skip(1)
        .any(|a| !a.starts_with('-') && !"fit/design_to_reference/2_threads".contains(&a))
    {
        return;
    }
    let runs: usize = std::env::var("OCCUPANT_BENCH_FIT_RUNS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1);
    let pulse = Pulse::read_csv(
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("model-spec/pulses/frontal_15ms.csv"),
    )
    .expect("the default pulse");
    let model = |name| System::new(occupant_generated::model(name).expect("generated"));
    let crash = run_crash(
        &model("reference"),
        &pulse,
        &Restraint::paper_controller(),
        &CrashSettings::default(),
    )
    .expect("the reference crash runs");
    let data = crash_responses(&crash, "reference").expect("responses");
    let system = model("design");
    let parameters = uncertain_parameters(&system);
    let settings = FitSettings {
        threads: 2,
        ..FitSettings::default()
    };
    for run in 1..=runs {
        let start = Instant::now();
        let result = fit(&system, &data, &parameters, &settings, &|_| {}).expect("fits");
        println!(
            "fit/design_to_reference/2_threads run {run}/{runs}: {:.1} s, {} starts, {} replays; \
             chest {:.2} -> {:.2} %, belt {:.2} -> {:.2} %, cost {:.4e} (within {:.1e})",
            start.elapsed().as_secs_f64(),
            settings.starts,
            result.evaluations,
            100.0 * result.before.chest_error,
            100.0 * result.after.chest_error,
            100.0 * result.before.belt_error,
            100.0 * result.after.belt_error,
            result.cost_after,
            result.cost_tolerance
        );
    }
}
