//! Shared SVG plotting helpers on plotters.

use plotters::prelude::*;
use std::path::Path;
use std::sync::Once;

static FONT: &[u8] = include_bytes!("font/DejaVuSans.ttf");
static REGISTER: Once = Once::new();

/// Font family name to use in every text style.
pub const FONT_FAMILY: &str = "sans-serif";

/// Registers the embedded font with plotters (idempotent). Every plot calls this first.
pub fn ensure_font() {
    REGISTER.call_once(|| {
        let _ = plotters::style::register_font(FONT_FAMILY, FontStyle::Normal, FONT);
        let _ = plotters::style::register_font(FONT_FAMILY, FontStyle::Bold, FONT);
    });
}

/// A plotting failure, with the output file.
#[derive(Debug, thiserror::Error)]
#[error("{file}: cannot draw plot: {reason}")]
pub struct PlotError {
    /// Output file.
    pub file: String,
    /// What failed.
    pub reason: String,
}

impl PlotError {
    /// Wraps any displayable drawing error for `file`.
    pub fn new(file: &Path, e: impl std::fmt::Display) -> Self {
        PlotError { file: file.display().to_string(), reason: e.to_string() }
    }
}

/// One named curve.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend label.
    pub label: String,
    /// `(x, y)` points.
    pub points: Vec<(f64, f64)>,
    /// Draw markers instead of a line.
    pub markers: bool,
}

/// A distinct colour for series `i`.
pub fn palette(i: usize) -> RGBColor {
    const C: [RGBColor; 10] = [
        RGBColor(31, 119, 180),
        RGBColor(255, 127, 14),
        RGBColor(44, 160, 44),
        RGBColor(214, 39, 40),
        RGBColor(148, 103, 189),
        RGBColor(140, 86, 75),
        RGBColor(227, 119, 194),
        RGBColor(127, 127, 127),
        RGBColor(188, 189, 34),
        RGBColor(23, 190, 207),
    ];
    C[i % C.len()]
}

/// Draws `series` into `chart` (lines, or markers of radius `marker_px`, in
/// the [`palette`] colours) and its legend at `legend` (plotters' default
/// place when `None`). Works on any pair of `f64` axes, linear or log.
pub fn draw_series_with_legend<'a, DB, X, Y>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
    series: &[Series],
    path: &Path,
    marker_px: u32,
    legend: Option<SeriesLabelPosition>,
) -> Result<(), PlotError>
where
    DB: DrawingBackend + 'a,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    for (i, s) in series.iter().enumerate() {
        let color = palette(i);
        if s.markers {
            chart
                .draw_series(s.points.iter().map(|&p| Circle::new(p, marker_px, color.filled())))
                .map_err(|e| PlotError::new(path, e))?
                .label(s.label.clone())
                .legend(move |(x, y)| Circle::new((x + 10, y), 3, color.filled()));
        } else {
            chart
                .draw_series(LineSeries::new(s.points.iter().cloned(), color.stroke_width(2)))
                .map_err(|e| PlotError::new(path, e))?
                .label(s.label.clone())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
        }
    }
    let mut labels = chart.configure_series_labels();
    if let Some(pos) = legend {
        labels.position(pos);
    }
    labels
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font((FONT_FAMILY, 14))
        .draw()
        .map_err(|e| PlotError::new(path, e))
}

/// Draws a line chart of `series` to an SVG file.
pub fn line_chart(path: &Path, title: &str, x_label: &str, y_label: &str, series: &[Series]) -> Result<(), PlotError> {
    ensure_font();
    let all = series.iter().flat_map(|s| s.points.iter());
    let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for &(x, y) in all {
        if x.is_finite() && y.is_finite() {
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
    }
    if !x0.is_finite() {
        return Err(PlotError::new(path, "no finite points to plot"));
    }
    if x1 <= x0 {
        x1 = x0 + 1.0;
    }
    let pad = ((y1 - y0) * 0.05).max(1e-9);
    let (y0, y1) = (y0.min(0.0).min(y0 - pad), y1 + pad);
    let root = SVGBackend::new(path, (900, 560)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| PlotError::new(path, e))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, (FONT_FAMILY, 22))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(65)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| PlotError::new(path, e))?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .label_style((FONT_FAMILY, 14))
        .draw()
        .map_err(|e| PlotError::new(path, e))?;
    draw_series_with_legend(&mut chart, series, path, 3, None)?;
    root.present().map_err(|e| PlotError::new(path, e))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_a_line_chart_with_text() {
        let dir = std::env::temp_dir().join(format!("cushion-svg-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("t.svg");
        let s = Series { label: "sin".into(), points: (0..50).map(|i| (i as f64, (i as f64 / 5.0).sin())).collect(), markers: false };
        line_chart(&p, "title", "x [s]", "y [-]", &[s]).unwrap();
        let text = std::fs::read_to_string(&p).unwrap();
        assert!(text.contains("<svg") && text.contains("title"));
    }
}
