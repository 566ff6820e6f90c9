//! The layout of one layer of a surface design seen from above, as SVG:
//! each cell coloured by its material (the report's palette, in the order
//! the materials first appear in the design), every piece's outline in
//! black, and a legend. Axes as on the pressure maps: lateral from the
//! centre line (the occupant's right at the left), fore-aft from the back.

use crate::report::pressure_map::seat_pan_chart;
use crate::report::svg::{ensure_font, palette, PlotError, FONT_FAMILY};
use crate::surface::pieces::{outline_loops, Piece, SeatLayout};
use plotters::prelude::*;

/// The materials of `layout` in the order they first appear (layer by
/// layer, cell by cell): the colour index of each.
pub fn material_order(layout: &SeatLayout) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for l in &layout.layers {
        for m in &l.materials {
            if !out.contains(m) {
                out.push(m.clone());
            }
        }
    }
    out
}

/// The layout map of layer `layer` (0 = top) of `layout` with its `pieces`.
pub fn layout_map_svg(
    layout: &SeatLayout,
    pieces: &[Piece],
    layer: usize,
) -> Result<String, PlotError> {
    ensure_font();
    let title = format!("{}: layer {} from above", layout.name, layer + 1);
    let err = |e: DrawingAreaErrorKind<std::io::Error>| PlotError::new(&title, e);
    let g = &layout.grid;
    let order = material_order(layout);
    let half_w = 0.5 * g.columns as f64 * layout.pitch_mm.0;
    let depth = g.rows as f64 * layout.pitch_mm.1;
    let plot_h = 520u32;
    let plot_w =
        ((plot_h as f64 - 90.0) * (2.0 * half_w) / depth + 120.0).clamp(320.0, 1200.0) as u32;
    let mut buf = String::new();
    {
        let root = SVGBackend::with_string(&mut buf, (plot_w + 120, plot_h)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let (main, legend) = root.split_horizontally(plot_w);
        let mut chart = seat_pan_chart(&main, &title, 18, half_w, depth).map_err(err)?;
        let cells = &layout.layers[layer].materials;
        chart
            .draw_series((0..g.n_cells()).map(|k| {
                let (r, c) = g.row_column(k);
                let i = order.iter().position(|m| m == &cells[k]).unwrap_or(0);
                Rectangle::new(
                    [
                        (layout.vertex_x_mm(c), layout.vertex_y_mm(r)),
                        (layout.vertex_x_mm(c + 1), layout.vertex_y_mm(r + 1)),
                    ],
                    palette(i).mix(0.75).filled(),
                )
            }))
            .map_err(err)?;
        for p in pieces.iter().filter(|p| p.layer == layer) {
            for copy in &p.copies {
                for lp in outline_loops(g, copy) {
                    let mut pts: Vec<(f64, f64)> = lp
                        .iter()
                        .map(|&(i, j)| (layout.vertex_x_mm(i), layout.vertex_y_mm(j)))
                        .collect();
                    pts.push(pts[0]);
                    chart
                        .draw_series(std::iter::once(PathElement::new(
                            pts,
                            BLACK.stroke_width(2),
                        )))
                        .map_err(err)?;
                }
            }
        }
        for (i, m) in order.iter().enumerate() {
            let y = 60 + 26 * i as i32;
            legend
                .draw(&Rectangle::new(
                    [(8, y), (26, y + 16)],
                    palette(i).mix(0.75).filled(),
                ))
                .map_err(err)?;
            legend
                .draw(&Text::new(m.clone(), (32, y + 2), (FONT_FAMILY, 13)))
                .map_err(err)?;
        }
        root.present().map_err(err)?;
    }
    Ok(buf)
}
