//! The apparent-mass transfer function of one axis (paper eq. 1, Fig. 1;
//! docs/model.md §1).

use num_complex::Complex64;
use serde::Serialize;
use std::f64::consts::PI;

/// A mass hanging on the seat through a Kelvin–Voigt link (spring `K` in
/// parallel with dashpot `C`): m1 on `(K_b, C_b)` or m3 on `(K_f, C_f)`.
///
/// Its contribution to the apparent mass is
/// `m (K + s C) / (m s² + C s + K)` \[kg\].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MovingMass {
    /// Mass `m` \[kg\].
    pub mass_kg: f64,
    /// Stiffness `K` \[N/m\].
    pub stiffness_n_per_m: f64,
    /// Damping `C` \[N s/m\].
    pub damping_ns_per_m: f64,
}

impl MovingMass {
    /// `m (K + s C) / (m s² + C s + K)` \[kg\] at the complex frequency `s` \[rad/s\].
    #[inline]
    pub fn apparent_mass(&self, s: Complex64) -> Complex64 {
        let (m, k, c) = (self.mass_kg, self.stiffness_n_per_m, self.damping_ns_per_m);
        m * (k + s * c) / (m * s * s + c * s + k)
    }

    /// Undamped natural frequency `f_n = √(K/m) / 2π` \[Hz\].
    pub fn natural_frequency_hz(&self) -> f64 {
        (self.stiffness_n_per_m / self.mass_kg).sqrt() / (2.0 * PI)
    }

    /// Damping ratio `ζ = C / (2 √(K m))` \[-\] (infinite when `K = 0`).
    pub fn damping_ratio(&self) -> f64 {
        self.damping_ns_per_m / (2.0 * (self.stiffness_n_per_m * self.mass_kg).sqrt())
    }

    /// Damped natural frequency `f_d = f_n √(1 − ζ²)` \[Hz\], or `None` when the
    /// link is critically damped or overdamped (`ζ ≥ 1`: no oscillatory mode).
    pub fn damped_frequency_hz(&self) -> Option<f64> {
        let z = self.damping_ratio();
        (z < 1.0).then(|| self.natural_frequency_hz() * (1.0 - z * z).sqrt())
    }
}

/// The legs' link from m2 to a stationary footrest: spring `K_g` and dashpot
/// `C_g` to the fixed floor. Seen from the seat it adds `(K_g + s C_g) / s²`
/// \[kg\] to the apparent mass (docs/model.md §1; `(K_g, C_g) = (K_f, C_f)`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GroundLink {
    /// Stiffness `K_g` \[N/m\].
    pub stiffness_n_per_m: f64,
    /// Damping `C_g` \[N s/m\].
    pub damping_ns_per_m: f64,
}

impl GroundLink {
    /// `(K_g + s C_g) / s²` \[kg\] at `s` \[rad/s\] (`s ≠ 0`).
    #[inline]
    pub fn apparent_mass(&self, s: Complex64) -> Complex64 {
        (self.stiffness_n_per_m + s * self.damping_ns_per_m) / (s * s)
    }
}

/// One axis of the global model:
/// `M(s) = m2 + Σ_k m_k (K_k + s C_k)/(m_k s² + C_k s + K_k) [+ (K_g + s C_g)/s²]` \[kg\].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BodyModel {
    /// `m2` \[kg\], moving rigidly with the seat.
    pub rigid_mass_kg: f64,
    /// The moving masses in parallel (m1, and m3 where given).
    pub moving: Vec<MovingMass>,
    /// The stationary-footrest term, if any.
    pub ground: Option<GroundLink>,
}

impl BodyModel {
    /// `M(s)` \[kg\] at the complex frequency `s` \[rad/s\].
    #[inline]
    pub fn apparent_mass_at(&self, s: Complex64) -> Complex64 {
        let mut m = Complex64::new(self.rigid_mass_kg, 0.0);
        for mm in &self.moving {
            m += mm.apparent_mass(s);
        }
        if let Some(g) = &self.ground {
            m += g.apparent_mass(s);
        }
        m
    }

    /// `M(j 2π f)` \[kg\] at the frequency `f_hz` \[Hz\] (`f > 0`).
    #[inline]
    pub fn apparent_mass(&self, f_hz: f64) -> Complex64 {
        self.apparent_mass_at(Complex64::new(0.0, 2.0 * PI * f_hz))
    }

    /// The modulus `|M(j 2π f)|` \[kg\].
    pub fn modulus_kg(&self, f_hz: f64) -> f64 {
        self.apparent_mass(f_hz).norm()
    }

    /// The phase `arg M(j 2π f)` \[degrees\], in (−180, 180].
    pub fn phase_deg(&self, f_hz: f64) -> f64 {
        self.apparent_mass(f_hz).arg().to_degrees()
    }

    /// The static mass on the seat, `m2 + Σ_k m_k` = m1 + m2 (+ m3) \[kg\]
    /// (the ground link carries no mass).
    pub fn static_mass_kg(&self) -> f64 {
        self.rigid_mass_kg + self.moving.iter().map(|m| m.mass_kg).sum::<f64>()
    }
}

/// `M(j 2π f)` \[kg\] of `model` at `f_hz` \[Hz\]; see [`BodyModel::apparent_mass`].
pub fn apparent_mass(model: &BodyModel, f_hz: f64) -> Complex64 {
    model.apparent_mass(f_hz)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn one_dof() -> BodyModel {
        BodyModel {
            rigid_mass_kg: 6.0,
            moving: vec![MovingMass {
                mass_kg: 45.6,
                stiffness_n_per_m: 45005.3,
                damping_ns_per_m: 1360.0,
            }],
            ground: None,
        }
    }

    #[test]
    fn low_frequency_limit_is_static_mass() {
        let m = one_dof();
        let v = m.apparent_mass(1e-4);
        assert_relative_eq!(v.re, 51.6, max_relative = 1e-6);
        assert!(v.im.abs() < 1e-3);
        assert_relative_eq!(m.static_mass_kg(), 51.6, max_relative = 1e-12);
    }

    #[test]
    fn high_frequency_limit_is_rigid_mass_plus_damper_term() {
        // For ω → ∞: m(K + jωC)/(−mω² + jωC + K) → −jC/ω → 0, so M → m2.
        let m = one_dof();
        let v = m.apparent_mass(1e4);
        assert!((v - Complex64::new(6.0, 0.0)).norm() < 0.05, "{v}");
    }

    #[test]
    fn at_undamped_natural_frequency_matches_closed_form() {
        // At ω_n: D = jω_n C, so T = m(K + jω_n C)/(jω_n C) = m(1 − jK/(ω_n C)).
        let mm = MovingMass {
            mass_kg: 10.0,
            stiffness_n_per_m: 4000.0,
            damping_ns_per_m: 50.0,
        };
        let wn = (400.0f64).sqrt();
        let t = mm.apparent_mass(Complex64::new(0.0, wn));
        assert_relative_eq!(t.re, 10.0, max_relative = 1e-12);
        assert_relative_eq!(t.im, -10.0 * 4000.0 / (wn * 50.0), max_relative = 1e-12);
        assert_relative_eq!(
            mm.natural_frequency_hz(),
            wn / (2.0 * PI),
            max_relative = 1e-12
        );
        assert_relative_eq!(
            mm.damping_ratio(),
            50.0 / (2.0 * (4000.0f64 * 10.0).sqrt()),
            max_relative = 1e-12
        );
    }

    #[test]
    fn ground_term_is_minus_k_over_omega_squared_minus_j_c_over_omega() {
        let g = GroundLink {
            stiffness_n_per_m: 2000.0,
            damping_ns_per_m: 151.6,
        };
        let w = 2.0 * PI;
        let v = g.apparent_mass(Complex64::new(0.0, w));
        assert_relative_eq!(v.re, -2000.0 / (w * w), max_relative = 1e-12);
        assert_relative_eq!(v.im, -151.6 / w, max_relative = 1e-12);
    }
}
