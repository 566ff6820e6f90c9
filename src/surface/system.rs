//! The contact system of a surface design on an occupant surface, and the
//! per-cell quantities of a static result.

use super::design::SurfaceDesign;
use super::occupant::{OccupantSurface, SurfaceError};
use crate::contact::{ContactError, ContactSystem};
use crate::materials::MaterialLibrary;
use crate::pressure::map::PressureMap;

/// Why a surface design cannot be assembled on an occupant surface.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SurfaceSystemError {
    /// The grids differ, or a layer does not cover the grid.
    #[error(transparent)]
    Surface(#[from] SurfaceError),
    /// A cell names a material the library does not have.
    #[error("layer {layer}, cell (row {row}, column {column}): unknown material '{name}' (library has: {known})")]
    UnknownMaterial {
        /// Layer (1 = top).
        layer: usize,
        /// Row, 1-based from the back.
        row: usize,
        /// Column, 1-based.
        column: usize,
        /// The name.
        name: String,
        /// The library's names.
        known: String,
    },
    /// Any other assembly error of the contact model.
    #[error(transparent)]
    Contact(ContactError),
}

/// The contact system of `design` on `surface`: one column per covered cell,
/// in the order of [`OccupantSurface::cell_of_column`].
pub fn surface_system(
    surface: &OccupantSurface,
    design: &SurfaceDesign,
    library: &MaterialLibrary,
) -> Result<ContactSystem, SurfaceSystemError> {
    let strip = design.on(surface)?;
    ContactSystem::new(&surface.occupant, &strip, library).map_err(|e| match e {
        ContactError::UnknownMaterial {
            layer,
            column,
            name,
            known,
        } => {
            let (r, c) = surface.grid.row_column(surface.cell_of_column[column - 1]);
            SurfaceSystemError::UnknownMaterial {
                layer,
                row: r + 1,
                column: c + 1,
                name,
                known,
            }
        }
        other => SurfaceSystemError::Contact(other),
    })
}

/// Spreads per-column values of the contact model onto the grid (cells the
/// body does not cover take `empty`), row-major.
pub fn on_grid(surface: &OccupantSurface, per_column: &[f64], empty: f64) -> Vec<f64> {
    let mut v = vec![empty; surface.grid.n_cells()];
    for (i, &k) in surface.cell_of_column.iter().enumerate() {
        v[k] = per_column[i];
    }
    v
}

/// The whole-seat pressure map of column forces `forces_n` \[N\]:
/// `p_k = F_k / A` \[kPa\], mirrored on a half seat.
pub fn pressure_map(surface: &OccupantSurface, forces_n: &[f64]) -> PressureMap {
    let a = surface.grid.cell_area_m2();
    let kpa: Vec<f64> = forces_n.iter().map(|f| f.max(0.0) / a / 1e3).collect();
    PressureMap::mirrored(&surface.grid, &on_grid(surface, &kpa, 0.0))
}

/// The share of the total column force carried by the band of the strip's
/// depth `strip_depth_m` through the tuberosities.
pub fn strip_band_share(surface: &OccupantSurface, forces_n: &[f64], strip_depth_m: f64) -> f64 {
    let total: f64 = forces_n.iter().sum();
    let band: f64 = (0..forces_n.len())
        .filter(|&i| surface.in_strip_band(i, strip_depth_m))
        .map(|i| forces_n[i])
        .sum();
    band / total
}
