//! Stress–strain laws `σ(ε)` of the cushion foams.

use super::tabulated::TabulatedLaw;
use crate::numerics::root::{newton_bracketed, RootFailure, RootSettings};
use serde::{Deserialize, Serialize};

/// Strain beyond which the analytic law continues linearly with its tangent (docs/model.md §2.2).
pub const ANALYTIC_LINEAR_FROM: f64 = 0.9;

/// The analytic foam law of docs/model.md §2.2:
///
/// ```text
/// σ(ε) = A_m (1 − exp(−(E/A_m) ε (1 − ε)^m)) + B (ε/(1 − ε))^n     [Pa], 0 ≤ ε ≤ 0.9
/// ```
///
/// continued linearly with its tangent beyond `ε = 0.9`. The first term is the
/// elastic rise and buckling plateau, the second the densification.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AnalyticLaw {
    /// Plateau stress `A_m` \[Pa\].
    pub a_m_pa: f64,
    /// Initial modulus `E` \[Pa\].
    pub e_pa: f64,
    /// Plateau decay exponent `m` [-].
    pub m: f64,
    /// Densification stress `B` \[Pa\].
    pub b_pa: f64,
    /// Densification exponent `n` [-].
    pub n: f64,
}

impl AnalyticLaw {
    #[inline]
    fn raw(&self, e: f64) -> (f64, f64) {
        let k = self.e_pa / self.a_m_pa;
        let om = 1.0 - e;
        let pm1 = om.powf(self.m - 1.0);
        let pm = pm1 * om;
        let g = e * pm;
        let dg = pm - self.m * e * pm1;
        let ex = (-k * g).exp();
        let s1 = self.a_m_pa * (1.0 - ex);
        let ds1 = self.e_pa * ex * dg;
        let q = e / om;
        let (s2, ds2) = if e > 0.0 {
            let qn = q.powf(self.n);
            (self.b_pa * qn, self.b_pa * self.n * qn / q / (om * om))
        } else {
            (0.0, 0.0)
        };
        (s1 + s2, ds1 + ds2)
    }

    /// Stress \[Pa\] and tangent modulus `dσ/dε` \[Pa\] at strain `ε` (0 for ε ≤ 0).
    #[inline]
    pub fn stress_and_tangent(&self, e: f64) -> (f64, f64) {
        if e <= 0.0 {
            return (0.0, 0.0);
        }
        if e <= ANALYTIC_LINEAR_FROM {
            self.raw(e)
        } else {
            let (s, ds) = self.raw(ANALYTIC_LINEAR_FROM);
            (s + ds * (e - ANALYTIC_LINEAR_FROM), ds)
        }
    }
}

/// The settings of the bracketed Newton that inverts a law at `stress_pa`
/// \[Pa\] ([`StressStrainLaw::strain_at_from`], and the search's chains
/// with the same law in specialised form): converged at
/// `|σ(ε) − σ_target| ≤ 1e-12 max(σ_target, 1 Pa)` or a relative step of
/// 1e-15; a strain beyond 10⁶ is not reached.
pub fn inversion_settings(stress_pa: f64) -> RootSettings {
    RootSettings {
        f_tol: 1e-12 * stress_pa.max(1.0),
        x_tol: 1e-15,
        max_iterations: 200,
        x_max: 1e6,
        growth: 1.0,
        min_growth_step: 1e-3,
        bisect_when_slow: false,
    }
}

/// A stress–strain law: analytic or tabulated from measurements.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum StressStrainLaw {
    /// The analytic law of docs/model.md §2.2.
    Analytic(AnalyticLaw),
    /// Measured `(ε, σ)` points with a monotone cubic interpolant.
    Tabulated(TabulatedLaw),
}

impl StressStrainLaw {
    /// Stress `σ(ε)` \[Pa\] and tangent `dσ/dε` \[Pa\]; zero for `ε ≤ 0` (foam only pushes).
    #[inline]
    pub fn stress_and_tangent(&self, strain: f64) -> (f64, f64) {
        match self {
            StressStrainLaw::Analytic(a) => a.stress_and_tangent(strain),
            StressStrainLaw::Tabulated(t) => t.stress_and_tangent(strain),
        }
    }

    /// Stress `σ(ε)` \[Pa\].
    #[inline]
    pub fn stress(&self, strain: f64) -> f64 {
        self.stress_and_tangent(strain).0
    }

    /// The strain at which the law carries `stress_pa` (inverse of a strictly
    /// increasing law), by the bracketed Newton of [`crate::numerics::root`] on
    /// `σ(ε) − σ_target` over `[0, ∞)`, to `|σ − σ_target| ≤ 1e-12 max(σ_target, 1 Pa)`.
    /// `stress_pa ≤ 0` gives 0. A stress the law does not reach below
    /// `ε = 10⁶`, or a solve that does not converge, is an error with its status.
    pub fn strain_at(&self, stress_pa: f64) -> Result<f64, RootFailure> {
        self.strain_at_from(stress_pa, 0.0)
    }

    /// [`Self::strain_at`] for a stress known to need at least the strain
    /// `below` (the strain of a lower stress: the law is increasing), which
    /// is then both the lower end of the bracket and the first guess (0: the
    /// cold start at 0.25). Tabulating an increasing run of stresses this
    /// way takes a few Newton steps per entry instead of a dozen.
    pub fn strain_at_from(&self, stress_pa: f64, below: f64) -> Result<f64, RootFailure> {
        if stress_pa <= 0.0 {
            return Ok(0.0);
        }
        let f = |e: f64| {
            let (s, ds) = self.stress_and_tangent(e);
            (s - stress_pa, ds)
        };
        let x0 = if below > 0.0 { below } else { 0.25 };
        newton_bracketed(
            f,
            x0,
            below.max(0.0),
            f64::INFINITY,
            &inversion_settings(stress_pa),
        )
        .into_result()
    }

    /// Checks that the law is strictly increasing and finite on `0 < ε ≤ 0.95`,
    /// sampling it finely; returns the first offending strain.
    pub fn check_monotone(&self) -> Result<(), f64> {
        let mut prev = 0.0;
        for k in 1..=950 {
            let e = k as f64 * 1e-3;
            let (s, ds) = self.stress_and_tangent(e);
            if !s.is_finite() || !ds.is_finite() || s <= prev || ds <= 0.0 {
                return Err(e);
            }
            prev = s;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mat3() -> AnalyticLaw {
        AnalyticLaw {
            a_m_pa: 24e3,
            e_pa: 192e3,
            m: 2.0,
            b_pa: 3.6e3,
            n: 2.5,
        }
    }

    #[test]
    fn analytic_value_by_hand() {
        // ε = 0.5: first term 24 kPa (1 − e^−1), second 3.6 kPa.
        let s = mat3().stress_and_tangent(0.5).0;
        let expect = 24e3 * (1.0 - (-1.0f64).exp()) + 3.6e3;
        assert!((s - expect).abs() < 1e-9);
    }

    #[test]
    fn analytic_tangent_is_derivative_and_continuation_linear() {
        let l = mat3();
        for &e in &[0.01, 0.2, 0.38, 0.6, 0.85, 0.95] {
            let h = 1e-7;
            let fd = (l.stress_and_tangent(e + h).0 - l.stress_and_tangent(e - h).0) / (2.0 * h);
            let k = l.stress_and_tangent(e).1;
            assert!((fd - k).abs() / k < 1e-5, "ε = {e}");
        }
        let (s9, k9) = l.stress_and_tangent(0.9);
        let s95 = l.stress_and_tangent(0.95).0;
        assert!((s95 - (s9 + 0.05 * k9)).abs() < 1e-6);
    }

    #[test]
    fn inverse_round_trips() {
        let law = StressStrainLaw::Analytic(mat3());
        assert!(law.check_monotone().is_ok());
        for &e in &[1e-5, 0.05, 0.3, 0.38, 0.7, 0.89, 0.93, 1.2] {
            let s = law.stress(e);
            assert!((law.strain_at(s).unwrap() - e).abs() < 1e-10, "ε = {e}");
        }
        assert_eq!(law.strain_at(0.0), Ok(0.0));
    }

    #[test]
    fn unreachable_stress_is_an_error_not_a_number() {
        // A law that saturates, σ = A_m(1 − exp(−Eε/A_m)) (m = 0, B = 0), continued
        // linearly beyond ε = 0.9 with its small tangent there.
        let sat = StressStrainLaw::Analytic(AnalyticLaw {
            b_pa: 0.0,
            m: 0.0,
            ..mat3()
        });
        let (s9, k9) = sat.stress_and_tangent(0.9);
        // σ(10⁶) = s9 + k9 (10⁶ − 0.9): ask for more.
        let beyond = s9 + k9 * 1e6 * 2.0 + 1.0;
        let e = sat.strain_at(beyond).unwrap_err();
        assert_eq!(e.status, crate::numerics::RootStatus::NoBracket);
    }
}
