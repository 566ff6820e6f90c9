//! The nonlinear frequency response by harmonic balance with continuation.
//!
//! The periodic response of docs/model.md §2.3 under `ẍ_s = a sin ωt` is a
//! truncated Fourier series of `H` harmonics per degree of freedom, found by
//! Newton on the coefficients with the push-only element forces evaluated in
//! the time domain (alternating frequency–time, AFT), and followed over
//! frequency by pseudo-arclength continuation, around turning points. Every
//! point carries its stability (Floquet multipliers from one period of time
//! integration, carried along each branch between turning points).
//! `docs/harmonic-balance.md` gives the method, the convergence test of `H`,
//! the agreement with time integration and which value each output carries.
//!
//! - `fourier`: the series layout and the AFT transforms (rustfft);
//! - `model`: the residual, its Jacobian, the structured (column-condensed) solve;
//! - `newton`: Newton at fixed frequency and the pseudo-arclength corrector;
//! - `continuation`: the curve, turning points, located maximum, sweep peaks;
//! - `stability`: Floquet multipliers;
//! - `measure`: contact forces of a solution (harmonics, max, min, mean);
//! - [`result`]: the result types.
//!
//! The time integration of [`crate::contact::nonlinear`] stays the reference
//! docs/model.md §2.4 defines (from rest to a steady cycle); this module is the
//! curve, its folds and its branches around it.

pub(crate) mod continuation;
pub(crate) mod fourier;
pub(crate) mod measure;
pub(crate) mod model;
pub(crate) mod newton;
pub mod result;
pub(crate) mod stability;

use crate::contact::dynamics_error::DynamicsError;
use crate::contact::statics::StaticSolution;
use crate::contact::system::{ContactError, ContactSystem};
use continuation::{
    assign_stability, check_record, continue_curve, harmonic_change, linear_peak_hz,
    locate_maximum, resonance, sweep_peak, turning_points, x_reference,
};
pub use result::{
    HarmonicCheck, HbCurve, HbPoint, HbResonance, HbStatus, StabilitySource, SweepPeak,
    TurningPoint,
};
use serde::{Deserialize, Serialize};

/// Where the Floquet multipliers are computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StabilityMode {
    /// No stability analysis: every point is taken as stable.
    Off,
    /// At the middle point of each branch between turning points, carried
    /// along the branch (stability changes only at a bifurcation).
    #[default]
    PerBranch,
    /// At every point of the curve.
    EveryPoint,
}

/// Options of a harmonic-balance curve. Build with `..Default::default()`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct HbOptions {
    /// Seat acceleration amplitude `a` \[m/s²\] (default 1).
    pub amplitude_ms2: f64,
    /// Harmonics of the first curve (default 5).
    pub harmonics: usize,
    /// Most harmonics the convergence test may double to (default 64).
    pub max_harmonics: usize,
    /// Convergence test: the largest change of any column's first harmonic,
    /// max or min force from `H` to `2H` at the located resonance, relative to
    /// the peak first harmonic, must be at most this (default 1e-3).
    pub harmonic_tol: f64,
    /// Least AFT samples per period (default 32; always ≥ 4H + 2, a power of two).
    pub min_samples: usize,
    /// Newton tolerance on the largest coefficient correction \[m\] (default 1e-9).
    pub newton_tol_m: f64,
    /// Most Newton iterations per solve (default 12).
    pub newton_max_iter: usize,
    /// First continuation step (scaled arclength, default 0.02).
    pub ds_init: f64,
    /// Smallest step before the continuation stops (default 1e-5).
    pub ds_min: f64,
    /// Largest step (default 0.3).
    pub ds_max: f64,
    /// Largest frequency step \[Hz\] (default 1).
    pub df_max_hz: f64,
    /// A step is refused when the cosine between successive tangents is
    /// below this (default 0.9).
    pub min_tangent_cos: f64,
    /// Most points (default 5000).
    pub max_points: usize,
    /// Stability analysis (default per branch).
    pub stability: StabilityMode,
}

impl Default for HbOptions {
    fn default() -> Self {
        HbOptions {
            amplitude_ms2: 1.0,
            harmonics: 5,
            max_harmonics: 64,
            harmonic_tol: 1e-3,
            min_samples: 32,
            newton_tol_m: 1e-9,
            newton_max_iter: 12,
            ds_init: 0.02,
            ds_min: 1e-5,
            ds_max: 0.3,
            df_max_hz: 1.0,
            min_tangent_cos: 0.9,
            max_points: 5000,
            stability: StabilityMode::PerBranch,
        }
    }
}

fn check(f_min: f64, f_max: f64, o: &HbOptions) -> Result<(), DynamicsError> {
    let bad = |m: String| Err(DynamicsError::InvalidInput(m));
    if !(f_min.is_finite() && f_max.is_finite() && f_min > 0.0 && f_max > f_min) {
        return bad(format!(
            "harmonic balance band [{f_min}, {f_max}] Hz must be positive, finite and increasing"
        ));
    }
    if !(o.amplitude_ms2.is_finite() && o.amplitude_ms2 > 0.0) {
        return bad(format!(
            "amplitude_ms2 = {} must be positive and finite",
            o.amplitude_ms2
        ));
    }
    if o.harmonics == 0 || o.max_harmonics < o.harmonics || o.max_harmonics > 256 {
        return bad(format!(
            "harmonics: need 1 ≤ harmonics ({}) ≤ max_harmonics ({}) ≤ 256",
            o.harmonics, o.max_harmonics
        ));
    }
    for (what, v) in [
        ("harmonic_tol", o.harmonic_tol),
        ("newton_tol_m", o.newton_tol_m),
        ("ds_init", o.ds_init),
        ("ds_min", o.ds_min),
        ("ds_max", o.ds_max),
        ("df_max_hz", o.df_max_hz),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return bad(format!("{what} = {v} must be positive and finite"));
        }
    }
    if !(o.ds_min <= o.ds_init && o.ds_init <= o.ds_max) {
        return bad(format!(
            "steps: need ds_min ({}) ≤ ds_init ({}) ≤ ds_max ({})",
            o.ds_min, o.ds_init, o.ds_max
        ));
    }
    if o.newton_max_iter == 0 || o.max_points < 2 || o.min_samples > 1 << 16 {
        return bad(
            "newton_max_iter ≥ 1, max_points ≥ 2 and min_samples ≤ 65536 are required".into(),
        );
    }
    Ok(())
}

/// The nonlinear frequency-response curve of `sys` about the static solution
/// `st` over `[f_min_hz, f_max_hz]`: continuation at `H` harmonics, the
/// located maximum, the convergence test at it (`H` doubled and the curve
/// recomputed until the test passes or `max_harmonics` is reached), the
/// turning points, stability, sweep peaks and hysteresis band. Bad options are
/// an error; a continuation that stops is a [`HbStatus::Stopped`] in the result.
pub fn hb_curve(
    sys: &ContactSystem,
    st: &StaticSolution,
    f_min_hz: f64,
    f_max_hz: f64,
    opts: &HbOptions,
) -> Result<HbCurve, ContactError> {
    Ok(hb_curve_states(sys, st, f_min_hz, f_max_hz, opts)?.0)
}

/// [`hb_curve`] with the Fourier coefficients of every point (the layout of
/// [`model::HbModel`] at the curve's `H`), in the order of the points.
pub(crate) fn hb_curve_states(
    sys: &ContactSystem,
    st: &StaticSolution,
    f_min_hz: f64,
    f_max_hz: f64,
    opts: &HbOptions,
) -> Result<(HbCurve, Vec<continuation::State>), ContactError> {
    check(f_min_hz, f_max_hz, opts)?;
    let a = opts.amplitude_ms2;
    let f_lin = linear_peak_hz(sys, st, f_min_hz, f_max_hz);
    let x_ref = x_reference(sys, st, f_lin, a);
    let mut h = opts.harmonics;
    let mut tried = Vec::new();
    let mut changes = Vec::new();
    loop {
        let mut run = continue_curve(sys, st, f_min_hz, f_max_hz, h, x_ref, opts);
        let k = locate_maximum(sys, &mut run, h, x_ref, f_min_hz, f_max_hz, opts);
        tried.push(h);
        let ch = k.and_then(|k| harmonic_change(sys, &run.states[k], h, opts));
        changes.push(ch);
        let pass = ch.is_some_and(|c| c <= opts.harmonic_tol);
        if !pass && 2 * h <= opts.max_harmonics && ch.is_some() {
            h *= 2;
            continue;
        }
        let evals = if opts.stability == StabilityMode::Off {
            0
        } else {
            assign_stability(sys, &mut run, h, a, opts.stability)
        };
        let k = k.map(|_| {
            (0..run.points.len())
                .max_by(|&i, &j| {
                    run.points[i]
                        .peak_first_harmonic_n
                        .total_cmp(&run.points[j].peak_first_harmonic_n)
                })
                .expect("non-empty")
        });
        let tps = turning_points(&run.points, &run.states);
        for (b, &(a0, b0)) in continuation::segments(&run.states).iter().enumerate() {
            for p in &mut run.points[a0..=b0] {
                p.branch = b;
            }
        }
        let up = sweep_peak(&run.points, &run.states, true);
        let down = sweep_peak(&run.points, &run.states, false);
        let jumps: Vec<f64> = up
            .iter()
            .chain(down.iter())
            .flat_map(|s| s.jumps_hz.iter().cloned())
            .collect();
        let band = if jumps.len() >= 2 {
            let lo = jumps.iter().cloned().fold(f64::INFINITY, f64::min);
            let hi = jumps.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
            (hi > lo).then_some([lo, hi])
        } else {
            None
        };
        let mut check = check_record(tried, changes, opts.harmonic_tol, f_lin);
        if let Some(k) = k {
            check.f_hz = run.points[k].f_hz;
        }
        check.at_resonance = ch;
        let curve = HbCurve {
            amplitude_ms2: a,
            harmonics: h,
            samples: run.samples,
            harmonic_check: check,
            resonance: k.map(|k| resonance(&run.points, k, f_min_hz, f_max_hz)),
            turning_points: tps,
            up_sweep: up,
            down_sweep: down,
            hysteresis_band_hz: band,
            floquet_evaluations: evals,
            status: run.status,
            points: run.points,
        };
        return Ok((curve, run.states));
    }
}
