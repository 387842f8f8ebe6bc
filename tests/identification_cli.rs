//! `fit`, `sensitivity`, `robustness` and parameter files through the `occupant` binary: the
//! files they promise, a fitted parameter file that `crash` accepts, and bad input (a malformed
//! reference CSV or parameter file, a missing fit) rejected with the file and line, a non-zero
//! exit and nothing written. No Symbolica here.

use std::path::Path;

mod common;
use common::{occupant_into, scratch, stderr};

/// The names of the files in `dir`.
fn files(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// A two-parameter fit of the design model to the reference's crash writes its report, figure,
/// data and a parameter file whose values `crash --params-file` then uses.
#[test]
fn fit_writes_a_parameter_file_that_crash_reads() {
    let out = scratch("fit");
    let run = occupant_into(
        &[
            "fit",
            "--parameters",
            "k_belt,beta_dring",
            "--max-iterations",
            "3",
        ],
        &out,
    );
    assert!(run.status.success(), "{}", stderr(&run));
    for file in [
        "fit.md",
        "fit.csv",
        "fig6_fit.svg",
        "fit_parameters.txt",
        "reference_responses.csv",
    ] {
        assert!(out.join(file).is_file(), "no {file}: {:?}", files(&out));
    }
    let report = std::fs::read_to_string(out.join("fit.md")).unwrap();
    assert!(
        report.contains("| k_belt |") && report.contains("| beta_dring |"),
        "{report}"
    );
    let parameters = std::fs::read_to_string(out.join("fit_parameters.txt")).unwrap();
    let assignments: Vec<&str> = parameters.lines().filter(|l| !l.starts_with('#')).collect();
    assert_eq!(assignments.len(), 2, "{parameters}");
    assert!(assignments[0].starts_with("k_belt = "), "{parameters}");

    let crash_out = out.join("crash");
    let params = out.join("fit_parameters.txt");
    let run = occupant_into(
        &[
            "crash",
            "--case",
            "controlled",
            "--params-file",
            params.to_str().unwrap(),
        ],
        &crash_out,
    );
    assert!(run.status.success(), "{}", stderr(&run));
    // The fitted responses are a valid reference: `fit` reads its own export back.
    let run = occupant_into(
        &[
            "fit",
            "--reference-data",
            out.join("reference_responses.csv").to_str().unwrap(),
            "--parameters",
            "beta_dring",
            "--max-iterations",
            "1",
        ],
        &out.join("refit"),
    );
    assert!(run.status.success(), "{}", stderr(&run));
}

/// The multi-start options are validated with their names, before anything runs or is written.
#[test]
fn bad_start_options_are_named() {
    let out = scratch("bad_starts");
    for (option, value) in [("--starts", "0"), ("--refined", "0"), ("--seed", "one")] {
        let run_out = out.join(option.trim_start_matches('-'));
        let run = occupant_into(&["fit", option, value], &run_out);
        assert!(!run.status.success());
        let message = stderr(&run);
        assert!(message.contains(option), "{message}");
        assert!(!run_out.exists(), "{:?}", files(&run_out));
    }
}

#[test]
fn a_malformed_reference_file_is_named_with_its_line() {
    let out = scratch("bad_reference");
    let data = out.join("sled.csv");
    std::fs::write(
        &data,
        "t [ms],a_chest [g],x_belt [mm],F_belt [kN],a_vehicle [g]\n0,0,0,0,0\n0.1,1,0.5,0.2,1\n0.2,two,1,0.4,2\n",
    )
    .unwrap();
    let run_out = out.join("run");
    let run = occupant_into(
        &["fit", "--reference-data", data.to_str().unwrap()],
        &run_out,
    );
    assert!(!run.status.success());
    let message = stderr(&run);
    assert!(
        message.contains("sled.csv:4:") && message.contains("two"),
        "{message}"
    );
    assert!(!message.contains("panicked"), "{message}");
    assert!(
        !run_out.exists() || files(&run_out).is_empty(),
        "{:?}",
        files(&run_out)
    );
}

#[test]
fn a_malformed_parameter_file_is_named_with_its_line() {
    let out = scratch("bad_parameters");
    let params = out.join("p.txt");
    std::fs::write(&params, "# fitted\nk_belt = 1.6e5\nbeta_dring = lots\n").unwrap();
    let run_out = out.join("run");
    let run = occupant_into(
        &["crash", "--params-file", params.to_str().unwrap()],
        &run_out,
    );
    assert!(!run.status.success());
    let message = stderr(&run);
    assert!(
        message.contains("p.txt:3:") && message.contains("lots"),
        "{message}"
    );
    std::fs::write(&params, "k_nothing = 1\n").unwrap();
    let run = occupant_into(
        &["crash", "--params-file", params.to_str().unwrap()],
        &run_out,
    );
    assert!(!run.status.success());
    assert!(stderr(&run).contains("k_nothing"), "{}", stderr(&run));
    assert!(!run_out.exists(), "{:?}", files(&run_out));
}

#[test]
fn robustness_needs_a_fit() {
    let out = scratch("robustness");
    let missing = out.join("none.txt");
    let run = occupant_into(
        &["robustness", "--params-file", missing.to_str().unwrap()],
        &out,
    );
    assert!(!run.status.success());
    assert!(
        stderr(&run).contains("run `occupant fit` first"),
        "{}",
        stderr(&run)
    );
    assert!(files(&out).is_empty(), "{:?}", files(&out));
    // An empty parameter file is no fit either.
    let empty = out.join("empty.txt");
    std::fs::write(&empty, "# nothing fitted\n").unwrap();
    let run = occupant_into(
        &["robustness", "--params-file", empty.to_str().unwrap()],
        &out,
    );
    assert!(!run.status.success());
    assert!(
        stderr(&run).contains("empty.txt: no parameter in it"),
        "{}",
        stderr(&run)
    );
    assert_eq!(files(&out), ["empty.txt"]);
}

/// Each scenario's reference crash is checked as `crash` checks its runs: the paper's unlimited
/// controller drives the webbing faster than 20 m/s on the severe bundled pulses (and the
/// reference model's energy balance opens past 1e-2 on some), so those rows say "yes" under
/// "reference flagged", the summary lists the flags with their scenario, and the run exits 3
/// (0 with `--allow-invalid`); the default pulse's crashes are valid for every size. The
/// reference crashes do not depend on the design model's parameters.
#[test]
fn robustness_flags_the_scenarios_whose_reference_crash_is_flagged() {
    let out = scratch("robustness_validity");
    let params = out.join("fit.txt");
    std::fs::write(&params, "k_seat = 6e4\n").unwrap();
    let run = |extra: &[&str], dir: &str| {
        let mut args = vec!["robustness", "--params-file", params.to_str().unwrap()];
        args.extend(extra);
        occupant_into(&args, &out.join(dir))
    };
    let flagged = run(&[], "flagged");
    assert_eq!(flagged.status.code(), Some(3), "{}", stderr(&flagged));
    let csv = std::fs::read_to_string(out.join("flagged/robustness.csv")).unwrap();
    let summary = std::fs::read_to_string(out.join("flagged/robustness.md")).unwrap();
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows.len(), 21);
    for row in &rows {
        let yes = *row.last().unwrap() == "yes";
        let listed = summary.contains(&format!("- `{}`, {}: ", row[0], row[1]));
        assert_eq!(yes, listed, "{row:?}:\n{summary}");
        if row[0].ends_with("frontal_15ms.csv") {
            assert!(!yes, "{row:?}");
        }
    }
    assert!(rows.iter().any(|r| *r.last().unwrap() == "yes"));
    assert!(summary.contains("payout rate beyond"), "{summary}");
    let allowed = run(&["--allow-invalid"], "allowed");
    assert_eq!(allowed.status.code(), Some(0), "{}", stderr(&allowed));
}

/// The sensitivity analysis of the design model on the reference's inputs: a row per parameter
/// and per element in the CSV, the flagged ones in the report, and the figure.
#[test]
fn sensitivity_writes_its_table_and_figure() {
    let out = scratch("sensitivity");
    let run = occupant_into(&["sensitivity", "--model", "design"], &out);
    assert!(run.status.success(), "{}", stderr(&run));
    let csv = std::fs::read_to_string(out.join("sensitivity.csv")).unwrap();
    let info = occupant_generated::design::INFO;
    let rows = csv.lines().count() - 1;
    let nonzero = info.parameters.iter().filter(|p| p.default != 0.0).count();
    assert_eq!(rows, nonzero + info.elements.len(), "{csv}");
    let report = std::fs::read_to_string(out.join("sensitivity.md")).unwrap();
    assert!(
        report.contains("| belt.dring (pulley friction off) |"),
        "{report}"
    );
    assert!(out.join("fig_sensitivity.svg").is_file());
}
