//! PNG plots of a run: position and reference, valve command, pressures.

use crate::files::FileError;
use crate::model::params::param;
use crate::model::Parameters;
use crate::scenario::Run;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::path::Path;
use std::sync::Once;

static FONT: Once = Once::new();

pub(crate) fn register_font() {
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
    pub series: Vec<Line<'a>>,
}

/// One line of a panel, drawn in the order given.
pub struct Line<'a> {
    pub name: &'a str,
    pub values: Vec<f64>,
    pub colour: RGBColor,
    /// Drawn wide (and, by its colour, light) beneath what follows, so that both stay visible
    /// where they coincide: a reference, or a measurement under the models of it.
    pub beneath: bool,
}

impl<'a> Line<'a> {
    pub fn new(name: &'a str, values: Vec<f64>, colour: RGBColor) -> Self {
        Line {
            name,
            values,
            colour,
            beneath: false,
        }
    }

    pub fn beneath(name: &'a str, values: Vec<f64>, colour: RGBColor) -> Self {
        Line {
            beneath: true,
            ..Line::new(name, values, colour)
        }
    }
}

/// An envelope panel: (name, minima, maxima, colour) per series, drawn as a band of vertical
/// min-max strokes (thick polylines of millions of steep segments smear in the bitmap backend).
pub struct Bands<'a> {
    pub y_label: &'a str,
    pub bands: Vec<(&'a str, Vec<f64>, Vec<f64>, RGBColor)>,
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
        .flat_map(|s| s.values.iter())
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

type Chart<'a, 'b> =
    ChartContext<'a, BitMapBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;
type Area<'b> = DrawingArea<BitMapBackend<'b>, plotters::coord::Shift>;

/// A titled white page of `n` stacked panels, 300 px each.
fn stacked<'b>(
    path: &'b Path,
    title: &str,
    n: usize,
) -> Result<(Area<'b>, Vec<Area<'b>>), FileError> {
    register_font();
    let h = 300 * n as u32 + 60;
    let root = BitMapBackend::new(path, (1200, h)).into_drawing_area();
    root.fill(&WHITE).map_err(FileError::plot(path))?;
    let root = root
        .titled(title, ("sans-serif", 22))
        .map_err(FileError::plot(path))?;
    let areas = root.split_evenly((n, 1));
    Ok((root, areas))
}

/// A panel's chart (left) and legend column (right, so that the legend never covers data).
fn panel_chart<'a, 'b>(
    area: &'a Area<'b>,
    path: &Path,
    x: std::ops::Range<f64>,
    y: std::ops::Range<f64>,
    x_label: &str,
    y_label: &str,
) -> Result<(Chart<'a, 'b>, Area<'b>), FileError> {
    let (plot_area, legend_area) = area.split_horizontally(area.dim_in_pixel().0 - LEGEND_W);
    let mut chart = ChartBuilder::on(area)
        .margin(10)
        .margin_right(25 + LEGEND_W)
        .x_label_area_size(35)
        .y_label_area_size(70)
        .build_cartesian_2d(x, y)
        .map_err(FileError::plot(path))?;
    drop(plot_area);
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .label_style(("sans-serif", 14))
        .draw()
        .map_err(FileError::plot(path))?;
    Ok((chart, legend_area))
}

/// The legend column: a line sample and the name of each entry.
fn legend(area: &Area, path: &Path, entries: &[(&str, RGBColor)]) -> Result<(), FileError> {
    for (i, (name, color)) in entries.iter().enumerate() {
        let y = 30 + 22 * i as i32;
        area.draw(&PathElement::new(
            vec![(5, y), (30, y)],
            color.stroke_width(3),
        ))
        .map_err(FileError::plot(path))?;
        area.draw(&Text::new(
            name.to_string(),
            (36, y - 8),
            ("sans-serif", 14),
        ))
        .map_err(FileError::plot(path))?;
    }
    Ok(())
}

/// Draws stacked panels sharing the time axis `t`.
pub fn plot_panels(path: &Path, title: &str, t: &[f64], panels: &[Panel]) -> Result<(), FileError> {
    plot_panels_x(path, title, "time [s]", t, panels)
}

/// Draws stacked panels sharing the x axis `x` (labelled `x_label`).
pub fn plot_panels_x(
    path: &Path,
    title: &str,
    x_label: &str,
    t: &[f64],
    panels: &[Panel],
) -> Result<(), FileError> {
    let (root, areas) = stacked(path, title, panels.len())?;
    let (t0, t1) = (
        t.first().copied().unwrap_or(0.0),
        t.last().copied().unwrap_or(1.0),
    );
    for (area, panel) in areas.iter().zip(panels) {
        let (lo, hi) = y_range(panel);
        let (mut chart, legend_area) = panel_chart(
            area,
            path,
            t0..t1.max(t0 + 1e-9),
            lo..hi,
            x_label,
            panel.y_label,
        )?;
        for line in &panel.series {
            let width = if line.beneath { 6 } else { 2 };
            // A missing sample breaks the line instead of sending it off the axes.
            for run in finite_runs(t, &line.values) {
                chart
                    .draw_series(LineSeries::new(run, line.colour.stroke_width(width)))
                    .map_err(FileError::plot(path))?;
            }
        }
        let entries: Vec<(&str, RGBColor)> =
            panel.series.iter().map(|s| (s.name, s.colour)).collect();
        legend(&legend_area, path, &entries)?;
    }
    root.present().map_err(FileError::plot(path))
}

/// Runs longer than this get a zoomed window, an envelope and (irregular seas) a spectrum.
const LONG_RUN_S: f64 = 60.0;
/// Length of the zoomed window of a long run, s.
const ZOOM_S: f64 = 30.0;

fn mm(v: &[f64]) -> Vec<f64> {
    v.iter().map(|x| x * 1e3).collect()
}

/// The plots of a run, by what it is: open loop shows the spool and the command; closed loop
/// the position over its reference and the tracking error; long runs also an envelope of the
/// whole run and, for an irregular sea, the spectrum of the reference against its target.
/// Returns the files written.
pub fn plot_run(
    run: &Run,
    params: &Parameters,
    path: &Path,
    title: &str,
) -> Result<Vec<std::path::PathBuf>, FileError> {
    let t = run.series("time");
    let end = t.last().copied().unwrap_or(0.0);
    let mut written = vec![path.to_path_buf()];
    let from = crate::summary::figures_from(params, end);
    let rows: Vec<usize> = if end > LONG_RUN_S {
        (0..t.len())
            .filter(|&i| t[i] >= from && t[i] <= from + ZOOM_S)
            .collect()
    } else {
        (0..t.len()).collect()
    };
    let pick = |v: &[f64]| rows.iter().map(|&i| v[i]).collect::<Vec<_>>();
    let closed = params.get(param::CONTROLLER_MODE) != 0.0;
    let mut panels = vec![];
    if closed {
        panels.push(Panel {
            y_label: "position [mm]",
            series: vec![
                Line::beneath(
                    "reference",
                    pick(&mm(&run.series("reference"))),
                    RGBColor(255, 140, 140),
                ),
                Line::new("position", pick(&mm(&run.series("position"))), BLUE),
            ],
        });
        panels.push(Panel {
            y_label: "tracking error [mm]",
            series: vec![Line::new(
                "reference - position",
                pick(&mm(&run.series("tracking_error"))),
                RED,
            )],
        });
    } else {
        panels.push(Panel {
            y_label: "spool [mm]",
            series: vec![Line::new(
                "spool position",
                pick(&mm(&run.series("spool_position"))),
                BLUE,
            )],
        });
        panels.push(Panel {
            y_label: "position [mm]",
            series: vec![Line::new(
                "position",
                pick(&mm(&run.series("position"))),
                BLUE,
            )],
        });
    }
    panels.push(Panel {
        y_label: "command [V]",
        series: vec![Line::new("command", pick(&run.series("command")), BLACK)],
    });
    let bar = |v: Vec<f64>| v.into_iter().map(|x| x * 1e-5).collect::<Vec<_>>();
    let mut pressures = vec![];
    // Where a counterbalance valve parts a port from its chamber, the port's own pressure (what a
    // sensor at the valve reads) is drawn first, light: thin, since a wide stroke's joins overshoot
    // the axes at the valve's sharp switching spikes.
    match params.get(param::COUNTERBALANCE_LINE) as i32 {
        1 => pressures.push(Line::new(
            "port A",
            pick(&bar(run.series("port_pressure_a"))),
            RGBColor(150, 170, 255),
        )),
        2 => pressures.push(Line::new(
            "port B",
            pick(&bar(run.series("port_pressure_b"))),
            RGBColor(255, 160, 160),
        )),
        _ => {}
    }
    pressures.extend([
        Line::new("p_A", pick(&bar(run.series("pressure_a"))), BLUE),
        Line::new("p_B", pick(&bar(run.series("pressure_b"))), RED),
        Line::new("p_S", pick(&bar(run.series("supply_pressure"))), GREEN),
    ]);
    panels.push(Panel {
        y_label: "pressure [bar]",
        series: pressures,
    });
    let zoom_title = if end > LONG_RUN_S {
        format!(
            "{title}: {:.0}-{:.0} s of {end:.0} s",
            from,
            (from + ZOOM_S).min(end)
        )
    } else {
        title.to_string()
    };
    plot_panels(path, &zoom_title, &pick(&t), &panels)?;
    if end > LONG_RUN_S {
        written.push(envelope(run, closed, path, title)?);
        if params.get(param::REFERENCE_KIND) as i32 == 3 {
            written.push(spectrum(run, params, from, path, title)?);
        }
    }
    Ok(written)
}

fn sibling(path: &Path, suffix: &str) -> std::path::PathBuf {
    let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("run");
    path.with_file_name(format!("{stem}_{suffix}.png"))
}

/// (bin centres, minima, maxima) of `v` over `bins` equal stretches of `t`.
fn min_max(t: &[f64], v: &[f64], bins: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let per = (t.len() / bins).max(1);
    let mut out = (vec![], vec![], vec![]);
    for (ct, cv) in t.chunks(per).zip(v.chunks(per)) {
        out.0.push(0.5 * (ct[0] + ct[ct.len() - 1]));
        out.1.push(cv.iter().copied().fold(f64::INFINITY, f64::min));
        out.2
            .push(cv.iter().copied().fold(f64::NEG_INFINITY, f64::max));
    }
    out
}

/// Draws stacked envelope panels sharing the time axis `t`.
pub fn plot_bands(path: &Path, title: &str, t: &[f64], panels: &[Bands]) -> Result<(), FileError> {
    let (root, areas) = stacked(path, title, panels.len())?;
    let (t0, t1) = (
        t.first().copied().unwrap_or(0.0),
        t.last().copied().unwrap_or(1.0),
    );
    for (area, panel) in areas.iter().zip(panels) {
        let as_series = Panel {
            y_label: panel.y_label,
            series: panel
                .bands
                .iter()
                .flat_map(|b| {
                    [
                        Line::new(b.0, b.1.clone(), b.3),
                        Line::new(b.0, b.2.clone(), b.3),
                    ]
                })
                .collect(),
        };
        let (lo, hi) = y_range(&as_series);
        let (mut chart, legend_area) = panel_chart(
            area,
            path,
            t0..t1.max(t0 + 1e-9),
            lo..hi,
            "time [s]",
            panel.y_label,
        )?;
        for (_, mins, maxs, color) in &panel.bands {
            let strokes = t
                .iter()
                .zip(mins.iter().zip(maxs))
                .filter(|(_, (a, b))| a.is_finite() && b.is_finite());
            chart
                .draw_series(strokes.map(|(&x, (&a, &b))| {
                    PathElement::new(vec![(x, a), (x, b)], color.stroke_width(1))
                }))
                .map_err(FileError::plot(path))?;
        }
        let entries: Vec<(&str, RGBColor)> = panel.bands.iter().map(|b| (b.0, b.3)).collect();
        legend(&legend_area, path, &entries)?;
    }
    root.present().map_err(FileError::plot(path))
}

/// The whole run as an envelope (min and max per bin), readable however long it is.
fn envelope(
    run: &Run,
    closed: bool,
    path: &Path,
    title: &str,
) -> Result<std::path::PathBuf, FileError> {
    let t = run.series("time");
    let bins = 1500;
    let (tc, lo, hi) = min_max(&t, &mm(&run.series("position")), bins);
    let mut panels = vec![Bands {
        y_label: "position [mm]",
        bands: vec![("position, min-max", lo, hi, BLUE)],
    }];
    if closed {
        let (_, elo, ehi) = min_max(&t, &mm(&run.series("tracking_error")), bins);
        panels.push(Bands {
            y_label: "tracking error [mm]",
            bands: vec![("error, min-max", elo, ehi, RED)],
        });
    }
    let (_, clo, chi) = min_max(&t, &run.series("command"), bins);
    panels.push(Bands {
        y_label: "command [V]",
        bands: vec![("command, min-max", clo, chi, BLACK)],
    });
    let out = sibling(path, "envelope");
    let per = t.last().copied().unwrap_or(0.0) / bins as f64;
    plot_bands(
        &out,
        &format!("{title}: the whole run (min and max per {per:.2} s)"),
        &tc,
        &panels,
    )?;
    Ok(out)
}

/// Welch estimate (Hann window, half overlap) of the density of `x` sampled every `dt`: the
/// frequencies in (0, `f_max`] of an FFT of each segment zero-padded to at least `bins` of them
/// (the padding only samples the same periodogram more finely), and the density there. A sum
/// of rotations per plotted frequency and sample was a tenth of `hydrowave simulate`'s work.
fn welch(x: &[f64], dt: f64, segment: usize, f_max: f64, bins: usize) -> (Vec<f64>, Vec<f64>) {
    let len = ((bins as f64 / (f_max * dt)).ceil() as usize)
        .max(segment)
        .next_power_of_two();
    let df = 1.0 / (len as f64 * dt);
    let top = ((f_max / df).floor() as usize).min(len / 2);
    let f: Vec<f64> = (1..=top).map(|k| k as f64 * df).collect();
    let w: Vec<f64> = (0..segment)
        .map(|k| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * k as f64 / segment as f64).cos())
        .collect();
    let u: f64 = w.iter().map(|v| v * v).sum();
    let fft = realfft::RealFftPlanner::<f64>::new().plan_fft_forward(len);
    let (mut input, mut spectrum) = (fft.make_input_vec(), fft.make_output_vec());
    let mut acc = vec![0.0; top];
    let mut count = 0;
    for seg in x.windows(segment).step_by((segment / 2).max(1)) {
        let mean = seg.iter().sum::<f64>() / segment as f64;
        input.fill(0.0);
        for ((slot, s), wk) in input.iter_mut().zip(seg).zip(&w) {
            *slot = (s - mean) * wk;
        }
        if fft.process(&mut input, &mut spectrum).is_err() {
            break;
        }
        for (a, z) in acc.iter_mut().zip(&spectrum[1..]) {
            *a += 2.0 * dt * z.norm_sqr() / u;
        }
        count += 1;
    }
    let density = acc.iter().map(|a| a / count.max(1) as f64).collect();
    (f, density)
}

/// The spectrum of the reference and of the rod after the ramp against the target JONSWAP at
/// model scale (Froude: f_m = f sqrt(s), S_m = S(f_m / sqrt(s)) / s^2.5).
fn spectrum(
    run: &Run,
    params: &Parameters,
    from: f64,
    path: &Path,
    title: &str,
) -> Result<std::path::PathBuf, FileError> {
    let t = run.series("time");
    let dt_out = if t.len() > 1 { t[1] - t[0] } else { 1e-3 };
    let step = ((0.02 / dt_out).round() as usize).max(1);
    let pick = |v: Vec<f64>| -> Vec<f64> {
        v.iter()
            .zip(&t)
            .filter(|(_, &ti)| ti >= from)
            .map(|(x, _)| *x)
            .step_by(step)
            .collect()
    };
    let (r, x) = (pick(run.series("reference")), pick(run.series("position")));
    let dt = dt_out * step as f64;
    let (hs, tp, gamma, scale) = (
        params.get(param::WAVE_HEIGHT),
        params.get(param::WAVE_PERIOD),
        params.get(param::WAVE_GAMMA),
        params.get(param::WAVE_SCALE),
    );
    let fp = scale.sqrt() / tp;
    let segment = ((8.0 / fp / dt).round() as usize).clamp(64, r.len().max(64));
    let (f, of_reference) = welch(&r, dt, segment, 4.0 * fp, 160);
    let (_, of_position) = welch(&x, dt, segment, 4.0 * fp, 160);
    let to_cm2 = |v: Vec<f64>| v.into_iter().map(|s| s * 1e4).collect::<Vec<_>>();
    let target: Vec<f64> = f
        .iter()
        .map(|&fm| {
            crate::model::waves::jonswap_density(fm / scale.sqrt(), hs, tp, gamma) / scale.powf(2.5)
        })
        .collect();
    let panels = [Panel {
        y_label: "density [cm2 s]",
        series: vec![
            Line::new("target JONSWAP", to_cm2(target), BLACK),
            Line::beneath("reference", to_cm2(of_reference), RED),
            Line::new("position", to_cm2(of_position), BLUE),
        ],
    }];
    let out = sibling(path, "spectrum");
    plot_panels_x(
        &out,
        &format!("{title}: spectrum after the ramp, model scale"),
        "frequency [Hz]",
        &f,
        &panels,
    )?;
    Ok(out)
}

/// Cell edges of a sorted grid: midpoints between neighbours, half a spacing beyond the ends.
mod envelope;
pub use envelope::plot_envelope;
