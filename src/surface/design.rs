//! A cushion over the whole seat pan: per-cell materials and thicknesses in
//! each layer (docs/surface.md §4).
//!
//! A surface design is a strip [`Design`] whose "columns" are the grid's
//! cells in row-major order. Its geometry rule and clearance rule are the
//! strip's, applied to the cells the body covers:
//!
//! ```text
//! shaped:  TC_1,k = base_1,k + D⁰_k                                   [m]
//! D_k      = D⁰_k − H_k + max_j (H_j − D⁰_j)   over covered cells j     [m]
//! ```

use super::grid::SurfaceGrid;
use super::occupant::{describe_grid, OccupantSurface, SurfaceError};
use crate::cushion::{Design, LayerSpec};

/// A cushion over a grid of cells (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct SurfaceDesign {
    /// The cells.
    pub grid: SurfaceGrid,
    /// The layers over every cell of the grid, row-major.
    pub design: Design,
}

impl SurfaceDesign {
    /// The strip design `strip` extruded over `grid`: each cell takes the
    /// material and base thickness of the strip column under its lateral
    /// centre (columns of the strip's `pitch_m`, the last one continued
    /// outward), in every row.
    pub fn extruded(strip: &Design, grid: SurfaceGrid, pitch_m: f64) -> SurfaceDesign {
        let layers = strip
            .layers
            .iter()
            .map(|l| {
                let n = l.materials.len();
                let mut materials = Vec::with_capacity(grid.n_cells());
                let mut thickness_m = Vec::with_capacity(grid.n_cells());
                for k in 0..grid.n_cells() {
                    let (_, c) = grid.row_column(k);
                    let x = grid.lateral_centre_m(c).abs();
                    let i = ((x / pitch_m).floor() as usize).min(n - 1);
                    materials.push(l.materials[i].clone());
                    thickness_m.push(l.thickness_m[i]);
                }
                LayerSpec {
                    materials,
                    thickness_m,
                }
            })
            .collect();
        SurfaceDesign {
            grid,
            design: Design {
                name: strip.name.clone(),
                description: strip.description.clone(),
                geometry: strip.geometry,
                layers,
            },
        }
    }

    /// The strip design the contact model solves: the layers of the cells the
    /// occupant covers, in the order of `surface`'s columns.
    pub fn on(&self, surface: &OccupantSurface) -> Result<Design, SurfaceError> {
        if self.grid != surface.grid {
            return Err(SurfaceError::GridMismatch {
                design: describe_grid(&self.grid),
                occupant: describe_grid(&surface.grid),
            });
        }
        for (l, layer) in self.design.layers.iter().enumerate() {
            for len in [layer.materials.len(), layer.thickness_m.len()] {
                if len != self.grid.n_cells() {
                    return Err(SurfaceError::Grid(format!(
                        "layer {} has {len} cell values for {}",
                        l + 1,
                        describe_grid(&self.grid)
                    )));
                }
            }
        }
        let layers = self
            .design
            .layers
            .iter()
            .map(|l| LayerSpec {
                materials: surface
                    .cell_of_column
                    .iter()
                    .map(|&k| l.materials[k].clone())
                    .collect(),
                thickness_m: surface
                    .cell_of_column
                    .iter()
                    .map(|&k| l.thickness_m[k])
                    .collect(),
            })
            .collect();
        Ok(Design {
            layers,
            ..self.design.clone()
        })
    }
}
