//! Deterministic variants of a library: larger catalogues for scaling
//! studies, built from real laws rather than random numbers.
//!
//! Variant `j ≥ n₀` of a base library of `n₀` materials takes base material
//! `j mod n₀` and multiplies its stress by `f = 1 + 0.15 ⌊j / n₀⌋`, so each
//! round of variants is 15 % stiffer than the previous one:
//! `σ_j(ε) = f σ_{j mod n₀}(ε)` (analytic: `A_m`, `E` and `B` scaled;
//! tabulated: every stress scaled). Density and viscosity are kept.

use super::{Material, MaterialLibrary, StressStrainLaw, TabulatedLaw};

/// The first `n` materials of `base` followed by its stiffened variants
/// (named `NAME-xF`, e.g. `MAT1-x1.15`), `n` materials in all.
pub fn with_stiffer_variants(base: &MaterialLibrary, n: usize) -> MaterialLibrary {
    let mats = base.materials();
    let n0 = mats.len();
    let mut out = MaterialLibrary::new();
    for j in 0..n {
        let m = &mats[j % n0];
        if j < n0 {
            out.insert(m.clone());
            continue;
        }
        let f = 1.0 + 0.15 * (j / n0) as f64;
        let law = match &m.law {
            StressStrainLaw::Analytic(a) => {
                let mut a = *a;
                a.a_m_pa *= f;
                a.e_pa *= f;
                a.b_pa *= f;
                StressStrainLaw::Analytic(a)
            }
            StressStrainLaw::Tabulated(t) => {
                let s: Vec<f64> = t.stresses_pa().iter().map(|x| x * f).collect();
                StressStrainLaw::Tabulated(
                    TabulatedLaw::new(t.strains(), &s)
                        .expect("a scaled monotone table stays monotone"),
                )
            }
        };
        out.insert(Material {
            name: format!("{}-x{f:.2}", m.name),
            description: format!("{} stiffened ×{f:.2} (scaling variant)", m.description),
            law,
            ..m.clone()
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn variants_are_scaled_copies() {
        let base = crate::io::defaults::embedded_library();
        let lib = with_stiffer_variants(&base, 3 * base.len());
        assert_eq!(lib.len(), 3 * base.len());
        for (j, m) in lib.materials().iter().enumerate() {
            let b = &base.materials()[j % base.len()];
            let f = 1.0 + 0.15 * (j / base.len()) as f64;
            for e in [0.1, 0.4, 0.7] {
                assert!(
                    (m.law.stress(e) - f * b.law.stress(e)).abs() <= 1e-9 * f * b.law.stress(e)
                );
            }
        }
    }
}
