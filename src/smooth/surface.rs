//! The QP stage on a whole-seat design: the top layer's thickness over the
//! cells the body covers, smoothed in two dimensions ([`smooth_surface`]).
//!
//! The sequential QP of [`super::sqp`] runs on the surface's contact model
//! (one column per covered cell) with the grid's stencil in place of the
//! strip's chain:
//!
//! ```text
//! slope limit:  |H_b − H_a| ≤ s_max   for lateral neighbours (r, c), (r, c+1)
//!                                      and fore-aft neighbours (r, c), (r+1, c)
//! roughness:    ‖D t‖², D the second differences in both directions,
//!               (D_x t)_rc = t_r,c−1 − 2 t_rc + t_r,c+1
//!               (D_y t)_rc = t_r−1,c − 2 t_rc + t_r+1,c
//! ```
//!
//! (the discrete Laplacian split into its two directions), a row wherever
//! both neighbours in that direction are covered. On a half seat the cell
//! against the centre line neighbours its own mirror image, so its lateral
//! row is `t_r,1 − t_r,0`. Thickness bounds, the height limit, the trust
//! region and the acceptance rules are the strip's. Cells the body does
//! not cover carry no load and keep their thickness.
//!
//! The QP is handed to clarabel as sparse (CSC) matrices of its nonzeros
//! ([`super::qp`]); the force Jacobian is dense (every cell's force moves
//! with the body's position), the stencil's rows are sparse.

use super::sqp::{smooth_with_stencil, SmoothError, SmoothOptions, SmoothResult, Stencil};
use crate::materials::MaterialLibrary;
use crate::surface::{OccupantSurface, SurfaceDesign, Symmetry};

/// The surface's stencil over its covered cells (the contact model's
/// columns, see the module docs).
pub fn surface_stencil(surface: &OccupantSurface) -> Stencil {
    let g = &surface.grid;
    let col = |r: usize, c: usize| surface.column_of_cell(g.index(r, c));
    let mut pairs = Vec::new();
    let mut rows = Vec::new();
    for (i, &k) in surface.cell_of_column.iter().enumerate() {
        let (r, c) = g.row_column(k);
        if c + 1 < g.columns {
            if let Some(j) = col(r, c + 1) {
                pairs.push((i, j));
            }
        }
        if r + 1 < g.rows {
            if let Some(j) = col(r + 1, c) {
                pairs.push((i, j));
            }
        }
        // Lateral: the mirror image stands left of column 0 on a half seat.
        let west = if c > 0 {
            col(r, c - 1)
        } else if g.symmetry == Symmetry::Half {
            Some(i)
        } else {
            None
        };
        let east = (c + 1 < g.columns).then(|| col(r, c + 1)).flatten();
        if let (Some(w), Some(e)) = (west, east) {
            let mut row = vec![(w, 1.0), (i, -2.0), (e, 1.0)];
            merge(&mut row);
            rows.push(row);
        }
        let back = (r > 0).then(|| col(r - 1, c)).flatten();
        let front = (r + 1 < g.rows).then(|| col(r + 1, c)).flatten();
        if let (Some(b), Some(f)) = (back, front) {
            rows.push(vec![(b, 1.0), (i, -2.0), (f, 1.0)]);
        }
    }
    Stencil { pairs, rows }
}

/// Adds up the coefficients of repeated indices.
fn merge(row: &mut Vec<(usize, f64)>) {
    row.sort_by_key(|e| e.0);
    let mut out: Vec<(usize, f64)> = Vec::with_capacity(row.len());
    for &(k, c) in row.iter() {
        match out.last_mut() {
            Some(last) if last.0 == k => last.1 += c,
            _ => out.push((k, c)),
        }
    }
    *row = out;
}

/// The smoothed surface design and the loop's record.
#[derive(Debug, Clone, PartialEq)]
pub struct SurfaceSmoothResult {
    /// The design with its top layer smoothed over the covered cells (the
    /// input when no step was accepted).
    pub design: SurfaceDesign,
    /// The sequential QP's record, over the covered cells in the order of
    /// the surface's columns.
    pub result: SmoothResult,
}

/// Runs the QP stage on `design`'s top layer over `surface` (see the module docs).
pub fn smooth_surface(
    surface: &OccupantSurface,
    design: &SurfaceDesign,
    lib: &MaterialLibrary,
    opts: &SmoothOptions,
) -> Result<SurfaceSmoothResult, SmoothError> {
    let strip = design
        .on(surface)
        .map_err(|e| SmoothError::Options(e.to_string()))?;
    let result = smooth_with_stencil(
        &surface.occupant,
        &strip,
        lib,
        opts,
        &surface_stencil(surface),
    )?;
    let mut out = design.clone();
    if let Some(top) = out.design.layers.first_mut() {
        for (i, &k) in surface.cell_of_column.iter().enumerate() {
            top.thickness_m[k] = result.design.layers[0].thickness_m[i];
        }
    }
    Ok(SurfaceSmoothResult {
        design: out,
        result,
    })
}
