//! PNG plots of a run: position and reference, valve command, pressures.

use crate::scenario::Run;
use plotters::prelude::*;
use std::path::Path;
use std::sync::Once;

static FONT: Once = Once::new();

fn register_font() {
    FONT.call_once(|| {
        // The embedded DejaVu Sans keeps plots independent of the machine's fonts.
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            dejavu::sans::regular(),
        );
    });
}

/// One panel: several series against time, with a y label.
pub struct Panel<'a> {
    pub y_label: &'a str,
    pub series: Vec<(&'a str, Vec<f64>, RGBColor)>,
}

/// Width of the legend column at the right of each panel, px.
const LEGEND_W: u32 = 190;

/// The y range of a panel's finite values, padded; a constant series gets a unit band around
/// it, so its ticks stay readable.
fn y_range(panel: &Panel) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in panel
        .series
        .iter()
        .flat_map(|s| s.1.iter())
        .filter(|v| v.is_finite())
    {
        lo = lo.min(*v);
        hi = hi.max(*v);
    }
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let pad = if hi - lo <= 1e-9 * (1.0 + hi.abs()) {
        1.0
    } else {
        (hi - lo) * 0.08
    };
    (lo - pad, hi + pad)
}

/// The stretches of (t, y) without a missing value.
fn finite_runs(t: &[f64], y: &[f64]) -> Vec<Vec<(f64, f64)>> {
    let mut runs = vec![vec![]];
    for (&a, &b) in t.iter().zip(y) {
        if a.is_finite() && b.is_finite() {
            runs.last_mut().expect("never empty").push((a, b));
        } else if !runs.last().expect("never empty").is_empty() {
            runs.push(vec![]);
        }
    }
    runs.retain(|r| !r.is_empty());
    runs
}

/// Draws stacked panels sharing the time axis `t`.
pub fn plot_panels(path: &Path, title: &str, t: &[f64], panels: &[Panel]) -> Result<(), String> {
    register_font();
    let h = 300 * panels.len() as u32 + 60;
    let root = BitMapBackend::new(path, (1200, h)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let root = root
        .titled(title, ("sans-serif", 22))
        .map_err(|e| e.to_string())?;
    let areas = root.split_evenly((panels.len(), 1));
    let (t0, t1) = (
        t.first().copied().unwrap_or(0.0),
        t.last().copied().unwrap_or(1.0),
    );
    for (area, panel) in areas.iter().zip(panels) {
        // The legend has a column of its own at the right, so it never covers data.
        let (plot_area, legend_area) = area.split_horizontally(area.dim_in_pixel().0 - LEGEND_W);
        let (lo, hi) = y_range(panel);
        let mut chart = ChartBuilder::on(&plot_area)
            .margin(10)
            .margin_right(25)
            .x_label_area_size(35)
            .y_label_area_size(70)
            .build_cartesian_2d(t0..t1.max(t0 + 1e-9), lo..hi)
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_desc("time [s]")
            .y_desc(panel.y_label)
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(|e| e.to_string())?;
        for (_, s, color) in &panel.series {
            // A missing sample breaks the line instead of sending it off the axes.
            for run in finite_runs(t, s) {
                chart
                    .draw_series(LineSeries::new(run, color.stroke_width(2)))
                    .map_err(|e| e.to_string())?;
            }
        }
        for (i, (name, _, color)) in panel.series.iter().enumerate() {
            let y = 30 + 22 * i as i32;
            legend_area
                .draw(&PathElement::new(
                    vec![(5, y), (30, y)],
                    color.stroke_width(3),
                ))
                .map_err(|e| e.to_string())?;
            legend_area
                .draw(&Text::new(
                    name.to_string(),
                    (36, y - 8),
                    ("sans-serif", 14),
                ))
                .map_err(|e| e.to_string())?;
        }
    }
    root.present().map_err(|e| e.to_string())
}

/// The standard plot of a run: position and reference, command, chamber and supply pressures.
pub fn plot_run(run: &Run, path: &Path, title: &str) -> Result<(), String> {
    let t = run.series("time");
    let mm = |v: Vec<f64>| v.into_iter().map(|x| x * 1e3).collect::<Vec<_>>();
    let bar = |v: Vec<f64>| v.into_iter().map(|x| x * 1e-5).collect::<Vec<_>>();
    let mut pos = vec![("position", mm(run.series("position")), BLUE)];
    let reference = run.series("reference");
    if reference.iter().any(|&r| r != 0.0) {
        pos.push(("reference", mm(reference), RED));
    }
    let panels = [
        Panel {
            y_label: "position [mm]",
            series: pos,
        },
        Panel {
            y_label: "command [V]",
            series: vec![("command", run.series("command"), BLACK)],
        },
        Panel {
            y_label: "pressure [bar]",
            series: vec![
                ("p_A", bar(run.series("pressure_a")), BLUE),
                ("p_B", bar(run.series("pressure_b")), RED),
                ("p_S", bar(run.series("supply_pressure")), GREEN),
            ],
        },
    ];
    plot_panels(path, title, &t, &panels)
}
