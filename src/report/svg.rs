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

/// A plotting failure, naming the plot (its title, or the file written).
#[derive(Debug, thiserror::Error)]
#[error("{plot}: cannot draw plot: {reason}")]
pub struct PlotError {
    /// The plot's title or output file.
    pub plot: String,
    /// What failed.
    pub reason: String,
}

impl PlotError {
    /// Wraps any displayable drawing error for `plot` (a title or a file path).
    pub fn new(plot: impl AsRef<Path>, e: impl std::fmt::Display) -> Self {
        PlotError {
            plot: plot.as_ref().display().to_string(),
            reason: e.to_string(),
        }
    }
}

/// An SVG drawing with the file name it is written under (`force-distribution.svg`).
#[derive(Debug, Clone, PartialEq)]
pub struct NamedSvg {
    /// File name, without a directory.
    pub file_name: String,
    /// The SVG text.
    pub svg: String,
}

impl NamedSvg {
    /// Pairs a file name with its SVG text.
    pub fn new(file_name: impl Into<String>, svg: String) -> Self {
        NamedSvg {
            file_name: file_name.into(),
            svg,
        }
    }
}

/// Writes SVG text produced by one of the `*_svg` functions to `path`.
pub fn write_svg(path: &Path, svg: &str) -> Result<(), PlotError> {
    std::fs::write(path, svg).map_err(|e| PlotError::new(path, e))
}

/// Data ranges `((x0, x1), (y0, y1))` of the finite points of `series`
/// (`None`: no finite point). With `positive_x`/`positive_y`, points with a
/// non-positive coordinate are dropped from `series` first (log axes).
pub fn finite_ranges(
    series: &mut [Series],
    positive_x: bool,
    positive_y: bool,
) -> Option<((f64, f64), (f64, f64))> {
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for s in series.iter_mut() {
        s.points.retain(|&(x, y)| {
            x.is_finite() && y.is_finite() && (!positive_x || x > 0.0) && (!positive_y || y > 0.0)
        });
        for &(x, y) in &s.points {
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
    }
    x0.is_finite().then_some(((x0, x1), (y0, y1)))
}

/// Axes of a [`chart_svg`]: linear or logarithmic in each direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axes {
    /// x range.
    pub x: (f64, f64),
    /// y range.
    pub y: (f64, f64),
    /// Logarithmic x axis.
    pub log_x: bool,
    /// Logarithmic y axis.
    pub log_y: bool,
}

/// Draws `series` on `axes` (900 × 560 px) with the legend at `legend`
/// (plotters' default place when `None`) and returns the SVG text: the one
/// chart routine behind [`line_chart_svg`] and the comfort plots.
pub fn chart_svg(
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    axes: Axes,
    legend: Option<SeriesLabelPosition>,
) -> Result<String, PlotError> {
    ensure_font();
    let mut buf = String::new();
    {
        let root = SVGBackend::with_string(&mut buf, (900, 560)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| PlotError::new(title, e))?;
        let mut builder = ChartBuilder::on(&root);
        builder
            .caption(title, (FONT_FAMILY, 22))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(75);
        let (x0, x1) = axes.x;
        let (y0, y1) = axes.y;
        let fmt_log_x = |v: &f64| format!("{v}");
        let fmt_log_y = |v: &f64| format!("{v:.0e}");
        let fmt_lin_y = |v: &f64| format!("{v:.2}");
        // Log axes get explicit tick text; linear ones plotters' own.
        macro_rules! finish {
            ($chart:expr) => {{
                let mut chart = $chart.map_err(|e| PlotError::new(title, e))?;
                let mut mesh = chart.configure_mesh();
                mesh.x_desc(x_label)
                    .y_desc(y_label)
                    .label_style((FONT_FAMILY, 14));
                if axes.log_x {
                    mesh.x_label_formatter(&fmt_log_x);
                    mesh.y_label_formatter(if axes.log_y { &fmt_log_y } else { &fmt_lin_y });
                }
                mesh.draw().map_err(|e| PlotError::new(title, e))?;
                draw_series_with_legend(
                    &mut chart,
                    series,
                    Path::new(title),
                    if axes.log_x { 2 } else { 3 },
                    legend,
                )?;
            }};
        }
        match (axes.log_x, axes.log_y) {
            (false, false) => finish!(builder.build_cartesian_2d(x0..x1, y0..y1)),
            (true, false) => finish!(builder.build_cartesian_2d((x0..x1).log_scale(), y0..y1)),
            (false, true) => finish!(builder.build_cartesian_2d(x0..x1, (y0..y1).log_scale())),
            (true, true) => {
                finish!(builder.build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale()))
            }
        }
        root.present().map_err(|e| PlotError::new(title, e))?;
    }
    Ok(buf)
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
                .draw_series(
                    s.points
                        .iter()
                        .map(|&p| Circle::new(p, marker_px, color.filled())),
                )
                .map_err(|e| PlotError::new(path, e))?
                .label(s.label.clone())
                .legend(move |(x, y)| Circle::new((x + 10, y), 3, color.filled()));
        } else {
            chart
                .draw_series(LineSeries::new(
                    s.points.iter().cloned(),
                    color.stroke_width(2),
                ))
                .map_err(|e| PlotError::new(path, e))?
                .label(s.label.clone())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                });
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

/// A line chart of `series` on linear axes (y from 0 or below), as SVG text.
pub fn line_chart_svg(
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
) -> Result<String, PlotError> {
    let mut series = series.to_vec();
    let ((x0, mut x1), (y0, y1)) = finite_ranges(&mut series, false, false)
        .ok_or_else(|| PlotError::new(title, "no finite points to plot"))?;
    if x1 <= x0 {
        x1 = x0 + 1.0;
    }
    let pad = ((y1 - y0) * 0.05).max(1e-9);
    let (y0, y1) = (y0.min(0.0).min(y0 - pad), y1 + pad);
    let axes = Axes {
        x: (x0, x1),
        y: (y0, y1),
        log_x: false,
        log_y: false,
    };
    chart_svg(title, x_label, y_label, &series, axes, None)
}

/// Writes [`line_chart_svg`] to the file `path` (for callers that draw one file).
pub fn line_chart(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
) -> Result<(), PlotError> {
    write_svg(path, &line_chart_svg(title, x_label, y_label, series)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_a_line_chart_with_text() {
        let s = Series {
            label: "sin".into(),
            points: (0..50)
                .map(|i| (i as f64, (i as f64 / 5.0).sin()))
                .collect(),
            markers: false,
        };
        let text = line_chart_svg("title", "x [s]", "y [-]", &[s]).unwrap();
        assert!(text.contains("<svg") && text.contains("title"));
        let none = Series {
            label: "nan".into(),
            points: vec![(f64::NAN, 1.0)],
            markers: false,
        };
        assert!(line_chart_svg("empty", "x", "y", &[none])
            .unwrap_err()
            .to_string()
            .starts_with("empty:"));
    }
}
