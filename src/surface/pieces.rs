//! The foam pieces a workshop cuts for a surface design (docs/workshop.md).
//!
//! A design gives every cell of every layer a material and a thickness.
//! The **seat layout** puts them on the whole-seat grid (a half seat
//! mirrored, [`SurfaceGrid::mirrored`]) with each cell's bottom and top
//! height above the seat plate, the lowest layer on the plate:
//!
//! ```text
//! bottom_l,k = Σ_{m > l} TC_m,k,   top_l,k = bottom_l,k + TC_l,k        [m]
//! TC_1,k = base_1,k + D⁰_k  (shaped, covered cells),  else base_l,k
//! ```
//!
//! A **piece** is a connected set of cells of one layer and one material
//! (cells sharing a side). On a half seat a
//! piece and its mirror image are cut as a pair (`count` 2) unless the
//! piece crosses the centre line, where the two are one piece.
//!
//! Heights are rounded to whole micrometres (no foam is cut to better than
//! 0.1 mm), so equal heights compare equal.

use super::design::SurfaceDesign;
use super::grid::{SurfaceGrid, Symmetry};
use super::occupant::{OccupantSurface, SurfaceError};
use super::solid::LayerHeights;
use std::collections::VecDeque;

/// One layer of a [`SeatLayout`], per cell of the whole-seat grid.
#[derive(Debug, Clone, PartialEq)]
pub struct LayerCells {
    /// Material name per cell (row-major on the whole-seat grid).
    pub materials: Vec<String>,
    /// Bottom and top heights above the seat plate per cell \[mm\].
    pub heights: LayerHeights,
}

/// A surface design on the whole-seat grid (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct SeatLayout {
    /// Design name.
    pub name: String,
    /// The whole-seat grid (full symmetry).
    pub grid: SurfaceGrid,
    /// The modelled grid (half or full) the design was given on.
    pub modelled: SurfaceGrid,
    /// Layers, top first.
    pub layers: Vec<LayerCells>,
    /// Lateral and fore-aft pitches `(p_x, p_y)` \[mm\].
    pub pitch_mm: (f64, f64),
    /// The row of the whole-seat grid through the ischial tuberosities.
    pub tuberosity_row: usize,
}

/// A piece of foam: connected cells of one layer and one material (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct Piece {
    /// Layer, 0 = top.
    pub layer: usize,
    /// Material name.
    pub material: String,
    /// The piece's cells (row-major indices of the whole-seat grid,
    /// ascending), once per copy cut: one set, or a mirrored pair (the
    /// right-hand copy first).
    pub copies: Vec<Vec<usize>>,
}

impl Piece {
    /// How many copies are cut (1, or 2 for a mirrored pair).
    pub fn count(&self) -> usize {
        self.copies.len()
    }
}

/// `m` metres in millimetres, rounded to whole micrometres.
fn mm(m: f64) -> f64 {
    (m * 1e6).round() / 1e3
}

impl SeatLayout {
    /// The layout of `design` for the occupant `surface` (the shaped rule
    /// needs its clearances `D⁰`).
    pub fn new(
        design: &SurfaceDesign,
        surface: &OccupantSurface,
    ) -> Result<SeatLayout, SurfaceError> {
        // Checks the grids agree and every layer has a value per cell.
        design.on(surface)?;
        let modelled = design.grid;
        let grid = modelled.mirrored();
        let map = modelled.mirror_map();
        let shaped = design.design.geometry == crate::cushion::Geometry::Shaped;
        // Actual thickness per modelled cell and layer [mm].
        let thickness: Vec<Vec<f64>> = design
            .design
            .layers
            .iter()
            .enumerate()
            .map(|(l, layer)| {
                (0..modelled.n_cells())
                    .map(|k| {
                        let lift = match surface.column_of_cell(k) {
                            Some(i) if l == 0 && shaped => surface.occupant.columns[i].clearance_m,
                            _ => 0.0,
                        };
                        mm(layer.thickness_m[k] + lift)
                    })
                    .collect()
            })
            .collect();
        let n_layers = thickness.len();
        let layers = (0..n_layers)
            .map(|l| {
                let bottom: Vec<f64> = map
                    .iter()
                    .map(|&k| (l + 1..n_layers).map(|m| thickness[m][k]).sum())
                    .collect();
                let top = map
                    .iter()
                    .zip(&bottom)
                    .map(|(&k, b)| b + thickness[l][k])
                    .collect();
                LayerCells {
                    materials: map
                        .iter()
                        .map(|&k| design.design.layers[l].materials[k].clone())
                        .collect(),
                    heights: LayerHeights {
                        grid,
                        bottom_mm: bottom,
                        top_mm: top,
                    },
                }
            })
            .collect();
        let tuberosity_row = ((surface.tuberosity_from_back_m / grid.fore_aft_pitch_m).floor()
            as usize)
            .min(grid.rows - 1);
        Ok(SeatLayout {
            name: design.design.name.clone(),
            grid,
            modelled,
            layers,
            pitch_mm: (mm(grid.lateral_pitch_m), mm(grid.fore_aft_pitch_m)),
            tuberosity_row,
        })
    }

    /// Thickness of layer `l` at whole-seat cell `k` \[mm\].
    pub fn thickness_mm(&self, l: usize, k: usize) -> f64 {
        let h = &self.layers[l].heights;
        h.top_mm[k] - h.bottom_mm[k]
    }

    /// Lateral position of grid vertex `i` (0 at the right edge of the seat)
    /// from the centre line \[mm\]: `(i − n_x/2) p_x`.
    pub fn vertex_x_mm(&self, i: usize) -> f64 {
        (i as f64 - 0.5 * self.grid.columns as f64) * self.pitch_mm.0
    }

    /// Fore-aft position of grid vertex `j` from the back of the seat \[mm\]: `j p_y`.
    pub fn vertex_y_mm(&self, j: usize) -> f64 {
        j as f64 * self.pitch_mm.1
    }

    /// The side neighbours of cell `k` on the whole-seat grid, with the
    /// side they lie on.
    pub fn neighbours(&self, k: usize) -> impl Iterator<Item = (Side, usize)> + '_ {
        let (r, c) = self.grid.row_column(k);
        Side::ALL
            .into_iter()
            .filter_map(move |s| s.neighbour(&self.grid, r, c).map(|n| (s, n)))
    }

    /// The pieces of every layer (see the module docs), layer by layer,
    /// each layer's in the order of their first cell.
    pub fn pieces(&self) -> Vec<Piece> {
        let n = self.grid.n_cells();
        let mirror = |k: usize| {
            let (r, c) = self.grid.row_column(k);
            self.grid.index(r, self.grid.columns - 1 - c)
        };
        let mut out = Vec::new();
        for (l, layer) in self.layers.iter().enumerate() {
            let mut label = vec![usize::MAX; n];
            let mut sets: Vec<Vec<usize>> = Vec::new();
            for start in 0..n {
                if label[start] != usize::MAX {
                    continue;
                }
                let id = sets.len();
                let mut cells = vec![start];
                label[start] = id;
                let mut queue = VecDeque::from([start]);
                while let Some(k) = queue.pop_front() {
                    for (_, m) in self.neighbours(k) {
                        if label[m] == usize::MAX && layer.materials[m] == layer.materials[k] {
                            label[m] = id;
                            cells.push(m);
                            queue.push_back(m);
                        }
                    }
                }
                cells.sort_unstable();
                sets.push(cells);
            }
            let mut taken = vec![false; sets.len()];
            for id in 0..sets.len() {
                if taken[id] {
                    continue;
                }
                taken[id] = true;
                let mut copies = vec![sets[id].clone()];
                if self.modelled.symmetry == Symmetry::Half {
                    let twin = label[mirror(sets[id][0])];
                    if twin != id {
                        taken[twin] = true;
                        copies.push(sets[twin].clone());
                    }
                }
                out.push(Piece {
                    layer: l,
                    material: layer.materials[sets[id][0]].clone(),
                    copies,
                });
            }
        }
        out
    }
}

/// A side of a cell, seen from above (x lateral towards the seat's left, y forward).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// The back side (towards smaller y).
    Back,
    /// The side towards larger x.
    Left,
    /// The front side (towards larger y).
    Front,
    /// The side towards smaller x.
    Right,
}

impl Side {
    /// The four sides, counter-clockwise seen from above, from the back.
    pub const ALL: [Side; 4] = [Side::Back, Side::Left, Side::Front, Side::Right];

    /// The step `(Δcolumn, Δrow)` to the neighbour across this side.
    pub fn step(self) -> (i64, i64) {
        match self {
            Side::Back => (0, -1),
            Side::Left => (1, 0),
            Side::Front => (0, 1),
            Side::Right => (-1, 0),
        }
    }

    /// The cell across this side of the cell at `(row, column)` of `grid`
    /// (row-major index), or `None` at the grid's edge.
    pub fn neighbour(self, grid: &SurfaceGrid, row: usize, column: usize) -> Option<usize> {
        let (dc, dr) = self.step();
        let c = column.checked_add_signed(dc as isize)?;
        let r = row.checked_add_signed(dr as isize)?;
        (c < grid.columns && r < grid.rows).then(|| grid.index(r, c))
    }

    /// The side's end vertices `(from, to)` (grid vertex indices `(i, j)`)
    /// of the cell at `(row, column)`, directed counter-clockwise around
    /// the cell seen from above (the cell on the left of the direction).
    pub fn vertices(self, row: usize, column: usize) -> ((usize, usize), (usize, usize)) {
        let (c, r) = (column, row);
        match self {
            Side::Back => ((c, r), (c + 1, r)),
            Side::Left => ((c + 1, r), (c + 1, r + 1)),
            Side::Front => ((c + 1, r + 1), (c, r + 1)),
            Side::Right => ((c, r + 1), (c, r)),
        }
    }
}

/// The outline of a set of cells on `grid`: closed loops of grid vertices
/// `(i, j)`, counter-clockwise around the set's outer boundaries and
/// clockwise around its holes (seen from above), each vertex a corner
/// (collinear points removed). Where two cells of the set meet only at a
/// corner the loops touch there and stay separate.
pub fn outline_loops(grid: &SurfaceGrid, cells: &[usize]) -> Vec<Vec<(usize, usize)>> {
    let mut inside = vec![false; grid.n_cells()];
    for &k in cells {
        inside[k] = true;
    }
    // Boundary edges, the set on their left.
    let mut edges: Vec<((usize, usize), (usize, usize))> = Vec::new();
    for &k in cells {
        let (r, c) = grid.row_column(k);
        for s in Side::ALL {
            if !s.neighbour(grid, r, c).is_some_and(|n| inside[n]) {
                edges.push(s.vertices(r, c));
            }
        }
    }
    edges.sort_unstable();
    let mut used = vec![false; edges.len()];
    let mut loops = Vec::new();
    let direction =
        |a: (usize, usize), b: (usize, usize)| (b.0 as i64 - a.0 as i64, b.1 as i64 - a.1 as i64);
    for first in 0..edges.len() {
        if used[first] {
            continue;
        }
        used[first] = true;
        let mut points = vec![edges[first].0];
        let (mut from, mut at) = edges[first];
        while at != edges[first].0 {
            // The outgoing edges at `at`; at a corner where the set touches
            // itself take the leftmost turn, which keeps the loops apart.
            let lo = edges.partition_point(|e| e.0 < at);
            let hi = edges.partition_point(|e| e.0 <= at);
            let d_in = direction(from, at);
            let pick = (lo..hi)
                .filter(|&e| !used[e])
                .max_by_key(|&e| {
                    let d = direction(edges[e].0, edges[e].1);
                    // left turn 2, straight 1, right turn 0
                    let cross = d_in.0 * d.1 - d_in.1 * d.0;
                    cross.signum() + 1
                })
                .expect("boundary edges of a cell set form closed loops");
            used[pick] = true;
            points.push(at);
            from = at;
            at = edges[pick].1;
        }
        loops.push(corners(&points));
    }
    loops
}

/// The loop `points` without the vertices that lie on a straight line
/// between their neighbours.
fn corners(points: &[(usize, usize)]) -> Vec<(usize, usize)> {
    let n = points.len();
    (0..n)
        .filter(|&i| {
            let a = points[(i + n - 1) % n];
            let b = points[i];
            let c = points[(i + 1) % n];
            let d1 = (b.0 as i64 - a.0 as i64, b.1 as i64 - a.1 as i64);
            let d2 = (c.0 as i64 - b.0 as i64, c.1 as i64 - b.1 as i64);
            d1.0 * d2.1 - d1.1 * d2.0 != 0
        })
        .map(|i| points[i])
        .collect()
}

/// Twice the signed area of a loop of grid vertices (counter-clockwise
/// positive), in cells: `Σ (x_i y_{i+1} − x_{i+1} y_i)`.
pub fn loop_area2(points: &[(usize, usize)]) -> i64 {
    let n = points.len();
    (0..n)
        .map(|i| {
            let (a, b) = (points[i], points[(i + 1) % n]);
            a.0 as i64 * b.1 as i64 - b.0 as i64 * a.1 as i64
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(columns: usize, rows: usize) -> SurfaceGrid {
        SurfaceGrid {
            lateral_pitch_m: 0.012,
            fore_aft_pitch_m: 0.012,
            columns,
            rows,
            symmetry: Symmetry::Full,
        }
    }

    #[test]
    fn a_square_with_a_hole_has_an_outer_loop_and_a_hole() {
        let g = grid(3, 3);
        let cells: Vec<usize> = (0..9).filter(|&k| k != 4).collect();
        let loops = outline_loops(&g, &cells);
        assert_eq!(loops.len(), 2);
        let mut areas: Vec<i64> = loops.iter().map(|l| loop_area2(l)).collect();
        areas.sort();
        // The outer square 3 × 3 counter-clockwise, the hole 1 × 1 clockwise.
        assert_eq!(areas, vec![-2, 18]);
        assert!(loops.iter().all(|l| l.len() == 4));
    }

    #[test]
    fn cells_touching_at_a_corner_give_two_loops() {
        let g = grid(2, 2);
        let loops = outline_loops(&g, &[0, 3]);
        assert_eq!(loops.len(), 2);
        assert!(loops.iter().all(|l| loop_area2(l) == 2 && l.len() == 4));
    }

    #[test]
    fn an_l_shape_has_six_corners() {
        let g = grid(3, 3);
        let loops = outline_loops(&g, &[0, 1, 2, 3, 6]);
        assert_eq!(loops.len(), 1);
        assert_eq!(loops[0].len(), 6);
        assert_eq!(loop_area2(&loops[0]), 10);
    }
}
