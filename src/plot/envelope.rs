//! The envelope plot of one campaign group: heat maps over (Tp, Hs) of the tracking error and of
//! the share of samples the rig cannot follow, each with its colour bar, the analytic and the
//! simulated limit, and the PTO power contours.

use crate::envelope::{Map, Overlay, REPRODUCED_SHARE};
use crate::files::FileError;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::colors::colormaps::ViridisRGB;
use std::path::Path;

type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;

/// One heat map: its caption, which figure of a cell it shows, and whether on a log scale.
struct Panel {
    label: &'static str,
    value: fn(&(f64, f64, f64, f64, f64)) -> f64,
    log: bool,
}

const PANELS: [Panel; 2] = [
    Panel {
        label: "tracking RMS [% of Hs]",
        value: |c| c.2,
        log: true,
    },
    Panel {
        label: "share of samples not followable",
        value: |c| c.3,
        log: false,
    },
];

pub fn plot_envelope(path: &Path, map: &Map, overlay: &Overlay) -> Result<(), FileError> {
    super::register_font();
    let root = BitMapBackend::new(path, (1500, 640)).into_drawing_area();
    root.fill(&WHITE).map_err(FileError::plot(path))?;
    let title = format!(
        "Capability envelope, {}: JONSWAP seas, Hs and Tp at full scale",
        map.title
    );
    let root = root
        .titled(&title, ("sans-serif", 22))
        .map_err(FileError::plot(path))?;
    for (area, panel) in root.split_evenly((1, 2)).iter().zip(&PANELS) {
        let (chart_area, bar_area) = area.split_horizontally(area.dim_in_pixel().0 - 110);
        let range = value_range(map, panel);
        heat_map(&chart_area, map, overlay, panel, range).map_err(FileError::plot(path))?;
        colour_bar(&bar_area, panel, range).map_err(FileError::plot(path))?;
    }
    root.present().map_err(FileError::plot(path))
}

type DrawResult =
    Result<(), DrawingAreaErrorKind<<BitMapBackend<'static> as DrawingBackend>::ErrorType>>;

/// The value a panel colours a cell by (log10 on a log scale; 1e-3 % is the floor).
fn shown(panel: &Panel, c: &(f64, f64, f64, f64, f64)) -> f64 {
    let v = (panel.value)(c);
    if panel.log {
        v.max(1e-3).log10()
    } else {
        v
    }
}

fn value_range(map: &Map, panel: &Panel) -> (f64, f64) {
    let (lo, hi) = map
        .cells
        .iter()
        .map(|c| shown(panel, c))
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if hi > lo {
        (lo, hi)
    } else {
        (lo - 0.5, lo + 0.5)
    }
}

fn edges(v: &[f64]) -> Vec<f64> {
    if v.len() < 2 {
        let x = v.first().copied().unwrap_or(0.0);
        return vec![x - 0.5, x + 0.5];
    }
    let mut e = vec![v[0] - 0.5 * (v[1] - v[0])];
    e.extend(v.windows(2).map(|w| 0.5 * (w[0] + w[1])));
    e.push(v[v.len() - 1] + 0.5 * (v[v.len() - 1] - v[v.len() - 2]));
    e
}

fn heat_map(
    area: &Area,
    map: &Map,
    overlay: &Overlay,
    panel: &Panel,
    (lo, hi): (f64, f64),
) -> DrawResult {
    let (te, he) = (edges(&map.tp), edges(&map.hs));
    let (x, y) = (te[0]..te[te.len() - 1], he[0]..he[he.len() - 1]);
    let mut chart = ChartBuilder::on(area)
        .caption(panel.label, ("sans-serif", 17))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(55)
        .build_cartesian_2d(x.clone(), y.clone())?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("Tp [s]")
        .y_desc("Hs [m]")
        .label_style(("sans-serif", 13))
        .draw()?;
    let cell = |v: f64, grid: &[f64], e: &[f64]| {
        let i = grid.iter().position(|g| *g == v).unwrap_or(0);
        (e[i], e[i + 1])
    };
    chart.draw_series(map.cells.iter().map(|c| {
        let ((x0, x1), (y0, y1)) = (cell(c.0, &map.tp, &te), cell(c.1, &map.hs, &he));
        let colour = ViridisRGB::get_color(((shown(panel, c) - lo) / (hi - lo)) as f32);
        Rectangle::new([(x0, y0), (x1, y1)], colour.filled())
    }))?;
    let clip = |(a, b): (f64, f64)| (a, b.clamp(y.start, y.end));
    for (level, line) in &overlay.contours {
        let line: Vec<(f64, f64)> = line.iter().copied().map(clip).collect();
        chart.draw_series(LineSeries::new(
            line.clone(),
            WHITE.mix(0.8).stroke_width(1),
        ))?;
        if let Some((tp, hs)) = label_place(&line, &overlay.analytic) {
            let label = format!("{} W", fmt_power(*level));
            chart.draw_series(std::iter::once(Text::new(
                label,
                (tp, hs + 0.012 * (y.end - y.start)),
                ("sans-serif", 13).into_font().color(&WHITE),
            )))?;
        }
    }
    let analytic: Vec<(f64, f64)> = overlay.analytic.iter().copied().map(clip).collect();
    chart
        .draw_series(LineSeries::new(analytic, RED.stroke_width(3)))?
        .label("analytic limit (largest wave 1.86 Hs within velocity and stroke)")
        .legend(|(a, b)| PathElement::new(vec![(a, b), (a + 20, b)], RED.stroke_width(3)));
    let steps = simulated_steps(&overlay.simulated, &map.tp, &te, he[0]);
    chart.draw_series(LineSeries::new(steps.clone(), BLACK.stroke_width(5)))?;
    chart
        .draw_series(LineSeries::new(steps, WHITE.stroke_width(3)))?
        .label(format!(
            "simulated limit (< {:.0} % of samples not followable)",
            100.0 * REPRODUCED_SHARE
        ))
        .legend(|(a, b)| PathElement::new(vec![(a, b), (a + 20, b)], BLACK.stroke_width(3)));
    chart
        .draw_series(std::iter::empty::<Rectangle<(f64, f64)>>())?
        .label("PTO mean power contours, W")
        .legend(|(a, b)| {
            PathElement::new(vec![(a, b), (a + 20, b)], BLACK.mix(0.4).stroke_width(1))
        });
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .label_font(("sans-serif", 13))
        .draw()
}

/// Where a contour's label goes: the point of its inner 80 % farthest from the analytic limit
/// (so that no label sits on the limits, which follow it).
fn label_place(line: &[(f64, f64)], analytic: &[(f64, f64)]) -> Option<(f64, f64)> {
    let limit_at = |tp: f64| {
        analytic
            .iter()
            .min_by(|a, b| (a.0 - tp).abs().total_cmp(&(b.0 - tp).abs()))
            .map_or(f64::NAN, |p| p.1)
    };
    let n = line.len();
    line[n / 10..n - n / 10].iter().copied().max_by(|a, b| {
        (a.1 - limit_at(a.0))
            .abs()
            .total_cmp(&(b.1 - limit_at(b.0)).abs())
    })
}

/// The simulated limit as a staircase along the top of the last reproduced cell of each column.
fn simulated_steps(
    limit: &[(f64, Option<f64>)],
    tp: &[f64],
    te: &[f64],
    bottom: f64,
) -> Vec<(f64, f64)> {
    let hs_edges = |hs: Option<f64>| hs.map_or(bottom, |h| h);
    let mut steps = vec![];
    for (i, (_, hs)) in limit.iter().enumerate().take(tp.len()) {
        let top = hs_edges(*hs);
        steps.push((te[i], top));
        steps.push((te[i + 1], top));
    }
    steps
}

fn fmt_power(w: f64) -> String {
    if w >= 1.0 {
        format!("{w:.0}")
    } else {
        format!("{w}")
    }
}

fn colour_bar(area: &Area, panel: &Panel, (lo, hi): (f64, f64)) -> DrawResult {
    let mut chart = ChartBuilder::on(area)
        .margin_top(42)
        .margin_bottom(52)
        .margin_right(8)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..1.0, lo..hi)?;
    let log = panel.log;
    chart
        .configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_labels(8)
        .y_label_formatter(&|v| {
            if log {
                let x = 10f64.powf(*v);
                // Rounded before the choice, so that 9.9999 reads "10 %", not "10.0".
                if x >= 9.95 {
                    format!("{x:.0} %")
                } else if x >= 0.995 {
                    format!("{x:.1} %")
                } else {
                    format!("{x:.2} %")
                }
            } else {
                format!("{v:.2}")
            }
        })
        .label_style(("sans-serif", 12))
        .draw()?;
    let n = 100;
    chart.draw_series((0..n).map(|i| {
        let (a, b) = (
            lo + (hi - lo) * i as f64 / n as f64,
            lo + (hi - lo) * (i + 1) as f64 / n as f64,
        );
        Rectangle::new(
            [(0.0, a), (1.0, b)],
            ViridisRGB::get_color(i as f32 / (n - 1) as f32).filled(),
        )
    }))?;
    Ok(())
}
