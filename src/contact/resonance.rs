//! The resonance of a swept response, and whether it lies inside the band.
//!
//! A sweep over `[f_min, f_max]` finds the frequency of its largest value.
//! If that frequency is inside the band, it is the resonance. If it is at an
//! edge (within half the resolution of `f_min` or `f_max`), the response is
//! still rising towards that edge: the resonance lies outside the swept band
//! and no resonance value is given (docs/model.md §2.4 defines the resonance as a
//! maximum, which a band edge is not).

use super::linear::LinearModel;
use super::system::ContactError;
use serde::{Deserialize, Serialize};

/// Which edge of a swept band holds the largest value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BandEdge {
    /// `f_min`: the resonance is below the band.
    Lower,
    /// `f_max`: the resonance is above the band.
    Upper,
}

/// The largest value of a sweep and where it lies. `peak` is in the unit of
/// the sweep (N per m/s² for the linearised response, N for the nonlinear one).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Resonance {
    /// The maximum is inside the band: the resonance frequency `f_hz` \[Hz\].
    Interior {
        /// Resonance frequency \[Hz\].
        f_hz: f64,
        /// Value there.
        peak: f64,
    },
    /// The maximum is at a band edge: the resonance lies outside the band.
    AtBandEdge {
        /// Which edge.
        edge: BandEdge,
        /// Frequency of that edge \[Hz\].
        edge_hz: f64,
        /// Value there (the largest in the band, not a resonance peak).
        peak: f64,
    },
}

impl Resonance {
    /// Classifies the maximum `peak` found at `f_best_hz` in the band
    /// `[f_min_hz, f_max_hz]`: at an edge when within `tol_hz` of it.
    pub fn classify(
        f_best_hz: f64,
        peak: f64,
        f_min_hz: f64,
        f_max_hz: f64,
        tol_hz: f64,
    ) -> Resonance {
        if f_best_hz - f_min_hz <= tol_hz {
            Resonance::AtBandEdge {
                edge: BandEdge::Lower,
                edge_hz: f_best_hz,
                peak,
            }
        } else if f_max_hz - f_best_hz <= tol_hz {
            Resonance::AtBandEdge {
                edge: BandEdge::Upper,
                edge_hz: f_best_hz,
                peak,
            }
        } else {
            Resonance::Interior {
                f_hz: f_best_hz,
                peak,
            }
        }
    }

    /// The resonance frequency \[Hz\], `None` when the maximum is at a band edge.
    pub fn f_hz(&self) -> Option<f64> {
        match self {
            Resonance::Interior { f_hz, .. } => Some(*f_hz),
            Resonance::AtBandEdge { .. } => None,
        }
    }

    /// The frequency of the band's largest value \[Hz\], interior or edge.
    pub fn peak_frequency_hz(&self) -> f64 {
        match self {
            Resonance::Interior { f_hz, .. } => *f_hz,
            Resonance::AtBandEdge { edge_hz, .. } => *edge_hz,
        }
    }

    /// The band's largest value.
    pub fn peak(&self) -> f64 {
        match self {
            Resonance::Interior { peak, .. } | Resonance::AtBandEdge { peak, .. } => *peak,
        }
    }

    /// The edge holding the maximum, `None` for an interior resonance.
    pub fn band_edge(&self) -> Option<BandEdge> {
        match self {
            Resonance::Interior { .. } => None,
            Resonance::AtBandEdge { edge, .. } => Some(*edge),
        }
    }
}

/// Which response's peak is the resonance of the score's dynamic terms
/// (resonance, peak force and dynamic PMR at that frequency).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ResonanceMeasure {
    /// The largest single-column amplitude `max_i |F̂_i(f)|` \[N per m/s²\]
    /// (docs/model.md §2.4): the strip's contact resonance.
    LargestColumn,
    /// The total contact force `mirror · |Σ_i F̂_i(f)|` \[N per m/s²\]: the
    /// seat resonance of a surface (docs/surface.md §5), `mirror` = 2 on a
    /// half-seat grid (its cells stand for both halves), 1 on a full one.
    TotalForce {
        /// The grid's mirror factor.
        mirror: f64,
    },
}

impl ResonanceMeasure {
    /// The resonance of `lin` on `[f_min, f_max]` by `f_step` \[Hz\], and
    /// its peak in this measure \[N per m/s²\].
    pub fn locate(
        &self,
        lin: &LinearModel,
        f_min: f64,
        f_max: f64,
        f_step: f64,
    ) -> Result<(f64, f64), ContactError> {
        Ok(match self {
            ResonanceMeasure::LargestColumn => {
                let r = lin.contact_resonance(f_min, f_max, f_step)?;
                (r.peak_frequency_hz(), r.peak())
            }
            ResonanceMeasure::TotalForce { mirror } => {
                let r = lin.total_force_resonance(f_min, f_max, f_step)?;
                (r.peak_frequency_hz(), mirror * r.peak())
            }
        })
    }

    /// The measure of one steady cycle of the time integration \[N\]: the
    /// largest column first harmonic, or `mirror` times the total force's.
    pub fn of_harmonic(&self, r: &crate::contact::harmonic::HarmonicResult) -> f64 {
        match self {
            ResonanceMeasure::LargestColumn => r
                .column_first_harmonic_n
                .iter()
                .cloned()
                .fold(f64::NEG_INFINITY, f64::max),
            ResonanceMeasure::TotalForce { mirror } => mirror * r.total_first_harmonic_n,
        }
    }

    /// The index of the first steady cycle of `points` with the largest
    /// measure, and that measure \[N\] (`(0, −∞)` when there are none).
    pub fn first_peak(&self, points: &[crate::contact::harmonic::HarmonicResult]) -> (usize, f64) {
        let mut best = (0, f64::NEG_INFINITY);
        for (j, p) in points.iter().enumerate() {
            let v = self.of_harmonic(p);
            if v > best.1 {
                best = (j, v);
            }
        }
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edges_and_interior() {
        let r = Resonance::classify(5.0, 3.0, 5.0, 10.0, 0.005);
        assert_eq!(
            r,
            Resonance::AtBandEdge {
                edge: BandEdge::Lower,
                edge_hz: 5.0,
                peak: 3.0
            }
        );
        assert_eq!(r.f_hz(), None);
        assert_eq!(r.peak_frequency_hz(), 5.0);
        let r = Resonance::classify(10.0, 3.0, 5.0, 10.0, 0.005);
        assert_eq!(r.band_edge(), Some(BandEdge::Upper));
        let r = Resonance::classify(5.01, 3.0, 5.0, 10.0, 0.005);
        assert_eq!(r.f_hz(), Some(5.01));
        assert_eq!(r.peak(), 3.0);
    }
}
