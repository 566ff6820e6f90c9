//! One column at rest, shared by both static solvers: the element laws
//! prepared once, the foam inverse, and the drop of a column for a given
//! contact force.
//!
//! At rest every column is a series chain, so for a pelvis drop `d = −x2` its
//! contact force `F_i` satisfies
//!
//! ```text
//! d = D_i + δ_T(F_i) + Σ_j L_j ε_j,     A σ_j(ε_j) = F_i + w_ij       [m], [N]
//! ```
//!
//! with `w_ij` the weight of the pieces down to and including `j`. The tissue
//! inverse `δ_T(F)` is in closed form; the foam inverse `ε_j(σ)` is the
//! bracketed Newton of [`crate::numerics::root`] on `σ_j(ε) − σ` over
//! `[0, ∞)`, warm-started from the last strain of that piece.

use super::fast_law::{FastLaw, FastTissue};
use super::system::{ContactError, ContactSystem, MAX_LAYERS};
use crate::numerics::root::{newton_bracketed, RootFailure, RootSettings};
use crate::occupant::GRAVITY;

/// The element laws prepared once per solve: foam laws with their powers
/// specialised and tissue laws with their constants precomputed
/// ([`super::fast_law`], same formulas as the library's).
pub(crate) struct Prepared {
    /// Per material of the system.
    pub laws: Vec<FastLaw>,
    /// Per column.
    pub tissue: Vec<FastTissue>,
}

impl Prepared {
    pub(crate) fn new(sys: &ContactSystem) -> Self {
        Prepared {
            laws: sys.materials.iter().map(|m| FastLaw::new(&m.law)).collect(),
            tissue: sys
                .columns
                .iter()
                .map(|c| FastTissue::new(&c.tissue))
                .collect(),
        }
    }
}

/// The unknowns of a static equilibrium as a solver returns them: pelvis drop
/// `d` \[m\], contact forces `F_i` \[N\], piece strains `ε_ij` and the
/// iterations used.
pub(crate) struct Equilibrium {
    pub drop_m: f64,
    pub forces_n: Vec<f64>,
    pub strain: Vec<[f64; MAX_LAYERS]>,
    pub iterations: usize,
}

/// Last contact force and piece strains of a column: the warm start of its next solve.
#[derive(Clone, Copy)]
pub(crate) struct Warm {
    pub force: f64,
    pub strain: [f64; MAX_LAYERS],
}

/// Per-column constant loads `w_ij` \[N\]: weight of the pieces above and including each.
pub(crate) fn piece_loads(sys: &ContactSystem, i: usize) -> [f64; MAX_LAYERS] {
    let mut w = [0.0; MAX_LAYERS];
    let mut acc = 0.0;
    for (j, p) in sys.columns[i].pieces().iter().enumerate() {
        acc += p.mass_kg * GRAVITY;
        w[j] = acc;
    }
    w
}

/// Root-finder settings of the foam inverse at stress `stress` \[Pa\]:
/// `|σ − stress| ≤ 1e-13 stress`, step `≤ 1e-15 (1 + ε)`, strain below 10⁶.
#[inline]
fn foam_settings(stress: f64) -> RootSettings {
    // The library's inversion, to a tighter residual.
    RootSettings {
        f_tol: 1e-13 * stress,
        ..crate::materials::law::inversion_settings(stress)
    }
}

/// Foam strain carrying `stress` \[Pa\], Newton from `guess` (cold start from
/// the initial modulus when `guess ≤ 0`), and the tangent `dσ/dε` \[Pa\] there.
#[inline]
pub(crate) fn strain_near(
    law: &FastLaw,
    stress: f64,
    guess: f64,
) -> Result<(f64, f64), RootFailure> {
    if stress <= 0.0 {
        return Ok((0.0, law.stress_and_tangent(0.0).1));
    }
    let e0 = if guess > 0.0 {
        guess
    } else {
        // σ ≈ E ε at small strain.
        let e_lin = stress / law.stress_and_tangent(1e-9).1;
        if e_lin.is_finite() && e_lin > 0.0 {
            e_lin.min(0.5)
        } else {
            0.05
        }
    };
    let f = |e: f64| {
        let (s, ds) = law.stress_and_tangent(e);
        (s - stress, ds)
    };
    let r = newton_bracketed(f, e0, 0.0, f64::INFINITY, &foam_settings(stress));
    r.into_result().map(|e| (e, r.df))
}

/// Drop `d(F)` \[m\] and `dd/dF` \[m/N\] of column `i` for contact force `force`
/// \[N\], updating the warm foam strains.
#[inline]
pub(crate) fn drop_for_force(
    sys: &ContactSystem,
    prep: &Prepared,
    i: usize,
    loads: &[f64; MAX_LAYERS],
    force: f64,
    warm: &mut Warm,
) -> Result<(f64, f64), ContactError> {
    let col = &sys.columns[i];
    let (tissue_delta, kt) = prep.tissue[i].compression_and_tangent(force);
    let mut d = col.clearance_m + tissue_delta;
    let mut dd = 1.0 / kt;
    for (j, p) in col.pieces().iter().enumerate() {
        let (e, ds) = strain_near(
            &prep.laws[p.material],
            (force + loads[j]) / col.area_m2,
            warm.strain[j],
        )
        .map_err(|failure| ContactError::StaticRoot {
            column: Some(i + 1),
            what: "foam strain of a piece",
            failure,
        })?;
        warm.strain[j] = e;
        d += p.thickness_m * e;
        dd += p.thickness_m / (col.area_m2 * ds);
    }
    Ok((d, dd))
}
