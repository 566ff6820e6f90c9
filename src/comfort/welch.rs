//! Welch estimates of PSDs and transfer functions from sampled records.
//!
//! Segments of `L` samples with 50 % overlap, Hann window `w`, one-sided:
//!
//! ```text
//! P_xx(f_k) = 2 Σ_seg |X_k|² / (n_seg · f_s · Σ w²)        [(unit)²/Hz]
//! H1(f_k)   = P_xy(f_k) / P_xx(f_k)                         [-]
//! ```
//!
//! (the factor 2 is dropped at the DC and Nyquist lines), so that
//! `Σ_k P_xx Δf` equals the mean square of the windowed record.

use num_complex::Complex64;
use rustfft::FftPlanner;
use std::f64::consts::PI;

/// A one-sided spectral estimate.
#[derive(Debug, Clone, PartialEq)]
pub struct WelchEstimate {
    /// Frequencies `k/(L T)` \[Hz\].
    pub f_hz: Vec<f64>,
    /// Input auto-spectrum `P_xx` [(unit)²/Hz].
    pub pxx: Vec<f64>,
    /// Output auto-spectrum `P_yy` [(unit)²/Hz] (empty when no output was given).
    pub pyy: Vec<f64>,
    /// Transfer estimate `H1 = P_xy / P_xx` (empty when no output was given).
    pub h1: Vec<Complex64>,
}

/// Welch estimate of `x` (and of `y` with the transfer `x → y` when given),
/// sampled every `dt_s`, with segments of `segment` samples (clamped to the
/// record length, at least 8).
pub fn welch(x: &[f64], y: Option<&[f64]>, dt_s: f64, segment: usize) -> WelchEstimate {
    let n = x.len();
    let l = segment.min(n).max(8.min(n));
    let hop = (l / 2).max(1);
    let win: Vec<f64> = (0..l)
        .map(|k| 0.5 - 0.5 * (2.0 * PI * k as f64 / l as f64).cos())
        .collect();
    let u: f64 = win.iter().map(|w| w * w).sum();
    let fft = FftPlanner::<f64>::new().plan_fft_forward(l);
    let nf = l / 2 + 1;
    let (mut pxx, mut pyy) = (vec![0.0; nf], vec![0.0; nf]);
    let mut pxy = vec![Complex64::new(0.0, 0.0); nf];
    let mut segs = 0usize;
    let mut start = 0;
    while start + l <= n {
        let mut bx: Vec<Complex64> = (0..l)
            .map(|k| Complex64::new(x[start + k] * win[k], 0.0))
            .collect();
        fft.process(&mut bx);
        let by = y.map(|y| {
            let mut b: Vec<Complex64> = (0..l)
                .map(|k| Complex64::new(y[start + k] * win[k], 0.0))
                .collect();
            fft.process(&mut b);
            b
        });
        for k in 0..nf {
            pxx[k] += bx[k].norm_sqr();
            if let Some(by) = &by {
                pyy[k] += by[k].norm_sqr();
                pxy[k] += bx[k].conj() * by[k];
            }
        }
        segs += 1;
        start += hop;
    }
    let fs = 1.0 / dt_s;
    let scale = |k: usize| {
        let one_sided = if k == 0 || (l % 2 == 0 && k == l / 2) {
            1.0
        } else {
            2.0
        };
        one_sided / (segs.max(1) as f64 * fs * u)
    };
    let f_hz = (0..nf).map(|k| k as f64 / (l as f64 * dt_s)).collect();
    let pxx_s: Vec<f64> = (0..nf).map(|k| pxx[k] * scale(k)).collect();
    let (pyy_s, h1) = if y.is_some() {
        (
            (0..nf).map(|k| pyy[k] * scale(k)).collect(),
            (0..nf)
                .map(|k| {
                    if pxx[k] > 0.0 {
                        pxy[k] / pxx[k]
                    } else {
                        Complex64::new(0.0, 0.0)
                    }
                })
                .collect(),
        )
    } else {
        (Vec::new(), Vec::new())
    };
    WelchEstimate {
        f_hz,
        pxx: pxx_s,
        pyy: pyy_s,
        h1,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parseval_and_transfer_of_a_gain() {
        // White-ish deterministic signal; y = 2x ⇒ H1 = 2, P_yy = 4 P_xx.
        let x: Vec<f64> = (0..4096)
            .map(|k| ((k * 7919) % 101) as f64 / 50.0 - 1.0)
            .collect();
        let y: Vec<f64> = x.iter().map(|v| 2.0 * v).collect();
        let e = welch(&x, Some(&y), 0.01, 512);
        let df = e.f_hz[1];
        let ms_est: f64 = e.pxx.iter().sum::<f64>() * df;
        let mean = x.iter().sum::<f64>() / x.len() as f64;
        let ms: f64 = x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64;
        assert!(
            (ms_est / ms - 1.0).abs() < 0.05 + mean * mean / ms,
            "{ms_est} vs {ms}"
        );
        for k in 1..e.h1.len() {
            assert!((e.h1[k] - 2.0).norm() < 1e-9);
            assert!((e.pyy[k] - 4.0 * e.pxx[k]).abs() < 1e-9 * e.pyy[k].max(1.0));
        }
    }
}
