//! Interface-pressure measures of a static result, as pressure-mapping users
//! read them off a seat mat (definitions and sources in `docs/report.md`).
//!
//! The model's "pressure map" is the strip of 13 columns of area
//! `A = pitch × depth` per half (docs/model.md §2.1), mirrored about the centre
//! line; column `i` carries the contact pressure `P_i = F_i / A`. With
//! `L = {i : F_i > 1e-6 N}` the loaded columns:
//!
//! ```text
//! peak pressure          P_max = max_i P_i                                   [kPa, mmHg]
//! mean pressure          P_mean = (1/|L|) Σ_{i∈L} P_i                        [kPa, mmHg]
//! contact area           A_c = 2 |L| A   (both halves of the strip)          [cm²]
//! dispersion index       DI = Σ_{i∈IT} P_i / Σ_i P_i,  IT = {i : |i − i_max| ≤ 2}   [-]
//! peak-concentration idx PCI = P_max / P_mean                                 [-]
//! peak pressure index    PPI = (P_max + max(P_{i_max−1}, P_{i_max+1})) / 2   [mmHg]
//! ```
//!
//! `i_max` is the column of the peak pressure; IT is the ischial-tuberosity
//! region, the peak column and two columns either side (60 mm at the
//! reference 12 mm pitch). PPI averages the peak over about 10 cm² (two
//! columns, 11.5 cm² in the reference strip), after Sprigle et al. (2003).

pub mod compare;
pub mod map;
pub mod recording;

use crate::contact::statics::PA_PER_MMHG;
use crate::contact::uniformity::CONTACT_THRESHOLD_N;
use serde::{Deserialize, Serialize};

/// Columns either side of the peak column counted in the ischial-tuberosity
/// region of the dispersion index.
pub const IT_REGION_HALF_WIDTH_COLUMNS: usize = 2;

/// The interface-pressure measures of one static result (see the module docs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PressureMeasures {
    /// Peak pressure `P_max = max_i F_i/A` \[kPa\].
    pub peak_pressure_kpa: f64,
    /// Peak pressure \[mmHg\].
    pub peak_pressure_mmhg: f64,
    /// Mean pressure over the loaded columns `P_mean` \[kPa\].
    pub mean_pressure_kpa: f64,
    /// Mean pressure over the loaded columns \[mmHg\].
    pub mean_pressure_mmhg: f64,
    /// Loaded columns `|L|` of the half strip.
    pub loaded_columns: usize,
    /// Contact area `2 |L| A` of the whole (mirrored) strip \[cm²\].
    pub contact_area_cm2: f64,
    /// Dispersion index `DI`: the share of the summed pressure in the
    /// ischial-tuberosity region [-] (lower is better dispersed).
    pub dispersion_index: f64,
    /// Peak-concentration index `PCI = P_max / P_mean` [-] (1: flat map).
    pub peak_concentration_index: f64,
    /// Peak pressure index `PPI` over about 10 cm² around the peak \[mmHg\].
    pub peak_pressure_index_mmhg: f64,
    /// First and last column (1-based) of the ischial-tuberosity region.
    pub it_region_columns: [usize; 2],
}

/// Why the measures cannot be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PressureError {
    /// No column carries load (or the area is not positive).
    #[error("no column is in contact: the interface-pressure measures are undefined")]
    NoContact,
    /// A force or the area is not finite.
    #[error("column force or area is not finite")]
    NotFinite,
}

impl PressureMeasures {
    /// The measures of column forces `forces_n` \[N\] on columns of area `area_m2` \[m²\].
    pub fn from_forces(forces_n: &[f64], area_m2: f64) -> Result<PressureMeasures, PressureError> {
        if !area_m2.is_finite() || forces_n.iter().any(|f| !f.is_finite()) {
            return Err(PressureError::NotFinite);
        }
        if area_m2 <= 0.0 {
            return Err(PressureError::NoContact);
        }
        let p_kpa: Vec<f64> = forces_n
            .iter()
            .map(|f| f.max(0.0) / area_m2 / 1e3)
            .collect();
        let loaded: Vec<usize> = (0..forces_n.len())
            .filter(|&i| forces_n[i] > CONTACT_THRESHOLD_N)
            .collect();
        if loaded.is_empty() {
            return Err(PressureError::NoContact);
        }
        let (i_max, peak) =
            p_kpa
                .iter()
                .cloned()
                .enumerate()
                .fold(
                    (0, f64::NEG_INFINITY),
                    |b, (i, p)| if p > b.1 { (i, p) } else { b },
                );
        let mean = loaded.iter().map(|&i| p_kpa[i]).sum::<f64>() / loaded.len() as f64;
        let lo = i_max.saturating_sub(IT_REGION_HALF_WIDTH_COLUMNS);
        let hi = (i_max + IT_REGION_HALF_WIDTH_COLUMNS).min(p_kpa.len() - 1);
        let total: f64 = p_kpa.iter().sum();
        let it: f64 = p_kpa[lo..=hi].iter().sum();
        let left = if i_max > 0 { p_kpa[i_max - 1] } else { 0.0 };
        let right = p_kpa.get(i_max + 1).cloned().unwrap_or(0.0);
        let ppi_kpa = 0.5 * (peak + left.max(right));
        let mmhg = |kpa: f64| kpa * 1e3 / PA_PER_MMHG;
        Ok(PressureMeasures {
            peak_pressure_kpa: peak,
            peak_pressure_mmhg: mmhg(peak),
            mean_pressure_kpa: mean,
            mean_pressure_mmhg: mmhg(mean),
            loaded_columns: loaded.len(),
            contact_area_cm2: 2.0 * loaded.len() as f64 * area_m2 * 1e4,
            dispersion_index: it / total,
            peak_concentration_index: peak / mean,
            peak_pressure_index_mmhg: mmhg(ppi_kpa),
            it_region_columns: [lo + 1, hi + 1],
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Hand-computed map: A = 1 cm² so that 1 N is 10 kPa.
    #[test]
    fn matches_a_hand_computed_map() {
        let f = [0.0, 1.0, 2.0, 4.0, 2.0, 1.0, 0.0, 0.0, 0.0, 0.0];
        let m = PressureMeasures::from_forces(&f, 1e-4).unwrap();
        assert!((m.peak_pressure_kpa - 40.0).abs() < 1e-12);
        assert!((m.peak_pressure_mmhg - 40e3 / 133.322_387_415).abs() < 1e-9);
        // Loaded columns 2..6: mean (10+20+40+20+10)/5 = 20 kPa.
        assert!((m.mean_pressure_kpa - 20.0).abs() < 1e-12);
        assert_eq!(m.loaded_columns, 5);
        assert!((m.contact_area_cm2 - 10.0).abs() < 1e-12);
        // IT region columns 2..6 hold everything.
        assert_eq!(m.it_region_columns, [2, 6]);
        assert!((m.dispersion_index - 1.0).abs() < 1e-12);
        assert!((m.peak_concentration_index - 2.0).abs() < 1e-12);
        // PPI: (40 + 20)/2 = 30 kPa.
        assert!((m.peak_pressure_index_mmhg - 30e3 / 133.322_387_415).abs() < 1e-9);
    }

    #[test]
    fn uniform_map_has_unit_concentration_and_edge_region_clips() {
        let m = PressureMeasures::from_forces(&[5.0; 10], 1e-4).unwrap();
        assert_eq!(m.it_region_columns, [1, 3]);
        assert!((m.dispersion_index - 0.3).abs() < 1e-12);
        assert!((m.peak_concentration_index - 1.0).abs() < 1e-12);
        assert_eq!(
            PressureMeasures::from_forces(&[0.0; 4], 1e-4),
            Err(PressureError::NoContact)
        );
        assert_eq!(
            PressureMeasures::from_forces(&[f64::NAN; 4], 1e-4),
            Err(PressureError::NotFinite)
        );
    }
}
