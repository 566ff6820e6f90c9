//! The soft-tissue Voigt element, paper eqs. (2)–(3).
//!
//! With `s = δ/T⁰` the compression ratio:
//!
//! ```text
//! F_k = F0 [(1 − s)^(−r) − 1]          for 0 < s < s_lin (= 0.95)   [N]
//! F_k = F_k(s_lin) + F_k'(s_lin)(s − s_lin)   for s ≥ s_lin (tangent continuation)
//! F_c = c δ̇                                                      [N]
//! ```
//!
//! The linear continuation keeps solvers finite; any state with `s ≥ 0.95`
//! is outside the law's range and is flagged as *tissue bottoming out*.

/// Compression ratio beyond which the tissue law continues linearly (docs/model.md §2.1).
pub const TISSUE_LINEAR_FROM: f64 = 0.95;

/// Parameters of one tissue column's elastic law, paper eq. (2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TissueLaw {
    /// Unloaded thickness `T⁰` \[m\].
    pub thickness_m: f64,
    /// Force constant `F0` \[N\].
    pub f0_n: f64,
    /// Exponent `r` [-].
    pub exponent_r: f64,
}

impl TissueLaw {
    /// Elastic force `F_k(δ)` \[N\] and its tangent `dF_k/dδ` \[N/m\] at compression `δ` \[m\].
    /// Returns `(0, 0)` for `δ ≤ 0` (no contact).
    #[inline]
    pub fn force_and_tangent(&self, delta_m: f64) -> (f64, f64) {
        if delta_m <= 0.0 {
            return (0.0, 0.0);
        }
        let t0 = self.thickness_m;
        let s = delta_m / t0;
        let r = self.exponent_r;
        if s < TISSUE_LINEAR_FROM {
            let base = 1.0 - s;
            let p = base.powf(-r);
            (self.f0_n * (p - 1.0), self.f0_n * r * p / base / t0)
        } else {
            let base = 1.0 - TISSUE_LINEAR_FROM;
            let p = base.powf(-r);
            let f_lin = self.f0_n * (p - 1.0);
            let k_lin = self.f0_n * r * p / base / t0;
            (f_lin + k_lin * (delta_m - TISSUE_LINEAR_FROM * t0), k_lin)
        }
    }

    /// Compression `δ` \[m\] at which the elastic force equals `force_n` \[N\] (`force_n ≥ 0`).
    /// Closed form on both branches of the law.
    #[inline]
    pub fn compression_at(&self, force_n: f64) -> f64 {
        if force_n <= 0.0 {
            return 0.0;
        }
        let t0 = self.thickness_m;
        let r = self.exponent_r;
        let base = 1.0 - TISSUE_LINEAR_FROM;
        let p = base.powf(-r);
        let f_lin = self.f0_n * (p - 1.0);
        if force_n < f_lin {
            // (1 − s)^(−r) = 1 + F/F0  ⇒  s = 1 − (1 + F/F0)^(−1/r)
            t0 * (1.0 - (1.0 + force_n / self.f0_n).powf(-1.0 / r))
        } else {
            let k_lin = self.f0_n * r * p / base / t0;
            TISSUE_LINEAR_FROM * t0 + (force_n - f_lin) / k_lin
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn law() -> TissueLaw {
        TissueLaw {
            thickness_m: 0.013,
            f0_n: 50.0,
            exponent_r: 0.4,
        }
    }

    #[test]
    fn force_matches_equation_2() {
        let l = law();
        let (f, _) = l.force_and_tangent(0.5 * 0.013);
        assert!((f - 50.0 * (0.5f64.powf(-0.4) - 1.0)).abs() < 1e-12);
    }

    #[test]
    fn inverse_round_trips_on_both_branches() {
        let l = law();
        for &d in &[1e-4, 0.005, 0.012, 0.0125, 0.0129, 0.014] {
            let (f, _) = l.force_and_tangent(d);
            assert!((l.compression_at(f) - d).abs() < 1e-12, "d = {d}");
        }
    }

    #[test]
    fn tangent_is_derivative_and_continuous() {
        let l = law();
        for &d in &[0.003, 0.01, 0.0123, 0.0135] {
            let h = 1e-9;
            let fd = (l.force_and_tangent(d + h).0 - l.force_and_tangent(d - h).0) / (2.0 * h);
            let (_, k) = l.force_and_tangent(d);
            assert!((fd - k).abs() / k < 1e-5, "d = {d}: {fd} vs {k}");
        }
        let d = TISSUE_LINEAR_FROM * 0.013;
        let below = l.force_and_tangent(d - 1e-12);
        let above = l.force_and_tangent(d + 1e-12);
        assert!((below.0 - above.0).abs() < 1e-6);
        assert!((below.1 - above.1).abs() / above.1 < 1e-6);
    }
}
