//! Occupant scaling: an occupant for a person of given body mass and sitting
//! hip breadth, built from the reference occupant by stated rules
//! (`docs/occupants.md` gives their sources and assumptions).
//!
//! With the mass factor `μ = m_body / m_body,ref` and the lateral factor
//! `s = b_hip / b_hip,ref`:
//!
//! ```text
//! m_s'            = μ · m_s                          (masses scale with body mass)
//! M_Is1', M_Is2'  = μ · M_Is1, μ · M_Is2             (strip fraction and M_Is1/M_Is2 kept)
//! K_Isb'          = M_Is1' (2π f_n)² = μ · K_Isb     (f_n kept: stiffness keeps the natural frequency)
//! C_Isb'          = 2 ζ √(K_Isb' M_Is1') = μ · C_Isb (ζ kept)
//! T_i⁰'           = τ · T⁰(y_i / s)                  (tissue thickness, vertical factor τ)
//! D_i⁰'           = τ · D⁰(y_i / s)                  (clearance: the contour keeps its shape)
//! F0_i'           = mean of F0 over [y_i − p/2, y_i + p/2] / s
//! τ               = μ^(1/3)                           (default rule: isometric; an assumption)
//! ```
//!
//! `y_i = (i − 0.5) p` are the cushion's fixed column centres (pitch `p`,
//! 12 mm, 13 columns): the section is resampled there, so a wider pelvis
//! covers more columns and a narrower one fewer. `T⁰(y)` and `D⁰(y)` are the
//! piecewise-linear interpolants through the reference values at the
//! reference column centres, flat between the centre line and the first
//! centre (the section is symmetric). Beyond the last reference centre (a
//! narrower pelvis), `T⁰` keeps its edge value and `D⁰` keeps rising with its
//! edge slope (the buttock contour curves on upward), and `F0` takes the edge
//! column's value. A wider pelvis reaches beyond the cushion's 13 columns; the
//! part of its section there is not modelled, and the strip still carries
//! `0.6 m_s`.
//!
//! Scaling the reference by [`Anthropometry::reference`] gives `μ = s = τ = 1`
//! and reproduces the reference occupant bit for bit.

use super::anthropometry::{Anthropometry, REFERENCE_HIP_BREADTH_MM, SEATED_MASS_FRACTION};
use crate::occupant::{Occupant, TissueColumn};

/// How the unloaded tissue thickness (and clearance) scales: the vertical
/// factor `τ` as a function of the mass factor `μ` and lateral factor `s`.
/// No source ties soft-tissue thickness under the ischial tuberosities to
/// body mass and hip breadth, so the default is an assumption and the
/// alternatives serve to measure how much the results depend on it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TissueRule {
    /// `τ = μ^(1/3)`: a heavier person is a geometrically larger one (default).
    #[default]
    Isometric,
    /// `τ = 1`: every person has the reference's tissue thickness.
    Fixed,
    /// `τ = μ / s²`: the tissue volume under the strip scales with body mass
    /// over a seat area that scales with hip breadth squared.
    BreadthNormalised,
}

impl TissueRule {
    /// The vertical factor `τ` for mass factor `mu` and lateral factor `s`.
    pub fn factor(&self, mu: f64, s: f64) -> f64 {
        match self {
            TissueRule::Isometric => mu.cbrt(),
            TissueRule::Fixed => 1.0,
            TissueRule::BreadthNormalised => mu / (s * s),
        }
    }
}

/// The scale factors of one person relative to the reference.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScaleFactors {
    /// Mass factor `μ = m_body / m_body,ref`.
    pub mass: f64,
    /// Lateral factor `s = b_hip / b_hip,ref`.
    pub lateral: f64,
    /// Vertical (tissue) factor `τ`.
    pub tissue: f64,
}

impl ScaleFactors {
    /// The factors of `a` relative to `reference`, whose body mass is taken as
    /// `m_s / f_seat` and whose hip breadth as [`REFERENCE_HIP_BREADTH_MM`].
    pub fn of(reference: &Occupant, a: &Anthropometry, rule: TissueRule) -> ScaleFactors {
        let mass = a.body_mass_kg / (reference.seated_mass_kg / SEATED_MASS_FRACTION);
        let lateral = a.hip_breadth_mm / REFERENCE_HIP_BREADTH_MM;
        ScaleFactors {
            mass,
            lateral,
            tissue: rule.factor(mass, lateral),
        }
    }
}

/// The occupant for the person `a`, scaled from `reference` by the default
/// rules (module docs; [`TissueRule::Isometric`]). The reference occupant is
/// taken to be the person [`Anthropometry::reference`]; scaling it to that
/// person returns it unchanged, bit for bit. The occupant keeps the
/// reference's name (a [`super::Population`] names each member's occupant
/// after its label).
pub fn scale_occupant(reference: &Occupant, a: &Anthropometry) -> Occupant {
    scale_occupant_with(reference, a, TissueRule::default())
}

/// [`scale_occupant`] with a chosen tissue-thickness rule.
pub fn scale_occupant_with(reference: &Occupant, a: &Anthropometry, rule: TissueRule) -> Occupant {
    let f = ScaleFactors::of(reference, a, rule);
    let n = reference.n_columns();
    let pitch = reference.column_pitch_m;
    let centres: Vec<f64> = (0..n).map(|i| reference.column_centre_m(i)).collect();
    let thickness: Vec<f64> = reference.columns.iter().map(|c| c.thickness_m).collect();
    let clearance: Vec<f64> = reference.columns.iter().map(|c| c.clearance_m).collect();
    let f0: Vec<f64> = reference.columns.iter().map(|c| c.f0_n).collect();
    let columns = (0..n)
        .map(|i| {
            let y = reference.column_centre_m(i) / f.lateral;
            let lo = (i as f64 * pitch) / f.lateral;
            let hi = ((i + 1) as f64 * pitch) / f.lateral;
            TissueColumn {
                thickness_m: f.tissue * interpolate(&centres, &thickness, y, false),
                clearance_m: f.tissue * interpolate(&centres, &clearance, y, true),
                f0_n: cell_average(&f0, pitch, lo, hi),
            }
        })
        .collect();
    Occupant {
        seated_mass_kg: reference.seated_mass_kg * f.mass,
        columns,
        ..reference.clone()
    }
}

/// The piecewise-linear interpolant through `(xs[k], vs[k])` at `x ≥ 0`:
/// flat below `xs[0]`; beyond `xs[last]` flat, or continued with the last
/// segment's slope when `extrapolate`. Exact at the nodes (`t = 0`).
fn interpolate(xs: &[f64], vs: &[f64], x: f64, extrapolate: bool) -> f64 {
    let n = xs.len();
    if n == 1 || x <= xs[0] {
        return vs[0];
    }
    let last = n - 1;
    if x >= xs[last] {
        let slope = if extrapolate {
            (vs[last] - vs[last - 1]) / (xs[last] - xs[last - 1])
        } else {
            0.0
        };
        return vs[last] + slope * (x - xs[last]);
    }
    let k = xs.partition_point(|&c| c <= x) - 1;
    let t = (x - xs[k]) / (xs[k + 1] - xs[k]);
    vs[k] + (vs[k + 1] - vs[k]) * t
}

/// The mean over `[lo, hi]` of the piecewise-constant profile whose cell `k`
/// spans `[k p, (k + 1) p]` with value `vs[k]`; beyond the last cell the last
/// value continues. Exact when `[lo, hi]` is one cell.
fn cell_average(vs: &[f64], pitch: f64, lo: f64, hi: f64) -> f64 {
    let len = hi - lo;
    let n = vs.len();
    let mut sum = 0.0;
    for (k, &v) in vs.iter().enumerate() {
        let a = k as f64 * pitch;
        let b = (k + 1) as f64 * pitch;
        let overlap = (hi.min(b) - lo.max(a)).max(0.0);
        sum += v * (overlap / len);
    }
    let edge = n as f64 * pitch;
    let beyond = (hi - lo.max(edge)).max(0.0);
    sum + vs[n - 1] * (beyond / len)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reference() -> Occupant {
        crate::io::defaults::reference_occupant()
    }

    #[test]
    fn identity_is_bit_exact() {
        let r = reference();
        assert_eq!(scale_occupant(&r, &Anthropometry::reference()), r);
        for rule in [
            TissueRule::Isometric,
            TissueRule::Fixed,
            TissueRule::BreadthNormalised,
        ] {
            assert_eq!(
                scale_occupant_with(&r, &Anthropometry::reference(), rule),
                r,
                "{rule:?}"
            );
        }
    }

    #[test]
    fn masses_scale_with_body_mass_and_keep_the_natural_frequency() {
        let r = reference();
        let a = Anthropometry {
            body_mass_kg: 2.0 * 68.8,
            ..Anthropometry::reference()
        };
        let o = scale_occupant(&r, &a);
        // 0.75 · 137.6 kg = 103.2 kg on the seat; half strip 0.3 · 103.2 kg.
        assert!((o.seated_mass_kg - 103.2).abs() < 1e-9);
        assert!((o.m_is1_kg() - 0.3 * 103.2 * 7.6 / 8.6).abs() < 1e-9);
        assert!((o.m_is2_kg() - 0.3 * 103.2 / 8.6).abs() < 1e-9);
        assert!((o.k_isb_n_per_m() / r.k_isb_n_per_m() - 2.0).abs() < 1e-12);
        let fn_hz = (o.k_isb_n_per_m() / o.m_is1_kg()).sqrt() / (2.0 * std::f64::consts::PI);
        assert!((fn_hz - 5.0).abs() < 1e-12);
        // Isometric tissue: τ = 2^(1/3); the hip breadth is the reference's, so
        // the profile is the reference's, stretched vertically only.
        let tau = 2f64.cbrt();
        for (c, rc) in o.columns.iter().zip(&r.columns) {
            assert!((c.thickness_m - tau * rc.thickness_m).abs() < 1e-15);
            assert!((c.clearance_m - tau * rc.clearance_m).abs() < 1e-15);
            assert_eq!(c.f0_n, rc.f0_n);
        }
    }

    #[test]
    fn a_wider_pelvis_moves_the_profile_outward() {
        let r = reference();
        // s = 2: column i at y_i samples the reference at y_i/2.
        let a = Anthropometry {
            hip_breadth_mm: 2.0 * REFERENCE_HIP_BREADTH_MM,
            ..Anthropometry::reference()
        };
        let o = scale_occupant_with(&r, &a, TissueRule::Fixed);
        // Column 12 (y = 138 mm) samples y = 69 mm: between reference columns 6 (66 mm,
        // 13 mm) and 7 (78 mm, 13.5 mm), a quarter of the way: 13.125 mm.
        assert!((o.columns[11].thickness_m - 0.013125).abs() < 1e-15);
        // Column 1 (y = 6 mm) samples 3 mm, inside the flat centre: 40 mm.
        assert_eq!(o.columns[0].thickness_m, 0.040);
        // F0: column 11 spans [120, 132] mm → [60, 66] mm of reference column 6 (50 N).
        assert!((o.columns[10].f0_n - 50.0).abs() < 1e-12);
        // Column 12 spans [66, 72] mm: all reference column 7 (50 N); column 13 [72, 78]: 50 N.
        assert!((o.columns[12].f0_n - 50.0).abs() < 1e-12);
        // Column 10 spans [108, 120] → [54, 60]: reference column 5 (10 N).
        assert!((o.columns[9].f0_n - 10.0).abs() < 1e-12);
    }

    #[test]
    fn a_narrower_pelvis_continues_the_edge() {
        let r = reference();
        let a = Anthropometry {
            hip_breadth_mm: 0.5 * REFERENCE_HIP_BREADTH_MM,
            ..Anthropometry::reference()
        };
        let o = scale_occupant_with(&r, &a, TissueRule::Fixed);
        // Column 13 (150 mm) samples 300 mm: 150 mm past the last centre; the
        // clearance rises at the edge slope (22 − 16)/12 = 0.5: 22 + 75 = 97 mm.
        assert!((o.columns[12].clearance_m - 0.097).abs() < 1e-12);
        assert_eq!(o.columns[12].thickness_m, 0.058);
        assert_eq!(o.columns[12].f0_n, 10.0);
        // Column 4 (42 mm) samples 84 mm: halfway 78→90 mm between 0.5 and 2 mm clearance.
        assert!((o.columns[3].clearance_m - 0.00125).abs() < 1e-15);
        // Column 3 spans [24, 36] → [48, 72] mm: half reference column 5 (10 N), half 6 (50 N).
        assert!((o.columns[2].f0_n - 30.0).abs() < 1e-12);
    }

    #[test]
    fn tissue_rules() {
        assert!((TissueRule::Isometric.factor(8.0, 3.0) - 2.0).abs() < 1e-15);
        assert_eq!(TissueRule::Fixed.factor(8.0, 3.0), 1.0);
        assert!((TissueRule::BreadthNormalised.factor(8.0, 2.0) - 2.0).abs() < 1e-15);
    }
}
