//! The nonlinear resonance of a design on a frequency grid, refined around its
//! peak (docs/model.md §2.4; docs/harmonic-balance.md, "The search's nonlinear
//! stage").
//!
//! The resonance is the grid frequency with the largest max-over-columns
//! first harmonic `A(f) = max_i |F̂_i,1(f)|` of the steady cycle integrated in
//! time, then refined on grids five times finer (`fr ± j h/5`, `j = 1..5`)
//! down to `refine_hz`, a level replacing the peak when one of its points
//! is higher. Two methods give it:
//!
//! - [`PeakMethod::Sweep`]: every frequency of every grid is integrated.
//! - [`PeakMethod::Guided`]: the harmonic-balance curve over the band comes
//!   first. When it is complete, does not fold, has a single maximum and its
//!   tissue stays 0.01 below the bottoming ratio, only the grid points
//!   around its maximum are integrated in time, from the periodic solution
//!   the curve gives there: on each side of the start point, outward, until
//!   `A` falls below `(1 − m) · best`, `m = 10 · steady_rtol` (1e-3). On a
//!   curve with one maximum a point further out is lower still, and the drop
//!   `m` is ten times the steady cycle's own error, so the points not
//!   integrated cannot hold the peak. Every
//!   integrated point is checked against the curve (`|A_time − A_hb| ≤ 0.05
//!   A_max`). When any condition fails, the method falls back to the sweep
//!   and says why.
//!
//! Both report the time integration's values; the harmonic balance only
//! chooses where to integrate and from which state.
//!
//! The measure `A(f)` is a [`ResonanceMeasure`]: the largest column first
//! harmonic above (the strip's, docs/model.md §2.4), or on a seat pan the
//! total contact force's first harmonic `mirror · |Σ_i F̂_i,1(f)|`
//! (docs/surface.md §5). The harmonic-balance curve follows the largest
//! column, so the total force is always swept (the guided method falls back,
//! saying so).

use super::harmonic::{run_harmonic_from, HarmonicOptions, HarmonicResult};
use super::harmonic_balance::continuation::State;
use super::harmonic_balance::stability::initial_state;
use super::harmonic_balance::{hb_curve_states, HbCurve, HbOptions, HbStatus, StabilityMode};
use super::integrator::BOTTOMING_RATIO;
use super::linear::frequency_grid;
use super::nonlinear::nonlinear_sweep;
use super::resonance::ResonanceMeasure;
use super::statics::StaticSolution;
use super::system::{ContactError, ContactSystem};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// The relative drop below the best that ends a walk, in units of the
/// steady-state tolerance `steady_rtol`.
pub const DROP_PER_STEADY_RTOL: f64 = 10.0;

/// Largest allowed difference between the time integration and the
/// harmonic-balance curve at an integrated point, relative to the curve's peak.
pub const AGREEMENT_TOL: f64 = 0.05;

/// Margin below the bottoming ratio the curve's tissue must keep \[-\].
pub const BOTTOMING_MARGIN: f64 = 0.01;

/// The grids of a refined nonlinear resonance \[Hz\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeakGrid {
    /// First frequency of the band's grid \[Hz\].
    pub f_min_hz: f64,
    /// Last frequency \[Hz\].
    pub f_max_hz: f64,
    /// Step of the band's grid \[Hz\].
    pub step_hz: f64,
    /// Finest refinement step \[Hz\] (0: no refinement).
    pub refine_hz: f64,
}

/// How the refined resonance is found (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PeakMethod {
    /// Harmonic balance first, time integration only around its maximum.
    #[default]
    Guided,
    /// Time integration at every frequency of every grid.
    Sweep,
}

/// The refined nonlinear resonance of a design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NonlinearPeak {
    /// Resonance \[Hz\].
    pub resonance_hz: f64,
    /// Peak of the measure ([`ResonanceMeasure::of_harmonic`]: the largest
    /// column first harmonic, or the seat's total force's) [N per m/s²].
    pub peak_n_per_ms2: f64,
    /// First harmonic per column at the resonance [N per m/s²].
    pub amplitudes_n_per_ms2: Vec<f64>,
    /// Tissue bottomed out during some steady cycle.
    pub tissue_bottoming_out: bool,
}

/// A refined peak and how it was found.
#[derive(Debug, Clone, PartialEq)]
pub struct PeakRun {
    /// The peak.
    pub peak: NonlinearPeak,
    /// The method that gave it (the sweep after a fallback).
    pub method: PeakMethod,
    /// Why the guided method fell back to the sweep.
    pub fallback: Option<String>,
    /// Frequencies integrated in time.
    pub time_runs: usize,
}

/// The refined nonlinear resonance of `sys` about `st` (module docs) with
/// the harmonic options `opts` (their amplitude `a` divides the forces).
pub fn refined_peak(
    sys: &ContactSystem,
    st: &StaticSolution,
    grid: &PeakGrid,
    opts: &HarmonicOptions,
    method: PeakMethod,
    measure: ResonanceMeasure,
) -> Result<PeakRun, ContactError> {
    if method == PeakMethod::Guided {
        let guide = match measure {
            ResonanceMeasure::LargestColumn => guided(sys, st, grid, opts)?,
            ResonanceMeasure::TotalForce { .. } => Err(
                "the harmonic-balance guide follows the largest column, not the total force".into(),
            ),
        };
        match guide {
            Ok(run) => return Ok(run),
            Err(why) => {
                let mut run = sweep(sys, st, grid, opts, measure)?;
                run.fallback = Some(why);
                return Ok(run);
            }
        }
    }
    sweep(sys, st, grid, opts, measure)
}

fn peak_of(p: &HarmonicResult) -> f64 {
    p.column_first_harmonic_n
        .iter()
        .cloned()
        .fold(f64::NEG_INFINITY, f64::max)
}

/// The frequencies of the refinement level of step `h2` around `fr`, in the
/// order `fr − k h2, …, fr − h2, fr + h2, …, fr + k h2`, inside the band.
fn level(grid: &PeakGrid, fr: f64, h: f64, h2: f64) -> Vec<f64> {
    let k = (h / h2).round() as i64;
    (-k..=k)
        .filter(|&j| j != 0)
        .map(|j| ((fr + j as f64 * h2) * 1e9).round() / 1e9)
        .filter(|&x| x >= grid.f_min_hz - 1e-12 && x <= grid.f_max_hz + 1e-12)
        .collect()
}

/// The successive refinement steps after the band's step `h`.
fn next_step(grid: &PeakGrid, h: f64) -> Option<f64> {
    (grid.refine_hz > 0.0 && h > grid.refine_hz * (1.0 + 1e-9))
        .then(|| (h / 5.0).max(grid.refine_hz))
}

fn sweep(
    sys: &ContactSystem,
    st: &StaticSolution,
    grid: &PeakGrid,
    opts: &HarmonicOptions,
    measure: ResonanceMeasure,
) -> Result<PeakRun, ContactError> {
    let a = opts.amplitude_ms2;
    let band = frequency_grid(grid.f_min_hz, grid.f_max_hz, grid.step_hz);
    let sw = nonlinear_sweep(sys, st, &band, opts)?;
    let mut runs = band.len();
    // The first point with the largest measure, its value per unit input
    // and its columns' first harmonics.
    let pick = |sw: &super::nonlinear::NonlinearSweep| -> (f64, f64, Vec<f64>) {
        let (k, value) = measure.first_peak(&sw.points);
        let p = &sw.points[k];
        (
            p.f_hz,
            value / a,
            p.column_first_harmonic_n.iter().map(|v| v / a).collect(),
        )
    };
    let (mut fr, mut pk, mut amps) = pick(&sw);
    let mut bottomed = sw.points.iter().any(|p| p.tissue_bottoming_out);
    let mut h = grid.step_hz;
    while let Some(h2) = next_step(grid, h).filter(|_| band.len() > 1) {
        let fs = level(grid, fr, h, h2);
        if fs.is_empty() {
            break;
        }
        let s2 = nonlinear_sweep(sys, st, &fs, opts)?;
        runs += fs.len();
        bottomed |= s2.points.iter().any(|p| p.tissue_bottoming_out);
        let level_best = pick(&s2);
        if level_best.1 > pk {
            (fr, pk, amps) = level_best;
        }
        h = h2;
    }
    Ok(PeakRun {
        peak: NonlinearPeak {
            resonance_hz: fr,
            peak_n_per_ms2: pk,
            amplitudes_n_per_ms2: amps,
            tissue_bottoming_out: bottomed,
        },
        method: PeakMethod::Sweep,
        fallback: None,
        time_runs: runs,
    })
}

/// The harmonic-balance curve as a screen (its points and states in
/// increasing frequency), or why it cannot guide the search for the peak.
struct Screen {
    curve: HbCurve,
    states: Vec<State>,
    harmonics: usize,
    peak_hz: f64,
}

impl Screen {
    fn new(
        sys: &ContactSystem,
        st: &StaticSolution,
        grid: &PeakGrid,
        a: f64,
    ) -> Result<Result<Screen, String>, ContactError> {
        let d = HbOptions::default();
        let o = HbOptions {
            amplitude_ms2: a,
            stability: StabilityMode::Off,
            max_harmonics: d.harmonics,
            ..d
        };
        let (curve, states) = match hb_curve_states(sys, st, grid.f_min_hz, grid.f_max_hz, &o) {
            Ok(x) => x,
            Err(e) => return Ok(Err(format!("harmonic balance failed: {e}"))),
        };
        if let HbStatus::Stopped { f_hz, reason } = &curve.status {
            return Ok(Err(format!(
                "the continuation stopped at {f_hz:.3} Hz ({reason})"
            )));
        }
        if !curve.turning_points.is_empty() {
            return Ok(Err(format!(
                "the curve folds ({} turning points)",
                curve.turning_points.len()
            )));
        }
        let v: Vec<f64> = curve
            .points
            .iter()
            .map(|p| p.peak_first_harmonic_n)
            .collect();
        let Some(k) = (0..v.len()).max_by(|&i, &j| v[i].total_cmp(&v[j])) else {
            return Ok(Err("the curve has no points".into()));
        };
        let slack = 1e-9 * v[k];
        let rising = v[..=k].windows(2).all(|w| w[1] >= w[0] - slack);
        let falling = v[k..].windows(2).all(|w| w[1] <= w[0] + slack);
        if !(rising && falling) {
            return Ok(Err("the curve has more than one maximum".into()));
        }
        let ratio = curve
            .points
            .iter()
            .map(|p| p.tissue_max_compression_ratio)
            .fold(0.0, f64::max);
        if ratio > BOTTOMING_RATIO - BOTTOMING_MARGIN {
            return Ok(Err(format!(
                "the tissue reaches compression ratio {ratio:.3}, within {BOTTOMING_MARGIN} of bottoming"
            )));
        }
        let peak_hz = curve
            .resonance
            .as_ref()
            .map(|r| r.f_hz)
            .unwrap_or(curve.points[k].f_hz);
        // Without turning points the curve, in arclength order from f_min to
        // f_max, is already in increasing frequency, as `bracket` needs.
        let harmonics = curve.harmonics;
        Ok(Ok(Screen {
            curve,
            states,
            harmonics,
            peak_hz,
        }))
    }

    /// The bracketing points of `f` and the weight of the upper one.
    fn bracket(&self, f_hz: f64) -> (usize, usize, f64) {
        let p = &self.curve.points;
        let j = p.partition_point(|q| q.f_hz < f_hz);
        if j == 0 {
            return (0, 0, 0.0);
        }
        if j >= p.len() {
            return (p.len() - 1, p.len() - 1, 0.0);
        }
        let (f0, f1) = (p[j - 1].f_hz, p[j].f_hz);
        let t = if f1 > f0 {
            (f_hz - f0) / (f1 - f0)
        } else {
            0.0
        };
        (j - 1, j, t)
    }

    /// The curve's max-over-columns first harmonic at `f` (linear between points) \[N\].
    fn value(&self, f_hz: f64) -> f64 {
        let (i, j, t) = self.bracket(f_hz);
        let p = &self.curve.points;
        (1.0 - t) * p[i].peak_first_harmonic_n + t * p[j].peak_first_harmonic_n
    }

    /// The state `(y, ẏ)` at `t = 0` of the periodic solution at `f`,
    /// its coefficients interpolated linearly between the bracketing points.
    fn start(&self, f_hz: f64) -> (Vec<f64>, Vec<f64>) {
        let (i, j, t) = self.bracket(f_hz);
        let (xi, xj) = (&self.states[i].x, &self.states[j].x);
        let x: Vec<f64> = xi
            .iter()
            .zip(xj)
            .map(|(a, b)| (1.0 - t) * a + t * b)
            .collect();
        let l = 2 * self.harmonics + 1;
        initial_state(&x, l, x.len() / l, 2.0 * PI * f_hz)
    }
}

/// One integrated point of the guided method.
struct Point {
    f_hz: f64,
    value: f64,
    result: HarmonicResult,
}

fn guided(
    sys: &ContactSystem,
    st: &StaticSolution,
    grid: &PeakGrid,
    opts: &HarmonicOptions,
) -> Result<Result<PeakRun, String>, ContactError> {
    let a = opts.amplitude_ms2;
    let screen = match Screen::new(sys, st, grid, a)? {
        Ok(s) => s,
        Err(why) => return Ok(Err(why)),
    };
    let band = frequency_grid(grid.f_min_hz, grid.f_max_hz, grid.step_hz);
    let hb_max = screen
        .curve
        .points
        .iter()
        .map(|p| p.peak_first_harmonic_n)
        .fold(0.0, f64::max);
    let run = |f_hz: f64| -> Result<Result<Point, String>, ContactError> {
        let (y, v) = screen.start(f_hz);
        let result = run_harmonic_from(sys, st, f_hz, opts, Some((&y, &v)))?.0;
        let value = peak_of(&result);
        let hb = screen.value(f_hz);
        if (value - hb).abs() > AGREEMENT_TOL * hb_max {
            return Ok(Err(format!(
                "at {f_hz} Hz the time integration ({value:.4} N) and the harmonic balance ({hb:.4} N) differ by more than {AGREEMENT_TOL} of the peak"
            )));
        }
        Ok(Ok(point(f_hz, value, result)))
    };
    // Start at the band's grid point nearest the curve's maximum.
    let g0 = (0..band.len())
        .min_by(|&i, &j| {
            (band[i] - screen.peak_hz)
                .abs()
                .total_cmp(&(band[j] - screen.peak_hz).abs())
        })
        .unwrap_or(0);
    let start = match run(band[g0])? {
        Ok(p) => p,
        Err(why) => return Ok(Err(why)),
    };
    let left: Vec<f64> = band[..g0].iter().rev().cloned().collect();
    let right: Vec<f64> = band[g0 + 1..].to_vec();
    let drop = DROP_PER_STEADY_RTOL * opts.steady_rtol;
    let mut pts = match walk_both(&run, &left, &right, start.value, drop)? {
        Ok(p) => p,
        Err(why) => return Ok(Err(why)),
    };
    pts.push(start);
    let mut runs = pts.len();
    let mut bottomed = pts.iter().any(|p| p.result.tissue_bottoming_out);
    let mut best = first_max(&pts);
    let mut h = grid.step_hz;
    while let Some(h2) = next_step(grid, h).filter(|_| band.len() > 1) {
        let fs = level(grid, best.f_hz, h, h2);
        if fs.is_empty() {
            break;
        }
        let left: Vec<f64> = fs
            .iter()
            .filter(|&&f| f < best.f_hz)
            .rev()
            .cloned()
            .collect();
        let right: Vec<f64> = fs.iter().filter(|&&f| f > best.f_hz).cloned().collect();
        let lv = match walk_both(&run, &left, &right, best.value, drop)? {
            Ok(p) => p,
            Err(why) => return Ok(Err(why)),
        };
        runs += lv.len();
        bottomed |= lv.iter().any(|p| p.result.tissue_bottoming_out);
        if !lv.is_empty() {
            let b = first_max(&lv);
            if b.value > best.value {
                best = b;
            }
        }
        h = h2;
    }
    Ok(Ok(PeakRun {
        peak: NonlinearPeak {
            resonance_hz: best.f_hz,
            peak_n_per_ms2: best.value / a,
            amplitudes_n_per_ms2: best
                .result
                .column_first_harmonic_n
                .iter()
                .map(|v| v / a)
                .collect(),
            tissue_bottoming_out: bottomed,
        },
        method: PeakMethod::Guided,
        fallback: None,
        time_runs: runs,
    }))
}

fn point(f_hz: f64, value: f64, result: HarmonicResult) -> Point {
    Point {
        f_hz,
        value,
        result,
    }
}

/// The first point (in frequency) of the largest value, as the sweep picks it.
fn first_max(pts: &[Point]) -> Point {
    let mut k = 0;
    for (i, p) in pts.iter().enumerate() {
        let q = &pts[k];
        if p.value > q.value || (p.value == q.value && p.f_hz < q.f_hz) {
            k = i;
        }
    }
    let p = &pts[k];
    point(p.f_hz, p.value, p.result.clone())
}

type Run<'a> = dyn Fn(f64) -> Result<Result<Point, String>, ContactError> + Sync + 'a;

/// Walks `left` and `right` (each ordered outward) in parallel, each until a
/// value falls below `(1 − drop) · max(start, its own best)`.
fn walk_both(
    run: &Run<'_>,
    left: &[f64],
    right: &[f64],
    start: f64,
    drop: f64,
) -> Result<Result<Vec<Point>, String>, ContactError> {
    let (l, r) = rayon::join(
        || walk(run, left, start, drop),
        || walk(run, right, start, drop),
    );
    let (l, r) = (l?, r?);
    Ok(match (l, r) {
        (Ok(mut l), Ok(r)) => {
            l.extend(r);
            Ok(l)
        }
        (Err(why), _) | (_, Err(why)) => Err(why),
    })
}

fn walk(
    run: &Run<'_>,
    fs: &[f64],
    start: f64,
    drop: f64,
) -> Result<Result<Vec<Point>, String>, ContactError> {
    let mut best = start;
    let mut out = Vec::new();
    for &f in fs {
        let p = match run(f)? {
            Ok(p) => p,
            Err(why) => return Ok(Err(why)),
        };
        let v = p.value;
        out.push(p);
        if v < (1.0 - drop) * best {
            break;
        }
        best = best.max(v);
    }
    Ok(Ok(out))
}
