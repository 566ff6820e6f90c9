//! Input spectra: the ISO 7096 seat-test classes EM1–EM9, user PSDs and
//! sampled time histories.
//!
//! ISO 7096 (EN ISO 7096:2000, as implemented in Southampton's HVLab toolbox)
//! gives each class as a target floor acceleration PSD
//!
//! ```text
//! G(f) = G0 · |H_hp(f)|² · |H_lp(f)|²                         [(m/s²)²/Hz]
//! |H_hp|² = (f/f_hp)^(2 n_hp) / (1 + (f/f_hp)^(2 n_hp))       Butterworth high-pass, order n_hp
//! |H_lp|² = 1 / (1 + (f/f_lp)^(2 n_lp))                       Butterworth low-pass, order n_lp
//! ```
//!
//! | class | f_hp \[Hz\] (order) | f_lp \[Hz\] (order) | G0 [(m/s²)²/Hz] | r.m.s. band \[Hz\] |
//! |---|---|---|---|---|
//! | EM1 | 1.5 (4) | 2.5 (4) | 2.82 | 0.89–11.22 |
//! | EM2 | 1.5 (4) | 3.0 (4) | 2.72 | 0.89–11.22 |
//! | EM3 | 1.5 (4) | 3.0 (4) | 1.93 | 0.89–11.22 |
//! | EM4 | 1.5 (4) | 3.0 (4) | 0.60 | 0.89–11.22 |
//! | EM5 | 1.5 (4) | 3.5 (1) | 1.11 | 0.89–17.78 |
//! | EM6 | 6.5 (2) | 9.0 (2) | 0.79 | 0.89–17.78 |
//! | EM7 | 3.0 (8) | 3.5 (8) | 9.25 | 0.89–11.22 |
//! | EM8 | 3.0 (4) | 3.0 (2) | 1.45 | 0.89–17.78 |
//! | EM9 | 3.5 (4) | 4.0 (2) | 2.10 | 0.89–17.78 |

use super::ComfortError;
use serde::{Deserialize, Serialize};

/// An ISO 7096 input spectral class.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Iso7096Class {
    /// EM1.
    EM1,
    /// EM2.
    EM2,
    /// EM3.
    EM3,
    /// EM4.
    EM4,
    /// EM5.
    EM5,
    /// EM6.
    EM6,
    /// EM7.
    EM7,
    /// EM8.
    EM8,
    /// EM9.
    EM9,
}

/// Parameters of one class (module table).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClassParams {
    /// High-pass corner \[Hz\].
    pub f_hp_hz: f64,
    /// High-pass Butterworth order.
    pub n_hp: u32,
    /// Low-pass corner \[Hz\].
    pub f_lp_hz: f64,
    /// Low-pass Butterworth order.
    pub n_lp: u32,
    /// Plateau gain `G0` [(m/s²)²/Hz].
    pub g0_m2s4_per_hz: f64,
}

impl Iso7096Class {
    /// All nine classes in order.
    pub const ALL: [Iso7096Class; 9] = [
        Iso7096Class::EM1,
        Iso7096Class::EM2,
        Iso7096Class::EM3,
        Iso7096Class::EM4,
        Iso7096Class::EM5,
        Iso7096Class::EM6,
        Iso7096Class::EM7,
        Iso7096Class::EM8,
        Iso7096Class::EM9,
    ];

    /// Name (`"EM6"`).
    pub fn name(self) -> &'static str {
        [
            "EM1", "EM2", "EM3", "EM4", "EM5", "EM6", "EM7", "EM8", "EM9",
        ][self as usize]
    }

    /// Parses `"EM1"` … `"EM9"` (case-insensitive).
    pub fn parse(s: &str) -> Result<Iso7096Class, ComfortError> {
        Self::ALL
            .into_iter()
            .find(|c| c.name().eq_ignore_ascii_case(s.trim()))
            .ok_or_else(|| ComfortError::UnknownClass(s.to_string()))
    }

    /// The class parameters (module table).
    pub fn params(self) -> ClassParams {
        let p = |f_hp_hz, n_hp, f_lp_hz, n_lp, g0_m2s4_per_hz| ClassParams {
            f_hp_hz,
            n_hp,
            f_lp_hz,
            n_lp,
            g0_m2s4_per_hz,
        };
        match self {
            Iso7096Class::EM1 => p(1.5, 4, 2.5, 4, 2.82),
            Iso7096Class::EM2 => p(1.5, 4, 3.0, 4, 2.72),
            Iso7096Class::EM3 => p(1.5, 4, 3.0, 4, 1.93),
            Iso7096Class::EM4 => p(1.5, 4, 3.0, 4, 0.60),
            Iso7096Class::EM5 => p(1.5, 4, 3.5, 1, 1.11),
            Iso7096Class::EM6 => p(6.5, 2, 9.0, 2, 0.79),
            Iso7096Class::EM7 => p(3.0, 8, 3.5, 8, 9.25),
            Iso7096Class::EM8 => p(3.0, 4, 3.0, 2, 1.45),
            Iso7096Class::EM9 => p(3.5, 4, 4.0, 2, 2.10),
        }
    }

    /// Target PSD `G(f)` [(m/s²)²/Hz] (module docs).
    pub fn psd(self, f_hz: f64) -> f64 {
        if f_hz <= 0.0 {
            return 0.0;
        }
        let p = self.params();
        let h = (f_hz / p.f_hp_hz).powi(2 * p.n_hp as i32);
        let l = (f_hz / p.f_lp_hz).powi(2 * p.n_lp as i32);
        p.g0_m2s4_per_hz * h / (1.0 + h) / (1.0 + l)
    }

    /// The band over which ISO 7096 states the input r.m.s. \[Hz\]:
    /// 0.89–11.22 Hz (EM1–EM4, EM7) or 0.89–17.78 Hz (EM5, EM6, EM8, EM9).
    pub fn rms_band_hz(self) -> (f64, f64) {
        match self {
            Iso7096Class::EM5 | Iso7096Class::EM6 | Iso7096Class::EM8 | Iso7096Class::EM9 => {
                (0.89, 17.78)
            }
            _ => (0.89, 11.22),
        }
    }

    /// r.m.s. over [`Self::rms_band_hz`], `(∫ G df)^½` \[m/s²\] (composite Simpson, 20 000 panels).
    pub fn band_rms_ms2(self) -> f64 {
        let (a, b) = self.rms_band_hz();
        integrate_simpson(|f| self.psd(f), a, b, 20_000).sqrt()
    }
}

/// Composite Simpson rule of `g` over `[a, b]` with `n` (made even) panels.
pub fn integrate_simpson(g: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let n = (n.max(2) + 1) & !1;
    let h = (b - a) / n as f64;
    let mut s = g(a) + g(b);
    for k in 1..n {
        s += g(a + k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 };
    }
    s * h / 3.0
}

/// A PSD given as points `(f_k, G_k)`, linear between points and zero outside.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TabulatedPsd {
    /// Frequencies, strictly increasing, non-negative \[Hz\].
    pub f_hz: Vec<f64>,
    /// PSD values, non-negative [(m/s²)²/Hz].
    pub psd_m2s4_per_hz: Vec<f64>,
}

impl TabulatedPsd {
    /// Checks and builds a tabulated PSD: at least 2 points, frequencies
    /// finite, ≥ 0 and strictly increasing, values finite and ≥ 0.
    pub fn new(f_hz: Vec<f64>, psd_m2s4_per_hz: Vec<f64>) -> Result<Self, ComfortError> {
        if f_hz.len() != psd_m2s4_per_hz.len() {
            return Err(ComfortError::BadPsd(format!(
                "{} frequencies but {} values",
                f_hz.len(),
                psd_m2s4_per_hz.len()
            )));
        }
        if f_hz.len() < 2 {
            return Err(ComfortError::BadPsd(format!(
                "needs at least 2 points, found {}",
                f_hz.len()
            )));
        }
        for (k, (&f, &g)) in f_hz.iter().zip(&psd_m2s4_per_hz).enumerate() {
            if !(f.is_finite() && f >= 0.0) {
                return Err(ComfortError::BadPsd(format!(
                    "point {}: frequency {f} Hz must be finite and ≥ 0",
                    k + 1
                )));
            }
            if !(g.is_finite() && g >= 0.0) {
                return Err(ComfortError::BadPsd(format!(
                    "point {}: PSD {g} must be finite and ≥ 0",
                    k + 1
                )));
            }
            if k > 0 && f <= f_hz[k - 1] {
                return Err(ComfortError::BadPsd(format!(
                    "point {}: frequency {f} Hz does not increase (previous {} Hz)",
                    k + 1,
                    f_hz[k - 1]
                )));
            }
        }
        Ok(TabulatedPsd {
            f_hz,
            psd_m2s4_per_hz,
        })
    }

    /// `G(f)` by linear interpolation, 0 outside the table [(m/s²)²/Hz].
    pub fn psd(&self, f_hz: f64) -> f64 {
        let f = &self.f_hz;
        if !(f_hz >= f[0] && f_hz <= f[f.len() - 1]) {
            return 0.0;
        }
        let k = f.partition_point(|&x| x <= f_hz).clamp(1, f.len() - 1);
        let (f0, f1) = (f[k - 1], f[k]);
        let (g0, g1) = (self.psd_m2s4_per_hz[k - 1], self.psd_m2s4_per_hz[k]);
        g0 + (g1 - g0) * (f_hz - f0) / (f1 - f0)
    }
}

/// A floor acceleration spectrum: an ISO 7096 class or a tabulated PSD, times a gain.
#[derive(Debug, Clone, PartialEq)]
pub enum InputSpectrum {
    /// An ISO 7096 class.
    Class(Iso7096Class),
    /// A user PSD.
    Table(TabulatedPsd),
    /// Another spectrum with its PSD multiplied by `factor` (r.m.s. by `√factor`).
    Scaled(Box<InputSpectrum>, f64),
}

impl InputSpectrum {
    /// `G(f)` [(m/s²)²/Hz].
    pub fn psd(&self, f_hz: f64) -> f64 {
        match self {
            InputSpectrum::Class(c) => c.psd(f_hz),
            InputSpectrum::Table(t) => t.psd(f_hz),
            InputSpectrum::Scaled(s, k) => k * s.psd(f_hz),
        }
    }

    /// This spectrum with its r.m.s. scaled by `rms_factor` (PSD by its square).
    pub fn scaled_rms(self, rms_factor: f64) -> InputSpectrum {
        InputSpectrum::Scaled(Box::new(self), rms_factor * rms_factor)
    }

    /// A short label (`"EM6"`, `"table"`).
    pub fn label(&self) -> String {
        match self {
            InputSpectrum::Class(c) => c.name().to_string(),
            InputSpectrum::Table(_) => "table".to_string(),
            InputSpectrum::Scaled(s, k) => format!("{}×{:.4}", s.label(), k.sqrt()),
        }
    }
}

/// A uniformly sampled acceleration record.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TimeHistory {
    /// Sample interval \[s\].
    pub dt_s: f64,
    /// Acceleration samples \[m/s²\].
    pub accel_ms2: Vec<f64>,
}

impl TimeHistory {
    /// Checks and builds a record: `dt_s` positive and finite, at least 16
    /// samples, all finite.
    pub fn new(dt_s: f64, accel_ms2: Vec<f64>) -> Result<Self, ComfortError> {
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return Err(ComfortError::BadSampling(format!(
                "sample interval {dt_s} s must be positive and finite"
            )));
        }
        if accel_ms2.len() < 16 {
            return Err(ComfortError::BadSampling(format!(
                "needs at least 16 samples, found {}",
                accel_ms2.len()
            )));
        }
        if let Some(k) = accel_ms2.iter().position(|a| !a.is_finite()) {
            return Err(ComfortError::BadSampling(format!(
                "sample {} is not finite",
                k + 1
            )));
        }
        Ok(TimeHistory { dt_s, accel_ms2 })
    }

    /// Duration `N·dt` \[s\].
    pub fn duration_s(&self) -> f64 {
        self.accel_ms2.len() as f64 * self.dt_s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn class_psd_plateau_and_corners() {
        // EM1: 4th-order filters at 1.5 and 2.5 Hz; at the high-pass corner |H_hp|² = 1/2.
        let p = Iso7096Class::EM1.params();
        let at_hp = Iso7096Class::EM1.psd(p.f_hp_hz);
        let l = (1.5f64 / 2.5).powi(8);
        assert!((at_hp - 2.82 * 0.5 / (1.0 + l)).abs() < 1e-12);
        assert_eq!(Iso7096Class::parse("em6").unwrap(), Iso7096Class::EM6);
        assert!(Iso7096Class::parse("EM10").is_err());
        assert_eq!(Iso7096Class::EM6.rms_band_hz(), (0.89, 17.78));
        assert_eq!(Iso7096Class::EM7.rms_band_hz(), (0.89, 11.22));
    }

    #[test]
    fn tabulated_psd_checks_and_interpolates() {
        let t = TabulatedPsd::new(vec![1.0, 2.0, 4.0], vec![0.0, 1.0, 3.0]).unwrap();
        assert!((t.psd(1.5) - 0.5).abs() < 1e-15);
        assert!((t.psd(3.0) - 2.0).abs() < 1e-15);
        assert_eq!(t.psd(5.0), 0.0);
        assert_eq!(t.psd(0.5), 0.0);
        assert!(TabulatedPsd::new(vec![1.0, 1.0], vec![1.0, 1.0])
            .unwrap_err()
            .to_string()
            .contains("point 2"));
        assert!(TabulatedPsd::new(vec![1.0, 2.0], vec![1.0, -1.0]).is_err());
        assert!(TabulatedPsd::new(vec![1.0], vec![1.0]).is_err());
    }

    #[test]
    fn simpson_is_exact_for_cubics() {
        let v = integrate_simpson(|x| x * x * x - 2.0 * x, 0.0, 2.0, 4);
        assert!((v - (4.0 - 4.0)).abs() < 1e-12);
    }
}
