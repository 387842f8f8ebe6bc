//! The main job and `linearize` through the `occupant` binary: the files they promise, the
//! summary's sections and numbers that must parse, and bad input rejected with a message, a
//! non-zero exit and no summary written. No Symbolica here (the binary only runs it for
//! `generate`).

mod common;
use common::{occupant_into, refused, scratch};

/// The number after `label` in `text`, e.g. the percentage in a table row.
fn number_after(text: &str, label: &str) -> f64 {
    let rest = &text[text
        .find(label)
        .unwrap_or_else(|| panic!("no '{label}' in:\n{text}"))..];
    let rest = &rest[label.len()..];
    let number: String = rest
        .trim_start_matches(|c: char| !(c.is_ascii_digit() || c == '-'))
        .chars()
        .take_while(|c| c.is_ascii_digit() || *c == '.' || *c == '-' || *c == 'e')
        .collect();
    number
        .parse()
        .unwrap_or_else(|_| panic!("'{number}' after '{label}'"))
}

#[test]
fn pipeline_writes_every_artifact_and_a_consistent_summary() {
    let out = scratch("pipeline");
    let run = occupant_into(&["pipeline"], &out);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    for file in [
        "uncontrolled.csv",
        "controlled.csv",
        "fig2_pulse.svg",
        "fig4_crash.svg",
        "linearization_scan.csv",
        "linear_model.json",
        "linear_model.csv",
        "bode.csv",
        "fig7_bode.svg",
        "fig8_open_loop.svg",
        "observability.csv",
        "estimator.csv",
        "fig10_estimator.svg",
        "summary.md",
        "report.html",
    ] {
        let path = out.join(file);
        assert!(
            std::fs::metadata(&path)
                .map(|m| m.len() > 0)
                .unwrap_or(false),
            "{} missing or empty",
            path.display()
        );
    }
    let summary = std::fs::read_to_string(out.join("summary.md")).unwrap();
    assert_eq!(
        String::from_utf8_lossy(&run.stdout),
        summary,
        "screen and file differ"
    );
    // The scan has the paper's 15 operating points.
    let scan = std::fs::read_to_string(out.join("linearization_scan.csv")).unwrap();
    assert_eq!(scan.lines().count(), 16);
    // The estimator rows: with the seat's friction, which the LTI model leaves out, the EKF's
    // chest RMS error within 5 % and below the LTI estimator's (the paper's 15 % for the LTI
    // estimator holds without the friction: runtime/analysis/tests/estimation.rs).
    let lti = number_after(&summary, "| LTI (paper) |");
    let ekf = number_after(&summary, "| EKF |");
    assert!(ekf <= 5.0 && ekf < lti, "LTI {lti} %, EKF {ekf} %");
    let residual = number_after(&summary, "relative residual");
    assert!(residual <= 1e-9, "Riccati residual {residual}");
    // The linear model's JSON holds A (22 x 22) and the names.
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("linear_model.json")).unwrap())
            .unwrap();
    assert_eq!(json["A"].as_array().unwrap().len(), 22);
    assert_eq!(json["states"].as_array().unwrap().len(), 22);
    assert_eq!(
        json["outputs_z_y"],
        serde_json::json!(["a_chest_x", "x_belt"])
    );
    loop_runs_are_flagged_by_their_own_figures(&out, &summary);
}

/// The estimate-in-the-loop runs are checked as `crash` checks its runs. Oracle: the figures
/// `estimate_in_loop.csv` exports for each run, against the bounds of "Validity of a result": a
/// chest excursion beyond the 0.30 m of travel, a CFC 180 chest peak beyond 120 g and a CFC 60
/// belt force beyond 22.2 kN are flagged as such, and only then; the summary says how many of
/// the runs its tables mark.
fn loop_runs_are_flagged_by_their_own_figures(out: &std::path::Path, summary: &str) {
    let csv = std::fs::read_to_string(out.join("estimate_in_loop.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let at = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (excursion, peak, force, flagged) = (
        at("chest excursion [m]"),
        at("peak a_chest [g]"),
        at("peak belt force [N]"),
        at("flagged"),
    );
    let (mut ran, mut marked) = (0, 0);
    for line in lines {
        let cells: Vec<&str> = line.split(',').collect();
        let Ok(x) = cells[excursion].parse::<f64>() else {
            continue; // a run that failed
        };
        ran += 1;
        let flags = cells[flagged];
        marked += usize::from(!flags.is_empty());
        for (value, bound, quantity) in [
            (x, 0.30, "chest excursion"),
            (cells[peak].parse().unwrap(), 120.0, "chest resultant"),
            (cells[force].parse().unwrap(), 22_241.0, "belt force"),
        ] {
            assert_eq!(
                value > bound,
                flags.contains(quantity),
                "{quantity} {value} against {bound}: {line}"
            );
        }
    }
    assert!(marked > 0 && marked < ran, "{marked} of {ran}");
    assert!(summary.contains("runs are flagged"), "{summary}");
}

#[test]
fn bad_estimator_settings_fail_cleanly() {
    let out = scratch("pipeline_bad").join("out");
    let run = occupant_into(&["pipeline", "--measurement-noise=-1"], &out);
    refused(&run, &["--measurement-noise"]);
    // Rejected before anything ran or was written.
    assert!(!out.exists(), "{} was created", out.display());
}

#[test]
fn linearize_about_the_crash_state() {
    let out = scratch("linearize");
    let run = occupant_into(&["linearize", "--time", "0.05", "--full-state"], &out);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let csv = std::fs::read_to_string(out.join("linear_model_50.0ms.csv")).unwrap();
    // 22 x 22 + 22 x 2 + 22 x 2 + 2 x 2 entries and the header.
    assert_eq!(csv.lines().count(), 1 + 22 * 22 + 2 * 22 + 2 * 22 + 4);
    // Off the sample grid: an error naming the option, before the crash runs.
    let off = occupant_into(&["linearize", "--time", "0.05003"], &out);
    assert!(!off.status.success());
    let stderr = String::from_utf8_lossy(&off.stderr);
    assert!(
        stderr.contains("--time 0.05003: not a sample time"),
        "{stderr}"
    );
    assert!(!stderr.contains("crash simulated"), "{stderr}");
}

/// Every analysis command takes the model by name: an unknown one is refused with the list of
/// generated models, and a model whose spec declares no roles with the role it lacks.
#[test]
fn analyses_take_the_model_by_name() {
    let out = scratch("model-by-name");
    for command in ["crash", "pipeline", "linearize", "sensitivity", "fit"] {
        let run = occupant_into(&[command, "--model", "no_such_model"], &out);
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert!(!run.status.success(), "{command} accepted an unknown model");
        assert!(
            stderr.contains("unknown model 'no_such_model'") && stderr.contains("design, "),
            "{command}: {stderr}"
        );
    }
    let run = occupant_into(&["crash", "--model", "double_pendulum"], &out);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(!run.status.success());
    assert!(
        stderr.contains("model 'double_pendulum' declares no roles.")
            && stderr.contains("add a top-level `roles:` section")
            && stderr.contains("model-spec/double_pendulum.yaml ends on line"),
        "{stderr}"
    );
    assert!(
        !out.join("summary.md").exists(),
        "a refused crash wrote its summary"
    );
}

/// A pulse of zero deceleration (no crash) has no plateau to track: the summary says so
/// instead of printing an infinite percentage, and has no non-finite number anywhere.
#[test]
fn a_pulse_without_a_plateau_has_no_tracking_error() {
    let out = scratch("no_plateau");
    let run = occupant_into(&["crash", "--pulse", "half-sine:0:0.1"], &out);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let summary = std::fs::read_to_string(out.join("summary.md")).unwrap();
    assert!(summary.contains("| - (no plateau) |"), "{summary}");
    for word in ["inf", "NaN"] {
        assert!(
            !summary
                .split(|c: char| !c.is_alphanumeric())
                .any(|w| w == word),
            "{word} in:\n{summary}"
        );
    }
}

/// `crash --feedback sampled-truth`: the paper's controller reading the true chest
/// deceleration sampled at 10 kHz, its force held between samples (the loop an FMU user closes
/// outside). Oracles: its exported signals follow the sampled law exactly, xi_{k+1} = xi_k +
/// h (a_ref_k - z_k) (forward Euler at the 0.1 ms rows, zero while releasing below zero
/// force), from the sample the controller starts at (its trigger, where xi first moves) to the
/// end, which the continuous loop's do not; and it stays within a few percent of the
/// continuous loop (first order in the period: the README's 1.7 % RMS of the belt force).
#[test]
fn the_sampled_ideal_loop_is_the_sampled_law_on_the_true_chest_deceleration() {
    use occupant_runtime::Signal;
    let column = |csv: &Signal, name: &str| -> Vec<f64> {
        csv.columns()
            .iter()
            .find(|c| c.name() == name)
            .unwrap_or_else(|| panic!("no column {name}"))
            .values()
            .to_vec()
    };
    let run = |feedback: &str| {
        let out = scratch(&format!("sampled_truth_{feedback}"));
        let run = occupant_into(
            &["crash", "--case", "controlled", "--feedback", feedback],
            &out,
        );
        assert!(run.status.success(), "{}", common::stderr(&run));
        Signal::read_csv(out.join("controlled.csv")).unwrap()
    };
    let sampled = run("sampled-truth");
    let continuous = run("truth");
    let h = 1e-4;
    // The largest departure from the sampled law, relative to the largest xi.
    let departure = |csv: &Signal| {
        let (xi, a_ref, z) = (
            column(csv, "xi"),
            column(csv, "a_ref"),
            column(csv, "z_read"),
        );
        let scale = xi.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        let start = (0..xi.len() - 1)
            .find(|&k| xi[k + 1] != xi[k])
            .expect("the controller acts");
        assert!(
            start < xi.len() / 10,
            "the controller starts at row {start}"
        );
        (start..xi.len() - 1)
            .map(|k| {
                let error = a_ref[k] - z[k];
                let step = if xi[k] <= 0.0 && error < 0.0 {
                    0.0
                } else {
                    h * error
                };
                (xi[k + 1] - xi[k] - step).abs() / scale
            })
            .fold(0.0, f64::max)
    };
    let (law_sampled, law_continuous) = (departure(&sampled), departure(&continuous));
    println!("departure from the sampled law: sampled {law_sampled:.2e}, continuous {law_continuous:.2e}");
    assert!(law_sampled < 1e-9, "{law_sampled:e}");
    assert!(law_continuous > 1e-4, "{law_continuous:e}");
    let (u_s, u_c) = (column(&sampled, "u"), column(&continuous, "u"));
    assert_eq!(u_s.len(), u_c.len());
    let peak = u_c.iter().fold(0.0_f64, |m, u| m.max(u.abs()));
    let rms = (u_s
        .iter()
        .zip(&u_c)
        .map(|(a, b)| (a - b).powi(2))
        .sum::<f64>()
        / u_c.len() as f64)
        .sqrt()
        / peak;
    println!(
        "belt force, sampled against continuous: {:.2} % RMS of the peak",
        100.0 * rms
    );
    assert!((0.005..0.03).contains(&rms), "{rms}");
}
