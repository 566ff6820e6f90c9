//! Seeded random time histories matching a target PSD.
//!
//! For `N` samples at interval `T` the record has frequency lines
//! `f_k = k/(N T)`, spacing `Δf = 1/(N T)`. Every line inside the band gets
//! independent Gaussian cosine and sine amplitudes,
//!
//! ```text
//! x(t) = Σ_k A_k cos(2π f_k t) + B_k sin(2π f_k t),   A_k, B_k ~ N(0, G(f_k) Δf)
//! ```
//!
//! so `E[x²] = Σ_k G(f_k) Δf ≈ ∫ G df`: a stationary Gaussian process with the
//! target PSD, periodic over the record. The sum is one inverse FFT
//! (rustfft); the random numbers come from ChaCha8 seeded with `seed`, so a
//! seed always gives the same record.

use super::spectra::{InputSpectrum, TimeHistory};
use super::ComfortError;
use num_complex::Complex64;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use rustfft::FftPlanner;

/// Default sample rate of synthesised records \[Hz\] (above 2 f2 = 200 Hz of the weightings).
pub const DEFAULT_SAMPLE_RATE_HZ: f64 = 400.0;

/// Generates `duration_s` of floor acceleration sampled every `dt_s`, with
/// lines only inside `band_hz = (f_lo, f_hi)`, from the seed `seed` (module docs).
pub fn synthesize(
    spectrum: &InputSpectrum,
    duration_s: f64,
    dt_s: f64,
    band_hz: (f64, f64),
    seed: u64,
) -> Result<TimeHistory, ComfortError> {
    if !(duration_s.is_finite() && duration_s > 0.0) {
        return Err(ComfortError::BadParameter(format!(
            "duration {duration_s} s must be positive and finite"
        )));
    }
    if !(dt_s.is_finite() && dt_s > 0.0) {
        return Err(ComfortError::BadSampling(format!(
            "sample interval {dt_s} s must be positive and finite"
        )));
    }
    let n = (duration_s / dt_s).round() as usize;
    if n < 16 {
        return Err(ComfortError::BadParameter(format!(
            "duration {duration_s} s gives {n} samples at {dt_s} s; at least 16 are needed"
        )));
    }
    let df = 1.0 / (n as f64 * dt_s);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut y = vec![Complex64::new(0.0, 0.0); n];
    // Lines strictly below the Nyquist line so each has an independent conjugate partner.
    for k in 1..n.div_ceil(2) {
        let f = k as f64 * df;
        let a: f64 = StandardNormal.sample(&mut rng);
        let b: f64 = StandardNormal.sample(&mut rng);
        if f < band_hz.0 || f > band_hz.1 {
            continue;
        }
        let sigma = (spectrum.psd(f) * df).sqrt();
        let c = Complex64::new(a * sigma, -b * sigma) * 0.5;
        y[k] = c;
        y[n - k] = c.conj();
    }
    FftPlanner::<f64>::new().plan_fft_inverse(n).process(&mut y);
    TimeHistory::new(dt_s, y.iter().map(|c| c.re).collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::comfort::spectra::Iso7096Class;

    #[test]
    fn same_seed_same_record_other_seed_other_record() {
        let s = InputSpectrum::Class(Iso7096Class::EM6);
        let a = synthesize(&s, 4.0, 1.0 / 400.0, (0.5, 80.0), 7).unwrap();
        let b = synthesize(&s, 4.0, 1.0 / 400.0, (0.5, 80.0), 7).unwrap();
        let c = synthesize(&s, 4.0, 1.0 / 400.0, (0.5, 80.0), 8).unwrap();
        assert_eq!(a, b);
        assert_ne!(a.accel_ms2, c.accel_ms2);
        assert_eq!(a.accel_ms2.len(), 1600);
    }

    #[test]
    fn bad_arguments_are_errors() {
        let s = InputSpectrum::Class(Iso7096Class::EM6);
        assert!(synthesize(&s, -1.0, 0.01, (0.5, 80.0), 1).is_err());
        assert!(synthesize(&s, 0.01, 0.01, (0.5, 80.0), 1).is_err());
        assert!(synthesize(&s, 1.0, 0.0, (0.5, 80.0), 1).is_err());
    }
}
