//! A measured crash record through every analysis of the CLI: NHTSA test 10146 (2018 Toyota
//! Camry, full frontal rigid barrier at 57 km/h, 10 kHz from -50 to 300 ms with the lab's noise
//! and the rebound; `tests/data/records/SOURCES.md`), as `model-spec/pulses/nhtsa10146_camry.csv`.
//! Each run exits 0 with plausible figures or is flagged (exit status 3) with the quantity and
//! the time; the faults of a record have their documented outcome; the pipeline runs from any
//! directory.

mod common;
use common::{occupant_into, refused, scratch, stderr};

const RECORD: &str = "model-spec/pulses/nhtsa10146_camry.csv";

/// A fit of a few iterations: what the tests of the fit's inputs and outputs need.
const QUICK_FIT: [&str; 8] = [
    "--starts",
    "2",
    "--refined",
    "1",
    "--explore-iterations",
    "2",
    "--max-iterations",
    "2",
];

/// The record negated into `dir/ax.csv`: the vehicle's x acceleration, the lab's (SAE J211)
/// sign, negative in a frontal crash.
fn negated_record(dir: &std::path::Path) -> std::path::PathBuf {
    let text =
        std::fs::read_to_string(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(RECORD))
            .unwrap();
    let mut negated = String::from("t [s],ax [g]\n");
    for line in text.lines().skip(1) {
        let (t, a) = line.split_once(',').unwrap();
        negated += &format!("{t},{}\n", -a.parse::<f64>().unwrap());
    }
    let file = dir.join("ax.csv");
    std::fs::write(&file, negated).unwrap();
    file
}

/// The number after `label` in `text`.
fn number_after(text: &str, label: &str) -> f64 {
    let rest = &text[text
        .find(label)
        .unwrap_or_else(|| panic!("no '{label}' in:\n{text}"))
        + label.len()..];
    let number: String = rest
        .trim_start_matches(|c: char| !(c.is_ascii_digit() || c == '-'))
        .chars()
        .take_while(|c| c.is_ascii_digit() || *c == '.' || *c == '-')
        .collect();
    number
        .parse()
        .unwrap_or_else(|_| panic!("'{number}' after '{label}' in:\n{text}"))
}

/// The peak chest acceleration (g) of the summary's row `case`.
fn peak_of(summary: &str, case: &str) -> f64 {
    let row = summary
        .lines()
        .find(|l| l.starts_with(&format!("| {case} |")))
        .unwrap_or_else(|| panic!("no row {case} in:\n{summary}"));
    row.split('|').nth(2).unwrap().trim().parse().unwrap()
}

#[test]
fn the_measured_record_crashes_with_every_feedback_and_actuator() {
    for feedback in ["truth", "lti", "ekf"] {
        for actuator in ["none", "car"] {
            let out = scratch(&format!("record-{feedback}-{actuator}"));
            let run = occupant_into(
                &[
                    "crash",
                    "--pulse",
                    RECORD,
                    "--feedback",
                    feedback,
                    "--actuator",
                    actuator,
                ],
                &out,
            );
            let code = run.status.code();
            let summary = std::fs::read_to_string(out.join("summary.md"))
                .unwrap_or_else(|_| panic!("{feedback}/{actuator}: {}", stderr(&run)));
            println!("{feedback}/{actuator}: exit {code:?}\n{summary}");
            assert!(
                code == Some(0) || code == Some(3),
                "{feedback}/{actuator}: {}",
                stderr(&run)
            );
            // The window: the trigger within the first milliseconds of the crash, the end of the
            // deceleration at the vehicle's separation from the barrier (about 110-120 ms).
            let trigger = number_after(&summary, "trigger at");
            let end = number_after(&summary, "(its return to zero) at");
            assert!((0.0..10.0).contains(&trigger), "trigger {trigger}");
            assert!((90.0..150.0).contains(&end), "end {end}");
            // The record's zero offset reported; the delta-v with the rebound about 18.5 m/s.
            assert!(summary.contains("pre-trigger rows) removed"), "{summary}");
            let flagged = summary.contains("**Flagged");
            assert_eq!(flagged, code == Some(3), "{summary}");
            if !flagged {
                for case in ["uncontrolled", "controlled"] {
                    let peak = peak_of(&summary, case);
                    assert!((10.0..120.0).contains(&peak), "{case}: {peak} g");
                }
            }
        }
    }
}

#[test]
fn a_flagged_run_exits_3_unless_allowed_and_says_why() {
    // 5 cm of travel: the reference cannot keep the chest within it, so the excursion passes
    // the available travel and the run is flagged.
    let run_of = |command: &'static str, dir: &str, extra: &[&str]| {
        let out = scratch(dir);
        let mut args = vec![
            command,
            "--pulse",
            RECORD,
            "--travel",
            "0.05",
            "--case",
            "controlled",
        ];
        args.extend(extra);
        let run = occupant_into(&args, &out);
        let summary = std::fs::read_to_string(out.join("summary.md")).unwrap();
        (run, summary)
    };
    let (run, summary) = run_of("crash", "record-flagged", &[]);
    assert_eq!(run.status.code(), Some(3), "{}", stderr(&run));
    assert!(
        summary.contains("chest excursion beyond 0.05000 m from")
            && summary.contains("exits with status 3"),
        "{summary}"
    );
    assert!(stderr(&run).contains("--allow-invalid"));
    let (run, summary) = run_of("crash", "record-allowed", &["--allow-invalid"]);
    assert_eq!(run.status.code(), Some(0), "{}", stderr(&run));
    assert!(summary.contains("exits 0 (--allow-invalid)"), "{summary}");
    // A linearization about the flagged crash says so too.
    let (run, summary) = run_of("linearize", "record-linearized", &[]);
    assert_eq!(run.status.code(), Some(3), "{}", stderr(&run));
    assert!(
        summary.contains("chest excursion beyond 0.05000 m from"),
        "{summary}"
    );
}

#[test]
fn the_record_in_the_wrong_sign_is_refused_with_how_to_flip_it() {
    // The lab's own sign: the vehicle's x acceleration (negative in a frontal crash).
    let dir = scratch("record-sign");
    let file = negated_record(&dir);
    let file = file.to_str().unwrap();
    let out = dir.join("out");
    let run = occupant_into(&["crash", "--pulse", file], &out);
    refused(&run, &["speeds up", "--pulse-sign flip", "ax.csv"]);
    assert!(!out.exists());
    let run = occupant_into(
        &[
            "crash",
            "--pulse",
            file,
            "--pulse-sign",
            "flip",
            "--case",
            "uncontrolled",
        ],
        &out,
    );
    assert!(run.status.code() == Some(0) || run.status.code() == Some(3));
    let summary = std::fs::read_to_string(out.join("summary.md")).unwrap();
    assert!(summary.contains("negated (--pulse-sign flip)"), "{summary}");
}

#[test]
fn a_header_in_other_words_is_refused_naming_the_accepted_form() {
    let dir = scratch("record-header");
    let file = dir.join("lab.csv");
    std::fs::write(&file, "t_s,accel_mps2\n0,0\n0.001,1\n").unwrap();
    let run = occupant_into(
        &["crash", "--pulse", file.to_str().unwrap()],
        &dir.join("out"),
    );
    refused(&run, &["lab.csv, line 1", "t [s],a [m/s^2]", "[ms]", "[g]"]);
}

#[test]
fn the_pipeline_runs_on_the_record_from_any_directory() {
    // From a directory without model-spec/: no hidden read of a bundled file.
    let dir = scratch("record-pipeline");
    let record = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(RECORD);
    let out = dir.join("out");
    let run = std::process::Command::new(env!("CARGO_BIN_EXE_occupant"))
        .args(["pipeline", "--pulse", record.to_str().unwrap(), "--out"])
        .arg(&out)
        .current_dir(&dir)
        .output()
        .unwrap();
    let code = run.status.code();
    assert!(code == Some(0) || code == Some(3), "{}", stderr(&run));
    let summary = std::fs::read_to_string(out.join("summary.md")).unwrap();
    println!("{summary}");
    // The selected operating point is detectable, the skipped ones are named.
    assert!(summary.contains("among the detectable points"), "{summary}");
    assert!(summary.contains("designed once"), "{summary}");
    // The LTI estimator's error is an error, not a divergence of an undetectable design.
    let lti = summary
        .lines()
        .find(|l| l.starts_with("| LTI (paper) |"))
        .expect("the estimator table");
    let error: f64 = lti.split('|').nth(2).unwrap().trim().parse().unwrap();
    assert!(error.is_finite() && error < 200.0, "{lti}");
    assert!(summary.contains("ISO 18571"), "{summary}");
    // And the default pulse from there too (it is built in).
    let out = dir.join("default");
    let run = std::process::Command::new(env!("CARGO_BIN_EXE_occupant"))
        .args(["crash", "--case", "uncontrolled", "--out"])
        .arg(&out)
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(run.status.success(), "{}", stderr(&run));
}

#[test]
fn fit_runs_on_the_record_and_on_reference_data_of_it() {
    // The reference model's controlled crash on the record as the reference (the record has
    // no belt channels), then its responses as reference data: a record's length, pre-trigger
    // and rebound through the replays both ways. The reference crash leaves its declared
    // ranges in the rebound, after the crash window, as the crash on the record does: the fit
    // is written and flagged (exit 3); the data, read from a file, are not checked.
    let dir = scratch("record-fit");
    let first = dir.join("model");
    let mut args = vec!["fit", "--pulse", RECORD];
    args.extend(QUICK_FIT);
    let run = occupant_into(&args, &first);
    assert_eq!(run.status.code(), Some(3), "{}", stderr(&run));
    let fit = std::fs::read_to_string(first.join("fit.md")).unwrap();
    assert!(fit.contains("ISO/TS 18571"), "{fit}");
    assert!(
        fit.contains("- reference crash: coordinate ") && fit.contains("(after the crash window)"),
        "{fit}"
    );
    let data = first.join("reference_responses.csv");
    let mut args = vec!["fit", "--reference-data", data.to_str().unwrap()];
    args.extend(QUICK_FIT);
    let run = occupant_into(&args, &dir.join("data"));
    assert!(run.status.success(), "{}", stderr(&run));
}

#[test]
fn a_crash_written_as_an_iso_mme_test_drives_a_crash_and_a_fit() {
    // The crash's own ISO-MME test: its vehicle channel (-w, SAE J211) as `--pulse TEST:CODE`
    // gives the pulse it was driven by, and the test as `fit --reference-data`.
    let dir = scratch("record-iso-mme");
    let first = dir.join("first");
    // Flagged (the rebound leaves the ranges of motion), allowed: the test is about the files.
    let run = occupant_into(
        &[
            "crash",
            "--pulse",
            RECORD,
            "--case",
            "uncontrolled",
            "--allow-invalid",
        ],
        &first,
    );
    assert!(run.status.code() == Some(0), "{}", stderr(&run));
    let test = first.join("uncontrolled_iso.zip");
    let selection = format!("{}:10VEHCCG0000ACX?", test.display());
    let second = dir.join("second");
    // Already filtered at CFC 60 once: as recorded this time.
    let run = occupant_into(
        &[
            "crash",
            "--pulse",
            &selection,
            "--case",
            "uncontrolled",
            "--pulse-filter",
            "none",
            "--allow-invalid",
        ],
        &second,
    );
    assert!(run.status.code() == Some(0), "{}", stderr(&run));
    let summary = |dir: &std::path::Path| std::fs::read_to_string(dir.join("summary.md")).unwrap();
    let (a, b) = (summary(&first), summary(&second));
    let dv = |s: &str| number_after(s, "delta-v");
    assert!((dv(&a) - dv(&b)).abs() < 0.02, "{a}\n{b}");
    assert!((peak_of(&a, "uncontrolled") - peak_of(&b, "uncontrolled")).abs() < 0.2);
    let run = occupant_into(
        &[
            "fit",
            "--reference-data",
            test.to_str().unwrap(),
            "--starts",
            "1",
            "--refined",
            "1",
            "--explore-iterations",
            "1",
            "--max-iterations",
            "1",
        ],
        &dir.join("fit"),
    );
    assert!(run.status.success(), "{}", stderr(&run));
    // A channel that is not there is refused with the codes that are.
    let missing = format!("{}:10VEHCCG0000ACY0", test.display());
    let run = occupant_into(&["crash", "--pulse", &missing], &dir.join("missing"));
    // The codes that are: the chest's, the belt's, the vehicle's, and the head's and the
    // pelvis's that the design model's roles name.
    refused(
        &run,
        &[
            "10VEHCCG0000ACY0",
            "11CHST000000ACX0",
            "11SEBE0000B1FO0D",
            "11HEAD000000ACR0",
            "11PELV000000ACZ0",
        ],
    );
}

/// The reference crash of `fit` and `sensitivity` is checked as `crash` checks its runs: on a
/// 40 g half-sine the reference model leaves its declared joint ranges, so both write their
/// files with the flags in a "Validity" section and exit with status 3 (0 with
/// `--allow-invalid`); and a record in the lab's sign is refused with how to flip it, and
/// accepted with `--pulse-sign flip`, as `crash` does.
#[test]
fn the_reference_crash_of_fit_and_sensitivity_is_checked_and_takes_the_pulse_sign() {
    let dir = scratch("reference-validity");
    let severe = "half-sine:40:0.08";
    let fit = |extra: &[&str], out: &str| {
        let mut args = vec!["fit"];
        args.extend(QUICK_FIT);
        args.extend(extra);
        let out = dir.join(out);
        let run = occupant_into(&args, &out);
        (
            run,
            std::fs::read_to_string(out.join("fit.md")).unwrap_or_default(),
        )
    };
    let (run, summary) = fit(&["--pulse", severe], "flagged");
    assert_eq!(run.status.code(), Some(3), "{}", stderr(&run));
    assert!(
        summary.contains("## Validity")
            && summary.contains("- reference crash: coordinate ")
            && summary.contains("exits with status 3"),
        "{summary}"
    );
    assert!(stderr(&run).contains("--allow-invalid"));
    let (run, summary) = fit(&["--pulse", severe, "--allow-invalid"], "allowed");
    assert_eq!(run.status.code(), Some(0), "{}", stderr(&run));
    assert!(summary.contains("exits 0 (--allow-invalid)"), "{summary}");
    // The default pulse's reference crash is valid: the section says so, and the fit exits 0.
    let (run, summary) = fit(&[], "valid");
    assert_eq!(run.status.code(), Some(0), "{}", stderr(&run));
    assert!(
        summary.contains("Every result is within the model's range"),
        "{summary}"
    );

    let out = dir.join("sensitivity");
    let run = occupant_into(&["sensitivity", "--pulse", severe, "--threads", "2"], &out);
    assert_eq!(run.status.code(), Some(3), "{}", stderr(&run));
    let summary = std::fs::read_to_string(out.join("sensitivity.md")).unwrap();
    assert!(
        summary.contains("- reference crash: coordinate "),
        "{summary}"
    );

    let file = negated_record(&dir);
    let file = file.to_str().unwrap();
    for command in ["fit", "sensitivity"] {
        let out = dir.join(format!("{command}-sign"));
        let run = occupant_into(&[command, "--pulse", file], &out);
        refused(&run, &["speeds up", "--pulse-sign flip", "ax.csv"]);
        assert!(!out.exists());
    }
    // Flipped back, it is the record: the reference crash's responses are the same numbers.
    let (run, summary) = fit(&["--pulse", file, "--pulse-sign", "flip"], "flipped");
    assert!(matches!(run.status.code(), Some(0 | 3)), "{}", stderr(&run));
    assert!(summary.contains("ax.csv"), "{summary}");
    let (run, _) = fit(&["--pulse", RECORD], "recorded");
    assert!(matches!(run.status.code(), Some(0 | 3)), "{}", stderr(&run));
    let responses =
        |out: &str| std::fs::read_to_string(dir.join(out).join("reference_responses.csv")).unwrap();
    assert_eq!(responses("flipped"), responses("recorded"));
}
