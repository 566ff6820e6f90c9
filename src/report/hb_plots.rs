//! The amplitude–frequency curve of a harmonic-balance continuation: the
//! largest first-harmonic column force against frequency, one line per
//! branch (solid where stable, dashed where unstable), the turning points
//! marked and the hysteresis band shaded.

use super::svg::{ensure_font, palette, PlotError, FONT_FAMILY};
use crate::contact::harmonic_balance::HbCurve;
use plotters::prelude::*;

/// The curves of `curves` (`(design name, curve)`) in one chart titled `title`.
pub fn hb_curve_svg(title: &str, curves: &[(&str, &HbCurve)]) -> Result<String, PlotError> {
    let pts = curves
        .iter()
        .flat_map(|(_, c)| c.points.iter().map(|p| (p.f_hz, p.peak_first_harmonic_n)));
    let (mut x0, mut x1, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, 0.0f64);
    for (x, y) in pts {
        if x.is_finite() && y.is_finite() {
            x0 = x0.min(x);
            x1 = x1.max(x);
            y1 = y1.max(y);
        }
    }
    if !(x0.is_finite() && x1.is_finite()) {
        return Err(PlotError::new(title, "no finite points to plot"));
    }
    if x1 <= x0 {
        x1 = x0 + 1.0;
    }
    let y1 = if y1 > 0.0 { y1 * 1.08 } else { 1.0 };
    ensure_font();
    let err = |e: &dyn std::fmt::Display| PlotError::new(title, e);
    let mut buf = String::new();
    {
        let root = SVGBackend::with_string(&mut buf, (900, 560)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| err(&e))?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, (FONT_FAMILY, 22))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(75)
            .build_cartesian_2d(x0..x1, 0.0..y1)
            .map_err(|e| err(&e))?;
        chart
            .configure_mesh()
            .x_desc("frequency [Hz]")
            .y_desc("max over columns first harmonic [N]")
            .label_style((FONT_FAMILY, 14))
            .draw()
            .map_err(|e| err(&e))?;
        for (i, (name, c)) in curves.iter().enumerate() {
            let colour = palette(i);
            if let Some([lo, hi]) = c.hysteresis_band_hz {
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(lo, 0.0), (hi, y1)],
                        colour.mix(0.12).filled(),
                    )))
                    .map_err(|e| err(&e))?;
            }
            // Runs of consecutive points with the same branch and stability.
            let mut start = 0;
            let mut first = true;
            for k in 1..=c.points.len() {
                let end = k == c.points.len()
                    || c.points[k].stable != c.points[start].stable
                    || c.points[k].branch != c.points[start].branch;
                if !end {
                    continue;
                }
                // Include the next point so that the runs join.
                let stop = k.min(c.points.len() - 1);
                let line: Vec<(f64, f64)> = c.points[start..=stop]
                    .iter()
                    .map(|p| (p.f_hz, p.peak_first_harmonic_n))
                    .filter(|(x, y)| x.is_finite() && y.is_finite())
                    .collect();
                let style = colour.stroke_width(2);
                if c.points[start].stable {
                    let s = chart
                        .draw_series(LineSeries::new(line, style))
                        .map_err(|e| err(&e))?;
                    if first {
                        let label = match &c.resonance {
                            Some(r) => format!("{name} ({:.2} Hz)", r.f_hz),
                            None => name.to_string(),
                        };
                        s.label(label).legend(move |(x, y)| {
                            PathElement::new([(x, y), (x + 20, y)], colour.stroke_width(2))
                        });
                        first = false;
                    }
                } else {
                    chart
                        .draw_series(DashedLineSeries::new(line, 6, 4, style))
                        .map_err(|e| err(&e))?;
                }
                start = k;
            }
            chart
                .draw_series(c.turning_points.iter().map(|t| {
                    Cross::new((t.f_hz, t.peak_first_harmonic_n), 6, colour.stroke_width(2))
                }))
                .map_err(|e| err(&e))?;
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font((FONT_FAMILY, 14))
            .draw()
            .map_err(|e| err(&e))?;
        root.present().map_err(|e| err(&e))?;
    }
    Ok(buf)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::harmonic_balance::{hb_curve, HbOptions, StabilityMode};
    use crate::contact::statics::solve_static;
    use crate::contact::ContactSystem;

    #[test]
    fn draws_the_curve() {
        let occ = crate::io::defaults::reference_occupant();
        let lib = crate::io::defaults::embedded_library();
        let d = crate::io::defaults::reference_design("stiff").unwrap();
        let sys = ContactSystem::new(&occ, &d, &lib).unwrap();
        let st = solve_static(&sys).unwrap();
        let o = HbOptions {
            stability: StabilityMode::Off,
            ..Default::default()
        };
        let mut c = hb_curve(&sys, &st, 1.0, 8.0, &o).unwrap();
        // An unstable run is drawn dashed.
        let n = c.points.len();
        for p in &mut c.points[n / 2..] {
            p.stable = false;
        }
        let svg = hb_curve_svg("stiff", &[("stiff", &c)]).unwrap();
        assert!(svg.starts_with("<svg") && svg.contains("stiff"));
        assert!(svg.contains("stroke-dasharray") || svg.matches("<polyline").count() >= 2);
    }
}
