//! Tabulated stress–strain curves with a monotone cubic (Fritsch–Carlson /
//! PCHIP) interpolant, for measured foam data.
//!
//! Between points the law is the cubic Hermite interpolant whose node slopes
//! are limited so that it never overshoots (monotone data give a monotone
//! curve). A point `(0, 0)` is implied when the table starts above zero
//! strain. Beyond the last point the curve continues linearly with the slope
//! of the last segment.

use serde::{Deserialize, Serialize};

/// A measured curve: strictly increasing strains, non-decreasing stresses.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TabulatedLaw {
    strain: Vec<f64>,
    stress_pa: Vec<f64>,
    slope_pa: Vec<f64>,
}

/// Why a table cannot be used.
#[derive(Debug, Clone, PartialEq)]
pub enum TableProblem {
    /// Fewer than two points.
    TooFewPoints,
    /// Strain and stress lists differ in length.
    LengthMismatch,
    /// A non-finite value at this index.
    NotFinite(usize),
    /// Strain not strictly increasing at this index.
    StrainNotIncreasing(usize),
    /// Negative strain at this index.
    NegativeStrain(usize),
    /// Negative stress at this index.
    NegativeStress(usize),
    /// Stress decreasing at this index.
    StressDecreasing(usize),
    /// The last segment is flat, so the curve cannot carry more load.
    FlatEnd,
}

impl std::fmt::Display for TableProblem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            TableProblem::TooFewPoints => write!(f, "needs at least two (strain, stress) points"),
            TableProblem::LengthMismatch => write!(f, "strain and stress lists differ in length"),
            TableProblem::NotFinite(i) => write!(f, "point {} is not a finite number", i + 1),
            TableProblem::StrainNotIncreasing(i) => {
                write!(f, "strain is not strictly increasing at point {}", i + 1)
            }
            TableProblem::NegativeStrain(i) => write!(f, "strain is negative at point {}", i + 1),
            TableProblem::NegativeStress(i) => write!(f, "stress is negative at point {}", i + 1),
            TableProblem::StressDecreasing(i) => {
                write!(f, "stress decreases at point {} (curve must be non-decreasing)", i + 1)
            }
            TableProblem::FlatEnd => write!(
                f,
                "the last segment is flat: the curve must rise at its end so that it can carry any load"
            ),
        }
    }
}

impl TabulatedLaw {
    /// Builds the interpolant from `(strain, stress [Pa])` points, validating them.
    pub fn new(strain: &[f64], stress_pa: &[f64]) -> Result<Self, TableProblem> {
        if strain.len() != stress_pa.len() {
            return Err(TableProblem::LengthMismatch);
        }
        if strain.len() < 2 {
            return Err(TableProblem::TooFewPoints);
        }
        for i in 0..strain.len() {
            if !strain[i].is_finite() || !stress_pa[i].is_finite() {
                return Err(TableProblem::NotFinite(i));
            }
            if strain[i] < 0.0 {
                return Err(TableProblem::NegativeStrain(i));
            }
            if stress_pa[i] < 0.0 {
                return Err(TableProblem::NegativeStress(i));
            }
            if i > 0 {
                if strain[i] <= strain[i - 1] {
                    return Err(TableProblem::StrainNotIncreasing(i));
                }
                if stress_pa[i] < stress_pa[i - 1] {
                    return Err(TableProblem::StressDecreasing(i));
                }
            }
        }
        let (mut x, mut y) = (strain.to_vec(), stress_pa.to_vec());
        if x[0] > 0.0 {
            x.insert(0, 0.0);
            y.insert(0, 0.0);
        }
        let n = x.len();
        if y[n - 1] <= y[n - 2] {
            return Err(TableProblem::FlatEnd);
        }
        let d: Vec<f64> = (0..n - 1)
            .map(|i| (y[i + 1] - y[i]) / (x[i + 1] - x[i]))
            .collect();
        let mut m = vec![0.0; n];
        m[0] = d[0];
        m[n - 1] = d[n - 2];
        for i in 1..n - 1 {
            if d[i - 1] * d[i] <= 0.0 {
                m[i] = 0.0;
            } else {
                // Fritsch–Butland weighted harmonic mean keeps the cubic monotone.
                let h0 = x[i] - x[i - 1];
                let h1 = x[i + 1] - x[i];
                let w1 = 2.0 * h1 + h0;
                let w2 = h1 + 2.0 * h0;
                m[i] = (w1 + w2) / (w1 / d[i - 1] + w2 / d[i]);
            }
        }
        Ok(TabulatedLaw {
            strain: x,
            stress_pa: y,
            slope_pa: m,
        })
    }

    /// The table's strains (with the implied origin).
    pub fn strains(&self) -> &[f64] {
        &self.strain
    }

    /// The table's stresses \[Pa\].
    pub fn stresses_pa(&self) -> &[f64] {
        &self.stress_pa
    }

    /// Stress \[Pa\] and tangent \[Pa\] at `strain`; zero for `strain ≤ 0`.
    pub fn stress_and_tangent(&self, e: f64) -> (f64, f64) {
        if e <= 0.0 {
            return (0.0, 0.0);
        }
        let n = self.strain.len();
        let x = &self.strain;
        let y = &self.stress_pa;
        if e >= x[n - 1] {
            let k = (y[n - 1] - y[n - 2]) / (x[n - 1] - x[n - 2]);
            return (y[n - 1] + k * (e - x[n - 1]), k);
        }
        // Segment index by binary search.
        let i = match x.partition_point(|&v| v <= e) {
            0 => 0,
            p => p - 1,
        };
        let h = x[i + 1] - x[i];
        let t = (e - x[i]) / h;
        let (m0, m1) = (self.slope_pa[i], self.slope_pa[i + 1]);
        let t2 = t * t;
        let t3 = t2 * t;
        let h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
        let h10 = t3 - 2.0 * t2 + t;
        let h01 = -2.0 * t3 + 3.0 * t2;
        let h11 = t3 - t2;
        let s = h00 * y[i] + h10 * h * m0 + h01 * y[i + 1] + h11 * h * m1;
        let dh00 = (6.0 * t2 - 6.0 * t) / h;
        let dh10 = 3.0 * t2 - 4.0 * t + 1.0;
        let dh01 = (-6.0 * t2 + 6.0 * t) / h;
        let dh11 = 3.0 * t2 - 2.0 * t;
        let ds = dh00 * y[i] + dh10 * m0 + dh01 * y[i + 1] + dh11 * m1;
        (s, ds)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn passes_through_points_and_is_monotone() {
        let e = [0.0, 0.1, 0.3, 0.5, 0.7, 0.8];
        let s = [0.0, 10e3, 14e3, 16e3, 30e3, 80e3];
        let t = TabulatedLaw::new(&e, &s).unwrap();
        for i in 0..e.len() {
            assert!((t.stress_and_tangent(e[i]).0 - s[i]).abs() < 1e-9 || e[i] == 0.0);
        }
        let mut prev = -1.0;
        for k in 1..1000 {
            let v = t.stress_and_tangent(k as f64 * 1e-3).0;
            assert!(v >= prev, "not monotone at {}", k);
            prev = v;
        }
    }

    #[test]
    fn rejects_bad_tables() {
        assert_eq!(
            TabulatedLaw::new(&[0.1, 0.1], &[1.0, 2.0]),
            Err(TableProblem::StrainNotIncreasing(1))
        );
        assert_eq!(
            TabulatedLaw::new(&[0.1, 0.2], &[2.0, 1.0]),
            Err(TableProblem::StressDecreasing(1))
        );
        assert_eq!(
            TabulatedLaw::new(&[0.1, 0.2], &[-2.0, 1.0]),
            Err(TableProblem::NegativeStress(0))
        );
        assert_eq!(
            TabulatedLaw::new(&[0.1, f64::NAN], &[1.0, 2.0]),
            Err(TableProblem::NotFinite(1))
        );
        assert_eq!(
            TabulatedLaw::new(&[0.1], &[1.0]),
            Err(TableProblem::TooFewPoints)
        );
        assert_eq!(
            TabulatedLaw::new(&[0.1, 0.2, 0.3], &[1.0, 2.0, 2.0]),
            Err(TableProblem::FlatEnd)
        );
    }
}
