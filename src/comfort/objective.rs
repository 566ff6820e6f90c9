//! Comfort measures as search objectives, from the linearised model.
//!
//! The nine ISO 7096 classes are pre-sampled once with Wk on the
//! [`DEFAULT_QUADRATURE_POINTS`]-node log grid over [`BAND_HZ`], so one
//! objective costs one transmissibility evaluation per node:
//!
//! ```text
//! SEAT = 100 (Σ_k w_k |Wk(f_k)|² |H(f_k)|² G(f_k))^½ / (Σ_k w_k |Wk(f_k)|² G(f_k))^½   [%]
//! ```

use super::measures::{vdv_gaussian_ms175, Quadrature, WeightedInput, DEFAULT_QUADRATURE_POINTS};
use super::spectra::{InputSpectrum, Iso7096Class};
use super::transmissibility::seat_transmissibility;
use super::weighting::Weighting;
use super::BAND_HZ;
use crate::contact::LinearModel;
use std::sync::OnceLock;

static CLASSES: OnceLock<Vec<WeightedInput>> = OnceLock::new();

/// The Wk-weighted, pre-sampled input of an ISO 7096 class named `class` (`"EM1"`…`"EM9"`).
pub fn weighted_class_input(class: &str) -> Result<&'static WeightedInput, String> {
    let c = Iso7096Class::parse(class).map_err(|e| e.to_string())?;
    let all = CLASSES.get_or_init(|| {
        let q = Quadrature::log_simpson(BAND_HZ, DEFAULT_QUADRATURE_POINTS);
        Iso7096Class::ALL
            .iter()
            .map(|&c| WeightedInput::new(&InputSpectrum::Class(c), Weighting::Wk, &q))
            .collect()
    });
    Ok(&all[c as usize])
}

/// SEAT \[%\] of a design for the ISO 7096 input class `class` (`"EM1"`…`"EM9"`),
/// from its linearised model: weighted (Wk) r.m.s. seat-surface acceleration
/// over weighted floor acceleration, × 100.
pub fn seat_percent_linear(lin: &LinearModel, class: &str) -> Result<f64, String> {
    let input = weighted_class_input(class)?;
    input
        .seat_percent(|f| seat_transmissibility(lin, f))
        .map_err(|e| e.to_string())
}

/// Weighted (Wk) r.m.s. seat-surface acceleration `a_w` \[m/s²\] for the class
/// `class` at its ISO 7096 level, from the linearised model.
pub fn seat_weighted_rms_linear(lin: &LinearModel, class: &str) -> Result<f64, String> {
    let input = weighted_class_input(class)?;
    Ok(input.output_weighted_rms_ms2(|f| seat_transmissibility(lin, f)))
}

/// VDV [m/s^1.75] of the seat-surface acceleration over `duration_s` for the
/// class `class`, estimated for a Gaussian response: `a_w (3 T)^¼`
/// ([`vdv_gaussian_ms175`]).
pub fn seat_vdv_linear(lin: &LinearModel, class: &str, duration_s: f64) -> Result<f64, String> {
    if !(duration_s.is_finite() && duration_s > 0.0) {
        return Err(format!(
            "VDV duration {duration_s} s must be positive and finite"
        ));
    }
    Ok(vdv_gaussian_ms175(
        seat_weighted_rms_linear(lin, class)?,
        duration_s,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unknown_class_is_an_error_naming_it() {
        let e = weighted_class_input("EM0").unwrap_err();
        assert!(e.contains("EM0"), "{e}");
    }
}
