//! The spatial design model (`model-spec/design_3d.yaml`) in the crash: under a frontal pulse its
//! forward motion is design.yaml's within the documented closeness (README, "A spatial occupant
//! in oblique crashes"), an oblique pulse (`--pulse-angle`) throws it sideways, the chest's
//! criteria use its three axes (SAE J211), and the option is refused where it cannot apply.

mod common;

use std::path::Path;

use common::{columns, occupant_into, refused, scratch, stderr};
use occupant_analysis::iso_mme::Test;

/// A crash run's columns by name.
struct Run {
    header: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Run {
    fn read(path: &Path) -> Run {
        let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path:?}: {e}"));
        let (header, rows) = columns(&text);
        Run { header, rows }
    }

    fn column(&self, name: &str) -> Vec<f64> {
        let i = self
            .header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name} in {:?}", self.header));
        self.rows.iter().map(|r| r[i]).collect()
    }

    fn peak(&self, name: &str) -> f64 {
        self.column(name).iter().fold(0.0, |m, x| m.max(x.abs()))
    }
}

/// `crash` of `model` with `extra` options into a scratch directory: its two runs.
fn crash(dir: &str, model: &str, extra: &[&str]) -> [Run; 2] {
    let out = scratch(dir);
    let mut args = vec!["crash", "--model", model, "--allow-invalid"];
    args.extend_from_slice(extra);
    let run = occupant_into(&args, &out);
    assert!(run.status.success(), "{}", stderr(&run));
    ["uncontrolled", "controlled"].map(|case| Run::read(&out.join(format!("{case}.csv"))))
}

fn max_difference(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len(), "the same samples");
    a.iter().zip(b).fold(0.0, |m, (x, y)| m.max((x - y).abs()))
}

/// At 0 degrees the spatial occupant's chest moves forward as the planar one's: within 1 cm at
/// every sample, the peak chest resultant within 5 %. They differ because the belt crosses the
/// chest diagonally and pulls the torso sideways (the span forces differ by a third).
#[test]
fn the_spatial_occupant_moves_forward_as_the_planar_one_in_a_frontal_crash() {
    let planar = crash("oblique_planar", "design", &[]);
    let spatial = crash("oblique_spatial_0", "design_3d", &[]);
    for (case, (p, s)) in ["uncontrolled", "controlled"]
        .iter()
        .zip(planar.iter().zip(&spatial))
    {
        let chest = max_difference(&p.column("chest_x"), &s.column("chest_x"));
        let (peak_p, peak_s) = (
            p.peak("chest_resultant_cfc180"),
            s.peak("chest_resultant_cfc180"),
        );
        let y = s.column("chest_y");
        let lateral = y.iter().fold(0.0f64, |m, v| m.max((v - y[0]).abs()));
        println!(
            "{case}: chest_x within {chest:.4} m, peak chest resultant {peak_s:.1} against \
             {peak_p:.1} m/s^2, the chest's largest sideways move {lateral:.4} m"
        );
        assert!(chest < 0.01, "{case}: chest_x differs by {chest} m");
        assert!(
            (peak_s / peak_p - 1.0).abs() < 0.05,
            "{case}: peak chest resultant {peak_s} against {peak_p}"
        );
    }
}

/// An oblique pulse throws the occupant towards its side: the head moves left at +15 degrees and
/// right at -15, by more than 10 cm; the chest's resultant is formed from its three filtered
/// axes; the ISO-MME test carries the chest's lateral channel and the vehicle's two axes in SAE
/// J211's signs (y to the right).
#[test]
fn an_oblique_pulse_throws_the_occupant_sideways() {
    let mut heads = Vec::new();
    for angle in ["15", "-15"] {
        let dir = format!("oblique_spatial_{angle}");
        let [uncontrolled, _] = crash(&dir, "design_3d", &["--pulse-angle", angle]);
        let summary = std::fs::read_to_string(scratch_path(&dir).join("summary.md")).unwrap();
        for words in [
            format!(
                "# Oblique crash ({:+.1} deg)",
                angle.parse::<f64>().unwrap()
            ),
            "forward, lateral and vertical accelerations".to_owned(),
            "uncontrolled: head lateral excursion".to_owned(),
        ] {
            assert!(
                summary.contains(&words),
                "the summary lacks {words:?}:\n{summary}"
            );
        }
        let y = uncontrolled.column("head_y");
        let moved = y
            .iter()
            .map(|v| v - y[0])
            .fold(0.0f64, |m, v| if v.abs() > m.abs() { v } else { m });
        heads.push(moved);
        let [x, lat, z, r] = [
            "a_chest_x_cfc180",
            "a_chest_y_cfc180",
            "a_chest_z_cfc180",
            "chest_resultant_cfc180",
        ]
        .map(|c| uncontrolled.column(c));
        let worst = (0..r.len())
            .map(|k| (r[k] - (x[k] * x[k] + lat[k] * lat[k] + z[k] * z[k]).sqrt()).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-9, "resultant off by {worst}");
        let lateral = lat.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(
            lateral > 20.0,
            "{angle} deg: lateral chest acceleration only {lateral}"
        );

        // ISO-MME's y is to the right: the lateral channel is the model's y negated.
        let test = Test::open(scratch_path(&dir).join("uncontrolled_iso.zip")).expect("the test");
        let channel = test
            .channel("11CHST000000ACYC")
            .expect("the lateral channel");
        let sign = max_difference(&channel.values, &lat.iter().map(|a| -a).collect::<Vec<_>>());
        assert!(
            sign < 1e-6 * lateral,
            "ACYC is not -a_chest_y_cfc180: {sign}"
        );
        assert!(
            test.channel("11CHST000000ACY0").is_ok(),
            "no raw lateral channel"
        );
        // The vehicle accelerates by -w (cos a, sin a): J211's X is -w cos a, its Y +w sin a.
        let a: f64 = angle.parse::<f64>().unwrap().to_radians();
        let w = uncontrolled.column("w");
        for (code, along) in [
            ("10VEHCCG0000ACX0", -a.cos()),
            ("10VEHCCG0000ACY0", a.sin()),
        ] {
            let channel = test.channel(code).expect("the vehicle's channel");
            let expected: Vec<f64> = w.iter().map(|w| w * along).collect();
            let off = max_difference(&channel.values, &expected);
            assert!(
                off < 1e-6 * 400.0,
                "{code} is not w times {along}: off by {off}"
            );
        }
    }
    println!("head's largest sideways move: {heads:?} m at +15 and -15 deg");
    assert!(heads[0] > 0.1 && heads[1] < -0.1, "{heads:?}");
}

fn scratch_path(name: &str) -> std::path::PathBuf {
    std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name)
}

/// `--pulse-angle` needs a model whose field's direction is written in a parameter, a finite
/// angle within that parameter's bounds, and no second value of the same parameter; a refused
/// run writes nothing.
#[test]
fn the_pulse_angle_is_refused_where_it_cannot_apply() {
    let out = scratch("oblique_refused").join("out");
    let crash = |args: &[&str]| {
        let mut all = vec!["crash"];
        all.extend_from_slice(args);
        occupant_into(&all, &out)
    };
    refused(
        &crash(&["--model", "design", "--pulse-angle", "15"]),
        &["declares no roles.pulse_angle", "design.yaml"],
    );
    refused(
        &crash(&[
            "--model",
            "design_3d",
            "--pulse-angle",
            "15",
            "--param",
            "pulse_angle=0.1",
        ]),
        &["--pulse-angle 15 and --param pulse_angle=0.1", "give one"],
    );
    let file = scratch("oblique_refused_file").join("angle.params");
    std::fs::write(&file, "k_belt = 1.6e5\npulse_angle = 0.1\n").unwrap();
    refused(
        &crash(&[
            "--model",
            "design_3d",
            "--pulse-angle",
            "15",
            "--params-file",
            file.to_str().unwrap(),
        ]),
        &[
            "--pulse-angle 15 and",
            "angle.params:2 both set",
            "give one",
        ],
    );
    refused(
        &crash(&["--model", "design_3d", "--pulse-angle", "60"]),
        &["--pulse-angle 60", "outside the bounds"],
    );
    refused(
        &crash(&["--model", "design_3d", "--pulse-angle", "NaN"]),
        &["--pulse-angle", "finite"],
    );
    assert!(!out.exists(), "a refused run wrote {out:?}");
}

/// One row of `oblique.csv`: its cells by column name.
fn oblique_rows(path: &Path) -> Vec<std::collections::HashMap<String, String>> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path:?}: {e}"));
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("a header").split(',').collect();
    lines
        .map(|l| {
            header
                .iter()
                .zip(l.split(','))
                .map(|(h, v)| (h.to_string(), v.to_owned()))
                .collect()
        })
        .collect()
}

/// The comparison on the spatial reference model (`occupant oblique`): its ideal loop without
/// limits is the `crash` command's controlled run at the same angle (the same loop, to the
/// printed digits), the ideal loop's estimate error is zero and the planar estimator's is not
/// (the models differ), the belt slips off the far side of the shoulder range at 30 deg and
/// stays on it at 0 deg, and the flagged runs exit 3 unless allowed.
#[test]
fn the_oblique_comparison_runs_the_planar_estimator_in_the_spatial_reference() {
    let out = scratch("oblique_comparison").join("out");
    let args = ["oblique", "--angles", "0,30", "--models", "design"];
    let run = occupant_into(&args, &out);
    assert_eq!(run.status.code(), Some(3), "{}", stderr(&run));
    let rows = oblique_rows(&out.join("oblique.csv"));
    assert_eq!(
        rows.len(),
        2 * 2 * 3,
        "angles x actuators x (ideal, LTI, EKF)"
    );
    let row = |angle: &str, reads: &str, actuator: &str| {
        rows.iter()
            .find(|r| {
                r["angle [deg]"] == angle
                    && r["controller reads"] == reads
                    && r["actuator"] == actuator
            })
            .unwrap_or_else(|| panic!("no row {angle} {reads} {actuator}"))
    };
    let number = |r: &std::collections::HashMap<String, String>, c: &str| -> f64 {
        r[c].parse().unwrap_or_else(|_| panic!("{c}: {:?}", r[c]))
    };
    for angle in ["0", "30"] {
        let ideal = row(angle, "ideal (true a_chest)", "no limits");
        assert_eq!(number(ideal, "estimation error [%]"), 0.0);
        // The same loop as `crash --model reference_3d`'s controlled run.
        let [_, controlled] = crash(
            &format!("oblique_comparison_crash_{angle}"),
            "reference_3d",
            &["--pulse-angle", angle],
        );
        let peak = controlled.peak("chest_resultant_cfc180") / 9.80665;
        println!(
            "{angle} deg: ideal loop {} g, crash {peak:.2} g",
            ideal["peak a_chest [g]"]
        );
        assert!(
            (number(ideal, "peak a_chest [g]") - peak).abs() < 0.006,
            "{peak}"
        );
        let ekf = row(angle, "EKF estimate of design", "car actuator");
        let error = number(ekf, "estimation error [%]");
        println!("{angle} deg: the planar EKF's error on the reference {error} %");
        assert!(error > 5.0 && error < 60.0, "{error}");
    }
    assert_eq!(
        row("0", "ideal (true a_chest)", "car actuator")["off the shoulder at [ms]"],
        ""
    );
    let far = row("30", "ideal (true a_chest)", "car actuator");
    assert!(!far["off the shoulder at [ms]"].is_empty(), "{far:?}");
    assert_eq!(far["flagged"], "yes");
    assert!(out.join("fig_oblique.svg").exists());
    let allowed = occupant_into(&[&args[..], &["--allow-invalid"]].concat(), &out);
    assert!(allowed.status.success(), "{}", stderr(&allowed));
}

/// The comparison needs a reference with a pulse angle and angles within its bounds; a
/// refused run writes nothing.
#[test]
fn the_oblique_comparison_is_refused_where_it_cannot_apply() {
    let out = scratch("oblique_comparison_refused").join("out");
    refused(
        &occupant_into(&["oblique", "--reference-model", "reference"], &out),
        &[
            "--angles 0",
            "model reference",
            "declares no roles.pulse_angle",
        ],
    );
    refused(
        &occupant_into(&["oblique", "--angles", "0,40"], &out),
        &["--angles 40", "outside the bounds"],
    );
    refused(
        &occupant_into(&["oblique", "--models", "no_such_model"], &out),
        &["unknown model 'no_such_model'"],
    );
    refused(
        &occupant_into(&["oblique", "--position-noise=-1"], &out),
        &["--position-noise"],
    );
    refused(
        &occupant_into(&["oblique", "--params-file", "design_3d"], &out),
        &["--params-file design_3d", "MODEL=FILE"],
    );
    refused(
        &occupant_into(&["oblique", "--params-file", "reference=x.txt"], &out),
        &["model 'reference' is not one of --models"],
    );
    assert!(!out.exists(), "a refused run wrote {out:?}");
}

/// The spatial reference's belt lies across the shoulder (roles.shoulder_belt): the crash's
/// summary says where and whether it stayed on, as its exported coordinate shows.
#[test]
fn the_crash_says_whether_the_belt_stays_on_the_shoulder() {
    let out = scratch("oblique_shoulder").join("out");
    let run = occupant_into(
        &[
            "crash",
            "--model",
            "reference_3d",
            "--pulse-angle",
            "30",
            "--allow-invalid",
        ],
        &out,
    );
    assert!(run.status.success(), "{}", stderr(&run));
    let summary = std::fs::read_to_string(out.join("summary.md")).unwrap();
    let uncontrolled = Run::read(&out.join("uncontrolled.csv"));
    let s = uncontrolled.column("shoulder_belt_y");
    let least = s.iter().copied().fold(f64::INFINITY, f64::min);
    let line = summary
        .lines()
        .find(|l| l.starts_with("uncontrolled: belt across the shoulder"))
        .unwrap_or_else(|| panic!("no shoulder line in {summary}"));
    println!("{line}");
    assert!(line.contains(&format!("from {least:+.3}")), "{least}");
    // The torso is thrown towards the D-ring and the belt slides towards the neck, past the
    // shoulder's inner end (-0.04 m).
    assert!(
        least < -0.04 && line.contains("slips off the shoulder"),
        "{line}"
    );
}

/// `--pulse-angle` on the multi-fidelity commands sets the angle in the reference model's crash
/// and in the model replayed on it: a one-start fit of the spatial design model to the spatial
/// reference at 15 deg names the angle and fits; the option is refused for a model without
/// roles.pulse_angle (the planar reference, the planar design model) before anything is written.
#[test]
fn the_multi_fidelity_commands_take_the_pulse_angle() {
    let out = scratch("oblique_fit").join("out");
    let fit = occupant_into(
        &[
            "fit",
            "--model",
            "design_3d",
            "--reference-model",
            "reference_3d",
            "--pulse-angle",
            "15",
            "--starts",
            "1",
            "--max-iterations",
            "2",
            "--parameters",
            "k_belt,beta_dring",
        ],
        &out,
    );
    assert!(fit.status.success(), "{}", stderr(&fit));
    let report = std::fs::read_to_string(out.join("fit.md")).unwrap();
    let title = report.lines().next().unwrap();
    assert!(
        title.contains("controlled crash on") && title.contains("at +15.0 deg"),
        "{title}"
    );
    let errors: Vec<f64> = report
        .lines()
        .find(|l| l.starts_with("| chest deceleration (CFC 180) |"))
        .unwrap()
        .split('|')
        .filter_map(|c| c.trim().parse().ok())
        .collect();
    println!("{title}: chest RMS error {errors:?} %");
    assert!(errors.len() == 2 && errors[1] < errors[0], "{errors:?}");

    let dir = scratch("oblique_fit_refused");
    let refused_out = dir.join("out");
    let fitted = dir.join("fit_parameters.txt");
    std::fs::write(&fitted, "k_belt = 1.6e5\n").unwrap();
    let fitted = fitted.to_str().unwrap();
    for args in [
        &["fit", "--pulse-angle", "15"][..],
        &[
            "fit",
            "--reference-model",
            "reference_3d",
            "--pulse-angle",
            "15",
        ][..],
        &["sensitivity", "--pulse-angle", "15"][..],
        &["robustness", "--params-file", fitted, "--pulse-angle", "15"][..],
    ] {
        refused(
            &occupant_into(args, &refused_out),
            &["declares no roles.pulse_angle"],
        );
    }
    assert!(!refused_out.exists(), "a refused run wrote {refused_out:?}");
}

/// A two-axis record (`--pulse-lateral`): the ISO-MME test an oblique crash writes (the
/// vehicle's X and Y accelerations, SAE J211) read back as a pulse gives the crash's angle from
/// its delta-v and the same crash; the option is refused where it cannot apply.
#[test]
fn a_two_axis_record_gives_the_pulse_its_direction() {
    let first = scratch("oblique_two_axis_write").join("out");
    let run = occupant_into(
        &["crash", "--model", "design_3d", "--pulse-angle", "15"],
        &first,
    );
    assert!(run.status.success(), "{}", stderr(&run));
    let test = first.join("controlled_iso.zip");
    let x = format!("{}:10VEHCCG0000ACX0", test.display());
    let y = format!("{}:10VEHCCG0000ACY0", test.display());
    let second = scratch("oblique_two_axis_read").join("out");
    // The written channels are the pulse after CFC 60: read without filtering it again.
    let args = [
        "crash",
        "--model",
        "design_3d",
        "--pulse",
        &x,
        "--pulse-lateral",
        &y,
        "--pulse-filter",
        "none",
    ];
    let run = occupant_into(&args, &second);
    assert!(run.status.success(), "{}", stderr(&run));
    let summary = std::fs::read_to_string(second.join("summary.md")).unwrap();
    let line = summary
        .lines()
        .find(|l| l.starts_with("Two-axis record:"))
        .unwrap_or_else(|| panic!("no two-axis line: {summary}"));
    println!("{line}");
    assert!(line.contains("direction +15.0 deg"), "{line}");
    let numbers: Vec<f64> = line
        .split_whitespace()
        .filter_map(|w| w.trim_start_matches('+').parse().ok())
        .collect();
    let (forward, lateral) = (numbers[0], numbers[1]);
    assert!((forward.hypot(lateral) - 15.0).abs() < 0.01, "{numbers:?}");
    assert!(
        (lateral.atan2(forward).to_degrees() - 15.0).abs() < 0.05,
        "{numbers:?}"
    );
    for case in ["uncontrolled", "controlled"] {
        let (a, b) = (
            Run::read(&first.join(format!("{case}.csv"))),
            Run::read(&second.join(format!("{case}.csv"))),
        );
        let (pa, pb) = (
            a.peak("chest_resultant_cfc180"),
            b.peak("chest_resultant_cfc180"),
        );
        let head = max_difference(&a.column("head_y"), &b.column("head_y"));
        println!("{case}: peak chest {pa:.2} and {pb:.2} m/s^2, head_y within {head:.1e} m");
        assert!((pa - pb).abs() < 0.005 * pa, "{pa} {pb}");
        assert!(head < 1e-3, "{head}");
    }

    let out = scratch("oblique_two_axis_refused").join("out");
    let with = |extra: &[&str]| {
        let mut all = vec!["crash", "--model", "design_3d"];
        all.extend_from_slice(extra);
        occupant_into(&all, &out)
    };
    refused(
        &with(&["--pulse-lateral", &y]),
        &["two channels of one ISO-MME test"],
    );
    refused(
        &with(&["--pulse", &x, "--pulse-lateral", &x]),
        &["--pulse-lateral", "not an acceleration in direction Y"],
    );
    refused(
        &with(&["--pulse", &x, "--pulse-lateral", &y, "--pulse-angle", "15"]),
        &["--pulse-angle"],
    );
    refused(
        &occupant_into(
            &[
                "crash",
                "--model",
                "design",
                "--pulse",
                &x,
                "--pulse-lateral",
                &y,
            ],
            &out,
        ),
        &["--pulse-lateral", "declares no roles.pulse_angle"],
    );
    assert!(!out.exists(), "a refused run wrote {out:?}");
}

/// The measured two-axis record (NHTSA 07292, the bullet car's CG X and Y, two pulse files):
/// the direction is that of its delta-v, computed here from the files (the trapezoidal
/// integrals with the pre-trigger means removed); the car yawed (thrown at +20 deg in its first
/// 60 ms, -20 deg at the end), so the record is flagged and the run exits 3; pulse files at
/// other times, a pair that mixes ISO-MME and a file, and a flipped sign are refused.
#[test]
fn a_measured_two_axis_record_that_turned_is_flagged() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/records/nhtsa07292");
    let (x, y) = (
        dir.join("nhtsa07292_taurus_cg_x.csv"),
        dir.join("nhtsa07292_taurus_cg_y.csv"),
    );
    let read = |path: &Path| -> (Vec<f64>, Vec<f64>) {
        let text = std::fs::read_to_string(path).unwrap();
        let (_, rows) = columns(&text);
        (
            rows.iter().map(|r| r[0]).collect(),
            rows.iter().map(|r| r[1]).collect(),
        )
    };
    let delta_v = |(t, a): &(Vec<f64>, Vec<f64>)| {
        let pre: Vec<f64> = t
            .iter()
            .zip(a)
            .filter(|(t, _)| **t < 0.0)
            .map(|(_, a)| *a)
            .collect();
        let offset = pre.iter().sum::<f64>() / pre.len() as f64;
        (1..t.len())
            .map(|i| 0.5 * (a[i] + a[i - 1] - 2.0 * offset) * (t[i] - t[i - 1]))
            .sum::<f64>()
    };
    let expected = delta_v(&read(&y)).atan2(delta_v(&read(&x))).to_degrees();
    let (x, y) = (x.to_str().unwrap(), y.to_str().unwrap());
    let out = scratch("oblique_measured_two_axis").join("out");
    let args = [
        "crash",
        "--model",
        "design_3d",
        "--pulse",
        x,
        "--pulse-lateral",
        y,
    ];
    let run = occupant_into(&args, &out);
    assert_eq!(run.status.code(), Some(3), "{}", stderr(&run));
    let summary = std::fs::read_to_string(out.join("summary.md")).unwrap();
    let line = summary
        .lines()
        .find(|l| l.starts_with("Two-axis record:"))
        .unwrap_or_else(|| panic!("no two-axis line: {summary}"));
    println!("{line}\nexpected {expected:.2} deg");
    assert!((-21.0..-19.0).contains(&expected), "{expected}");
    assert!(
        line.contains(&format!("direction {expected:+.1} deg")),
        "{line}"
    );
    let flag = summary
        .lines()
        .find(|l| l.starts_with("- record:"))
        .unwrap_or_else(|| panic!("no flag of the record: {summary}"));
    println!("{flag}");
    assert!(flag.contains("the record turned"), "{flag}");

    let refused_out = scratch("oblique_measured_two_axis_refused").join("out");
    let other =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("model-spec/pulses/nhtsa10146_camry.csv");
    let other = other.to_str().unwrap();
    let with = |extra: &[&str]| {
        let mut all = vec!["crash", "--model", "design_3d"];
        all.extend_from_slice(extra);
        occupant_into(&all, &refused_out)
    };
    refused(
        &with(&["--pulse", x, "--pulse-lateral", other]),
        &["--pulse-lateral", "not at --pulse's times"],
    );
    refused(
        &with(&["--pulse", x, "--pulse-lateral", "test.zip:10VEHCCG0000ACY0"]),
        &["two pulse files"],
    );
    refused(
        &with(&["--pulse", x, "--pulse-lateral", y, "--pulse-sign", "flip"]),
        &["--pulse-sign flip does not apply"],
    );
    assert!(!refused_out.exists(), "a refused run wrote {refused_out:?}");
}
