//! Nonlinear harmonic response: time integration of docs/model.md §2.3 from static
//! equilibrium to a steady cycle (docs/model.md §2.4), sweeps over frequency, and
//! runs driven by a sampled seat acceleration.
//!
//! - [`harmonic_response`]: one frequency, `ẍ_s = a sin ωt`, integrated until
//!   the cycle repeats; per column max, min, mean and first-harmonic
//!   amplitude `|(2/T)∫F e^{−jωt} dt|` of the contact force `F_T,i` \[N\].
//! - [`nonlinear_sweep`]: every frequency in parallel (rayon), results in
//!   input order and independent of the thread count (each frequency is a
//!   self-contained deterministic run); the nonlinear resonance is the `f`
//!   with the largest max-over-columns first harmonic.
//! - [`time_history`]: a sampled seat acceleration from rest.
//!
//! The integrator (L-stable SDIRK2, condensed Newton, located contact closings) is
//! in [`super::integrator`], the cycle statistics and steady-state test in
//! [`super::harmonic`]; `docs/integrator.md` gives the reasons and the accuracy.

pub use super::dynamics_error::DynamicsError;
use super::harmonic::run_harmonic;
pub use super::harmonic::{HarmonicOptions, HarmonicResult, HarmonicStart};
use super::resonance::{BandEdge, Resonance};
use super::statics::StaticSolution;
use super::system::{ContactError, ContactSystem};
pub use super::time_history::TimeHistoryResult;
use super::time_history::{run_time_history, TimeHistoryOptions};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// A nonlinear sweep over frequency (docs/model.md §2.4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NonlinearSweep {
    /// Frequencies \[Hz\].
    pub frequencies_hz: Vec<f64>,
    /// Per frequency, per column max force \[N\].
    pub column_max_n: Vec<Vec<f64>>,
    /// Per frequency, per column min force \[N\].
    pub column_min_n: Vec<Vec<f64>>,
    /// Per frequency, per column first-harmonic amplitude \[N\].
    pub column_first_harmonic_n: Vec<Vec<f64>>,
    /// Nonlinear resonance: the frequency of the largest max-over-columns
    /// first-harmonic amplitude \[Hz\]; `None` when that is the first or last
    /// frequency of the sweep (the resonance lies outside the band).
    pub resonance_hz: Option<f64>,
    /// The band edge holding the largest amplitude, when it is at one.
    pub resonance_band_edge: Option<BandEdge>,
    /// Frequency of the largest first-harmonic amplitude in the sweep \[Hz\].
    pub peak_frequency_hz: f64,
    /// That amplitude \[N\].
    pub peak_first_harmonic_n: f64,
    /// Per-frequency details (not serialised: the per-column tables above hold them).
    #[serde(skip)]
    pub points: Vec<HarmonicResult>,
}

/// Integrates docs/model.md §2.3 under `ẍ_s = a sin(2πf t)` from `opts.start`
/// until the cycle repeats (see [`HarmonicOptions::steady_rtol`]) and reports
/// the steady cycle. A refused input or a failed integration is an error
/// naming the frequency and the reason; a run that hits `max_periods` is
/// reported with `steady = false`.
pub fn harmonic_response(
    sys: &ContactSystem,
    st: &StaticSolution,
    f_hz: f64,
    opts: &HarmonicOptions,
) -> Result<HarmonicResult, ContactError> {
    Ok(run_harmonic(sys, st, f_hz, opts)?.0)
}

/// Runs [`harmonic_response`] for every frequency, in parallel with rayon,
/// and locates the nonlinear resonance (the first frequency with the largest
/// `max_i` first-harmonic amplitude). Results are in input order and do not
/// depend on the number of threads.
pub fn nonlinear_sweep(
    sys: &ContactSystem,
    st: &StaticSolution,
    frequencies_hz: &[f64],
    opts: &HarmonicOptions,
) -> Result<NonlinearSweep, ContactError> {
    if frequencies_hz.is_empty() {
        return Err(DynamicsError::InvalidInput("empty frequency list".into()).into());
    }
    let points: Vec<HarmonicResult> = frequencies_hz
        .par_iter()
        .map(|&f| harmonic_response(sys, st, f, opts))
        .collect::<Result<_, _>>()?;
    let r = nonlinear_resonance(&points);
    Ok(NonlinearSweep {
        frequencies_hz: frequencies_hz.to_vec(),
        column_max_n: points.iter().map(|p| p.column_max_n.clone()).collect(),
        column_min_n: points.iter().map(|p| p.column_min_n.clone()).collect(),
        column_first_harmonic_n: points
            .iter()
            .map(|p| p.column_first_harmonic_n.clone())
            .collect(),
        resonance_hz: r.f_hz(),
        resonance_band_edge: r.band_edge(),
        peak_frequency_hz: r.peak_frequency_hz(),
        peak_first_harmonic_n: r.peak(),
        points,
    })
}

/// The first point with the largest max-over-columns first harmonic; at a
/// band edge when it is the lowest or highest frequency swept (with fewer
/// than three frequencies, always).
fn nonlinear_resonance(points: &[HarmonicResult]) -> Resonance {
    let (mut best, mut pk) = (0, f64::NEG_INFINITY);
    for (k, p) in points.iter().enumerate() {
        let m = p
            .column_first_harmonic_n
            .iter()
            .cloned()
            .fold(f64::NEG_INFINITY, f64::max);
        if m > pk {
            pk = m;
            best = k;
        }
    }
    let fb = points[best].f_hz;
    let (lo, hi) = points
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.f_hz), b.max(p.f_hz))
        });
    if points.len() < 3 || fb <= lo {
        Resonance::AtBandEdge {
            edge: if fb >= hi && points.len() > 1 {
                BandEdge::Upper
            } else {
                BandEdge::Lower
            },
            edge_hz: fb,
            peak: pk,
        }
    } else if fb >= hi {
        Resonance::AtBandEdge {
            edge: BandEdge::Upper,
            edge_hz: fb,
            peak: pk,
        }
    } else {
        Resonance::Interior { f_hz: fb, peak: pk }
    }
}

/// Integrates from static equilibrium driven by the seat acceleration samples
/// `accel_ms2` \[m/s²\] taken every `dt_s` seconds (linear between samples; seat
/// and body at rest at `t = 0`), with the default [`TimeHistoryOptions`]
/// (substeps of at most 1 ms). Per sample it records the absolute pelvis
/// acceleration `ẍ2` and the total contact force.
pub fn time_history(
    sys: &ContactSystem,
    st: &StaticSolution,
    accel_ms2: &[f64],
    dt_s: f64,
) -> Result<TimeHistoryResult, ContactError> {
    Ok(run_time_history(
        sys,
        st,
        accel_ms2,
        dt_s,
        &TimeHistoryOptions::default(),
    )?)
}
