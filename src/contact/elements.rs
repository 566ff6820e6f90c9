//! Element force laws with their tangents, shared by the static, linearised
//! and nonlinear solvers.
//!
//! Every element only pushes (docs/model.md §2.3):
//!
//! ```text
//! F = max(0, F_elastic(δ) + c δ̇)   if δ > 0,   else 0        [N]
//! ```

use super::system::{Column, ContactSystem, Piece};
use crate::numerics::root::RootFailure;

/// An element's force and its partial derivatives.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ElementForce {
    /// Force `F` \[N\] (≥ 0).
    pub force_n: f64,
    /// `∂F/∂δ` \[N/m\].
    pub stiffness_n_per_m: f64,
    /// `∂F/∂δ̇` [N s/m].
    pub damping_ns_per_m: f64,
}

/// The push-only rule: `max(0, elastic + c δ̇)` while `δ > 0`, else 0, with
/// the tangents `k`, `c` of the active element.
#[inline(always)]
pub(crate) fn push_only(delta: f64, elastic: f64, k: f64, c: f64, rate: f64) -> ElementForce {
    if delta <= 0.0 {
        return ElementForce::default();
    }
    let f = elastic + c * rate;
    if f <= 0.0 {
        ElementForce::default()
    } else {
        ElementForce {
            force_n: f,
            stiffness_n_per_m: k,
            damping_ns_per_m: c,
        }
    }
}

/// Tissue element of `column`: eq. (2) + eq. (3) with compression `δ_T` \[m\]
/// and rate `δ̇_T` [m/s].
#[inline]
pub fn tissue_force(column: &Column, delta_m: f64, rate_m_s: f64) -> ElementForce {
    let (f, k) = column.tissue.force_and_tangent(delta_m);
    push_only(delta_m, f, k, column.tissue_damping_ns_per_m, rate_m_s)
}

/// Elastic force `A σ(δ/L)` \[N\] of a cushion piece and its tangent `A σ'/L` \[N/m\].
#[inline]
pub fn foam_elastic(
    sys: &ContactSystem,
    column: &Column,
    piece: &Piece,
    delta_m: f64,
) -> (f64, f64) {
    let l = piece.thickness_m;
    let (s, ds) = sys.materials[piece.material]
        .law
        .stress_and_tangent(delta_m / l);
    (column.area_m2 * s, column.area_m2 * ds / l)
}

/// Cushion piece element, eqs. (4)–(5): `A σ(δ/L) + (ηA/L) δ̇`, push only.
#[inline]
pub fn foam_force(
    sys: &ContactSystem,
    column: &Column,
    piece: &Piece,
    delta_m: f64,
    rate_m_s: f64,
) -> ElementForce {
    let (f, k) = foam_elastic(sys, column, piece, delta_m);
    push_only(delta_m, f, k, piece.damping_ns_per_m, rate_m_s)
}

/// Compression \[m\] at which a piece's elastic force equals `force_n` \[N\],
/// or the root finder's failure when the law does not reach that force.
#[inline]
pub fn foam_compression_at(
    sys: &ContactSystem,
    column: &Column,
    piece: &Piece,
    force_n: f64,
) -> Result<f64, RootFailure> {
    Ok(piece.thickness_m
        * sys.materials[piece.material]
            .law
            .strain_at(force_n / column.area_m2)?)
}
