//! A body underside described by a few dimensions, sampled on any grid: the
//! reference occupant surface and the occupants scaled from it
//! (docs/surface.md §3 gives every value and its source).
//!
//! With `x` the lateral distance from the mid-sagittal plane and `y` the
//! fore-aft distance from the back of the seat, two surfaces are sampled per
//! cell and the lower one is kept (a cell whose centre neither covers is
//! outside the body):
//!
//! ```text
//! buttocks  (|x| ≤ b/2, y ≤ l):
//!   D⁰_b = D⁰_s(x) + max(0, |y − y_IT| − d/2)² / (2ρ),   T⁰_b = T⁰_s(x),   f0_b = F0_s(x)/A_s
//! thighs    (y_t ≤ y ≤ l, |u| ≤ 1, u = (|x| − x_t)/w_t):
//!   D⁰_t = d_t + h u²,                                     T⁰_t,             f0_t
//! ```
//!
//! `y_t ≥ y_IT + d/2` is where the thighs begin (forward of the band).
//! `D⁰_s, T⁰_s, F0_s` are the strip's section (13 columns of pitch `p_s` and
//! depth `d`, area `A_s = p_s d`), averaged over the cell's lateral extent
//! as a piecewise-constant profile; beyond the strip's last column `T⁰` and
//! `F0` keep their edge values and `D⁰` keeps rising by its edge step per
//! column. Inside the band `|y − y_IT| ≤ d/2` the buttock surface is the
//! strip itself, so a grid whose columns are the strip's and whose rows
//! divide the band reproduces the strip's `T⁰, D⁰` and `F0/A` exactly.

use super::grid::SurfaceGrid;
use super::occupant::{OccupantSurface, SurfaceError};
use crate::occupant::{Occupant, TissueColumn};

/// The body underside (see the module docs). Lengths in m, `f0` in Pa.
#[derive(Debug, Clone, PartialEq)]
pub struct SurfaceShape {
    /// Name shown in reports.
    pub name: String,
    /// The strip under the tuberosities: the body parameters and the section
    /// `T⁰_s, D⁰_s, F0_s` per strip column.
    pub strip: Occupant,
    /// Share `f_load` of the seated mass the seat pan carries (1).
    pub load_fraction: f64,
    /// Fore-aft position `y_IT` of the tuberosities from the back of the seat \[m\].
    pub tuberosity_from_back_m: f64,
    /// Half breadth `b/2` of the buttocks and thighs (half the sitting hip breadth) \[m\].
    pub half_breadth_m: f64,
    /// Fore-aft length `l` of the body from the back of the seat (buttock–popliteal length) \[m\].
    pub length_m: f64,
    /// Fore-aft radius `ρ` of the buttock underside outside the strip's band \[m\].
    pub buttock_radius_m: f64,
    /// Lateral position `x_t` of each thigh's axis from the mid-sagittal plane \[m\].
    pub thigh_axis_m: f64,
    /// Half width `w_t` of each thigh's underside \[m\].
    pub thigh_half_width_m: f64,
    /// Clearance `d_t` of the thigh underside on its axis \[m\].
    pub thigh_clearance_m: f64,
    /// Rise `h` of the thigh underside from its axis to its edges \[m\].
    pub thigh_rise_m: f64,
    /// Unloaded tissue thickness `T⁰_t` under the thighs \[m\].
    pub thigh_thickness_m: f64,
    /// Tissue-law scale per area `f0_t` under the thighs \[Pa\].
    pub thigh_f0_pa: f64,
    /// Fore-aft position `y_t` from which the thigh surface exists and cells
    /// count as thigh in the load shares \[m\] (at or forward of the band's front edge).
    pub thigh_from_m: f64,
}

/// The piecewise-constant lateral section of the strip, continued beyond its
/// last column (see the module docs).
struct Section<'a> {
    values: &'a [f64],
    pitch_m: f64,
    edge_step: f64,
}

impl Section<'_> {
    fn bin(&self, k: usize) -> f64 {
        let n = self.values.len();
        if k < n {
            self.values[k]
        } else {
            self.values[n - 1] + (k + 1 - n) as f64 * self.edge_step
        }
    }
    /// `∫_0^x v(u) du` for `x ≥ 0`.
    fn integral(&self, x: f64) -> f64 {
        let whole = (x / self.pitch_m).floor() as usize;
        let mut s = 0.0;
        for k in 0..whole {
            s += self.bin(k);
        }
        s * self.pitch_m + self.bin(whole) * (x - whole as f64 * self.pitch_m)
    }
    /// Mean of `v(|x|)` over `[a, b]` (`a < b`, either sign).
    fn mean(&self, a: f64, b: f64) -> f64 {
        // A cell that is exactly one bin takes the bin's value (bit for bit).
        let k = (a / self.pitch_m).round();
        if a >= 0.0 && (a - k * self.pitch_m).abs() < 1e-12 && (b - a - self.pitch_m).abs() < 1e-12
        {
            return self.bin(k as usize);
        }
        let signed = |x: f64| {
            if x >= 0.0 {
                self.integral(x)
            } else {
                -self.integral(-x)
            }
        };
        (signed(b) - signed(a)) / (b - a)
    }
}

impl SurfaceShape {
    fn section<'a>(&self, values: &'a [f64], continue_slope: bool) -> Section<'a> {
        let n = values.len();
        let edge_step = if continue_slope && n >= 2 {
            values[n - 1] - values[n - 2]
        } else {
            0.0
        };
        Section {
            values,
            pitch_m: self.strip.column_pitch_m,
            edge_step,
        }
    }

    /// The tissue of the body over one cell, or `None` outside the body.
    pub fn cell(&self, grid: &SurfaceGrid, row: usize, column: usize) -> Option<TissueColumn> {
        let area = grid.cell_area_m2();
        let (a, b) = grid.lateral_extent_m(column);
        let x = grid.lateral_centre_m(column).abs();
        let y = grid.fore_aft_centre_m(row);
        if x > self.half_breadth_m || y > self.length_m {
            return None;
        }
        let t: Vec<f64> = self.strip.columns.iter().map(|c| c.thickness_m).collect();
        let d: Vec<f64> = self.strip.columns.iter().map(|c| c.clearance_m).collect();
        let f: Vec<f64> = self.strip.columns.iter().map(|c| c.f0_n).collect();
        let band = 0.5 * self.strip.column_depth_m;
        let off = ((y - self.tuberosity_from_back_m).abs() - band).max(0.0);
        let rise = off * off / (2.0 * self.buttock_radius_m);
        let f0_per_area = self.section(&f, false).mean(a, b) / self.strip.column_area_m2();
        let buttock = TissueColumn {
            thickness_m: self.section(&t, false).mean(a, b),
            clearance_m: self.section(&d, true).mean(a, b) + rise,
            f0_n: f0_per_area * area,
        };
        let u = (x - self.thigh_axis_m) / self.thigh_half_width_m;
        if y >= self.thigh_from_m && u.abs() <= 1.0 {
            let thigh = TissueColumn {
                thickness_m: self.thigh_thickness_m,
                clearance_m: self.thigh_clearance_m + self.thigh_rise_m * u * u,
                f0_n: self.thigh_f0_pa * area,
            };
            if thigh.clearance_m < buttock.clearance_m {
                return Some(thigh);
            }
        }
        Some(buttock)
    }

    /// The occupant surface on `grid`.
    pub fn on(&self, grid: SurfaceGrid) -> Result<OccupantSurface, SurfaceError> {
        let cells: Vec<Option<TissueColumn>> = (0..grid.n_cells())
            .map(|k| {
                let (r, c) = grid.row_column(k);
                self.cell(&grid, r, c)
            })
            .collect();
        OccupantSurface::from_cells(
            &self.name,
            &self.strip,
            self.load_fraction,
            grid,
            &cells,
            self.thigh_from_m,
            self.tuberosity_from_back_m,
        )
    }
}

/// Depth of the paper's strip through the tuberosities \[m\] (48 mm): the
/// band whose share of the load the reference surface is calibrated on.
pub const STRIP_DEPTH_M: f64 = 0.048;

impl SurfaceShape {
    /// The share of the load that the band of the strip's depth through the
    /// tuberosities carries on the stiff seat, sampled on `grid`.
    pub fn stiff_seat_band_share(
        &self,
        grid: SurfaceGrid,
    ) -> Result<f64, super::system::SurfaceSystemError> {
        let surface = self.on(grid)?;
        let stiff = super::SurfaceDesign {
            grid,
            design: crate::cushion::Design::stiff(),
        };
        let sys = super::system::surface_system(
            &surface,
            &stiff,
            &crate::materials::MaterialLibrary::new(),
        )?;
        let st = crate::contact::statics::solve_static(&sys)
            .map_err(super::system::SurfaceSystemError::Contact)?;
        Ok(super::system::strip_band_share(
            &surface,
            &st.column_forces_n,
            STRIP_DEPTH_M,
        ))
    }

    /// The thigh clearance `d_t` \[m\] in `[lo, hi]` at which the band carries
    /// `target` of the load on the stiff seat (bisection to 1 µm; the share
    /// rises with `d_t`, the thighs carrying less). `None` when `target` is
    /// not bracketed.
    pub fn calibrate_thigh_clearance(
        &self,
        grid: SurfaceGrid,
        target: f64,
        lo: f64,
        hi: f64,
    ) -> Result<Option<f64>, super::system::SurfaceSystemError> {
        let share = |d: f64| {
            let s = SurfaceShape {
                thigh_clearance_m: d,
                ..self.clone()
            };
            s.stiff_seat_band_share(grid)
        };
        let (mut a, mut b) = (lo, hi);
        let (fa, fb) = (share(a)? - target, share(b)? - target);
        if fa * fb > 0.0 {
            return Ok(None);
        }
        while b - a > 1e-6 {
            let m = 0.5 * (a + b);
            if (share(m)? - target) * fa > 0.0 {
                a = m;
            } else {
                b = m;
            }
        }
        Ok(Some(0.5 * (a + b)))
    }
}
