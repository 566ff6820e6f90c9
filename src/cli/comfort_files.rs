//! Reading the comfort inputs: user PSD and measured time-history CSV files.
//! Lines starting with `#` are comments; the first other line is a header.
//!
//! ```text
//! # PSD file                        # time-history file
//! f_hz,psd_m2s4_per_hz              t_s,accel_ms2
//! 0.5,0.01                          0.0000,0.012
//! 1.0,0.20                          0.0025,-0.031
//! ```
//!
//! Units are fixed by the columns' order (Hz and (m/s²)²/Hz; s and m/s²);
//! samples must be uniformly spaced.

use crate::comfort::spectra::{TabulatedPsd, TimeHistory};
use anyhow::{bail, Context};
use std::path::Path;

/// Relative tolerance on the sample spacing of a time history.
pub const SPACING_TOLERANCE: f64 = 1e-3;

/// One data row: `(line, first value, second value)`.
type Row = (u64, f64, f64);

/// Reads a two-column CSV of numbers; returns the header names and the rows.
fn read_two_columns(path: &Path) -> anyhow::Result<(Vec<String>, Vec<Row>)> {
    let file = path.display().to_string();
    let mut rdr = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .flexible(true)
        .from_path(path)
        .with_context(|| format!("{file}: cannot read"))?;
    let header: Vec<String> = rdr.headers().with_context(|| format!("{file}: cannot read the header"))?.iter().map(String::from).collect();
    if header.len() < 2 {
        bail!("{file}: header: needs two columns, found {}", header.len());
    }
    let mut rows = Vec::new();
    for rec in rdr.records() {
        let rec = rec.with_context(|| format!("{file}: malformed CSV"))?;
        let line = rec.position().map(|p| p.line()).unwrap_or(0);
        if rec.iter().all(|s| s.is_empty()) {
            continue;
        }
        if rec.len() < 2 {
            bail!("{file}: line {line}: needs two values ({}, {}), found {}", header[0], header[1], rec.len());
        }
        let mut v = [0.0; 2];
        for (j, slot) in v.iter_mut().enumerate() {
            let s = &rec[j];
            *slot = s.parse::<f64>().map_err(|_| anyhow::anyhow!("{file}: line {line}: field '{}': '{s}' is not a number", header[j]))?;
            if !slot.is_finite() {
                bail!("{file}: line {line}: field '{}': {s} is not finite", header[j]);
            }
        }
        rows.push((line, v[0], v[1]));
    }
    Ok((header, rows))
}

/// Reads a user PSD file (`f_hz, psd_m2s4_per_hz`).
pub fn load_psd(path: &Path) -> anyhow::Result<TabulatedPsd> {
    let file = path.display().to_string();
    let (h, rows) = read_two_columns(path)?;
    for w in rows.windows(2) {
        if w[1].1 <= w[0].1 {
            bail!("{file}: line {}: field '{}': {} Hz does not increase (previous {} Hz)", w[1].0, h[0], w[1].1, w[0].1);
        }
    }
    for r in &rows {
        if r.1 < 0.0 {
            bail!("{file}: line {}: field '{}': {} Hz must not be negative", r.0, h[0], r.1);
        }
        if r.2 < 0.0 {
            bail!("{file}: line {}: field '{}': PSD {} must not be negative", r.0, h[1], r.2);
        }
    }
    TabulatedPsd::new(rows.iter().map(|r| r.1).collect(), rows.iter().map(|r| r.2).collect()).with_context(|| file.clone())
}

/// Reads a measured floor acceleration file (`t_s, accel_ms2`), uniformly sampled.
pub fn load_time_history(path: &Path) -> anyhow::Result<TimeHistory> {
    let file = path.display().to_string();
    let (h, rows) = read_two_columns(path)?;
    if rows.len() < 16 {
        bail!("{file}: needs at least 16 samples, found {}", rows.len());
    }
    let dt = (rows[rows.len() - 1].1 - rows[0].1) / (rows.len() - 1) as f64;
    if dt.is_nan() || dt <= 0.0 {
        bail!("{file}: field '{}': times must increase", h[0]);
    }
    for (k, w) in rows.windows(2).enumerate() {
        let step = w[1].1 - w[0].1;
        if (step - dt).abs() > SPACING_TOLERANCE * dt {
            bail!(
                "{file}: line {}: field '{}': step {step} s differs from the mean spacing {dt} s (samples must be uniform; sample {})",
                w[1].0,
                h[0],
                k + 2
            );
        }
    }
    TimeHistory::new(dt, rows.iter().map(|r| r.2).collect()).with_context(|| file.clone())
}

/// Writes a time history as `t_s,accel_ms2` CSV text.
pub fn time_history_csv(th: &TimeHistory) -> String {
    let mut s = String::from("t_s,accel_ms2\n");
    for (k, a) in th.accel_ms2.iter().enumerate() {
        s.push_str(&format!("{},{}\n", k as f64 * th.dt_s, a));
    }
    s
}
