//! A foam law from a compression test: loading branch, analytic or
//! tabulated fit, fit quality, and the viscosity from a loss factor.
//!
//! **Loading branch.** A test record (strain, stress in the order recorded)
//! may hold several load/unload cycles. Its turning points are found with a
//! hysteresis of 2 % of the strain range (smaller reversals are noise); a
//! loading run goes from a strain minimum to the next maximum. The last run
//! that reaches 90 % of the record's largest strain is used, as ISO 3386-1
//! evaluates the last (fourth) loading. A record that only loads is one run.
//!
//! **Unusable data** are refused ([`CurveError`]): a non-finite value, strain
//! outside `0 ≤ ε < 1`, negative stress, fewer than [`MIN_POINTS`] points on
//! the branch, strain not strictly increasing on it, or stress falling on it
//! by more than [`STRESS_DROP_TOLERANCE`] of its peak (non-monotone).
//!
//! **Analytic law** (docs/model.md §2.2),
//! `σ(ε) = A_m(1 − exp(−(E/A_m) ε (1 − ε)^m)) + B (ε/(1 − ε))^n`, fitted by
//! bounded, log-parametrised multi-start Levenberg–Marquardt
//! ([`crate::fitting`]) on the residuals `σ_model(ε_i) − σ_i` \[kPa\]. Only
//! starts whose law is strictly increasing on `0 < ε ≤ 0.95` count (the
//! material file demands it). Initial values: `E` from the first points'
//! slope, `A_m` from the stress near 40 %, `m = 2`, `n = 2.5`, `B` from the
//! stress at the largest strain.
//!
//! **Tabulated law.** The branch's stresses are made non-decreasing by
//! isotonic regression (pool-adjacent-violators, least squares), then
//! resampled at evenly spaced strains from the first to the last measured
//! one. A flat stretch gets a slope of 1e-4 × the peak stress per unit
//! strain so the law stays strictly increasing.
//!
//! **Quality**: RMS and maximum of `|σ_law(ε_i) − σ_i|` \[kPa\] over the
//! branch, and `R² = 1 − Σ(σ_law − σ_i)² / Σ(σ_i − mean σ)²`.
//!
//! **Viscosity from a loss factor.** A Voigt column of thickness `L` and
//! area `A` carries `A σ_e(ε) + c δ̇` with `c = η A / L` (docs/model.md §2.2), i.e.
//! the stress `σ = σ_e(ε) + η ε̇`. About a working strain `ε₀`, a harmonic
//! strain `ε̂ e^{jωt}` gives `σ̂ = (E_t + jωη) ε̂` with the tangent modulus
//! `E_t = dσ_e/dε(ε₀)`, so `tan δ = ωη / E_t` and
//!
//! ```text
//! η = tan δ · E_t(ε₀) / (2π f)      [Pa s]
//! ```
//!
//! A Voigt element's loss factor grows with frequency while foams' is
//! nearly constant, so the `η` found matches the measured damping at `f` only.

use super::law::{AnalyticLaw, StressStrainLaw};
use super::tabulated::TabulatedLaw;
use crate::fitting::{fit_bounded, Bound, LmOptions, Residuals, Status};
use serde::Serialize;

/// Fewest points on the loading branch.
pub const MIN_POINTS: usize = 5;
/// A stress fall on the loading branch larger than this fraction of its peak is refused.
pub const STRESS_DROP_TOLERANCE: f64 = 0.05;
/// Hysteresis of the turning-point detection, as a fraction of the strain range.
pub const TURNING_HYSTERESIS: f64 = 0.02;
/// Default number of points of a resampled tabulated law.
pub const DEFAULT_TABLE_POINTS: usize = 16;

/// Why a compression test cannot be used. `index` is the 0-based position
/// in the record as given (the reader maps it to a file line).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CurveError {
    /// A value is not a finite number.
    #[error("point {}: {value} is not a finite number", index + 1)]
    NotFinite {
        /// Position in the record.
        index: usize,
        /// The offending value (NaN or an infinity).
        value: f64,
    },
    /// Strain outside `0 ≤ ε < 1`.
    #[error("point {}: strain {value} must satisfy 0 ≤ ε < 1 (a foam cannot be compressed to zero thickness)", index + 1)]
    StrainOutOfRange {
        /// Position in the record.
        index: usize,
        /// The strain `ε` found \[-\].
        value: f64,
    },
    /// A point of the record has a negative stress.
    #[error("point {}: stress {value_kpa} kPa is negative (the foam only pushes; subtract the load cell's offset first)", index + 1)]
    NegativeStress {
        /// Position in the record.
        index: usize,
        /// The stress \[kPa\].
        value_kpa: f64,
    },
    /// Too few points on the loading branch.
    #[error("the loading branch has {found} points; at least {MIN_POINTS} are needed")]
    TooFewPoints {
        /// Points on the loading branch.
        found: usize,
    },
    /// Strain not strictly increasing on the loading branch.
    #[error("point {}: strain {value} does not increase on the loading branch (previous {previous}): data are not monotone", index + 1)]
    StrainNotIncreasing {
        /// Position in the record.
        index: usize,
        /// The strain `ε` at this point \[-\].
        value: f64,
        /// The strain of the point before it \[-\].
        previous: f64,
    },
    /// Stress falls on the loading branch by more than the tolerance.
    #[error(
        "point {}: stress falls to {value_kpa} kPa after {peak_kpa} kPa on the loading branch (more than {}% of the peak): data are not monotone",
        index + 1,
        STRESS_DROP_TOLERANCE * 100.0
    )]
    StressNotMonotone {
        /// Position in the record.
        index: usize,
        /// The stress \[kPa\].
        value_kpa: f64,
        /// The highest stress before it \[kPa\].
        peak_kpa: f64,
    },
    /// No start of the fit gave a usable (monotone, finite) law.
    #[error(
        "the analytic fit found no strictly increasing law that fits the data; try --law tabulated"
    )]
    NoAdmissibleFit,
    /// A parameter of the fit is unusable.
    #[error("{0}")]
    BadParameter(String),
}

/// The loading branch of a compression test.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LoadingBranch {
    /// Strains, strictly increasing [-].
    pub strain: Vec<f64>,
    /// Stresses \[Pa\].
    pub stress_pa: Vec<f64>,
    /// Position in the record of the branch's first point.
    pub first_index: usize,
    /// Loading runs found in the record (cycles).
    pub cycles: usize,
}

/// Checks a record (strain [-], stress \[Pa\], in the order recorded) and
/// returns its loading branch (module docs).
pub fn loading_branch(strain: &[f64], stress_pa: &[f64]) -> Result<LoadingBranch, CurveError> {
    let n = strain.len().min(stress_pa.len());
    for i in 0..n {
        for v in [strain[i], stress_pa[i]] {
            if !v.is_finite() {
                return Err(CurveError::NotFinite { index: i, value: v });
            }
        }
        if !(0.0..1.0).contains(&strain[i]) {
            return Err(CurveError::StrainOutOfRange {
                index: i,
                value: strain[i],
            });
        }
        if stress_pa[i] < 0.0 {
            return Err(CurveError::NegativeStress {
                index: i,
                value_kpa: stress_pa[i] / 1e3,
            });
        }
    }
    if n < MIN_POINTS {
        return Err(CurveError::TooFewPoints { found: n });
    }
    // Turning points with hysteresis: runs[k] = (start index, end index) of loading run k.
    let (lo, hi) = strain[..n]
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &e| {
            (a.min(e), b.max(e))
        });
    let h = TURNING_HYSTERESIS * (hi - lo);
    let mut runs: Vec<(usize, usize)> = Vec::new();
    let (mut up, mut ext, mut run_start) = (true, 0usize, 0usize);
    for i in 1..n {
        if up {
            if strain[i] > strain[ext] {
                ext = i;
            } else if strain[ext] - strain[i] > h {
                runs.push((run_start, ext));
                up = false;
                ext = i;
            }
        } else if strain[i] <= strain[ext] {
            // Ties move the minimum to the later sample, so a reloading run
            // starts at its own first point.
            ext = i;
        } else if strain[i] - strain[ext] > h {
            run_start = ext;
            up = true;
            ext = i;
        }
    }
    if up {
        runs.push((run_start, ext));
    }
    let reach = lo + 0.9 * (hi - lo);
    let &(a, b) = runs
        .iter()
        .rev()
        .find(|(_, e)| strain[*e] >= reach)
        .unwrap_or(runs.last().expect("at least one run"));
    let (e, s) = (&strain[a..=b], &stress_pa[a..=b]);
    if e.len() < MIN_POINTS {
        return Err(CurveError::TooFewPoints { found: e.len() });
    }
    let smax = s.iter().cloned().fold(0.0, f64::max);
    let mut peak = s[0];
    for k in 1..e.len() {
        if e[k] <= e[k - 1] {
            return Err(CurveError::StrainNotIncreasing {
                index: a + k,
                value: e[k],
                previous: e[k - 1],
            });
        }
        if s[k] < peak - STRESS_DROP_TOLERANCE * smax {
            return Err(CurveError::StressNotMonotone {
                index: a + k,
                value_kpa: s[k] / 1e3,
                peak_kpa: peak / 1e3,
            });
        }
        peak = peak.max(s[k]);
    }
    Ok(LoadingBranch {
        strain: e.to_vec(),
        stress_pa: s.to_vec(),
        first_index: a,
        cycles: runs.len(),
    })
}

/// How well a law matches the branch (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FitQuality {
    /// `RMS(σ_law − σ_i)` \[kPa\].
    pub rms_error_kpa: f64,
    /// `max |σ_law − σ_i|` \[kPa\].
    pub max_error_kpa: f64,
    /// Coefficient of determination [-].
    pub r_squared: f64,
    /// Points compared.
    pub points: usize,
}

/// The quality of `law` on `(strain, stress_pa)`.
pub fn quality(law: &StressStrainLaw, strain: &[f64], stress_pa: &[f64]) -> FitQuality {
    let n = strain.len().max(1) as f64;
    let mean = stress_pa.iter().sum::<f64>() / n;
    let (mut ss_res, mut ss_tot, mut max) = (0.0, 0.0, 0.0f64);
    for (&e, &s) in strain.iter().zip(stress_pa) {
        let r = law.stress(e) - s;
        ss_res += r * r;
        ss_tot += (s - mean) * (s - mean);
        max = max.max(r.abs());
    }
    FitQuality {
        rms_error_kpa: (ss_res / n).sqrt() / 1e3,
        max_error_kpa: max / 1e3,
        r_squared: if ss_tot > 0.0 {
            1.0 - ss_res / ss_tot
        } else {
            0.0
        },
        points: strain.len(),
    }
}

/// Bounds of the analytic fit, `(A_m [Pa], E [Pa], m, B [Pa], n)`.
pub const ANALYTIC_BOUNDS: [(f64, f64); 5] = [
    (10.0, 1e7),
    (100.0, 1e9),
    (0.05, 8.0),
    (1e-3, 1e8),
    (0.2, 8.0),
];

/// An analytic fit and how it went.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AnalyticFit {
    /// The fitted analytic law `σ(ε)` (docs/model.md §2.2).
    pub law: AnalyticLaw,
    /// Its quality on the branch.
    pub quality: FitQuality,
    /// The best start's termination.
    pub status: Status,
    /// Names of the parameters that ended on a bound of [`ANALYTIC_BOUNDS`].
    pub at_bound: Vec<&'static str>,
    /// Starts run.
    pub starts: usize,
}

/// Which analytic parameters are free; the fixed ones take `fixed`'s values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnalyticFreedom {
    /// `[A_m, E, m, B, n]` free?
    pub free: [bool; 5],
    /// Values of the fixed parameters (and the start of the free ones when no better start is known).
    pub fixed: AnalyticLaw,
    /// Fix `E/A_m` to `fixed`'s ratio (E then follows A_m; `free[1]` is ignored).
    pub tie_e_to_a_m: bool,
}

struct CurveProblem<'a> {
    strain: &'a [f64],
    stress_kpa: Vec<f64>,
    freedom: AnalyticFreedom,
}

impl CurveProblem<'_> {
    fn law(&self, p: &[f64]) -> AnalyticLaw {
        let f = &self.freedom;
        let mut v = [
            f.fixed.a_m_pa,
            f.fixed.e_pa,
            f.fixed.m,
            f.fixed.b_pa,
            f.fixed.n,
        ];
        let mut k = 0;
        for (j, slot) in v.iter_mut().enumerate() {
            if f.free[j] && !(j == 1 && f.tie_e_to_a_m) {
                *slot = p[k];
                k += 1;
            }
        }
        if f.tie_e_to_a_m {
            v[1] = v[0] * f.fixed.e_pa / f.fixed.a_m_pa;
        }
        AnalyticLaw {
            a_m_pa: v[0],
            e_pa: v[1],
            m: v[2],
            b_pa: v[3],
            n: v[4],
        }
    }
    fn free_indices(&self) -> Vec<usize> {
        (0..5)
            .filter(|&j| self.freedom.free[j] && !(j == 1 && self.freedom.tie_e_to_a_m))
            .collect()
    }
}

impl Residuals for CurveProblem<'_> {
    fn len(&self) -> usize {
        self.strain.len()
    }
    fn residuals(&self, p: &[f64], out: &mut [f64]) -> bool {
        let law = self.law(p);
        let n = self.strain.len();
        for ((o, &e), &s) in out[..n]
            .iter_mut()
            .zip(self.strain)
            .zip(&self.stress_kpa[..n])
        {
            *o = law.stress_and_tangent(e).0 / 1e3 - s;
        }
        true
    }
    fn admissible(&self, p: &[f64]) -> bool {
        StressStrainLaw::Analytic(self.law(p))
            .check_monotone()
            .is_ok()
    }
}

fn interp(x: &[f64], y: &[f64], at: f64) -> f64 {
    if at <= x[0] {
        return y[0];
    }
    let j = x.partition_point(|&v| v < at);
    if j >= x.len() {
        return y[y.len() - 1];
    }
    let t = (at - x[j - 1]) / (x[j] - x[j - 1]);
    y[j - 1] + t * (y[j] - y[j - 1])
}

/// Data-based initial values `[A_m, E, m, B, n]` (module docs).
fn initial_guesses(strain: &[f64], stress_pa: &[f64]) -> Vec<[f64; 5]> {
    let small: Vec<usize> = (0..strain.len())
        .filter(|&i| strain[i] <= 0.05_f64.max(strain[2.min(strain.len() - 1)]))
        .collect();
    let (sx, sxy) = small.iter().fold((0.0, 0.0), |(a, b), &i| {
        (a + strain[i] * strain[i], b + strain[i] * stress_pa[i])
    });
    let e0 = if sx > 0.0 { (sxy / sx).max(1e3) } else { 1e5 };
    let smax = stress_pa.iter().cloned().fold(0.0, f64::max).max(1.0);
    let a0 = interp(strain, stress_pa, 0.4)
        .clamp(0.05 * smax, smax)
        .max(20.0);
    let emax = strain[strain.len() - 1];
    let mut out = Vec::new();
    for (m, n) in [(2.0, 2.5), (1.0, 1.5), (3.0, 3.5)] {
        let plateau = a0 * (1.0 - (-(e0 / a0) * emax * (1.0 - emax).powf(m)).exp());
        let q = (emax / (1.0 - emax)).powf(n);
        let b0 = ((smax - plateau).max(0.05 * a0) / q.max(1e-6)).clamp(1e-2, 1e7);
        out.push([a0, e0.clamp(200.0, 5e8), m, b0, n]);
    }
    out
}

/// Fits the analytic law with the parameters `freedom` leaves free to the
/// branch `(strain, stress_pa)` (module docs). `starts` and `seed` as in
/// [`LmOptions`].
pub fn fit_analytic_with(
    strain: &[f64],
    stress_pa: &[f64],
    freedom: AnalyticFreedom,
    initial: Option<&[[f64; 5]]>,
    opts: &LmOptions,
) -> Result<AnalyticFit, CurveError> {
    if strain.len() != stress_pa.len() || strain.is_empty() {
        return Err(CurveError::BadParameter(
            "strain and stress lists must be non-empty and of equal length".into(),
        ));
    }
    let problem = CurveProblem {
        strain,
        stress_kpa: stress_pa.iter().map(|s| s / 1e3).collect(),
        freedom,
    };
    let idx = problem.free_indices();
    if idx.is_empty() {
        return Err(CurveError::BadParameter("no parameter is free".into()));
    }
    let bases: Vec<[f64; 5]> = match initial {
        Some(v) => v.to_vec(),
        None => initial_guesses(strain, stress_pa),
    };
    let starts: Vec<Vec<f64>> = bases
        .iter()
        .map(|b| {
            idx.iter()
                .map(|&j| {
                    let (lo, hi) = ANALYTIC_BOUNDS[j];
                    b[j].clamp(lo * 1.01, hi / 1.01)
                })
                .collect()
        })
        .collect();
    let bounds: Vec<Bound> = idx
        .iter()
        .map(|&j| Bound::new(ANALYTIC_BOUNDS[j].0, ANALYTIC_BOUNDS[j].1))
        .collect();
    let fit = fit_bounded(&problem, &bounds, &starts, opts).ok_or(CurveError::NoAdmissibleFit)?;
    let law = problem.law(&fit.params);
    const NAMES: [&str; 5] = ["a_m_kpa", "e_kpa", "m", "b_kpa", "n"];
    let at_bound = idx
        .iter()
        .zip(&fit.at_bound)
        .filter(|(_, &b)| b)
        .map(|(&j, _)| NAMES[j])
        .collect();
    Ok(AnalyticFit {
        quality: quality(&StressStrainLaw::Analytic(law), strain, stress_pa),
        law,
        status: fit.status,
        at_bound,
        starts: fit.starts,
    })
}

/// Fits all five parameters of the analytic law to a loading branch.
pub fn fit_analytic(branch: &LoadingBranch, opts: &LmOptions) -> Result<AnalyticFit, CurveError> {
    let fixed = AnalyticLaw {
        a_m_pa: 1e4,
        e_pa: 1e5,
        m: 2.0,
        b_pa: 1e3,
        n: 2.5,
    };
    let freedom = AnalyticFreedom {
        free: [true; 5],
        fixed,
        tie_e_to_a_m: false,
    };
    fit_analytic_with(&branch.strain, &branch.stress_pa, freedom, None, opts)
}

/// Least-squares non-decreasing fit of `y` (pool-adjacent-violators).
pub fn isotonic(y: &[f64]) -> Vec<f64> {
    let mut blocks: Vec<(f64, usize)> = Vec::with_capacity(y.len());
    for &v in y {
        blocks.push((v, 1));
        while blocks.len() > 1 {
            let (b, nb) = blocks[blocks.len() - 1];
            let (a, na) = blocks[blocks.len() - 2];
            if a <= b {
                break;
            }
            blocks.pop();
            let last = blocks.len() - 1;
            blocks[last] = ((a * na as f64 + b * nb as f64) / (na + nb) as f64, na + nb);
        }
    }
    blocks
        .iter()
        .flat_map(|&(v, n)| std::iter::repeat_n(v, n))
        .collect()
}

/// A tabulated law resampled from a loading branch, with its quality.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TabulatedFit {
    /// The tabulated law: the isotonic loading branch resampled, with a monotone interpolant.
    pub law: TabulatedLaw,
    /// Its quality on the branch (raw data, before isotonic regression).
    pub quality: FitQuality,
}

/// Resamples a loading branch at `points` (≥ 3) evenly spaced strains into a
/// monotone tabulated law (module docs).
pub fn fit_tabulated(branch: &LoadingBranch, points: usize) -> Result<TabulatedFit, CurveError> {
    if points < 3 {
        return Err(CurveError::BadParameter(format!(
            "a tabulated law needs at least 3 points, asked for {points}"
        )));
    }
    let (x, y) = (&branch.strain, isotonic(&branch.stress_pa));
    let (e0, e1) = (x[0], x[x.len() - 1]);
    let peak = y[y.len() - 1].max(1.0);
    let mut es = Vec::with_capacity(points);
    let mut ss: Vec<f64> = Vec::with_capacity(points);
    for k in 0..points {
        let e = e0 + (e1 - e0) * k as f64 / (points - 1) as f64;
        let mut s = interp(x, &y, e).max(0.0);
        if let (Some(&pe), Some(&ps)) = (es.last(), ss.last()) {
            s = s.max(ps + 1e-4 * peak * (e - pe));
        } else if e > 0.0 {
            s = s.max(1e-4 * peak * e);
        }
        es.push(e);
        ss.push(s);
    }
    let law = TabulatedLaw::new(&es, &ss)
        .map_err(|p| CurveError::BadParameter(format!("resampled table: {p}")))?;
    let q = quality(
        &StressStrainLaw::Tabulated(law.clone()),
        &branch.strain,
        &branch.stress_pa,
    );
    Ok(TabulatedFit { law, quality: q })
}

/// `η = tan δ · E_t(ε₀) / (2π f)` \[Pa s\] (module docs): the Voigt viscosity
/// whose loss factor at `f_hz` about strain `strain` is `tan_delta`.
pub fn viscosity_from_loss_factor(
    law: &StressStrainLaw,
    tan_delta: f64,
    f_hz: f64,
    strain: f64,
) -> Result<f64, CurveError> {
    if !(tan_delta.is_finite() && tan_delta > 0.0) {
        return Err(CurveError::BadParameter(format!(
            "loss factor tan δ = {tan_delta} must be a positive number"
        )));
    }
    if !(f_hz.is_finite() && f_hz > 0.0) {
        return Err(CurveError::BadParameter(format!(
            "frequency {f_hz} Hz must be a positive number"
        )));
    }
    if !(strain.is_finite() && strain > 0.0 && strain < 0.95) {
        return Err(CurveError::BadParameter(format!(
            "working strain {strain} must lie in (0, 0.95)"
        )));
    }
    let et = law.stress_and_tangent(strain).1;
    Ok(tan_delta * et / (2.0 * std::f64::consts::PI * f_hz))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_distr::{Distribution, Normal};

    fn mat3() -> AnalyticLaw {
        AnalyticLaw {
            a_m_pa: 24e3,
            e_pa: 192e3,
            m: 2.0,
            b_pa: 3.6e3,
            n: 2.5,
        }
    }

    fn sample(law: &AnalyticLaw, n: usize, e_max: f64) -> (Vec<f64>, Vec<f64>) {
        let e: Vec<f64> = (1..=n).map(|k| e_max * k as f64 / n as f64).collect();
        let s = e.iter().map(|&x| law.stress_and_tangent(x).0).collect();
        (e, s)
    }

    #[test]
    fn recovers_mat3_from_a_clean_curve() {
        let (e, s) = sample(&mat3(), 60, 0.8);
        let b = loading_branch(&e, &s).unwrap();
        let f = fit_analytic(&b, &LmOptions::default()).unwrap();
        let l = f.law;
        for (got, want) in [
            (l.a_m_pa, 24e3),
            (l.e_pa, 192e3),
            (l.m, 2.0),
            (l.b_pa, 3.6e3),
            (l.n, 2.5),
        ] {
            assert!((got / want - 1.0).abs() < 1e-4, "{l:?}");
        }
        assert!(
            f.quality.rms_error_kpa < 1e-4 && f.quality.r_squared > 0.999_999_9,
            "{:?}",
            f.quality
        );
    }

    #[test]
    fn noisy_curve_gives_the_curve_within_the_noise() {
        // 1 % Gaussian noise on the stress (σ_noise = 0.01 σ): the fitted curve
        // stays within 2 % of the true law over the tested range.
        let truth = mat3();
        let (e, mut s) = sample(&truth, 80, 0.8);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let nrm = Normal::new(0.0, 0.01).unwrap();
        for v in s.iter_mut() {
            *v *= 1.0 + nrm.sample(&mut rng);
        }
        let b = loading_branch(&e, &s).unwrap();
        let f = fit_analytic(&b, &LmOptions::default()).unwrap();
        let fitted = StressStrainLaw::Analytic(f.law);
        for k in 1..=80 {
            let x = 0.01 * k as f64;
            let want = truth.stress_and_tangent(x).0;
            assert!(
                (fitted.stress(x) / want - 1.0).abs() < 0.02,
                "ε = {x}: {} vs {want}",
                fitted.stress(x)
            );
        }
        assert!(
            (f.law.a_m_pa / 24e3 - 1.0).abs() < 0.05 && (f.law.e_pa / 192e3 - 1.0).abs() < 0.1,
            "{:?}",
            f.law
        );
        assert!(f.quality.r_squared > 0.99);
    }

    #[test]
    fn last_loading_of_several_cycles_is_used() {
        // Three cycles 0 → 0.7 → 0; the last loading is 10 % softer than the first two.
        let law = mat3();
        let (mut e, mut s) = (Vec::new(), Vec::new());
        for c in 0..3 {
            let f = if c == 2 { 0.9 } else { 1.0 };
            for k in 0..=35 {
                let x = 0.02 * k as f64;
                e.push(x);
                s.push(f * law.stress_and_tangent(x).0);
            }
            for k in (0..35).rev() {
                let x = 0.02 * k as f64;
                e.push(x);
                s.push(0.5 * law.stress_and_tangent(x).0);
            }
        }
        let b = loading_branch(&e, &s).unwrap();
        assert_eq!(b.cycles, 3);
        assert_eq!(b.strain.len(), 36);
        assert!((b.stress_pa[20] - 0.9 * law.stress_and_tangent(0.4).0).abs() < 1e-9);
    }

    #[test]
    fn unusable_data_are_refused() {
        let e = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6];
        let s = [1e3, 2e3, 3e3, 4e3, 5e3, 6e3];
        assert!(matches!(
            loading_branch(&e[..4], &s[..4]),
            Err(CurveError::TooFewPoints { found: 4 })
        ));
        let mut bad = e;
        bad[3] = 1.0;
        assert!(matches!(
            loading_branch(&bad, &s),
            Err(CurveError::StrainOutOfRange { index: 3, .. })
        ));
        let mut neg = s;
        neg[2] = -10.0;
        assert!(matches!(
            loading_branch(&e, &neg),
            Err(CurveError::NegativeStress { index: 2, .. })
        ));
        let mut drop = s;
        drop[4] = 1e3;
        assert!(matches!(
            loading_branch(&e, &drop),
            Err(CurveError::StressNotMonotone { index: 4, .. })
        ));
        let mut rev = e;
        rev[4] = 0.395;
        assert!(matches!(
            loading_branch(&rev, &s),
            Err(CurveError::StrainNotIncreasing { index: 4, .. })
        ));
    }

    #[test]
    fn isotonic_regression_by_hand() {
        assert_eq!(isotonic(&[1.0, 3.0, 2.0, 4.0]), vec![1.0, 2.5, 2.5, 4.0]);
        assert_eq!(isotonic(&[3.0, 2.0, 1.0]), vec![2.0, 2.0, 2.0]);
    }

    #[test]
    fn tabulated_resample_is_monotone_and_close() {
        let (e, s) = sample(&mat3(), 60, 0.8);
        let b = loading_branch(&e, &s).unwrap();
        let t = fit_tabulated(&b, 24).unwrap();
        let law = StressStrainLaw::Tabulated(t.law);
        assert!(law.check_monotone().is_ok());
        // PCHIP on 24 points of a smooth curve: within 3 % of the peak stress everywhere.
        assert!(
            t.quality.max_error_kpa < 0.03 * s[59] / 1e3,
            "{:?}",
            t.quality
        );
    }

    #[test]
    fn loss_factor_conversion_by_hand() {
        // Linear law σ = E ε (tabulated): E_t = E, so η = tanδ E/(2πf).
        let law =
            StressStrainLaw::Tabulated(TabulatedLaw::new(&[0.5, 0.9], &[50e3, 90e3]).unwrap());
        let eta = viscosity_from_loss_factor(&law, 0.2, 3.0, 0.4).unwrap();
        assert!((eta - 0.2 * 100e3 / (2.0 * std::f64::consts::PI * 3.0)).abs() < 1e-6);
        assert!(viscosity_from_loss_factor(&law, -1.0, 3.0, 0.4).is_err());
    }
}
