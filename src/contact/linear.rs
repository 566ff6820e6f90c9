//! Linearised response about the static equilibrium (docs/model.md §2.4).
//!
//! Every element active at rest (δ > 0 and force > 0) becomes its tangent
//! spring and dashpot, `z = k + jωc`; inactive ones are dropped. For a unit
//! seat acceleration the seat displacement is `X_s = −1/ω²`.
//!
//! The structure is exploited rather than solving the full system: each
//! column is a chain hanging between the pelvis and the seat, so its pieces are
//! condensed out exactly (a tridiagonal solve of size ≤ 2), giving the column
//! force as `F̂_i = α_i X̂2 + β_i X̂_s`. The upper body condenses to
//! `X̂1 = z_b X̂2 / (z_b − ω² M_Is1)`, and the pelvis equation
//!
//! ```text
//! (−ω² M_Is2 − Σ α_i − z_b (X̂1/X̂2 − 1)) X̂2 = Σ β_i X̂_s
//! ```
//!
//! closes the system. Cost: O(columns) complex operations per frequency.

use super::elements::{foam_force, tissue_force};
use super::resonance::{BandEdge, Resonance};
use super::statics::StaticSolution;
use super::system::{ContactError, ContactSystem, MAX_LAYERS};
use num_complex::Complex64;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

#[derive(Debug, Clone, Copy)]
struct LinColumn {
    n: usize,
    mass: [f64; MAX_LAYERS],
    /// Springs top to bottom: z[0] tissue, z[j+1] piece j. (k, c); zero when inactive.
    k: [f64; MAX_LAYERS + 1],
    c: [f64; MAX_LAYERS + 1],
}

/// The linearised system about a static equilibrium (docs/model.md §2.4): the tangent
/// stiffness and dashpot of every active element, each column chain condensed onto the
/// pelvis, so that the response `F̂_i(f)` \[N per m/s²\] to a unit seat acceleration costs
/// O(columns) complex operations per frequency.
#[derive(Debug, Clone)]
pub struct LinearModel {
    m1: f64,
    m2: f64,
    kb: f64,
    cb: f64,
    columns: Vec<LinColumn>,
}

/// Complex response at one frequency to a unit seat acceleration (1 m/s²).
#[derive(Debug, Clone, PartialEq)]
pub struct FrequencyPoint {
    /// Frequency \[Hz\].
    pub f_hz: f64,
    /// Dynamic contact force per column `F̂_i` [N per m/s²].
    pub column_force: Vec<Complex64>,
    /// Pelvis (M_Is2) acceleration over seat acceleration [-].
    pub pelvis_accel: Complex64,
    /// Upper body (M_Is1) acceleration over seat acceleration [-].
    pub upper_accel: Complex64,
}

impl FrequencyPoint {
    /// Total dynamic contact force `Σ F̂_i` [N per m/s²]: the apparent mass on the cushion \[kg\].
    pub fn total_force(&self) -> Complex64 {
        self.column_force.iter().sum()
    }
}

/// The frequency band of a linearised sweep and its resonance search \[Hz\]
/// (the resonance is then located to 0.01 Hz, docs/model.md §2.4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Band {
    /// Lowest frequency \[Hz\].
    pub f_min_hz: f64,
    /// Highest frequency \[Hz\].
    pub f_max_hz: f64,
    /// Grid step \[Hz\].
    pub f_step_hz: f64,
}

impl Default for Band {
    /// the default sweep of docs/model.md §2.4, 0.25–20 Hz by 0.25 Hz.
    fn default() -> Self {
        Band {
            f_min_hz: 0.25,
            f_max_hz: 20.0,
            f_step_hz: 0.25,
        }
    }
}

/// A linearised sweep (docs/model.md §2.4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LinearSweep {
    /// Frequencies \[Hz\].
    pub frequencies_hz: Vec<f64>,
    /// `|F̂_i(f)|` [N per m/s²], one row of 13 per frequency.
    pub column_amplitude_n_per_ms2: Vec<Vec<f64>>,
    /// Contact resonance located to 0.01 Hz \[Hz\]; `None` when the largest
    /// response is at a band edge (the resonance lies outside the band).
    pub resonance_hz: Option<f64>,
    /// The band edge holding the largest response, when it is at one.
    pub resonance_band_edge: Option<BandEdge>,
    /// Frequency of the largest response in the band, located to 0.01 Hz \[Hz\].
    pub peak_frequency_hz: f64,
    /// Largest `max_i |F̂_i|` in the band [N per m/s²] (at the resonance when interior).
    pub peak_amplitude_n_per_ms2: f64,
}

/// Resolution of the contact resonance search \[Hz\].
pub const RESONANCE_RESOLUTION_HZ: f64 = 0.01;

impl LinearModel {
    /// Linearises `sys` about the static solution `st`.
    pub fn new(sys: &ContactSystem, st: &StaticSolution) -> LinearModel {
        let columns = sys
            .columns
            .iter()
            .enumerate()
            .map(|(i, col)| {
                let mut lc = LinColumn {
                    n: col.n_pieces,
                    mass: [0.0; MAX_LAYERS],
                    k: [0.0; 3],
                    c: [0.0; 3],
                };
                let t = tissue_force(col, st.tissue_compression_m[i], 0.0);
                if st.column_forces_n[i] > 0.0 && t.force_n > 0.0 {
                    lc.k[0] = t.stiffness_n_per_m;
                    lc.c[0] = t.damping_ns_per_m;
                }
                for (j, p) in col.pieces().iter().enumerate() {
                    lc.mass[j] = p.mass_kg;
                    let e = foam_force(sys, col, p, st.piece_strain[i][j] * p.thickness_m, 0.0);
                    lc.k[j + 1] = e.stiffness_n_per_m;
                    lc.c[j + 1] = e.damping_ns_per_m;
                }
                lc
            })
            .collect();
        LinearModel {
            m1: sys.m_is1_kg,
            m2: sys.m_is2_kg,
            kb: sys.k_b_n_per_m,
            cb: sys.c_b_ns_per_m,
            columns,
        }
    }

    /// Number of columns.
    pub fn n_columns(&self) -> usize {
        self.columns.len()
    }

    /// Column condensation: `F̂ = α X̂2 + β X̂_s`.
    #[inline]
    fn alpha_beta(col: &LinColumn, w: f64) -> (Complex64, Complex64) {
        let z = |j: usize| Complex64::new(col.k[j], w * col.c[j]);
        let z0 = z(0);
        match col.n {
            0 => (-z0, z0),
            1 => {
                let z1 = z(1);
                let d = z0 + z1 - w * w * col.mass[0];
                // X_top = (z0 X2 + z1 Xs)/d
                (z0 * (z0 / d - 1.0), z0 * z1 / d)
            }
            _ => {
                let (z1, z2) = (z(1), z(2));
                let a11 = z0 + z1 - w * w * col.mass[0];
                let a22 = z1 + z2 - w * w * col.mass[1];
                let det = a11 * a22 - z1 * z1;
                // [a11 −z1; −z1 a22] X = [z0 X2; z2 Xs]  ⇒  X_top = (a22 z0 X2 + z1 z2 Xs)/det
                (z0 * (a22 * z0 / det - 1.0), z0 * z1 * z2 / det)
            }
        }
    }

    /// Pelvis displacement, upper/pelvis ratio and the per-column (α, β) at ω, unit seat acceleration.
    #[inline]
    fn solve(
        &self,
        w: f64,
        ab: &mut [(Complex64, Complex64)],
    ) -> (Complex64, Complex64, Complex64) {
        let xs = Complex64::new(-1.0 / (w * w), 0.0);
        let mut sa = Complex64::new(0.0, 0.0);
        let mut sb = Complex64::new(0.0, 0.0);
        for (c, slot) in self.columns.iter().zip(ab.iter_mut()) {
            *slot = Self::alpha_beta(c, w);
            sa += slot.0;
            sb += slot.1;
        }
        let zb = Complex64::new(self.kb, w * self.cb);
        let r = zb / (zb - w * w * self.m1);
        let lhs = -w * w * self.m2 - sa - zb * (r - 1.0);
        let x2 = sb * xs / lhs;
        (x2, r, xs)
    }

    /// Full complex response at `f_hz` to a unit seat acceleration.
    pub fn response(&self, f_hz: f64) -> FrequencyPoint {
        let w = 2.0 * PI * f_hz;
        let mut ab = vec![(Complex64::new(0.0, 0.0), Complex64::new(0.0, 0.0)); self.columns.len()];
        let (x2, r, xs) = self.solve(w, &mut ab);
        FrequencyPoint {
            f_hz,
            column_force: ab.iter().map(|(a, b)| a * x2 + b * xs).collect(),
            pelvis_accel: -w * w * x2,
            upper_accel: -w * w * r * x2,
        }
    }

    /// Writes `|F̂_i(f)|` into `out` (one slot per column) and returns the
    /// largest [N per m/s²] (NaN when any amplitude is not finite).
    /// Allocation-free up to 64 columns.
    pub fn amplitudes_into(&self, f_hz: f64, out: &mut [f64]) -> f64 {
        self.with_amplitudes(f_hz, |i, a| out[i] = a)
    }

    /// Calls `each(i, |F̂_i(f)|)` for every column and returns the largest
    /// amplitude (NaN when any is not finite).
    fn with_amplitudes(&self, f_hz: f64, mut each: impl FnMut(usize, f64)) -> f64 {
        self.with_solution(f_hz, |ab, x2, xs| {
            let mut mx = 0.0f64;
            let mut finite = true;
            for (i, (a, b)) in ab.iter().enumerate() {
                let amp = (a * x2 + b * xs).norm();
                each(i, amp);
                finite &= amp.is_finite();
                mx = mx.max(amp);
            }
            // f64::max drops a NaN: report it instead, so callers can refuse it.
            if finite {
                mx
            } else {
                f64::NAN
            }
        })
    }

    /// Solves at `f_hz` for a unit seat acceleration and hands `g` the
    /// per-column `(α, β)`, the pelvis displacement `X̂2` and the seat's `X̂s`
    /// (`F̂_i = α_i X̂2 + β_i X̂s`). Allocation-free up to 64 columns.
    fn with_solution<R>(
        &self,
        f_hz: f64,
        g: impl FnOnce(&[(Complex64, Complex64)], Complex64, Complex64) -> R,
    ) -> R {
        let w = 2.0 * PI * f_hz;
        let zero = (Complex64::new(0.0, 0.0), Complex64::new(0.0, 0.0));
        let mut buf = [zero; 64];
        let mut heap = Vec::new();
        let n = self.columns.len();
        let ab: &mut [(Complex64, Complex64)] = if n <= 64 {
            &mut buf[..n]
        } else {
            heap.resize(n, zero);
            &mut heap
        };
        let (x2, _, xs) = self.solve(w, ab);
        g(ab, x2, xs)
    }

    /// Largest column amplitude at `f_hz` [N per m/s²], over every column.
    pub fn peak_amplitude(&self, f_hz: f64) -> f64 {
        self.with_amplitudes(f_hz, |_, _| {})
    }

    /// The contact resonance: the frequency in `[f_min, f_max]` maximising
    /// `max_i |F̂_i(f)|`, found on the `f_step` grid and refined on a 0.01 Hz
    /// grid within one coarse step either side. A maximum within 0.005 Hz of
    /// `f_min` or `f_max` is reported as [`Resonance::AtBandEdge`]: the response
    /// still rises there, so the resonance lies outside the band. A non-finite
    /// amplitude at any frequency is an error.
    pub fn contact_resonance(
        &self,
        f_min: f64,
        f_max: f64,
        f_step: f64,
    ) -> Result<Resonance, ContactError> {
        self.locate_peak(
            f_min,
            f_max,
            f_step,
            "largest column amplitude",
            None,
            |f| self.peak_amplitude(f),
        )
    }

    /// The resonance of the total contact force `|Σ F̂_i(f)|` (the apparent
    /// mass on the seat), located as [`LinearModel::contact_resonance`]
    /// locates the largest column amplitude's.
    pub fn total_force_resonance(
        &self,
        f_min: f64,
        f_max: f64,
        f_step: f64,
    ) -> Result<Resonance, ContactError> {
        self.locate_peak(f_min, f_max, f_step, "total contact force", None, |f| {
            self.total_force_amplitude(f)
        })
    }

    /// `|Σ F̂_i(f)|` [N per m/s²], allocation-free up to 64 columns.
    pub fn total_force_amplitude(&self, f_hz: f64) -> f64 {
        self.with_solution(f_hz, |ab, x2, xs| {
            ab.iter()
                .map(|(a, b)| a * x2 + b * xs)
                .sum::<Complex64>()
                .norm()
        })
    }

    /// The maximum of `measure(f)` over `[f_min, f_max]`: on the `f_step`
    /// grid, refined on a 0.01 Hz grid within one coarse step either side; a
    /// maximum within 0.005 Hz of a band end is [`Resonance::AtBandEdge`].
    /// `coarse`, when given, holds `measure` on the `f_step` grid already.
    fn locate_peak(
        &self,
        f_min: f64,
        f_max: f64,
        f_step: f64,
        what: &str,
        coarse: Option<&[f64]>,
        measure: impl Fn(f64) -> f64,
    ) -> Result<Resonance, ContactError> {
        let grid = frequency_grid(f_min, f_max, f_step);
        let finite = |f: f64, p: f64| {
            if p.is_finite() {
                Ok(p)
            } else {
                Err(ContactError::NonFinite {
                    solve: "linearised response",
                    detail: format!("{what} at {f} Hz is {p}"),
                })
            }
        };
        let (mut fb, mut pb) = (grid[0], f64::NEG_INFINITY);
        for (k, &f) in grid.iter().enumerate() {
            let p = finite(f, coarse.map_or_else(|| measure(f), |c| c[k]))?;
            if p > pb {
                fb = f;
                pb = p;
            }
        }
        let lo = (fb - f_step).max(f_min);
        let hi = (fb + f_step).min(f_max);
        let n = ((hi - lo) / RESONANCE_RESOLUTION_HZ).round() as usize;
        for k in 0..=n {
            let f = lo + k as f64 * RESONANCE_RESOLUTION_HZ;
            let p = finite(f, measure(f))?;
            if p > pb {
                fb = f;
                pb = p;
            }
        }
        let located = (fb / RESONANCE_RESOLUTION_HZ).round() * RESONANCE_RESOLUTION_HZ;
        Ok(Resonance::classify(
            located,
            pb,
            f_min,
            f_max,
            0.5 * RESONANCE_RESOLUTION_HZ,
        ))
    }

    /// Sweep over `[f_min, f_max]` by `f_step` with the located resonance
    /// (see [`LinearModel::contact_resonance`]); non-finite amplitudes are an error.
    pub fn sweep(&self, f_min: f64, f_max: f64, f_step: f64) -> Result<LinearSweep, ContactError> {
        let freqs = frequency_grid(f_min, f_max, f_step);
        let n = self.columns.len();
        let rows: Vec<Vec<f64>> = freqs
            .iter()
            .map(|&f| {
                let mut v = vec![0.0; n];
                self.amplitudes_into(f, &mut v);
                v
            })
            .collect();
        for (f, row) in freqs.iter().zip(&rows) {
            if let Some(i) = row.iter().position(|a| !a.is_finite()) {
                return Err(ContactError::NonFinite {
                    solve: "linearised response",
                    detail: format!("amplitude of column {} at {f} Hz is {}", i + 1, row[i]),
                });
            }
        }
        let maxima: Vec<f64> = rows
            .iter()
            .map(|r| r.iter().cloned().fold(0.0, f64::max))
            .collect();
        let r = self.locate_peak(
            f_min,
            f_max,
            f_step,
            "largest column amplitude",
            Some(&maxima),
            |f| self.peak_amplitude(f),
        )?;
        Ok(LinearSweep {
            frequencies_hz: freqs,
            column_amplitude_n_per_ms2: rows,
            resonance_hz: r.f_hz(),
            resonance_band_edge: r.band_edge(),
            peak_frequency_hz: r.peak_frequency_hz(),
            peak_amplitude_n_per_ms2: r.peak(),
        })
    }
}

/// `f_min, f_min + step, …` up to `f_max` (inclusive within 1e-9).
pub fn frequency_grid(f_min: f64, f_max: f64, f_step: f64) -> Vec<f64> {
    let n = ((f_max - f_min) / f_step + 1e-9).floor() as usize;
    (0..=n).map(|k| f_min + k as f64 * f_step).collect()
}
