//! `report.html`: one self-contained page a person opens (offline: the script, the style, the
//! data and the figures are inline, nothing is fetched). The crash animated in the vehicle frame
//! from the model's generated drawing ([`frames`]), each case beside the other (a spatial model's
//! from the side and from the front), playing on load,
//! with play/pause and a time slider; time histories whose cursor follows the animation; the
//! command's summary as HTML and its SVG figures.
//!
//! The page's script has a test hook: `report.html#t=0.1` shows t = 0.1 s, paused, and writes
//! the time, the plots' cursor position, the occupant's box on screen in each view and any script errors as
//! `data-` attributes of `#status` (what `tests/report_cli.rs` reads from Chromium's DOM).

pub mod frames;
mod markdown;

use occupant_analysis::pipeline::CrashRun;
use occupant_runtime::System;
use serde::Serialize;

use crate::output_dir::Outputs;
use frames::{Animation, FRAME_STEP};

const SCRIPT: &str = include_str!("page.js");
const STYLE: &str = include_str!("page.css");

/// A time-history plot: curves over time sharing the animation's cursor.
#[derive(Serialize)]
pub struct Plot {
    pub title: String,
    pub y_label: String,
    pub series: Vec<Series>,
}

impl Plot {
    /// A figure's panel (x in ms) as a plot of the page.
    pub fn of_panel(title: &str, panel: &crate::figures::Panel) -> Self {
        Plot {
            title: title.to_owned(),
            y_label: panel.y_label.to_owned(),
            series: panel
                .curves
                .iter()
                .map(|c| Series::new(c.label, c.x, c.y, c.dashed))
                .collect(),
        }
    }
}

/// One curve of a [`Plot`].
#[derive(Serialize)]
pub struct Series {
    pub label: String,
    /// Times, ms.
    pub t: Vec<f64>,
    /// Values in the plot's unit.
    pub y: Vec<f64>,
    pub dashed: bool,
}

impl Series {
    /// A curve of `y` over `t_ms`, compacted for the page.
    pub fn new(label: &str, t_ms: &[f64], y: &[f64], dashed: bool) -> Self {
        Series {
            label: label.to_owned(),
            t: t_ms.iter().map(|&t| compact(t)).collect(),
            y: y.iter().map(|&y| compact(y)).collect(),
            dashed,
        }
    }
}

/// What a command puts on its page.
pub struct Report<'a> {
    pub title: String,
    pub animations: Vec<Animation>,
    pub plots: Vec<Plot>,
    /// The command's summary (Markdown), shown as HTML.
    pub summary: &'a str,
    /// SVG figures in the output directory, by file name, inlined in this order.
    pub figures: &'a [&'a str],
}

/// The page's data, as the script reads it.
#[derive(Serialize)]
struct Data<'a> {
    frame_step_ms: f64,
    animations: &'a [Animation],
    plots: &'a [Plot],
}

/// The page's file name in a command's output directory.
pub const FILE: &str = "report.html";

/// The crash's time histories (Fig. 4's signals): the chest's resultant acceleration after
/// CFC 180 with a_ref, the belt force and the belt displacement, each case a curve (the
/// uncontrolled one dashed, as in the figure).
pub fn crash_plots(cases: &[&CrashRun]) -> Result<Vec<Plot>, String> {
    let signals = crate::crash_cmd::series(cases)?;
    let curves = |pick: fn(&crate::crash_cmd::Series) -> &Vec<f64>| -> Vec<Series> {
        signals
            .iter()
            .map(|s| Series::new(&s.name, &s.t, pick(s), s.name == "uncontrolled"))
            .collect()
    };
    let mut chest = curves(|s| &s.chest);
    if let Some(s) = signals.iter().find(|s| s.name == "controlled") {
        chest.push(Series::new("a_ref", &s.t, &s.a_ref, false));
    }
    Ok(vec![
        Plot {
            title: "Chest acceleration, CFC 180".to_owned(),
            y_label: "a_chest [g]".to_owned(),
            series: chest,
        },
        Plot {
            title: "Belt force at the retractor".to_owned(),
            y_label: "F_belt [N]".to_owned(),
            series: curves(|s| &s.belt),
        },
        Plot {
            title: "Belt displacement".to_owned(),
            y_label: "x_belt [mm]".to_owned(),
            series: curves(|s| &s.x_belt),
        },
    ])
}

/// The animations of the crash's cases (all of one system), each labelled by its case.
pub fn crash_animations(system: &System, cases: &[&CrashRun]) -> Vec<Animation> {
    cases
        .iter()
        .map(|case| frames::animation(case.name, system, &case.result))
        .collect()
}

/// Stages `report` as the file `file` of `out` (its figures are `out`'s, staged before).
pub fn write(out: &Outputs, file: &str, report: &Report) -> Result<(), String> {
    let data = serde_json::to_string(&Data {
        frame_step_ms: 1e3 * FRAME_STEP,
        animations: &report.animations,
        plots: &report.plots,
    })
    .map_err(|e| e.to_string())?
    // Inside <script>, "</" would end the element; "<\/" is the same JSON string.
    .replace("</", "<\\/");
    let mut html = format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <title>{}</title>\n<style>\n{STYLE}</style>\n</head>\n<body>\n<h1>{}</h1>\n",
        markdown::escape(&report.title.replace('`', "")),
        markdown::inline(&report.title)
    );
    if let Some(first) = report.animations.first() {
        let frame = if first.layout.dimensions == 3 {
            "(x forward, y left, z up), each case from the side and from the front"
        } else {
            "(x forward, z up)"
        };
        html += &format!(
            "<p class=\"note\">The crash in the vehicle frame {frame}, drawn from the \
             model's generated geometry every {:.1} ms; the belt's width and the numbers beside \
             its spans show their tension; the bar, the vehicle's deceleration. Played in slow \
             motion; the plots are recorded every 0.1 ms.</p>\n",
            1e3 * FRAME_STEP
        );
    }
    html += "<div id=\"controls\"></div>\n<div id=\"views\"></div>\n<div id=\"plots\"></div>\n\
             <div id=\"status\" data-state=\"loading\"></div>\n<section id=\"summary\">\n";
    html += &markdown::to_html(report.summary);
    html += "</section>\n";
    if !report.figures.is_empty() {
        html += "<section id=\"figures\">\n<h2>Figures</h2>\n";
        for name in report.figures {
            let path = out.path(name)?;
            let svg =
                std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
            let start = svg
                .find("<svg")
                .ok_or_else(|| format!("{}: not an SVG figure (no <svg>)", path.display()))?;
            html += &format!(
                "<figure>{}<figcaption>{}</figcaption></figure>\n",
                &svg[start..],
                markdown::escape(name)
            );
        }
        html += "</section>\n";
    }
    html += &format!(
        "<script id=\"report-data\" type=\"application/json\">{data}</script>\n\
         <script>\n{SCRIPT}</script>\n</body>\n</html>\n"
    );
    out.text(file, &html)
}

/// `x` rounded for the page: to 1e-4 absolute (0.1 mm, 0.1 ms) and at most 5 significant
/// digits, so that the JSON stays small; non-finite values stay as they are (JSON null).
pub fn compact(x: f64) -> f64 {
    if !x.is_finite() || x == 0.0 {
        return x;
    }
    let digits = (4 - x.abs().log10().floor() as i32).min(4);
    if digits >= 0 {
        let scale = 10f64.powi(digits);
        (x * scale).round() / scale
    } else {
        let scale = 10f64.powi(-digits);
        (x / scale).round() * scale
    }
}

#[cfg(test)]
mod tests {
    use super::compact;

    #[test]
    fn compact_keeps_five_digits_and_a_tenth_of_a_millimetre() {
        assert_eq!(compact(0.123456), 0.1235);
        assert_eq!(compact(-0.00004), -0.0);
        assert_eq!(compact(6617.1234), 6617.1);
        assert_eq!(compact(123456.0), 123460.0);
        assert_eq!(compact(0.3), 0.3);
        assert_eq!(format!("{}", compact(1.00005e-1)), "0.1");
        assert!(compact(f64::NAN).is_nan());
    }
}
