//! Property tests (proptest) of the physical invariants of the contact model
//! over random designs: geometry, one or two layers, a material per column
//! and a thickness per layer.
//!
//! - statics: total force = weight `(M_Is1 + M_Is2) g`; every column force
//!   ≥ 0; PMR ≥ 1;
//! - a stiffer material in one column (its stress scaled by k > 1 at every
//!   strain) never lowers that column's force: the column's drop-force
//!   relation rises pointwise, so the pelvis sinks less, every other column
//!   carries less, and the weight is shared with the stiffer one;
//! - nonlinear: over a steady cycle the mean *total* contact force equals
//!   the weight (docs/model.md §2.4, conservation).

use cushion::contact::nonlinear::{harmonic_response, HarmonicOptions, HarmonicStart};
use cushion::contact::statics::solve_static;
use cushion::contact::ContactSystem;
use cushion::cushion::{Design, Geometry};
use cushion::materials::{Material, StressStrainLaw};
use proptest::prelude::*;

const MATS: [&str; 3] = ["MAT1", "MAT2", "MAT3"];

/// A random design: geometry, 1–2 layers, per column one of MAT1–MAT3, a
/// thickness of 20–60 mm per layer.
fn design() -> impl Strategy<Value = Design> {
    (
        any::<bool>(),
        proptest::collection::vec(
            (proptest::collection::vec(0usize..3, 13), 0.02f64..0.06),
            1..=2,
        ),
    )
        .prop_map(|(shaped, layers)| {
            let geometry = if shaped {
                Geometry::Shaped
            } else {
                Geometry::Flat
            };
            let mut d = Design::uniform("prop", geometry, &vec![("MAT3", 0.04); layers.len()], 13);
            for (l, (mats, t)) in layers.iter().enumerate() {
                d.layers[l].materials = mats.iter().map(|&m| MATS[m].to_string()).collect();
                d.layers[l].thickness_m = vec![*t; 13];
            }
            d
        })
}

/// `base` with its stress scaled by `k` at every strain, named `name`.
fn stiffer(base: &Material, name: &str, k: f64) -> Material {
    let law = match &base.law {
        StressStrainLaw::Analytic(a) => {
            let mut a = *a;
            a.a_m_pa *= k;
            a.e_pa *= k;
            a.b_pa *= k;
            StressStrainLaw::Analytic(a)
        }
        other => panic!("analytic reference material expected, got {other:?}"),
    };
    Material {
        name: name.into(),
        law,
        ..base.clone()
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn static_force_balance_non_negative_forces_and_pmr(d in design()) {
        let occ = cushion::io::defaults::reference_occupant();
        let lib = cushion::io::defaults::embedded_library();
        let sys = ContactSystem::new(&occ, &d, &lib).unwrap();
        let st = solve_static(&sys).unwrap();
        let total: f64 = st.column_forces_n.iter().sum();
        let w = sys.weight_n();
        prop_assert!((total - w).abs() <= 1e-9 * w, "total {} vs weight {}", total, w);
        prop_assert!(st.column_forces_n.iter().all(|&f| f >= 0.0), "{:?}", st.column_forces_n);
        prop_assert!(st.uniformity().pmr >= 1.0 - 1e-12, "PMR {}", st.uniformity().pmr);
    }

    #[test]
    fn stiffer_material_in_one_column_never_lowers_its_force(
        d in design(), column in 0usize..13, layer_pick in 0usize..2, k in 1.05f64..20.0,
    ) {
        let occ = cushion::io::defaults::reference_occupant();
        let mut lib = cushion::io::defaults::embedded_library();
        let layer = layer_pick.min(d.layers.len() - 1);
        let base = lib.get(&d.layers[layer].materials[column]).unwrap().clone();
        lib.insert(stiffer(&base, "STIFFER", k));
        let before = solve_static(&ContactSystem::new(&occ, &d, &lib).unwrap()).unwrap();
        let mut d2 = d.clone();
        d2.layers[layer].materials[column] = "STIFFER".into();
        let after = solve_static(&ContactSystem::new(&occ, &d2, &lib).unwrap()).unwrap();
        let (f0, f1) = (before.column_forces_n[column], after.column_forces_n[column]);
        prop_assert!(f1 >= f0 - 1e-9 * (1.0 + f0), "column {}: {} N → {} N with k = {}", column + 1, f0, f1, k);
        // And the pelvis sinks no deeper.
        prop_assert!(after.x2_m >= before.x2_m - 1e-12, "sink {} → {}", -before.x2_m, -after.x2_m);
    }
}

proptest! {
    // Each case is a full harmonic run to steady state: few cases.
    #![proptest_config(ProptestConfig { cases: 4, ..ProptestConfig::default() })]

    #[test]
    fn nonlinear_mean_total_force_equals_the_weight(d in design(), f_hz in 1.0f64..8.0) {
        let occ = cushion::io::defaults::reference_occupant();
        let lib = cushion::io::defaults::embedded_library();
        let sys = ContactSystem::new(&occ, &d, &lib).unwrap();
        let st = solve_static(&sys).unwrap();
        let opts = HarmonicOptions { start: HarmonicStart::LinearSteadyState, ..HarmonicOptions::default() };
        let r = harmonic_response(&sys, &st, f_hz, &opts).unwrap();
        prop_assert!(r.steady, "{} at {} Hz not steady after {} periods", d.name, f_hz, r.periods);
        let w = sys.weight_n();
        // The steady-state test bounds cycle-to-cycle changes by 1e-4 of the
        // peak first harmonic; the mean is asserted to 1e-4 of the weight.
        prop_assert!((r.total_mean_n - w).abs() <= 1e-4 * w, "mean total {} vs weight {}", r.total_mean_n, w);
    }
}
