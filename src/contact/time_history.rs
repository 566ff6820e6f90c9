//! The sampled-input driver: integrate docs/model.md §2.3 from static equilibrium
//! under a measured seat acceleration.
//!
//! The seat acceleration is linear between samples `ẍ_s(k dt)`; seat and body
//! start at rest (`x_s = ẋ_s = 0` at `t = 0`, body at static equilibrium).
//! The equations are integrated seat-relative ([`super::integrator`]), which
//! needs only `ẍ_s(t)`: the seat's displacement and velocity are the exact
//! double and single integrals of that piecewise-linear acceleration from
//! rest, and enter only through the relative coordinates. Each sample
//! interval is cut into `⌈dt/max_step⌉` equal substeps.

use super::dynamics_error::DynamicsError;
use super::integrator::{static_positions, SampledInput, Stepper, BOTTOMING_RATIO};
use super::statics::StaticSolution;
use super::system::ContactSystem;
use serde::{Deserialize, Serialize};

/// Options of a sampled-input run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct TimeHistoryOptions {
    /// Largest integration step \[s\]; each sample interval is split into
    /// `⌈dt/max_step_s⌉` substeps. Default 1 ms (≥ 12 steps per period at the
    /// 80 Hz top of the ISO 2631-1 band).
    pub max_step_s: f64,
}

impl Default for TimeHistoryOptions {
    fn default() -> Self {
        TimeHistoryOptions { max_step_s: 1e-3 }
    }
}

/// Result of a run driven by a sampled seat acceleration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TimeHistoryResult {
    /// Sample interval \[s\].
    pub dt_s: f64,
    /// Pelvis (M_Is2) absolute acceleration at each sample \[m/s²\] (the seat-surface acceleration).
    pub pelvis_accel_ms2: Vec<f64>,
    /// Total contact force at each sample \[N\].
    pub total_force_n: Vec<f64>,
    /// Whether any tissue column reached compression ratio 0.95.
    pub tissue_bottoming_out: bool,
}

/// Integrates from static equilibrium driven by `accel_ms2` \[m/s²\] sampled
/// every `dt_s` \[s\], and records per sample the absolute pelvis acceleration
/// `ẍ2` \[m/s²\] and the total contact force `Σ F_T,i` \[N\].
pub fn run_time_history(
    sys: &ContactSystem,
    st: &StaticSolution,
    accel_ms2: &[f64],
    dt_s: f64,
    opts: &TimeHistoryOptions,
) -> Result<TimeHistoryResult, DynamicsError> {
    let bad = |m: String| Err(DynamicsError::InvalidInput(m));
    if !(dt_s.is_finite() && dt_s > 0.0) {
        return bad(format!(
            "sample interval dt_s = {dt_s} must be positive and finite"
        ));
    }
    if accel_ms2.is_empty() {
        return bad("no acceleration samples".into());
    }
    if let Some(k) = accel_ms2.iter().position(|a| !a.is_finite()) {
        return bad(format!("acceleration sample {k} is {}", accel_ms2[k]));
    }
    if !(opts.max_step_s.is_finite() && opts.max_step_s > 0.0) {
        return bad(format!(
            "max_step_s = {} must be positive and finite",
            opts.max_step_s
        ));
    }
    let sub = (dt_s / opts.max_step_s).ceil().max(1.0);
    if sub > 1e6 {
        return bad(format!(
            "dt_s / max_step_s = {sub:.0} substeps per sample is too many"
        ));
    }
    let sub = sub as usize;
    let input = SampledInput {
        samples_ms2: accel_ms2,
        dt_s,
    };
    let mut stepper = Stepper::new(sys);
    let y = static_positions(sys, st, &stepper);
    let v = vec![0.0; y.len()];
    let mut cur = stepper.snapshot(0.0, &y, &v, &input);
    let n = accel_ms2.len();
    let mut pelvis = Vec::with_capacity(n);
    let mut total = Vec::with_capacity(n);
    pelvis.push(cur.pelvis_accel_ms2());
    total.push(cur.total_force_n());
    let mut max_ratio = cur.max_tissue_ratio;
    for k in 1..n {
        for j in 0..sub {
            let t_end = dt_s * ((k - 1) as f64 + (j + 1) as f64 / sub as f64);
            stepper
                .advance(&mut cur, t_end, &input, &mut |_, sg, s1| {
                    max_ratio = max_ratio.max(sg.max_tissue_ratio).max(s1.max_tissue_ratio)
                })
                .map_err(|failure| DynamicsError::SampledIntegration { failure })?;
        }
        pelvis.push(cur.pelvis_accel_ms2());
        total.push(cur.total_force_n());
    }
    for (what, v) in [
        ("pelvis acceleration", &pelvis),
        ("total contact force", &total),
    ] {
        if let Some(k) = v.iter().position(|x| !x.is_finite()) {
            return Err(DynamicsError::NonFinite {
                f_hz: None,
                detail: format!("{what} at sample {k} is {}", v[k]),
            });
        }
    }
    Ok(TimeHistoryResult {
        dt_s,
        pelvis_accel_ms2: pelvis,
        total_force_n: total,
        tissue_bottoming_out: max_ratio >= BOTTOMING_RATIO,
    })
}
