//! Fast evaluation of the analytic foam law for the inner loops of the
//! integrator (and any other hot loop).
//!
//! The analytic law of MODEL.md §2.2,
//!
//! ```text
//! σ(ε) = A_m (1 − exp(−(E/A_m) ε (1 − ε)^m)) + B (ε/(1 − ε))^n      [Pa], ε ≤ 0.9
//! ```
//!
//! continued linearly beyond `ε = 0.9`, costs four `powf` and one `exp` when
//! evaluated literally. The reference materials have `m = 2` and `n = 2.5`,
//! so the powers reduce to products and one square root: this module keeps
//! the same formula with those powers specialised (other exponents fall back
//! to `powf`) and precomputes the linear continuation. Tabulated laws are
//! passed through to [`StressStrainLaw::stress_and_tangent`]. The unit tests
//! check agreement with the library's law to 1e-13 relative.

use crate::materials::law::{AnalyticLaw, ANALYTIC_LINEAR_FROM};
use crate::materials::StressStrainLaw;

/// A power `x^p` specialised for the common exponents.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Power {
    One,
    Two,
    Three,
    TwoAndHalf,
    General(f64),
}

impl Power {
    fn of(p: f64) -> Power {
        if p == 1.0 {
            Power::One
        } else if p == 2.0 {
            Power::Two
        } else if p == 3.0 {
            Power::Three
        } else if p == 2.5 {
            Power::TwoAndHalf
        } else {
            Power::General(p)
        }
    }

    #[inline(always)]
    fn eval(self, x: f64) -> f64 {
        match self {
            Power::One => x,
            Power::Two => x * x,
            Power::Three => x * x * x,
            Power::TwoAndHalf => x * x * x.sqrt(),
            Power::General(p) => x.powf(p),
        }
    }
}

/// The analytic law with its powers specialised.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FastAnalytic {
    a_m: f64,
    e: f64,
    k: f64,
    m: f64,
    b: f64,
    n: f64,
    pow_m: Power,
    pow_m1: Power,
    pow_n: Power,
    /// `(σ, σ')` at the start of the linear continuation.
    lin: (f64, f64),
}

impl FastAnalytic {
    /// Specialises `law`.
    pub fn new(law: &AnalyticLaw) -> FastAnalytic {
        let mut f = FastAnalytic {
            a_m: law.a_m_pa,
            e: law.e_pa,
            k: law.e_pa / law.a_m_pa,
            m: law.m,
            b: law.b_pa,
            n: law.n,
            pow_m: Power::of(law.m),
            pow_m1: Power::of(law.m - 1.0),
            pow_n: Power::of(law.n),
            lin: (0.0, 0.0),
        };
        f.lin = f.raw(ANALYTIC_LINEAR_FROM);
        f
    }

    #[inline(always)]
    fn raw(&self, e: f64) -> (f64, f64) {
        let om = 1.0 - e;
        let om_m = self.pow_m.eval(om);
        let om_m1 = if self.m == 0.0 { 0.0 } else { self.pow_m1.eval(om) };
        let g = e * om_m;
        let dg = om_m - self.m * e * om_m1;
        let ex = (-self.k * g).exp();
        let s1 = self.a_m * (1.0 - ex);
        let ds1 = self.e * ex * dg;
        let q = e / om;
        let qn = self.pow_n.eval(q);
        (s1 + self.b * qn, ds1 + self.b * self.n * qn / q / (om * om))
    }

    /// Stress [Pa] and tangent [Pa] at strain `e` (0 for `e ≤ 0`).
    #[inline(always)]
    pub fn stress_and_tangent(&self, e: f64) -> (f64, f64) {
        if e <= 0.0 {
            (0.0, 0.0)
        } else if e <= ANALYTIC_LINEAR_FROM {
            self.raw(e)
        } else {
            (self.lin.0 + self.lin.1 * (e - ANALYTIC_LINEAR_FROM), self.lin.1)
        }
    }
}

/// A stress–strain law ready for hot loops.
#[derive(Debug, Clone)]
pub enum FastLaw {
    /// Specialised analytic law.
    Analytic(FastAnalytic),
    /// Any other law, evaluated by the library.
    Library(StressStrainLaw),
}

impl FastLaw {
    /// Prepares `law`.
    pub fn new(law: &StressStrainLaw) -> FastLaw {
        match law {
            StressStrainLaw::Analytic(a) => FastLaw::Analytic(FastAnalytic::new(a)),
            other => FastLaw::Library(other.clone()),
        }
    }

    /// Stress `σ(ε)` [Pa] and tangent `dσ/dε` [Pa].
    #[inline(always)]
    pub fn stress_and_tangent(&self, e: f64) -> (f64, f64) {
        match self {
            FastLaw::Analytic(a) => a.stress_and_tangent(e),
            FastLaw::Library(l) => l.stress_and_tangent(e),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::materials::MaterialLibrary;

    #[test]
    fn agrees_with_the_library_law() {
        let lib = MaterialLibrary::embedded();
        assert!(!lib.is_empty());
        for m in lib.materials() {
            let fast = FastLaw::new(&m.law);
            for k in 0..=2000 {
                let e = -0.05 + k as f64 * 6e-4;
                let (s, ds) = m.law.stress_and_tangent(e);
                let (fs, fds) = fast.stress_and_tangent(e);
                assert!((s - fs).abs() <= 1e-13 * s.abs().max(1.0), "{} ε = {e}: {s} vs {fs}", m.name);
                assert!((ds - fds).abs() <= 1e-13 * ds.abs().max(1.0), "{} ε = {e}: {ds} vs {fds}", m.name);
            }
        }
    }

    #[test]
    fn general_exponents_fall_back_to_powf() {
        let law = AnalyticLaw { a_m_pa: 20e3, e_pa: 150e3, m: 1.7, b_pa: 2e3, n: 3.3 };
        let lib = StressStrainLaw::Analytic(law);
        let fast = FastLaw::new(&lib);
        for &e in &[0.01, 0.3, 0.6, 0.89, 0.95] {
            let (s, ds) = lib.stress_and_tangent(e);
            let (fs, fds) = fast.stress_and_tangent(e);
            assert!((s - fs).abs() <= 1e-12 * s && (ds - fds).abs() <= 1e-12 * ds.abs(), "ε = {e}");
        }
    }
}
