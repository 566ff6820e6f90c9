//! Nonlinear harmonic response: time integration of MODEL.md §2.3 from static
//! equilibrium to a steady cycle (MODEL.md §2.4).
//!
//! API fixed for the callers; the integrator is being implemented.

use super::statics::StaticSolution;
use super::system::{ContactError, ContactSystem};
use serde::{Deserialize, Serialize};

/// Options of a harmonic run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HarmonicOptions {
    /// Seat acceleration amplitude `a` [m/s²] (MODEL.md default 1).
    pub amplitude_ms2: f64,
}

impl Default for HarmonicOptions {
    fn default() -> Self {
        HarmonicOptions { amplitude_ms2: 1.0 }
    }
}

/// Steady-cycle results at one frequency.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HarmonicResult {
    /// Frequency [Hz].
    pub f_hz: f64,
    /// Per column, largest contact force over the steady cycle [N].
    pub column_max_n: Vec<f64>,
    /// Per column, smallest contact force over the steady cycle [N].
    pub column_min_n: Vec<f64>,
    /// Per column, first-harmonic amplitude of the contact force [N].
    pub column_first_harmonic_n: Vec<f64>,
    /// Per column, mean contact force over the steady cycle [N].
    pub column_mean_n: Vec<f64>,
    /// Mean of the total contact force over the steady cycle [N] (equals the weight).
    pub total_mean_n: f64,
    /// Whether steady state was detected (false: the result is from the last cycle run).
    pub steady: bool,
    /// Periods integrated.
    pub periods: usize,
    /// Whether any tissue column reached compression ratio 0.95 during the cycle.
    pub tissue_bottoming_out: bool,
}

/// A nonlinear sweep over frequency (MODEL.md §2.4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NonlinearSweep {
    /// Frequencies [Hz].
    pub frequencies_hz: Vec<f64>,
    /// Per frequency, per column max force [N].
    pub column_max_n: Vec<Vec<f64>>,
    /// Per frequency, per column min force [N].
    pub column_min_n: Vec<Vec<f64>>,
    /// Per frequency, per column first-harmonic amplitude [N].
    pub column_first_harmonic_n: Vec<Vec<f64>>,
    /// Frequency of the largest max-over-columns first-harmonic amplitude [Hz].
    pub resonance_hz: f64,
    /// That amplitude [N].
    pub peak_first_harmonic_n: f64,
    /// Per-frequency details.
    pub points: Vec<HarmonicResult>,
}

/// Integrates to a steady cycle at `f_hz` and reports it.
pub fn harmonic_response(
    _sys: &ContactSystem,
    _st: &StaticSolution,
    _f_hz: f64,
    _opts: &HarmonicOptions,
) -> Result<HarmonicResult, ContactError> {
    Err(ContactError::Occupant("nonlinear integration not implemented yet".into()))
}

/// Runs [`harmonic_response`] for every frequency (in parallel with rayon).
pub fn nonlinear_sweep(
    sys: &ContactSystem,
    st: &StaticSolution,
    frequencies_hz: &[f64],
    opts: &HarmonicOptions,
) -> Result<NonlinearSweep, ContactError> {
    let points: Vec<HarmonicResult> =
        frequencies_hz.iter().map(|&f| harmonic_response(sys, st, f, opts)).collect::<Result<_, _>>()?;
    let (mut fr, mut pk) = (0.0, f64::NEG_INFINITY);
    for p in &points {
        let m = p.column_first_harmonic_n.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        if m > pk {
            pk = m;
            fr = p.f_hz;
        }
    }
    Ok(NonlinearSweep {
        frequencies_hz: frequencies_hz.to_vec(),
        column_max_n: points.iter().map(|p| p.column_max_n.clone()).collect(),
        column_min_n: points.iter().map(|p| p.column_min_n.clone()).collect(),
        column_first_harmonic_n: points.iter().map(|p| p.column_first_harmonic_n.clone()).collect(),
        resonance_hz: fr,
        peak_first_harmonic_n: pk,
        points,
    })
}

/// Result of a run driven by a sampled seat acceleration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TimeHistoryResult {
    /// Sample interval [s].
    pub dt_s: f64,
    /// Pelvis (M_Is2) absolute acceleration at each sample [m/s²] (the seat-surface acceleration).
    pub pelvis_accel_ms2: Vec<f64>,
    /// Total contact force at each sample [N].
    pub total_force_n: Vec<f64>,
    /// Whether any tissue column reached compression ratio 0.95.
    pub tissue_bottoming_out: bool,
}

/// Integrates from static equilibrium driven by the seat acceleration samples
/// `accel_ms2` taken every `dt_s` seconds (linear between samples).
pub fn time_history(
    _sys: &ContactSystem,
    _st: &StaticSolution,
    _accel_ms2: &[f64],
    _dt_s: f64,
) -> Result<TimeHistoryResult, ContactError> {
    Err(ContactError::Occupant("nonlinear integration not implemented yet".into()))
}
