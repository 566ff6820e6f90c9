//! Frequency grids, apparent-mass curves (modulus and phase), and their peaks
//! and troughs.

use super::model::BodyModel;
use super::{invalid, BodyError};
use serde::Serialize;

/// Largest number of points a grid may hold.
pub const MAX_GRID_POINTS: usize = 1_000_000;

/// An evenly spaced frequency grid `f_i = f_min + i·Δf`, `i = 0 … n−1`,
/// with `f_{n−1} ≤ f_max` \[Hz\].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FrequencyGrid {
    /// First frequency `f_min` \[Hz\] (> 0).
    pub f_min_hz: f64,
    /// Step `Δf` \[Hz\] (> 0).
    pub f_step_hz: f64,
    /// Number of points `n` (≥ 1).
    pub len: usize,
}

impl FrequencyGrid {
    /// The grid from `f_min` to `f_max` (inclusive, within 1e-9 of a step)
    /// in steps of `f_step` \[Hz\]. Needs `0 < f_min ≤ f_max`, `f_step > 0`
    /// and at most [`MAX_GRID_POINTS`] points.
    pub fn new(f_min_hz: f64, f_max_hz: f64, f_step_hz: f64) -> Result<Self, BodyError> {
        for (name, v) in [
            ("f-min", f_min_hz),
            ("f-max", f_max_hz),
            ("f-step", f_step_hz),
        ] {
            if !v.is_finite() {
                return Err(invalid(name, format!("{v} is not a finite number")));
            }
            if v <= 0.0 {
                return Err(invalid(
                    name,
                    format!("{v} Hz must be positive (M(s) is evaluated at s = j2πf, f > 0)"),
                ));
            }
        }
        if f_max_hz < f_min_hz {
            return Err(invalid(
                "f-max",
                format!("{f_max_hz} Hz is below f-min {f_min_hz} Hz"),
            ));
        }
        let steps = ((f_max_hz - f_min_hz) / f_step_hz + 1e-9).floor();
        if steps + 1.0 > MAX_GRID_POINTS as f64 {
            return Err(invalid(
                "f-step",
                format!("{f_step_hz} Hz gives more than {MAX_GRID_POINTS} points"),
            ));
        }
        Ok(FrequencyGrid {
            f_min_hz,
            f_step_hz,
            len: steps as usize + 1,
        })
    }

    /// The paper's grid: 0.25–20 Hz in 0.25 Hz steps (80 points).
    pub fn paper() -> Self {
        FrequencyGrid {
            f_min_hz: 0.25,
            f_step_hz: 0.25,
            len: 80,
        }
    }

    /// Frequency `f_i = f_min + i·Δf` \[Hz\].
    #[inline]
    pub fn frequency_hz(&self, i: usize) -> f64 {
        self.f_min_hz + i as f64 * self.f_step_hz
    }

    /// All frequencies \[Hz\], in increasing order.
    pub fn frequencies_hz(&self) -> impl Iterator<Item = f64> + '_ {
        (0..self.len).map(|i| self.frequency_hz(i))
    }

    /// The last frequency \[Hz\].
    pub fn f_max_hz(&self) -> f64 {
        self.frequency_hz(self.len - 1)
    }
}

/// One point of an apparent-mass curve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CurvePoint {
    /// Frequency \[Hz\].
    pub f_hz: f64,
    /// `|M(j2πf)|` \[kg\].
    pub modulus_kg: f64,
    /// `arg M(j2πf)` \[degrees\].
    pub phase_deg: f64,
}

/// A local maximum of `|M|` over frequency (a resonance).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Peak {
    /// Frequency of the maximum \[Hz\].
    pub f_hz: f64,
    /// `|M|` there \[kg\].
    pub modulus_kg: f64,
    /// `|M| / static mass` \[-\] (the paper's normalised modulus).
    pub normalized: f64,
}

/// A local minimum of `|M|` over frequency.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Trough {
    /// Frequency of the minimum \[Hz\].
    pub f_hz: f64,
    /// `|M|` there \[kg\].
    pub modulus_kg: f64,
}

/// `|M|` and `arg M` of `model` at every frequency of `grid`.
pub fn curve(model: &BodyModel, grid: &FrequencyGrid) -> Vec<CurvePoint> {
    grid.frequencies_hz()
        .map(|f| {
            let m = model.apparent_mass(f);
            CurvePoint {
                f_hz: f,
                modulus_kg: m.norm(),
                phase_deg: m.arg().to_degrees(),
            }
        })
        .collect()
}

/// The local maxima of `|M|`: every interior grid point `i` with
/// `|M_{i−1}| < |M_i| ≥ |M_{i+1}|`, refined by golden-section search on
/// `[f_{i−1}, f_{i+1}]` to 1e-6 Hz. Sorted by frequency. End points of the
/// grid are never peaks.
pub fn peaks(model: &BodyModel, grid: &FrequencyGrid) -> Vec<Peak> {
    let static_mass = model.static_mass_kg();
    extrema(model, grid, 1.0)
        .into_iter()
        .map(|(f, m)| Peak {
            f_hz: f,
            modulus_kg: m,
            normalized: m / static_mass,
        })
        .collect()
}

/// The local minima of `|M|` (same rule as [`peaks`] with the inequalities
/// reversed), e.g. the footrest model's spurious minimum below 1 Hz (paper §4).
pub fn troughs(model: &BodyModel, grid: &FrequencyGrid) -> Vec<Trough> {
    extrema(model, grid, -1.0)
        .into_iter()
        .map(|(f, m)| Trough {
            f_hz: f,
            modulus_kg: m,
        })
        .collect()
}

/// Interior local maxima of `sign·|M|`, refined; returns `(f, |M|)`.
fn extrema(model: &BodyModel, grid: &FrequencyGrid, sign: f64) -> Vec<(f64, f64)> {
    let g = |f: f64| sign * model.modulus_kg(f);
    let vals: Vec<f64> = grid.frequencies_hz().map(g).collect();
    let mut out = Vec::new();
    for i in 1..vals.len().saturating_sub(1) {
        if vals[i] > vals[i - 1] && vals[i] >= vals[i + 1] {
            let (f, v) = golden_max(g, grid.frequency_hz(i - 1), grid.frequency_hz(i + 1), 1e-6);
            // The bracket holds the grid point, so the refined value is never worse.
            let (f, v) = if v >= vals[i] {
                (f, v)
            } else {
                (grid.frequency_hz(i), vals[i])
            };
            out.push((f, sign * v));
        }
    }
    out
}

/// Golden-section search for the maximum of `g` on `[a, b]` to width `tol`.
fn golden_max(g: impl Fn(f64) -> f64, mut a: f64, mut b: f64, tol: f64) -> (f64, f64) {
    let r = (5f64.sqrt() - 1.0) / 2.0;
    let mut x1 = b - r * (b - a);
    let mut x2 = a + r * (b - a);
    let (mut g1, mut g2) = (g(x1), g(x2));
    while b - a > tol {
        if g1 < g2 {
            a = x1;
            x1 = x2;
            g1 = g2;
            x2 = a + r * (b - a);
            g2 = g(x2);
        } else {
            b = x2;
            x2 = x1;
            g2 = g1;
            x1 = b - r * (b - a);
            g1 = g(x1);
        }
    }
    let x = 0.5 * (a + b);
    (x, g(x))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::body::model::MovingMass;

    #[test]
    fn paper_grid_has_80_points_from_025_to_20() {
        let g = FrequencyGrid::paper();
        assert_eq!(g, FrequencyGrid::new(0.25, 20.0, 0.25).unwrap());
        assert_eq!(g.len, 80);
        assert!((g.f_max_hz() - 20.0).abs() < 1e-12);
    }

    #[test]
    fn bad_grids_are_errors() {
        assert!(FrequencyGrid::new(0.0, 20.0, 0.25).is_err());
        assert!(FrequencyGrid::new(-1.0, 20.0, 0.25).is_err());
        assert!(FrequencyGrid::new(1.0, 0.5, 0.25).is_err());
        assert!(FrequencyGrid::new(1.0, 2.0, 0.0).is_err());
        assert!(FrequencyGrid::new(1.0, f64::NAN, 0.1).is_err());
        assert!(FrequencyGrid::new(1.0, 1e9, 1e-6).is_err());
    }

    #[test]
    fn peak_of_undamped_like_oscillator_sits_near_its_natural_frequency() {
        // Lightly damped 1-DOF (ζ = 0.02): |M| peaks at f_n within 0.1 %,
        // with |M| ≈ m2 + m/(2ζ) (Q factor), to a few percent.
        let mm = MovingMass {
            mass_kg: 10.0,
            stiffness_n_per_m: 10.0 * (2.0 * std::f64::consts::PI * 3.0f64).powi(2),
            damping_ns_per_m: 0.0,
        };
        let c = 2.0 * 0.02 * (mm.stiffness_n_per_m * mm.mass_kg).sqrt();
        let model = BodyModel {
            rigid_mass_kg: 1.0,
            moving: vec![MovingMass {
                damping_ns_per_m: c,
                ..mm
            }],
            ground: None,
        };
        let p = peaks(&model, &FrequencyGrid::paper());
        assert_eq!(p.len(), 1);
        assert!((p[0].f_hz - 3.0).abs() < 3e-3, "{:?}", p);
        let expect = 1.0 + 10.0 / (2.0 * 0.02);
        assert!(
            (p[0].modulus_kg / expect - 1.0).abs() < 0.03,
            "{:?} vs {expect}",
            p
        );
        assert!((p[0].normalized - p[0].modulus_kg / 11.0).abs() < 1e-12);
    }
}
