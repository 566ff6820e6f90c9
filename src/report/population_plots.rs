//! SVG plots of a design over a population (plotters): each member's
//! result against their body mass, one marker series per design.
//! - `population.svg`: static PMR, static sink \[mm\] and linearised contact
//!   resonance \[Hz\] in three panels;
//! - `population-comfort.svg`: SEAT \[%\] and the transmissibility peak
//!   frequency \[Hz\] in two panels.

use crate::population_eval::comfort::ComfortEvaluation;
use crate::population_eval::contact::PopulationEvaluation;
use crate::report::svg::{
    draw_series_with_legend, ensure_font, finite_ranges, NamedSvg, PlotError, Series, FONT_FAMILY,
};
use plotters::prelude::*;
use std::path::Path;

/// One panel: a y label and one series per design.
struct Panel {
    y_label: String,
    series: Vec<Series>,
}

/// Panels stacked vertically, sharing the body-mass axis, as SVG text.
fn panels_svg(title: &str, panels: Vec<Panel>) -> Result<String, PlotError> {
    ensure_font();
    let mut buf = String::new();
    {
        let h = 80 + 360 * panels.len() as u32;
        let root = SVGBackend::with_string(&mut buf, (900, h)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| PlotError::new(title, e))?;
        let root = root
            .titled(title, (FONT_FAMILY, 22))
            .map_err(|e| PlotError::new(title, e))?;
        let areas = root.split_evenly((panels.len(), 1));
        for (area, mut panel) in areas.iter().zip(panels) {
            let Some(((x0, x1), (y0, y1))) = finite_ranges(&mut panel.series, false, false) else {
                continue;
            };
            let xpad = ((x1 - x0) * 0.05).max(1.0);
            // The top third is left free for the legend.
            let ypad = ((y1 - y0) * 0.08).max(1e-3 * y1.abs().max(1.0));
            let ytop = y1 + ((y1 - y0) * 0.45).max(3.0 * ypad);
            let mut chart = ChartBuilder::on(area)
                .margin(15)
                .x_label_area_size(45)
                .y_label_area_size(75)
                .build_cartesian_2d((x0 - xpad)..(x1 + xpad), (y0 - ypad)..ytop)
                .map_err(|e| PlotError::new(title, e))?;
            chart
                .configure_mesh()
                .x_desc("body mass [kg]")
                .y_desc(panel.y_label.as_str())
                .label_style((FONT_FAMILY, 14))
                .draw()
                .map_err(|e| PlotError::new(title, e))?;
            draw_series_with_legend(
                &mut chart,
                &panel.series,
                Path::new(title),
                4,
                Some(SeriesLabelPosition::UpperLeft),
            )?;
        }
        root.present().map_err(|e| PlotError::new(title, e))?;
    }
    Ok(buf)
}

fn series<T>(
    label: &str,
    members: &[T],
    mass: impl Fn(&T) -> f64,
    y: impl Fn(&T) -> Option<f64>,
) -> Series {
    Series {
        label: label.to_string(),
        points: members
            .iter()
            .filter_map(|m| y(m).map(|v| (mass(m), v)))
            .collect(),
        markers: true,
    }
}

/// `population.svg`: PMR, sink and contact resonance against body mass, one
/// series per evaluated design (members whose resonance lies outside the band
/// have no resonance point).
pub fn population_svg(evals: &[PopulationEvaluation]) -> Result<NamedSvg, PlotError> {
    let title = match evals.first() {
        Some(e) => format!("Designs over the population '{}'", e.population),
        None => return Err(PlotError::new("population.svg", "no design to plot")),
    };
    let panel =
        |y_label: &str,
         y: &dyn Fn(&crate::population_eval::contact::MemberResult) -> Option<f64>| {
            Panel {
                y_label: y_label.to_string(),
                series: evals
                    .iter()
                    .map(|e| series(&e.design, &e.members, |m| m.body_mass_kg, y))
                    .collect(),
            }
        };
    let panels = vec![
        panel("static PMR [-]", &|m| Some(m.pmr)),
        panel("static sink [mm]", &|m| Some(m.sink_mm)),
        panel("contact resonance [Hz]", &|m| m.resonance_hz),
    ];
    Ok(NamedSvg::new("population.svg", panels_svg(&title, panels)?))
}

/// `population-comfort.svg`: SEAT and transmissibility peak frequency
/// against body mass.
pub fn comfort_population_svg(eval: &ComfortEvaluation) -> Result<NamedSvg, PlotError> {
    let title = format!(
        "Comfort of {} over the population '{}' ({})",
        eval.design, eval.population, eval.input
    );
    let panels = vec![
        Panel {
            y_label: "SEAT [%]".into(),
            series: vec![series(
                &eval.design,
                &eval.members,
                |m| m.body_mass_kg,
                |m| Some(m.seat_percent),
            )],
        },
        Panel {
            y_label: "transmissibility peak [Hz]".into(),
            series: vec![series(
                &eval.design,
                &eval.members,
                |m| m.body_mass_kg,
                |m| Some(m.transmissibility_peak_hz),
            )],
        },
    ];
    Ok(NamedSvg::new(
        "population-comfort.svg",
        panels_svg(&title, panels)?,
    ))
}
