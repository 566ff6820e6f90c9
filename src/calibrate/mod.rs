//! Calibration of the linearised contact model to a measured seat
//! transmissibility: the foam viscosities and, optionally, the tissue damping.
//!
//! The measured transmissibility is `H(f) = ẍ2 / ẍ_s`, pelvis (or seat pad
//! under the ischial tuberosities) over floor, the quantity
//! [`crate::comfort::transmissibility::seat_transmissibility`] computes. The
//! static equilibrium does not depend on damping, so it is solved once; each
//! trial re-linearises about it with
//!
//! ```text
//! c_piece = s_k · η_k · A / L      (s_k: one scale for all foams, or one per material k)
//! c_tissue = c_t                   (optional, N s/m; the reference is 50)
//! ```
//!
//! and the residuals are `|H_model(f_i)| − |H_meas(f_i)|`, or, when the data
//! have a phase, the complex difference `H_model − H_meas` (real and
//! imaginary parts). They are minimised by the bounded multi-start
//! Levenberg–Marquardt of [`crate::fitting`] with `s_k ∈ [0.01, 100]` and
//! `c_t ∈ [0.1, 10⁵]` N s/m, starting from the file values (`s = 1`).
//! Reported: the fitted values, the RMS and maximum modulus error, and which
//! parameters ended on a bound (the data then do not determine them).

use crate::comfort::transmissibility::seat_transmissibility;
use crate::contact::statics::StaticSolution;
use crate::contact::{ContactSystem, LinearModel};
use crate::fitting::{fit_bounded, Bound, LmOptions, Residuals, Status};
use num_complex::Complex64;
use serde::Serialize;
use std::sync::Arc;

/// Bounds of a viscosity scale factor.
pub const SCALE_BOUNDS: (f64, f64) = (0.01, 100.0);
/// Bounds of the tissue damping \[N s/m\].
pub const TISSUE_DAMPING_BOUNDS: (f64, f64) = (0.1, 1e5);

/// A measured transmissibility: frequencies \[Hz\] (> 0, increasing), moduli
/// [-] and optionally phases \[degrees\].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MeasuredTransmissibility {
    /// Frequencies \[Hz\].
    pub f_hz: Vec<f64>,
    /// `|H|` [-].
    pub modulus: Vec<f64>,
    /// `arg H` \[degrees\], if measured.
    pub phase_deg: Option<Vec<f64>>,
}

/// What to fit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CalibrationSpec {
    /// Fit the foam viscosities.
    pub viscosity: bool,
    /// One scale per material (otherwise one for all).
    pub per_material: bool,
    /// Fit the tissue damping.
    pub tissue_damping: bool,
    /// Use the phase when the data have one.
    pub use_phase: bool,
    /// Solver options.
    pub lm: LmOptions,
}

impl Default for CalibrationSpec {
    fn default() -> Self {
        CalibrationSpec {
            viscosity: true,
            per_material: false,
            tissue_damping: false,
            use_phase: true,
            lm: LmOptions {
                starts: 6,
                seed: 1,
                spread: 0.7,
            },
        }
    }
}

/// Why a calibration cannot run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CalibrationError {
    /// Nothing was asked for.
    #[error("nothing to fit: ask for viscosity and/or tissue-damping")]
    NothingToFit,
    /// Viscosity asked for on a design without foam.
    #[error("design '{0}' has no foam (stiff seat): only the tissue damping can be fitted")]
    NoFoam(String),
    /// Too few data points.
    #[error("{points} transmissibility points for {params} parameters; need at least {}", params + 2)]
    TooFewPoints {
        /// Transmissibility points in the data.
        points: usize,
        /// Parameters being fitted.
        params: usize,
    },
    /// Inconsistent data.
    #[error("transmissibility data: {0}")]
    BadData(String),
    /// Every start failed.
    #[error("the fit failed: every start gave a non-finite model")]
    Failed,
}

/// A material's viscosity before and after.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CalibratedMaterial {
    /// Material name.
    pub name: String,
    /// File viscosity \[Pa s\].
    pub viscosity_before_pa_s: f64,
    /// Fitted viscosity \[Pa s\].
    pub viscosity_pa_s: f64,
    /// Fitted scale `s_k` [-].
    pub scale: f64,
    /// Whether the scale ended on a bound.
    pub at_bound: bool,
}

/// One frequency of the comparison.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CalibrationPoint {
    /// Frequency \[Hz\].
    pub f_hz: f64,
    /// Measured `|H|` [-].
    pub measured_modulus: f64,
    /// Model `|H|` before the fit [-].
    pub initial_modulus: f64,
    /// Fitted model `|H|` [-].
    pub model_modulus: f64,
    /// Fitted model phase \[degrees\].
    pub model_phase_deg: f64,
    /// Measured phase \[degrees\], if given.
    pub measured_phase_deg: Option<f64>,
}

/// The result of a calibration: the fitted values, the errors and the comparison.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Calibration {
    /// Per material (when viscosity was fitted).
    pub materials: Vec<CalibratedMaterial>,
    /// Tissue damping before \[N s/m\].
    pub tissue_damping_before_ns_per_m: f64,
    /// Fitted tissue damping \[N s/m\] (when fitted).
    pub tissue_damping_ns_per_m: Option<f64>,
    /// Whether the tissue damping ended on a bound.
    pub tissue_damping_at_bound: bool,
    /// RMS `|H_model| − |H_meas|` before the fit [-].
    pub initial_rms_error: f64,
    /// RMS `|H_model| − |H_meas|` after the fit [-].
    pub rms_error: f64,
    /// Max `||H_model| − |H_meas||` after the fit [-].
    pub max_error: f64,
    /// Whether the phase was fitted.
    pub used_phase: bool,
    /// The best start's termination.
    pub status: Status,
    /// Model against measurement at every measured frequency.
    pub points: Vec<CalibrationPoint>,
}

/// `sys` with every piece's damping scaled by `scales[material]` and the
/// tissue damping set to `tissue` (when given); materials' viscosities follow.
pub fn with_damping(sys: &ContactSystem, scales: &[f64], tissue: Option<f64>) -> ContactSystem {
    let mut s = sys.clone();
    for col in s.columns.iter_mut() {
        let n = col.n_pieces;
        for p in col.pieces[..n].iter_mut() {
            p.damping_ns_per_m *= scales[p.material];
        }
        if let Some(c) = tissue {
            col.tissue_damping_ns_per_m = c;
        }
    }
    s.materials = s
        .materials
        .iter()
        .zip(scales)
        .map(|(m, &k)| {
            let mut m = (**m).clone();
            m.viscosity_pa_s *= k;
            Arc::new(m)
        })
        .collect();
    s
}

/// The model's `H(f)` at `f_hz` for `sys` linearised about `st`.
pub fn model_transmissibility(
    sys: &ContactSystem,
    st: &StaticSolution,
    f_hz: &[f64],
) -> Vec<Complex64> {
    let lin = LinearModel::new(sys, st);
    f_hz.iter()
        .map(|&f| seat_transmissibility(&lin, f))
        .collect()
}

struct Problem<'a> {
    sys: &'a ContactSystem,
    st: &'a StaticSolution,
    data: &'a MeasuredTransmissibility,
    target: Option<Vec<Complex64>>,
    spec: CalibrationSpec,
    n_scales: usize,
}

impl Problem<'_> {
    fn split(&self, p: &[f64]) -> (Vec<f64>, Option<f64>) {
        let n_mat = self.sys.materials.len();
        let scales = if !self.spec.viscosity {
            vec![1.0; n_mat]
        } else if self.spec.per_material {
            p[..n_mat].to_vec()
        } else {
            vec![p[0]; n_mat]
        };
        let tissue = self.spec.tissue_damping.then(|| p[self.n_scales]);
        (scales, tissue)
    }
    fn h(&self, p: &[f64]) -> Vec<Complex64> {
        let (s, t) = self.split(p);
        model_transmissibility(&with_damping(self.sys, &s, t), self.st, &self.data.f_hz)
    }
}

impl Residuals for Problem<'_> {
    fn len(&self) -> usize {
        self.data.f_hz.len() * if self.target.is_some() { 2 } else { 1 }
    }
    fn residuals(&self, p: &[f64], out: &mut [f64]) -> bool {
        let h = self.h(p);
        match &self.target {
            Some(t) => {
                for i in 0..h.len() {
                    let e = h[i] - t[i];
                    out[2 * i] = e.re;
                    out[2 * i + 1] = e.im;
                }
            }
            None => {
                for i in 0..h.len() {
                    out[i] = h[i].norm() - self.data.modulus[i];
                }
            }
        }
        true
    }
}

/// Fits the damping of `sys` (linearised about `st`) to `data` (module docs).
pub fn calibrate(
    sys: &ContactSystem,
    st: &StaticSolution,
    data: &MeasuredTransmissibility,
    spec: &CalibrationSpec,
) -> Result<Calibration, CalibrationError> {
    if !spec.viscosity && !spec.tissue_damping {
        return Err(CalibrationError::NothingToFit);
    }
    if spec.viscosity && (sys.n_layers == 0 || sys.materials.is_empty()) {
        return Err(CalibrationError::NoFoam(sys.name.clone()));
    }
    let n = data.f_hz.len();
    if data.modulus.len() != n || data.phase_deg.as_ref().is_some_and(|p| p.len() != n) {
        return Err(CalibrationError::BadData("columns differ in length".into()));
    }
    if let Some(i) = (0..n).find(|&i| {
        !(data.f_hz[i].is_finite()
            && data.f_hz[i] > 0.0
            && data.modulus[i].is_finite()
            && data.modulus[i] >= 0.0)
    }) {
        return Err(CalibrationError::BadData(format!(
            "row {}: frequency must be positive and modulus non-negative",
            i + 1
        )));
    }
    let n_mat = sys.materials.len();
    let n_scales = if !spec.viscosity {
        0
    } else if spec.per_material {
        n_mat
    } else {
        1
    };
    let n_params = n_scales + usize::from(spec.tissue_damping);
    if n < n_params + 2 {
        return Err(CalibrationError::TooFewPoints {
            points: n,
            params: n_params,
        });
    }
    let used_phase = spec.use_phase && data.phase_deg.is_some();
    let target = used_phase.then(|| {
        let p = data.phase_deg.as_ref().expect("phase present");
        (0..n)
            .map(|i| Complex64::from_polar(data.modulus[i], p[i].to_radians()))
            .collect()
    });
    let c_t0 = sys
        .columns
        .first()
        .map(|c| c.tissue_damping_ns_per_m)
        .unwrap_or(50.0);
    let problem = Problem {
        sys,
        st,
        data,
        target,
        spec: *spec,
        n_scales,
    };
    let mut bounds = vec![Bound::new(SCALE_BOUNDS.0, SCALE_BOUNDS.1); n_scales];
    let mut start = vec![1.0; n_scales];
    if spec.tissue_damping {
        bounds.push(Bound::new(TISSUE_DAMPING_BOUNDS.0, TISSUE_DAMPING_BOUNDS.1));
        start.push(c_t0.clamp(
            TISSUE_DAMPING_BOUNDS.0 * 1.01,
            TISSUE_DAMPING_BOUNDS.1 / 1.01,
        ));
    }
    let fit = fit_bounded(&problem, &bounds, &[start.clone()], &spec.lm)
        .ok_or(CalibrationError::Failed)?;
    let h0 = problem.h(&start);
    let h1 = problem.h(&fit.params);
    let (scales, tissue) = problem.split(&fit.params);
    let points: Vec<CalibrationPoint> = (0..n)
        .map(|i| CalibrationPoint {
            f_hz: data.f_hz[i],
            measured_modulus: data.modulus[i],
            initial_modulus: h0[i].norm(),
            model_modulus: h1[i].norm(),
            model_phase_deg: h1[i].arg().to_degrees(),
            measured_phase_deg: data.phase_deg.as_ref().map(|p| p[i]),
        })
        .collect();
    let rms = |f: &dyn Fn(&CalibrationPoint) -> f64| {
        (points.iter().map(|p| f(p).powi(2)).sum::<f64>() / n as f64).sqrt()
    };
    let materials = if spec.viscosity {
        sys.materials
            .iter()
            .enumerate()
            .map(|(k, m)| CalibratedMaterial {
                name: m.name.clone(),
                viscosity_before_pa_s: m.viscosity_pa_s,
                viscosity_pa_s: m.viscosity_pa_s * scales[k],
                scale: scales[k],
                at_bound: fit.at_bound[if spec.per_material { k } else { 0 }],
            })
            .collect()
    } else {
        Vec::new()
    };
    Ok(Calibration {
        materials,
        tissue_damping_before_ns_per_m: c_t0,
        tissue_damping_ns_per_m: tissue,
        tissue_damping_at_bound: spec.tissue_damping && fit.at_bound[n_scales],
        initial_rms_error: rms(&|p| p.initial_modulus - p.measured_modulus),
        rms_error: rms(&|p| p.model_modulus - p.measured_modulus),
        max_error: points
            .iter()
            .map(|p| (p.model_modulus - p.measured_modulus).abs())
            .fold(0.0, f64::max),
        used_phase,
        status: fit.status,
        points,
    })
}
