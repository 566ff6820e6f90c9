//! The DXF drawing of a surface design's pieces (millimetres, `dxf` crate):
//!
//! - the **top view of every layer**, side by side from the top layer
//!   (x lateral from the centre line, y fore-aft from the back; layer `l`
//!   shifted right by `l (W + 50 mm)`): each copy of each piece a closed
//!   LWPOLYLINE around its outline, and one more around each hole in it;
//! - the **section through the tuberosities** (the grid row through them),
//!   below the top views with its plate at `y = −50 mm − H` (`H` the
//!   tallest stack): x lateral, y height; each run of cells of one piece
//!   in that row a closed staircase outline of the cells' thicknesses.
//!
//! Every outline lies on a DXF layer named after the piece's material
//! (characters DXF forbids in layer names replaced by `_`); titles and
//! piece labels lie on layer `LABELS`.

use crate::report::dxf_drawing::{label, polyline, set_units_and_extents};
use crate::surface::pieces::{outline_loops, Piece, SeatLayout};
use dxf::enums::AcadVersion;
use dxf::tables::Layer;
use dxf::Drawing;

/// Layer of titles and labels.
pub const LAYER_LABELS: &str = "LABELS";
/// Gap between the views \[mm\].
pub const VIEW_GAP_MM: f64 = 50.0;

/// The DXF layer name of a material: `<>/\":;?*|=,` and control characters become `_`.
pub fn layer_name(material: &str) -> String {
    let s: String = material
        .chars()
        .map(|c| {
            if c.is_control() || "<>/\\\":;?*|=,`".contains(c) {
                '_'
            } else {
                c
            }
        })
        .collect();
    if s.trim().is_empty() {
        "_".into()
    } else {
        s
    }
}

/// The drawing of `layout`'s `pieces` (see the module docs).
pub fn surface_drawing(layout: &SeatLayout, pieces: &[Piece]) -> Drawing {
    let mut d = Drawing::new();
    d.header.version = AcadVersion::R2000;
    let mut layers: Vec<String> = vec![LAYER_LABELS.to_string()];
    for p in pieces {
        let name = layer_name(&p.material);
        if !layers.contains(&name) {
            layers.push(name);
        }
    }
    for name in &layers {
        d.add_layer(Layer {
            name: name.clone(),
            ..Default::default()
        });
    }
    let g = &layout.grid;
    let width = g.columns as f64 * layout.pitch_mm.0;
    let depth = g.rows as f64 * layout.pitch_mm.1;
    let shift = |l: usize| l as f64 * (width + VIEW_GAP_MM);
    for (l, _) in layout.layers.iter().enumerate() {
        d.add_entity(label(
            &format!("{}: layer {} from above (mm)", layout.name, l + 1),
            shift(l) - 0.5 * width,
            depth + 10.0,
            5.0,
            LAYER_LABELS,
        ));
    }
    for (n, p) in pieces.iter().enumerate() {
        let layer = layer_name(&p.material);
        for copy in &p.copies {
            for lp in outline_loops(g, copy) {
                let pts: Vec<(f64, f64)> = lp
                    .iter()
                    .map(|&(i, j)| {
                        (
                            layout.vertex_x_mm(i) + shift(p.layer),
                            layout.vertex_y_mm(j),
                        )
                    })
                    .collect();
                d.add_entity(polyline(&pts, true, &layer));
            }
            // The label at the first cell's centre.
            let (r, c) = g.row_column(copy[0]);
            d.add_entity(label(
                &format!("{} #{}", p.material, n + 1),
                layout.vertex_x_mm(c) + shift(p.layer) + 1.0,
                layout.vertex_y_mm(r) + 1.0,
                3.0,
                LAYER_LABELS,
            ));
        }
    }
    // The section through the tuberosities.
    let row = layout.tuberosity_row;
    let top = layout
        .layers
        .first()
        .map(|l| l.heights.top_mm.iter().cloned().fold(0.0, f64::max))
        .unwrap_or(0.0);
    let plate = -VIEW_GAP_MM - top;
    d.add_entity(label(
        &format!(
            "section through the tuberosities: row {} ({:.1} mm from the back)",
            row + 1,
            layout.vertex_y_mm(row) + 0.5 * layout.pitch_mm.1
        ),
        -0.5 * width,
        plate + top + 10.0,
        5.0,
        LAYER_LABELS,
    ));
    for p in pieces {
        let h = &layout.layers[p.layer].heights;
        for copy in &p.copies {
            let mut cols: Vec<usize> = copy
                .iter()
                .map(|&k| g.row_column(k))
                .filter(|&(r, _)| r == row)
                .map(|(_, c)| c)
                .collect();
            cols.sort_unstable();
            for run in cols.chunk_by(|a, b| b == &(a + 1)) {
                let cell = |c: usize| {
                    let k = g.index(row, c);
                    (
                        layout.vertex_x_mm(c),
                        layout.vertex_x_mm(c + 1),
                        plate + h.bottom_mm[k],
                        plate + h.top_mm[k],
                    )
                };
                let mut pts: Vec<(f64, f64)> = Vec::with_capacity(4 * run.len());
                for &c in run {
                    let (a, b, lo, _) = cell(c);
                    pts.extend([(a, lo), (b, lo)]);
                }
                for &c in run.iter().rev() {
                    let (a, b, _, hi) = cell(c);
                    pts.extend([(b, hi), (a, hi)]);
                }
                pts.dedup_by(|p, q| (p.0 - q.0).abs() < 1e-9 && (p.1 - q.1).abs() < 1e-9);
                d.add_entity(polyline(&pts, true, &layer_name(&p.material)));
            }
        }
    }
    set_units_and_extents(&mut d);
    d
}
