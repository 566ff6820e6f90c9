//! The nested, bracketed static solve: slower than the coupled Newton of
//! [`super::statics_newton`], but it cannot diverge. It is the fallback when
//! the coupled iteration does not converge, and the reference that iteration
//! is tested against.
//!
//! Two nested scalar solves, both by the bracketed Newton of
//! [`crate::numerics::root`] with its bisection guard (Newton is replaced by
//! bisection when the bracket has not halved in two steps):
//!
//! - **column level**: for a drop `d`, the contact force `F_i` solves
//!   `d_i(F_i) = d` with `d_i(F)` from
//!   [`super::statics_column::drop_for_force`], strictly increasing, and
//!   `dd_i/dF = 1/k_T + Σ_j L_j/(A σ'_j)`, on the finite bracket
//!   `[0, 2 W]` (`W` the weight carried): no column carries more than `W` at
//!   equilibrium, and a column that would need more than `2 W` to reach `d`
//!   is given `2 W`, which makes the pelvis residual positive as the true
//!   force would. `d_i(F)` is S-shaped (the foam's plateau), where plain
//!   Newton can cycle between two points; the guard ends such a cycle;
//! - **pelvis level**: the drop solves `Σ_i F_i(d) = W = (M_Is1 + M_Is2) g` on
//!   `[min_i d0_i, ∞)` with `dF_i/dd = 1/(dd_i/dF)`.
//!
//! Both functions are monotone, so a bracket always exists; any status other
//! than converged is returned as an error naming the level and the column.

use super::statics_column::{drop_for_force, Equilibrium, Prepared, Warm};
use super::system::{ContactError, ContactSystem, MAX_LAYERS};
use crate::numerics::root::{newton_bracketed, RootFailure, RootSettings, RootStatus};

/// Contact force \[N\] of column `i` at drop `d` \[m\] and `dF/dd` \[N/m\]
/// (`d0` is the drop at first contact), solved on the finite bracket
/// `[0, cap]` \[N\]. When the column needs more than `cap` to reach `d`, it
/// returns `cap` with the slope there: any force above the weight makes the
/// pelvis level's residual positive all the same, so with `cap` above the
/// weight the pelvis root is unchanged, and no unbounded expansion is needed.
#[allow(clippy::too_many_arguments)]
fn force_at_drop(
    sys: &ContactSystem,
    prep: &Prepared,
    i: usize,
    loads: &[f64; MAX_LAYERS],
    d0: f64,
    d: f64,
    cap: f64,
    warm: &mut Warm,
) -> Result<(f64, f64), ContactError> {
    if d <= d0 {
        warm.force = 0.0;
        return Ok((0.0, 0.0));
    }
    let settings = RootSettings {
        f_tol: 1e-14 * (1.0 + d.abs()),
        x_tol: 1e-13,
        max_iterations: COLUMN_ITERATIONS,
        x_max: cap,
        growth: 3.0,
        min_growth_step: 1.0,
        // The drop-force curve is S-shaped (the foam's plateau), where plain
        // Newton can cycle between two points inside the bracket; bisection
        // takes over whenever the bracket fails to halve in two steps.
        bisect_when_slow: true,
    };
    // Warm start from the last force, else from an even share of the weight.
    let f0 = if warm.force > 0.0 && warm.force < cap {
        warm.force
    } else {
        sys.weight_n() / sys.n_columns() as f64
    };
    let mut inner: Option<ContactError> = None;
    let r = newton_bracketed(
        |f| match drop_for_force(sys, prep, i, loads, f, warm) {
            Ok((di, ddi)) => (di - d, ddi),
            Err(e) => {
                inner = Some(e);
                (f64::NAN, f64::NAN)
            }
        },
        f0,
        0.0,
        cap,
        &settings,
    );
    if let Some(e) = inner {
        return Err(e);
    }
    if r.status == RootStatus::NoBracket {
        // d_i(cap) < d: the column would carry more than `cap`.
        let (_, dd) = drop_for_force(sys, prep, i, loads, cap, warm)?;
        warm.force = cap;
        return Ok((cap, 1.0 / dd));
    }
    let f = r
        .into_result()
        .map_err(|failure| ContactError::StaticRoot {
            column: Some(i + 1),
            what: "column force at a drop",
            failure,
        })?;
    warm.force = f;
    Ok((f, 1.0 / r.df))
}

/// Most evaluations of the column-level solve: with the bisection guard the
/// bracket `[0, cap]` halves at least every three steps, and about 45
/// halvings take it from `cap` to its tolerance.
const COLUMN_ITERATIONS: usize = 200;

/// The column-force cap of [`force_at_drop`] as a multiple of the weight.
const FORCE_CAP_PER_WEIGHT: f64 = 2.0;

/// Solves the pelvis level from the drop `lo + 0.01 m`, `lo` the first
/// contact. `loads`, `d0`: per column, as in [`super::statics_column`];
/// `warm` holds the strains under the cushion's own weight.
pub(crate) fn solve(
    sys: &ContactSystem,
    prep: &Prepared,
    loads: &[[f64; MAX_LAYERS]],
    d0: &[f64],
    warm: &mut [Warm],
) -> Result<Equilibrium, ContactError> {
    let n = sys.n_columns();
    let weight = sys.weight_n();
    let lo = d0.iter().cloned().fold(f64::INFINITY, f64::min);
    let cap = FORCE_CAP_PER_WEIGHT * weight;
    let mut forces = vec![0.0; n];
    let mut inner: Option<ContactError> = None;
    let settings = RootSettings {
        f_tol: 1e-11 * weight,
        x_tol: 1e-15,
        max_iterations: 200,
        x_max: 1e100,
        growth: 2.0,
        min_growth_step: 1e-3,
        bisect_when_slow: true,
    };
    let total_minus_weight = |d: f64| {
        let mut total = 0.0;
        let mut slope = 0.0;
        for i in 0..n {
            match force_at_drop(sys, prep, i, &loads[i], d0[i], d, cap, &mut warm[i]) {
                Ok((f, k)) => {
                    forces[i] = f;
                    total += f;
                    slope += k;
                }
                Err(e) => {
                    inner = Some(e);
                    return (f64::NAN, f64::NAN);
                }
            }
        }
        (total - weight, slope)
    };
    let r = newton_bracketed(total_minus_weight, lo + 0.01, lo, f64::INFINITY, &settings);
    if let Some(e) = inner {
        return Err(e);
    }
    match r.status {
        // A collapsed bracket is accepted only with a small force residual.
        RootStatus::Converged { iterations } if r.f.abs() <= 1e-7 * weight => {
            let strain = warm.iter().map(|w| w.strain).collect();
            Ok(Equilibrium {
                drop_m: r.x,
                forces_n: forces,
                strain,
                iterations,
            })
        }
        RootStatus::Converged { iterations } => Err(ContactError::StaticNotConverged {
            iterations,
            residual_n: r.f,
        }),
        RootStatus::IterationLimit => Err(ContactError::StaticNotConverged {
            iterations: settings.max_iterations,
            residual_n: r.f,
        }),
        status => Err(ContactError::StaticRoot {
            column: None,
            what: "pelvis drop",
            failure: RootFailure {
                status,
                x: r.x,
                f: r.f,
            },
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cushion::{Design, Geometry};
    use crate::materials::{Material, MaterialLibrary, StressStrainLaw};

    /// The embedded library plus `STIFFER`: MAT3 with its stress scaled by `k` at every strain.
    fn library_with_stiffer(k: f64) -> MaterialLibrary {
        let mut lib = crate::io::defaults::embedded_library();
        let base = lib.get("MAT3").unwrap().clone();
        let StressStrainLaw::Analytic(mut a) = base.law else {
            panic!("MAT3 is analytic")
        };
        a.a_m_pa *= k;
        a.e_pa *= k;
        a.b_pa *= k;
        lib.insert(Material {
            name: "STIFFER".into(),
            law: StressStrainLaw::Analytic(a),
            ..base
        });
        lib
    }

    /// The case `stiffer_material_in_one_column_never_lowers_its_force`
    /// (tests/library/properties.rs) found: flat, one 38.55 mm layer, column 9 of
    /// MAT3 stiffened 6.95 times.
    fn property_case() -> (Design, MaterialLibrary) {
        let mats = [
            "MAT1", "MAT1", "MAT2", "MAT2", "MAT2", "MAT2", "MAT2", "MAT3", "STIFFER", "MAT1",
            "MAT3", "MAT1", "MAT3",
        ];
        let mut d = Design::uniform(
            "prop",
            Geometry::Flat,
            &[("MAT3", 0.038551483229092874)],
            13,
        );
        d.layers[0].materials = mats.iter().map(|m| m.to_string()).collect();
        (d, library_with_stiffer(6.946621863919596))
    }

    fn setup(
        d: &Design,
        lib: &MaterialLibrary,
    ) -> (
        ContactSystem,
        Prepared,
        Vec<[f64; MAX_LAYERS]>,
        Vec<f64>,
        Vec<Warm>,
    ) {
        let sys = ContactSystem::new(&crate::io::defaults::reference_occupant(), d, lib).unwrap();
        let prep = Prepared::new(&sys);
        let n = sys.n_columns();
        let mut warm = vec![
            Warm {
                force: 0.0,
                strain: [0.0; MAX_LAYERS]
            };
            n
        ];
        let (mut loads, mut d0) = (vec![], vec![]);
        for (i, w) in warm.iter_mut().enumerate() {
            let l = crate::contact::statics_column::piece_loads(&sys, i);
            d0.push(drop_for_force(&sys, &prep, i, &l, 0.0, w).unwrap().0);
            loads.push(l);
        }
        (sys, prep, loads, d0, warm)
    }

    /// Plain bisection of the increasing `g` on `[lo, hi]` (`g(lo) ≤ 0 < g(hi)`), 200 halvings.
    fn bisect(mut g: impl FnMut(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
        for _ in 0..200 {
            let m = 0.5 * (lo + hi);
            if g(m) > 0.0 {
                hi = m
            } else {
                lo = m
            }
        }
        0.5 * (lo + hi)
    }

    /// Column force at drop `d` by bisection of `d_i(F) − d` alone (no Newton at this level).
    fn force_by_bisection(
        sys: &ContactSystem,
        prep: &Prepared,
        i: usize,
        loads: &[f64; MAX_LAYERS],
        d: f64,
    ) -> f64 {
        let mut w = Warm {
            force: 0.0,
            strain: [0.0; MAX_LAYERS],
        };
        let mut g = |f: f64| drop_for_force(sys, prep, i, loads, f, &mut w).unwrap().0 - d;
        let mut hi = 1.0;
        while g(hi) <= 0.0 {
            hi *= 2.0;
        }
        bisect(g, 0.0, hi)
    }

    #[test]
    fn the_column_solve_that_cycled_converges_to_the_bisection_value() {
        // Column 9 at this drop, inside the full solve of the property case:
        // plain Newton on [0, ∞) alternated between 31.96 N and 139.13 N for
        // 190 of its 200 iterations (the S-shaped drop-force curve of the
        // stiffened MAT3) and ended at the iteration limit. Here the column
        // solve alone, from that warm start, against bisection.
        let (d, lib) = property_case();
        let (sys, prep, loads, d0, mut warm) = setup(&d, &lib);
        let (i, drop) = (8, 4.977995452576031e-2);
        let cap = FORCE_CAP_PER_WEIGHT * sys.weight_n();
        warm[i].force = 31.959_489_318_340_644;
        let (f, k) =
            force_at_drop(&sys, &prep, i, &loads[i], d0[i], drop, cap, &mut warm[i]).unwrap();
        let want = force_by_bisection(&sys, &prep, i, &loads[i], drop);
        assert!(
            (f - want).abs() <= 1e-9 * want,
            "{f} N vs bisection {want} N"
        );
        assert!((f - 73.672).abs() < 1e-3, "{f}");
        // dF/dd against a central difference of the bisection values.
        let h = 1e-7;
        let fd = (force_by_bisection(&sys, &prep, i, &loads[i], drop + h)
            - force_by_bisection(&sys, &prep, i, &loads[i], drop - h))
            / (2.0 * h);
        assert!((k - fd).abs() <= 1e-4 * fd, "{k} vs {fd} N/m");
    }

    #[test]
    fn a_drop_beyond_the_columns_reach_gives_the_cap() {
        // The drop of a column is bounded (tissue and foam compress at most
        // to their thickness): one metre is beyond any column's reach.
        let (d, lib) = property_case();
        let (sys, prep, loads, d0, mut warm) = setup(&d, &lib);
        let cap = FORCE_CAP_PER_WEIGHT * sys.weight_n();
        let (f, k) =
            force_at_drop(&sys, &prep, 0, &loads[0], d0[0], 1.0, cap, &mut warm[0]).unwrap();
        assert_eq!(f, cap);
        assert!(k.is_finite() && k > 0.0, "{k}");
        // At first contact and above it, no force.
        assert_eq!(
            force_at_drop(&sys, &prep, 0, &loads[0], d0[0], d0[0], cap, &mut warm[0]).unwrap(),
            (0.0, 0.0)
        );
    }

    #[test]
    fn the_property_case_solves_and_matches_a_bisection_equilibrium() {
        // Before the bisection guard and the finite bracket, both the default
        // and the bracketed solve of this case ended in
        // `StaticRoot { column: 9, "column force at a drop", IterationLimit }`.
        // The equilibrium by nested bisection alone (pelvis drop and every
        // column force), an independent computation of the same equations.
        let (d, lib) = property_case();
        let (sys, prep, loads, d0, _) = setup(&d, &lib);
        let w = sys.weight_n();
        let lo = d0.iter().cloned().fold(f64::INFINITY, f64::min);
        let total = |x: f64| -> f64 {
            (0..sys.n_columns())
                .filter(|&i| x > d0[i])
                .map(|i| force_by_bisection(&sys, &prep, i, &loads[i], x))
                .sum()
        };
        let mut hi = lo + 1e-3;
        while total(hi) <= w {
            hi = lo + 2.0 * (hi - lo);
        }
        let drop = bisect(|x| total(x) - w, lo, hi);
        let st = crate::contact::statics::solve_static_bracketed(&sys).unwrap();
        assert!(
            (-st.x2_m - drop).abs() < 1e-10,
            "drop {} m vs bisection {drop} m",
            -st.x2_m
        );
        for i in 0..sys.n_columns() {
            let want = if drop > d0[i] {
                force_by_bisection(&sys, &prep, i, &loads[i], drop)
            } else {
                0.0
            };
            assert!(
                (st.column_forces_n[i] - want).abs() < 1e-6,
                "column {}: {} vs {want} N",
                i + 1,
                st.column_forces_n[i]
            );
        }
        assert!((st.column_forces_n.iter().sum::<f64>() - w).abs() < 1e-7 * w);
        // The default path (coupled Newton, then this solve) gives the same.
        let fast = crate::contact::statics::solve_static(&sys).unwrap();
        assert!((fast.x2_m - st.x2_m).abs() < 1e-10);
    }
}
