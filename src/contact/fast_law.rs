//! Fast evaluation of the analytic foam law for the inner loops of the
//! integrator (and any other hot loop).
//!
//! The analytic law of docs/model.md §2.2,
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
use crate::occupant::tissue::TISSUE_LINEAR_FROM;
use crate::occupant::TissueLaw;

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

/// The analytic foam law of docs/model.md §2.2,
/// `σ(ε) = A_m (1 − exp(−(E/A_m) ε (1 − ε)^m)) + B (ε/(1 − ε))^n` \[Pa\], with its powers
/// `m` and `n` evaluated as products and square roots where they allow it, and the same
/// linear continuation beyond `ε = 0.9`.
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
        let om_m1 = if self.m == 0.0 {
            0.0
        } else {
            self.pow_m1.eval(om)
        };
        let g = e * om_m;
        let dg = om_m - self.m * e * om_m1;
        let ex = (-self.k * g).exp();
        let s1 = self.a_m * (1.0 - ex);
        let ds1 = self.e * ex * dg;
        let q = e / om;
        let qn = self.pow_n.eval(q);
        (s1 + self.b * qn, ds1 + self.b * self.n * qn / q / (om * om))
    }

    /// Stress \[Pa\] and tangent \[Pa\] at strain `e` (0 for `e ≤ 0`).
    #[inline(always)]
    pub fn stress_and_tangent(&self, e: f64) -> (f64, f64) {
        if e <= 0.0 {
            (0.0, 0.0)
        } else if e <= ANALYTIC_LINEAR_FROM {
            self.raw(e)
        } else {
            (
                self.lin.0 + self.lin.1 * (e - ANALYTIC_LINEAR_FROM),
                self.lin.1,
            )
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

    /// Stress `σ(ε)` \[Pa\] and tangent `dσ/dε` \[Pa\].
    #[inline(always)]
    pub fn stress_and_tangent(&self, e: f64) -> (f64, f64) {
        match self {
            FastLaw::Analytic(a) => a.stress_and_tangent(e),
            FastLaw::Library(l) => l.stress_and_tangent(e),
        }
    }
}

/// The tissue law (paper eq. 2, docs/model.md §2.1) with the constants of its
/// linear continuation precomputed, so that the force and its inverse cost
/// one power each:
///
/// ```text
/// F(δ) = F0 [(1 − s)^(−r) − 1],  k = F0 r (1 − s)^(−r) / ((1 − s) T⁰),   s = δ/T⁰ < 0.95
/// δ(F) = T⁰ (1 − q),  q = (1 + F/F0)^(−1/r),  k = F0 r (1 + F/F0) / (q T⁰)
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FastTissue {
    t0: f64,
    f0: f64,
    r: f64,
    /// `(·)^(1/r)`, specialised (`r = 0.4` gives `x² √x`).
    pow_inv_r: Power,
    /// Force \[N\] and tangent \[N/m\] at `s = 0.95`, where the law turns linear.
    f_lin: f64,
    k_lin: f64,
    /// Tangent at `δ = 1e-12 m` \[N/m\]: the slope used at zero force.
    k_zero: f64,
}

impl FastTissue {
    /// Prepares `law`.
    pub fn new(law: &TissueLaw) -> FastTissue {
        let (t0, f0, r) = (law.thickness_m, law.f0_n, law.exponent_r);
        let base = 1.0 - TISSUE_LINEAR_FROM;
        let p = base.powf(-r);
        FastTissue {
            t0,
            f0,
            r,
            pow_inv_r: Power::of(1.0 / r),
            f_lin: f0 * (p - 1.0),
            k_lin: f0 * r * p / base / t0,
            k_zero: law.force_and_tangent(1e-12).1,
        }
    }

    /// Elastic force `F_k(δ)` \[N\] and tangent \[N/m\]; `(0, 0)` for `δ ≤ 0`.
    #[inline]
    pub fn force_and_tangent(&self, delta_m: f64) -> (f64, f64) {
        if delta_m <= 0.0 {
            return (0.0, 0.0);
        }
        let s = delta_m / self.t0;
        if s < TISSUE_LINEAR_FROM {
            let base = 1.0 - s;
            let p = base.powf(-self.r);
            (self.f0 * (p - 1.0), self.f0 * self.r * p / base / self.t0)
        } else {
            (
                self.f_lin + self.k_lin * (delta_m - TISSUE_LINEAR_FROM * self.t0),
                self.k_lin,
            )
        }
    }

    /// Compression `δ(F)` \[m\] and the tangent there \[N/m\]; at `F ≤ 0`,
    /// `(0, k(1e-12 m))`.
    #[inline]
    pub fn compression_and_tangent(&self, force_n: f64) -> (f64, f64) {
        if force_n <= 0.0 {
            (0.0, self.k_zero)
        } else if force_n < self.f_lin {
            let p = 1.0 + force_n / self.f0;
            let q = 1.0 / self.pow_inv_r.eval(p);
            (self.t0 * (1.0 - q), self.f0 * self.r * p / q / self.t0)
        } else {
            (
                TISSUE_LINEAR_FROM * self.t0 + (force_n - self.f_lin) / self.k_lin,
                self.k_lin,
            )
        }
    }
}

/// Intervals of the tables of [`HermiteTable`] built by [`TabulatedElastic`].
pub const TABLE_INTERVALS: usize = 1024;

/// A smooth function and its derivative tabulated at `n + 1` equally spaced
/// points of `[0, x_max]` and evaluated by cubic Hermite interpolation: the
/// value is the Hermite cubic through the two nearest nodes' values and
/// slopes, the derivative is that cubic's own derivative (so the pair is
/// exactly consistent, as Newton's Jacobian needs). For the laws of this
/// module on 1024 intervals the interpolation error is below 1e-6 of the
/// value (unit tests).
#[derive(Debug, Clone, PartialEq)]
pub struct HermiteTable {
    x_max: f64,
    h: f64,
    inv_h: f64,
    /// Per node: value and slope × `h`.
    nodes: Vec<[f64; 2]>,
}

impl HermiteTable {
    /// Tabulates `f` (returning value and derivative) on `[0, x_max]` at `n ≥ 1`
    /// intervals, the first node taken at `0⁺`.
    pub fn new(x_max: f64, n: usize, f: impl Fn(f64) -> (f64, f64)) -> HermiteTable {
        let n = n.max(1);
        let h = x_max / n as f64;
        let nodes = (0..=n)
            .map(|i| {
                // Node 0 at the smallest positive x: the laws' slope at 0⁺.
                let x = match i {
                    0 => f64::MIN_POSITIVE,
                    _ if i == n => x_max,
                    _ => i as f64 * h,
                };
                let (v, d) = f(x);
                [v, d * h]
            })
            .collect();
        HermiteTable {
            x_max,
            h,
            inv_h: 1.0 / h,
            nodes,
        }
    }

    /// Upper end of the table.
    pub fn x_max(&self) -> f64 {
        self.x_max
    }

    /// Value and derivative at `x ∈ [0, x_max]` (the caller keeps `x` in range).
    #[inline(always)]
    pub fn eval(&self, x: f64) -> (f64, f64) {
        let t = x * self.inv_h;
        let last = self.nodes.len() - 2;
        let i = (t as usize).min(last);
        let u = t - i as f64;
        let ([p0, m0], [p1, m1]) = (self.nodes[i], self.nodes[i + 1]);
        let u2 = u * u;
        let u3 = u2 * u;
        let v = (2.0 * u3 - 3.0 * u2 + 1.0) * p0
            + (u3 - 2.0 * u2 + u) * m0
            + (3.0 * u2 - 2.0 * u3) * p1
            + (u3 - u2) * m1;
        let d = (6.0 * u2 - 6.0 * u) * (p0 - p1)
            + (3.0 * u2 - 4.0 * u + 1.0) * m0
            + (3.0 * u2 - 2.0 * u) * m1;
        (v, d * self.inv_h)
    }
}

/// A dimensionless elastic law `g(x)` with its derivative, for a hot loop that
/// evaluates it millions of times (the harmonic-balance AFT). A smooth law is
/// tabulated by [`HermiteTable`] over its curved range and continued linearly
/// beyond it with the slope of its last node, as the laws themselves are
/// (docs/model.md §2.1–2.2); a law that is not smooth (a tabulated foam) is
/// evaluated exactly. An element's force is `scale · g(δ · inv_len)`:
///
/// - tissue: `g(s) = (1 − s)^(−r) − 1` in `s = δ/T⁰`, `scale = F0`, linear beyond `s = 0.95`;
/// - foam: `g(ε) = σ(ε)` \[Pa\] in strain `ε = δ/L`, `scale = A`, linear beyond `ε = 0.9`.
#[derive(Debug, Clone)]
pub enum ElasticTable {
    /// A smooth law tabulated on `[0, x_lin]`, linear beyond.
    Hermite {
        /// The table.
        table: HermiteTable,
        /// `g` and `g'` at `x_lin`.
        end: (f64, f64),
    },
    /// A law evaluated exactly (`g = σ`).
    Exact(FastLaw),
}

impl ElasticTable {
    /// The normalised tissue law of exponent `r`: `g(s) = (1 − s)^(−r) − 1`.
    pub fn tissue(exponent_r: f64) -> ElasticTable {
        let unit = TissueLaw {
            thickness_m: 1.0,
            f0_n: 1.0,
            exponent_r,
        };
        let exact = FastTissue::new(&unit);
        Self::hermite(TISSUE_LINEAR_FROM, |s| exact.force_and_tangent(s))
    }

    /// A foam law: tabulated when analytic, exact otherwise.
    pub fn foam(law: &StressStrainLaw) -> ElasticTable {
        match FastLaw::new(law) {
            FastLaw::Analytic(a) => {
                Self::hermite(ANALYTIC_LINEAR_FROM, |e| a.stress_and_tangent(e))
            }
            other => ElasticTable::Exact(other),
        }
    }

    fn hermite(x_lin: f64, f: impl Fn(f64) -> (f64, f64)) -> ElasticTable {
        let end = f(x_lin);
        ElasticTable::Hermite {
            table: HermiteTable::new(x_lin, TABLE_INTERVALS, f),
            end,
        }
    }

    /// `g(x)` and `g'(x)`; `(0, 0)` for `x ≤ 0`.
    #[inline(always)]
    pub fn eval(&self, x: f64) -> (f64, f64) {
        if x <= 0.0 {
            return (0.0, 0.0);
        }
        match self {
            ElasticTable::Hermite { table, end } => {
                if x < table.x_max() {
                    table.eval(x)
                } else {
                    (end.0 + end.1 * (x - table.x_max()), end.1)
                }
            }
            ElasticTable::Exact(l) => l.stress_and_tangent(x),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tissue_agrees_with_the_occupant_law() {
        let occ = crate::io::defaults::reference_occupant();
        for i in 0..occ.n_columns() {
            let law = occ.tissue_law(i);
            let fast = FastTissue::new(&law);
            for k in 0..=1000 {
                let d = (k as f64 / 1000.0) * 1.1 * law.thickness_m - 0.01 * law.thickness_m;
                let (f, kt) = law.force_and_tangent(d);
                let (ff, fk) = fast.force_and_tangent(d);
                assert!(
                    (f - ff).abs() <= 1e-12 * f.max(1.0) && (kt - fk).abs() <= 1e-12 * kt.max(1.0),
                    "column {i} δ = {d}"
                );
                if f > 0.0 {
                    let (dd, kk) = fast.compression_and_tangent(f);
                    assert!(
                        (dd - law.compression_at(f)).abs() <= 1e-12 * law.thickness_m,
                        "column {i} F = {f}"
                    );
                    assert!(
                        (kk - law.force_and_tangent(dd).1).abs() <= 1e-9 * kk,
                        "column {i} F = {f}"
                    );
                }
            }
            assert_eq!(
                fast.compression_and_tangent(0.0),
                (0.0, law.force_and_tangent(1e-12).1)
            );
        }
    }

    #[test]
    fn agrees_with_the_library_law() {
        let lib = crate::io::defaults::embedded_library();
        assert!(!lib.is_empty());
        for m in lib.materials() {
            let fast = FastLaw::new(&m.law);
            for k in 0..=2000 {
                let e = -0.05 + k as f64 * 6e-4;
                let (s, ds) = m.law.stress_and_tangent(e);
                let (fs, fds) = fast.stress_and_tangent(e);
                assert!(
                    (s - fs).abs() <= 1e-13 * s.abs().max(1.0),
                    "{} ε = {e}: {s} vs {fs}",
                    m.name
                );
                assert!(
                    (ds - fds).abs() <= 1e-13 * ds.abs().max(1.0),
                    "{} ε = {e}: {ds} vs {fds}",
                    m.name
                );
            }
        }
    }

    #[test]
    fn general_exponents_fall_back_to_powf() {
        let law = AnalyticLaw {
            a_m_pa: 20e3,
            e_pa: 150e3,
            m: 1.7,
            b_pa: 2e3,
            n: 3.3,
        };
        let lib = StressStrainLaw::Analytic(law);
        let fast = FastLaw::new(&lib);
        for &e in &[0.01, 0.3, 0.6, 0.89, 0.95] {
            let (s, ds) = lib.stress_and_tangent(e);
            let (fs, fds) = fast.stress_and_tangent(e);
            assert!(
                (s - fs).abs() <= 1e-12 * s && (ds - fds).abs() <= 1e-12 * ds.abs(),
                "ε = {e}"
            );
        }
    }

    /// The static solver runs on these fast laws: its solution must satisfy
    /// the library's own laws (the element forces of `contact::elements`) to
    /// 1e-10 relative, for every reference design.
    #[test]
    fn static_solution_satisfies_the_library_laws() {
        use crate::contact::elements::{foam_elastic, tissue_force};
        use crate::contact::statics::solve_static;
        use crate::contact::ContactSystem;
        use crate::occupant::GRAVITY;
        let occ = crate::io::defaults::reference_occupant();
        let lib = crate::io::defaults::embedded_library();
        for d in crate::io::defaults::reference_designs() {
            let sys = ContactSystem::new(&occ, &d, &lib).unwrap();
            let st = solve_static(&sys).unwrap();
            let w = sys.weight_n();
            let total: f64 = st.column_forces_n.iter().sum();
            assert!((total - w).abs() <= 1e-10 * w, "{}: total {total}", d.name);
            for (i, col) in sys.columns.iter().enumerate() {
                let f = st.column_forces_n[i];
                let ft = tissue_force(col, st.tissue_compression_m[i], 0.0).force_n;
                assert!(
                    (ft - f).abs() <= 1e-10 * w,
                    "{} column {}: tissue {ft} vs {f}",
                    d.name,
                    i + 1
                );
                let mut load = f;
                for (j, p) in col.pieces().iter().enumerate() {
                    load += p.mass_kg * GRAVITY;
                    let (fe, _) = foam_elastic(&sys, col, p, st.piece_strain[i][j] * p.thickness_m);
                    assert!(
                        (fe - load).abs() <= 1e-10 * w,
                        "{} column {} piece {}: {fe} vs {load}",
                        d.name,
                        i + 1,
                        j + 1
                    );
                }
            }
        }
    }

    /// The tables of the hot loops against the exact laws: value within 1e-6
    /// of the local value (or of 1 mN / 1 Pa), tangent within 1e-5.
    #[test]
    fn tables_agree_with_the_exact_laws() {
        let occ = crate::io::defaults::reference_occupant();
        for i in 0..occ.n_columns() {
            let law = occ.tissue_law(i);
            let t = ElasticTable::tissue(law.exponent_r);
            let inv_t0 = 1.0 / law.thickness_m;
            for k in 0..=3000 {
                let d = (k as f64 / 3000.0) * 1.1 * law.thickness_m - 0.01 * law.thickness_m;
                let (f, kt) = law.force_and_tangent(d);
                let (g, dg) = t.eval(d * inv_t0);
                let (ff, fk) = (law.f0_n * g, law.f0_n * dg * inv_t0);
                assert!(
                    (f - ff).abs() <= 1e-6 * f.max(1e-3),
                    "column {i} δ = {d}: {f} vs {ff}"
                );
                assert!(
                    (kt - fk).abs() <= 1e-5 * kt.max(1.0),
                    "column {i} δ = {d}: {kt} vs {fk}"
                );
            }
        }
        let lib = crate::io::defaults::embedded_library();
        for m in lib.materials() {
            let t = ElasticTable::foam(&m.law);
            for k in 0..=3000 {
                let e = -0.05 + k as f64 * 4e-4;
                let (s, ds) = m.law.stress_and_tangent(e);
                let (fs, fds) = t.eval(e);
                assert!(
                    (s - fs).abs() <= 1e-6 * s.abs().max(1.0),
                    "{} ε = {e}: {s} vs {fs}",
                    m.name
                );
                assert!(
                    (ds - fds).abs() <= 1e-5 * ds.abs().max(1.0),
                    "{} ε = {e}: {ds} vs {fds}",
                    m.name
                );
            }
        }
    }
}
