//! Fitting `K` and `C` of the apparent-mass model to measured data (paper
//! §2.1; docs/model.md §1).
//!
//! - Masses are fixed: `m2` and one or two moving masses; optionally the
//!   stationary-footrest ground term `(K_g + sC_g)/s²`.
//! - Parameters are bounded positive, `e^−40 ≤ K, C ≤ e^40` (SI), and
//!   solved by the bounded multi-start Levenberg–Marquardt of
//!   [`crate::fitting`] with the analytic Jacobian `∂M/∂ln K`, `∂M/∂ln C`.
//! - Cost: `RMS_i (|M_model(f_i)| − |M_measured(f_i)|)` \[kg\] over the fit grid
//!   (default 0.25–20 Hz in 0.25 Hz steps), the data linearly interpolated
//!   onto it. With `with_phase` the residual is the complex difference
//!   `M_model − M_measured` (real and imaginary parts, \[kg\]), so modulus and
//!   phase are fitted together.
//! - Initial values from the damped resonance: each measured peak `(f_p, |M|_p)`
//!   gives `q = |M|_p / static mass`, `ζ = 1/(2√(q² − 1))`,
//!   `f_n = f_p/√(1 − ζ²)`, `K = m(2πf_n)²`, `C = 2ζ√(K m)`.

use super::curve::FrequencyGrid;
use super::model::{BodyModel, GroundLink, MovingMass};
use super::{invalid, BodyError};
use crate::fitting::{fit_bounded, Bound, LmOptions, Residuals};
use num_complex::Complex64;
use serde::Serialize;
use std::f64::consts::PI;

/// Measured apparent mass: frequencies \[Hz\] (≥ 0, strictly increasing),
/// moduli \[kg\] (≥ 0) and optionally phases \[degrees\].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MeasuredData {
    /// Frequencies \[Hz\].
    pub f_hz: Vec<f64>,
    /// `|M|` \[kg\].
    pub modulus_kg: Vec<f64>,
    /// `arg M` \[degrees\], if measured.
    pub phase_deg: Option<Vec<f64>>,
}

impl MeasuredData {
    /// Validated data: equal lengths, at least 2 points, all finite,
    /// `f ≥ 0` strictly increasing, `|M| ≥ 0`.
    pub fn new(
        f_hz: Vec<f64>,
        modulus_kg: Vec<f64>,
        phase_deg: Option<Vec<f64>>,
    ) -> Result<Self, BodyError> {
        let d = MeasuredData {
            f_hz,
            modulus_kg,
            phase_deg,
        };
        d.validate()?;
        Ok(d)
    }

    /// Checks the rules of [`MeasuredData::new`] (the fields are public, so
    /// [`fit`] checks again).
    pub fn validate(&self) -> Result<(), BodyError> {
        let (f_hz, modulus_kg, phase_deg) = (&self.f_hz, &self.modulus_kg, &self.phase_deg);
        let n = f_hz.len();
        let unusable = |reason: String| BodyError::UnusableData { reason };
        if modulus_kg.len() != n || phase_deg.as_ref().is_some_and(|p| p.len() != n) {
            return Err(unusable(
                "frequency, modulus and phase columns differ in length".into(),
            ));
        }
        if n < 2 {
            return Err(unusable(format!("{n} data point(s); need at least 2")));
        }
        for i in 0..n {
            let (f, m) = (f_hz[i], modulus_kg[i]);
            if !f.is_finite() || f < 0.0 {
                return Err(unusable(format!(
                    "row {}: frequency {f} Hz is not a finite non-negative number",
                    i + 1
                )));
            }
            if i > 0 && f <= f_hz[i - 1] {
                return Err(unusable(format!(
                    "row {}: frequency {f} Hz does not increase",
                    i + 1
                )));
            }
            if !m.is_finite() || m < 0.0 {
                return Err(unusable(format!(
                    "row {}: modulus {m} kg is not a finite non-negative number",
                    i + 1
                )));
            }
            if let Some(p) = phase_deg {
                if !p[i].is_finite() {
                    return Err(unusable(format!(
                        "row {}: phase {} is not finite",
                        i + 1,
                        p[i]
                    )));
                }
            }
        }
        Ok(())
    }

    /// Synthetic data: `model`'s modulus (and phase) on `grid`.
    pub fn from_model(model: &BodyModel, grid: &FrequencyGrid) -> Self {
        let pts = super::curve::curve(model, grid);
        MeasuredData {
            f_hz: pts.iter().map(|p| p.f_hz).collect(),
            modulus_kg: pts.iter().map(|p| p.modulus_kg).collect(),
            phase_deg: Some(pts.iter().map(|p| p.phase_deg).collect()),
        }
    }

    /// Linear interpolation of `ys` at `f`, or `None` outside the data range.
    fn interp(&self, ys: &[f64], f: f64) -> Option<f64> {
        let (first, last) = (self.f_hz[0], *self.f_hz.last()?);
        let tol = 1e-9 * (1.0 + f.abs());
        if f < first - tol || f > last + tol {
            return None;
        }
        let j = self.f_hz.partition_point(|&x| x < f);
        if j == 0 {
            return Some(ys[0]);
        }
        if j >= self.f_hz.len() {
            return Some(ys[ys.len() - 1]);
        }
        let (f0, f1) = (self.f_hz[j - 1], self.f_hz[j]);
        let t = (f - f0) / (f1 - f0);
        Some(ys[j - 1] + t * (ys[j] - ys[j - 1]))
    }

    /// The phase unwrapped (no jump over 180° between neighbours) \[degrees\].
    fn unwrapped_phase(&self) -> Option<Vec<f64>> {
        let p = self.phase_deg.as_ref()?;
        let mut out: Vec<f64> = Vec::with_capacity(p.len());
        let mut offset = 0.0;
        for (i, &v) in p.iter().enumerate() {
            if i > 0 {
                let d = v + offset - out[i - 1];
                offset -= 360.0 * (d / 360.0).round();
            }
            out.push(v + offset);
        }
        Some(out)
    }
}

/// What to fit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FitSpec {
    /// `m2` \[kg\], fixed.
    pub rigid_mass_kg: f64,
    /// The moving masses \[kg\], fixed (1 or 2: m1, and m3).
    pub moving_masses_kg: Vec<f64>,
    /// Fit a stationary-footrest ground term `(K_g + sC_g)/s²` too.
    pub ground: bool,
    /// Fit modulus and phase together (complex residual) instead of the modulus only.
    pub with_phase: bool,
    /// The fit grid (the paper's 0.25–20 Hz, 0.25 Hz); only its points inside
    /// the data's frequency range are used.
    pub grid: FrequencyGrid,
    /// Number of Levenberg–Marquardt starts (≥ 1): the data-based initial
    /// values first, then random log-normal perturbations of them.
    pub starts: usize,
    /// Seed of the perturbations (the fit is deterministic for a seed).
    pub seed: u64,
}

impl FitSpec {
    /// Modulus-only fit without ground term, on the paper's grid, 16 starts, seed 1.
    pub fn new(rigid_mass_kg: f64, moving_masses_kg: Vec<f64>) -> Self {
        FitSpec {
            rigid_mass_kg,
            moving_masses_kg,
            ground: false,
            with_phase: false,
            grid: FrequencyGrid::paper(),
            starts: 16,
            seed: 1,
        }
    }

    fn n_params(&self) -> usize {
        2 * self.moving_masses_kg.len() + if self.ground { 2 } else { 0 }
    }
}

/// How the best start ended (the status of [`crate::fitting`]).
pub use crate::fitting::Status as FitStatus;

/// One row of the fit-quality table.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FitPoint {
    /// Frequency \[Hz\].
    pub f_hz: f64,
    /// Measured `|M|`, interpolated \[kg\].
    pub measured_modulus_kg: f64,
    /// Fitted model `|M|` \[kg\].
    pub model_modulus_kg: f64,
    /// `model − measured` \[kg\].
    pub error_kg: f64,
    /// Measured phase, interpolated \[degrees\], if measured.
    pub measured_phase_deg: Option<f64>,
    /// Model phase \[degrees\].
    pub model_phase_deg: f64,
}

/// The fitted model and its quality.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FitResult {
    /// The fitted model (masses as given, `K, C` fitted).
    pub model: BodyModel,
    /// The data-based initial values.
    pub initial: BodyModel,
    /// `RMS(|M_model| − |M_measured|)` over the fit points \[kg\] (the paper's cost).
    pub rms_modulus_kg: f64,
    /// `max |(|M_model| − |M_measured|)|` \[kg\].
    pub max_abs_error_kg: f64,
    /// With `with_phase`: `RMS |M_model − M_measured|` (complex) \[kg\].
    pub rms_complex_kg: Option<f64>,
    /// The best start's termination.
    pub status: FitStatus,
    /// Parameters that ended on (within 0.1 % in `ln p` of) their bound
    /// `e^±40`, by name (`K_b`, `C_b`, `K_f`, `C_f` for the first and second
    /// moving mass, `K_g`, `C_g` for the ground term): the data do not
    /// determine them. Empty for a usable fit.
    pub parameters_at_bound: Vec<String>,
    /// Starts run.
    pub starts: usize,
    /// Residual evaluations over all starts.
    pub evaluations: usize,
    /// The fit-quality table, one row per fit point.
    pub points: Vec<FitPoint>,
}

/// Ln-bounds of any fitted `K` \[N/m\] or `C` \[N s/m\]: e^−40 … e^40.
const LN_LIMIT: f64 = 40.0;

/// Standard deviation of the log-normal perturbation of the extra starts.
const START_SPREAD: f64 = 0.8;

/// The fit's residuals: `|M(s_i)| − |M_i|`, or the real and imaginary parts
/// of `M(s_i) − M_i` with phase.
struct Problem<'a> {
    spec: &'a FitSpec,
    s: &'a [Complex64],
    target_modulus: &'a [f64],
    target_complex: Option<&'a [Complex64]>,
}

fn build_model(spec: &FitSpec, p: &[f64]) -> BodyModel {
    let moving = spec
        .moving_masses_kg
        .iter()
        .enumerate()
        .map(|(k, &m)| MovingMass {
            mass_kg: m,
            stiffness_n_per_m: p[2 * k],
            damping_ns_per_m: p[2 * k + 1],
        })
        .collect();
    let g = 2 * spec.moving_masses_kg.len();
    let ground = spec.ground.then(|| GroundLink {
        stiffness_n_per_m: p[g],
        damping_ns_per_m: p[g + 1],
    });
    BodyModel {
        rigid_mass_kg: spec.rigid_mass_kg,
        moving,
        ground,
    }
}

impl Problem<'_> {
    /// `M(s)` and `∂M/∂ln p_j` at `s`.
    fn eval(&self, p: &[f64], s: Complex64, d: &mut [Complex64]) -> Complex64 {
        let mut m = Complex64::new(self.spec.rigid_mass_kg, 0.0);
        for (k, &mk) in self.spec.moving_masses_kg.iter().enumerate() {
            let (kk, ck) = (p[2 * k], p[2 * k + 1]);
            let den = mk * s * s + ck * s + kk;
            m += mk * (kk + s * ck) / den;
            // ∂T/∂K = m² s²/D², ∂T/∂C = m² s³/D²; times the parameter for ∂/∂ln.
            let common = mk * mk * s * s / (den * den);
            d[2 * k] = common * kk;
            d[2 * k + 1] = common * s * ck;
        }
        if self.spec.ground {
            let g = 2 * self.spec.moving_masses_kg.len();
            let (kg, cg) = (p[g], p[g + 1]);
            m += (kg + s * cg) / (s * s);
            d[g] = kg / (s * s);
            d[g + 1] = cg / s;
        }
        m
    }
}

impl Residuals for Problem<'_> {
    fn len(&self) -> usize {
        self.s.len() * if self.target_complex.is_some() { 2 } else { 1 }
    }

    fn residuals(&self, p: &[f64], r: &mut [f64]) -> bool {
        let mut d = vec![Complex64::default(); p.len()];
        for (i, &s) in self.s.iter().enumerate() {
            let m = self.eval(p, s, &mut d);
            match self.target_complex {
                Some(t) => {
                    let e = m - t[i];
                    r[2 * i] = e.re;
                    r[2 * i + 1] = e.im;
                }
                None => r[i] = m.norm() - self.target_modulus[i],
            }
        }
        r.iter().all(|v| v.is_finite())
    }

    fn jacobian_log(&self, p: &[f64], jac: &mut [f64]) -> bool {
        let n = p.len();
        let mut d = vec![Complex64::default(); n];
        for (i, &s) in self.s.iter().enumerate() {
            let m = self.eval(p, s, &mut d);
            match self.target_complex {
                Some(_) => {
                    for j in 0..n {
                        jac[2 * i * n + j] = d[j].re;
                        jac[(2 * i + 1) * n + j] = d[j].im;
                    }
                }
                None => {
                    // ∂|M|/∂θ = Re(conj(M) ∂M/∂θ)/|M|.
                    let a = m.norm().max(1e-300);
                    for j in 0..n {
                        jac[i * n + j] = (m.conj() * d[j]).re / a;
                    }
                }
            }
        }
        true
    }
}

/// Damping ratio from a normalised peak modulus `q` of a base-excited
/// 1-DOF, `q = √(1 + 4ζ²)/(2ζ)` ⇒ `ζ = 1/(2√(q² − 1))`, clamped to [0.05, 0.9].
fn zeta_from_peak(q: f64) -> f64 {
    if q > 1.01 {
        (0.5 / (q * q - 1.0).sqrt()).clamp(0.05, 0.9)
    } else {
        0.9
    }
}

/// `(K, C)` of mass `m` whose damped resonance is at `f_p` \[Hz\] with damping ratio `ζ`.
fn kc_from_resonance(m: f64, f_p: f64, zeta: f64) -> (f64, f64) {
    let f_n = f_p / (1.0 - zeta * zeta).sqrt();
    let k = m * (2.0 * PI * f_n).powi(2);
    (k, 2.0 * zeta * (k * m).sqrt())
}

/// The data-based initial parameter vectors (linear values, the order of
/// [`build_model`]).
fn initial_guesses(spec: &FitSpec, f: &[f64], y: &[f64]) -> Vec<Vec<f64>> {
    let static_mass = spec.rigid_mass_kg + spec.moving_masses_kg.iter().sum::<f64>();
    // Measured peaks, largest first; the global maximum if there is none inside.
    let mut pk: Vec<usize> = (1..y.len().saturating_sub(1))
        .filter(|&i| y[i] > y[i - 1] && y[i] >= y[i + 1])
        .collect();
    pk.sort_by(|&a, &b| y[b].total_cmp(&y[a]));
    if pk.is_empty() {
        let imax = (0..y.len())
            .max_by(|&a, &b| y[a].total_cmp(&y[b]))
            .unwrap_or(0);
        pk.push(imax);
    }
    let ms = &spec.moving_masses_kg;
    let mut bases: Vec<Vec<f64>> = Vec::new();
    let (f1, q1) = (f[pk[0]], y[pk[0]] / static_mass);
    let z1 = zeta_from_peak(q1);
    match ms.len() {
        1 => {
            let (k, c) = kc_from_resonance(ms[0], f1, z1);
            bases.push(vec![k, c]);
        }
        _ => {
            // Second resonance: the second measured peak, or a decade-third
            // above / below the first when the data show only one.
            let others: Vec<f64> = if pk.len() > 1 {
                vec![f[pk[1]]]
            } else {
                vec![3.0 * f1, f1 / 3.0]
            };
            for f2 in others {
                for (a, b) in [(0usize, 1usize), (1, 0)] {
                    let mut v = vec![0.0; 4];
                    let (k, c) = kc_from_resonance(ms[a], f1, z1);
                    v[2 * a] = k;
                    v[2 * a + 1] = c;
                    let (k, c) = kc_from_resonance(ms[b], f2, 0.5);
                    v[2 * b] = k;
                    v[2 * b + 1] = c;
                    bases.push(v);
                }
            }
        }
    }
    if spec.ground {
        // Low-frequency end: |M| ≈ |static − K_g/ω²| ⇒ K_g/ω² = static ± |M|.
        let w2 = (2.0 * PI * f[0]).powi(2);
        let mut kgs = vec![(static_mass + y[0]) * w2];
        if y[0] < static_mass {
            kgs.push((static_mass - y[0]).max(0.05 * static_mass) * w2);
        }
        let mut with_ground = Vec::new();
        for b in &bases {
            for &kg in &kgs {
                let mut v = b.clone();
                v.push(kg);
                v.push(kg / (2.0 * PI * 2.0));
                with_ground.push(v);
            }
        }
        bases = with_ground;
    }
    bases
}

/// Fits `K, C` (and the ground term) of `spec` to `data`.
///
/// Errors (never a panic): masses not finite and > 0, not 1 or 2 moving
/// masses, `starts = 0`, phase requested but absent, fewer than
/// `max(2·parameters, 6)` fit-grid points within the data range, or all
/// moduli zero. A start that fails numerically is skipped; the result is the
/// start with the lowest cost, its [`FitStatus`] telling how it ended.
pub fn fit(data: &MeasuredData, spec: &FitSpec) -> Result<FitResult, BodyError> {
    data.validate()?;
    if !(spec.rigid_mass_kg.is_finite() && spec.rigid_mass_kg > 0.0) {
        return Err(invalid(
            "masses",
            format!("m2 = {} kg must be a positive number", spec.rigid_mass_kg),
        ));
    }
    if !(1..=2).contains(&spec.moving_masses_kg.len()) {
        return Err(invalid(
            "moving",
            format!(
                "{} moving masses; the model takes 1 or 2",
                spec.moving_masses_kg.len()
            ),
        ));
    }
    for &m in &spec.moving_masses_kg {
        if !(m.is_finite() && m > 0.0) {
            return Err(invalid(
                "masses",
                format!("moving mass {m} kg must be a positive number"),
            ));
        }
    }
    if spec.starts == 0 {
        return Err(invalid("starts", "at least one start is needed"));
    }
    let phase = data.unwrapped_phase();
    if spec.with_phase && phase.is_none() {
        return Err(BodyError::UnusableData {
            reason: "a modulus-and-phase fit needs a phase_deg column".into(),
        });
    }

    // Fit points: grid frequencies inside the data range, data interpolated.
    let mut f = Vec::new();
    let mut y = Vec::new();
    let mut ph = Vec::new();
    for fi in spec.grid.frequencies_hz() {
        if let Some(v) = data.interp(&data.modulus_kg, fi) {
            f.push(fi);
            y.push(v);
            ph.push(phase.as_ref().and_then(|p| data.interp(p, fi)));
        }
    }
    let need = (2 * spec.n_params()).max(6);
    if f.len() < need {
        return Err(BodyError::UnusableData {
            reason: format!(
                "only {} of the fit grid's frequencies ({:.4}–{:.4} Hz, step {} Hz) lie within the data's range {}–{} Hz; need at least {need}",
                f.len(),
                spec.grid.f_min_hz,
                spec.grid.f_max_hz(),
                spec.grid.f_step_hz,
                data.f_hz[0],
                data.f_hz[data.f_hz.len() - 1]
            ),
        });
    }
    if y.iter().all(|&v| v <= 0.0) {
        return Err(BodyError::UnusableData {
            reason: "all measured moduli are zero in the fit range".into(),
        });
    }
    let s: Vec<Complex64> = f
        .iter()
        .map(|&fi| Complex64::new(0.0, 2.0 * PI * fi))
        .collect();
    let target_complex: Option<Vec<Complex64>> = spec.with_phase.then(|| {
        y.iter()
            .zip(&ph)
            .map(|(&m, p)| Complex64::from_polar(m, p.unwrap_or(0.0).to_radians()))
            .collect()
    });

    let bases = initial_guesses(spec, &f, &y);
    let problem = Problem {
        spec,
        s: &s,
        target_modulus: &y,
        target_complex: target_complex.as_deref(),
    };
    let bounds = vec![Bound::new((-LN_LIMIT).exp(), LN_LIMIT.exp()); spec.n_params()];
    let initial: Vec<Vec<f64>> = bases.iter().take(spec.starts).cloned().collect();
    let opts = LmOptions {
        starts: spec.starts,
        seed: spec.seed,
        spread: START_SPREAD,
    };
    let Some(best) = fit_bounded(&problem, &bounds, &initial, &opts) else {
        return Err(BodyError::UnusableData {
            reason: "every start failed numerically (non-finite model values)".into(),
        });
    };
    let status = best.status;
    let cost = (best.residuals.iter().map(|r| r * r).sum::<f64>() / f.len() as f64).sqrt();
    let mut p = best.params;
    // Two equal moving masses are interchangeable: report m1 as the
    // lower-frequency one (Table 1's X/Y convention).
    let ms = &spec.moving_masses_kg;
    if ms.len() == 2 && ms[0] == ms[1] && p[0] > p[2] {
        p.swap(0, 2);
        p.swap(1, 3);
    }
    let model = build_model(spec, &p);
    let initial = build_model(spec, &bases[0]);
    let points: Vec<FitPoint> = f
        .iter()
        .zip(&y)
        .zip(&ph)
        .map(|((&fi, &yi), &pi)| {
            let m = model.apparent_mass(fi);
            FitPoint {
                f_hz: fi,
                measured_modulus_kg: yi,
                model_modulus_kg: m.norm(),
                error_kg: m.norm() - yi,
                measured_phase_deg: pi.map(wrap_deg),
                model_phase_deg: m.arg().to_degrees(),
            }
        })
        .collect();
    let n = points.len() as f64;
    let rms_modulus_kg = (points.iter().map(|p| p.error_kg * p.error_kg).sum::<f64>() / n).sqrt();
    let max_abs_error_kg = points.iter().map(|p| p.error_kg.abs()).fold(0.0, f64::max);
    Ok(FitResult {
        model,
        initial,
        rms_modulus_kg,
        max_abs_error_kg,
        rms_complex_kg: spec.with_phase.then_some(cost),
        status,
        parameters_at_bound: parameter_names(spec)
            .into_iter()
            .zip(&best.at_bound)
            .filter(|(_, &b)| b)
            .map(|(n, _)| n.to_string())
            .collect(),
        starts: best.starts,
        evaluations: best.evaluations,
        points,
    })
}

/// Names of the fitted parameters in the order of [`build_model`].
fn parameter_names(spec: &FitSpec) -> Vec<&'static str> {
    let mut v = vec!["K_b", "C_b", "K_f", "C_f"];
    v.truncate(2 * spec.moving_masses_kg.len());
    if spec.ground {
        v.extend(["K_g", "C_g"]);
    }
    v
}

/// Wraps an angle to (−180, 180] degrees.
fn wrap_deg(a: f64) -> f64 {
    let w = a - 360.0 * ((a + 180.0) / 360.0).floor();
    if w == -180.0 {
        180.0
    } else {
        w
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::body::params::Axis;
    use crate::io::defaults::conditions;

    #[test]
    fn analytic_jacobian_matches_finite_differences() {
        let model = conditions().get("footrest-4cm", Axis::Z).unwrap().model();
        let data = MeasuredData::from_model(&model, &FrequencyGrid::paper());
        let mut spec = FitSpec::new(6.0, vec![45.6]);
        spec.ground = true;
        for with_phase in [false, true] {
            spec.with_phase = with_phase;
            let f: Vec<f64> = data.f_hz.clone();
            let s: Vec<Complex64> = f
                .iter()
                .map(|&x| Complex64::new(0.0, 2.0 * PI * x))
                .collect();
            let y: Vec<f64> = data.modulus_kg.iter().map(|v| v * 1.05).collect();
            let t: Vec<Complex64> = y.iter().map(|&v| Complex64::new(v, 1.0)).collect();
            let pr = Problem {
                spec: &spec,
                s: &s,
                target_modulus: &y,
                target_complex: with_phase.then_some(&t[..]),
            };
            let p = [40000.0, 700.0, 1000.0, 100.0];
            let (rows, n) = (pr.len(), p.len());
            let mut jac = vec![0.0; rows * n];
            assert!(pr.jacobian_log(&p, &mut jac));
            let mut r0 = vec![0.0; rows];
            assert!(pr.residuals(&p, &mut r0));
            for j in 0..n {
                // Forward difference in ln p_j.
                let h: f64 = 1e-6;
                let mut q = p;
                q[j] *= h.exp();
                let mut r1 = vec![0.0; rows];
                assert!(pr.residuals(&q, &mut r1));
                for i in 0..rows {
                    let fd = (r1[i] - r0[i]) / h;
                    assert!(
                        (fd - jac[i * n + j]).abs() <= 1e-4 * (1.0 + fd.abs()),
                        "row {i} col {j}: fd {fd} vs {}",
                        jac[i * n + j]
                    );
                }
            }
        }
    }

    #[test]
    fn initial_guess_of_z_reference_is_near_table1() {
        // q = 73.8/51.6 ⇒ ζ ≈ 0.49 (true 0.473), f_n ≈ 4.9 Hz (true 5.0).
        let model = conditions().get("reference", Axis::Z).unwrap().model();
        let data = MeasuredData::from_model(&model, &FrequencyGrid::paper());
        let spec = FitSpec::new(6.0, vec![45.6]);
        let g = initial_guesses(&spec, &data.f_hz, &data.modulus_kg);
        assert!((g[0][0] / 45005.3 - 1.0).abs() < 0.15, "{:?}", g[0]);
        assert!((g[0][1] / 1360.0 - 1.0).abs() < 0.15, "{:?}", g[0]);
    }

    #[test]
    fn parameters_the_data_cannot_set_are_named() {
        // Synthetic data of Table 1's Z reference: recovered, none at a bound.
        let model = conditions().get("reference", Axis::Z).unwrap().model();
        let data = MeasuredData::from_model(&model, &FrequencyGrid::paper());
        let r = fit(&data, &FitSpec::new(6.0, vec![45.6])).unwrap();
        assert!(
            r.parameters_at_bound.is_empty(),
            "{:?}",
            r.parameters_at_bound
        );
        assert!(
            (r.model.moving[0].stiffness_n_per_m / 45005.3 - 1.0).abs() < 1e-6,
            "{:?}",
            r.model
        );
        assert!(
            (r.model.moving[0].damping_ns_per_m / 1360.0 - 1.0).abs() < 1e-6,
            "{:?}",
            r.model
        );
        // |M| ≈ 0 everywhere: no K, C of a 51.6 kg body fits it. The fit
        // ends with m1 rigid to the seat (K → e^40 N/m), where |M| is the
        // static mass at every frequency: an RMS error of 51.6 kg, a result
        // the CLI flags as a poor fit, not an error.
        let flat =
            MeasuredData::new(data.f_hz.clone(), vec![1e-300; data.f_hz.len()], None).unwrap();
        let r = fit(
            &flat,
            &FitSpec {
                starts: 2,
                ..FitSpec::new(6.0, vec![45.6])
            },
        )
        .unwrap();
        assert!(r.model.moving[0].stiffness_n_per_m > 1e15, "{:?}", r.model);
        assert!(
            (r.rms_modulus_kg - 51.6).abs() < 1e-6,
            "{}",
            r.rms_modulus_kg
        );
        assert_eq!(
            parameter_names(&FitSpec {
                ground: true,
                ..FitSpec::new(6.0, vec![1.0, 2.0])
            }),
            ["K_b", "C_b", "K_f", "C_f", "K_g", "C_g"]
        );
    }

    #[test]
    fn wraps_and_unwraps_phase() {
        assert_eq!(wrap_deg(190.0), -170.0);
        assert_eq!(wrap_deg(-180.0), 180.0);
        let d = MeasuredData::new(
            vec![1.0, 2.0, 3.0],
            vec![1.0; 3],
            Some(vec![170.0, -170.0, -150.0]),
        )
        .unwrap();
        assert_eq!(d.unwrapped_phase().unwrap(), vec![170.0, 190.0, 210.0]);
    }
}
