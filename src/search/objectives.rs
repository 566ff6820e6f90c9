//! Objectives (docs/model.md §3) and the weighted single score.
//!
//! Each design reports:
//! - static uniformity `PMR = max F_i / mean F_i` and `CV = std F / mean F`;
//! - dynamic uniformity `PMR_dyn = max_i |F̂_i| / mean_i |F̂_i|` at the contact
//!   resonance (linearised, or the first harmonics of the nonlinear sweep);
//! - resonance shift: the contact resonance `f_res` \[Hz\] and the peak dynamic
//!   column force `P` [N per m/s²], also as ratios to the stiff seat's;
//! - sink \[mm\]; optionally SEAT \[%\] (ISO 2631-1).
//!
//! The ranking score (lower is better, every term ≥ 0):
//!
//! ```text
//! S = w_pmr (PMR − 1) + w_cv CV + w_sink sink/100 mm                (static part)
//!   + w_dyn (PMR_dyn − 1) + w_res f_res/f_res,stiff + w_peak P/P_stiff + w_seat SEAT/100 %
//! ```
//!
//! The static part is known after the static solve; the dynamic part only
//! after the linearised response. Every dynamic term is never negative, so
//! the static part is a lower bound of `S`.

use super::spec::ObjectiveWeights;
use serde::{Deserialize, Serialize};

/// How a score was computed, lowest to highest.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Fidelity {
    /// Full static equilibrium: static part only.
    Static,
    /// Exact static plus the linearised response: full score.
    Linear,
    /// Dynamic terms from the nonlinear harmonic sweep.
    Nonlinear,
}

impl Fidelity {
    /// Lower-case name.
    pub fn as_str(&self) -> &'static str {
        match self {
            Fidelity::Static => "static",
            Fidelity::Linear => "linear",
            Fidelity::Nonlinear => "nonlinear",
        }
    }
}

/// The stiff seat's dynamic reference values.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct StiffReference {
    /// Contact resonance of the stiff seat \[Hz\].
    pub resonance_hz: f64,
    /// Its peak dynamic column force [N per m/s²].
    pub peak_force_n_per_ms2: f64,
    /// Its static PMR.
    pub static_pmr: f64,
}

/// Objective values of one design: the static part, always known after the
/// static solve, and the dynamic part, present from linear fidelity on.
///
/// Both parts are flattened in JSON (`{"static_pmr": …, "resonance_hz": …}`);
/// a static-only evaluation has no dynamic keys.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Objectives {
    /// The objectives of the static equilibrium (always present).
    #[serde(flatten)]
    pub statics: StaticObjectives,
    /// The dynamic objectives (None below linear fidelity, or when the
    /// linearised response was not finite).
    #[serde(flatten)]
    pub dynamics: Option<DynamicObjectives>,
}

/// The objectives of the static equilibrium.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StaticObjectives {
    /// Static PMR `max F_i / mean F_i`.
    pub static_pmr: f64,
    /// Static CV `std F / mean F`.
    pub static_cv: f64,
    /// Sink \[mm\]: the pelvis drop from first touch.
    pub sink_mm: f64,
    /// Height of the pelvis's lowest point above the seat plate at rest \[mm\]:
    /// `min_i (H_i + D_i + T_i⁰) − sink`. Unlike the sink, which is measured
    /// from first touch, it compares designs of uneven thickness.
    pub pelvis_height_mm: f64,
    /// Columns in contact.
    pub contact_columns: usize,
    /// Largest upper-layer strain.
    pub max_strain_upper: f64,
    /// Largest lower-layer strain (None: one layer).
    pub max_strain_lower: Option<f64>,
    /// Largest tissue compression ratio.
    pub max_tissue_compression: f64,
    /// Tallest unloaded column \[mm\].
    pub max_height_mm: f64,
}

/// The objectives of the dynamic response (linearised, or the first
/// harmonics of the nonlinear sweep).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DynamicObjectives {
    /// Dynamic PMR `max_i |F̂_i| / mean_i |F̂_i|` at the contact resonance.
    pub dynamic_pmr: f64,
    /// Contact resonance `f_res` \[Hz\].
    pub resonance_hz: f64,
    /// Peak dynamic column force `P` [N per m/s²].
    pub peak_force_n_per_ms2: f64,
    /// `f_res / f_res,stiff`.
    pub resonance_ratio: f64,
    /// `P / P_stiff`.
    pub peak_force_ratio: f64,
    /// SEAT \[%\] of the linearised response (only when its weight is
    /// positive and it could be computed).
    pub seat_percent: Option<f64>,
}

impl StaticObjectives {
    /// The static part of the score,
    /// `w_pmr (PMR − 1) + w_cv CV + w_sink sink/100 mm`.
    pub fn score(&self, w: &ObjectiveWeights) -> f64 {
        w.static_pmr * (self.static_pmr - 1.0)
            + w.static_cv * self.static_cv
            + w.sink * self.sink_mm / 100.0
    }
}

impl DynamicObjectives {
    /// The dynamic part of the score (never negative),
    /// `w_dyn (PMR_dyn − 1) + w_res f_res/f_res,stiff + w_peak P/P_stiff + w_seat SEAT/100 %`;
    /// a missing SEAT counts 0.
    pub fn score(&self, w: &ObjectiveWeights) -> f64 {
        w.dynamic_pmr * (self.dynamic_pmr - 1.0)
            + w.resonance * self.resonance_ratio
            + w.peak_force * self.peak_force_ratio
            + w.seat * self.seat_percent.unwrap_or(0.0) / 100.0
    }
}

impl Objectives {
    /// Static objectives only (before the dynamic stages).
    pub fn statics_only(statics: StaticObjectives) -> Objectives {
        Objectives {
            statics,
            dynamics: None,
        }
    }

    /// The static part of the score: the weighted static objectives (PMR, CV, …) under `w`.
    pub fn static_score(&self, w: &ObjectiveWeights) -> f64 {
        self.statics.score(w)
    }

    /// The full score: the static part plus the dynamic part where known
    /// (without it, the score equals the static part, its lower bound).
    pub fn score(&self, w: &ObjectiveWeights) -> f64 {
        self.static_score(w) + self.dynamics.as_ref().map_or(0.0, |d| d.score(w))
    }
}

/// Peak-to-mean ratio of non-negative values (1 for all zero).
pub fn peak_to_mean(v: &[f64]) -> f64 {
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    let peak = v.iter().cloned().fold(0.0, f64::max);
    if mean > 0.0 {
        peak / mean
    } else {
        1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn statics() -> StaticObjectives {
        StaticObjectives {
            static_pmr: 1.5,
            static_cv: 0.2,
            sink_mm: 50.0,
            pelvis_height_mm: 50.0,
            contact_columns: 13,
            max_strain_upper: 0.5,
            max_strain_lower: None,
            max_tissue_compression: 0.9,
            max_height_mm: 80.0,
        }
    }

    #[test]
    fn score_terms() {
        // Default weights: static_pmr 1, static_cv 1, dynamic_pmr 0.2,
        // resonance 0.5, peak_force 0.5, sink 0, seat 0 (hand-computed sums).
        let w = ObjectiveWeights::default();
        let mut o = Objectives::statics_only(statics());
        assert!((o.score(&w) - 0.7).abs() < 1e-12);
        assert_eq!(o.score(&w), o.static_score(&w));
        o.dynamics = Some(DynamicObjectives {
            dynamic_pmr: 2.0,
            resonance_hz: 3.0,
            peak_force_n_per_ms2: 1.0,
            resonance_ratio: 0.6,
            peak_force_ratio: 0.2,
            seat_percent: Some(40.0),
        });
        assert!((o.score(&w) - (0.7 + 0.2 * 1.0 + 0.5 * 0.6 + 0.5 * 0.2)).abs() < 1e-12);
        let w_seat = ObjectiveWeights {
            seat: 2.0,
            ..ObjectiveWeights::default()
        };
        assert!((o.score(&w_seat) - (0.7 + 0.2 + 0.3 + 0.1 + 2.0 * 0.4)).abs() < 1e-12);
        assert_eq!(peak_to_mean(&[1.0, 3.0]), 1.5);
    }

    #[test]
    fn json_is_flat_and_static_only_has_no_dynamic_keys() {
        let o = Objectives::statics_only(statics());
        let v = serde_json::to_value(&o).unwrap();
        assert_eq!(v["static_pmr"], 1.5);
        assert!(
            v.get("resonance_hz").is_none() && v.get("dynamics").is_none(),
            "{v}"
        );
        assert_eq!(serde_json::from_value::<Objectives>(v).unwrap(), o);
        let mut o2 = o.clone();
        o2.dynamics = Some(DynamicObjectives {
            dynamic_pmr: 1.2,
            resonance_hz: 2.5,
            peak_force_n_per_ms2: 3.0,
            resonance_ratio: 0.5,
            peak_force_ratio: 0.25,
            seat_percent: None,
        });
        let v = serde_json::to_value(&o2).unwrap();
        assert_eq!(
            (v["static_pmr"].as_f64(), v["resonance_hz"].as_f64()),
            (Some(1.5), Some(2.5))
        );
        assert_eq!(serde_json::from_value::<Objectives>(v).unwrap(), o2);
        // An earlier, flat record with nulls for the dynamic values reads as static only.
        let mut old = serde_json::to_value(&o).unwrap();
        for k in [
            "dynamic_pmr",
            "resonance_hz",
            "peak_force_n_per_ms2",
            "resonance_ratio",
            "peak_force_ratio",
            "seat_percent",
        ] {
            old[k] = serde_json::Value::Null;
        }
        assert_eq!(serde_json::from_value::<Objectives>(old).unwrap(), o);
    }
}
