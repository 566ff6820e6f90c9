//! STL solids of a surface design (binary STL, millimetres, `stl_io`):
//! each copy of each foam piece, and the whole cushion, as the closed,
//! outward meshes of [`crate::surface::solid`]. Coordinates: x lateral
//! from the centre line (negative to the occupant's right), y fore-aft
//! from the back of the seat, z height above the seat plate.

use crate::surface::pieces::{Piece, SeatLayout};
use crate::surface::solid::{LayerHeights, Triangle};

/// One STL file: its name and its bytes.
#[derive(Debug, Clone, PartialEq)]
pub struct StlFile {
    /// File name, e.g. `layer1-piece02-MAT2-right.stl`.
    pub name: String,
    /// Binary STL.
    pub bytes: Vec<u8>,
    /// Enclosed volume of the mesh \[cm³\].
    pub volume_cm3: f64,
}

/// `s` with every character but ASCII letters, digits, `-`, `_` and `.` replaced by `_`.
fn file_safe(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "-_.".contains(c) {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// The binary STL of `mesh` (points in mm from the grid's first column
/// edge, in µm), in mm with x from the centre line.
fn stl_bytes(layout: &SeatLayout, mesh: &[Triangle]) -> Vec<u8> {
    let x0 = layout.vertex_x_mm(0);
    let tris: Vec<stl_io::Triangle> = mesh
        .iter()
        .map(|t| {
            let p = t.map(|p| {
                [
                    (p[0] as f64 / 1e3 + x0) as f32,
                    (p[1] as f64 / 1e3) as f32,
                    (p[2] as f64 / 1e3) as f32,
                ]
            });
            let u = [p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]];
            let v = [p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]];
            let n = [
                u[1] * v[2] - u[2] * v[1],
                u[2] * v[0] - u[0] * v[2],
                u[0] * v[1] - u[1] * v[0],
            ];
            let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2])
                .sqrt()
                .max(f32::MIN_POSITIVE);
            stl_io::Triangle {
                normal: stl_io::Normal::new(n.map(|c| c / len)),
                vertices: p.map(stl_io::Vertex::new),
            }
        })
        .collect();
    let mut out = Vec::with_capacity(84 + 50 * tris.len());
    stl_io::write_stl(&mut out, tris.iter()).expect("writing to memory cannot fail");
    out
}

/// Every copy of every piece as an STL file (`layerL-pieceNN-MATERIAL.stl`,
/// with `-right`/`-left` for the copies of a mirrored pair), then the
/// whole cushion (`cushion.stl`): every cell from the plate to the top.
pub fn surface_stl_files(layout: &SeatLayout, pieces: &[Piece]) -> Vec<StlFile> {
    let mut out = Vec::new();
    let mut number = vec![0usize; layout.layers.len()];
    for p in pieces {
        number[p.layer] += 1;
        let heights = &layout.layers[p.layer].heights;
        for (i, copy) in p.copies.iter().enumerate() {
            let mesh = heights.mesh(layout.pitch_mm, copy);
            let side = match (p.copies.len(), i) {
                (1, _) => "",
                (_, 0) => "-right",
                _ => "-left",
            };
            out.push(StlFile {
                name: format!(
                    "layer{}-piece{:02}-{}{side}.stl",
                    p.layer + 1,
                    number[p.layer],
                    file_safe(&p.material)
                ),
                bytes: stl_bytes(layout, &mesh),
                volume_cm3: crate::surface::solid::mesh_volume_mm3(&mesh) / 1e3,
            });
        }
    }
    if let (Some(top), Some(bottom)) = (layout.layers.first(), layout.layers.last()) {
        let whole = LayerHeights {
            grid: layout.grid,
            bottom_mm: bottom.heights.bottom_mm.clone(),
            top_mm: top.heights.top_mm.clone(),
        };
        let all: Vec<usize> = (0..layout.grid.n_cells()).collect();
        let mesh = whole.mesh(layout.pitch_mm, &all);
        out.push(StlFile {
            name: "cushion.stl".into(),
            bytes: stl_bytes(layout, &mesh),
            volume_cm3: crate::surface::solid::mesh_volume_mm3(&mesh) / 1e3,
        });
    }
    out
}
