//! Pressure-map measures of a whole seat, as a pressure mat reports them
//! (definitions and sources in docs/surface.md §5).
//!
//! The map is a full grid (both halves) of cells of area `A`, pressure `p_k`.
//! With `L = {k : p_k ≥ 5 mmHg}` the cells in contact:
//!
//! ```text
//! peak pressure            P_max = max_k p_k                                  [mmHg]
//! peak pressure index      PPI = max over windows W ∋ k_max of mean_{k∈W} p_k [mmHg]
//!                          (W: n_x × n_y cells, n_x/n_y within 1/2–2, area closest to 9.5 cm²)
//! mean pressure            P_mean = mean_{k∈L} p_k                            [mmHg]
//! contact area             A_c = |L| A                                        [cm²]
//! coefficient of variation CV = std_{k∈L} p / P_mean                           [-]
//! dispersion index         DI = Σ_{k∈IT_r ∪ IT_l} p_k / Σ_k p_k                [-]
//! centre of pressure       (Σ p_k x_k, Σ p_k y_k) / Σ p_k                       [mm]
//! load                     W_map = Σ_k p_k A;  thigh share Σ_{y_k ≥ y_t} p_k A / W_map
//! ```
//!
//! The tuberosity regions `IT_r`, `IT_l` are the two peak regions: on each
//! side of the centre line, the highest cell behind the thigh boundary
//! `y_t`, with the cells within 24 mm of it (rounded to whole cells) in both
//! directions. The PPI window follows Sprigle et al. (2003), who average the
//! peak over 9–10 cm² of sensels around it.

use crate::contact::statics::PA_PER_MMHG;
use crate::surface::grid::{SurfaceGrid, Symmetry};
use serde::{Deserialize, Serialize};

/// Pressure at or above which a cell counts as in contact \[mmHg\].
pub const CONTACT_THRESHOLD_MMHG: f64 = 5.0;

/// Target area of the peak-pressure-index window \[m²\] (9.5 cm²).
pub const PPI_AREA_M2: f64 = 9.5e-4;

/// Half size of a tuberosity region in each direction \[m\] (24 mm).
pub const IT_REGION_HALF_SIZE_M: f64 = 0.024;

/// A whole-seat pressure map: a full grid and a pressure per cell.
#[derive(Debug, Clone, PartialEq)]
pub struct PressureMap {
    /// The cells (a full grid: both halves).
    pub grid: SurfaceGrid,
    /// Pressure per cell, row-major \[kPa\].
    pub pressures_kpa: Vec<f64>,
}

/// Why a map has no measures.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MapError {
    /// No cell reaches the contact threshold.
    #[error("no cell reaches {CONTACT_THRESHOLD_MMHG} mmHg: the map's measures are undefined")]
    NoContact,
    /// A pressure is negative or not finite, or the grid does not match the values.
    #[error("pressure map: {0}")]
    Bad(String),
}

/// One tuberosity region.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TuberosityRegion {
    /// Lateral position of the region's peak cell from the centre line \[mm\] (negative: right).
    pub lateral_mm: f64,
    /// Fore-aft position of the peak cell from the back of the seat \[mm\].
    pub fore_aft_mm: f64,
    /// Pressure of the peak cell \[mmHg\].
    pub peak_mmhg: f64,
    /// Row and column (1-based, of the full map) of the peak cell.
    pub cell: [usize; 2],
}

/// The measures of a map (see the module docs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MapMeasures {
    /// Peak pressure \[mmHg\].
    pub peak_pressure_mmhg: f64,
    /// Peak pressure index \[mmHg\].
    pub peak_pressure_index_mmhg: f64,
    /// Area of the PPI window \[cm²\].
    pub ppi_window_cm2: f64,
    /// Mean pressure over the cells in contact \[mmHg\].
    pub mean_pressure_mmhg: f64,
    /// Contact area \[cm²\].
    pub contact_area_cm2: f64,
    /// Cells in contact.
    pub contact_cells: usize,
    /// Coefficient of variation over the cells in contact.
    pub cv: f64,
    /// Dispersion index: share of the summed pressure in the two tuberosity regions.
    pub dispersion_index: f64,
    /// Centre of pressure, lateral from the centre line \[mm\].
    pub cop_lateral_mm: f64,
    /// Centre of pressure, fore-aft from the back of the seat \[mm\].
    pub cop_fore_aft_mm: f64,
    /// Load on the map `Σ p A` \[N\].
    pub load_n: f64,
    /// Share of the load on the thighs.
    pub thigh_load_share: f64,
    /// Share of the load on the buttocks (`1 −` the thigh share).
    pub buttock_load_share: f64,
    /// The right and left tuberosity regions.
    pub tuberosities: Vec<TuberosityRegion>,
}

impl PressureMap {
    /// The whole-seat map of per-cell pressures `pressures_kpa` on `grid`,
    /// mirrored when `grid` is a half seat.
    pub fn mirrored(grid: &SurfaceGrid, pressures_kpa: &[f64]) -> PressureMap {
        let map = grid.mirror_map();
        PressureMap {
            grid: grid.mirrored(),
            pressures_kpa: map.iter().map(|&k| pressures_kpa[k]).collect(),
        }
    }

    /// Pressure of cell `k` \[mmHg\].
    pub fn mmhg(&self, k: usize) -> f64 {
        self.pressures_kpa[k] * 1e3 / PA_PER_MMHG
    }

    /// The measures, with cells at or forward of `thigh_from_m` from the back
    /// counted as thigh.
    pub fn measures(&self, thigh_from_m: f64) -> Result<MapMeasures, MapError> {
        let g = &self.grid;
        if g.symmetry != Symmetry::Full || self.pressures_kpa.len() != g.n_cells() {
            return Err(MapError::Bad(format!(
                "{} values for a {} grid of {} cells",
                self.pressures_kpa.len(),
                g.symmetry.as_str(),
                g.n_cells()
            )));
        }
        if let Some(k) = self
            .pressures_kpa
            .iter()
            .position(|p| !(p.is_finite() && *p >= 0.0))
        {
            let (r, c) = g.row_column(k);
            return Err(MapError::Bad(format!(
                "cell (row {}, column {}): pressure {} kPa must be non-negative and finite",
                r + 1,
                c + 1,
                self.pressures_kpa[k]
            )));
        }
        let p: Vec<f64> = (0..g.n_cells()).map(|k| self.mmhg(k)).collect();
        let loaded: Vec<usize> = (0..p.len())
            .filter(|&k| p[k] >= CONTACT_THRESHOLD_MMHG)
            .collect();
        if loaded.is_empty() {
            return Err(MapError::NoContact);
        }
        let n = loaded.len() as f64;
        let mean = loaded.iter().map(|&k| p[k]).sum::<f64>() / n;
        let var = loaded.iter().map(|&k| (p[k] - mean).powi(2)).sum::<f64>() / n;
        let k_max = argmax(&p, 0..p.len());
        let (ppi, window) = self.ppi(&p, k_max);
        let area_cm2 = g.cell_area_m2() * 1e4;
        let total: f64 = p.iter().sum();
        let (mut sx, mut sy, mut thigh) = (0.0, 0.0, 0.0);
        for (k, &pk) in p.iter().enumerate() {
            let (r, c) = g.row_column(k);
            sx += pk * g.lateral_centre_m(c);
            sy += pk * g.fore_aft_centre_m(r);
            if g.fore_aft_centre_m(r) >= thigh_from_m {
                thigh += pk;
            }
        }
        // Tuberosity regions: the peak cell behind the thighs on each side.
        let half = g.columns / 2;
        let behind = |k: &usize| g.fore_aft_centre_m(g.row_column(*k).0) < thigh_from_m;
        let mut in_region = vec![false; p.len()];
        let mut tuberosities = Vec::new();
        for side in [0..half, half..g.columns] {
            let cells: Vec<usize> = (0..p.len())
                .filter(|k| side.contains(&g.row_column(*k).1) && behind(k))
                .collect();
            if cells.is_empty() {
                continue;
            }
            let k = argmax(&p, cells.into_iter());
            let (r, c) = g.row_column(k);
            let hr = (IT_REGION_HALF_SIZE_M / g.fore_aft_pitch_m).round() as usize;
            let hc = (IT_REGION_HALF_SIZE_M / g.lateral_pitch_m).round() as usize;
            for rr in r.saturating_sub(hr)..=(r + hr).min(g.rows - 1) {
                for cc in c.saturating_sub(hc)..=(c + hc).min(g.columns - 1) {
                    in_region[g.index(rr, cc)] = true;
                }
            }
            tuberosities.push(TuberosityRegion {
                lateral_mm: g.lateral_centre_m(c) * 1e3,
                fore_aft_mm: g.fore_aft_centre_m(r) * 1e3,
                peak_mmhg: p[k],
                cell: [r + 1, c + 1],
            });
        }
        let it: f64 = (0..p.len()).filter(|&k| in_region[k]).map(|k| p[k]).sum();
        let mmhg_to_pa = PA_PER_MMHG;
        Ok(MapMeasures {
            peak_pressure_mmhg: p[k_max],
            peak_pressure_index_mmhg: ppi,
            ppi_window_cm2: window * 1e4,
            mean_pressure_mmhg: mean,
            contact_area_cm2: n * area_cm2,
            contact_cells: loaded.len(),
            cv: var.sqrt() / mean,
            dispersion_index: it / total,
            cop_lateral_mm: sx / total * 1e3,
            cop_fore_aft_mm: sy / total * 1e3,
            load_n: total * mmhg_to_pa * g.cell_area_m2(),
            thigh_load_share: thigh / total,
            buttock_load_share: 1.0 - thigh / total,
            tuberosities,
        })
    }

    /// The peak pressure index \[mmHg\] and its window's area \[m²\]: the
    /// highest mean over the windows of the shape closest to
    /// [`PPI_AREA_M2`] among those no more than twice as long as wide (both
    /// orientations) that contain the peak cell.
    fn ppi(&self, p: &[f64], k_max: usize) -> (f64, f64) {
        let g = &self.grid;
        let a = g.cell_area_m2();
        let mut shapes: Vec<(usize, usize)> = Vec::new();
        let mut best = f64::INFINITY;
        for nx in 1..=g.columns.min(40) {
            for ny in 1..=g.rows.min(40) {
                if nx.max(ny) > 2 * nx.min(ny) {
                    continue; // a window about the peak, not a line through it
                }
                let d = ((nx * ny) as f64 * a - PPI_AREA_M2).abs();
                if d < best - 1e-12 {
                    best = d;
                    shapes.clear();
                }
                if (d - best).abs() <= 1e-12 {
                    shapes.push((nx, ny));
                }
            }
        }
        let (r0, c0) = g.row_column(k_max);
        let mut top = f64::NEG_INFINITY;
        let mut area = 0.0;
        for &(nx, ny) in &shapes {
            for r in r0.saturating_sub(ny - 1)..=r0.min(g.rows - ny) {
                for c in c0.saturating_sub(nx - 1)..=c0.min(g.columns - nx) {
                    let mut s = 0.0;
                    for rr in r..r + ny {
                        for cc in c..c + nx {
                            s += p[g.index(rr, cc)];
                        }
                    }
                    let m = s / (nx * ny) as f64;
                    if m > top {
                        top = m;
                        area = (nx * ny) as f64 * a;
                    }
                }
            }
        }
        (top, area)
    }
}

/// The index of the largest `p[k]` over `ks` (the first on ties).
fn argmax(p: &[f64], ks: impl Iterator<Item = usize>) -> usize {
    let mut best = (usize::MAX, f64::NEG_INFINITY);
    for k in ks {
        if p[k] > best.1 {
            best = (k, p[k]);
        }
    }
    best.0
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(columns: usize, rows: usize) -> SurfaceGrid {
        SurfaceGrid {
            lateral_pitch_m: 0.01,
            fore_aft_pitch_m: 0.01,
            columns,
            rows,
            symmetry: Symmetry::Full,
        }
    }

    /// A hand-computed 4 × 3 map of 1 cm² cells.
    #[test]
    fn measures_of_a_hand_computed_map() {
        let kpa = PA_PER_MMHG / 1e3; // 1 mmHg in kPa
                                     // rows from the back; columns right to left
        let mmhg = [
            0.0, 0.0, 0.0, 0.0, //
            40.0, 10.0, 10.0, 20.0, //
            10.0, 10.0, 0.0, 0.0,
        ];
        let map = PressureMap {
            grid: grid(4, 3),
            pressures_kpa: mmhg.iter().map(|p| p * kpa).collect(),
        };
        let m = map.measures(0.02).unwrap();
        assert!((m.peak_pressure_mmhg - 40.0).abs() < 1e-9);
        assert_eq!(m.contact_cells, 6);
        assert!((m.contact_area_cm2 - 6.0).abs() < 1e-9);
        let mean = 100.0 / 6.0;
        assert!((m.mean_pressure_mmhg - mean).abs() < 1e-9);
        let var =
            (4.0 * (10.0 - mean).powi(2) + (40.0 - mean).powi(2) + (20.0 - mean).powi(2)) / 6.0;
        assert!((m.cv - var.sqrt() / mean).abs() < 1e-12);
        // Row 3 (y = 25 mm) is thigh: 20 of 100 mmHg.
        assert!((m.thigh_load_share - 0.2).abs() < 1e-12);
        // Centre of pressure: x = (−15·50 −5·20 + 5·10 + 15·20)/100 mm.
        assert!(
            (m.cop_lateral_mm - (-15.0 * 50.0 - 5.0 * 20.0 + 5.0 * 10.0 + 15.0 * 20.0) / 100.0)
                .abs()
                < 1e-9
        );
        assert!((m.cop_fore_aft_mm - (15.0 * 80.0 + 25.0 * 20.0) / 100.0).abs() < 1e-9);
        // Load: 100 mmHg over 1 cm² cells.
        assert!((m.load_n - 100.0 * PA_PER_MMHG * 1e-4).abs() < 1e-9);
        // PPI window: 9 or 10 cells of 1 cm² → 3 × 3 is 9 cm² (|9 − 9.5| = |10 − 9.5|: 2×5 and 5×2 do
        // not fit a 4 × 3 grid), so the windows are 3 × 3 only: rows 1–3, columns 1–3 → 80/9.
        assert!((m.ppi_window_cm2 - 9.0).abs() < 1e-9);
        assert!((m.peak_pressure_index_mmhg - 80.0 / 9.0).abs() < 1e-9);
        // Tuberosities: right peak 40 at (row 2, column 1), left 20 at (row 2, column 4);
        // regions ±2 cells cover every cell behind and in the thigh row → DI = 1.
        assert_eq!(m.tuberosities[0].cell, [2, 1]);
        assert_eq!(m.tuberosities[1].cell, [2, 4]);
        assert!((m.dispersion_index - 1.0).abs() < 1e-12);
    }

    #[test]
    fn a_map_without_contact_has_no_measures() {
        let map = PressureMap {
            grid: grid(2, 2),
            pressures_kpa: vec![0.1; 4],
        };
        assert_eq!(map.measures(1.0), Err(MapError::NoContact));
        let bad = PressureMap {
            grid: grid(2, 2),
            pressures_kpa: vec![1.0, f64::NAN, 1.0, 1.0],
        };
        assert!(matches!(bad.measures(1.0), Err(MapError::Bad(_))));
    }
}
