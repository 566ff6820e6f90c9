//! The cross-section of a surface design through the ischial tuberosities:
//! the grid row whose centre lies nearest `y_IT`, as a strip (an occupant
//! and a design over that row's covered cells, from the centre line
//! outward), which the strip's cross-section drawing
//! ([`crate::report::contact_plots::layout_svg`]) draws.
//!
//! On a half seat the row's cells are taken from column 0 outward; on a
//! full seat from the first column right of the mid-sagittal plane outward.
//! The run of covered cells from there stops at the first uncovered cell.
//! On the reference surface at the strip's pitch the section is the paper's
//! strip: its `T⁰` and `D⁰` are the strip's, bit for bit (docs/surface.md §3).

use super::occupant::{OccupantSurface, SurfaceError};
use super::{SurfaceDesign, Symmetry};
use crate::cushion::{Design, LayerSpec};
use crate::occupant::Occupant;

/// A surface design's cross-section through the tuberosities.
#[derive(Debug, Clone, PartialEq)]
pub struct TuberositySection {
    /// The grid row (0-based, from the back of the seat).
    pub row: usize,
    /// The occupant over the row's cells (pitch `p_x`, depth `p_y`).
    pub occupant: Occupant,
    /// The design over the row's cells, in the same order.
    pub design: Design,
    /// The contact model's column of each of the section's cells.
    pub columns: Vec<usize>,
}

/// The section of `design` on `surface` (see the module docs); `None` when
/// the row through the tuberosities has no covered cell at the centre.
pub fn tuberosity_section(
    surface: &OccupantSurface,
    design: &SurfaceDesign,
) -> Result<Option<TuberositySection>, SurfaceError> {
    let strip = design.on(surface)?;
    let g = &surface.grid;
    let row = (0..g.rows)
        .min_by(|&a, &b| {
            let d = |r: usize| (g.fore_aft_centre_m(r) - surface.tuberosity_from_back_m).abs();
            d(a).total_cmp(&d(b)).then(a.cmp(&b))
        })
        .unwrap_or(0);
    let first = match g.symmetry {
        Symmetry::Half => 0,
        Symmetry::Full => g.columns / 2,
    };
    let columns: Vec<usize> = (first..g.columns)
        .map_while(|c| surface.column_of_cell(g.index(row, c)))
        .collect();
    if columns.is_empty() {
        return Ok(None);
    }
    let mut occupant = surface.occupant.clone();
    occupant.columns = columns
        .iter()
        .map(|&i| surface.occupant.columns[i])
        .collect();
    let layers = strip
        .layers
        .iter()
        .map(|l| LayerSpec {
            materials: columns.iter().map(|&i| l.materials[i].clone()).collect(),
            thickness_m: columns.iter().map(|&i| l.thickness_m[i]).collect(),
        })
        .collect();
    Ok(Some(TuberositySection {
        row,
        occupant,
        design: Design { layers, ..strip },
        columns,
    }))
}
