//! Constraints (docs/model.md §3). A design that violates one is kept out of the
//! ranking; the summary counts the violations by reason.
//!
//! - foam strain `ε ≤ ε_max` in every piece (densification, default 0.8);
//! - no tissue bottoming out: `δ_T/T⁰ < 0.95` in every column;
//! - sink `≤ sink_max`;
//! - unloaded height `H_i = Σ_layers TC_i ≤ H_max` (checked per family
//!   before any solve, so a too-tall family is pruned whole);
//! - the static equilibrium exists (the load can be carried).
//!
//! Thickness bounds and the slope limit bind the QP stage ([`crate::smooth`]).

use super::spec::ConstraintSpec;
use crate::occupant::tissue::TISSUE_LINEAR_FROM;
use serde::{Deserialize, Serialize};

/// Why a design is out of the ranking.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Violation {
    /// A foam strain beyond the densification limit.
    FoamStrain,
    /// Tissue compression at or beyond 0.95.
    TissueBottoming,
    /// Sink beyond the limit.
    Sink,
    /// Unloaded height beyond the limit.
    TotalHeight,
    /// No static equilibrium found (load not carried).
    NoEquilibrium,
}

impl Violation {
    /// Key used in summaries.
    pub fn as_str(&self) -> &'static str {
        match self {
            Violation::FoamStrain => "foam_strain_above_limit",
            Violation::TissueBottoming => "tissue_bottoming_out",
            Violation::Sink => "sink_above_limit",
            Violation::TotalHeight => "height_above_limit",
            Violation::NoEquilibrium => "no_static_equilibrium",
        }
    }
}

/// Static quantities the constraints look at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StaticMeasures {
    /// Largest foam strain of any piece.
    pub max_foam_strain: f64,
    /// Largest tissue compression ratio of a column in contact.
    pub max_tissue_ratio: f64,
    /// Sink \[mm\].
    pub sink_mm: f64,
    /// Tallest unloaded column \[mm\].
    pub max_height_mm: f64,
}

/// Writes the violated constraints into `out` (cleared first); returns whether any.
/// A NaN measure violates its constraint (hence the negated comparisons).
#[allow(clippy::neg_cmp_op_on_partial_ord)]
pub fn check(spec: &ConstraintSpec, m: &StaticMeasures, out: &mut Vec<Violation>) -> bool {
    out.clear();
    if !(m.max_foam_strain <= spec.max_foam_strain) {
        out.push(Violation::FoamStrain);
    }
    if spec.no_tissue_bottoming && !(m.max_tissue_ratio < TISSUE_LINEAR_FROM) {
        out.push(Violation::TissueBottoming);
    }
    if !(m.sink_mm <= spec.max_sink_mm) {
        out.push(Violation::Sink);
    }
    if !(m.max_height_mm <= spec.max_total_height_mm + 1e-9) {
        out.push(Violation::TotalHeight);
    }
    !out.is_empty()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_limit_is_checked() {
        let spec = ConstraintSpec::default();
        let ok = StaticMeasures {
            max_foam_strain: 0.7,
            max_tissue_ratio: 0.9,
            sink_mm: 60.0,
            max_height_mm: 100.0,
        };
        let mut v = Vec::new();
        assert!(!check(&spec, &ok, &mut v));
        let bad = StaticMeasures {
            max_foam_strain: 0.85,
            max_tissue_ratio: 0.95,
            sink_mm: 81.0,
            max_height_mm: 121.0,
        };
        assert!(check(&spec, &bad, &mut v));
        assert_eq!(
            v,
            vec![
                Violation::FoamStrain,
                Violation::TissueBottoming,
                Violation::Sink,
                Violation::TotalHeight
            ]
        );
        let nan = StaticMeasures {
            max_foam_strain: f64::NAN,
            ..ok
        };
        assert!(check(&spec, &nan, &mut v));
    }
}
