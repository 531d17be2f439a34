//! Bode diagrams: magnitude \[dB\] and phase \[deg\] over a logarithmic
//! frequency axis, with optional gain- and phase-margin markers.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::atomic::{DrawResult, Figure, write_figure};
use crate::legend::{LegendEntry, Symbol, draw_legend_box, legend_width, line_entries};
use crate::panel::{Line, configure_mesh, draw_lines};
use crate::range::{finite_bounds, merge, padded, padded_log, plottable};
use crate::series::{Run, decimate_runs, split_runs};
use crate::style::{Style, series_color};
use crate::{FigureFiles, PlotOptions, ReportError};

/// The phase margin of a loop: `PM = 180° + ∠L(jω_gc)` at the gain
/// crossover `|L(jω_gc)| = 1` (0 dB) (Ogata, "Modern Control Engineering",
/// 5th ed., §7-6).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhaseMarginMarker {
    /// Gain-crossover frequency ω_gc \[rad/s\].
    pub w_rad_s: f64,
    /// Phase margin \[deg\].
    pub phase_margin_deg: f64,
}

/// The gain margin of a loop: `GM = −20·log10 |L(jω_pc)|` \[dB\] at the phase
/// crossover `∠L(jω_pc) = −180°` (Ogata, §7-6).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GainMarginMarker {
    /// Phase-crossover frequency ω_pc \[rad/s\].
    pub w_rad_s: f64,
    /// Gain margin \[dB\].
    pub gain_margin_db: f64,
}

/// One frequency response `G(jω)` as magnitude and phase.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct BodeCurve {
    /// Legend text.
    pub label: String,
    /// Frequencies ω \[rad/s\], positive, increasing.
    pub w_rad_s: Vec<f64>,
    /// `20·log10 |G(jω)|` \[dB\], one per frequency.
    pub mag_db: Vec<f64>,
    /// `∠G(jω)` \[deg\], one per frequency, unwrapped or not as the caller likes.
    pub phase_deg: Vec<f64>,
    /// Phase-margin marker, drawn when given.
    pub phase_margin: Option<PhaseMarginMarker>,
    /// Gain-margin marker, drawn when given.
    pub gain_margin: Option<GainMarginMarker>,
}

/// A Bode figure: several curves on shared axes.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct BodeData {
    /// Figure title.
    pub title: String,
    /// The curves, drawn in palette order.
    pub curves: Vec<BodeCurve>,
}

struct BodeFigure {
    title: String,
    w_range: (f64, f64),
    mag_range: (f64, f64),
    phase_range: (f64, f64),
    mag: Vec<Line>,
    phase: Vec<Line>,
    entries: Vec<LegendEntry>,
    legend_px: u32,
    /// Coherence panel below the phase, when drawn.
    coherence: Option<Vec<Line>>,
}

/// The coherence `γ²(ω)` of a measured frequency response (0…1), drawn in a third panel
/// under the phase by [`plot_bode_with_coherence`] (Bendat & Piersol, *Random Data*, ch. 9).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CoherenceCurve {
    /// Legend text of the curve it belongs to.
    pub label: String,
    /// Frequencies ω \[rad/s\], positive, increasing.
    pub w_rad_s: Vec<f64>,
    /// `γ²` at each frequency, within \[0, 1\] (NaN: not estimated, left out).
    pub coherence: Vec<f64>,
}

/// Linear interpolation of `ys` over log10 of `ws` at `w`; `None` outside.
fn interp_log(ws: &[f64], ys: &[f64], w: f64) -> Option<f64> {
    let lw = w.log10();
    ws.windows(2).zip(ys.windows(2)).find_map(|(wp, yp)| {
        let (a, b) = (wp[0].log10(), wp[1].log10());
        let inside = (a.min(b)..=a.max(b)).contains(&lw);
        if !(inside && yp[0].is_finite() && yp[1].is_finite()) {
            return None;
        }
        let f = if b == a { 0.0 } else { (lw - a) / (b - a) };
        Some(yp[0] + f * (yp[1] - yp[0]))
    })
}

/// Runs of finite `(ω, v)` with ω > 0.
fn runs(ws: &[f64], vs: &[f64]) -> Vec<Run> {
    split_runs(
        ws.iter()
            .zip(vs)
            .map(|(&w, &v)| (plottable(w) && w > 0.0 && plottable(v)).then_some((w, v))),
    )
}

fn check_len(c: &BodeCurve) -> Result<(), ReportError> {
    for (len, what) in [(c.mag_db.len(), "magnitude"), (c.phase_deg.len(), "phase")] {
        if len != c.w_rad_s.len() {
            return Err(ReportError::LengthMismatch {
                what: "bode curve",
                name: format!("{} ({what})", c.label),
                len,
                expected: c.w_rad_s.len(),
            });
        }
    }
    Ok(())
}

fn build(data: &BodeData, options: &PlotOptions) -> Result<BodeFigure, ReportError> {
    let style = Style::for_size((options.width_px, options.height_px));
    let (mut wb, mut mb, mut pb) = (None, None, None);
    let (mut mag, mut phase, mut guides_m, mut guides_p) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut extra = Vec::new();
    // Phase references of the margins (−180° or a 360° image of it).
    let mut refs = Vec::new();
    for (i, c) in data.curves.iter().enumerate() {
        check_len(c)?;
        let color = series_color(i);
        let m = runs(&c.w_rad_s, &c.mag_db);
        let p = runs(&c.w_rad_s, &c.phase_deg);
        wb = merge(wb, finite_bounds(m.iter().chain(&p).flatten().map(|q| q.0)));
        mb = merge(mb, finite_bounds(m.iter().flatten().map(|q| q.1)));
        pb = merge(pb, finite_bounds(p.iter().flatten().map(|q| q.1)));
        if let Some(g) = c
            .gain_margin
            .filter(|g| g.w_rad_s > 0.0 && plottable(g.w_rad_s) && plottable(g.gain_margin_db))
        {
            // |L| at ω_pc is −GM dB; the marker spans 0 dB → −GM dB.
            let seg = vec![(g.w_rad_s, 0.0), (g.w_rad_s, -g.gain_margin_db)];
            mb = merge(mb, Some((-g.gain_margin_db, 0.0)));
            wb = merge(wb, Some((g.w_rad_s, g.w_rad_s)));
            guides_m.push(Line {
                label: None,
                color,
                dashed: false,
                thin: false,
                runs: vec![seg],
            });
            extra.push(LegendEntry::new(
                format!("GM = {:.2} dB at {:.3} rad/s", g.gain_margin_db, g.w_rad_s),
                Symbol::Line {
                    color,
                    dashed: false,
                },
            ));
        }
        if let Some(pm) = c
            .phase_margin
            .filter(|m| m.w_rad_s > 0.0 && plottable(m.w_rad_s) && plottable(m.phase_margin_deg))
        {
            // The marker spans the −180° (+k·360°) line → the curve's phase at ω_gc.
            let at = interp_log(&c.w_rad_s, &c.phase_deg, pm.w_rad_s)
                .unwrap_or(pm.phase_margin_deg - 180.0);
            let base = at - pm.phase_margin_deg;
            pb = merge(pb, Some((base.min(at), base.max(at))));
            wb = merge(wb, Some((pm.w_rad_s, pm.w_rad_s)));
            guides_p.push(Line {
                label: None,
                color,
                dashed: false,
                thin: false,
                runs: vec![vec![(pm.w_rad_s, base), (pm.w_rad_s, at)]],
            });
            extra.push(LegendEntry::new(
                format!(
                    "PM = {:.2}° at {:.3} rad/s",
                    pm.phase_margin_deg, pm.w_rad_s
                ),
                Symbol::Line {
                    color,
                    dashed: false,
                },
            ));
            refs.push(base);
        }
        let label = if c.label.is_empty() {
            format!("curve {}", i + 1)
        } else {
            c.label.clone()
        };
        mag.push(Line::solid(
            label.clone(),
            color,
            decimate_runs(m, options.max_points_per_series),
        ));
        phase.push(Line {
            label: None,
            ..Line::solid(
                label,
                color,
                decimate_runs(p, options.max_points_per_series),
            )
        });
    }
    if wb.is_none() {
        return Err(ReportError::NoData {
            what: format!("bode figure `{}`", data.title),
        });
    }
    let w_range = padded_log(wb);
    let mag_range = padded(merge(mb, Some((0.0, 0.0))), 10.0);
    let phase_range = padded(pb, 45.0);
    // 0 dB line; reference lines span the visible frequencies.
    let span = |y: f64| vec![vec![(w_range.0, y), (w_range.1, y)]];
    let mut mag_lines = vec![Line::guide(span(0.0))];
    mag_lines.append(&mut mag);
    // Longer margin segments first, so a shorter one at the same frequency stays visible.
    let seg_len = |l: &Line| {
        l.runs
            .first()
            .and_then(|r| Some((r.last()?.1 - r.first()?.1).abs()))
            .unwrap_or(0.0)
    };
    guides_m.sort_by(|a, b| seg_len(b).total_cmp(&seg_len(a)));
    guides_p.sort_by(|a, b| seg_len(b).total_cmp(&seg_len(a)));
    mag_lines.append(&mut guides_m);
    let mut phase_lines: Vec<Line> = refs.into_iter().map(|r| Line::guide(span(r))).collect();
    phase_lines.append(&mut phase);
    phase_lines.append(&mut guides_p);
    let mut entries = line_entries(&mag_lines);
    entries.append(&mut extra);
    let legend_px = legend_width(entries.iter().map(|e| e.label.as_str()), &style);
    Ok(BodeFigure {
        title: options.title(&data.title),
        w_range,
        mag_range,
        phase_range,
        mag: mag_lines,
        phase: phase_lines,
        entries,
        legend_px,
        coherence: None,
    })
}

/// The coherence panel's lines: a guide at `threshold` and one line per curve, coloured
/// after the Bode curve of the same index.
fn coherence_lines(
    curves: &[CoherenceCurve],
    threshold: Option<f64>,
    w_range: (f64, f64),
    options: &PlotOptions,
) -> Result<Vec<Line>, ReportError> {
    let mut lines = Vec::new();
    if let Some(g) = threshold.filter(|g| plottable(*g)) {
        lines.push(Line::guide(vec![vec![(w_range.0, g), (w_range.1, g)]]));
    }
    for (i, c) in curves.iter().enumerate() {
        if c.coherence.len() != c.w_rad_s.len() {
            return Err(ReportError::LengthMismatch {
                what: "coherence curve",
                name: c.label.clone(),
                len: c.coherence.len(),
                expected: c.w_rad_s.len(),
            });
        }
        lines.push(Line {
            label: None,
            ..Line::solid(
                c.label.clone(),
                series_color(i),
                decimate_runs(
                    runs(&c.w_rad_s, &c.coherence),
                    options.max_points_per_series,
                ),
            )
        });
    }
    Ok(lines)
}

impl Figure for BodeFigure {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, style: &Style) -> DrawResult {
        let area = style.titled(root, &self.title)?;
        let (w, _) = area.dim_in_pixel();
        let (charts, legend) = area.split_horizontally(w.saturating_sub(self.legend_px));
        let rows = if self.coherence.is_some() { 3 } else { 2 };
        let halves = charts.split_evenly((rows, 1));
        for (k, half) in halves.iter().enumerate() {
            let last = k + 1 == rows;
            let x_desc = last.then_some("ω [rad/s]");
            let (y_range, lines, y_desc) = match (k, &self.coherence) {
                (0, _) => (self.mag_range, &self.mag, "magnitude [dB]"),
                (1, _) => (self.phase_range, &self.phase, "phase [deg]"),
                (_, Some(c)) => ((0.0, 1.05), c, "coherence γ²"),
                (_, None) => continue,
            };
            let mut chart = ChartBuilder::on(half)
                .margin_top(style.px(8.0))
                .margin_left(style.px(8.0))
                .margin_right(style.px(16.0))
                .margin_bottom(style.px(4.0))
                .x_label_area_size(style.x_area(x_desc.is_some()))
                .y_label_area_size(style.y_area())
                .build_cartesian_2d(
                    (self.w_range.0..self.w_range.1).log_scale(),
                    y_range.0..y_range.1,
                )?;
            configure_mesh(&mut chart, x_desc, y_desc, style)?;
            draw_lines(&mut chart, lines, style)?;
        }
        draw_legend_box(&legend, &self.entries, (0, style.off(8.0)), style)?;
        Ok(())
    }
}

/// Draws a Bode diagram to `<stem>.png` and `<stem>.svg`: magnitude \[dB\]
/// above phase \[deg\], shared logarithmic ω axis \[rad/s\], a thin 0 dB line.
/// A [`GainMarginMarker`] draws a segment at ω_pc from 0 dB down to −GM; a
/// [`PhaseMarginMarker`] draws a segment at ω_gc from the phase reference
/// (−180° shifted by the multiple of 360° that matches the curve's phase at
/// ω_gc, found by log-linear interpolation) to the curve, and a thin line at
/// that reference. Margin values are listed in the legend.
///
/// Points with ω ≤ 0 or a non-finite value are left out (gap).
/// Errors: [`ReportError::LengthMismatch`] (a curve's vectors differ in
/// length, named by label and part); [`ReportError::NoData`] (no finite
/// point at all); [`ReportError::InvalidOption`]; drawing and file errors.
pub fn plot_bode(
    data: &BodeData,
    stem: &Path,
    options: &PlotOptions,
) -> Result<FigureFiles, ReportError> {
    options.validate()?;
    let fig = build(data, options)?;
    write_figure(&fig, stem, options)
}

/// [`plot_bode`] with a third panel of coherence `γ²` (0…1) under the phase, a thin
/// guide at `threshold` (e.g. the usable limit 0.6) when given.
///
/// Errors: those of [`plot_bode`], and [`ReportError::LengthMismatch`] for a coherence
/// curve whose vectors differ in length.
pub fn plot_bode_with_coherence(
    data: &BodeData,
    coherence: &[CoherenceCurve],
    threshold: Option<f64>,
    stem: &Path,
    options: &PlotOptions,
) -> Result<FigureFiles, ReportError> {
    options.validate()?;
    let mut fig = build(data, options)?;
    fig.coherence = Some(coherence_lines(coherence, threshold, fig.w_range, options)?);
    write_figure(&fig, stem, options)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_interpolation_is_linear_in_log_w() {
        // Halfway between 1 and 100 in log10 is 10.
        let v = interp_log(&[1.0, 100.0], &[0.0, -90.0], 10.0).unwrap();
        assert!((v + 45.0).abs() < 1e-12);
        assert!(interp_log(&[1.0, 100.0], &[0.0, -90.0], 1000.0).is_none());
    }

    #[test]
    fn coherence_panel_checks_lengths_and_draws_a_guide() {
        let c = CoherenceCurve {
            label: "H".into(),
            w_rad_s: vec![1.0, 2.0, 4.0],
            coherence: vec![0.2, 0.9, 0.95],
        };
        let lines = coherence_lines(
            std::slice::from_ref(&c),
            Some(0.6),
            (1.0, 4.0),
            &PlotOptions::default(),
        )
        .unwrap();
        // The guide at γ² = 0.6 spans the axis, then the curve with its three points.
        assert_eq!(lines.len(), 2);
        assert_eq!(lines[0].runs, vec![vec![(1.0, 0.6), (4.0, 0.6)]]);
        assert_eq!(lines[1].runs.iter().map(Vec::len).sum::<usize>(), 3);
        let bad = CoherenceCurve {
            coherence: vec![0.5],
            ..c
        };
        assert!(coherence_lines(&[bad], None, (1.0, 4.0), &PlotOptions::default()).is_err());
    }
}
