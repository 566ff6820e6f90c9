//! The comfort assessment of one design: SEAT, weighted r.m.s., VDV, crest
//! factor and the transmissibility peak, by one of four routes.
//!
//! | method | input | route |
//! |---|---|---|
//! | linear | PSD | SEAT in the frequency domain; VDV and crest factor from a seeded record of the PSD filtered through `H(f)` (periodic FFT, exact steady state) |
//! | linear | record | seat record = `IFFT(H · FFT(floor))` from rest (zero-padded); all measures in the time domain |
//! | nonlinear | PSD | seeded record of the PSD drives the nonlinear model (`contact::nonlinear::time_history`); time domain |
//! | nonlinear | record | the record drives the nonlinear model; time domain |
//!
//! The transmissibility peak is always that of the linearised model about the
//! static equilibrium (a property of the design, not of the input). Time-domain
//! measures use the digital weighting and skip the first `settle_s` seconds.

use super::measures::{
    time_domain_measures, Quadrature, TimeDomainMeasures, WeightedInput, DEFAULT_QUADRATURE_POINTS,
};
use super::spectra::{InputSpectrum, TimeHistory};
use super::synth::{synthesize, DEFAULT_SAMPLE_RATE_HZ};
use super::transmissibility::{
    linear_time_response, log_grid, seat_transmissibility, transmissibility_peak,
};
use super::weighting::Weighting;
use super::welch::welch;
use super::{ComfortError, BAND_HZ};
use crate::contact::nonlinear::time_history;
use crate::contact::statics::StaticSolution;
use crate::contact::{ContactSystem, LinearModel};
use serde::{Deserialize, Serialize};

/// How the seat response is computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// Linearised about static equilibrium.
    Linear,
    /// Nonlinear time integration (docs/model.md §2.3).
    Nonlinear,
}

impl Method {
    /// `"linear"` or `"nonlinear"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Method::Linear => "linear",
            Method::Nonlinear => "nonlinear",
        }
    }
}

/// The floor (seat base) excitation of an assessment: a PSD or a record.
#[derive(Debug, Clone, PartialEq)]
pub enum ComfortInput {
    /// A target PSD (records are synthesised from it when needed).
    Spectrum(InputSpectrum),
    /// A sampled floor acceleration record.
    Record(TimeHistory),
}

/// Options of an assessment.
#[derive(Debug, Clone, PartialEq)]
pub struct ComfortOptions {
    /// Linear or nonlinear response.
    pub method: Method,
    /// Frequency weighting (Wk for the vertical seat axis).
    pub weighting: Weighting,
    /// Length of synthesised records \[s\].
    pub duration_s: f64,
    /// Seed of synthesised records.
    pub seed: u64,
    /// Sample interval of synthesised records \[s\].
    pub dt_s: f64,
    /// Start of the time-domain analysis window \[s\].
    pub settle_s: f64,
    /// Points of the frequency quadrature.
    pub quadrature_points: usize,
}

impl Default for ComfortOptions {
    fn default() -> Self {
        ComfortOptions {
            method: Method::Linear,
            weighting: Weighting::Wk,
            duration_s: 60.0,
            seed: 1,
            dt_s: 1.0 / DEFAULT_SAMPLE_RATE_HZ,
            settle_s: 2.0,
            quadrature_points: DEFAULT_QUADRATURE_POINTS,
        }
    }
}

/// Curves for plots: transmissibility and spectra on a frequency grid.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ComfortCurves {
    /// Frequencies of the model curves \[Hz\].
    pub f_hz: Vec<f64>,
    /// `|H(f)|` of the linearised model [-].
    pub transmissibility: Vec<f64>,
    /// `|W(f)|` [-].
    pub weighting: Vec<f64>,
    /// `|W(f) H(f)|` [-].
    pub weighted_transmissibility: Vec<f64>,
    /// Input PSD `G(f)` [(m/s²)²/Hz] (empty for a record input).
    pub input_psd: Vec<f64>,
    /// Seat PSD `|H|² G` [(m/s²)²/Hz] (empty for a record input).
    pub seat_psd: Vec<f64>,
    /// Frequencies of the Welch estimates \[Hz\] (time-domain runs only).
    pub welch_f_hz: Vec<f64>,
    /// Welch PSD of the floor record [(m/s²)²/Hz].
    pub welch_input_psd: Vec<f64>,
    /// Welch PSD of the seat record [(m/s²)²/Hz].
    pub welch_seat_psd: Vec<f64>,
    /// `|H1|` estimated from the records [-].
    pub welch_transmissibility: Vec<f64>,
}

/// The result of an assessment (the JSON report of `cushion comfort`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ComfortAssessment {
    /// Input label (`"EM6"`, a file name).
    pub spectrum: String,
    /// `"linear"` or `"nonlinear"`.
    pub method: String,
    /// Domain of `seat_percent`: `"frequency"` or `"time"`.
    pub domain: String,
    /// Weighting used.
    pub weighting: String,
    /// Unweighted floor r.m.s. \[m/s²\].
    pub input_rms_ms2: f64,
    /// Weighted floor r.m.s. \[m/s²\].
    pub input_weighted_rms_ms2: f64,
    /// Weighted seat-surface r.m.s. \[m/s²\].
    pub seat_weighted_rms_ms2: f64,
    /// SEAT \[%\].
    pub seat_percent: f64,
    /// SEAT \[%\] in the frequency domain from the linearised model (PSD inputs only).
    pub seat_percent_frequency_domain: Option<f64>,
    /// SEAT \[%\] in the time domain (record-based runs).
    pub seat_percent_time_domain: Option<f64>,
    /// VDV of the weighted seat-surface acceleration [m/s^1.75] (time domain).
    pub vdv_ms175: Option<f64>,
    /// Crest factor of the weighted seat-surface acceleration [-] (time domain).
    pub crest_factor: Option<f64>,
    /// Peak of `|H(f)|` of the linearised model in 0.5–80 Hz [-].
    pub transmissibility_peak: f64,
    /// Its frequency \[Hz\].
    pub transmissibility_peak_hz: f64,
    /// Length of the record used \[s\] (time domain).
    pub duration_s: Option<f64>,
    /// Analysis window skipped at the start \[s\] (time domain).
    pub settle_s: Option<f64>,
    /// Seed of the synthesised record (PSD inputs in the time domain).
    pub seed: Option<u64>,
    /// Whether the nonlinear run flagged tissue bottoming out.
    pub tissue_bottoming_out: Option<bool>,
    /// Curves for plots (not serialised).
    #[serde(skip)]
    pub curves: ComfortCurves,
}

/// Welch segment length for plots \[s\].
const WELCH_SEGMENT_S: f64 = 8.0;

/// Runs the assessment of `sys` at its static equilibrium `st` (module docs).
pub fn assess(
    sys: &ContactSystem,
    st: &StaticSolution,
    input: &ComfortInput,
    label: &str,
    opts: &ComfortOptions,
) -> Result<ComfortAssessment, ComfortError> {
    let lin = LinearModel::new(sys, st);
    let (peak, peak_hz) = transmissibility_peak(&lin, BAND_HZ);
    let grid = log_grid(BAND_HZ.0, BAND_HZ.1, 300);
    let h: Vec<f64> = grid
        .iter()
        .map(|&f| seat_transmissibility(&lin, f).norm())
        .collect();
    let wm: Vec<f64> = grid.iter().map(|&f| opts.weighting.magnitude(f)).collect();
    let mut curves = ComfortCurves {
        weighted_transmissibility: h.iter().zip(&wm).map(|(a, b)| a * b).collect(),
        transmissibility: h.clone(),
        weighting: wm,
        ..Default::default()
    };
    let mut out = ComfortAssessment {
        spectrum: label.to_string(),
        method: opts.method.as_str().to_string(),
        domain: "time".into(),
        weighting: opts.weighting.name().to_string(),
        input_rms_ms2: 0.0,
        input_weighted_rms_ms2: 0.0,
        seat_weighted_rms_ms2: 0.0,
        seat_percent: 0.0,
        seat_percent_frequency_domain: None,
        seat_percent_time_domain: None,
        vdv_ms175: None,
        crest_factor: None,
        transmissibility_peak: peak,
        transmissibility_peak_hz: peak_hz,
        duration_s: None,
        settle_s: None,
        seed: None,
        tissue_bottoming_out: None,
        curves: ComfortCurves::default(),
    };
    let (record, periodic) = match input {
        ComfortInput::Spectrum(spec) => {
            let q = Quadrature::log_simpson(BAND_HZ, opts.quadrature_points);
            let wi = WeightedInput::new(spec, opts.weighting, &q);
            let seat = wi.seat_percent(|f| seat_transmissibility(&lin, f))?;
            out.seat_percent_frequency_domain = Some(seat);
            curves.input_psd = grid.iter().map(|&f| spec.psd(f)).collect();
            curves.seat_psd = curves
                .input_psd
                .iter()
                .zip(&h)
                .map(|(g, h)| g * h * h)
                .collect();
            out.seed = Some(opts.seed);
            if opts.method == Method::Linear {
                out.domain = "frequency".into();
                out.input_rms_ms2 = wi.input_rms_ms2();
                out.input_weighted_rms_ms2 = wi.input_weighted_rms_ms2();
                out.seat_weighted_rms_ms2 =
                    wi.output_weighted_rms_ms2(|f| seat_transmissibility(&lin, f));
                out.seat_percent = seat;
            }
            (
                synthesize(spec, opts.duration_s, opts.dt_s, BAND_HZ, opts.seed)?,
                true,
            )
        }
        ComfortInput::Record(r) => (r.clone(), false),
    };
    let seat_ms2 = match opts.method {
        Method::Linear => linear_time_response(&lin, &record, periodic),
        Method::Nonlinear => {
            let r = time_history(sys, st, &record.accel_ms2, record.dt_s)?;
            out.tissue_bottoming_out = Some(r.tissue_bottoming_out);
            if r.pelvis_accel_ms2.len() != record.accel_ms2.len() {
                return Err(ComfortError::BadSampling(format!(
                    "the nonlinear run returned {} samples for {} input samples",
                    r.pelvis_accel_ms2.len(),
                    record.accel_ms2.len()
                )));
            }
            r.pelvis_accel_ms2
        }
    };
    let td: TimeDomainMeasures =
        time_domain_measures(&record, &seat_ms2, opts.weighting, opts.settle_s)?;
    out.seat_percent_time_domain = Some(td.seat_percent);
    out.vdv_ms175 = Some(td.vdv_ms175);
    out.crest_factor = Some(td.crest_factor);
    out.duration_s = Some(record.duration_s());
    out.settle_s = Some(td.settle_s);
    if out.domain == "time" {
        out.input_rms_ms2 = td.input_rms_ms2;
        out.input_weighted_rms_ms2 = td.input_weighted_rms_ms2;
        out.seat_weighted_rms_ms2 = td.seat_weighted_rms_ms2;
        out.seat_percent = td.seat_percent;
    }
    let k0 = (td.settle_s / record.dt_s).round() as usize;
    let seg = ((WELCH_SEGMENT_S / record.dt_s).round() as usize).max(64);
    let w = welch(
        &record.accel_ms2[k0..],
        Some(&seat_ms2[k0..]),
        record.dt_s,
        seg,
    );
    let keep: Vec<usize> = (0..w.f_hz.len())
        .filter(|&k| w.f_hz[k] >= BAND_HZ.0 && w.f_hz[k] <= BAND_HZ.1)
        .collect();
    curves.welch_f_hz = keep.iter().map(|&k| w.f_hz[k]).collect();
    curves.welch_input_psd = keep.iter().map(|&k| w.pxx[k]).collect();
    curves.welch_seat_psd = keep.iter().map(|&k| w.pyy[k]).collect();
    curves.welch_transmissibility = keep.iter().map(|&k| w.h1[k].norm()).collect();
    curves.f_hz = grid;
    out.curves = curves;
    Ok(out)
}
