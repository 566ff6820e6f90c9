//! The comfort inputs: user PSD and measured time-history CSV files.
//! Lines starting with `#` are comments; the first other line is a header.
//!
//! ```text
//! # PSD file                        # time-history file
//! f_hz,psd_m2s4_per_hz              t_s,accel_ms2
//! 0.5,0.01                          0.0000,0.012
//! 1.0,0.20                          0.0025,-0.031
//! ```
//!
//! Units are fixed by the columns' order (Hz and (m/s²)²/Hz; s and m/s²).
//! Every value is checked against its range in [`crate::io::limits`]:
//! frequencies in [`PSD_FREQUENCY_HZ`], strictly increasing, at most
//! [`MAX_GRID_POINTS`] rows; PSD values in [`PSD_M2S4_PER_HZ`]; times in
//! [`RECORD_TIME_S`], uniformly spaced by an interval in
//! [`RECORD_INTERVAL_S`]; accelerations in [`RECORD_ACCEL_MS2`].

use super::limits::{
    MAX_RECORD_SAMPLES, PSD_FREQUENCY_HZ, PSD_M2S4_PER_HZ, RECORD_ACCEL_MS2, RECORD_INTERVAL_S,
    RECORD_TIME_S,
};
use super::range::{Range, MAX_GRID_POINTS};
use super::{read_text, show_number, InputError};
use crate::comfort::spectra::{TabulatedPsd, TimeHistory};
use std::path::Path;

/// Relative tolerance on the sample spacing of a time history.
pub const SPACING_TOLERANCE: f64 = 1e-3;

/// Fewest samples of a measured record.
pub const MIN_RECORD_SAMPLES: usize = 16;

/// One data row: `(line, first value, second value)`.
type Row = (u64, f64, f64);

fn parse_err(file: &str, reason: impl Into<String>) -> InputError {
    InputError::Parse {
        file: file.to_string(),
        reason: reason.into(),
    }
}

/// Reads a two-column CSV of numbers, checking each column against its
/// range; returns the header names and the rows (at most `max_rows`).
fn read_two_columns(
    text: &str,
    file: &str,
    ranges: [&Range; 2],
    max_rows: usize,
) -> Result<(Vec<String>, Vec<Row>), InputError> {
    let mut rdr = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .flexible(true)
        .from_reader(text.as_bytes());
    let header: Vec<String> = rdr
        .headers()
        .map_err(|e| parse_err(file, format!("cannot read the header row: {e}")))?
        .iter()
        .map(String::from)
        .collect();
    if header.len() != 2 || header.iter().any(|h| h.is_empty()) {
        return Err(parse_err(
            file,
            format!(
                "header: needs exactly two named columns, found {:?}",
                header
            ),
        ));
    }
    let mut rows = Vec::new();
    for rec in rdr.records() {
        let rec = rec.map_err(|e| {
            let line = e
                .position()
                .map(|p| format!("line {}: ", p.line()))
                .unwrap_or_default();
            parse_err(file, format!("{line}malformed CSV: {e}"))
        })?;
        let line = rec.position().map(|p| p.line()).unwrap_or(0);
        if rec.iter().all(|s| s.is_empty()) {
            continue;
        }
        if rows.len() >= max_rows {
            return Err(parse_err(
                file,
                format!("line {line}: more than {max_rows} data rows"),
            ));
        }
        if rec.len() != 2 {
            return Err(parse_err(
                file,
                format!(
                    "line {line}: needs exactly two values ({}, {}), found {}",
                    header[0],
                    header[1],
                    rec.len()
                ),
            ));
        }
        let mut v = [0.0; 2];
        for (j, slot) in v.iter_mut().enumerate() {
            let s = &rec[j];
            let x = s.parse::<f64>().map_err(|_| {
                parse_err(
                    file,
                    format!("line {line}, column '{}': '{s}' is not a number", header[j]),
                )
            })?;
            *slot = ranges[j].check(file, &format!("line {line}, {}", header[j]), x)?;
        }
        rows.push((line, v[0], v[1]));
    }
    Ok((header, rows))
}

/// Parses a user PSD (`f_hz, psd_m2s4_per_hz`) from CSV `text`; `file` names it in errors.
pub fn parse_psd(text: &str, file: &str) -> Result<TabulatedPsd, InputError> {
    let (h, rows) = read_two_columns(
        text,
        file,
        [&PSD_FREQUENCY_HZ, &PSD_M2S4_PER_HZ],
        MAX_GRID_POINTS,
    )?;
    if rows.len() < 2 {
        return Err(parse_err(
            file,
            format!("needs at least 2 data rows, found {}", rows.len()),
        ));
    }
    for w in rows.windows(2) {
        if w[1].1 <= w[0].1 {
            return Err(InputError::Value {
                file: file.into(),
                field: format!("line {}, {}", w[1].0, h[0]),
                value: w[1].1,
                reason: format!(
                    "does not increase (previous {} Hz); frequencies must increase strictly",
                    show_number(w[0].1)
                ),
                hint: String::new(),
            });
        }
    }
    TabulatedPsd::new(
        rows.iter().map(|r| r.1).collect(),
        rows.iter().map(|r| r.2).collect(),
    )
    .map_err(|e| parse_err(file, e.to_string()))
}

/// Parses a measured floor acceleration record (`t_s, accel_ms2`),
/// uniformly sampled, from CSV `text`; `file` names it in errors.
pub fn parse_time_history(text: &str, file: &str) -> Result<TimeHistory, InputError> {
    let (h, rows) = read_two_columns(
        text,
        file,
        [&RECORD_TIME_S, &RECORD_ACCEL_MS2],
        MAX_RECORD_SAMPLES,
    )?;
    if rows.len() < MIN_RECORD_SAMPLES {
        return Err(parse_err(
            file,
            format!(
                "needs at least {MIN_RECORD_SAMPLES} samples, found {}",
                rows.len()
            ),
        ));
    }
    let n = rows.len();
    let dt = (rows[n - 1].1 - rows[0].1) / (n - 1) as f64;
    if dt.is_nan() || dt <= 0.0 {
        return Err(InputError::Value {
            file: file.into(),
            field: format!("line {}, {}", rows[n - 1].0, h[0]),
            value: rows[n - 1].1,
            reason: format!(
                "times must increase (first sample at {} s)",
                show_number(rows[0].1)
            ),
            hint: String::new(),
        });
    }
    for (k, w) in rows.windows(2).enumerate() {
        let step = w[1].1 - w[0].1;
        if (step - dt).abs() > SPACING_TOLERANCE * dt {
            return Err(InputError::Value {
                file: file.into(),
                field: format!("line {}, {}", w[1].0, h[0]),
                value: w[1].1,
                reason: format!(
                    "step {} s from the previous sample differs from the mean spacing {} s (samples must be uniform; sample {})",
                    show_number(step),
                    show_number(dt),
                    k + 2
                ),
                hint: String::new(),
            });
        }
    }
    RECORD_INTERVAL_S.check(file, &format!("{} (sample interval)", h[0]), dt)?;
    TimeHistory::new(dt, rows.iter().map(|r| r.2).collect())
        .map_err(|e| parse_err(file, e.to_string()))
}

/// Reads a user PSD file (`f_hz, psd_m2s4_per_hz`).
pub fn load_psd(path: &Path) -> Result<TabulatedPsd, InputError> {
    parse_psd(&read_text(path)?, &path.display().to_string())
}

/// Reads a measured floor acceleration file (`t_s, accel_ms2`), uniformly sampled.
pub fn load_time_history(path: &Path) -> Result<TimeHistory, InputError> {
    parse_time_history(&read_text(path)?, &path.display().to_string())
}

/// Writes a time history as `t_s,accel_ms2` CSV text that [`parse_time_history`] reads back.
pub fn time_history_csv(th: &TimeHistory) -> String {
    let mut s = String::from("t_s,accel_ms2\n");
    for (k, a) in th.accel_ms2.iter().enumerate() {
        s.push_str(&format!("{},{}\n", k as f64 * th.dt_s, a));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn psd_reads_and_checks_ranges() {
        let p = parse_psd("# c\nf_hz,psd_m2s4_per_hz\n0.5,0.01\n1.0,0.2\n", "p.csv").unwrap();
        assert_eq!(
            (p.f_hz.clone(), p.psd_m2s4_per_hz.clone()),
            (vec![0.5, 1.0], vec![0.01, 0.2])
        );
        for (text, parts) in [
            (
                "f_hz,psd_m2s4_per_hz\n1,0.1\n2,1e300\n",
                &[
                    "p.csv",
                    "'line 3, psd_m2s4_per_hz'",
                    "value 1e300",
                    "0 ≤ x ≤ 10000",
                ][..],
            ),
            (
                "f_hz,psd\n1,0.1\n2,abc\n",
                &["line 3", "'psd'", "'abc' is not a number"],
            ),
            (
                "f_hz,psd\n1,0.1\n3,0.2\n2,0.1\n",
                &["'line 4, f_hz'", "does not increase"],
            ),
            (
                "f_hz,psd\n1,0.1\n2,-0.2\n",
                &["'line 3, psd'", "value -0.2"],
            ),
            ("f_hz,psd\n1,0.1\n", &["at least 2"]),
            (
                "f_hz,psd\n1,0.1\n2,0.2,7\n",
                &["p.csv", "line 3", "exactly two values (f_hz, psd), found 3"],
            ),
            (
                "f_hz,psd,extra\n1,0.1,1\n2,0.2,1\n",
                &["exactly two named columns"],
            ),
            ("f_hz\n1\n", &["two named columns"]),
        ] {
            let e = parse_psd(text, "p.csv").unwrap_err().to_string();
            for p in parts {
                assert!(e.contains(p), "{p}: {e}");
            }
        }
    }

    #[test]
    fn time_history_round_trips_and_checks_sampling() {
        let th =
            TimeHistory::new(0.0025, (0..32).map(|k| (k as f64 * 0.3).sin()).collect()).unwrap();
        let back = parse_time_history(&time_history_csv(&th), "t.csv").unwrap();
        assert!((back.dt_s - 0.0025).abs() < 1e-12);
        assert_eq!(back.accel_ms2.len(), 32);
        let slow: String = std::iter::once("t_s,accel_ms2\n".to_string())
            .chain((0..40).map(|k| format!("{},0\n", k as f64 * 0.01)))
            .collect();
        let e = parse_time_history(&slow, "t.csv").unwrap_err().to_string();
        assert!(
            e.contains("t.csv") && e.contains("sample interval") && e.contains("200 Hz"),
            "{e}"
        );
        let big: String = std::iter::once("t_s,accel_ms2\n".to_string())
            .chain(
                (0..40)
                    .map(|k| format!("{},{}\n", k as f64 * 0.0025, if k == 7 { 1e9 } else { 0.0 })),
            )
            .collect();
        let e = parse_time_history(&big, "t.csv").unwrap_err().to_string();
        assert!(
            e.contains("'line 9, accel_ms2'") && e.contains("value 1e9"),
            "{e}"
        );
    }
}
