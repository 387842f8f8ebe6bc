//! The paper's pipeline through the library (`occupant_analysis::pipeline`), as a downstream
//! crate runs it: the bundled design model under the bundled default pulse with the default
//! settings, which is what `cargo run --release` runs. Its results, read as data, against the
//! figures the CLI publishes for that run (README.md: the estimator tables of "Linearization and
//! estimation", the loop table of "The estimate in the loop"), against what the physics and
//! the design say, and against the estimator redeployed through `occupant-realtime`. One
//! pipeline run (3-12 s) shared by the tests.

use std::sync::OnceLock;

use occupant_analysis::crash::{LabelledPulse, BUNDLED_DEFAULT_PATH};
use occupant_analysis::estimate_in_loop::LoopCase;
use occupant_analysis::estimation::initial_estimate;
use occupant_analysis::pipeline::{
    run_pipeline, EstimatorScores, PipelineResult, PipelineSettings,
};
use occupant_realtime::LtiEstimator;
use occupant_runtime::System;

const README: &str = include_str!("../../../README.md");

/// The pipeline's inputs and result.
struct Run {
    system: System<'static>,
    settings: PipelineSettings,
    result: PipelineResult,
}

/// The default pipeline on the design model, run once.
fn run() -> &'static Run {
    static RUN: OnceLock<Run> = OnceLock::new();
    RUN.get_or_init(|| {
        let system = System::new(occupant_generated::model("design").expect("the design model"));
        let settings = PipelineSettings::default();
        let pulse = LabelledPulse::bundled_default().expect("the bundled pulse");
        let result = run_pipeline(&system, &pulse, &settings).unwrap_or_else(|e| panic!("{e}"));
        Run {
            system,
            settings,
            result,
        }
    })
}

/// The cells after the label of the one row `| label | ... |` of a table in the README's
/// section `heading` (up to the next section).
fn published(heading: &str, label: &str) -> Vec<&'static str> {
    let start = README
        .find(&format!("\n## {heading}"))
        .unwrap_or_else(|| panic!("no section '{heading}' in README.md"));
    let section = &README[start + 1..];
    let section = &section[..section[3..]
        .find("\n## ")
        .map_or(section.len(), |end| end + 3)];
    let prefix = format!("| {label} |");
    let rows: Vec<&str> = section
        .lines()
        .filter(|line| line.starts_with(&prefix))
        .collect();
    assert_eq!(
        rows.len(),
        1,
        "rows '{label}' in README's '{heading}': {rows:?}"
    );
    rows[0][prefix.len()..]
        .trim_end_matches('|')
        .split('|')
        .map(str::trim)
        .collect()
}

/// A fraction as the CLI's tables print it: in % to 0.1.
fn percent(fraction: f64) -> String {
    format!("{:.1}", 100.0 * fraction)
}

/// The chest errors of an estimator row: LTI and EKF, each relative to the unfiltered and to
/// the CFC 180 peak, as printed.
fn chest_cells(lti: &EstimatorScores, ekf: &EstimatorScores) -> Vec<String> {
    [lti.chest, lti.chest_cfc180, ekf.chest, ekf.chest_cfc180]
        .map(percent)
        .to_vec()
}

/// The estimators' chest errors read from the result are the README's figures for the same
/// run, on the default pulse and on the other pulses; the EKF, which carries the seat's
/// friction the LTI model leaves out, follows the chest within 3 % and better than the LTI
/// estimator everywhere, and both follow the belt within 1 % from the first sample.
#[test]
fn estimator_errors_are_the_published_figures() {
    let Run { result, .. } = run();
    const SECTION: &str = "Linearization and estimation";
    let estimators = &result.estimators;
    let (lti, ekf) = (&estimators.lti.scores, &estimators.ekf.scores);
    assert_eq!(
        chest_cells(lti, ekf),
        published(SECTION, "default, 15 m/s, 140 ms")
    );
    let rows = [
        ("half-sine:15:0.1", "half-sine 15 m/s, 100 ms"),
        ("haversine:12:0.12", "haversine 12 m/s, 120 ms"),
        ("trapezoid:18:0.12:0.02:0.02", "trapezoid 18 m/s, 120 ms"),
    ];
    assert_eq!(result.other_pulses.len(), rows.len());
    for (other, (label, readme)) in result.other_pulses.iter().zip(rows) {
        assert_eq!(other.label, label);
        assert_eq!(
            chest_cells(&other.lti, &other.ekf),
            published(SECTION, readme)
        );
    }
    let all =
        std::iter::once((lti, ekf)).chain(result.other_pulses.iter().map(|o| (&o.lti, &o.ekf)));
    for (lti, ekf) in all {
        assert!(
            ekf.chest < 0.03 && ekf.chest_cfc180 < 0.03 && ekf.chest < lti.chest,
            "EKF {ekf:?}, LTI {lti:?}"
        );
    }
    // The unfiltered chest peak exceeds the CFC 180 one (the filter removes the slip spikes),
    // so the error relative to it is the smaller.
    assert!(estimators.chest_peak > estimators.chest_peak_cfc180);
    let first = estimators.lti.estimate.times[0];
    for run in [&estimators.lti, &estimators.ekf] {
        assert_eq!(run.scores.belt_convergence, Some(first));
    }
    // ISO/TS 18571: the EKF's chest estimate is excellent (above 0.94), the LTI one's poor
    // (below 0.58).
    let (ekf, lti) = (&estimators.ekf.rating, &estimators.lti.rating);
    assert!(
        ekf.overall > 0.94 && lti.overall < 0.58,
        "EKF {ekf:?}, LTI {lti:?}"
    );
}

/// The estimate in the loop on the default pulse, read from the result, is the README's
/// table, case by case; the first scenario is the crash's own and the comparison covers the
/// 21 robustness scenarios once each.
#[test]
fn the_loop_comparison_is_the_published_table() {
    let Run {
        result, settings, ..
    } = run();
    let comparison = &result.estimate_in_loop;
    assert_eq!(comparison.outcomes.len(), settings.loop_scenarios.len());
    assert_eq!(settings.loop_scenarios.len(), 21);
    let crash = &comparison.outcomes[0];
    assert_eq!(crash.scenario.pulse_label, BUNDLED_DEFAULT_PATH);
    assert_eq!(crash.scenario.occupant.name, "50th male");
    assert_eq!(crash.cases.len(), LoopCase::comparison().len());
    for (case, outcome) in &crash.cases {
        let c = outcome
            .as_ref()
            .unwrap_or_else(|e| panic!("{}: {}", case.label(), e.message));
        let cells = [
            format!("{:.1}", c.peak),
            format!("{:.1}", c.a3ms),
            format!("{:.3}", c.excursion),
            format!("{:.0}", c.peak_belt_force),
            percent(c.tracking),
        ];
        let readme = published(
            "The estimate in the loop (what the paper is for)",
            &case.label(),
        );
        assert_eq!(cells, readme[..5], "{}", case.label());
    }
    // Each car-actuator loop of the figure ran, and its recorded criteria are the table's.
    for (case, run) in &comparison.car_actuator_runs {
        let run = run.as_ref().unwrap_or_else(|e| panic!("{}", e.message));
        let row = crash
            .cases
            .iter()
            .find(|(c, _)| c == case)
            .expect("in the table");
        let peak = occupant_analysis::crash::to_g(run.chest_peak().unwrap());
        assert_eq!(peak, row.1.as_ref().unwrap().peak, "{}", case.label());
    }
}

/// The scan selects the settled occupant (tau = 0), a true equilibrium: stable, detectable,
/// with the smallest drift; every point it skips as undetectable has a mode with Re >= 0
/// (the PBH test fails only on such modes) and the selected model's closed loop is stable
/// apart from the integrator's pole at the origin. The open loop's crossover and phase margin
/// are the README's (1269 Hz, 35 deg), and |L| crosses 0 dB there on the grid.
#[test]
fn the_selected_model_and_its_loop() {
    let Run { result, .. } = run();
    let best = result.scan.best();
    assert_eq!(best.model.time, 0.0);
    assert!(
        best.detectable && best.max_real_part < 0.0,
        "{}",
        best.max_real_part
    );
    let drifts = result.scan.points.iter().map(|p| p.model.drift.norm());
    assert_eq!(
        drifts.fold(f64::INFINITY, f64::min),
        best.model.drift.norm()
    );
    assert!(result.scan.undetectable().count() > 0);
    for point in result.scan.undetectable() {
        assert!(point.max_real_part >= 0.0, "tau {}", point.model.time);
    }
    let frequency = &result.frequency;
    assert_eq!(frequency.closed_loop.at_origin, 1);
    assert!(frequency.closed_loop.max_real_part < 0.0);
    let crossover = frequency.margins.crossover_hz.expect("a crossover");
    let phase_margin = frequency.margins.phase_margin_deg.expect("a phase margin");
    assert!((crossover - 1269.0).abs() < 1.0, "{crossover} Hz");
    assert!((phase_margin - 35.0).abs() < 0.5, "{phase_margin} deg");
    assert_eq!(frequency.margins.gain_margin_db, None);
    let f = &frequency.frequencies;
    let k = f.iter().position(|&f| f > crossover).expect("on the grid");
    let gain = &frequency.open_loop.magnitude_db;
    assert!(
        gain[k - 1] >= 0.0 && gain[k] <= 0.0,
        "{} {}",
        gain[k - 1],
        gain[k]
    );
    // The README: 4 of the 22 Gramian values reach 1 % of the largest; the Kalman design's
    // error dynamics are stable.
    assert_eq!(result.observability.energy.dominant, 4);
    assert!(result.design.filter.max_real_part < 0.0 && result.design.filter.residual < 1e-9);
}

/// The pipeline's design deployed as a real-time loop would run it (`occupant-realtime`'s
/// step, from the documented initial estimate, over the controlled crash's samples)
/// reproduces the pipeline's LTI estimate of every output bit for bit.
#[test]
fn the_realtime_estimator_reproduces_the_pipelines_estimate() {
    let Run {
        system,
        settings,
        result,
    } = run();
    let (design, crash) = (&result.design, &result.crashes.controlled.result);
    let estimate = &result.estimators.lti.estimate;
    let estimator: LtiEstimator = design.realtime(system);
    let x_star = &design.model.x_star;
    let x0 = initial_estimate(
        &crash.settling().state(),
        x_star,
        &settings.estimators.estimation,
    );
    let mut dx: Vec<f64> = (x0 - x_star).iter().copied().collect();
    let mut scratch = vec![0.0; estimator.scratch_len()];
    let mut outputs = vec![0.0; system.info().ny()];
    assert_eq!(estimate.times, crash.times());
    for k in 0..crash.len() {
        let y: Vec<f64> = (design.model.channels.y.iter())
            .map(|&i| crash.outputs(k)[i])
            .collect();
        estimator
            .step(&mut dx, &mut scratch, crash.inputs(k), &y, &mut outputs)
            .unwrap();
        let expected: Vec<f64> = estimate.estimated.row(k).iter().copied().collect();
        assert_eq!(outputs, expected, "sample {k}");
    }
}
