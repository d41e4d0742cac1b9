//! `aeolian plot`: a PNG of a dataset (amplitude against wind speed, one line per damper type
//! and position; and one run's time history), with a `.txt` sidecar holding the same series as
//! numbers. Text is drawn with a font compiled in (Hack, from `epaint_default_fonts`), so no
//! system font or C library is needed.

use aeolian_engine::read::{read_histories, read_records, RunRecord};
use aeolian_engine::row::STANDARD_COLUMNS;
use anyhow::{anyhow, bail, Result};
use plotters::coord::ranged1d::ValueFormatter;
use plotters::prelude::*;
use plotters::style::{register_font, FontStyle};
use std::fmt::Write as _;
use std::path::Path;
use std::sync::OnceLock;

pub(crate) const FONT: &str = "sans-serif";

pub(crate) fn ensure_font() -> Result<()> {
    static OK: OnceLock<bool> = OnceLock::new();
    let ok = *OK.get_or_init(|| {
        register_font(FONT, FontStyle::Normal, epaint_default_fonts::HACK_REGULAR).is_ok()
    });
    if ok {
        Ok(())
    } else {
        bail!("the built-in plot font could not be loaded")
    }
}

pub(crate) fn pe<E: std::fmt::Display>(e: E) -> anyhow::Error {
    anyhow!("plot: {e}")
}

/// Standard columns that are inputs of a run (besides wind and the damper): a line never mixes
/// two values of one.
const INPUT_COLUMNS: &[&str] = &["grid", "span_length_m", "tension_pct_rts"];

/// The run `id` names: itself, or the one run id it is a prefix of.
fn find_run<'a>(rows: &'a [RunRecord], id: &str, dir: &Path) -> Result<&'a RunRecord> {
    if let Some(r) = rows.iter().find(|r| r.run_id == id) {
        return Ok(r);
    }
    let hits: Vec<&RunRecord> = rows
        .iter()
        .filter(|r| !id.is_empty() && r.run_id.starts_with(id))
        .collect();
    match hits.len() {
        1 => Ok(hits[0]),
        0 => bail!(
            "no run `{id}` in {} (a run id, or a prefix of exactly one)",
            dir.display()
        ),
        n => {
            let mut ids: Vec<String> = hits.iter().take(5).map(|r| r.run_id.clone()).collect();
            if n > 5 {
                ids.push("...".into());
            }
            bail!(
                "`{id}` is the prefix of {n} run ids in {} ({}): give more digits",
                dir.display(),
                ids.join(", ")
            )
        }
    }
}

/// One line of the amplitude panel.
struct Series {
    label: String,
    points: Vec<(f64, f64)>,
}

/// Groups the ok runs by damper type and position (and by any other axis that varies, so a
/// line never mixes, say, two tensions), each line sorted by wind speed; amplitudes in mm.
fn amplitude_series(rows: &[RunRecord]) -> Vec<Series> {
    let ok: Vec<&RunRecord> = rows
        .iter()
        .filter(|r| {
            r.status.is_ok() && r.f64("wind_speed_mps").is_some() && r.f64("amplitude_m").is_some()
        })
        .collect();
    // Axis columns other than wind and the damper keys (which damper_type/_position_m cover).
    let extra: Vec<String> = ok
        .first()
        .map(|r| {
            r.cells
                .keys()
                .filter(|k| {
                    !STANDARD_COLUMNS.contains(&k.as_str())
                        && !k.ends_with("_json")
                        && !k.starts_with("dampers_")
                        && !k.starts_with("wind_")
                })
                .cloned()
                .collect()
        })
        .unwrap_or_default();
    // And the standard columns that are inputs (an axis may be stored in one: span length,
    // tension): every input that varies splits the lines.
    let extra: Vec<String> = INPUT_COLUMNS
        .iter()
        .map(|c| c.to_string())
        .chain(extra)
        .collect();
    let varying: Vec<&String> = extra
        .iter()
        .filter(|k| ok.iter().any(|r| r.cell(k) != ok[0].cell(k)))
        .collect();
    let mut groups: Vec<(String, Series)> = Vec::new();
    for r in ok {
        let ty = r.str("damper_type").unwrap_or("?").to_string();
        let mut label = match r.f64("damper_position_m") {
            Some(p) => format!(
                "{ty} at {p} m{}",
                if r.bool("damper_mirror") == Some(true) {
                    " (+ mirror)"
                } else {
                    ""
                }
            ),
            None => ty,
        };
        for k in &varying {
            let v = r.json(k);
            let _ = write!(
                label,
                ", {k}={}",
                v.as_str()
                    .map(String::from)
                    .unwrap_or_else(|| v.to_string())
            );
        }
        if r.bool("surrogate") == Some(true) {
            label.push_str(" [surrogate damper]");
        }
        let pt = (
            r.f64("wind_speed_mps").unwrap(),
            r.f64("amplitude_m").unwrap() * 1e3,
        );
        match groups.iter_mut().find(|(l, _)| *l == label) {
            Some((_, s)) => s.points.push(pt),
            None => groups.push((
                label.clone(),
                Series {
                    label,
                    points: vec![pt],
                },
            )),
        }
    }
    let mut out: Vec<Series> = groups.into_iter().map(|(_, s)| s).collect();
    for s in &mut out {
        s.points.sort_by(|a, b| a.0.total_cmp(&b.0));
    }
    out.sort_by(|a, b| a.label.cmp(&b.label));
    out
}

/// A legend label cut to what the legend panel holds (the .txt has it whole).
fn short_label(label: &str) -> String {
    const FITS: usize = 62;
    if label.chars().count() <= FITS {
        label.to_string()
    } else {
        let mut s: String = label.chars().take(FITS - 1).collect();
        s.push('…');
        s
    }
}

/// Plots a dataset: amplitude (mm) against wind speed, one line per damper type and position
/// (top), and the displacement history of `run_id` at every probe (bottom; default: the ok run
/// with the largest amplitude). Writes `out_png` and, beside it, a `.txt` with the plotted
/// series as numbers.
pub fn plot(dir: &Path, out_png: &Path, run_id: Option<&str>) -> Result<()> {
    ensure_font()?;
    let rows = read_records(dir)?;
    if rows.is_empty() {
        bail!("{} has no runs to plot", dir.display());
    }
    let series = amplitude_series(&rows);
    // Whether the plotted runs were steady, for the title.
    let plotted: Vec<&RunRecord> = rows
        .iter()
        .filter(|r| r.status.is_ok() && r.f64("amplitude_m").is_some())
        .collect();
    let steady = plotted
        .iter()
        .filter(|r| r.bool("steady") == Some(true))
        .count();
    let steadiness = if steady == plotted.len() {
        format!("all {steady} runs steady")
    } else {
        format!(
            "{steady} of {} runs steady (the others end at their duration, wandering or decayed: read as bounds)",
            plotted.len()
        )
    };
    let chosen: &RunRecord = match run_id {
        Some(id) => find_run(&rows, id, dir)?,
        None => rows
            .iter()
            .filter(|r| r.status.is_ok())
            .max_by(|a, b| {
                a.f64("amplitude_m")
                    .unwrap_or(f64::MIN)
                    .total_cmp(&b.f64("amplitude_m").unwrap_or(f64::MIN))
            })
            .unwrap_or(&rows[0]),
    };
    let chosen_id = chosen.run_id.clone();
    let hist = read_histories(dir, &chosen_id)?;

    let mut txt = String::new();
    let _ = writeln!(
        txt,
        "aeolian plot of {} ({} runs)",
        dir.display(),
        rows.len()
    );
    let _ = writeln!(txt, "\ntop ({steadiness}): amplitude a_eq (energy-equivalent antinode, docs/physics.md §2.4, mm) against wind speed (m/s), runs with status ok; one line per damper type and position");
    if series.is_empty() {
        let _ = writeln!(txt, "  (no ok runs with wind)");
    }
    for (i, s) in series.iter().enumerate() {
        let c = Palette99::pick(i).to_rgba();
        let _ = writeln!(
            txt,
            "  line {} colour #{:02x}{:02x}{:02x}: {}",
            i + 1,
            c.0,
            c.1,
            c.2,
            s.label
        );
        for (x, y) in &s.points {
            let _ = writeln!(txt, "    {x:8.3} m/s  {y:10.4} mm");
        }
    }
    let describe = |r: &RunRecord| {
        let ty = r.str("damper_type").unwrap_or("?");
        let pos = r
            .f64("damper_position_m")
            .map(|p| format!(" at {p} m"))
            .unwrap_or_default();
        let sur = if r.bool("surrogate") == Some(true) {
            " [surrogate damper]"
        } else {
            ""
        };
        let wind = r
            .f64("wind_speed_mps")
            .map(|w| format!("wind {w} m/s, "))
            .unwrap_or_default();
        format!("{wind}damper {ty}{pos}{sur}, status {}", r.status)
    };
    let title2 = format!("run {chosen_id}: {}", describe(chosen));
    let _ = writeln!(
        txt,
        "\nbottom: displacement y (mm) against time t (s) of {title2}"
    );
    for (i, h) in hist.iter().enumerate() {
        let c = Palette99::pick(i).to_rgba();
        let (lo, hi) = h
            .y_m
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &y| {
                (a.min(y), b.max(y))
            });
        let _ = writeln!(txt, "  probe {} at {} m, colour #{:02x}{:02x}{:02x}: {} samples, t {}..{} s, y {:.4}..{:.4} mm", h.probe, h.position_m, c.0, c.1, c.2, h.t_s.len(), h.t_s.first().unwrap_or(&0.0), h.t_s.last().unwrap_or(&0.0), lo * 1e3, hi * 1e3);
    }

    // Drawn under a hidden name ending in .png (the encoder goes by the extension), then renamed.
    let tmp_png = out_png.with_file_name(format!(
        ".{}.{}.tmp.png",
        out_png.file_stem().unwrap_or_default().to_string_lossy(),
        std::process::id()
    ));
    {
        let root = BitMapBackend::new(&tmp_png, (1200, 1000)).into_drawing_area();
        root.fill(&WHITE).map_err(pe)?;
        let (top_all, bottom) = root.split_vertically(500);
        // The legend gets its own panel right of the chart, so it never covers a line.
        let (top, legend) = top_all.split_horizontally(760);

        let xs = series.iter().flat_map(|s| s.points.iter().map(|p| p.0));
        let (x0, x1) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
        let (x0, x1) = if x0.is_finite() {
            (x0 - 0.25, x1 + 0.25)
        } else {
            (0.0, 1.0)
        };
        let y1 = series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.1))
            .fold(0.0f64, f64::max);
        let y1 = if y1 > 0.0 { y1 * 1.15 } else { 1.0 };
        let mut c = ChartBuilder::on(&top)
            .caption(
                format!("amplitude a_eq against wind speed: {steadiness}"),
                (FONT, 17),
            )
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d(x0..x1, 0.0..y1)
            .map_err(pe)?;
        c.configure_mesh()
            .x_desc("wind speed (m/s)")
            .y_desc("amplitude a_eq, zero-to-peak (mm)")
            .label_style((FONT, 14))
            .draw()
            .map_err(pe)?;
        for (i, s) in series.iter().enumerate() {
            let color = Palette99::pick(i).mix(1.0);
            c.draw_series(LineSeries::new(s.points.clone(), color.stroke_width(2)))
                .map_err(pe)?;
            c.draw_series(s.points.iter().map(|&p| Circle::new(p, 3, color.filled())))
                .map_err(pe)?;
        }
        // The legend panel: one entry per line, as many as fit.
        let rows_fit = ((500 - 40) / 18) as usize;
        for (i, s) in series.iter().enumerate().take(rows_fit) {
            let color = Palette99::pick(i).mix(1.0);
            let y = 40 + 18 * i as i32;
            legend
                .draw(&PathElement::new(
                    vec![(5, y), (25, y)],
                    color.stroke_width(2),
                ))
                .map_err(pe)?;
            legend
                .draw(&Text::new(short_label(&s.label), (30, y - 7), (FONT, 11)))
                .map_err(pe)?;
        }
        if series.len() > rows_fit {
            legend
                .draw(&Text::new(
                    format!("… and {} more (see the .txt)", series.len() - rows_fit),
                    (5, 40 + 18 * rows_fit as i32),
                    (FONT, 12),
                ))
                .map_err(pe)?;
        }

        let t1 = hist
            .iter()
            .filter_map(|h| h.t_s.last().copied())
            .fold(0.0f64, f64::max);
        let t0 = hist
            .iter()
            .filter_map(|h| h.t_s.first().copied())
            .fold(t1, f64::min);
        let ya = hist
            .iter()
            .flat_map(|h| h.y_m.iter())
            .filter(|y| y.is_finite())
            .fold(0.0f64, |m, y| m.max(y.abs()))
            * 1e3;
        let ya = if ya > 0.0 { ya * 1.1 } else { 1.0 };
        let t1 = if t1 > t0 { t1 } else { t0 + 1.0 };
        let mut c = ChartBuilder::on(&bottom)
            .caption(&title2, (FONT, 18))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d(t0..t1, -ya..ya)
            .map_err(pe)?;
        c.configure_mesh()
            .x_desc("time (s)")
            .y_desc("displacement y (mm)")
            .label_style((FONT, 14))
            .draw()
            .map_err(pe)?;
        for (i, h) in hist.iter().enumerate() {
            let color = Palette99::pick(i).mix(1.0);
            let pts: Vec<(f64, f64)> = h
                .t_s
                .iter()
                .zip(&h.y_m)
                .filter(|(_, y)| y.is_finite())
                .map(|(&t, &y)| (t, y * 1e3))
                .collect();
            c.draw_series(LineSeries::new(pts, color.stroke_width(1)))
                .map_err(pe)?
                .label(format!("probe {} at {} m", h.probe, h.position_m))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                });
        }
        if !hist.is_empty() {
            c.configure_series_labels()
                .label_font((FONT, 13))
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .position(SeriesLabelPosition::UpperRight)
                .draw()
                .map_err(pe)?;
        }
        root.present().map_err(pe)?;
    }
    std::fs::rename(&tmp_png, out_png)
        .map_err(|e| anyhow!("cannot write {}: {e}", out_png.display()))?;
    aeolian_engine::write_atomic(&out_png.with_extension("txt"), &txt)?;
    Ok(())
}

/// Axes, one line per series (`alpha`, `width` px) and the legend, on either kind of x axis.
fn draw_lines<'a, DB, X, Y>(
    c: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
    x_desc: &str,
    y_desc: &str,
    series: &[(String, Vec<(f64, f64)>)],
    alpha: f64,
    width: u32,
) -> Result<()>
where
    DB: DrawingBackend + 'a,
    DB::ErrorType: 'static,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let marks = vec![false; series.len()];
    draw_marked(c, x_desc, y_desc, series, &marks, alpha, width)
}

/// The grid, axis descriptions and tick labels of a chart.
fn draw_mesh<'a, DB, X, Y>(
    c: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
    x_desc: &str,
    y_desc: &str,
) -> Result<()>
where
    DB: DrawingBackend + 'a,
    DB::ErrorType: 'static,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    c.configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| tick(*v))
        .label_style((FONT, 14))
        .draw()
        .map_err(pe)
}

/// The series' legend box.
fn draw_legend<'a, DB, X, Y>(c: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>) -> Result<()>
where
    DB: DrawingBackend + 'a,
    DB::ErrorType: 'static,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    c.configure_series_labels()
        .label_font((FONT, 13))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(pe)
}

/// An axis label: a short decimal, or an exponent for very large or small values.
pub(crate) fn tick(v: f64) -> String {
    let a = v.abs();
    if a != 0.0 && !(1e-3..1e5).contains(&a) {
        format!("{v:.1e}")
    } else {
        let t = format!("{v:.3}");
        let t = t.trim_end_matches('0').trim_end_matches('.');
        t.to_string()
    }
}

/// ((x min, x max), (y min, y max)) over the finite points of `series` (±∞ when there are none).
pub(crate) fn bounds(series: &[(String, Vec<(f64, f64)>)]) -> ((f64, f64), (f64, f64)) {
    let empty = (f64::INFINITY, f64::NEG_INFINITY);
    series
        .iter()
        .flat_map(|(_, p)| p.iter().copied())
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .fold((empty, empty), |((x0, x1), (y0, y1)), (x, y)| {
            ((x0.min(x), x1.max(x)), (y0.min(y), y1.max(y)))
        })
}

/// The hidden temporary a PNG is drawn into before it is renamed into place.
pub(crate) fn hidden_tmp(out_png: &Path) -> std::path::PathBuf {
    out_png.with_file_name(format!(
        ".{}.tmp.png",
        out_png
            .file_name()
            .map(|f| f.to_string_lossy())
            .unwrap_or_default()
    ))
}

/// Renames the finished PNG into place and writes the `.txt` sidecar with the same numbers.
pub(crate) fn publish_with_sidecar(
    tmp_png: &Path,
    out_png: &Path,
    title: &str,
    x_desc: &str,
    y_desc: &str,
    series: &[(String, Vec<(f64, f64)>)],
) -> Result<()> {
    std::fs::rename(tmp_png, out_png)
        .map_err(|e| anyhow!("cannot write {}: {e}", out_png.display()))?;
    let mut txt = format!("{title}\nx: {x_desc}\ny: {y_desc}\n");
    for (label, p) in series {
        let _ = writeln!(txt, "\n[{label}]");
        for (x, y) in p {
            let _ = writeln!(txt, "{x}\t{y}");
        }
    }
    aeolian_engine::write_atomic(&out_png.with_extension("txt"), &txt)
}

/// A single-panel line plot with x on a log scale, written atomically with a `.txt`
/// sidecar of the same numbers; used by `aeolian damper` for the power characteristic.
pub fn line_plot(
    out_png: &Path,
    title: &str,
    x_desc: &str,
    y_desc: &str,
    series: &[(String, Vec<(f64, f64)>)],
) -> Result<()> {
    log_plot(out_png, title, x_desc, y_desc, series, false)
}

/// The same with both axes on log scales (non-positive points left out); used by
/// `aeolian wind-power` for the power against amplitude.
pub fn loglog_plot(
    out_png: &Path,
    title: &str,
    x_desc: &str,
    y_desc: &str,
    series: &[(String, Vec<(f64, f64)>)],
) -> Result<()> {
    let positive: Vec<(String, Vec<(f64, f64)>)> = series
        .iter()
        .map(|(l, p)| {
            (
                l.clone(),
                p.iter()
                    .copied()
                    .filter(|&(x, y)| x > 0.0 && y > 0.0)
                    .collect(),
            )
        })
        .collect();
    log_plot(out_png, title, x_desc, y_desc, &positive, true)
}

fn log_plot(
    out_png: &Path,
    title: &str,
    x_desc: &str,
    y_desc: &str,
    series: &[(String, Vec<(f64, f64)>)],
    log_y: bool,
) -> Result<()> {
    ensure_font()?;
    let ((x0, x1), (y0, y1)) = bounds(series);
    if x0.partial_cmp(&x1) != Some(std::cmp::Ordering::Less) {
        bail!("nothing to plot");
    }
    let tmp_png = hidden_tmp(out_png);
    {
        let root = BitMapBackend::new(&tmp_png, (1000, 600)).into_drawing_area();
        root.fill(&WHITE).map_err(pe)?;
        let mut b = ChartBuilder::on(&root);
        b.caption(title, (FONT, 20))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(80);
        if log_y {
            let (y0, y1) = (y0 / 1.2, y1 * 1.2);
            let mut c = b
                .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
                .map_err(pe)?;
            draw_lines(&mut c, x_desc, y_desc, series, 1.0, 2)?;
        } else {
            let (y0, y1) = (y0.min(0.0), if y1 > y0 { y1 * 1.05 } else { y0 + 1.0 });
            let mut c = b
                .build_cartesian_2d((x0..x1).log_scale(), y0..y1)
                .map_err(pe)?;
            draw_lines(&mut c, x_desc, y_desc, series, 1.0, 2)?;
        }
        root.present().map_err(pe)?;
    }
    publish_with_sidecar(&tmp_png, out_png, title, x_desc, y_desc, series)
}

/// A trajectory plot with linear axes (e.g. a particle's vertical against its lateral
/// displacement, the paper's Figs. 16–17), written atomically with a `.txt` sidecar of the same
/// numbers; used by `aeolian run --out` for 3-D runs.
pub fn orbit_plot(
    out_png: &Path,
    title: &str,
    x_desc: &str,
    y_desc: &str,
    series: &[(String, Vec<(f64, f64)>)],
) -> Result<()> {
    ensure_font()?;
    let ((x0, x1), (y0, y1)) = bounds(series);
    if !(x0.is_finite() && y0.is_finite()) {
        bail!("nothing to plot");
    }
    let pad = |a: f64, b: f64| {
        let d = if b > a {
            0.05 * (b - a)
        } else {
            1e-6_f64.max(a.abs() * 0.05)
        };
        (a - d, b + d)
    };
    let ((x0, x1), (y0, y1)) = (pad(x0, x1), pad(y0, y1));
    let tmp_png = hidden_tmp(out_png);
    {
        let root = BitMapBackend::new(&tmp_png, (900, 700)).into_drawing_area();
        root.fill(&WHITE).map_err(pe)?;
        let mut b = ChartBuilder::on(&root);
        b.caption(title, (FONT, 18))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(80);
        let mut c = b.build_cartesian_2d(x0..x1, y0..y1).map_err(pe)?;
        draw_lines(&mut c, x_desc, y_desc, series, 0.8, 1)?;
        root.present().map_err(pe)?;
    }
    publish_with_sidecar(&tmp_png, out_png, title, x_desc, y_desc, series)
}

/// A labelled series of (x, y) points, and whether it is drawn as marks (measured) or a line.
pub type MarkedSeries = (String, Vec<(f64, f64)>, bool);

/// One panel of [`panels_plot`]: its y axis and its series, each drawn as a line or as marks.
pub struct Panel {
    pub y_desc: String,
    /// Log scale on y (non-positive points left out).
    pub log_y: bool,
    /// (label, points, marks): marks for measured points, a line for a model.
    pub series: Vec<MarkedSeries>,
}

/// Panels stacked over one log-scaled x axis (e.g. `aeolian damper fit`'s |Z|, phase and power
/// against frequency), written atomically with a `.txt` sidecar of every panel's numbers.
pub fn panels_plot(out_png: &Path, title: &str, x_desc: &str, panels: &[Panel]) -> Result<()> {
    ensure_font()?;
    let all: Vec<(String, Vec<(f64, f64)>)> = panels
        .iter()
        .flat_map(|p| {
            p.series.iter().map(|(l, pts, _)| {
                let pts = pts
                    .iter()
                    .copied()
                    .filter(|&(_, y)| !p.log_y || y > 0.0)
                    .collect();
                (format!("{}: {l}", p.y_desc), pts)
            })
        })
        .collect();
    let ((x0, x1), _) = bounds(&all);
    if x0.partial_cmp(&x1) != Some(std::cmp::Ordering::Less) || x0 <= 0.0 {
        bail!("nothing to plot");
    }
    let tmp_png = hidden_tmp(out_png);
    {
        let h = 330 * panels.len() as u32 + 40;
        let root = BitMapBackend::new(&tmp_png, (1000, h)).into_drawing_area();
        root.fill(&WHITE).map_err(pe)?;
        let root = root.titled(title, (FONT, 20)).map_err(pe)?;
        let areas = root.split_evenly((panels.len(), 1));
        let mut k = 0;
        for (panel, area) in panels.iter().zip(areas) {
            let series: Vec<(String, Vec<(f64, f64)>)> = all[k..k + panel.series.len()].to_vec();
            k += panel.series.len();
            let (_, (y0, y1)) = bounds(&series);
            let mut b = ChartBuilder::on(&area);
            b.margin(12).x_label_area_size(40).y_label_area_size(80);
            let marks: Vec<bool> = panel.series.iter().map(|s| s.2).collect();
            if panel.log_y {
                let mut c = b
                    .build_cartesian_2d((x0..x1).log_scale(), ((y0 / 1.2)..(y1 * 1.2)).log_scale())
                    .map_err(pe)?;
                draw_marked(&mut c, x_desc, &panel.y_desc, &series, &marks, 1.0, 2)?;
            } else {
                let pad = 0.05 * (y1 - y0).max(1e-9);
                let mut c = b
                    .build_cartesian_2d((x0..x1).log_scale(), (y0 - pad)..(y1 + pad))
                    .map_err(pe)?;
                draw_marked(&mut c, x_desc, &panel.y_desc, &series, &marks, 1.0, 2)?;
            }
        }
        root.present().map_err(pe)?;
    }
    publish_with_sidecar(&tmp_png, out_png, title, x_desc, "per panel", &all)
}

/// Axes, each series as a line (`alpha`, `width` px) or, where `marks` says, as circles, and
/// the legend.
fn draw_marked<'a, DB, X, Y>(
    c: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
    x_desc: &str,
    y_desc: &str,
    series: &[(String, Vec<(f64, f64)>)],
    marks: &[bool],
    alpha: f64,
    width: u32,
) -> Result<()>
where
    DB: DrawingBackend + 'a,
    DB::ErrorType: 'static,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    draw_mesh(c, x_desc, y_desc)?;
    for (i, ((label, p), &mark)) in series.iter().zip(marks).enumerate() {
        let color = Palette99::pick(i).mix(alpha);
        let s = if mark {
            c.draw_series(
                p.iter()
                    .map(|&xy| Circle::new(xy, 3, color.stroke_width(1))),
            )
            .map_err(pe)?
        } else {
            c.draw_series(LineSeries::new(p.clone(), color.stroke_width(width)))
                .map_err(pe)?
        };
        s.label(label.clone()).legend(move |(x, y)| {
            PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
        });
    }
    draw_legend(c)
}
