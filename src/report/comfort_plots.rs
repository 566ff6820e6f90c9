//! SVG plots of a comfort assessment (plotters, logarithmic frequency axis),
//! returned as text:
//! - `transmissibility.svg`: `|H|`, `|W·H|` and `|W|` of the linearised
//!   model, with the `|H1|` estimate of a time-domain run;
//! - `psd.svg`: input PSD `G`, seat PSD `|H|² G` and their weighted forms,
//!   with the Welch estimates of a time-domain run (log–log).

use crate::comfort::assess::ComfortAssessment;
use crate::report::svg::{chart_svg, finite_ranges, Axes, NamedSvg, PlotError, Series};
use plotters::prelude::SeriesLabelPosition;

/// A chart with a log frequency axis and a log or linear y axis, as SVG text.
/// Non-finite and non-positive points are dropped; a log y axis spans at
/// most 8 decades below the top, so one tiny tail does not flatten the curves.
pub fn log_chart_svg(
    title: &str,
    y_label: &str,
    mut series: Vec<Series>,
    log_y: bool,
) -> Result<String, PlotError> {
    let ((x0, x1), (y0, y1)) = finite_ranges(&mut series, true, log_y)
        .filter(|((x0, x1), _)| x1 > x0)
        .ok_or_else(|| PlotError::new(title, "no finite points to plot"))?;
    let xl = "frequency [Hz]";
    if log_y {
        let lo = y0.max(y1 * 1e-8);
        for s in series.iter_mut() {
            s.points.iter_mut().for_each(|p| p.1 = p.1.max(lo));
        }
        let axes = Axes {
            x: (x0, x1),
            y: (lo, y1 * 1.5),
            log_x: true,
            log_y: true,
        };
        chart_svg(
            title,
            xl,
            y_label,
            &series,
            axes,
            Some(SeriesLabelPosition::LowerLeft),
        )
    } else {
        let axes = Axes {
            x: (x0, x1),
            y: (0.0, y1 * 1.08 + 1e-9),
            log_x: true,
            log_y: false,
        };
        chart_svg(
            title,
            xl,
            y_label,
            &series,
            axes,
            Some(SeriesLabelPosition::UpperRight),
        )
    }
}

fn curve(label: &str, f: &[f64], y: &[f64], markers: bool) -> Series {
    Series {
        label: label.to_string(),
        points: f.iter().cloned().zip(y.iter().cloned()).collect(),
        markers,
    }
}

/// The transmissibility chart of `a` (`transmissibility.svg`).
pub fn transmissibility_svg(a: &ComfortAssessment) -> Result<String, PlotError> {
    let c = &a.curves;
    let w = &a.weighting;
    let mut tr = vec![
        curve(
            "|H| seat/floor (linearised)",
            &c.f_hz,
            &c.transmissibility,
            false,
        ),
        curve(
            &format!("|{w}·H| weighted"),
            &c.f_hz,
            &c.weighted_transmissibility,
            false,
        ),
        curve(&format!("|{w}|"), &c.f_hz, &c.weighting, false),
    ];
    if !c.welch_f_hz.is_empty() {
        tr.push(curve(
            &format!("|H1| from the {} records", a.method),
            &c.welch_f_hz,
            &c.welch_transmissibility,
            true,
        ));
    }
    log_chart_svg(
        &format!("Seat-surface transmissibility, {}", a.spectrum),
        "transmissibility [-]",
        tr,
        false,
    )
}

/// `transmissibility.svg` and `psd.svg` of `a`, named for the files the CLI writes.
pub fn comfort_plots(a: &ComfortAssessment) -> Result<Vec<NamedSvg>, PlotError> {
    let c = &a.curves;
    let w = &a.weighting;
    let mut files = vec![NamedSvg::new(
        "transmissibility.svg",
        transmissibility_svg(a)?,
    )];

    let mut ps = Vec::new();
    if !c.input_psd.is_empty() {
        let wi: Vec<f64> = c
            .input_psd
            .iter()
            .zip(&c.weighting)
            .map(|(g, w)| g * w * w)
            .collect();
        let ws: Vec<f64> = c
            .seat_psd
            .iter()
            .zip(&c.weighting)
            .map(|(g, w)| g * w * w)
            .collect();
        ps.push(curve("input G", &c.f_hz, &c.input_psd, false));
        ps.push(curve("seat |H|²G", &c.f_hz, &c.seat_psd, false));
        ps.push(curve(&format!("input, {w}-weighted"), &c.f_hz, &wi, false));
        ps.push(curve(&format!("seat, {w}-weighted"), &c.f_hz, &ws, false));
    }
    if !c.welch_f_hz.is_empty() {
        ps.push(curve(
            "input record (Welch)",
            &c.welch_f_hz,
            &c.welch_input_psd,
            true,
        ));
        ps.push(curve(
            &format!("seat record, {} (Welch)", a.method),
            &c.welch_f_hz,
            &c.welch_seat_psd,
            true,
        ));
    }
    files.push(NamedSvg::new(
        "psd.svg",
        log_chart_svg(
            &format!("Acceleration PSDs, {}", a.spectrum),
            "PSD [(m/s²)²/Hz]",
            ps,
            true,
        )?,
    ));
    Ok(files)
}
