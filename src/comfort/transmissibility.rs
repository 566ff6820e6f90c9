//! Seat-surface transmissibility and apparent mass of the linearised model.
//!
//! The seat-surface acceleration is the pelvis (`M_Is2`) acceleration, so
//!
//! ```text
//! H(f) = ẍ2(f) / ẍ_s(f)                 [-]   (FrequencyPoint::pelvis_accel)
//! M_c(f) = Σ_i F̂_i(f) / ẍ_s(f)          [kg]  (apparent mass on the cushion)
//! ```
//!
//! with `ẍ_s` the floor (seat base) acceleration. At `f → 0` everything moves
//! rigidly: `H(0) = 1`.

use super::spectra::TimeHistory;
use crate::contact::LinearModel;
use num_complex::Complex64;
use rustfft::FftPlanner;

/// Resolution of the transmissibility peak \[Hz\].
pub const PEAK_RESOLUTION_HZ: f64 = 0.01;

/// Seat-surface transmissibility `H(f)` [-] (module docs); `H(0) = 1`.
pub fn seat_transmissibility(lin: &LinearModel, f_hz: f64) -> Complex64 {
    if f_hz <= 0.0 {
        return Complex64::new(1.0, 0.0);
    }
    lin.response(f_hz).pelvis_accel
}

/// Apparent mass of the occupant on the cushion `Σ F̂_i / ẍ_s` \[kg\] at `f_hz > 0`.
pub fn cushion_apparent_mass(lin: &LinearModel, f_hz: f64) -> Complex64 {
    lin.response(f_hz).total_force()
}

/// `n` log-spaced frequencies from `f_lo` to `f_hi` inclusive \[Hz\].
pub fn log_grid(f_lo: f64, f_hi: f64, n: usize) -> Vec<f64> {
    let n = n.max(2);
    let (a, b) = (f_lo.ln(), f_hi.ln());
    (0..n)
        .map(|k| (a + (b - a) * k as f64 / (n - 1) as f64).exp())
        .collect()
}

/// The largest `|H(f)|` in `band_hz` and its frequency: a 400-point log grid,
/// refined on a 0.01 Hz grid between the neighbours of the best point.
/// Returns `(|H| [-], f [Hz])`.
pub fn transmissibility_peak(lin: &LinearModel, band_hz: (f64, f64)) -> (f64, f64) {
    let grid = log_grid(band_hz.0, band_hz.1, 400);
    let (mut kb, mut pb) = (0, f64::NEG_INFINITY);
    for (k, &f) in grid.iter().enumerate() {
        let p = seat_transmissibility(lin, f).norm();
        if p > pb {
            kb = k;
            pb = p;
        }
    }
    let lo = grid[kb.saturating_sub(1)];
    let hi = grid[(kb + 1).min(grid.len() - 1)];
    let mut fb = grid[kb];
    let n = ((hi - lo) / PEAK_RESOLUTION_HZ).ceil() as usize;
    for k in 0..=n {
        let f = (lo + k as f64 * PEAK_RESOLUTION_HZ).min(hi);
        let p = seat_transmissibility(lin, f).norm();
        if p > pb {
            fb = f;
            pb = p;
        }
    }
    (pb, fb)
}

/// Seat-surface acceleration \[m/s²\] of the linearised model driven by the
/// floor record `input`, by FFT: `ẍ2 = IFFT(H(f_k) · FFT(ẍ_s))`.
///
/// `periodic = true` treats the record as one period of a periodic signal
/// (exact steady state for synthesised records); otherwise it is zero-padded
/// to at least twice its length, giving the response from rest.
pub fn linear_time_response(lin: &LinearModel, input: &TimeHistory, periodic: bool) -> Vec<f64> {
    let n_in = input.accel_ms2.len();
    let n = if periodic {
        n_in
    } else {
        (2 * n_in).next_power_of_two()
    };
    let mut buf: Vec<Complex64> = input
        .accel_ms2
        .iter()
        .map(|&a| Complex64::new(a, 0.0))
        .collect();
    buf.resize(n, Complex64::new(0.0, 0.0));
    let mut planner = FftPlanner::<f64>::new();
    planner.plan_fft_forward(n).process(&mut buf);
    let df = 1.0 / (n as f64 * input.dt_s);
    for k in 1..=n / 2 {
        let h = seat_transmissibility(lin, k as f64 * df);
        buf[k] *= h;
        if n - k != k {
            buf[n - k] *= h.conj();
        }
    }
    planner.plan_fft_inverse(n).process(&mut buf);
    buf.iter().take(n_in).map(|c| c.re / n as f64).collect()
}
