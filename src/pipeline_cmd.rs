//! `occupant pipeline`, the default command: the whole paper on one model and pulse
//! ([`occupant_analysis::pipeline`], which computes it), rendered: the crash with and without
//! control (Figs. 2 and 4), the linearization scan over tau_k, the Bode diagrams of the
//! selected LTI model (Fig. 7) and of the open loop (Fig. 8), observability, the Kalman design,
//! the LTI estimator and the EKF on the nonlinear model (Fig. 10), the estimators on other
//! pulses and the estimate in the loop. CSV, SVG and a summary (Markdown and on screen) into
//! `--out`.

use std::fmt::Write as _;

use occupant_analysis::crash::{to_g, LabelledPulse};
use occupant_analysis::estimate_in_loop::EstimatorOptions;
use occupant_analysis::estimation::{EstimationSettings, EstimatorKind};
use occupant_analysis::pipeline::{
    run_pipeline, EstimatorRuns, EstimatorScores, FrequencyAnalysis, Observability,
    OtherPulseScores, PipelineSettings, ScoredOutputs,
};
use occupant_analysis::scan::LinearizationScan;
use occupant_runtime::linear::{EstimatorDesign, LinearModel};

use crate::crash_cmd::{self, Case};
use crate::figures::{self, Curve, Panel, XScale};
use crate::linear_export::write_linear_model;
use crate::option_check::non_negative;
use crate::output_dir::Outputs;
use crate::report::{self, Plot, Report};

#[derive(clap::Args, Clone)]
pub struct Args {
    #[command(flatten)]
    crash: crash_cmd::Args,
    #[command(flatten)]
    kalman: crate::kalman_args::Args,
    /// Standard deviation of noise actually added to the measured belt displacement (m).
    #[arg(long, default_value_t = 0.0)]
    sensor_noise: f64,
    /// Relative error of the estimators' initial state, (1 +/- e)(x(t0) - x*).
    #[arg(long, default_value_t = 0.2)]
    initial_error: f64,
    /// Seed of the initial-error signs and the sensor noise.
    #[arg(long, default_value_t = 1)]
    seed: u64,
}

impl Default for Args {
    fn default() -> Self {
        use clap::Parser;
        #[derive(Parser)]
        struct Wrapper {
            #[command(flatten)]
            args: Args,
        }
        Wrapper::parse_from(["pipeline"]).args
    }
}

pub fn run(args: &Args) -> Result<crash_cmd::Status, String> {
    let start = std::time::Instant::now();
    let weights = args.kalman.weights()?;
    non_negative("--sensor-noise", args.sensor_noise, 1.0, "m")?;
    non_negative("--initial-error", args.initial_error, 1.0, "")?;
    if !matches!(args.crash.case, Case::Both) {
        return Err("--case: the pipeline runs both crashes (`crash --case` runs one)".to_owned());
    }
    let defaults = PipelineSettings::default();
    let scan_end = *defaults.operating_times.last().expect("the paper's times");
    let loaded = args.crash.pulse()?;
    if loaded.pulse.end() < scan_end {
        return Err(format!(
            "--pulse {}: ends at {:.1} ms; the pipeline scans the crash at the paper's times up \
             to {:.0} ms, so it needs a pulse that lasts that long (`crash` takes any)",
            args.crash.pulse.display(),
            loaded.pulse.end() * 1e3,
            scan_end * 1e3,
        ));
    }
    let mut names = crash_cmd::files(Case::Both);
    names.extend([
        "summary.md",
        report::FILE,
        "linearization_scan.csv",
        "linear_model.json",
        "linear_model.csv",
        "bode.csv",
        "observability.csv",
        "estimator.csv",
        "estimate_in_loop.csv",
    ]);
    names.extend(&FIGURES[crash_cmd::FIGURES.len()..]);
    let outputs = Outputs::new("--out", &args.crash.out, &names)?;
    let out = &outputs;
    let crash = &args.crash;
    let system = crash.system(&loaded)?;
    let settings = PipelineSettings {
        crash: crash_cmd::settings(crash)?,
        uncontrolled: crash.uncontrolled_case(),
        controlled: crash.controlled_case(),
        estimators: EstimatorOptions {
            weights,
            estimation: EstimationSettings {
                initial_error: args.initial_error,
                seed: args.seed,
                measurement_noise: args.sensor_noise,
            },
        },
        ..defaults
    };
    let pulse = LabelledPulse {
        label: crash.pulse.display().to_string(),
        pulse: loaded.pulse.clone(),
    };
    let result = run_pipeline(&system, &pulse, &settings).map_err(|e| e.to_string())?;
    let cases = result.crashes.both();
    let mut summary = crash_cmd::stage(out, crash, &loaded, &cases)?;

    let info = system.info();
    let model = result.model();
    let belt_name = info.outputs[result.outputs.belt].name;
    write_scan(out, &result.scan)?;
    summary += &scan_summary(
        &result.scan,
        info.outputs[model.channels.z[0]].name,
        belt_name,
    );
    frequency_figures(out, model, &result.frequency)?;
    summary += &loop_summary(&result.frequency);
    summary += &observability_summary(out, model, &result.observability, &settings, belt_name)?;
    write_linear_model(out, "linear_model", model, Some(&result.design))?;
    let estimator_plots = estimator_figure(out, &result.estimators, &result.outputs)?;
    summary += &estimator_summary(&result.design, &result.estimators, &settings);
    summary += &other_pulses(&result.other_pulses);
    summary += &crate::estimate_loop_report::report(out, &result.estimate_in_loop)?;
    writeln!(
        summary,
        "\nWhole pipeline: {:.2} s.",
        start.elapsed().as_secs_f64()
    )
    .expect("a String");
    out.text("summary.md", &summary)?;
    let mut plots = report::crash_plots(&cases)?;
    plots.extend(estimator_plots);
    report::write(
        out,
        report::FILE,
        &Report {
            title: format!(
                "Crash, linearization and estimation of the {} model",
                info.name
            ),
            animations: report::crash_animations(&system, &cases),
            plots,
            summary: &summary,
            figures: &FIGURES,
        },
    )?;
    // Printed before the files are moved in: a failed print (a full device; a closed pipe is
    // not a failure) leaves the output directory as it was.
    crate::console::print(&summary)?;
    outputs.commit()?;
    Ok(crash_cmd::Status::of(
        result.crashes.flagged() || !loaded.validity().is_valid(),
        crash.allow_invalid,
    ))
}

/// The pipeline's figures, in the order of the report.
const FIGURES: [&str; 6] = [
    crash_cmd::FIGURES[0],
    crash_cmd::FIGURES[1],
    "fig7_bode.svg",
    "fig8_open_loop.svg",
    "fig10_estimator.svg",
    "fig_estimate_in_loop.svg",
];

fn scan_summary(scan: &LinearizationScan, z: &str, y: &str) -> String {
    let mut s =
        String::from("\n# Linearization (paper's (3), x* = [q(tau_k); 0], w* = u* = 0)\n\n");
    s += "RMS error of the LTI model's outputs against the nonlinear controlled crash, relative to the peak of each output.\n\n";
    s += "| tau_k [ms] | z: paper's form | y: paper's form | z: drift kept | y: drift kept | max Re eig(A) [1/s] | (A, C2) detectable | abs(f(x*, 0, 0)) |\n|---|---|---|---|---|---|---|---|\n";
    for (k, p) in scan.points.iter().enumerate() {
        let mark = if k == scan.best { " **(best)**" } else { "" };
        let detectable = p.detectable;
        writeln!(
            s,
            "| {:.0}{mark} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {} | {:.3e} |",
            p.model.time * 1e3,
            p.paper.relative[0],
            p.paper.relative[1],
            p.with_drift.relative[0],
            p.with_drift.relative[1],
            p.max_real_part,
            if detectable { "yes" } else { "no" },
            p.model.drift.norm(),
        )
        .expect("a String");
    }
    writeln!(
        s,
        "\nSelected: tau = {:.0} ms (lowest mean relative error of z = {z} and y = {y} in the paper's form among the detectable points). Exported to linear_model.json and linear_model.csv.",
        scan.best().model.time * 1e3
    )
    .expect("a String");
    let skipped: Vec<String> = scan
        .undetectable()
        .map(|p| format!("{:.0}", p.model.time * 1e3))
        .collect();
    if !skipped.is_empty() {
        writeln!(
            s,
            "Skipped as not detectable ((A, C2) fails the PBH test, so no Kalman estimator exists): tau = {} ms.",
            skipped.join(", ")
        )
        .expect("a String");
    }
    writeln!(
        s,
        "The estimators are designed once, on this model, and run unchanged on the other pulses and scenarios below{}.",
        if scan.best().model.time <= 0.0 {
            " (at tau = 0 its operating point is the settled occupant, which does not depend on the pulse)"
        } else {
            " (its operating point is this pulse's crash at tau: the other pulses reuse it)"
        }
    )
    .expect("a String");
    s
}

fn write_scan(out: &Outputs, scan: &LinearizationScan) -> Result<(), String> {
    let mut csv = String::from("tau [s],rms z paper [m/s^2],rms y paper [m],rms z drift [m/s^2],rms y drift [m],max re eig A [1/s]\n");
    for p in &scan.points {
        writeln!(
            csv,
            "{},{:e},{:e},{:e},{:e},{:e}",
            p.model.time,
            p.paper.rms[0],
            p.paper.rms[1],
            p.with_drift.rms[0],
            p.with_drift.rms[1],
            p.max_real_part
        )
        .expect("a String");
    }
    out.text("linearization_scan.csv", &csv)
}

/// Figs. 7 and 8 with the Bode diagrams' CSV.
fn frequency_figures(
    out: &Outputs,
    model: &LinearModel,
    frequency: &FrequencyAnalysis,
) -> Result<(), String> {
    let f = &frequency.frequencies;
    let mut csv = String::from("f [Hz]");
    for channel in &frequency.channels {
        let name = channel.name;
        write!(csv, ",|{name}| [dB],arg {name} [deg]").expect("a String");
    }
    csv.push('\n');
    for (k, f) in f.iter().enumerate() {
        write!(csv, "{f:e}").expect("a String");
        for channel in &frequency.channels {
            let bode = &channel.bode;
            write!(csv, ",{:e},{:e}", bode.magnitude_db[k], bode.phase_deg[k]).expect("a String");
        }
        csv.push('\n');
    }
    out.text("bode.csv", &csv)?;
    let labels = [
        "|G11| w -> z [dB]",
        "|G12| u -> z [dB]",
        "|G21| w -> y [dB]",
        "|G22| u -> y [dB]",
    ];
    let panels: Vec<Panel> = frequency
        .channels
        .iter()
        .zip(labels)
        .map(|(channel, label)| Panel {
            y_label: label,
            curves: vec![Curve {
                label,
                x: f,
                y: &channel.bode.magnitude_db,
                dashed: false,
            }],
        })
        .collect();
    let title = format!(
        "Bode gains of the LTI model at tau = {:.0} ms (Fig. 7)",
        model.time * 1e3
    );
    figures::write(out, "fig7_bode.svg", &title, "f [Hz]", XScale::Log, &panels)?;
    let open = &frequency.open_loop;
    figures::write(
        out,
        "fig8_open_loop.svg",
        "Open loop L = -C(s) G12(s), C(s) = 5e5/s (Fig. 8)",
        "f [Hz]",
        XScale::Log,
        &[
            Panel {
                y_label: "|L| [dB]",
                curves: vec![Curve {
                    label: "|L|",
                    x: f,
                    y: &open.magnitude_db,
                    dashed: false,
                }],
            },
            Panel {
                y_label: "arg L [deg]",
                curves: vec![Curve {
                    label: "arg L",
                    x: f,
                    y: &open.phase_deg,
                    dashed: false,
                }],
            },
        ],
    )
}

fn loop_summary(frequency: &FrequencyAnalysis) -> String {
    let show =
        |v: Option<f64>, unit: &str| v.map_or("none".to_owned(), |v| format!("{v:.1} {unit}"));
    let (margins, closed) = (&frequency.margins, &frequency.closed_loop);
    let rest = closed.max_real_part;
    format!(
        "\n# Open loop C(s) G12(s)\n\nCrossover {} (the paper: 837 Hz), phase margin {}, gain margin {} at {}. Closed loop on the LTI model: {}; largest real part of the other eigenvalues {rest:.3} 1/s, so it is {}.\n",
        show(margins.crossover_hz, "Hz"),
        show(margins.phase_margin_deg, "deg"),
        show(margins.gain_margin_db, "dB"),
        show(margins.phase_crossover_hz, "Hz"),
        match closed.at_origin {
            0 => "no eigenvalue at the origin".to_owned(),
            n => format!("{n} eigenvalue(s) at the origin (the integrator's pole, cancelled by the zero of G12 at s = 0: a static belt force gives no static chest acceleration)"),
        },
        if rest < 0.0 { "stable apart from the cancelled integrator" } else { "NOT stable" },
    )
}

/// The observability section; stages `observability.csv`.
fn observability_summary(
    out: &Outputs,
    model: &LinearModel,
    observability: &Observability,
    settings: &PipelineSettings,
    y: &str,
) -> Result<String, String> {
    let (detect, energy) = (&observability.detectability, &observability.energy);
    let mut csv = String::from(
        "rank,sqrt of Gramian eigenvalue,state,state scaling,sqrt of Gramian diagonal\n",
    );
    for (i, name) in model.state_names().iter().enumerate() {
        writeln!(
            csv,
            "{},{:e},{name},{:e},{:e}",
            i + 1,
            energy.singular_values[i],
            observability.scaling[i],
            energy.state_energy[i]
        )
        .expect("a String");
    }
    out.text("observability.csv", &csv)?;
    let weakest = detect
        .modes
        .iter()
        .map(|m| m.margin)
        .fold(f64::INFINITY, f64::min);
    let values: Vec<String> = energy
        .singular_values
        .iter()
        .map(|v| format!("{v:.2e}"))
        .collect();
    let pbh =
        match detect.modes.len() {
            0 => "A is stable, so (A, C2) is detectable".to_owned(),
            n => format!(
            "PBH test on the {n} modes with Re >= 0: {} (smallest relative margin {weakest:.2e})",
            if detect.detectable { "detectable" } else { "NOT detectable" }
        ),
        };
    let n = model.nx();
    Ok(format!(
        "\n# Observability of (A, C2), y = {y}\n\n{pbh}. The plain observability matrix has condition number {:.1e}. Finite-horizon ({:.0} ms) observability Gramian of the states scaled by their largest deviation in the crash, summed over the system sampled at T/{} (by exact doubling): {} of the {n} square roots of its eigenvalues reach {:.0} % of the largest (the paper: 5 of 22 states dominate):\n\n{}\n",
        energy.observability_matrix_condition,
        observability.horizon * 1e3,
        1u32 << settings.observability.doublings,
        energy.dominant,
        settings.observability.dominant_threshold * 100.0,
        values.join(", "),
    ))
}

/// Fig. 10: chest acceleration and belt displacement, true and estimated, with its CSV;
/// returns the same curves as the report's plots.
fn estimator_figure(
    out: &Outputs,
    estimators: &EstimatorRuns,
    scored: &ScoredOutputs,
) -> Result<Vec<Plot>, String> {
    let e = |e: occupant_runtime::Error| e.to_string();
    let (lti, ekf) = (&estimators.lti.estimate, &estimators.ekf.estimate);
    let t: Vec<f64> = lti.times.iter().map(|t| t * 1e3).collect();
    let in_g = |v: Vec<f64>| v.into_iter().map(to_g).collect::<Vec<_>>();
    let in_mm = |v: Vec<f64>| v.into_iter().map(|x| x * 1e3).collect::<Vec<_>>();
    let (z_lti, z_true) = lti.output(scored.chest).map_err(e)?;
    let (z_ekf, _) = ekf.output(scored.chest).map_err(e)?;
    let (y_lti, y_true) = lti.output(scored.belt).map_err(e)?;
    let (y_ekf, _) = ekf.output(scored.belt).map_err(e)?;
    let mut csv = String::from("t [s],a_chest [m/s^2],a_chest LTI [m/s^2],a_chest EKF [m/s^2],x_belt [m],x_belt LTI [m],x_belt EKF [m]\n");
    for k in 0..t.len() {
        writeln!(
            csv,
            "{},{:e},{:e},{:e},{:e},{:e},{:e}",
            lti.times[k], z_true[k], z_lti[k], z_ekf[k], y_true[k], y_lti[k], y_ekf[k]
        )
        .expect("a String");
    }
    out.text("estimator.csv", &csv)?;
    let (z_true, z_lti, z_ekf) = (in_g(z_true), in_g(z_lti), in_g(z_ekf));
    let (y_true, y_lti, y_ekf) = (in_mm(y_true), in_mm(y_lti), in_mm(y_ekf));
    let panels = [
        Panel {
            y_label: "a_chest [g]",
            curves: truth_and_estimates(&t, [&z_true, &z_lti, &z_ekf]),
        },
        Panel {
            y_label: "x_belt [mm]",
            curves: truth_and_estimates(&t, [&y_true, &y_lti, &y_ekf]),
        },
    ];
    figures::write(
        out,
        "fig10_estimator.svg",
        "Estimated chest acceleration and belt displacement (Fig. 10)",
        "t [ms]",
        XScale::Linear,
        &panels,
    )?;
    let titles = [
        "Chest acceleration (resultant), estimated",
        "Belt displacement, estimated",
    ];
    Ok(panels
        .iter()
        .zip(titles)
        .map(|(panel, title)| Plot::of_panel(title, panel))
        .collect())
}

/// The curves of one Fig. 10 panel: the design model's values solid, the estimates dashed.
fn truth_and_estimates<'a>(t: &'a [f64], values: [&'a [f64]; 3]) -> Vec<Curve<'a>> {
    let labels = ["design model", "LTI estimator", "EKF"];
    values
        .into_iter()
        .zip(labels)
        .map(|(y, label)| Curve {
            label,
            x: t,
            y,
            dashed: label != labels[0],
        })
        .collect()
}

fn estimator_summary(
    design: &EstimatorDesign,
    estimators: &EstimatorRuns,
    settings: &PipelineSettings,
) -> String {
    let mut s = format!(
        "\n# Kalman estimator\n\nFilter Riccati equation: relative residual {:.1e}, {} sign iterations and {} Newton-Kleinman refinements; A - Kf C2 stable (largest real part {:.3} 1/s). Weights: position {:e}, velocity {:e}, measurement sigma {:e} m; sampled at {:.0} Hz.\n\n",
        design.filter.residual,
        design.filter.iterations,
        design.filter.refinements,
        design.filter.max_real_part,
        design.weights.position,
        design.weights.velocity,
        design.weights.measurement,
        1.0 / design.sampled.step,
    );
    let unfiltered = to_g(estimators.chest_peak);
    let filtered = to_g(estimators.chest_peak_cfc180);
    let window = estimators.window;
    writeln!(s, "Chest RMS error of the unfiltered resultant over {:.1}-{:.1} ms ({:.0} ms after the crash window's trigger to its end), relative to its unfiltered peak ({unfiltered:.1} g, set by the spikes at the belt's slip reversals) and to the CFC 180 peak of the criteria ({filtered:.1} g).\n", window.from * 1e3, window.to * 1e3, settings.error_start * 1e3).expect("a String");
    s += "The ISO/TS 18571 rating compares the estimated chest resultant with the true one over the same window (corridor, phase, magnitude, slope and overall scores, 1 = identical; grades above 0.94 excellent, 0.8 good, 0.58 fair).\n\n";
    s += "| estimator | chest RMS error [% of the unfiltered peak] | [% of the CFC 180 peak] | belt error within 1 % of peak after [ms] | ISO 18571 corridor / phase / magnitude / slope | overall (grade) |\n|---|---|---|---|---|---|\n";
    for (kind, run) in [
        (EstimatorKind::Lti, &estimators.lti),
        (EstimatorKind::Ekf, &estimators.ekf),
    ] {
        let (score, r) = (&run.scores, &run.rating);
        writeln!(
            s,
            "| {} | {:.1} | {:.1} | {} | {:.3} / {:.3} / {:.3} / {:.3} | {:.3} ({}) |",
            kind.label(),
            100.0 * score.chest,
            100.0 * score.chest_cfc180,
            score
                .belt_convergence
                .map_or("never".to_owned(), |t| format!("{:.1}", t * 1e3)),
            r.corridor,
            r.phase,
            r.magnitude,
            r.slope,
            r.overall,
            r.grade,
        )
        .expect("a String");
    }
    s
}

/// The same estimator design on crashes under other pulses.
fn other_pulses(rows: &[OtherPulseScores]) -> String {
    let mut s = String::from("\n# Estimators on other pulses (design unchanged)\n\n| pulse | LTI chest RMS [% of the unfiltered peak] | [% of the CFC 180 peak] | EKF chest RMS [% of the unfiltered peak] | [% of the CFC 180 peak] |\n|---|---|---|---|---|\n");
    for row in rows {
        let percent = |scores: &EstimatorScores| {
            format!(
                "{:.1} | {:.1}",
                100.0 * scores.chest,
                100.0 * scores.chest_cfc180
            )
        };
        writeln!(
            s,
            "| {} | {} | {} |",
            row.label,
            percent(&row.lti),
            percent(&row.ekf)
        )
        .expect("a String");
    }
    s
}
