//! A closed triangle mesh of a set of cells of one layer (docs/workshop.md):
//! the solid of a foam piece, or of the whole cushion, for STL files.
//!
//! A layer gives every cell `k` a bottom `b_k` and a top `t_k`; the solid is
//! the union of the prisms `cell_k × [b_k, t_k]` of the piece's cells, the
//! cells' steps kept as the model has them (the contour a CNC smooths).
//! The mesh has each prism's top and bottom, and a wall on each side
//! wherever the cell's interval is not covered by its neighbour's in the
//! piece:
//!
//! ```text
//! wall(k, side) = [b_k, t_k] \ [b_n, t_n]      (n the neighbour, if in the piece)
//! ```
//!
//! Walls are split at every height that a cell around their corners has,
//! so no vertex lies inside another triangle's edge. Where two diagonal
//! cells of the piece are solid at a corner over some heights and the other
//! two are not (a saddle of the stepped top, or cells meeting only at a
//! corner), the union is not a manifold: four walls meet on one vertical
//! edge. There each diagonal cell's two walls are pulled 1 µm into that
//! cell, through a point at the middle height, so the two solids touch at
//! a point only. Then every edge is shared by exactly two triangles in
//! opposite directions, every triangle is counter-clockwise seen from
//! outside (normals outward), and the enclosed volume is
//! `Σ_k A (t_k − b_k)` to within `1 µm × pitch × height` per such corner.
//! Coordinates are whole micrometres.

use super::grid::SurfaceGrid;
use super::pieces::Side;
use std::collections::HashMap;

/// A point \[µm\]: lateral from the grid's first column edge, fore-aft
/// from the back, height above the seat plate.
pub type Point = [i64; 3];

/// A triangle, counter-clockwise seen from outside.
pub type Triangle = [Point; 3];

/// The bottom and top height of every cell of a layer \[mm\], row-major.
#[derive(Debug, Clone, PartialEq)]
pub struct LayerHeights {
    /// The grid.
    pub grid: SurfaceGrid,
    /// Bottom height per cell \[mm\].
    pub bottom_mm: Vec<f64>,
    /// Top height per cell \[mm\].
    pub top_mm: Vec<f64>,
}

/// Pull of a saddle's walls into their cell \[µm\].
const PULL_UM: i64 = 1;

fn um(mm: f64) -> i64 {
    (mm * 1e3).round() as i64
}

impl LayerHeights {
    /// The closed mesh of the cells `piece` of this layer (see the module
    /// docs); pitches `(p_x, p_y)` \[mm\]. Cells of zero thickness are left out.
    pub fn mesh(&self, pitch_mm: (f64, f64), piece: &[usize]) -> Vec<Triangle> {
        let g = &self.grid;
        let (px, py) = (um(pitch_mm.0), um(pitch_mm.1));
        let span: HashMap<usize, (i64, i64)> = piece
            .iter()
            .map(|&k| (k, (um(self.bottom_mm[k]), um(self.top_mm[k]))))
            .filter(|(_, (b, t))| t > b)
            .collect();
        let cell_at = |c: i64, r: i64| -> Option<usize> {
            (c >= 0 && r >= 0 && (c as usize) < g.columns && (r as usize) < g.rows)
                .then(|| g.index(r as usize, c as usize))
        };
        let solid = |k: Option<usize>, z: i64| -> bool {
            k.and_then(|k| span.get(&k))
                .is_some_and(|&(b, t)| b < z && z < t)
        };
        // Per grid vertex: its heights, and the points of each height for
        // each cell around it (pulled at saddles).
        let mut levels: HashMap<(usize, usize), Vec<i64>> = HashMap::new();
        for (&k, &(b, t)) in &span {
            let (r, c) = g.row_column(k);
            for v in [(c, r), (c + 1, r), (c, r + 1), (c + 1, r + 1)] {
                let l = levels.entry(v).or_default();
                l.extend([b, t]);
            }
        }
        // (vertex, z, cell) -> the pulled point, for the saddle heights.
        let mut pulled: HashMap<((usize, usize), i64, usize), Point> = HashMap::new();
        for (&(i, j), l) in levels.iter_mut() {
            l.sort_unstable();
            l.dedup();
            // The cells around the vertex, counter-clockwise from the back right.
            let around = [
                cell_at(i as i64 - 1, j as i64 - 1),
                cell_at(i as i64, j as i64 - 1),
                cell_at(i as i64, j as i64),
                cell_at(i as i64 - 1, j as i64),
            ];
            let dirs = [(-1, -1), (1, -1), (1, 1), (-1, 1)];
            let base = [i as i64 * px, j as i64 * py];
            let mut added = Vec::new();
            // Which diagonal pair is alone between levels w[0] and w[1].
            let pair_between = |lo: i64, hi: i64| -> Option<usize> {
                let z = lo + (hi - lo) / 2;
                let q: Vec<bool> = around.iter().map(|&k| solid(k, z)).collect();
                match (q[0], q[1], q[2], q[3]) {
                    (true, false, true, false) => Some(0),
                    (false, true, false, true) => Some(1),
                    _ => None,
                }
            };
            let segments: Vec<(i64, i64, Option<usize>)> = l
                .windows(2)
                .map(|w| (w[0], w[1], pair_between(w[0], w[1])))
                .collect();
            for (n, &(lo, hi, pair)) in segments.iter().enumerate() {
                let Some(p) = pair else { continue };
                let mid = lo + (hi - lo) / 2;
                added.push(mid);
                let mut heights = vec![mid];
                // The segment's ends are pulled too when the same pair
                // holds on the other side of them.
                if n > 0 && segments[n - 1].2 == Some(p) {
                    heights.push(lo);
                }
                for z in heights {
                    for q in [p, p + 2] {
                        if let Some(k) = around[q] {
                            let d = dirs[q];
                            pulled.insert(
                                ((i, j), z, k),
                                [base[0] + d.0 * PULL_UM, base[1] + d.1 * PULL_UM, z],
                            );
                        }
                    }
                }
            }
            l.extend(added);
            l.sort_unstable();
            l.dedup();
        }
        let point = |v: (usize, usize), z: i64, k: usize| -> Point {
            pulled
                .get(&(v, z, k))
                .copied()
                .unwrap_or([v.0 as i64 * px, v.1 as i64 * py, z])
        };
        let mut out = Vec::with_capacity(12 * span.len());
        let mut cells: Vec<(&usize, &(i64, i64))> = span.iter().collect();
        cells.sort_unstable();
        for (&k, &(z0, t)) in cells {
            let (r, c) = g.row_column(k);
            let (a, b, cc, d) = ((c, r), (c + 1, r), (c + 1, r + 1), (c, r + 1));
            let p = |v, z| point(v, z, k);
            out.push([p(a, t), p(b, t), p(cc, t)]);
            out.push([p(a, t), p(cc, t), p(d, t)]);
            out.push([p(a, z0), p(cc, z0), p(b, z0)]);
            out.push([p(a, z0), p(d, z0), p(cc, z0)]);
            for s in Side::ALL {
                let other = s.neighbour(g, r, c).and_then(|n| span.get(&n));
                let mut spans = Vec::with_capacity(2);
                match other {
                    None => spans.push((z0, t)),
                    Some(&(nb, nt)) => {
                        if nb > z0 {
                            spans.push((z0, t.min(nb)));
                        }
                        if nt < t {
                            spans.push((z0.max(nt), t));
                        }
                    }
                }
                // Seen from outside, the side's start vertex is on the left.
                let (left, right) = s.vertices(r, c);
                for (lo, hi) in spans {
                    let chain = |v: (usize, usize)| -> Vec<Point> {
                        levels[&v]
                            .iter()
                            .filter(|&&z| z >= lo && z <= hi)
                            .map(|&z| point(v, z, k))
                            .collect()
                    };
                    zipper(&chain(left), &chain(right), &mut out);
                }
            }
        }
        out
    }
}

/// Triangulates the strip between the point chains `l` and `r` (both
/// ascending in height, `l` on the left seen from outside),
/// counter-clockwise seen from outside; every triangle has points on both
/// chains.
fn zipper(l: &[Point], r: &[Point], out: &mut Vec<Triangle>) {
    let (mut i, mut j) = (0, 0);
    while i + 1 < l.len() || j + 1 < r.len() {
        let up_right = i + 1 >= l.len() || (j + 1 < r.len() && r[j + 1][2] <= l[i + 1][2]);
        if up_right {
            out.push([l[i], r[j], r[j + 1]]);
            j += 1;
        } else {
            out.push([l[i], r[j], l[i + 1]]);
            i += 1;
        }
    }
}

/// The volume enclosed by a closed, outward mesh \[mm³\]: `Σ p0 · (p1 × p2) / 6`.
pub fn mesh_volume_mm3(mesh: &[Triangle]) -> f64 {
    let six: i128 = mesh
        .iter()
        .map(|[a, b, c]| {
            let (a, b, c) = (a.map(i128::from), b.map(i128::from), c.map(i128::from));
            a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
                + a[2] * (b[0] * c[1] - b[1] * c[0])
        })
        .sum();
    six as f64 / 6.0 / 1e9
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::surface::grid::Symmetry;

    fn grid(columns: usize, rows: usize) -> SurfaceGrid {
        SurfaceGrid {
            lateral_pitch_m: 0.012,
            fore_aft_pitch_m: 0.010,
            columns,
            rows,
            symmetry: Symmetry::Full,
        }
    }

    /// Every directed edge is matched by exactly one edge in the opposite
    /// direction, and no directed edge appears twice; no triangle is degenerate.
    pub(crate) fn assert_closed(mesh: &[Triangle]) {
        let mut count: HashMap<(Point, Point), i32> = HashMap::new();
        for t in mesh {
            assert!(
                t[0] != t[1] && t[1] != t[2] && t[0] != t[2],
                "degenerate {t:?}"
            );
            for e in 0..3 {
                *count.entry((t[e], t[(e + 1) % 3])).or_default() += 1;
            }
        }
        for (&(a, b), &n) in &count {
            assert_eq!(n, 1, "edge {a:?}→{b:?} used {n} times");
            assert_eq!(count.get(&(b, a)), Some(&1), "edge {a:?}→{b:?} unmatched");
        }
    }

    fn model_volume(h: &LayerHeights, piece: &[usize]) -> f64 {
        piece
            .iter()
            .map(|&k| 120.0 * (h.top_mm[k] - h.bottom_mm[k]))
            .sum()
    }

    #[test]
    fn a_box_is_closed_with_its_volume() {
        let h = LayerHeights {
            grid: grid(1, 1),
            bottom_mm: vec![0.0],
            top_mm: vec![40.0],
        };
        let mesh = h.mesh((12.0, 10.0), &[0]);
        assert_eq!(mesh.len(), 12);
        assert_closed(&mesh);
        assert_eq!(mesh_volume_mm3(&mesh), 4800.0);
    }

    #[test]
    fn stepped_pieces_with_saddles_and_cliffs_are_closed_with_their_model_volume() {
        // 6 × 5 cells: tops varying cell to cell (saddles at many corners),
        // a 170 mm cliff, a stepped bottom; a piece with a hole, cells
        // meeting only at a corner, and the rest of the layer.
        let g = grid(6, 5);
        let bottom: Vec<f64> = (0..30)
            .map(|k| [0.0, 3.0, 0.0, 5.0, 1.0, 0.0][k % 6])
            .collect();
        let top: Vec<f64> = (0..30)
            .map(|k| {
                if k % 6 == 5 {
                    215.0
                } else {
                    40.0 + ((k * 7) % 5) as f64 + 0.25 * k as f64
                }
            })
            .collect();
        let h = LayerHeights {
            grid: g,
            bottom_mm: bottom,
            top_mm: top,
        };
        let ring: Vec<usize> = vec![0, 1, 2, 6, 8, 12, 13, 14, 21];
        let rest: Vec<usize> = (0..30).filter(|k| !ring.contains(k)).collect();
        let all: Vec<usize> = (0..30).collect();
        for piece in [&ring, &rest, &all] {
            let mesh = h.mesh((12.0, 10.0), piece);
            assert_closed(&mesh);
            let (v, want) = (mesh_volume_mm3(&mesh), model_volume(&h, piece));
            // Each saddle's pull takes at most 1 µm × pitch × height per wall:
            // 4 walls × 0.001 × 12 × 215 mm³ ≈ 10 mm³ per corner, 30 corners at most.
            assert!(v <= want && want - v < 30.0 * 10.32, "{v} vs {want}");
            assert!((v - want).abs() < 1e-4 * want, "{v} vs {want}");
        }
    }
}
