//! Truncated Fourier series and the alternating frequency–time (AFT) transforms.
//!
//! A periodic signal of the normalised time `τ = ωt` is held as `L = 2H + 1`
//! real coefficients `[c0, a1, b1, …, aH, bH]`,
//!
//! ```text
//! y(τ) = c0 + Σ_{h=1..H} (a_h cos hτ + b_h sin hτ),
//! ```
//!
//! and sampled at `τ_j = 2πj/N`, `j = 0..N`, with `N` a power of two at least
//! `4H + 2` so that the products `k(τ) y(τ)` of the Jacobian are resolved up to
//! harmonic `2H` without aliasing. Transforms use `rustfft` (complex FFTs of
//! length `N`, two real signals packed in one).

use num_complex::Complex64;
use rustfft::{Fft, FftPlanner};
use std::sync::Arc;

/// Number of real coefficients `2H + 1` of a series with `H` harmonics.
#[inline]
pub fn n_coefficients(harmonics: usize) -> usize {
    2 * harmonics + 1
}

/// Index of `a_h` (cosine) in the real layout; `b_h` follows it.
#[inline]
pub fn cos_index(h: usize) -> usize {
    2 * h - 1
}

/// Forward and inverse FFT plans of length `N` with scratch space.
#[derive(Clone)]
pub struct Aft {
    /// Harmonics `H`.
    pub harmonics: usize,
    /// Samples per period `N`.
    pub samples: usize,
    fwd: Arc<dyn Fft<f64>>,
    inv: Arc<dyn Fft<f64>>,
    buf: Vec<Complex64>,
    scratch: Vec<Complex64>,
}

impl std::fmt::Debug for Aft {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Aft(H = {}, N = {})", self.harmonics, self.samples)
    }
}

/// The sample count used for `H` harmonics: the least power of two ≥
/// `max(4H + 2, min_samples)`.
pub fn samples_for(harmonics: usize, min_samples: usize) -> usize {
    (4 * harmonics + 2).max(min_samples).next_power_of_two()
}

impl Aft {
    /// Plans for `H` harmonics on `N` samples (`N ≥ 2H + 1`).
    pub fn new(harmonics: usize, samples: usize) -> Aft {
        assert!(samples > 2 * harmonics, "N must exceed 2H");
        let mut p = FftPlanner::new();
        let fwd = p.plan_fft_forward(samples);
        let inv = p.plan_fft_inverse(samples);
        let s = fwd
            .get_inplace_scratch_len()
            .max(inv.get_inplace_scratch_len());
        Aft {
            harmonics,
            samples,
            fwd,
            inv,
            buf: vec![Complex64::new(0.0, 0.0); samples],
            scratch: vec![Complex64::new(0.0, 0.0); s],
        }
    }

    /// Samples of `y(τ_j)` and of its time derivative `ẏ = ω dy/dτ` from the
    /// coefficients `x` (length `2H + 1`), written into `y` and `v` (length `N`).
    pub fn sample_time(&mut self, x: &[f64], omega: f64, y: &mut [f64], v: &mut [f64]) {
        let n = self.samples;
        self.buf.fill(Complex64::new(0.0, 0.0));
        // W = Z + iV with Z_h = (a_h − i b_h)/2 and V_h = i h ω Z_h packs y and v.
        self.buf[0] = Complex64::new(x[0], 0.0);
        for h in 1..=self.harmonics {
            let z = Complex64::new(x[cos_index(h)], -x[cos_index(h) + 1]) * 0.5;
            let hw = h as f64 * omega;
            self.buf[h] += z * (1.0 - hw);
            self.buf[n - h] += z.conj() * (1.0 + hw);
        }
        self.inv
            .process_with_scratch(&mut self.buf, &mut self.scratch);
        for j in 0..n {
            y[j] = self.buf[j].re;
            v[j] = self.buf[j].im;
        }
    }

    /// Complex Fourier coefficients `F_n = (1/N) Σ_j f_j e^{−i n τ_j}`,
    /// `n = 0..=n_max`, of two real signals `f` and `g` at once.
    pub fn spectra(
        &mut self,
        f: &[f64],
        g: &[f64],
        n_max: usize,
        out_f: &mut [Complex64],
        out_g: &mut [Complex64],
    ) {
        let n = self.samples;
        for j in 0..n {
            self.buf[j] = Complex64::new(f[j], g[j]);
        }
        self.fwd
            .process_with_scratch(&mut self.buf, &mut self.scratch);
        let inv_n = 1.0 / n as f64;
        for k in 0..=n_max {
            let s = self.buf[k % n];
            let sc = self.buf[(n - k) % n].conj();
            out_f[k] = (s + sc) * (0.5 * inv_n);
            out_g[k] = (s - sc) * Complex64::new(0.0, -0.5 * inv_n);
        }
    }
}

/// Real coefficients `[c0, a1, b1, …]` of `H` harmonics from complex
/// coefficients `F_n` (`n = 0..=H`): `c0 = F_0`, `a_h = 2 Re F_h`, `b_h = −2 Im F_h`.
pub fn real_coefficients(spec: &[Complex64], harmonics: usize, out: &mut [f64]) {
    out[0] = spec[0].re;
    for h in 1..=harmonics {
        out[cos_index(h)] = 2.0 * spec[h].re;
        out[cos_index(h) + 1] = -2.0 * spec[h].im;
    }
}

/// Adds `scale ×` the Jacobian of the coefficients of `p(τ) = k(τ) y(τ)` with
/// respect to those of `y` into `out` (row-major `L × L`, `L = 2H + 1`),
/// given the complex coefficients `K_n` of `k(τ)` for `n = 0..=2H`:
/// `P_m = Σ_n K_{m−n} Y_n` in complex form, mapped to the real layout.
pub fn add_product_jacobian(k: &[Complex64], harmonics: usize, scale: f64, out: &mut [f64]) {
    let l = n_coefficients(harmonics);
    let kc = |n: isize| -> Complex64 {
        if n >= 0 {
            k[n as usize]
        } else {
            k[(-n) as usize].conj()
        }
    };
    let i = Complex64::new(0.0, 1.0);
    for m in 0..=harmonics {
        // Derivatives of P_m by c0, and by a_n, b_n.
        let mut put = |col: usize, d: Complex64| {
            if m == 0 {
                out[col] += scale * d.re;
            } else {
                let r = cos_index(m);
                out[r * l + col] += scale * 2.0 * d.re;
                out[(r + 1) * l + col] -= scale * 2.0 * d.im;
            }
        };
        let mi = m as isize;
        put(0, kc(mi));
        for n in 1..=harmonics {
            let ni = n as isize;
            let (lo, hi) = (kc(mi - ni), kc(mi + ni));
            put(cos_index(n), (lo + hi) * 0.5);
            put(cos_index(n) + 1, (hi - lo) * i * 0.5);
        }
    }
}

/// Applies the derivative `d/dτ` to a coefficient vector in place:
/// `(a_h, b_h) → (h b_h, −h a_h)`, `c0 → 0`.
pub fn derivative(x: &mut [f64], harmonics: usize) {
    x[0] = 0.0;
    for h in 1..=harmonics {
        let (a, b) = (x[cos_index(h)], x[cos_index(h) + 1]);
        x[cos_index(h)] = h as f64 * b;
        x[cos_index(h) + 1] = -(h as f64) * a;
    }
}

/// Right-multiplies a row-major `L × L` matrix by the derivative operator
/// `D` (`(D x)_a_h = h b_h`, `(D x)_b_h = −h a_h`) and adds `scale ×` the
/// product into `out`.
pub fn add_times_derivative(m: &[f64], harmonics: usize, scale: f64, out: &mut [f64]) {
    let l = n_coefficients(harmonics);
    for r in 0..l {
        for h in 1..=harmonics {
            let (ca, cb) = (cos_index(h), cos_index(h) + 1);
            let hf = h as f64 * scale;
            // column a_h of M·D = −h × column b_h of M; column b_h = h × column a_h.
            out[r * l + ca] -= hf * m[r * l + cb];
            out[r * l + cb] += hf * m[r * l + ca];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn eval(x: &[f64], h: usize, tau: f64) -> f64 {
        let mut s = x[0];
        for k in 1..=h {
            s += x[cos_index(k)] * (k as f64 * tau).cos()
                + x[cos_index(k) + 1] * (k as f64 * tau).sin();
        }
        s
    }

    #[test]
    fn time_samples_and_derivative_match_the_series() {
        let h = 3;
        let x = [0.5, 1.0, -2.0, 0.25, 0.75, -0.1, 0.3];
        let mut aft = Aft::new(h, 16);
        let (mut y, mut v) = (vec![0.0; 16], vec![0.0; 16]);
        let w = 7.0;
        aft.sample_time(&x, w, &mut y, &mut v);
        for j in 0..16 {
            let tau = 2.0 * PI * j as f64 / 16.0;
            assert!((y[j] - eval(&x, h, tau)).abs() < 1e-12);
            let d = (eval(&x, h, tau + 1e-6) - eval(&x, h, tau - 1e-6)) / 2e-6;
            assert!((v[j] - w * d).abs() < 1e-6, "{} {}", v[j], w * d);
        }
        // And back.
        let (mut fs, mut gs) = (
            vec![Complex64::new(0.0, 0.0); 4],
            vec![Complex64::new(0.0, 0.0); 4],
        );
        aft.spectra(&y, &v, 3, &mut fs, &mut gs);
        let mut back = [0.0; 7];
        real_coefficients(&fs, h, &mut back);
        for k in 0..7 {
            assert!((back[k] - x[k]).abs() < 1e-12);
        }
    }

    /// The product Jacobian against a brute-force evaluation of the
    /// coefficients of `k(τ) y(τ)` by direct quadrature.
    #[test]
    fn product_jacobian_matches_brute_force() {
        let h = 3;
        let l = n_coefficients(h);
        let n = samples_for(h, 16);
        let ks: Vec<f64> = (0..n)
            .map(|j| {
                let t = 2.0 * PI * j as f64 / n as f64;
                (2.0 + t.sin() + 0.5 * (3.0 * t).cos()).max(1.2)
            })
            .collect();
        let mut aft = Aft::new(h, n);
        let mut kk = vec![Complex64::new(0.0, 0.0); 2 * h + 1];
        let mut dummy = kk.clone();
        aft.spectra(&ks, &ks, 2 * h, &mut kk, &mut dummy);
        let mut jac = vec![0.0; l * l];
        add_product_jacobian(&kk, h, 1.0, &mut jac);
        for col in 0..l {
            let mut e = vec![0.0; l];
            e[col] = 1.0;
            // coefficients of k·e_col by quadrature on the same samples
            for row in 0..l {
                let mut s = 0.0;
                for (j, kj) in ks.iter().enumerate() {
                    let t = 2.0 * PI * j as f64 / n as f64;
                    let basis = if row == 0 {
                        1.0
                    } else {
                        let hh = row.div_ceil(2);
                        if row % 2 == 1 {
                            2.0 * (hh as f64 * t).cos()
                        } else {
                            2.0 * (hh as f64 * t).sin()
                        }
                    };
                    s += kj * eval(&e, h, t) * basis / n as f64;
                }
                assert!(
                    (jac[row * l + col] - s).abs() < 1e-12,
                    "{row},{col}: {} vs {s}",
                    jac[row * l + col]
                );
            }
        }
    }
}
