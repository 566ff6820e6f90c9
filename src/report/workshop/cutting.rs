//! The cutting list of a surface design: one row per foam piece, then the
//! totals per material and over the cushion.
//!
//! For a piece of cells `K` (area `A` each) of thicknesses `TC_k`:
//!
//! ```text
//! area    = |K| A                         [cm²]
//! volume  = A Σ_{k∈K} TC_k                 [cm³]  (one copy)
//! mass    = ρ · count · volume,  cost = price_per_m3 · count · volume
//! ```
//!
//! The outline's bounding box is given for the first copy (the right-hand
//! one of a mirrored pair): lateral from the centre line (negative to the
//! occupant's right), fore-aft from the back of the seat. Lengths are
//! rounded to 0.1 mm, areas to 0.01 cm², volumes to 0.1 cm³, masses to
//! 0.1 g and costs to 0.01, so no float noise reaches the file.

use crate::io::material_meta::MaterialMeta;
use crate::materials::MaterialLibrary;
use crate::surface::pieces::{Piece, SeatLayout};
use serde::Serialize;

/// One row of the cutting list: one piece, cut `count` times.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PieceRow {
    /// Layer, 1 = top.
    pub layer: usize,
    /// Piece number within its layer, from 1.
    pub piece: usize,
    /// Material name.
    pub material: String,
    /// Copies cut: 1, or 2 for a mirrored pair.
    pub count: usize,
    /// Bounding box of the first copy: lateral from the centre line \[mm\].
    pub x_min_mm: f64,
    /// Bounding box: lateral upper end \[mm\].
    pub x_max_mm: f64,
    /// Bounding box: fore-aft from the back of the seat \[mm\].
    pub y_min_mm: f64,
    /// Bounding box: fore-aft upper end \[mm\].
    pub y_max_mm: f64,
    /// Cells in one copy.
    pub cells: usize,
    /// Area of one copy seen from above \[cm²\].
    pub area_cm2: f64,
    /// Thinnest cell \[mm\].
    pub thickness_min_mm: f64,
    /// Thickest cell \[mm\].
    pub thickness_max_mm: f64,
    /// Volume of one copy \[cm³\].
    pub volume_cm3: f64,
    /// Volume of all copies \[cm³\].
    pub total_volume_cm3: f64,
    /// Foam density \[kg/m³\].
    pub density_kg_m3: f64,
    /// Mass of all copies \[kg\].
    pub total_mass_kg: f64,
    /// Price per m³ from the material file (None: not given).
    pub price_per_m3: Option<f64>,
    /// Currency of the price.
    pub currency: Option<String>,
    /// Cost of all copies (None: no price).
    pub total_cost: Option<f64>,
}

/// The totals of one material, or of the whole cushion (`material` None).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Total {
    /// Material name (None: every material).
    pub material: Option<String>,
    /// Pieces cut.
    pub count: usize,
    /// Volume \[cm³\].
    pub total_volume_cm3: f64,
    /// Mass \[kg\].
    pub total_mass_kg: f64,
    /// Cost, when every piece counted has a price.
    pub total_cost: Option<f64>,
}

/// A surface design's cutting list.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SurfaceCuttingList {
    /// Design name.
    pub design: String,
    /// One row per piece, layer by layer.
    pub pieces: Vec<PieceRow>,
    /// Totals per material (in the order they first appear), then the whole cushion.
    pub totals: Vec<Total>,
}

/// Why a cutting list cannot be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum WorkshopError {
    /// A material is not in the library.
    #[error("design '{design}': material '{material}' is not in the library")]
    UnknownMaterial {
        /// Design name.
        design: String,
        /// Material name.
        material: String,
    },
}

fn round(v: f64, step: f64) -> f64 {
    let r = (v / step).round() * step;
    // Printing `r` gives no trailing noise digits at this precision.
    let decimals = (-step.log10()).round().max(0.0) as i32;
    let p = 10f64.powi(decimals);
    (r * p).round() / p
}

/// The cutting list of `layout` (see the module docs); `meta` gives prices.
pub fn surface_cutting_list(
    layout: &SeatLayout,
    pieces: &[Piece],
    library: &MaterialLibrary,
    meta: &[MaterialMeta],
) -> Result<SurfaceCuttingList, WorkshopError> {
    let (px, py) = layout.pitch_mm;
    let cell_cm2 = px * py / 100.0;
    let mut rows = Vec::with_capacity(pieces.len());
    let mut number = vec![0usize; layout.layers.len()];
    for p in pieces {
        let mat = library
            .get(&p.material)
            .ok_or_else(|| WorkshopError::UnknownMaterial {
                design: layout.name.clone(),
                material: p.material.clone(),
            })?;
        number[p.layer] += 1;
        let cells = &p.copies[0];
        let (mut i0, mut i1, mut j0, mut j1) = (usize::MAX, 0, usize::MAX, 0);
        let mut t_min = f64::INFINITY;
        let mut t_max = f64::NEG_INFINITY;
        let mut sum_mm = 0.0;
        for &k in cells {
            let (r, c) = layout.grid.row_column(k);
            (i0, i1, j0, j1) = (i0.min(c), i1.max(c + 1), j0.min(r), j1.max(r + 1));
            let t = layout.thickness_mm(p.layer, k);
            t_min = t_min.min(t);
            t_max = t_max.max(t);
            sum_mm += t;
        }
        let volume_cm3 = px * py * sum_mm / 1e3;
        let total = volume_cm3 * p.count() as f64;
        let m = meta.iter().find(|m| m.name == p.material);
        let price = m.and_then(|m| m.price_per_m3);
        rows.push(PieceRow {
            layer: p.layer + 1,
            piece: number[p.layer],
            material: p.material.clone(),
            count: p.count(),
            x_min_mm: round(layout.vertex_x_mm(i0), 0.1),
            x_max_mm: round(layout.vertex_x_mm(i1), 0.1),
            y_min_mm: round(layout.vertex_y_mm(j0), 0.1),
            y_max_mm: round(layout.vertex_y_mm(j1), 0.1),
            cells: cells.len(),
            area_cm2: round(cells.len() as f64 * cell_cm2, 0.01),
            thickness_min_mm: round(t_min, 0.1),
            thickness_max_mm: round(t_max, 0.1),
            volume_cm3: round(volume_cm3, 0.1),
            total_volume_cm3: round(total, 0.1),
            density_kg_m3: mat.density_kg_m3,
            total_mass_kg: round(mat.density_kg_m3 * total * 1e-6, 1e-4),
            price_per_m3: price,
            currency: m.and_then(|m| m.currency.clone()),
            total_cost: price.map(|c| round(c * total * 1e-6, 0.01)),
        });
    }
    let mut totals: Vec<Total> = Vec::new();
    let mut names: Vec<&str> = Vec::new();
    for r in &rows {
        if !names.contains(&r.material.as_str()) {
            names.push(&r.material);
        }
    }
    let sum = |filter: &dyn Fn(&PieceRow) -> bool, material: Option<String>| {
        let of: Vec<&PieceRow> = rows.iter().filter(|r| filter(r)).collect();
        let vol: f64 = of.iter().map(|r| r.total_volume_cm3).sum();
        let mass: f64 = of.iter().map(|r| r.total_mass_kg).sum();
        let cost: Option<f64> = of.iter().map(|r| r.total_cost).sum();
        Total {
            material,
            count: of.iter().map(|r| r.count).sum(),
            total_volume_cm3: round(vol, 0.1),
            total_mass_kg: round(mass, 1e-4),
            total_cost: cost.map(|c| round(c, 0.01)),
        }
    };
    for name in &names {
        totals.push(sum(&|r| r.material == *name, Some(name.to_string())));
    }
    totals.push(sum(&|_| true, None));
    Ok(SurfaceCuttingList {
        design: layout.name.clone(),
        pieces: rows,
        totals,
    })
}

/// The cutting list as CSV text (units in the column names): the piece
/// rows, then one `total` row per material and a last `total` row over
/// the cushion (material empty).
pub fn surface_cutting_csv(list: &SurfaceCuttingList) -> Result<String, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record([
        "design",
        "layer",
        "piece",
        "material",
        "count",
        "x_min_mm",
        "x_max_mm",
        "y_min_mm",
        "y_max_mm",
        "cells",
        "area_cm2",
        "thickness_min_mm",
        "thickness_max_mm",
        "volume_cm3",
        "total_volume_cm3",
        "density_kg_m3",
        "total_mass_kg",
        "price_per_m3",
        "currency",
        "total_cost",
    ])?;
    let f = |v: f64| format!("{v}");
    for r in &list.pieces {
        w.write_record([
            list.design.clone(),
            r.layer.to_string(),
            r.piece.to_string(),
            r.material.clone(),
            r.count.to_string(),
            f(r.x_min_mm),
            f(r.x_max_mm),
            f(r.y_min_mm),
            f(r.y_max_mm),
            r.cells.to_string(),
            f(r.area_cm2),
            f(r.thickness_min_mm),
            f(r.thickness_max_mm),
            f(r.volume_cm3),
            f(r.total_volume_cm3),
            f(r.density_kg_m3),
            f(r.total_mass_kg),
            r.price_per_m3.map(f).unwrap_or_default(),
            r.currency.clone().unwrap_or_default(),
            r.total_cost.map(f).unwrap_or_default(),
        ])?;
    }
    for t in &list.totals {
        let mut row = vec![list.design.clone(), "total".into(), String::new()];
        row.push(t.material.clone().unwrap_or_default());
        row.push(t.count.to_string());
        row.extend(std::iter::repeat_n(String::new(), 9));
        row.push(f(t.total_volume_cm3));
        row.push(String::new());
        row.push(f(t.total_mass_kg));
        row.extend([String::new(), String::new()]);
        row.push(t.total_cost.map(f).unwrap_or_default());
        w.write_record(&row)?;
    }
    crate::report::csv_text::writer_text(w)
}
