//! Comfort measures: weighted r.m.s. `a_w`, SEAT, VDV and crest factor, in
//! the frequency domain (from a PSD and a transmissibility) and in the time
//! domain (from sampled floor and seat accelerations).
//!
//! ```text
//! frequency domain  a_w² = ∫ |W|² G df,   a_w,seat² = ∫ |W|² |H|² G df,   SEAT = 100 a_w,seat / a_w
//! time domain       a_w² = (1/T_a) ∫ a_w(t)² dt over the analysis window T_a
//!                   VDV = (∫ a_w(t)⁴ dt)^¼ [m/s^1.75],   crest = max|a_w(t)| / a_w [-]
//! ```
//!
//! The frequency integrals run over [`super::BAND_HZ`] on a logarithmic grid
//! (composite Simpson in `ln f`). The time-domain window skips the first
//! `settle_s` seconds so start-up transients of the model and of the digital
//! weighting filter do not count.

use super::spectra::{InputSpectrum, TimeHistory};
use super::weighting::{DigitalWeighting, Weighting};
use super::ComfortError;
use num_complex::Complex64;
use serde::{Deserialize, Serialize};

/// Default number of points of the frequency quadrature (odd, log-spaced over the band).
pub const DEFAULT_QUADRATURE_POINTS: usize = 301;

/// `∫ g(f) df ≈ Σ_k w_k g(f_k)` on a log-spaced grid (Simpson in `u = ln f`, `df = f du`).
#[derive(Debug, Clone, PartialEq)]
pub struct Quadrature {
    /// Nodes \[Hz\].
    pub f_hz: Vec<f64>,
    /// Weights \[Hz\].
    pub weight_hz: Vec<f64>,
}

impl Quadrature {
    /// Composite Simpson in `ln f` over `band_hz` with `n` nodes (made odd, ≥ 3).
    pub fn log_simpson(band_hz: (f64, f64), n: usize) -> Quadrature {
        let n = n.max(3) | 1;
        let (a, b) = (band_hz.0.ln(), band_hz.1.ln());
        let h = (b - a) / (n - 1) as f64;
        let f_hz: Vec<f64> = (0..n).map(|k| (a + h * k as f64).exp()).collect();
        let weight_hz = f_hz
            .iter()
            .enumerate()
            .map(|(k, f)| {
                let c = if k == 0 || k == n - 1 {
                    1.0
                } else if k % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                c * h / 3.0 * f
            })
            .collect();
        Quadrature { f_hz, weight_hz }
    }
}

/// An input spectrum with its weighting, pre-sampled on a quadrature, so that
/// the weighted seat r.m.s. of a design costs one transmissibility per node.
#[derive(Debug, Clone, PartialEq)]
pub struct WeightedInput {
    /// The ISO 2631-1 frequency weighting `W` applied (Wk, Wd or Wc).
    pub weighting: Weighting,
    /// Nodes \[Hz\].
    pub f_hz: Vec<f64>,
    /// `w_k G(f_k)` [(m/s²)²].
    pub power_m2s4: Vec<f64>,
    /// `w_k |W(f_k)|² G(f_k)` [(m/s²)²].
    pub weighted_power_m2s4: Vec<f64>,
}

impl WeightedInput {
    /// Samples `spectrum` and `|W|²` on `quad`.
    pub fn new(spectrum: &InputSpectrum, weighting: Weighting, quad: &Quadrature) -> WeightedInput {
        let power: Vec<f64> = quad
            .f_hz
            .iter()
            .zip(&quad.weight_hz)
            .map(|(&f, &w)| w * spectrum.psd(f))
            .collect();
        let weighted = quad
            .f_hz
            .iter()
            .zip(&power)
            .map(|(&f, &p)| p * weighting.magnitude(f).powi(2))
            .collect();
        WeightedInput {
            weighting,
            f_hz: quad.f_hz.clone(),
            power_m2s4: power,
            weighted_power_m2s4: weighted,
        }
    }

    /// Unweighted input r.m.s. `(∫ G df)^½` \[m/s²\].
    pub fn input_rms_ms2(&self) -> f64 {
        self.power_m2s4.iter().sum::<f64>().sqrt()
    }

    /// Weighted input r.m.s. `(∫ |W|² G df)^½` \[m/s²\].
    pub fn input_weighted_rms_ms2(&self) -> f64 {
        self.weighted_power_m2s4.iter().sum::<f64>().sqrt()
    }

    /// Weighted output r.m.s. `(∫ |W|² |H|² G df)^½` \[m/s²\] for transmissibility `h`.
    pub fn output_weighted_rms_ms2(&self, h: impl Fn(f64) -> Complex64) -> f64 {
        self.f_hz
            .iter()
            .zip(&self.weighted_power_m2s4)
            .map(|(&f, &p)| p * h(f).norm_sqr())
            .sum::<f64>()
            .sqrt()
    }

    /// SEAT \[%\] `= 100 a_w,seat / a_w,floor` for transmissibility `h`.
    /// An input with no weighted power is an error.
    pub fn seat_percent(&self, h: impl Fn(f64) -> Complex64) -> Result<f64, ComfortError> {
        let a_in = self.input_weighted_rms_ms2();
        if a_in.is_nan() || a_in <= 0.0 {
            return Err(ComfortError::BadPsd(
                "the input has no weighted power in the analysis band".into(),
            ));
        }
        Ok(100.0 * self.output_weighted_rms_ms2(h) / a_in)
    }
}

/// r.m.s. `(Σ x²/N)^½` of a slice [same unit as `x`]; 0 for an empty slice.
pub fn rms(x: &[f64]) -> f64 {
    if x.is_empty() {
        return 0.0;
    }
    (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt()
}

/// Vibration dose value `VDV = (Σ a_w⁴ dt)^¼` [m/s^1.75] of a weighted record.
pub fn vdv_ms175(aw_ms2: &[f64], dt_s: f64) -> f64 {
    (aw_ms2.iter().map(|a| a.powi(4)).sum::<f64>() * dt_s).powf(0.25)
}

/// Crest factor `max |a_w| / rms(a_w)` [-]; 0 for a record without motion.
pub fn crest_factor(aw_ms2: &[f64]) -> f64 {
    let r = rms(aw_ms2);
    if r > 0.0 {
        aw_ms2.iter().fold(0.0f64, |m, a| m.max(a.abs())) / r
    } else {
        0.0
    }
}

/// VDV of a stationary Gaussian weighted signal of r.m.s. `aw_ms2` over
/// `duration_s`: `E[∫a⁴dt] = 3 a_w⁴ T`, so `VDV = a_w (3 T)^¼` [m/s^1.75].
/// (ISO 2631-1's empirical estimate is `eVDV = 1.4 a_w T^¼`.)
pub fn vdv_gaussian_ms175(aw_ms2: f64, duration_s: f64) -> f64 {
    aw_ms2 * (3.0 * duration_s).powf(0.25)
}

/// Time-domain measures of one run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TimeDomainMeasures {
    /// Start of the analysis window \[s\].
    pub settle_s: f64,
    /// Length of the analysis window \[s\].
    pub window_s: f64,
    /// Unweighted floor r.m.s. \[m/s²\].
    pub input_rms_ms2: f64,
    /// Weighted floor r.m.s. \[m/s²\].
    pub input_weighted_rms_ms2: f64,
    /// Weighted seat-surface r.m.s. \[m/s²\].
    pub seat_weighted_rms_ms2: f64,
    /// SEAT \[%\].
    pub seat_percent: f64,
    /// VDV of the weighted seat-surface acceleration over the window [m/s^1.75].
    pub vdv_ms175: f64,
    /// Crest factor of the weighted seat-surface acceleration [-].
    pub crest_factor: f64,
    /// Weighted floor acceleration over the whole record \[m/s²\].
    pub input_weighted_ms2: Vec<f64>,
    /// Weighted seat-surface acceleration over the whole record \[m/s²\].
    pub seat_weighted_ms2: Vec<f64>,
}

/// Weights the floor record `input` and the seat-surface record `seat_ms2`
/// (same sampling) with the digital `weighting` and evaluates the measures
/// over the window after `settle_s`.
pub fn time_domain_measures(
    input: &TimeHistory,
    seat_ms2: &[f64],
    weighting: Weighting,
    settle_s: f64,
) -> Result<TimeDomainMeasures, ComfortError> {
    if seat_ms2.len() != input.accel_ms2.len() {
        return Err(ComfortError::BadSampling(format!(
            "seat record has {} samples, floor record {}",
            seat_ms2.len(),
            input.accel_ms2.len()
        )));
    }
    if let Some(k) = seat_ms2.iter().position(|a| !a.is_finite()) {
        return Err(ComfortError::BadSampling(format!(
            "seat acceleration sample {} is not finite",
            k + 1
        )));
    }
    if !(settle_s.is_finite() && settle_s >= 0.0) {
        return Err(ComfortError::BadParameter(format!(
            "settling time {settle_s} s must be ≥ 0"
        )));
    }
    let k0 = (settle_s / input.dt_s).ceil() as usize;
    if k0 + 16 > seat_ms2.len() {
        return Err(ComfortError::BadSampling(format!(
            "record of {:.3} s is too short for a settling time of {settle_s} s",
            input.duration_s()
        )));
    }
    let filt = DigitalWeighting::new(weighting, input.dt_s)?;
    let wi = filt.filter(&input.accel_ms2);
    let ws = filt.filter(seat_ms2);
    let a_in = rms(&wi[k0..]);
    let a_seat = rms(&ws[k0..]);
    if a_in.is_nan() || a_in <= 0.0 {
        return Err(ComfortError::BadSampling(
            "the floor record has no weighted motion in the analysis window".into(),
        ));
    }
    Ok(TimeDomainMeasures {
        settle_s: k0 as f64 * input.dt_s,
        window_s: (seat_ms2.len() - k0) as f64 * input.dt_s,
        input_rms_ms2: rms(&input.accel_ms2[k0..]),
        input_weighted_rms_ms2: a_in,
        seat_weighted_rms_ms2: a_seat,
        seat_percent: 100.0 * a_seat / a_in,
        vdv_ms175: vdv_ms175(&ws[k0..], input.dt_s),
        crest_factor: crest_factor(&ws[k0..]),
        input_weighted_ms2: wi,
        seat_weighted_ms2: ws,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_simpson_integrates_power_laws() {
        let q = Quadrature::log_simpson((0.5, 80.0), 301);
        let i: f64 = q
            .f_hz
            .iter()
            .zip(&q.weight_hz)
            .map(|(f, w)| w * f * f)
            .sum();
        let exact = (80.0f64.powi(3) - 0.5f64.powi(3)) / 3.0;
        assert!((i / exact - 1.0).abs() < 1e-7, "{i} vs {exact}");
    }

    #[test]
    fn vdv_and_crest_of_a_sine() {
        // a(t) = A sin ωt over whole periods: rms A/√2, crest √2, ∫a⁴ = 3A⁴T/8.
        let (a, dt, n) = (2.0, 1e-3, 10_000);
        let x: Vec<f64> = (0..n)
            .map(|k| a * (2.0 * std::f64::consts::PI * 5.0 * k as f64 * dt).sin())
            .collect();
        assert!((rms(&x) - a / 2f64.sqrt()).abs() < 1e-9);
        assert!((crest_factor(&x) - 2f64.sqrt()).abs() < 1e-6);
        let t = n as f64 * dt;
        assert!((vdv_ms175(&x, dt) - (3.0 * a.powi(4) * t / 8.0).powf(0.25)).abs() < 1e-9);
        assert_eq!(crest_factor(&[0.0; 4]), 0.0);
    }
}
