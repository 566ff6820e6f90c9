//! SVG plot of the material library's stress–strain curves `σ(ε)`
//! (docs/model.md §2.2): a linear panel over the working range and a logarithmic
//! panel showing densification, with the densification strain limit marked.

use super::contact_plots::tick_label;
use super::svg::{ensure_font, palette, PlotError, FONT_FAMILY};
use crate::materials::Material;
use plotters::coord::ranged1d::ValueFormatter;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;

/// Largest strain drawn (the validated range of the laws is `0 < ε ≤ 0.95`).
pub const PLOT_MAX_STRAIN: f64 = 0.95;

/// Upper stress limit of the linear panel \[kPa\]: the range a seat cushion
/// works in (the reference occupant presses 15–40 kPa on a cushion).
pub const LINEAR_PANEL_MAX_KPA: f64 = 100.0;

/// Samples `σ(ε)` \[kPa\] of `m` at `n + 1` strains evenly over `[0, max_strain]`.
pub fn sample_curve_kpa(m: &Material, max_strain: f64, n: usize) -> Vec<(f64, f64)> {
    (0..=n)
        .map(|k| {
            let e = max_strain * k as f64 / n as f64;
            (e, m.law.stress(e) / 1e3)
        })
        .collect()
}

/// Writes [`material_curves_svg`] to the file `path`.
pub fn material_curves(
    path: &Path,
    title: &str,
    materials: &[Material],
    densification_strain: f64,
) -> Result<(), PlotError> {
    super::svg::write_svg(
        path,
        &material_curves_svg(title, materials, densification_strain)?,
    )
}

/// Draws the grid and the axes of one panel: strain ε \[-\] across, stress
/// σ \[kPa\] up (linear or log axis), light grey grid lines.
fn draw_stress_mesh<DB, Y>(
    chart: &mut ChartContext<'_, DB, Cartesian2d<RangedCoordf64, Y>>,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>>
where
    DB: DrawingBackend,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    chart
        .configure_mesh()
        .x_desc("strain ε [-]")
        .y_desc("stress σ [kPa]")
        .x_label_formatter(&tick_label)
        .y_label_formatter(&tick_label)
        .bold_line_style(RGBColor(225, 225, 225))
        .light_line_style(WHITE)
        .label_style((FONT_FAMILY, 13))
        .axis_desc_style((FONT_FAMILY, 14))
        .draw()
}

/// The curves of `materials` as SVG text: left, `σ` \[kPa\] on a linear
/// axis up to [`LINEAR_PANEL_MAX_KPA`]; right, the whole range on a log axis.
/// A dashed line marks `densification_strain` (docs/model.md §3, default 0.8).
pub fn material_curves_svg(
    title: &str,
    materials: &[Material],
    densification_strain: f64,
) -> Result<String, PlotError> {
    ensure_font();
    let path = title;
    if materials.is_empty() {
        return Err(PlotError::new(path, "no materials to plot"));
    }
    let e = |x| PlotError::new(path, x);
    let curves: Vec<Vec<(f64, f64)>> = materials
        .iter()
        .map(|m| sample_curve_kpa(m, PLOT_MAX_STRAIN, 380))
        .collect();
    if curves.iter().flatten().any(|p| !p.1.is_finite()) {
        return Err(PlotError::new(path, "a stress–strain curve is not finite"));
    }
    let mut buf = String::new();
    {
        let root = SVGBackend::with_string(&mut buf, (1200, 600)).into_drawing_area();
        root.fill(&WHITE).map_err(e)?;
        let root = root.titled(title, (FONT_FAMILY, 22)).map_err(e)?;
        let (left, right) = root.split_horizontally(600);

        let mut lin = ChartBuilder::on(&left)
            .margin(14)
            .caption("working range (linear axis)", (FONT_FAMILY, 16))
            .x_label_area_size(46)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..PLOT_MAX_STRAIN, 0.0..LINEAR_PANEL_MAX_KPA)
            .map_err(e)?;
        draw_stress_mesh(&mut lin).map_err(e)?;
        let smax = curves.iter().flatten().map(|p| p.1).fold(1.0f64, f64::max);
        let ymax_log = 10f64.powf(smax.log10().ceil());
        let mut log = ChartBuilder::on(&right)
            .margin(14)
            .caption("densification (log axis)", (FONT_FAMILY, 16))
            .x_label_area_size(46)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..PLOT_MAX_STRAIN, (0.1f64..ymax_log).log_scale())
            .map_err(e)?;
        draw_stress_mesh(&mut log).map_err(e)?;
        for (k, (m, pts)) in materials.iter().zip(&curves).enumerate() {
            let c = palette(k);
            let clipped: Vec<(f64, f64)> = pts
                .iter()
                .cloned()
                .take_while(|p| p.1 <= LINEAR_PANEL_MAX_KPA * 1.5)
                .collect();
            lin.draw_series(LineSeries::new(clipped, c.stroke_width(2)))
                .map_err(e)?
                .label(m.name.clone())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 22, y)], c.stroke_width(3))
                });
            let positive: Vec<(f64, f64)> = pts.iter().cloned().filter(|p| p.1 >= 0.1).collect();
            log.draw_series(LineSeries::new(positive, c.stroke_width(2)))
                .map_err(e)?;
        }
        let dash = BLACK.mix(0.55).stroke_width(1);
        lin.draw_series(DashedLineSeries::new(
            vec![
                (densification_strain, 0.0),
                (densification_strain, LINEAR_PANEL_MAX_KPA),
            ],
            6,
            4,
            dash,
        ))
        .map_err(e)?;
        log.draw_series(DashedLineSeries::new(
            vec![
                (densification_strain, 0.1),
                (densification_strain, ymax_log),
            ],
            6,
            4,
            dash,
        ))
        .map_err(e)?;
        let grey = RGBColor(90, 90, 90);
        let note = TextStyle::from((FONT_FAMILY, 12).into_font())
            .color(&grey)
            .pos(Pos::new(HPos::Right, VPos::Top));
        lin.draw_series(std::iter::once(Text::new(
            format!("densification limit ε = {densification_strain}"),
            (densification_strain - 0.03, LINEAR_PANEL_MAX_KPA * 0.985),
            note,
        )))
        .map_err(e)?;
        lin.configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.9))
            .border_style(RGBColor(160, 160, 160))
            .label_font((FONT_FAMILY, 13))
            .draw()
            .map_err(e)?;
        root.present().map_err(e)?;
    }
    Ok(buf)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_every_library_material() {
        let lib = crate::io::defaults::embedded_library();
        let text = material_curves_svg("library", lib.materials(), 0.8).unwrap();
        for m in lib.materials() {
            assert!(text.contains(&m.name), "{}", m.name);
        }
        let c = sample_curve_kpa(lib.get("MAT3").unwrap(), 0.5, 10);
        let expect = 24.0 * (1.0 - (-1.0f64).exp()) + 3.6;
        assert!((c[10].1 - expect).abs() < 1e-9);
    }
}
