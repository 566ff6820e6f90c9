//! The harmonic driver: integrate docs/model.md §2.3 under `ẍ_s = a sin ωt` until
//! the cycle repeats, and report the steady cycle (docs/model.md §2.4).
//!
//! # Time grid
//!
//! Each period `T = 1/f` is cut into `N = max(steps_per_period, ⌈T/max_step⌉)`
//! equal grid intervals, so cycles start exactly at `kT`. The integrator
//! ([`super::integrator`]) may split a grid interval (at a located contact
//! closing, or after a Newton failure), never merge two.
//!
//! # Cycle statistics
//!
//! Every accepted substep gives the contact forces at its three nodes
//! `t_n, t_n + γh, t_n + h`. On each substep the integrals use the
//! interpolatory rule exact for quadratics on those nodes,
//!
//! ```text
//! ∫ g dt ≈ h (w0 g(t_n) + w_γ g(t_n + γh) + w1 g(t_n + h)),
//! w_γ = 1/(6γ(1−γ)),  w1 = 1/2 − 1/(6(1−γ)),  w0 = 1 − w_γ − w1,
//! ```
//!
//! for the mean `(1/T)∫F dt` and the first harmonic `|(2/T)∫F e^{−jωt} dt|`.
//! The maximum and minimum take the nodes and the vertex of the parabola
//! through the three nodes of each substep.
//!
//! # Steady state
//!
//! After each cycle `k` the change from cycle `k−1`,
//! `Δ_k = max_i max(|ΔF_max,i|, |ΔF_min,i|, |ΔF̄_i|, |ΔH_i|) / max_i H_i`, is
//! compared with `steady_rtol`. A transient decaying geometrically by
//! `ρ = Δ_k/Δ_{k−1}` per cycle is still `Δ_k ρ/(1 − ρ)` away from its limit,
//! so the cycle is steady when both `Δ_k` and that estimate are within
//! `steady_rtol` (or `Δ_k` is a thousand times smaller, the round-off floor).

use super::dynamics_error::DynamicsError;
use super::elements::{foam_force, tissue_force};
use super::integrator::{
    static_positions, HarmonicInput, Snapshot, StepCounters, Stepper, BOTTOMING_RATIO, GAMMA,
};
use super::statics::StaticSolution;
use super::system::ContactSystem;
use num_complex::Complex64;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Initial state of a harmonic run. The steady cycle does not depend on it
/// (the system is dissipative); only the length of the transient does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum HarmonicStart {
    /// docs/model.md §2.4: body and cushion at rest in static equilibrium at `t = 0`
    /// while the seat, with `x_s = −(a/ω²) sin ωt`, moves at `ẋ_s(0) = −a/ω`.
    #[default]
    StaticRest,
    /// Static equilibrium plus the linearised steady motion at `t = 0`
    /// (elements active at rest, tangent springs and dashpots): the transient
    /// is only the nonlinear correction, so far fewer periods are needed.
    LinearSteadyState,
}

/// Options of a harmonic run. Build with `..Default::default()` so that new
/// fields do not break callers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct HarmonicOptions {
    /// Seat acceleration amplitude `a` \[m/s²\] (default 1, docs/model.md §2.3).
    pub amplitude_ms2: f64,
    /// Least number of equal grid intervals per period (default 128).
    pub steps_per_period: usize,
    /// Largest grid interval \[s\] (default 2 ms): low frequencies get
    /// `⌈T/max_step_s⌉` intervals so the body's own 2–5 Hz dynamics stay resolved.
    pub max_step_s: f64,
    /// Steady-state tolerance on the cycle-to-cycle change of every column's
    /// max, min, mean and first harmonic, relative to the peak first harmonic (default 1e-4).
    pub steady_rtol: f64,
    /// Least number of periods integrated (default 3).
    pub min_periods: usize,
    /// Most periods before giving up on steady state; the last cycle is then
    /// reported with `steady = false` (default 400).
    pub max_periods: usize,
    /// Initial state (default [`HarmonicStart::StaticRest`]).
    pub start: HarmonicStart,
}

impl Default for HarmonicOptions {
    fn default() -> Self {
        HarmonicOptions {
            amplitude_ms2: 1.0,
            steps_per_period: 128,
            max_step_s: 2e-3,
            steady_rtol: 1e-4,
            min_periods: 3,
            max_periods: 400,
            start: HarmonicStart::StaticRest,
        }
    }
}

/// Steady-cycle results at one frequency.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HarmonicResult {
    /// Frequency \[Hz\].
    pub f_hz: f64,
    /// Per column, largest contact force over the steady cycle \[N\].
    pub column_max_n: Vec<f64>,
    /// Per column, smallest contact force over the steady cycle \[N\].
    pub column_min_n: Vec<f64>,
    /// Per column, first-harmonic amplitude of the contact force \[N\].
    pub column_first_harmonic_n: Vec<f64>,
    /// Per column, mean contact force over the steady cycle \[N\].
    pub column_mean_n: Vec<f64>,
    /// First-harmonic amplitude of the total contact force
    /// `|(2/T)∫ Σ_i F_i e^{−jωt} dt|` \[N\]: the phasors of the columns summed,
    /// at most the sum of `column_first_harmonic_n` (the seat's resonance
    /// measure on a surface, docs/surface.md §5).
    pub total_first_harmonic_n: f64,
    /// Mean of the total contact force over the steady cycle \[N\] (equals the weight).
    pub total_mean_n: f64,
    /// Whether steady state was detected (false: the result is from the last cycle run).
    pub steady: bool,
    /// Periods integrated.
    pub periods: usize,
    /// Whether any tissue column reached compression ratio 0.95 during the cycle.
    pub tissue_bottoming_out: bool,
}

/// Quadrature weight of the stage node `t_n + γh`.
const WQ_G: f64 = 1.0 / (6.0 * GAMMA * (1.0 - GAMMA));
/// Quadrature weight of the end node `t_n + h`.
const WQ_1: f64 = 0.5 - 1.0 / (6.0 * (1.0 - GAMMA));
/// Quadrature weight of the start node `t_n`.
const WQ_0: f64 = 1.0 - WQ_G - WQ_1;

/// Work and convergence details of one harmonic run.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HarmonicDiagnostics {
    /// Integrator counters (steps, Newton iterations, events).
    pub counters: StepCounters,
    /// Grid intervals per period.
    pub grid_per_period: usize,
    /// Last cycle-to-cycle change `Δ_k` (relative to the peak first harmonic).
    pub last_change: f64,
    /// Extrapolated distance of the last cycle from the limit cycle (same scale).
    pub estimated_remaining: f64,
}

/// Statistics of one cycle, accumulated substep by substep.
#[derive(Debug, Clone)]
struct CycleStats {
    omega: f64,
    max: Vec<f64>,
    min: Vec<f64>,
    sum: Vec<f64>,
    re: Vec<f64>,
    im: Vec<f64>,
    max_ratio: f64,
}

impl CycleStats {
    fn new(n: usize, omega: f64) -> Self {
        CycleStats {
            omega,
            max: vec![f64::NEG_INFINITY; n],
            min: vec![f64::INFINITY; n],
            sum: vec![0.0; n],
            re: vec![0.0; n],
            im: vec![0.0; n],
            max_ratio: f64::NEG_INFINITY,
        }
    }

    fn reset(&mut self) {
        self.max.fill(f64::NEG_INFINITY);
        self.min.fill(f64::INFINITY);
        self.sum.fill(0.0);
        self.re.fill(0.0);
        self.im.fill(0.0);
        self.max_ratio = f64::NEG_INFINITY;
    }

    fn add(&mut self, s0: &Snapshot, sg: &Snapshot, s1: &Snapshot) {
        let h = s1.t_s - s0.t_s;
        let (w0, wg, w1) = (h * WQ_0, h * WQ_G, h * WQ_1);
        let (sn0, cs0) = (self.omega * s0.t_s).sin_cos();
        let (sng, csg) = (self.omega * sg.t_s).sin_cos();
        let (sn1, cs1) = (self.omega * s1.t_s).sin_cos();
        for i in 0..self.max.len() {
            let (f0, fg, f1) = (
                s0.column_force_n[i],
                sg.column_force_n[i],
                s1.column_force_n[i],
            );
            self.sum[i] += w0 * f0 + wg * fg + w1 * f1;
            self.re[i] += w0 * f0 * cs0 + wg * fg * csg + w1 * f1 * cs1;
            self.im[i] -= w0 * f0 * sn0 + wg * fg * sng + w1 * f1 * sn1;
            let mut hi = f0.max(fg).max(f1);
            let mut lo = f0.min(fg).min(f1);
            // Parabola p(θ) = f0 + bθ + cθ² through θ = 0, γ, 1.
            let d1 = f1 - f0;
            let c = (d1 - (fg - f0) / GAMMA) / (1.0 - GAMMA);
            let b = d1 - c;
            if c != 0.0 {
                let tv = -b / (2.0 * c);
                if tv > 0.0 && tv < 1.0 {
                    let pv = f0 - b * b / (4.0 * c);
                    if c < 0.0 {
                        hi = hi.max(pv);
                    } else {
                        lo = lo.min(pv.max(0.0));
                    }
                }
            }
            self.max[i] = self.max[i].max(hi);
            self.min[i] = self.min[i].min(lo);
        }
        self.max_ratio = self
            .max_ratio
            .max(s0.max_tissue_ratio)
            .max(sg.max_tissue_ratio)
            .max(s1.max_tissue_ratio);
    }

    /// `(max, min, first harmonic, mean)` per column over a cycle of length
    /// `period`, and the total force's first harmonic.
    fn finish(&self, period: f64) -> CycleSummary {
        CycleSummary {
            max: self.max.clone(),
            min: self.min.clone(),
            first: self
                .re
                .iter()
                .zip(&self.im)
                .map(|(r, i)| 2.0 / period * r.hypot(*i))
                .collect(),
            mean: self.sum.iter().map(|s| s / period).collect(),
            total_first: 2.0 / period
                * self
                    .re
                    .iter()
                    .sum::<f64>()
                    .hypot(self.im.iter().sum::<f64>()),
            bottoming: self.max_ratio >= BOTTOMING_RATIO,
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
struct CycleSummary {
    max: Vec<f64>,
    min: Vec<f64>,
    first: Vec<f64>,
    mean: Vec<f64>,
    total_first: f64,
    bottoming: bool,
}

impl CycleSummary {
    /// Largest change from `prev`, relative to the peak first harmonic.
    fn change_from(&self, prev: &CycleSummary) -> f64 {
        let peak_f = self.max.iter().cloned().fold(0.0, f64::max);
        let peak_h = self.first.iter().cloned().fold(0.0, f64::max);
        let scale = peak_h.max(1e-9 * peak_f).max(1e-300);
        let mut d = 0.0f64;
        for i in 0..self.max.len() {
            d = d
                .max((self.max[i] - prev.max[i]).abs())
                .max((self.min[i] - prev.min[i]).abs())
                .max((self.first[i] - prev.first[i]).abs())
                .max((self.mean[i] - prev.mean[i]).abs());
        }
        d / scale
    }
}

/// Checks the options and the frequency.
fn check(f_hz: f64, opts: &HarmonicOptions) -> Result<(), DynamicsError> {
    let bad = |m: String| Err(DynamicsError::InvalidInput(m));
    if !(f_hz.is_finite() && f_hz > 0.0) {
        return bad(format!("frequency {f_hz} Hz must be positive and finite"));
    }
    if !(opts.amplitude_ms2.is_finite() && opts.amplitude_ms2 >= 0.0) {
        return bad(format!(
            "amplitude_ms2 = {} must be non-negative and finite",
            opts.amplitude_ms2
        ));
    }
    if opts.steps_per_period < 8 {
        return bad(format!(
            "steps_per_period = {} must be at least 8",
            opts.steps_per_period
        ));
    }
    if !(opts.max_step_s.is_finite() && opts.max_step_s > 0.0) {
        return bad(format!(
            "max_step_s = {} must be positive and finite",
            opts.max_step_s
        ));
    }
    if !(opts.steady_rtol.is_finite() && opts.steady_rtol > 0.0) {
        return bad(format!(
            "steady_rtol = {} must be positive and finite",
            opts.steady_rtol
        ));
    }
    if opts.min_periods < 2 || opts.max_periods < opts.min_periods {
        return bad(format!(
            "periods: need 2 ≤ min_periods ({}) ≤ max_periods ({})",
            opts.min_periods, opts.max_periods
        ));
    }
    let grid = (1.0 / f_hz / opts.max_step_s).ceil();
    if grid > 1e7 {
        return bad(format!(
            "{f_hz} Hz with max_step_s = {} s needs {grid:.0} steps per period",
            opts.max_step_s
        ));
    }
    Ok(())
}

/// Complex amplitudes `Y` of the linearised seat-relative motion under
/// `ẍ_s = a e^{jωt}`: `(K + jωC − ω²M) Y = −M a`, tangents of the elements
/// active at rest (docs/model.md §2.4), condensed column by column.
/// Layout as [`Stepper`]'s DOF vector.
pub fn linear_relative_amplitudes(
    sys: &ContactSystem,
    st: &StaticSolution,
    omega: f64,
    a: f64,
    offsets: &[usize],
    n_dof: usize,
) -> Vec<Complex64> {
    let c0 = Complex64::new(0.0, 0.0);
    let w2 = omega * omega;
    let zb = Complex64::new(sys.k_b_n_per_m, omega * sys.c_b_ns_per_m);
    let mut j22 = zb - w2 * sys.m_is2_kg;
    let mut rhs2 = Complex64::new(-sys.m_is2_kg * a, 0.0);
    // Per column: Yp = u + w Y2 (per piece).
    let mut coef = vec![[(c0, c0); 2]; sys.n_columns()];
    for (i, col) in sys.columns.iter().enumerate() {
        let t = tissue_force(col, st.tissue_compression_m[i], 0.0);
        let z0 = if st.column_forces_n[i] > 0.0 && t.force_n > 0.0 {
            Complex64::new(t.stiffness_n_per_m, omega * t.damping_ns_per_m)
        } else {
            c0
        };
        j22 += z0;
        let z: Vec<Complex64> = col
            .pieces()
            .iter()
            .enumerate()
            .map(|(j, p)| {
                let e = foam_force(sys, col, p, st.piece_strain[i][j] * p.thickness_m, 0.0);
                Complex64::new(e.stiffness_n_per_m, omega * e.damping_ns_per_m)
            })
            .collect();
        match col.n_pieces {
            0 => {}
            1 => {
                let m = col.pieces[0].mass_kg;
                let a11 = z0 + z[0] - w2 * m;
                let u = -m * a / a11;
                let w = z0 / a11;
                j22 -= z0 * w;
                rhs2 += z0 * u;
                coef[i][0] = (u, w);
            }
            _ => {
                let (m0, m1) = (col.pieces[0].mass_kg, col.pieces[1].mass_kg);
                let a11 = z0 + z[0] - w2 * m0;
                let a22 = z[0] + z[1] - w2 * m1;
                let det = a11 * a22 - z[0] * z[0];
                let (r0, r1) = (Complex64::new(-m0 * a, 0.0), Complex64::new(-m1 * a, 0.0));
                let u0 = (a22 * r0 + z[0] * r1) / det;
                let u1 = (z[0] * r0 + a11 * r1) / det;
                let w0 = z0 * a22 / det;
                let w1 = z0 * z[0] / det;
                j22 -= z0 * w0;
                rhs2 += z0 * u0;
                coef[i] = [(u0, w0), (u1, w1)];
            }
        }
    }
    let j11 = zb - w2 * sys.m_is1_kg;
    let rhs1 = Complex64::new(-sys.m_is1_kg * a, 0.0);
    let det = j11 * j22 - zb * zb;
    let y1 = (j22 * rhs1 + zb * rhs2) / det;
    let y2 = (zb * rhs1 + j11 * rhs2) / det;
    let mut out = vec![c0; n_dof];
    out[0] = y1;
    out[1] = y2;
    for (i, col) in sys.columns.iter().enumerate() {
        for j in 0..col.n_pieces {
            let (u, w) = coef[i][j];
            out[offsets[i] + j] = u + w * y2;
        }
    }
    out
}

/// Integrates to a steady cycle at `f_hz` and reports it with diagnostics.
pub fn run_harmonic(
    sys: &ContactSystem,
    st: &StaticSolution,
    f_hz: f64,
    opts: &HarmonicOptions,
) -> Result<(HarmonicResult, HarmonicDiagnostics), DynamicsError> {
    run_harmonic_from(sys, st, f_hz, opts, None)
}

/// As [`run_harmonic`], from the explicit state `(y, ẏ)` at `t = 0`
/// (seat-relative, the stepper's layout) when `init` is given, instead of
/// `opts.start`. The steady cycle does not depend on the start.
pub(crate) fn run_harmonic_from(
    sys: &ContactSystem,
    st: &StaticSolution,
    f_hz: f64,
    opts: &HarmonicOptions,
    init: Option<(&[f64], &[f64])>,
) -> Result<(HarmonicResult, HarmonicDiagnostics), DynamicsError> {
    check(f_hz, opts)?;
    let omega = 2.0 * PI * f_hz;
    let a = opts.amplitude_ms2;
    let input = HarmonicInput {
        amplitude_ms2: a,
        omega_rad_s: omega,
    };
    let mut stepper = Stepper::new(sys);
    let n_dof = stepper.n_dof();
    let y0 = static_positions(sys, st, &stepper);
    if let Some((y, v)) = init {
        if y.len() != n_dof || v.len() != n_dof || !y.iter().chain(v).all(|x| x.is_finite()) {
            return Err(DynamicsError::InvalidInput(format!(
                "initial state: {} positions and {} velocities, all finite, are needed (the system has {n_dof} degrees of freedom)",
                y.len(),
                v.len()
            )));
        }
    }
    let (y_init, v_init) = match (init, opts.start) {
        (Some((y, v)), _) => (y.to_vec(), v.to_vec()),
        // Body and cushion at rest while the seat moves at ẋ_s(0) = −a/ω.
        (None, HarmonicStart::StaticRest) => (y0.clone(), vec![a / omega; n_dof]),
        (None, HarmonicStart::LinearSteadyState) => {
            let offsets: Vec<usize> = (0..sys.n_columns()).map(|i| stepper.offset(i)).collect();
            // ẍ_s = a sin ωt = Im(a e^{jωt}): y = y_st + Im(Y e^{jωt}).
            let amp = linear_relative_amplitudes(sys, st, omega, a, &offsets, n_dof);
            let y: Vec<f64> = y0.iter().zip(&amp).map(|(s, z)| s + z.im).collect();
            let v: Vec<f64> = amp.iter().map(|z| omega * z.re).collect();
            (y, v)
        }
    };
    let mut cur = stepper.snapshot(0.0, &y_init, &v_init, &input);
    let period = 1.0 / f_hz;
    let grid = opts
        .steps_per_period
        .max((period / opts.max_step_s).ceil() as usize);
    let n_cols = sys.n_columns();
    let mut stats = CycleStats::new(n_cols, omega);
    let mut prev: Option<CycleSummary> = None;
    let mut prev_change = f64::INFINITY;
    let mut diag = HarmonicDiagnostics {
        grid_per_period: grid,
        ..Default::default()
    };
    let mut last = None;
    let mut steady = false;
    let mut periods = 0;
    for k in 0..opts.max_periods {
        stats.reset();
        for j in 0..grid {
            let t_end = period * (k as f64 + (j + 1) as f64 / grid as f64);
            stepper
                .advance(&mut cur, t_end, &input, &mut |s0, sg, s1| {
                    stats.add(s0, sg, s1)
                })
                .map_err(|failure| DynamicsError::Integration { f_hz, failure })?;
        }
        periods = k + 1;
        let summary = stats.finish(period);
        if let Some(p) = &prev {
            let change = summary.change_from(p);
            let rho = change / prev_change;
            let remaining = if prev_change.is_finite() && rho < 1.0 {
                change * rho / (1.0 - rho)
            } else {
                f64::INFINITY
            };
            diag.last_change = change;
            diag.estimated_remaining = remaining;
            let tol = opts.steady_rtol;
            if periods >= opts.min_periods
                && change <= tol
                && (remaining <= tol || change <= 1e-3 * tol)
            {
                steady = true;
                last = Some(summary);
                break;
            }
            prev_change = change;
        }
        prev = Some(summary.clone());
        last = Some(summary);
    }
    diag.counters = stepper.counters;
    let s = last.expect("max_periods ≥ 2");
    let total_mean_n: f64 = s.mean.iter().sum();
    for (what, v) in [
        ("max", &s.max),
        ("min", &s.min),
        ("first harmonic", &s.first),
        ("mean", &s.mean),
    ] {
        if let Some(i) = v.iter().position(|x| !x.is_finite()) {
            return Err(DynamicsError::NonFinite {
                f_hz: Some(f_hz),
                detail: format!("{what} force of column {} is {}", i + 1, v[i]),
            });
        }
    }
    if !(total_mean_n.is_finite() && s.total_first.is_finite()) {
        return Err(DynamicsError::NonFinite {
            f_hz: Some(f_hz),
            detail: format!(
                "mean total force is {total_mean_n}, its first harmonic {}",
                s.total_first
            ),
        });
    }
    Ok((
        HarmonicResult {
            f_hz,
            column_max_n: s.max,
            column_min_n: s.min,
            column_first_harmonic_n: s.first,
            column_mean_n: s.mean,
            total_first_harmonic_n: s.total_first,
            total_mean_n,
            steady,
            periods,
            tissue_bottoming_out: s.bottoming,
        },
        diag,
    ))
}
