//! The occupant's parameters and the quantities derived from them.

use super::tissue::TissueLaw;
use serde::{Deserialize, Serialize};

/// Gravitational acceleration `g` \[m/s²\] (docs/model.md §2.3).
pub const GRAVITY: f64 = 9.81;

/// The unloaded soft tissue under one column (docs/model.md §2.1 table).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TissueColumn {
    /// Unloaded tissue thickness `T_i⁰` \[m\].
    pub thickness_m: f64,
    /// Unloaded clearance between tissue and seat plate `D_i⁰` \[m\].
    pub clearance_m: f64,
    /// Tissue force constant `F0_i` \[N\].
    pub f0_n: f64,
}

/// The seated occupant of the contact model (docs/model.md §2.1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Occupant {
    /// Name shown in reports.
    pub name: String,
    /// Seated mass `m_s` \[kg\] (m1 + m2 of Table 1, Z reference: 51.6 kg).
    pub seated_mass_kg: f64,
    /// Fraction of `m_s` above the loaded strip (paper: 0.6). The half model carries half of it.
    pub strip_fraction: f64,
    /// Mass ratio `M_Is1 / M_Is2` (paper: 7.6).
    pub mass_ratio: f64,
    /// Natural frequency `f_n` of the upper body on the pelvis \[Hz\] (paper: 5 Hz).
    pub upper_body_fn_hz: f64,
    /// Damping ratio `ζ` of the upper body on the pelvis (paper: 0.475).
    pub upper_body_zeta: f64,
    /// Lateral column pitch \[m\] (12 mm); column i is centred at (i − 0.5)·pitch.
    pub column_pitch_m: f64,
    /// Fore-aft depth of each column \[m\] (48 mm): column area A = pitch × depth.
    pub column_depth_m: f64,
    /// Tissue exponent `r` of eq. (2) (0.4).
    pub tissue_exponent_r: f64,
    /// Tissue damping `c` of eq. (3) [N s/m] (50).
    pub tissue_damping_ns_per_m: f64,
    /// Tissue geometry and constants per column, from the centre line outward.
    pub columns: Vec<TissueColumn>,
}

impl Occupant {
    /// Mass of the half strip, `0.5 · strip_fraction · m_s` \[kg\].
    pub fn half_strip_mass_kg(&self) -> f64 {
        0.5 * self.strip_fraction * self.seated_mass_kg
    }
    /// Upper body `M_Is1 = half strip · ratio/(1 + ratio)` \[kg\].
    pub fn m_is1_kg(&self) -> f64 {
        self.half_strip_mass_kg() * self.mass_ratio / (1.0 + self.mass_ratio)
    }
    /// Rigid pelvis `M_Is2 = half strip / (1 + ratio)` \[kg\].
    pub fn m_is2_kg(&self) -> f64 {
        self.half_strip_mass_kg() / (1.0 + self.mass_ratio)
    }
    /// `K_Isb = M_Is1 (2π f_n)²` \[N/m\].
    pub fn k_isb_n_per_m(&self) -> f64 {
        let w = 2.0 * std::f64::consts::PI * self.upper_body_fn_hz;
        self.m_is1_kg() * w * w
    }
    /// `C_Isb = 2 ζ √(K_Isb M_Is1)` [N s/m].
    pub fn c_isb_ns_per_m(&self) -> f64 {
        2.0 * self.upper_body_zeta * (self.k_isb_n_per_m() * self.m_is1_kg()).sqrt()
    }
    /// Weight the half strip puts on the seat, `(M_Is1 + M_Is2) g` \[N\].
    pub fn weight_n(&self) -> f64 {
        self.half_strip_mass_kg() * GRAVITY
    }
    /// Column contact area `A` \[m²\].
    pub fn column_area_m2(&self) -> f64 {
        self.column_pitch_m * self.column_depth_m
    }
    /// Number of columns in the half strip.
    pub fn n_columns(&self) -> usize {
        self.columns.len()
    }
    /// Lateral centre of column `i` (0-based) from the centre line \[m\].
    pub fn column_centre_m(&self, i: usize) -> f64 {
        (i as f64 + 0.5) * self.column_pitch_m
    }
    /// The tissue law of column `i` (0-based).
    pub fn tissue_law(&self, i: usize) -> TissueLaw {
        TissueLaw {
            thickness_m: self.columns[i].thickness_m,
            f0_n: self.columns[i].f0_n,
            exponent_r: self.tissue_exponent_r,
        }
    }
}

#[cfg(test)]
mod tests {

    #[test]
    fn reference_masses_follow_model_md() {
        let o = crate::io::defaults::reference_occupant();
        let half = 0.3 * 51.6;
        assert!((o.m_is1_kg() - half * 7.6 / 8.6).abs() < 1e-12);
        assert!((o.m_is2_kg() - half / 8.6).abs() < 1e-12);
        assert_eq!(o.n_columns(), 13);
        assert!((o.column_area_m2() - 0.012 * 0.048).abs() < 1e-15);
        let k = o.k_isb_n_per_m();
        let fn_hz = (k / o.m_is1_kg()).sqrt() / (2.0 * std::f64::consts::PI);
        assert!((fn_hz - 5.0).abs() < 1e-12);
    }
}
