//! The pipeline's part on the estimate in the loop, rendered from its [`LoopComparison`]
//! (every case of [`LoopCase::comparison`] on the crash's pulse and over the robustness
//! scenarios, pulses x occupant sizes): a table in the summary, `estimate_in_loop.csv` and
//! `fig_estimate_in_loop.svg` (chest acceleration and belt force of the loops on the crash's
//! pulse, with the car's actuator).

use std::fmt::Write as _;

use occupant_analysis::crash::{to_g, ActuatorLimits};
use occupant_analysis::estimate_in_loop::{
    LoopCase, LoopComparison, LoopCriteria, LoopFailure, Reading, ScenarioOutcome,
};

use crate::figures::{self, Curve, Panel, XScale};
use crate::output_dir::Outputs;

/// The summary's section; stages the CSV and the figure in `out`.
pub fn report(out: &Outputs, comparison: &LoopComparison) -> Result<String, String> {
    let outcomes = &comparison.outcomes;
    write_csv(out, outcomes)?;
    figure(out, comparison)?;

    let mut s = String::from(
        "\n# The estimate in the loop\n\nThe controller C(s) = 5e5/s reading the true chest acceleration (continuously: the paper's loop), or the estimate of the LTI estimator or the EKF from the measured belt displacement (sampled at 10 kHz, the force held between samples, the estimators designed once on the nominal model), without actuator limits and with a car's (6 kN, 1 kN/ms, 0.15 m reel-in); and the locked retractor with and without a 4 kN load limiter. Chest after CFC 180, belt force (the actuator's input u) after CFC 60; the use of each limit as % of it.\n\n",
    );
    let default = &outcomes[0];
    writeln!(
        s,
        "On `{}` ({}):\n\n| case | peak a_chest [g] | a3ms [g] | chest excursion [m] | peak belt force [N] | tracking RMS after 20 ms [% of plateau] | force / rate / stroke used [%] |\n|---|---|---|---|---|---|---|",
        default.scenario.pulse_label, default.scenario.occupant.name
    )
    .expect("a String");
    for (case, outcome) in &default.cases {
        match outcome {
            Ok(c) => {
                let used = if c.usage.limits == ActuatorLimits::NONE {
                    "-".to_owned()
                } else {
                    let [force, rate, stroke] = c.usage.fractions().map(|f| 100.0 * f);
                    format!("{force:.0} / {rate:.0} / {stroke:.0}")
                };
                writeln!(
                    s,
                    "| {}{} | {:.1} | {:.1} | {:.3} | {:.0} | {} | {used} |",
                    case.label(),
                    mark(c),
                    c.peak,
                    c.a3ms,
                    c.excursion,
                    c.peak_belt_force,
                    crate::crash_cmd::percent_of_plateau(c.tracking)
                )
                .expect("a String");
            }
            Err(e) => {
                writeln!(s, "| {} | {} | | | | | |", case.label(), short(e)).expect("a String")
            }
        }
    }
    s += &footnote(ran(std::slice::from_ref(default), |_| true));
    s += "\nWhat the estimate costs against the ideal loop on every scenario: peak a_chest / a3ms in g (ideal), and the estimate loops' differences from it.\n\n| pulse | occupant | actuator | ideal | LTI estimate | EKF estimate |\n|---|---|---|---|---|---|\n";
    for outcome in outcomes {
        for limits in [ActuatorLimits::NONE, ActuatorLimits::PRODUCTION] {
            let find = |reading| {
                outcome
                    .cases
                    .iter()
                    .find(|(c, _)| *c == LoopCase::Controlled { reading, limits })
                    .map(|(_, r)| r)
                    .expect("every case ran")
            };
            let ideal = find(Reading::Truth);
            let cost = |r: &Result<LoopCriteria, LoopFailure>| match (r, ideal) {
                (Ok(c), Ok(i)) => format!(
                    "{:+.1} / {:+.1}{}",
                    c.peak - i.peak,
                    c.a3ms - i.a3ms,
                    mark(c)
                ),
                (Err(e), _) => short(e),
                (Ok(_), Err(_)) => "-".to_owned(),
            };
            writeln!(
                s,
                "| {} | {} | {} | {} | {} | {} |",
                outcome.scenario.pulse_label,
                outcome.scenario.occupant.name,
                if limits == ActuatorLimits::NONE {
                    "none"
                } else {
                    "car"
                },
                match ideal {
                    Ok(c) => format!("{:.1} / {:.1}{}", c.peak, c.a3ms, mark(c)),
                    Err(e) => short(e),
                },
                cost(find(Reading::Lti)),
                cost(find(Reading::Ekf)),
            )
            .expect("a String");
        }
    }
    s += &footnote(ran(outcomes, |case| {
        matches!(case, LoopCase::Controlled { .. })
    }));
    Ok(s)
}

/// The mark of a flagged run's figures in the tables.
fn mark(criteria: &LoopCriteria) -> &'static str {
    if criteria.validity.is_valid() {
        ""
    } else {
        " †"
    }
}

/// What the mark means, under a table of `runs` (those that ran), with how many it marks.
fn footnote<'a>(runs: impl Iterator<Item = &'a LoopCriteria>) -> String {
    let (mut total, mut flagged) = (0, 0);
    for run in runs {
        total += 1;
        flagged += usize::from(!run.validity.is_valid());
    }
    if flagged == 0 {
        return String::new();
    }
    format!(
        "\n† {flagged} of these {total} runs are flagged: outside the range the model is meant \
         for, or implausible (as `crash` flags a run: \"Validity\"); do not act on their \
         figures. `estimate_in_loop.csv` names what each left (column `flagged`).\n"
    )
}

/// The runs of `outcomes` that ran, of the cases `shown` selects.
fn ran(
    outcomes: &[ScenarioOutcome],
    shown: fn(&LoopCase) -> bool,
) -> impl Iterator<Item = &LoopCriteria> {
    outcomes
        .iter()
        .flat_map(|o| &o.cases)
        .filter(move |(case, _)| shown(case))
        .filter_map(|(_, r)| r.as_ref().ok())
}

/// A failed run in a table cell: a divergence with its time, or "failed".
fn short(failure: &LoopFailure) -> String {
    match failure.time {
        Some(t) => format!("diverged at {:.1} ms", 1e3 * t),
        None => "failed".to_owned(),
    }
}

fn write_csv(out: &Outputs, outcomes: &[ScenarioOutcome]) -> Result<(), String> {
    let mut csv = String::from("pulse,occupant,case,peak a_chest [g],a3ms [g],chest excursion [m],peak belt force [N],tracking [-],force used [-],force rate used [-],stroke used [-],energy balance [-],flagged,failure\n");
    for outcome in outcomes {
        for (case, result) in &outcome.cases {
            let head = format!(
                "{},{},{}",
                outcome.scenario.pulse_label,
                outcome.scenario.occupant.name,
                case.label().replace(',', ";")
            );
            match result {
                Ok(c) => {
                    let [f, r, st] = c.usage.fractions();
                    let flags: Vec<&str> = c
                        .validity
                        .flags
                        .iter()
                        .map(|f| f.quantity.as_str())
                        .collect();
                    writeln!(
                        csv,
                        "{head},{},{},{},{},{},{f},{r},{st},{},{},",
                        c.peak,
                        c.a3ms,
                        c.excursion,
                        c.peak_belt_force,
                        c.tracking,
                        c.energy_error,
                        flags.join("; ").replace(',', ";")
                    )
                }
                Err(e) => writeln!(
                    csv,
                    "{head},,,,,,,,,,,{}",
                    e.message.replace([',', '\n'], ";")
                ),
            }
            .expect("a String");
        }
    }
    out.text("estimate_in_loop.csv", &csv)
}

/// Chest acceleration (CFC 180) and belt force of the ideal, LTI and EKF loops with the car's
/// actuator on the crash's pulse (those that ran).
fn figure(out: &Outputs, comparison: &LoopComparison) -> Result<(), String> {
    struct Run {
        label: String,
        t: Vec<f64>,
        chest: Vec<f64>,
        belt: Vec<f64>,
    }
    let mut runs = Vec::new();
    for (case, run) in &comparison.car_actuator_runs {
        let Ok(run) = run else {
            continue;
        };
        let chest = run.chest_resultant_cfc180().map_err(|e| e.to_string())?;
        runs.push(Run {
            label: case.label(),
            t: run.times().iter().map(|t| t * 1e3).collect(),
            chest: chest.iter().map(|a| to_g(*a)).collect(),
            belt: run.belt_force(),
        });
    }
    let curves = |pick: fn(&Run) -> &Vec<f64>| -> Vec<Curve> {
        runs.iter()
            .map(|r| Curve {
                label: &r.label,
                x: &r.t,
                y: pick(r),
                dashed: false,
            })
            .collect()
    };
    figures::write(
        out,
        "fig_estimate_in_loop.svg",
        "The estimate in the loop, car actuator",
        "t [ms]",
        XScale::Linear,
        &[
            Panel {
                y_label: "a_chest, CFC 180 [g]",
                curves: curves(|r| &r.chest),
            },
            Panel {
                y_label: "F_belt [N]",
                curves: curves(|r| &r.belt),
            },
        ],
    )
}
