//! SVG plots of a comfort assessment (plotters, logarithmic frequency axis):
//! - `transmissibility.svg`: `|H|`, `|W·H|` and `|W|` of the linearised
//!   model, with the `|H1|` estimate of a time-domain run;
//! - `psd.svg`: input PSD `G`, seat PSD `|H|² G` and their weighted forms,
//!   with the Welch estimates of a time-domain run (log–log).

use crate::comfort::assess::ComfortAssessment;
use crate::report::svg::{draw_series_with_legend, ensure_font, PlotError, Series, FONT_FAMILY};
use plotters::prelude::*;
use std::path::{Path, PathBuf};

macro_rules! draw_chart {
    ($path:expr, $title:expr, $xl:expr, $yl:expr, $series:expr, $xr:expr, $yr:expr, $yfmt:expr, $legend:expr) => {{
        let path: &Path = $path;
        let root = SVGBackend::new(path, (900, 560)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| PlotError::new(path, e))?;
        let mut chart = ChartBuilder::on(&root)
            .caption($title, (FONT_FAMILY, 22))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(75)
            .build_cartesian_2d($xr, $yr)
            .map_err(|e| PlotError::new(path, e))?;
        chart
            .configure_mesh()
            .x_desc($xl)
            .y_desc($yl)
            .x_label_formatter(&|v: &f64| format!("{v}"))
            .y_label_formatter($yfmt)
            .label_style((FONT_FAMILY, 14))
            .draw()
            .map_err(|e| PlotError::new(path, e))?;
        draw_series_with_legend(&mut chart, &$series, path, 2, Some($legend))?;
        root.present().map_err(|e| PlotError::new(path, e))?;
    }};
}

/// Keeps the finite points (and, for a log axis, the positive ones) and returns the ranges.
fn clean(series: &mut [Series], log_y: bool) -> Option<((f64, f64), (f64, f64))> {
    let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for s in series.iter_mut() {
        s.points.retain(|&(x, y)| x.is_finite() && y.is_finite() && x > 0.0 && (!log_y || y > 0.0));
        for &(x, y) in &s.points {
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
    }
    if !x0.is_finite() || x1 <= x0 {
        return None;
    }
    Some(((x0, x1), (y0, y1)))
}

/// A chart with a log frequency axis; log or linear y.
pub fn log_chart(path: &Path, title: &str, y_label: &str, mut series: Vec<Series>, log_y: bool) -> Result<(), PlotError> {
    ensure_font();
    let ((x0, x1), (y0, y1)) = clean(&mut series, log_y).ok_or_else(|| PlotError::new(path, "no finite points to plot"))?;
    let xl = "frequency [Hz]";
    if log_y {
        // At most 8 decades below the top, so one tiny tail does not flatten the curves.
        let lo = y0.max(y1 * 1e-8);
        for s in series.iter_mut() {
            s.points.iter_mut().for_each(|p| p.1 = p.1.max(lo));
        }
        draw_chart!(path, title, xl, y_label, series,
            (x0..x1).log_scale(),
            (lo..y1 * 1.5).log_scale(),
            &|v: &f64| format!("{v:.0e}"),
            SeriesLabelPosition::LowerLeft
        );
    } else {
        let top = y1 * 1.08 + 1e-9;
        draw_chart!(path, title, xl, y_label, series,
            (x0..x1).log_scale(),
            0.0..top,
            &|v: &f64| format!("{v:.2}"),
            SeriesLabelPosition::UpperRight
        );
    }
    Ok(())
}

fn curve(label: &str, f: &[f64], y: &[f64], markers: bool) -> Series {
    Series { label: label.to_string(), points: f.iter().cloned().zip(y.iter().cloned()).collect(), markers }
}

/// Draws `transmissibility.svg` and `psd.svg` into `dir`; returns the files written.
pub fn comfort_plots(dir: &Path, a: &ComfortAssessment) -> Result<Vec<PathBuf>, PlotError> {
    std::fs::create_dir_all(dir).map_err(|e| PlotError::new(dir, e))?;
    let c = &a.curves;
    let w = &a.weighting;
    let mut files = Vec::new();

    let mut tr = vec![
        curve("|H| seat/floor (linearised)", &c.f_hz, &c.transmissibility, false),
        curve(&format!("|{w}·H| weighted"), &c.f_hz, &c.weighted_transmissibility, false),
        curve(&format!("|{w}|"), &c.f_hz, &c.weighting, false),
    ];
    if !c.welch_f_hz.is_empty() {
        tr.push(curve(&format!("|H1| from the {} records", a.method), &c.welch_f_hz, &c.welch_transmissibility, true));
    }
    let p = dir.join("transmissibility.svg");
    log_chart(&p, &format!("Seat-surface transmissibility, {}", a.spectrum), "transmissibility [-]", tr, false)?;
    files.push(p);

    let mut ps = Vec::new();
    if !c.input_psd.is_empty() {
        let wi: Vec<f64> = c.input_psd.iter().zip(&c.weighting).map(|(g, w)| g * w * w).collect();
        let ws: Vec<f64> = c.seat_psd.iter().zip(&c.weighting).map(|(g, w)| g * w * w).collect();
        ps.push(curve("input G", &c.f_hz, &c.input_psd, false));
        ps.push(curve("seat |H|²G", &c.f_hz, &c.seat_psd, false));
        ps.push(curve(&format!("input, {w}-weighted"), &c.f_hz, &wi, false));
        ps.push(curve(&format!("seat, {w}-weighted"), &c.f_hz, &ws, false));
    }
    if !c.welch_f_hz.is_empty() {
        ps.push(curve("input record (Welch)", &c.welch_f_hz, &c.welch_input_psd, true));
        ps.push(curve(&format!("seat record, {} (Welch)", a.method), &c.welch_f_hz, &c.welch_seat_psd, true));
    }
    let p = dir.join("psd.svg");
    log_chart(&p, &format!("Acceleration PSDs, {}", a.spectrum), "PSD [(m/s²)²/Hz]", ps, true)?;
    files.push(p);
    Ok(files)
}
