//! ISO 2631-1 evaluation of a measured seat acceleration record, and the
//! seat/floor comparison of ISO 10326-1.
//!
//! Per seat axis (x, y: Wd; z: Wk; [`super::weighting`]), with the weighted
//! acceleration `a_w(t)` from the digital filter and the analysis window `T`:
//!
//! ```text
//! a_w      = ( (1/T) ∫ a_w(t)² dt )^½                                [m/s²]
//! linear running r.m.s.  a_w(t0) = ( (1/τ) ∫_{t0−τ}^{t0} a_w(t)² dt )^½   (ISO 2631-1 eq. 4, a_w = 0 before the start)
//! exponential            a_w(t0) = ( (1/τ) ∫_{−∞}^{t0} a_w(t)² e^{(t−t0)/τ} dt )^½   (ISO 8041-1)
//! MTVV     = max_t0 a_w(t0)   (τ = 1 s; linear and exponential)       [m/s²]
//! VDV      = ( ∫ a_w(t)⁴ dt )^¼                                        [m/s^1.75]
//! crest    = max |a_w(t)| / a_w                                        [-]
//! ```
//!
//! Multiplying factors (ISO 2631-1 §7.2, seated, seat surface): health
//! `k_x = k_y = 1.4`, `k_z = 1`; comfort `k = 1` on all three. The vector sum
//! is `a_v = (Σ_i k_i² a_wi²)^½`. The basic (r.m.s.) method may
//! underestimate the effect of shocks when the crest factor exceeds 9 or
//! (ISO 2631-1 §6.3.3) when `MTVV/a_w > 1.5` or `VDV/(a_w T^¼) > 1.75`; the
//! ratios use the linear MTVV.
//!
//! With a floor (seat-base) record of the same sampling:
//!
//! ```text
//! SEAT  = 100 · a_w,seat / a_w,floor                      [%]   (same weighting)
//! H1(f) = G_xy(f) / G_xx(f),   γ²(f) = |G_xy|² / (G_xx G_yy)   (Welch, Hann, 50 % overlap)
//! ```
//!
//! with `x` the floor and `y` the seat acceleration (ISO 10326-1 style).

use super::measures::{crest_factor, rms, vdv_ms175};
use super::weighting::{DigitalWeighting, Weighting, K_XY_HEALTH, K_Z_HEALTH};
use super::welch::welch;
use super::ComfortError;
use serde::Serialize;

/// A seat axis (ISO 2631-1 basicentric coordinates).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum SeatAxis {
    /// Fore-aft.
    X,
    /// Lateral.
    Y,
    /// Vertical.
    Z,
}

impl SeatAxis {
    /// X, Y and Z, in that order.
    pub const ALL: [SeatAxis; 3] = [SeatAxis::X, SeatAxis::Y, SeatAxis::Z];

    /// `"x"`, `"y"` or `"z"`.
    pub fn name(self) -> &'static str {
        match self {
            SeatAxis::X => "x",
            SeatAxis::Y => "y",
            SeatAxis::Z => "z",
        }
    }
    /// The record column (`ax_ms2`, …).
    pub fn column(self) -> &'static str {
        match self {
            SeatAxis::X => "ax_ms2",
            SeatAxis::Y => "ay_ms2",
            SeatAxis::Z => "az_ms2",
        }
    }
    /// Parses `x`, `y` or `z`.
    pub fn parse(s: &str) -> Result<SeatAxis, ComfortError> {
        SeatAxis::ALL
            .into_iter()
            .find(|a| a.name().eq_ignore_ascii_case(s.trim()))
            .ok_or_else(|| {
                ComfortError::BadParameter(format!("unknown seat axis '{s}' (known: x, y, z)"))
            })
    }
    /// Seat-surface weighting: Wd for x and y, Wk for z.
    pub fn weighting(self) -> Weighting {
        match self {
            SeatAxis::Z => Weighting::Wk,
            _ => Weighting::Wd,
        }
    }
    /// Health multiplying factor (1.4 for x and y, 1 for z).
    pub fn k_health(self) -> f64 {
        match self {
            SeatAxis::Z => K_Z_HEALTH,
            _ => K_XY_HEALTH,
        }
    }
    /// Comfort multiplying factor on the seat surface (1 for every axis).
    pub fn k_comfort(self) -> f64 {
        1.0
    }
}

/// A uniformly sampled acceleration record with one to three axes.
#[derive(Debug, Clone, PartialEq)]
pub struct AccelRecord {
    /// Sample interval \[s\].
    pub dt_s: f64,
    /// Per axis, the samples \[m/s²\] (all of equal length).
    pub channels: Vec<(SeatAxis, Vec<f64>)>,
}

impl AccelRecord {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.channels.first().map(|c| c.1.len()).unwrap_or(0)
    }
    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// The samples of `axis`, if recorded.
    pub fn channel(&self, axis: SeatAxis) -> Option<&[f64]> {
        self.channels
            .iter()
            .find(|c| c.0 == axis)
            .map(|c| c.1.as_slice())
    }
}

/// Options of [`evaluate`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RecordOptions {
    /// Running r.m.s. time constant `τ` \[s\] (ISO 2631-1: 1 s).
    pub tau_s: f64,
    /// Start of the analysis window \[s\] (0: the whole record, as ISO 2631-1 evaluates it).
    pub settle_s: f64,
    /// Welch segment length \[s\] for the transmissibility.
    pub welch_segment_s: f64,
    /// Band of the reported transmissibility \[Hz\].
    pub band_hz: (f64, f64),
}

impl Default for RecordOptions {
    fn default() -> Self {
        RecordOptions {
            tau_s: 1.0,
            settle_s: 0.0,
            welch_segment_s: 8.0,
            band_hz: super::BAND_HZ,
        }
    }
}

/// The evaluation of one axis (module docs).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AxisEvaluation {
    /// `"x"`, `"y"` or `"z"`.
    pub axis: SeatAxis,
    /// `"Wk"` or `"Wd"`.
    pub weighting: String,
    /// Health multiplying factor.
    pub k_health: f64,
    /// Comfort multiplying factor.
    pub k_comfort: f64,
    /// Unweighted r.m.s. \[m/s²\].
    pub unweighted_rms_ms2: f64,
    /// Weighted r.m.s. `a_w` \[m/s²\].
    pub weighted_rms_ms2: f64,
    /// `k_health · a_w` \[m/s²\].
    pub health_ms2: f64,
    /// `k_comfort · a_w` \[m/s²\].
    pub comfort_ms2: f64,
    /// MTVV, linear running r.m.s. \[m/s²\].
    pub mtvv_linear_ms2: f64,
    /// MTVV, exponential running r.m.s. \[m/s²\].
    pub mtvv_exponential_ms2: f64,
    /// VDV [m/s^1.75].
    pub vdv_ms175: f64,
    /// Crest factor [-].
    pub crest_factor: f64,
    /// Peak `|a_w(t)|` \[m/s²\].
    pub peak_weighted_ms2: f64,
    /// `MTVV / a_w` (linear MTVV) [-].
    pub mtvv_ratio: f64,
    /// `VDV / (a_w T^¼)` [-].
    pub vdv_ratio: f64,
    /// Crest factor ≤ 9, MTVV ratio ≤ 1.5 and VDV ratio ≤ 1.75.
    pub basic_method_sufficient: bool,
}

/// One line of a measured transmissibility.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TransmissibilityPoint {
    /// Frequency \[Hz\].
    pub f_hz: f64,
    /// `|H1|` [-].
    pub modulus: f64,
    /// `arg H1` \[degrees\].
    pub phase_deg: f64,
    /// Coherence `γ²` [-].
    pub coherence: f64,
}

/// The seat/floor comparison of one axis.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FloorComparison {
    /// The seat axis compared with the floor.
    pub axis: SeatAxis,
    /// Weighted floor r.m.s. \[m/s²\].
    pub floor_weighted_rms_ms2: f64,
    /// Weighted seat r.m.s. \[m/s²\].
    pub seat_weighted_rms_ms2: f64,
    /// SEAT \[%\].
    pub seat_percent: f64,
    /// `H1` with coherence in the band.
    pub transmissibility: Vec<TransmissibilityPoint>,
}

/// Time histories for plots (not serialised).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RecordCurves {
    /// Per evaluated axis: weighted acceleration \[m/s²\].
    pub weighted_ms2: Vec<Vec<f64>>,
    /// Per axis: linear running r.m.s. \[m/s²\].
    pub running_linear_ms2: Vec<Vec<f64>>,
    /// Per axis: exponential running r.m.s. \[m/s²\].
    pub running_exponential_ms2: Vec<Vec<f64>>,
}

/// The evaluation of a record.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RecordEvaluation {
    /// Sample rate \[Hz\].
    pub sample_rate_hz: f64,
    /// Analysis window `T` \[s\].
    pub duration_s: f64,
    /// Start of the window \[s\].
    pub settle_s: f64,
    /// Running r.m.s. time constant \[s\].
    pub tau_s: f64,
    /// The evaluation of each axis of the record.
    pub axes: Vec<AxisEvaluation>,
    /// `(Σ k_health² a_w²)^½` \[m/s²\].
    pub vector_sum_health_ms2: f64,
    /// `(Σ k_comfort² a_w²)^½` \[m/s²\].
    pub vector_sum_comfort_ms2: f64,
    /// Whether the basic method suffices on every axis.
    pub basic_method_sufficient: bool,
    /// Per axis, with a floor record.
    pub floor: Option<Vec<FloorComparison>>,
    /// Time histories (not serialised).
    #[serde(skip)]
    pub curves: RecordCurves,
    /// Sample interval \[s\] (not serialised).
    #[serde(skip)]
    pub dt_s: f64,
}

/// Linear running r.m.s. with window `τ` (module docs), one value per sample \[m/s²\].
pub fn running_rms_linear(aw: &[f64], dt_s: f64, tau_s: f64) -> Vec<f64> {
    let m = ((tau_s / dt_s).round() as usize).max(1);
    let mut out = Vec::with_capacity(aw.len());
    let mut s = 0.0;
    for k in 0..aw.len() {
        s += aw[k] * aw[k];
        if k >= m {
            s -= aw[k - m] * aw[k - m];
        }
        out.push((s.max(0.0) * dt_s / tau_s).sqrt());
    }
    out
}

/// Exponential running r.m.s. with time constant `τ` (module docs), exact for
/// a sample-and-hold signal: `y_k = α y_{k−1} + (1 − α) a_k²`, `α = e^{−dt/τ}` \[m/s²\].
pub fn running_rms_exponential(aw: &[f64], dt_s: f64, tau_s: f64) -> Vec<f64> {
    let alpha = (-dt_s / tau_s).exp();
    let mut y = 0.0;
    aw.iter()
        .map(|a| {
            y = alpha * y + (1.0 - alpha) * a * a;
            y.sqrt()
        })
        .collect()
}

/// Weighted acceleration of `x` for `axis` (digital filter from rest) \[m/s²\].
pub fn weighted(axis: SeatAxis, x: &[f64], dt_s: f64) -> Result<Vec<f64>, ComfortError> {
    Ok(DigitalWeighting::new(axis.weighting(), dt_s)?.filter(x))
}

fn check_record(r: &AccelRecord, what: &str) -> Result<(), ComfortError> {
    if !(r.dt_s.is_finite() && r.dt_s > 0.0) {
        return Err(ComfortError::BadSampling(format!(
            "{what}: sample interval {} s must be positive",
            r.dt_s
        )));
    }
    let n = r.len();
    for (a, v) in &r.channels {
        if v.len() != n {
            return Err(ComfortError::BadSampling(format!(
                "{what}: axis {} has {} samples, others {n}",
                a.name(),
                v.len()
            )));
        }
        if let Some(k) = v.iter().position(|x| !x.is_finite()) {
            return Err(ComfortError::BadSampling(format!(
                "{what}: axis {} sample {} is not finite",
                a.name(),
                k + 1
            )));
        }
    }
    Ok(())
}

/// Evaluates `axes` of the seat record (module docs), and with `floor` the
/// SEAT and transmissibility of each. Errors: an axis not in a record, a
/// floor record of other sampling, a sample rate ≤ 200 Hz, a window shorter
/// than 16 samples, or no weighted motion.
pub fn evaluate(
    seat: &AccelRecord,
    axes: &[SeatAxis],
    floor: Option<&AccelRecord>,
    opts: &RecordOptions,
) -> Result<RecordEvaluation, ComfortError> {
    check_record(seat, "seat record")?;
    if axes.is_empty() {
        return Err(ComfortError::BadParameter(
            "no seat axis to evaluate".into(),
        ));
    }
    if !(opts.tau_s.is_finite() && opts.tau_s > 0.0) {
        return Err(ComfortError::BadParameter(format!(
            "running r.m.s. time constant {} s must be positive",
            opts.tau_s
        )));
    }
    if !(opts.settle_s.is_finite() && opts.settle_s >= 0.0) {
        return Err(ComfortError::BadParameter(format!(
            "settling time {} s must be ≥ 0",
            opts.settle_s
        )));
    }
    let dt = seat.dt_s;
    // Compared in floating point first: a huge settling time would overflow
    // the sample index.
    let k0_f = (opts.settle_s / dt).round();
    if k0_f.is_nan() || k0_f + 16.0 > seat.len() as f64 {
        return Err(ComfortError::BadSampling(format!(
            "record of {:.3} s leaves fewer than 16 samples after the {} s settling time",
            seat.len() as f64 * dt,
            opts.settle_s
        )));
    }
    let k0 = k0_f as usize;
    if let Some(f) = floor {
        check_record(f, "floor record")?;
        if (f.dt_s - dt).abs() > 1e-6 * dt || f.len() != seat.len() {
            return Err(ComfortError::BadSampling(format!(
                "floor record ({} samples every {} s) must match the seat record ({} samples every {} s)",
                f.len(),
                f.dt_s,
                seat.len(),
                dt
            )));
        }
    }
    let t_window = (seat.len() - k0) as f64 * dt;
    let mut out_axes = Vec::new();
    let mut curves = RecordCurves::default();
    let mut floor_out = floor.map(|_| Vec::new());
    for &axis in axes {
        let x = seat.channel(axis).ok_or_else(|| {
            ComfortError::BadParameter(format!(
                "the seat record has no {} column for axis {}",
                axis.column(),
                axis.name()
            ))
        })?;
        let aw_all = weighted(axis, x, dt)?;
        let aw = &aw_all[k0..];
        let a = rms(aw);
        if a.is_nan() || a <= 0.0 {
            return Err(ComfortError::BadSampling(format!(
                "axis {}: no weighted motion in the analysis window",
                axis.name()
            )));
        }
        let lin = running_rms_linear(aw, dt, opts.tau_s);
        let exp = running_rms_exponential(aw, dt, opts.tau_s);
        let mtvv_l = lin.iter().cloned().fold(0.0, f64::max);
        let mtvv_e = exp.iter().cloned().fold(0.0, f64::max);
        let vdv = vdv_ms175(aw, dt);
        let crest = crest_factor(aw);
        let mtvv_ratio = mtvv_l / a;
        let vdv_ratio = vdv / (a * t_window.powf(0.25));
        out_axes.push(AxisEvaluation {
            axis,
            weighting: axis.weighting().name().to_string(),
            k_health: axis.k_health(),
            k_comfort: axis.k_comfort(),
            unweighted_rms_ms2: rms(&x[k0..]),
            weighted_rms_ms2: a,
            health_ms2: axis.k_health() * a,
            comfort_ms2: axis.k_comfort() * a,
            mtvv_linear_ms2: mtvv_l,
            mtvv_exponential_ms2: mtvv_e,
            vdv_ms175: vdv,
            crest_factor: crest,
            peak_weighted_ms2: aw.iter().fold(0.0f64, |m, v| m.max(v.abs())),
            mtvv_ratio,
            vdv_ratio,
            basic_method_sufficient: crest <= 9.0 && mtvv_ratio <= 1.5 && vdv_ratio <= 1.75,
        });
        if let (Some(f), Some(list)) = (floor, floor_out.as_mut()) {
            let xf = f.channel(axis).ok_or_else(|| {
                ComfortError::BadParameter(format!(
                    "the floor record has no {} column for axis {}",
                    axis.column(),
                    axis.name()
                ))
            })?;
            let fw = weighted(axis, xf, dt)?;
            let af = rms(&fw[k0..]);
            if af.is_nan() || af <= 0.0 {
                return Err(ComfortError::BadSampling(format!(
                    "floor axis {}: no weighted motion in the analysis window",
                    axis.name()
                )));
            }
            let seg = ((opts.welch_segment_s / dt).round() as usize).max(16);
            let w = welch(&xf[k0..], Some(&x[k0..]), dt, seg);
            let transmissibility = (1..w.f_hz.len())
                .filter(|&k| w.f_hz[k] >= opts.band_hz.0 && w.f_hz[k] <= opts.band_hz.1)
                .filter(|&k| w.pxx[k] > 0.0)
                .map(|k| {
                    let h = w.h1[k];
                    let coh = if w.pyy[k] > 0.0 {
                        (h.norm_sqr() * w.pxx[k] / w.pyy[k]).min(1.0)
                    } else {
                        0.0
                    };
                    TransmissibilityPoint {
                        f_hz: w.f_hz[k],
                        modulus: h.norm(),
                        phase_deg: h.arg().to_degrees(),
                        coherence: coh,
                    }
                })
                .collect();
            list.push(FloorComparison {
                axis,
                floor_weighted_rms_ms2: af,
                seat_weighted_rms_ms2: a,
                seat_percent: 100.0 * a / af,
                transmissibility,
            });
        }
        curves.weighted_ms2.push(aw.to_vec());
        curves.running_linear_ms2.push(lin);
        curves.running_exponential_ms2.push(exp);
    }
    let vs =
        |f: fn(&AxisEvaluation) -> f64| out_axes.iter().map(|a| f(a).powi(2)).sum::<f64>().sqrt();
    Ok(RecordEvaluation {
        sample_rate_hz: 1.0 / dt,
        duration_s: t_window,
        settle_s: k0 as f64 * dt,
        tau_s: opts.tau_s,
        vector_sum_health_ms2: vs(|a| a.health_ms2),
        vector_sum_comfort_ms2: vs(|a| a.comfort_ms2),
        basic_method_sufficient: out_axes.iter().all(|a| a.basic_method_sufficient),
        axes: out_axes,
        floor: floor_out,
        curves,
        dt_s: dt,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn running_rms_of_a_constant_by_hand() {
        let x = vec![2.0; 3000];
        let dt = 1e-3;
        let lin = running_rms_linear(&x, dt, 1.0);
        assert!((lin[499] - 2.0 * 0.5f64.sqrt()).abs() < 1e-12); // half a window filled
        assert!((lin[2999] - 2.0).abs() < 1e-12);
        let e = running_rms_exponential(&x, dt, 1.0);
        // y(t) = 4(1 − e^{−t/τ}) at t = 3 s.
        assert!((e[2999] - (4.0 * (1.0 - (-3.0f64).exp())).sqrt()).abs() < 1e-9);
    }

    #[test]
    fn axis_names_and_factors() {
        assert_eq!(SeatAxis::parse("Z").unwrap(), SeatAxis::Z);
        assert!(SeatAxis::parse("w").is_err());
        assert_eq!((SeatAxis::X.k_health(), SeatAxis::Z.k_health()), (1.4, 1.0));
        assert_eq!(SeatAxis::Y.weighting(), Weighting::Wd);
        let _ = PI;
    }

    /// A settling time far beyond the record (1e18 s) is refused with an
    /// error, not a sample-index overflow.
    #[test]
    fn huge_settling_time_is_an_error_not_a_panic() {
        let seat = AccelRecord {
            dt_s: 1e-3,
            channels: vec![(
                SeatAxis::Z,
                (0..2000).map(|k| (k as f64 * 0.03).sin()).collect(),
            )],
        };
        for settle_s in [1e18, 1.99, f64::MAX] {
            let opts = RecordOptions {
                settle_s,
                ..Default::default()
            };
            let e = evaluate(&seat, &[SeatAxis::Z], None, &opts)
                .unwrap_err()
                .to_string();
            assert!(e.contains("fewer than 16 samples"), "{settle_s}: {e}");
        }
        let opts = RecordOptions {
            settle_s: 1.984,
            ..Default::default()
        };
        assert!(evaluate(&seat, &[SeatAxis::Z], None, &opts).is_ok());
    }
}
