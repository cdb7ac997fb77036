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
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for (_, s, _) in &panel.series {
            for &v in s {
                if v.is_finite() {
                    lo = lo.min(v);
                    hi = hi.max(v);
                }
            }
        }
        if !lo.is_finite() {
            (lo, hi) = (-1.0, 1.0);
        }
        // A constant series gets a unit band around it, so its ticks stay readable.
        let pad = if hi - lo <= 1e-9 * (1.0 + hi.abs()) {
            1.0
        } else {
            (hi - lo) * 0.08
        };
        let mut chart = ChartBuilder::on(area)
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(70)
            .build_cartesian_2d(t0..t1.max(t0 + 1e-9), (lo - pad)..(hi + pad))
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_desc("time [s]")
            .y_desc(panel.y_label)
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(|e| e.to_string())?;
        for (name, s, color) in &panel.series {
            let c = *color;
            chart
                .draw_series(LineSeries::new(
                    t.iter().copied().zip(s.iter().copied()),
                    c.stroke_width(2),
                ))
                .map_err(|e| e.to_string())?
                .label(*name)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2))
                });
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .label_font(("sans-serif", 14))
            .draw()
            .map_err(|e| e.to_string())?;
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
