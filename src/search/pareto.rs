//! The Pareto front over (static PMR, contact resonance, peak dynamic force),
//! all three minimised (docs/model.md §3).
//!
//! Design `a` dominates `b` when `a_j ≤ b_j` for every objective and
//! `a_j < b_j` for at least one. The front is the set of feasible designs
//! that no other feasible design dominates.

use super::evaluate::Evaluation;
use serde::{Deserialize, Serialize};

/// One point of the front.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ParetoPoint {
    /// Index of the design in the list the front was taken from.
    pub index: usize,
    /// Static PMR.
    pub static_pmr: f64,
    /// Contact resonance \[Hz\].
    pub resonance_hz: f64,
    /// Peak dynamic column force [N per m/s²].
    pub peak_force_n_per_ms2: f64,
}

/// `a` dominates `b` (all ≤, one <).
pub fn dominates(a: &[f64; 3], b: &[f64; 3]) -> bool {
    a.iter().zip(b).all(|(x, y)| x <= y) && a.iter().zip(b).any(|(x, y)| x < y)
}

/// Indices of the non-dominated points of `points`, ascending.
pub fn front_indices(points: &[[f64; 3]]) -> Vec<usize> {
    (0..points.len())
        .filter(|&i| !(0..points.len()).any(|j| j != i && dominates(&points[j], &points[i])))
        .collect()
}

/// The front of the feasible evaluations that have dynamic objectives,
/// sorted by static PMR.
pub fn pareto_front(evals: &[Evaluation]) -> Vec<ParetoPoint> {
    let mut idx = Vec::new();
    let mut pts = Vec::new();
    for (i, e) in evals.iter().enumerate() {
        if let (true, Some(d)) = (e.feasible(), &e.objectives.dynamics) {
            idx.push(i);
            pts.push([
                e.objectives.statics.static_pmr,
                d.resonance_hz,
                d.peak_force_n_per_ms2,
            ]);
        }
    }
    let mut front: Vec<ParetoPoint> = front_indices(&pts)
        .into_iter()
        .map(|k| ParetoPoint {
            index: idx[k],
            static_pmr: pts[k][0],
            resonance_hz: pts[k][1],
            peak_force_n_per_ms2: pts[k][2],
        })
        .collect();
    front.sort_by(|a, b| {
        a.static_pmr
            .total_cmp(&b.static_pmr)
            .then(a.index.cmp(&b.index))
    });
    front
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn front_of_a_known_set() {
        let p = [
            [1.0, 2.0, 3.0],
            [2.0, 1.0, 3.0],
            [2.0, 2.0, 3.0],
            [1.0, 2.0, 3.0],
            [0.5, 5.0, 5.0],
        ];
        // [2,2,3] is dominated by both of the first two; duplicates do not dominate each other.
        assert_eq!(front_indices(&p), vec![0, 1, 3, 4]);
        assert!(dominates(&[1.0, 1.0, 1.0], &[1.0, 1.0, 2.0]));
        assert!(!dominates(&[1.0, 1.0, 1.0], &[1.0, 1.0, 1.0]));
    }
}
