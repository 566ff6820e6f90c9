//! A body shape scaled to a person (docs/surface.md §3, "Scaled occupants").
//!
//! With the mass factor `μ`, the lateral factor `s = b_hip / 374 mm` and the
//! tissue factor `τ` of [`crate::population::scaling`], and the fore-aft
//! factor `λ = l_BP / 486 mm` (buttock–popliteal length over the reference
//! person's; `λ = 1` where the length is unknown):
//!
//! ```text
//! strip section, body masses  = scale_occupant(strip, a)   (μ, s, τ)
//! b/2', x_t', w_t'            = s · (b/2, x_t, w_t)         lateral
//! T⁰_t', d_t', h'             = τ · (T⁰_t, d_t, h)          vertical (tissue)
//! l'                          = λ · l                       the thighs' length
//! y_IT', y_t', ρ              kept                          the pelvis against the seat back
//! f_load, f0_t                kept
//! ```
//!
//! The buttock–popliteal length runs from the rearmost point of the
//! buttocks, against the back of the seat, to the back of the knee; the
//! pelvis (the tuberosities 120 mm ahead of the seat back, the band's front
//! edge where the thighs begin, the buttocks' fore-aft curvature) keeps its
//! place and the femur carries the difference, so the body ends at `λ l`.
//! A longer person covers the rows whose centres lie within `λ l` of the
//! back. The reference person ([`Anthropometry::reference`]) has
//! `μ = s = τ = λ = 1` and gets the reference shape back bit for bit; a
//! person without a buttock–popliteal length keeps every fore-aft dimension.

use super::shape::SurfaceShape;
use crate::population::scaling::{scale_occupant, ScaleFactors, TissueRule};
use crate::population::{Anthropometry, REFERENCE_BUTTOCK_POPLITEAL_MM};

/// The fore-aft factor `λ = l_BP / l_BP,ref` of `a` (`l_BP,ref` = 486 mm,
/// [`REFERENCE_BUTTOCK_POPLITEAL_MM`]); 1 when the length is unknown.
pub fn fore_aft_factor(a: &Anthropometry) -> f64 {
    a.buttock_popliteal_length_mm
        .map_or(1.0, |l| l / REFERENCE_BUTTOCK_POPLITEAL_MM)
}

/// The body shape `reference` scaled to the person `a` (module docs; the
/// tissue rule [`TissueRule::Isometric`]). Keeps the reference's name.
pub fn scale_shape(reference: &SurfaceShape, a: &Anthropometry) -> SurfaceShape {
    let f = ScaleFactors::of(&reference.strip, a, TissueRule::default());
    let fore_aft = fore_aft_factor(a);
    SurfaceShape {
        strip: scale_occupant(&reference.strip, a),
        half_breadth_m: reference.half_breadth_m * f.lateral,
        thigh_axis_m: reference.thigh_axis_m * f.lateral,
        thigh_half_width_m: reference.thigh_half_width_m * f.lateral,
        thigh_thickness_m: reference.thigh_thickness_m * f.tissue,
        thigh_clearance_m: reference.thigh_clearance_m * f.tissue,
        thigh_rise_m: reference.thigh_rise_m * f.tissue,
        length_m: reference.length_m * fore_aft,
        ..reference.clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reference_person_and_unknown_length_keep_the_shape() {
        let r = crate::io::defaults::reference_surface_shape().0;
        assert_eq!(scale_shape(&r, &Anthropometry::reference()), r);
        let no_length = Anthropometry {
            buttock_popliteal_length_mm: None,
            ..Anthropometry::reference()
        };
        assert_eq!(scale_shape(&r, &no_length), r);
        let long = Anthropometry {
            buttock_popliteal_length_mm: Some(534.6),
            ..Anthropometry::reference()
        };
        // 534.6 / 486 = 1.1: the body ends at 1.1 · 486 mm = 534.6 mm.
        assert!((scale_shape(&r, &long).length_m - 0.5346).abs() < 1e-15);
    }
}
