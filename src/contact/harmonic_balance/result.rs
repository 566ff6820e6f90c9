//! The results of a harmonic-balance curve: per point the contact forces of
//! every column (harmonics, max, min, mean), its stability, and for the
//! curve its turning points, located resonance, sweep peaks and status.

use crate::contact::resonance::BandEdge;
use serde::{Deserialize, Serialize};

/// One periodic solution on the curve.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HbPoint {
    /// Frequency \[Hz\].
    pub f_hz: f64,
    /// Scaled arclength from the first point [-].
    pub arclength: f64,
    /// Per column, first-harmonic amplitude of the contact force `F_T,i` \[N\].
    pub column_first_harmonic_n: Vec<f64>,
    /// Per column, amplitudes `√(a_h² + b_h²)` of harmonics `h = 1..=H` of `F_T,i` \[N\].
    pub column_harmonics_n: Vec<Vec<f64>>,
    /// Per column, largest contact force over the period \[N\].
    pub column_max_n: Vec<f64>,
    /// Per column, smallest contact force over the period \[N\].
    pub column_min_n: Vec<f64>,
    /// Per column, mean contact force \[N\].
    pub column_mean_n: Vec<f64>,
    /// `max_i` first harmonic \[N\].
    pub peak_first_harmonic_n: f64,
    /// Branch: 0 for the first, incremented at every turning point.
    pub branch: usize,
    /// Whether the periodic solution is stable (see [`HbPoint::stability_source`]).
    pub stable: bool,
    /// How `stable` was obtained.
    pub stability_source: StabilitySource,
    /// Largest Floquet multiplier modulus, where computed at this point.
    pub floquet_max_multiplier: Option<f64>,
    /// Newton iterations of the corrector.
    pub newton_iterations: usize,
    /// Whether tissue reached compression ratio 0.95 during the period.
    pub tissue_bottoming_out: bool,
    /// Largest tissue compression ratio `δ_T / T⁰` of any column during the period \[-\].
    pub tissue_max_compression_ratio: f64,
}

/// The origin of a point's stability flag.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StabilitySource {
    /// Floquet multipliers computed at this point.
    Floquet,
    /// Carried along the branch from a point with Floquet multipliers:
    /// stability changes only at a bifurcation, and the turning points are
    /// the bifurcations the continuation detects.
    Branch,
    /// No stability analysis ran ([`super::StabilityMode::Off`]): `stable`
    /// is `true` by convention and carries no information.
    NotComputed,
}

/// A turning point (fold) of the curve, where `df/ds` changes sign.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TurningPoint {
    /// Frequency of the fold, interpolated \[Hz\].
    pub f_hz: f64,
    /// Peak first harmonic there \[N\].
    pub peak_first_harmonic_n: f64,
    /// Index of the curve point nearest the fold.
    pub index: usize,
}

/// The largest response met following the stable branches in one sweep direction.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepPeak {
    /// Frequency of the largest first harmonic on the path \[Hz\].
    pub f_hz: f64,
    /// That first harmonic (max over columns) \[N\].
    pub peak_first_harmonic_n: f64,
    /// Frequencies \[Hz\] where the path jumps to another stable branch.
    pub jumps_hz: Vec<f64>,
}

/// The continuation's maximum of the max-over-columns first harmonic.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HbResonance {
    /// Frequency \[Hz\] of the located maximum.
    pub f_hz: f64,
    /// Its value \[N\].
    pub peak_first_harmonic_n: f64,
    /// Per column first harmonic there \[N\].
    pub column_first_harmonic_n: Vec<f64>,
    /// The band edge holding the maximum, `None` when it is interior.
    pub band_edge: Option<BandEdge>,
    /// Whether the maximum lies on a stable branch.
    pub stable: bool,
}

/// How a continuation ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "status", rename_all = "snake_case")]
pub enum HbStatus {
    /// The curve spans the whole band.
    Complete,
    /// The continuation stopped at `f_hz`; the curve holds the points up to there.
    Stopped {
        /// Frequency of the last converged point \[Hz\].
        f_hz: f64,
        /// Why the continuation stopped there (no convergence, step too small, …).
        reason: String,
    },
}

/// The harmonic convergence test (see `docs/harmonic-balance.md`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HarmonicCheck {
    /// Harmonics tried, in order.
    pub tried: Vec<usize>,
    /// Largest change of any column's first harmonic, max or min force from
    /// each `H` to the next, relative to the peak first harmonic (`None`
    /// where the test could not be made: no located maximum, or a Newton failure).
    pub changes: Vec<Option<f64>>,
    /// Tolerance the chosen `H` met.
    pub tolerance: f64,
    /// Frequency of the test \[Hz\].
    pub f_hz: f64,
    /// The same change re-measured at the located resonance with twice the harmonics.
    pub at_resonance: Option<f64>,
}

/// A nonlinear frequency-response curve by harmonic balance and continuation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HbCurve {
    /// Seat acceleration amplitude \[m/s²\].
    pub amplitude_ms2: f64,
    /// Harmonics `H` of the curve.
    pub harmonics: usize,
    /// AFT samples per period `N`.
    pub samples: usize,
    /// The test that chose `H`.
    pub harmonic_check: HarmonicCheck,
    /// Points in curve order (by arclength; `f` is not monotone past a fold).
    pub points: Vec<HbPoint>,
    /// Turning points, in curve order.
    pub turning_points: Vec<TurningPoint>,
    /// The located maximum, `None` when no point converged.
    pub resonance: Option<HbResonance>,
    /// Up-sweep peak (stable branches followed from `f_min` upward).
    pub up_sweep: Option<SweepPeak>,
    /// Down-sweep peak (stable branches followed from `f_max` downward).
    pub down_sweep: Option<SweepPeak>,
    /// The hysteresis band `[f_lo, f_hi]` \[Hz\] where two stable responses
    /// coexist, `None` without folds.
    pub hysteresis_band_hz: Option<[f64; 2]>,
    /// Floquet evaluations made.
    pub floquet_evaluations: usize,
    /// How the continuation ended.
    pub status: HbStatus,
}

impl HbCurve {
    /// Whether the curve folds (has turning points).
    pub fn folds(&self) -> bool {
        !self.turning_points.is_empty()
    }
}
