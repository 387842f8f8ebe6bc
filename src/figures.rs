//! SVG line plots for the reports (plotters' SVG backend: text as SVG text, no font files).

use plotters::coord::ranged1d::ValueFormatter;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use crate::output_dir::Outputs;

/// One curve: a legend label, x and y values, and whether it is drawn dashed.
pub struct Curve<'a> {
    pub label: &'a str,
    pub x: &'a [f64],
    pub y: &'a [f64],
    pub dashed: bool,
}

/// One panel of a figure.
pub struct Panel<'a> {
    pub y_label: &'a str,
    pub curves: Vec<Curve<'a>>,
}

const COLORS: [RGBColor; 4] = [
    RGBColor(0, 90, 181),
    RGBColor(220, 50, 32),
    RGBColor(0, 140, 70),
    RGBColor(120, 120, 120),
];

/// How the shared x axis is scaled.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum XScale {
    Linear,
    /// Logarithmic (x > 0), for frequency responses.
    Log,
}

/// Stages panels stacked vertically with a shared x axis as the figure `name` of `out`.
pub fn write(
    out: &Outputs,
    name: &str,
    title: &str,
    x_label: &str,
    scale: XScale,
    panels: &[Panel],
) -> Result<(), String> {
    let path = out.path(name)?;
    let height = 260 * panels.len() as u32 + 40;
    {
        let root = SVGBackend::new(&path, (800, height)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let root = root
            .titled(title, ("sans-serif", 20))
            .map_err(|e| e.to_string())?;
        for (area, panel) in root.split_evenly((panels.len(), 1)).iter().zip(panels) {
            draw_panel(area, x_label, scale, panel)?;
        }
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(())
}

fn draw_panel(
    area: &DrawingArea<SVGBackend, plotters::coord::Shift>,
    x_label: &str,
    scale: XScale,
    panel: &Panel,
) -> Result<(), String> {
    let points = || panel.curves.iter().flat_map(|c| c.x.iter().zip(c.y.iter()));
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for (x, y) in points().filter(|(x, y)| x.is_finite() && y.is_finite()) {
        x0 = x0.min(*x);
        x1 = x1.max(*x);
        y0 = y0.min(*y);
        y1 = y1.max(*y);
    }
    if !(x0.is_finite() && x1 > x0) || (scale == XScale::Log && x0 <= 0.0) {
        return Err(format!("panel '{}' has no data to plot", panel.y_label));
    }
    let pad = 0.05 * (y1 - y0).max(1e-9);
    let y_range = (y0 - pad)..(y1 + pad);
    let mut builder = ChartBuilder::on(area);
    builder
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(60);
    match scale {
        XScale::Linear => {
            let chart = builder.build_cartesian_2d(x0..x1, y_range);
            draw_curves(chart.map_err(|e| e.to_string())?, x_label, panel)
        }
        XScale::Log => {
            let chart = builder.build_cartesian_2d((x0..x1).log_scale(), y_range);
            draw_curves(chart.map_err(|e| e.to_string())?, x_label, panel)
        }
    }
}

/// Draws the mesh, the curves and the legend of `panel` on a built chart.
fn draw_curves<'a, X>(
    mut chart: ChartContext<'a, SVGBackend<'a>, Cartesian2d<X, RangedCoordf64>>,
    x_label: &str,
    panel: &Panel,
) -> Result<(), String>
where
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(panel.y_label)
        .draw()
        .map_err(|e| e.to_string())?;
    for (i, curve) in panel.curves.iter().enumerate() {
        let color = COLORS[i % COLORS.len()];
        let data: Vec<(f64, f64)> = curve
            .x
            .iter()
            .copied()
            .zip(curve.y.iter().copied())
            .filter(|(x, y)| x.is_finite() && y.is_finite())
            .collect();
        let series = if curve.dashed {
            chart.draw_series(DashedLineSeries::new(data, 6, 4, color.stroke_width(2)))
        } else {
            chart.draw_series(LineSeries::new(data, color.stroke_width(2)))
        };
        series
            .map_err(|e| e.to_string())?
            .label(curve.label)
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
            });
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(|e| e.to_string())
}

/// Horizontal bars: one row per label with one bar per series (values in %), and a dashed
/// vertical line at `threshold` (%), staged as the figure `name` of `out`.
pub fn write_bars(
    out: &Outputs,
    name: &str,
    title: &str,
    labels: &[String],
    series: &[(&str, Vec<f64>)],
    threshold: f64,
) -> Result<(), String> {
    if labels.is_empty() {
        return Err(format!("{name}: no bars to draw"));
    }
    let path = out.path(name)?;
    let rows = labels.len();
    let height = 22 * rows as u32 + 120;
    let top = series
        .iter()
        .flat_map(|(_, v)| v.iter().copied())
        .filter(|v| v.is_finite())
        .fold(threshold, f64::max)
        * 1.05;
    {
        let root = SVGBackend::new(&path, (900, height)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let root = root
            .titled(title, ("sans-serif", 20))
            .map_err(|e| e.to_string())?;
        let mut chart = ChartBuilder::on(&root)
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(260)
            .build_cartesian_2d(0.0..top, 0.0..rows as f64)
            .map_err(|e| e.to_string())?;
        let label_of = |y: &f64| {
            let k = y.floor() as usize;
            labels
                .get(rows.saturating_sub(k + 1))
                .cloned()
                .unwrap_or_default()
        };
        chart
            .configure_mesh()
            .x_desc("relative RMS change [% of the nominal peak]")
            .y_labels(rows)
            .y_label_formatter(&label_of)
            .disable_y_mesh()
            .draw()
            .map_err(|e| e.to_string())?;
        let width = 0.8 / series.len() as f64;
        for (s, (name, values)) in series.iter().enumerate() {
            let color = COLORS[s % COLORS.len()];
            let bars = values.iter().enumerate().map(|(k, &v)| {
                let y0 = (rows - 1 - k) as f64 + 0.1 + s as f64 * width;
                let v = if v.is_finite() { v } else { top };
                Rectangle::new([(0.0, y0), (v, y0 + width)], color.filled())
            });
            chart
                .draw_series(bars)
                .map_err(|e| e.to_string())?
                .label(*name)
                .legend(move |(x, y)| {
                    Rectangle::new([(x, y - 5), (x + 15, y + 5)], color.filled())
                });
        }
        chart
            .draw_series(DashedLineSeries::new(
                vec![(threshold, 0.0), (threshold, rows as f64)],
                6,
                4,
                BLACK.stroke_width(1),
            ))
            .map_err(|e| e.to_string())?
            .label("threshold")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(1)));
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(|e| e.to_string())?;
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(())
}
