//! Comfort measures as search objectives.

use crate::contact::LinearModel;

/// SEAT [%] of a design for the ISO 7096 input class `class` (`"EM1"`…`"EM9"`),
/// from its linearised model: weighted (Wk) r.m.s. seat-surface acceleration
/// over weighted floor acceleration, × 100.
pub fn seat_percent_linear(_lin: &LinearModel, class: &str) -> Result<f64, String> {
    Err(format!("SEAT for {class}: comfort measures are not implemented yet"))
}
