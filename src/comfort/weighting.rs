//! ISO 2631-1 (Annex A) / ISO 8041-1 frequency weightings Wk, Wd and Wc.
//!
//! Each weighting is the product of four stages in the Laplace variable `s`
//! (`ω_i = 2π f_i`):
//!
//! ```text
//! band-limiting high-pass  H_h(s) = s² / (s² + ω1 s/Q1 + ω1²)                 Q1 = 1/√2
//! band-limiting low-pass   H_l(s) = ω2² / (s² + ω2 s/Q2 + ω2²)                Q2 = 1/√2
//! a–v transition           H_t(s) = (1 + s/ω3) / (1 + s/(Q4 ω4) + s²/ω4²)
//! upward step              H_s(s) = (s² + ω5 s/Q5 + ω5²) / (s² + ω6 s/Q6 + ω6²)
//! W(s) = H_h H_l H_t H_s
//! ```
//!
//! with `f1 = 0.4 Hz`, `f2 = 100 Hz` throughout and
//!
//! | weighting | f3 = f4 \[Hz\] | Q4 | f5 \[Hz\] | Q5 | f6 \[Hz\] | Q6 |
//! |---|---|---|---|---|---|---|
//! | Wk (vertical, seat) | 12.5 | 0.63 | 2.37 | 0.91 | 3.35 | 0.91 |
//! | Wd (horizontal) | 2.0 | 0.63 | – | – | – | – |
//! | Wc (backrest, x) | 8.0 | 0.63 | – | – | – | – |
//!
//! The upward step goes from `(f5/f6)² ≈ 0.50` at low frequency to 1 at high
//! frequency, which is what ISO 2631-1 Table 3 tabulates (Wk(1 Hz) = 0.482).
//!
//! The digital form ([`DigitalWeighting`]) is the same four stages as
//! second-order sections, each mapped by the bilinear transform
//! `s = (2/T)(1 − z⁻¹)/(1 + z⁻¹)` with every characteristic frequency
//! pre-warped, `ω' = (2/T) tan(ωT/2)`, so each stage matches its analogue
//! response exactly at its own corner frequencies.

use super::ComfortError;
use num_complex::Complex64;
use serde::{Deserialize, Serialize};
use std::f64::consts::{PI, SQRT_2};

/// Band-limiting high-pass corner `f1` \[Hz\].
pub const F1_HZ: f64 = 0.4;
/// Band-limiting low-pass corner `f2` \[Hz\].
pub const F2_HZ: f64 = 100.0;
/// Band-limiting quality factor `Q1 = Q2 = 1/√2`.
pub const Q_BAND: f64 = 1.0 / SQRT_2;
/// ISO 2631-1 axis multiplying factor for health, seated, x and y: `k_x = k_y = 1.4`.
pub const K_XY_HEALTH: f64 = 1.4;
/// ISO 2631-1 axis multiplying factor for health, seated, z: `k_z = 1`.
pub const K_Z_HEALTH: f64 = 1.0;

/// One of the ISO 2631-1 weightings implemented here.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Weighting {
    /// Vertical (z) on the seat surface.
    Wk,
    /// Horizontal (x, y) on the seat surface.
    Wd,
    /// Backrest, fore-aft (x).
    Wc,
}

/// The parameters of one weighting (frequencies \[Hz\]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WeightingParams {
    /// Acceleration–velocity transition numerator corner `f3` \[Hz\].
    pub f3_hz: f64,
    /// Transition denominator corner `f4` \[Hz\].
    pub f4_hz: f64,
    /// Transition quality factor `Q4`.
    pub q4: f64,
    /// Upward step `(f5 [Hz], Q5, f6 [Hz], Q6)`, if the weighting has one.
    pub step: Option<(f64, f64, f64, f64)>,
}

impl Weighting {
    /// All three weightings.
    pub const ALL: [Weighting; 3] = [Weighting::Wk, Weighting::Wd, Weighting::Wc];

    /// Name as printed (`"Wk"`).
    pub fn name(self) -> &'static str {
        match self {
            Weighting::Wk => "Wk",
            Weighting::Wd => "Wd",
            Weighting::Wc => "Wc",
        }
    }

    /// Parses `"Wk"`, `"Wd"` or `"Wc"` (case-insensitive).
    pub fn parse(s: &str) -> Result<Weighting, ComfortError> {
        Weighting::ALL
            .into_iter()
            .find(|w| w.name().eq_ignore_ascii_case(s.trim()))
            .ok_or_else(|| ComfortError::UnknownWeighting(s.to_string()))
    }

    /// The ISO 2631-1 parameters of this weighting (table in the module docs).
    pub fn params(self) -> WeightingParams {
        match self {
            Weighting::Wk => WeightingParams {
                f3_hz: 12.5,
                f4_hz: 12.5,
                q4: 0.63,
                step: Some((2.37, 0.91, 3.35, 0.91)),
            },
            Weighting::Wd => WeightingParams {
                f3_hz: 2.0,
                f4_hz: 2.0,
                q4: 0.63,
                step: None,
            },
            Weighting::Wc => WeightingParams {
                f3_hz: 8.0,
                f4_hz: 8.0,
                q4: 0.63,
                step: None,
            },
        }
    }

    /// Complex analogue response `W(j 2π f)` [-] (module docs).
    pub fn response(self, f_hz: f64) -> Complex64 {
        let s = Complex64::new(0.0, 2.0 * PI * f_hz);
        self.stages().iter().map(|st| st.eval(s)).product()
    }

    /// `|W(j 2π f)|` [-].
    pub fn magnitude(self, f_hz: f64) -> f64 {
        self.response(f_hz).norm()
    }

    /// The four (or three) analogue stages as biquads in `s`.
    fn stages(self) -> Vec<AnalogBiquad> {
        let p = self.params();
        let w = |f: f64| 2.0 * PI * f;
        let mut v = vec![
            AnalogBiquad::high_pass(w(F1_HZ), Q_BAND),
            AnalogBiquad::low_pass(w(F2_HZ), Q_BAND),
            AnalogBiquad::transition(w(p.f3_hz), w(p.f4_hz), p.q4),
        ];
        if let Some((f5, q5, f6, q6)) = p.step {
            v.push(AnalogBiquad::step(w(f5), q5, w(f6), q6));
        }
        v
    }
}

/// `(b2 s² + b1 s + b0) / (a2 s² + a1 s + a0)`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct AnalogBiquad {
    b: [f64; 3],
    a: [f64; 3],
    /// Characteristic angular frequencies \[rad/s\] to pre-warp: rebuild with warped values.
    kind: StageKind,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum StageKind {
    HighPass { w: f64, q: f64 },
    LowPass { w: f64, q: f64 },
    Transition { w3: f64, w4: f64, q4: f64 },
    Step { w5: f64, q5: f64, w6: f64, q6: f64 },
}

impl AnalogBiquad {
    fn high_pass(w: f64, q: f64) -> Self {
        AnalogBiquad {
            b: [0.0, 0.0, 1.0],
            a: [w * w, w / q, 1.0],
            kind: StageKind::HighPass { w, q },
        }
    }
    fn low_pass(w: f64, q: f64) -> Self {
        AnalogBiquad {
            b: [w * w, 0.0, 0.0],
            a: [w * w, w / q, 1.0],
            kind: StageKind::LowPass { w, q },
        }
    }
    fn transition(w3: f64, w4: f64, q4: f64) -> Self {
        AnalogBiquad {
            b: [1.0, 1.0 / w3, 0.0],
            a: [1.0, 1.0 / (q4 * w4), 1.0 / (w4 * w4)],
            kind: StageKind::Transition { w3, w4, q4 },
        }
    }
    fn step(w5: f64, q5: f64, w6: f64, q6: f64) -> Self {
        AnalogBiquad {
            b: [w5 * w5, w5 / q5, 1.0],
            a: [w6 * w6, w6 / q6, 1.0],
            kind: StageKind::Step { w5, q5, w6, q6 },
        }
    }
    fn eval(&self, s: Complex64) -> Complex64 {
        let num = self.b[0] + s * (self.b[1] + s * self.b[2]);
        let den = self.a[0] + s * (self.a[1] + s * self.a[2]);
        num / den
    }
    /// The same stage with every corner frequency pre-warped for sample interval `t`.
    fn prewarped(&self, t: f64) -> Self {
        let pw = |w: f64| 2.0 / t * (w * t / 2.0).tan();
        match self.kind {
            StageKind::HighPass { w, q } => Self::high_pass(pw(w), q),
            StageKind::LowPass { w, q } => Self::low_pass(pw(w), q),
            StageKind::Transition { w3, w4, q4 } => Self::transition(pw(w3), pw(w4), q4),
            StageKind::Step { w5, q5, w6, q6 } => Self::step(pw(w5), q5, pw(w6), q6),
        }
    }
    /// Bilinear transform `s = K (1 − z⁻¹)/(1 + z⁻¹)`, `K = 2/T`.
    fn bilinear(&self, t: f64) -> Biquad {
        let k = 2.0 / t;
        let map = |c: [f64; 3]| {
            let (c0, c1, c2) = (c[0], c[1] * k, c[2] * k * k);
            [c2 + c1 + c0, 2.0 * (c0 - c2), c2 - c1 + c0]
        };
        let (b, a) = (map(self.b), map(self.a));
        let n = a[0];
        Biquad {
            b: [b[0] / n, b[1] / n, b[2] / n],
            a: [a[1] / n, a[2] / n],
        }
    }
}

/// A digital second-order section `(b0 + b1 z⁻¹ + b2 z⁻²)/(1 + a1 z⁻¹ + a2 z⁻²)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Biquad {
    /// Numerator `b0, b1, b2`.
    pub b: [f64; 3],
    /// Denominator `a1, a2` (`a0 = 1`).
    pub a: [f64; 2],
}

impl Biquad {
    /// Response at `z = e^{jωT}` [-].
    pub fn response(&self, f_hz: f64, dt_s: f64) -> Complex64 {
        let zi = Complex64::from_polar(1.0, -2.0 * PI * f_hz * dt_s);
        let zi2 = zi * zi;
        (self.b[0] + self.b[1] * zi + self.b[2] * zi2) / (1.0 + self.a[0] * zi + self.a[1] * zi2)
    }
}

/// A weighting as a cascade of digital biquads at a fixed sample interval.
#[derive(Debug, Clone, PartialEq)]
pub struct DigitalWeighting {
    /// Which weighting.
    pub weighting: Weighting,
    /// Sample interval `T` \[s\].
    pub dt_s: f64,
    /// The sections, applied in order.
    pub sections: Vec<Biquad>,
}

impl DigitalWeighting {
    /// Designs the digital filter for sample interval `dt_s`. The sample rate
    /// `1/T` must exceed `2 f2 = 200 Hz` so the band-limiting low-pass lies
    /// below the Nyquist frequency.
    pub fn new(weighting: Weighting, dt_s: f64) -> Result<Self, ComfortError> {
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return Err(ComfortError::BadSampling(format!(
                "sample interval {dt_s} s must be positive and finite"
            )));
        }
        let fs = 1.0 / dt_s;
        if fs <= 2.0 * F2_HZ {
            return Err(ComfortError::BadSampling(format!(
                "sample rate {fs:.3} Hz is too low for the {} digital filter: it must exceed 2 f2 = {} Hz",
                weighting.name(),
                2.0 * F2_HZ
            )));
        }
        let sections = weighting
            .stages()
            .iter()
            .map(|st| st.prewarped(dt_s).bilinear(dt_s))
            .collect();
        Ok(DigitalWeighting {
            weighting,
            dt_s,
            sections,
        })
    }

    /// Response of the digital filter at `f_hz`, `Π H_i(e^{j 2π f T})` [-].
    pub fn response(&self, f_hz: f64) -> Complex64 {
        self.sections
            .iter()
            .map(|s| s.response(f_hz, self.dt_s))
            .product()
    }

    /// Filters `x` (from rest) through every section, direct form II transposed.
    pub fn filter(&self, x: &[f64]) -> Vec<f64> {
        let mut y = x.to_vec();
        for s in &self.sections {
            let (mut z1, mut z2) = (0.0, 0.0);
            for v in y.iter_mut() {
                let xin = *v;
                let out = s.b[0] * xin + z1;
                z1 = s.b[1] * xin - s.a[0] * out + z2;
                z2 = s.b[2] * xin - s.a[1] * out;
                *v = out;
            }
        }
        y
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_names() {
        assert_eq!(Weighting::parse("wk").unwrap(), Weighting::Wk);
        assert_eq!(Weighting::parse("Wc").unwrap(), Weighting::Wc);
        assert!(Weighting::parse("Wb")
            .unwrap_err()
            .to_string()
            .contains("Wb"));
    }

    #[test]
    fn low_sample_rate_is_an_error() {
        let e = DigitalWeighting::new(Weighting::Wk, 1.0 / 150.0).unwrap_err();
        assert!(e.to_string().contains("200"), "{e}");
        assert!(DigitalWeighting::new(Weighting::Wk, f64::NAN).is_err());
    }

    #[test]
    fn prewarped_stage_matches_analogue_at_corner() {
        // The pre-warped low-pass at f2 = 100 Hz, sampled at 400 Hz, has exactly the analogue
        // gain at its corner: |H(j ω2)| = ω2² / (ω2²/Q) = Q = 1/√2.
        let dt = 1.0 / 400.0;
        let st = AnalogBiquad::low_pass(2.0 * PI * F2_HZ, Q_BAND);
        let d = st.prewarped(dt).bilinear(dt);
        assert!((d.response(F2_HZ, dt).norm() - Q_BAND).abs() < 1e-12);
    }
}
