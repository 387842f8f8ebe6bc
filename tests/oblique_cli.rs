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
