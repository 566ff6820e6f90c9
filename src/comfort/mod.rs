//! Whole-body vibration comfort of a design (ISO 2631-1, ISO 7096).
//!
//! The seat-surface acceleration of the model is the acceleration of the
//! rigid pelvis `M_Is2` (docs/model.md §2.1): the tissue/cushion interface moves
//! with it when the tissue is stiff, and it is where a seat pad accelerometer
//! under the ischial tuberosities sits. Its transmissibility from the floor
//! (seat base) is `H(f) = ẍ2 / ẍ_s` of the linearised model.
//!
//! With the frequency weighting `W` (Wk for the vertical seat axis) and an
//! input acceleration PSD `G(f)` [(m/s²)²/Hz], over the analysis band
//! [`BAND_HZ`] = 0.5–80 Hz (ISO 2631-1's range for comfort):
//!
//! ```text
//! a_w,floor = ( ∫ |W(f)|² G(f) df )^½                 [m/s²]
//! a_w,seat  = ( ∫ |W(f)|² |H(f)|² G(f) df )^½         [m/s²]
//! SEAT      = 100 · a_w,seat / a_w,floor              [%]
//! VDV       = ( ∫ a_w(t)⁴ dt )^¼                       [m/s^1.75]
//! crest     = max |a_w(t)| / a_w                       [-]
//! ```
//!
//! - [`weighting`]: Wk, Wd, Wc as analogue responses and digital filters;
//! - [`spectra`]: ISO 7096 input classes EM1–EM9, tabulated PSDs, time histories;
//! - [`synth`]: seeded Gaussian time histories matching a PSD;
//! - [`transmissibility`]: `H(f)`, the apparent mass on the cushion, linear time response;
//! - [`measures`]: a_w, SEAT, VDV, crest factor;
//! - [`welch`]: Welch PSD and transfer estimates from records;
//! - [`assess`]: the whole assessment of one design (frequency or time domain);
//! - [`objective`]: SEAT and a_w as search objectives;
//! - [`record`]: the ISO 2631-1 evaluation of a measured record (MTVV, VDV, SEAT, H1).

pub mod assess;
pub mod measures;
pub mod objective;
pub mod record;
pub mod spectra;
pub mod synth;
pub mod transmissibility;
pub mod weighting;
pub mod welch;

/// Frequency band of every comfort integral and synthesised signal \[Hz\]
/// (ISO 2631-1 §8: 0.5–80 Hz for health and comfort).
pub const BAND_HZ: (f64, f64) = (0.5, 80.0);

/// Errors of the comfort computations (bad parameters or inputs, never numerics).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ComfortError {
    /// Unknown weighting name.
    #[error("unknown frequency weighting '{0}' (known: Wk, Wd, Wc)")]
    UnknownWeighting(String),
    /// Unknown ISO 7096 class name.
    #[error("unknown ISO 7096 input class '{0}' (known: EM1 … EM9)")]
    UnknownClass(String),
    /// A tabulated PSD is unusable.
    #[error("PSD: {0}")]
    BadPsd(String),
    /// A time history or sampling choice is unusable.
    #[error("time history: {0}")]
    BadSampling(String),
    /// Another parameter is unusable.
    #[error("{0}")]
    BadParameter(String),
    /// The nonlinear contact simulation failed.
    #[error("nonlinear simulation: {0}")]
    Contact(crate::contact::ContactError),
}

impl From<crate::contact::ContactError> for ComfortError {
    fn from(e: crate::contact::ContactError) -> Self {
        ComfortError::Contact(e)
    }
}
