//! Histograms of a sweep's parameters and metrics, one panel each, as PNG
//! (or SVG when the file name ends in `.svg`).
//!
//! Panels: every parameter that varies, then every metric column. Metrics
//! are drawn over the runs that reached the stop time (status `ok`); the
//! title of the figure counts diverged and failed runs.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::plan::{Distribution, Plan};
use super::runner::{Outcome, Status};
use crate::error::{Error, Result};

const PANEL: (u32, u32) = (420, 300);
const COLUMNS: usize = 3;

/// One histogram: a title and the values.
struct Panel {
    title: String,
    values: Vec<f64>,
}

/// Draws the histograms of `outcomes` to `path` (PNG, or SVG for `.svg`).
pub fn histograms(
    path: &Path,
    plan: &Plan,
    metric_columns: &[String],
    outcomes: &[Outcome],
) -> Result<()> {
    let mut panels = Vec::new();
    for (j, p) in plan.params.iter().enumerate() {
        if matches!(p.distribution, Distribution::Fixed(_)) {
            continue;
        }
        panels.push(Panel {
            title: format!("{} ({})", p.name, short(&p.distribution)),
            values: outcomes.iter().map(|o| o.params[j]).collect(),
        });
    }
    let ok: Vec<&Outcome> = outcomes.iter().filter(|o| o.status == Status::Ok).collect();
    for (m, name) in metric_columns.iter().enumerate() {
        panels.push(Panel {
            title: name.clone(),
            values: ok
                .iter()
                .map(|o| o.summary.values[m])
                .filter(|v| v.is_finite())
                .collect(),
        });
    }
    let count = |s: Status| outcomes.iter().filter(|o| o.status == s).count();
    let caption = format!(
        "{} runs: {} ok, {} diverged, {} failed (metrics over ok runs)",
        outcomes.len(),
        count(Status::Ok),
        count(Status::Diverged),
        count(Status::Failed) + count(Status::Panicked)
    );
    let rows = panels.len().div_ceil(COLUMNS).max(1);
    let size = (PANEL.0 * COLUMNS as u32, PANEL.1 * rows as u32 + 40);
    let draw_err =
        |e: String| Error::Config(format!("{}: cannot draw the plot: {e}", path.display()));
    if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("svg"))
    {
        let root = SVGBackend::new(path, size).into_drawing_area();
        draw(&root, &caption, &panels, rows).map_err(draw_err)?;
        root.present().map_err(|e| draw_err(e.to_string()))
    } else {
        let root = BitMapBackend::new(path, size).into_drawing_area();
        draw(&root, &caption, &panels, rows).map_err(draw_err)?;
        root.present().map_err(|e| draw_err(e.to_string()))
    }
}

fn short(d: &Distribution) -> String {
    match d {
        Distribution::Grid(v) => format!("grid of {}", v.len()),
        other => other.to_string(),
    }
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    caption: &str,
    panels: &[Panel],
    rows: usize,
) -> std::result::Result<(), String> {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(e)?;
    let (title, body) = root.split_vertically(40);
    title.titled(caption, ("sans-serif", 20)).map_err(e)?;
    let areas = body.split_evenly((rows, COLUMNS));
    for (panel, area) in panels.iter().zip(areas) {
        histogram(&area, panel).map_err(e)?;
    }
    Ok(())
}

fn histogram<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let values = &panel.values;
    let (mut lo, mut hi) = values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    if values.is_empty() {
        (lo, hi) = (0.0, 1.0);
    }
    if hi - lo <= f64::EPSILON * lo.abs().max(1.0) {
        let pad = 0.5 * lo.abs().max(1e-12);
        (lo, hi) = (lo - pad, hi + pad);
    }
    let bins = ((values.len() as f64).sqrt().round() as usize).clamp(5, 40);
    let width = (hi - lo) / bins as f64;
    let mut counts = vec![0u32; bins];
    for &v in values {
        let b = (((v - lo) / width) as usize).min(bins - 1);
        counts[b] += 1;
    }
    let top = counts.iter().copied().max().unwrap_or(0).max(1);
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, ("sans-serif", 15))
        .margin(8)
        .margin_right(24)
        .x_label_area_size(28)
        .y_label_area_size(40)
        .build_cartesian_2d(lo..hi, 0u32..top + top / 10 + 1)?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .light_line_style(TRANSPARENT)
        .x_labels(5)
        .y_desc("runs")
        .draw()?;
    chart.draw_series(counts.iter().enumerate().map(|(b, &c)| {
        let x0 = lo + b as f64 * width;
        Rectangle::new([(x0, 0), (x0 + width, c)], BLUE.mix(0.6).filled())
    }))?;
    Ok(())
}
