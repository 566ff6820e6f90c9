//! The occupant over a surface: which cells have the body above them, and
//! the soft tissue of each (docs/surface.md §2–3).
//!
//! The contact model's occupant is the strip's [`Occupant`] with one column
//! per cell that the body covers, in row-major order, of area `A = p_x p_y`:
//! the same two bodies, tissue law and stacks, so every solver of
//! [`crate::contact`] runs on a surface unchanged and each cell's force
//! depends only on the pelvis position and its own stack. Cells the body
//! does not cover carry no load in any state and are left out.
//!
//! ```text
//! M_Is1 + M_Is2 = ½ · f_load · m_s   (half seat: the half model carries half)
//! M_Is1 + M_Is2 =     f_load · m_s   (full seat)
//! F0_cell       = f0 · A             (f0: the tissue-law scale per area [Pa])
//! c_cell        = c_strip · A / A_strip  (tissue damping per area kept)
//! ```
//!
//! `f_load` is the share of the seated mass `m_s` the surface carries: 1 for
//! a seat pan (0.6 for the paper's strip). It is stored in
//! [`Occupant::strip_fraction`], doubled for a full seat so that the half
//! model's factor ½ gives the whole load.

use super::grid::{SurfaceGrid, Symmetry};
use crate::occupant::{Occupant, TissueColumn};

/// Why an occupant surface is unusable.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SurfaceError {
    /// A per-cell value is missing, not finite or out of its range.
    #[error("cell (row {row}, column {column}): {field} = {value} {reason}")]
    BadCell {
        /// Row, 1-based from the back.
        row: usize,
        /// Column, 1-based from the centre line (half) or the right edge (full).
        column: usize,
        /// Field name with its unit (`thickness_mm`, …).
        field: &'static str,
        /// The value.
        value: f64,
        /// Why it is refused.
        reason: &'static str,
    },
    /// No cell has the body above it.
    #[error("the occupant surface touches no cell of the seat")]
    NoContact,
    /// A grid dimension or count is unusable.
    #[error("grid: {0}")]
    Grid(String),
    /// The design's grid differs from the occupant surface's.
    #[error("the design's grid ({design}) differs from the occupant surface's ({occupant})")]
    GridMismatch {
        /// The design's grid, described.
        design: String,
        /// The occupant surface's grid, described.
        occupant: String,
    },
}

/// An occupant over a grid of cells (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct OccupantSurface {
    /// The cells.
    pub grid: SurfaceGrid,
    /// The contact model's occupant: one column per covered cell, in
    /// row-major order, `column_pitch_m = p_x`, `column_depth_m = p_y`.
    pub occupant: Occupant,
    /// The grid cell (row-major index) of each of the occupant's columns.
    pub cell_of_column: Vec<usize>,
    /// Fore-aft position from the back of the seat \[m\] from which cells
    /// count as thigh (the rest as buttocks) in the load shares.
    pub thigh_from_m: f64,
    /// Fore-aft position `y_IT` of the ischial tuberosities from the back of
    /// the seat \[m\]: the centre of the band the strip's share is measured on.
    pub tuberosity_from_back_m: f64,
}

/// Describes a grid for messages: `"20 × 40 cells of 12 × 12 mm, half seat"`.
pub fn describe_grid(g: &SurfaceGrid) -> String {
    format!(
        "{} × {} cells of {} × {} mm, {} seat",
        g.columns,
        g.rows,
        g.lateral_pitch_m * 1e3,
        g.fore_aft_pitch_m * 1e3,
        g.symmetry.as_str()
    )
}

impl OccupantSurface {
    /// Builds a surface from per-cell tissue (`None`: no body above the cell;
    /// `f0_n` of each cell is its tissue-law scale for the cell's area) and
    /// the body parameters of `body` (masses, upper body, tissue exponent,
    /// tissue damping per area as `body`'s columns have it). `load_fraction`
    /// is `f_load` of the module docs.
    pub fn from_cells(
        name: &str,
        body: &Occupant,
        load_fraction: f64,
        grid: SurfaceGrid,
        cells: &[Option<TissueColumn>],
        thigh_from_m: f64,
        tuberosity_from_back_m: f64,
    ) -> Result<OccupantSurface, SurfaceError> {
        check_grid(&grid)?;
        if cells.len() != grid.n_cells() {
            return Err(SurfaceError::Grid(format!(
                "{} cell values for {}",
                cells.len(),
                describe_grid(&grid)
            )));
        }
        let mut columns = Vec::new();
        let mut cell_of_column = Vec::new();
        for (k, cell) in cells.iter().enumerate() {
            let Some(t) = cell else { continue };
            let (r, c) = grid.row_column(k);
            let bad = |field, value, reason| SurfaceError::BadCell {
                row: r + 1,
                column: c + 1,
                field,
                value,
                reason,
            };
            if !(t.thickness_m.is_finite() && t.thickness_m > 0.0) {
                return Err(bad(
                    "thickness_mm",
                    t.thickness_m * 1e3,
                    "must be positive and finite",
                ));
            }
            if !(t.clearance_m.is_finite() && t.clearance_m >= 0.0) {
                return Err(bad(
                    "clearance_mm",
                    t.clearance_m * 1e3,
                    "must be non-negative and finite",
                ));
            }
            if !(t.f0_n.is_finite() && t.f0_n > 0.0) {
                let kpa = t.f0_n / grid.cell_area_m2() / 1e3;
                return Err(bad("f0_kpa", kpa, "must be positive and finite"));
            }
            columns.push(*t);
            cell_of_column.push(k);
        }
        if columns.is_empty() {
            return Err(SurfaceError::NoContact);
        }
        let area_ratio = grid.cell_area_m2() / body.column_area_m2();
        let strip_fraction = match grid.symmetry {
            Symmetry::Half => load_fraction,
            Symmetry::Full => 2.0 * load_fraction,
        };
        let occupant = Occupant {
            name: name.to_string(),
            strip_fraction,
            column_pitch_m: grid.lateral_pitch_m,
            column_depth_m: grid.fore_aft_pitch_m,
            tissue_damping_ns_per_m: body.tissue_damping_ns_per_m * area_ratio,
            columns,
            ..body.clone()
        };
        Ok(OccupantSurface {
            grid,
            occupant,
            cell_of_column,
            thigh_from_m,
            tuberosity_from_back_m,
        })
    }

    /// The paper's strip as a surface: one row of the strip's columns, of
    /// its pitch and depth, on a half seat; the occupant is `strip` itself
    /// (bit for bit), and nothing counts as thigh.
    pub fn from_strip(strip: &Occupant) -> OccupantSurface {
        let grid = SurfaceGrid {
            lateral_pitch_m: strip.column_pitch_m,
            fore_aft_pitch_m: strip.column_depth_m,
            columns: strip.n_columns(),
            rows: 1,
            symmetry: Symmetry::Half,
        };
        OccupantSurface {
            grid,
            occupant: strip.clone(),
            cell_of_column: (0..strip.n_columns()).collect(),
            thigh_from_m: f64::INFINITY,
            tuberosity_from_back_m: 0.5 * strip.column_depth_m,
        }
    }

    /// The column of the contact model under grid cell `cell`, if the body covers it.
    pub fn column_of_cell(&self, cell: usize) -> Option<usize> {
        self.cell_of_column.binary_search(&cell).ok()
    }

    /// The share of the seated mass the surface carries, `f_load`.
    pub fn load_fraction(&self) -> f64 {
        match self.grid.symmetry {
            Symmetry::Half => self.occupant.strip_fraction,
            Symmetry::Full => 0.5 * self.occupant.strip_fraction,
        }
    }

    /// Whether column `i` of the contact model lies in the band of the strip's
    /// depth `d` through the tuberosities, `|y − y_IT| < d/2` (`d` = 48 mm).
    pub fn in_strip_band(&self, i: usize, strip_depth_m: f64) -> bool {
        let (r, _) = self.grid.row_column(self.cell_of_column[i]);
        (self.grid.fore_aft_centre_m(r) - self.tuberosity_from_back_m).abs() < 0.5 * strip_depth_m
    }

    /// Whether column `i` of the contact model lies in the thigh region.
    pub fn is_thigh(&self, i: usize) -> bool {
        let (r, _) = self.grid.row_column(self.cell_of_column[i]);
        self.grid.fore_aft_centre_m(r) >= self.thigh_from_m
    }
}

/// Largest number of cells a grid may have (docs/inputs.md): 200 × 200.
pub const MAX_CELLS: usize = 40_000;

/// Checks pitches (1–100 mm) and counts (1 to [`MAX_CELLS`] cells).
pub fn check_grid(g: &SurfaceGrid) -> Result<(), SurfaceError> {
    for (what, p) in [
        ("lateral_pitch_mm", g.lateral_pitch_m),
        ("fore_aft_pitch_mm", g.fore_aft_pitch_m),
    ] {
        if !(p.is_finite() && (0.001..=0.1).contains(&p)) {
            return Err(SurfaceError::Grid(format!(
                "{what} = {} must lie in 1–100 mm",
                p * 1e3
            )));
        }
    }
    if g.rows == 0 || g.columns == 0 || g.n_cells() > MAX_CELLS {
        return Err(SurfaceError::Grid(format!(
            "{} columns × {} rows: each must be at least 1 and the grid at most {MAX_CELLS} cells",
            g.columns, g.rows
        )));
    }
    Ok(())
}
