//! The rectangular grid of cells over the seat pan (docs/surface.md §1).
//!
//! Cells are numbered row-major: row `r` (0-based, from the back of the seat
//! forward) and column `c` (0-based). On a half seat, column 0 lies against
//! the mid-sagittal plane and columns count outward, as in the strip; the
//! model's cells stand for both halves. On a full seat, column 0 is at the
//! occupant's right and the grid is centred on the mid-sagittal plane.
//!
//! ```text
//! half:  x_c = (c + ½) p_x            (lateral, from the centre line)   [m]
//! full:  x_c = (c + ½) p_x − W/2,     W = n_x p_x                       [m]
//!        y_r = (r + ½) p_y            (fore-aft, from the back)         [m]
//!        A   = p_x p_y                (cell area)                       [m²]
//! ```

use serde::{Deserialize, Serialize};

/// Whether the grid models half of the seat, mirrored about the mid-sagittal
/// plane, or the whole seat.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Symmetry {
    /// One half, mirrored: column 0 lies against the centre line (default).
    #[default]
    Half,
    /// The whole seat, centred on the mid-sagittal plane; nothing is mirrored.
    Full,
}

impl Symmetry {
    /// `"half"` or `"full"`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Symmetry::Half => "half",
            Symmetry::Full => "full",
        }
    }
    /// How many physical cells one modelled cell stands for: 2 on a half seat, 1 on a full one.
    pub fn mirror_factor(&self) -> f64 {
        match self {
            Symmetry::Half => 2.0,
            Symmetry::Full => 1.0,
        }
    }
}

/// A rectangular grid of cells (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SurfaceGrid {
    /// Lateral pitch `p_x` \[m\].
    pub lateral_pitch_m: f64,
    /// Fore-aft pitch `p_y` \[m\].
    pub fore_aft_pitch_m: f64,
    /// Number of columns `n_x` (lateral).
    pub columns: usize,
    /// Number of rows `n_y` (fore-aft, from the back).
    pub rows: usize,
    /// Half seat (mirrored) or full seat.
    pub symmetry: Symmetry,
}

impl SurfaceGrid {
    /// Number of cells `n_x n_y`.
    pub fn n_cells(&self) -> usize {
        self.rows * self.columns
    }
    /// Row-major index of the cell at `row`, `column` (both 0-based).
    pub fn index(&self, row: usize, column: usize) -> usize {
        row * self.columns + column
    }
    /// `(row, column)` (0-based) of the cell with row-major index `cell`.
    pub fn row_column(&self, cell: usize) -> (usize, usize) {
        (cell / self.columns, cell % self.columns)
    }
    /// Cell area `A = p_x p_y` \[m²\].
    pub fn cell_area_m2(&self) -> f64 {
        self.lateral_pitch_m * self.fore_aft_pitch_m
    }
    /// Lateral centre `x_c` of `column` \[m\]: from the centre line outward on
    /// a half seat, signed (negative to the right) on a full seat.
    pub fn lateral_centre_m(&self, column: usize) -> f64 {
        let x = (column as f64 + 0.5) * self.lateral_pitch_m;
        match self.symmetry {
            Symmetry::Half => x,
            Symmetry::Full => x - 0.5 * self.columns as f64 * self.lateral_pitch_m,
        }
    }
    /// Lateral extent `[x_c − p_x/2, x_c + p_x/2]` of `column` \[m\].
    pub fn lateral_extent_m(&self, column: usize) -> (f64, f64) {
        let x = self.lateral_centre_m(column);
        (
            x - 0.5 * self.lateral_pitch_m,
            x + 0.5 * self.lateral_pitch_m,
        )
    }
    /// Fore-aft centre `y_r` of `row` from the back of the seat \[m\].
    pub fn fore_aft_centre_m(&self, row: usize) -> f64 {
        (row as f64 + 0.5) * self.fore_aft_pitch_m
    }
    /// Width of the whole seat pan \[m\]: `2 n_x p_x` on a half seat, `n_x p_x` on a full one.
    pub fn seat_width_m(&self) -> f64 {
        self.columns as f64 * self.lateral_pitch_m * self.symmetry.mirror_factor()
    }
    /// Depth of the seat pan `n_y p_y` \[m\].
    pub fn seat_depth_m(&self) -> f64 {
        self.rows as f64 * self.fore_aft_pitch_m
    }
    /// The whole-seat grid a half grid is mirrored to (itself for a full grid).
    pub fn mirrored(&self) -> SurfaceGrid {
        match self.symmetry {
            Symmetry::Half => SurfaceGrid {
                columns: 2 * self.columns,
                symmetry: Symmetry::Full,
                ..*self
            },
            Symmetry::Full => *self,
        }
    }
    /// For each cell of [`SurfaceGrid::mirrored`], the modelled cell it shows
    /// (row-major indices): on a half seat, full column `n_x − 1 − c` and
    /// `n_x + c` both show half column `c`.
    pub fn mirror_map(&self) -> Vec<usize> {
        let full = self.mirrored();
        (0..full.n_cells())
            .map(|k| {
                let (r, c) = full.row_column(k);
                let c = match self.symmetry {
                    Symmetry::Half if c < self.columns => self.columns - 1 - c,
                    Symmetry::Half => c - self.columns,
                    Symmetry::Full => c,
                };
                self.index(r, c)
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn half() -> SurfaceGrid {
        SurfaceGrid {
            lateral_pitch_m: 0.012,
            fore_aft_pitch_m: 0.024,
            columns: 3,
            rows: 2,
            symmetry: Symmetry::Half,
        }
    }

    #[test]
    fn centres_follow_the_numbering() {
        let g = half();
        assert!((g.lateral_centre_m(0) - 0.006).abs() < 1e-15);
        assert!((g.fore_aft_centre_m(1) - 0.036).abs() < 1e-15);
        assert_eq!(g.row_column(g.index(1, 2)), (1, 2));
        let f = g.mirrored();
        assert_eq!(f.columns, 6);
        // The full grid is centred: columns 2 and 3 straddle the centre line.
        assert!((f.lateral_centre_m(2) + 0.006).abs() < 1e-15);
        assert!((f.lateral_centre_m(3) - 0.006).abs() < 1e-15);
        assert!((g.seat_width_m() - f.seat_width_m()).abs() < 1e-15);
    }

    #[test]
    fn the_mirror_shows_each_half_cell_twice() {
        let g = half();
        let m = g.mirror_map();
        assert_eq!(m, vec![2, 1, 0, 0, 1, 2, 5, 4, 3, 3, 4, 5]);
    }
}
