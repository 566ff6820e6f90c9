//! Uniformity of a force distribution over the columns (docs/model.md §2.4).
//!
//! ```text
//! PMR = max F_i / mean F_i        (1 = perfectly uniform)
//! CV  = std_pop(F) / mean F
//! ```
//!
//! taken over all columns of the half strip, those out of contact included.

use serde::{Deserialize, Serialize};

/// Force below which a column counts as out of contact \[N\].
pub const CONTACT_THRESHOLD_N: f64 = 1e-6;

/// Peak-to-mean ratio, coefficient of variation and contact count.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Uniformity {
    /// Largest force \[N\].
    pub peak_n: f64,
    /// Mean over all columns \[N\].
    pub mean_n: f64,
    /// `max/mean`.
    pub pmr: f64,
    /// Population standard deviation over mean.
    pub cv: f64,
    /// Columns with `F_i > 1e-6 N`.
    pub contact_columns: usize,
}

impl Uniformity {
    /// Uniformity of `forces_n` (all columns).
    pub fn of(forces_n: &[f64]) -> Uniformity {
        let n = forces_n.len() as f64;
        let mean = forces_n.iter().sum::<f64>() / n;
        let peak = forces_n.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        let var = forces_n
            .iter()
            .map(|f| (f - mean) * (f - mean))
            .sum::<f64>()
            / n;
        Uniformity {
            peak_n: peak,
            mean_n: mean,
            pmr: peak / mean,
            cv: var.sqrt() / mean,
            contact_columns: forces_n
                .iter()
                .filter(|&&f| f > CONTACT_THRESHOLD_N)
                .count(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform_and_peaked() {
        let u = Uniformity::of(&[2.0; 4]);
        assert_eq!((u.pmr, u.cv, u.contact_columns), (1.0, 0.0, 4));
        let p = Uniformity::of(&[4.0, 0.0, 0.0, 0.0]);
        assert_eq!(p.pmr, 4.0);
        assert!((p.cv - 3f64.sqrt()).abs() < 1e-12);
        assert_eq!(p.contact_columns, 1);
    }
}
