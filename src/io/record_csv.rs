//! Measured acceleration records for `cushion vibration`.
//!
//! ```text
//! t_s,ax_ms2,ay_ms2,az_ms2        (any non-empty subset of the three axes)
//! 0.000,0.01,-0.02,0.12
//! 0.001,0.02,-0.01,0.09
//! ```
//!
//! Samples must be uniformly spaced (each step within 0.1 % of the mean
//! step), at least 16 and at most [`MAX_RECORD_SAMPLES`]; the sample rate
//! must exceed 200 Hz for the digital weighting filters (checked by the
//! evaluation). Times lie in [`RECORD_TIME_S`] and accelerations in
//! [`RECORD_ACCEL_MS2`] (±1000 m/s²), the ranges of the time history of
//! `cushion comfort --time-history` ([`super::comfort_csv`]).

use super::limits::{MAX_RECORD_SAMPLES, RECORD_ACCEL_MS2, RECORD_TIME_S};
use super::numeric_csv::{parse_numeric_csv, NumericTable};
use super::{field_err, InputError};
use crate::comfort::record::{AccelRecord, SeatAxis};

/// Relative tolerance on each sample step.
pub const SPACING_TOLERANCE: f64 = 1e-3;

/// Parses a record (module docs); `file` names it in errors.
pub fn parse_record_csv(text: &str, file: &str) -> Result<AccelRecord, InputError> {
    let t = parse_numeric_csv(text, file)?;
    record_from_table(&t)
}

fn record_from_table(t: &NumericTable) -> Result<AccelRecord, InputError> {
    let file = &t.file;
    let jt = t.column("t_s").ok_or_else(|| {
        field_err(
            file,
            "t_s",
            format!("missing time column (header: {})", t.header.join(",")),
        )
    })?;
    for h in &t.header {
        if h != "t_s" && !SeatAxis::ALL.iter().any(|a| a.column() == h) {
            return Err(field_err(
                file,
                h,
                "unknown column (expected t_s, ax_ms2, ay_ms2, az_ms2)",
            ));
        }
    }
    let mut channels = Vec::new();
    for axis in SeatAxis::ALL {
        if let Some(j) = t.column(axis.column()) {
            channels.push((axis, t.values(j)));
        }
    }
    if channels.is_empty() {
        return Err(field_err(
            file,
            "header",
            format!(
                "no acceleration column: expected any of ax_ms2, ay_ms2, az_ms2 (header: {})",
                t.header.join(",")
            ),
        ));
    }
    // The same range checks, with the same field names, as the time
    // history of `comfort --time-history` (io::comfort_csv).
    for (i, (line, row)) in t.rows.iter().enumerate() {
        RECORD_TIME_S.check(file, &format!("line {line}, t_s"), row[jt])?;
        for (axis, _) in &channels {
            let j = t.column(axis.column()).expect("column found above");
            RECORD_ACCEL_MS2.check(file, &format!("line {line}, {}", axis.column()), row[j])?;
        }
        if i >= MAX_RECORD_SAMPLES {
            return Err(field_err(
                file,
                "t_s",
                format!("line {line}: more than {MAX_RECORD_SAMPLES} samples"),
            ));
        }
    }
    let times = t.values(jt);
    let n = times.len();
    if n < 16 {
        return Err(field_err(
            file,
            "t_s",
            format!("{n} samples; at least 16 are needed"),
        ));
    }
    let dt = (times[n - 1] - times[0]) / (n - 1) as f64;
    if dt.is_nan() || dt <= 0.0 {
        return Err(field_err(file, "t_s", "times must increase"));
    }
    for k in 1..n {
        let step = times[k] - times[k - 1];
        if (step - dt).abs() > SPACING_TOLERANCE * dt {
            return Err(t.row_error(
                k,
                "t_s",
                format!("value {}: step {step} s differs from the mean step {dt} s (samples must be uniformly spaced)", times[k]),
            ));
        }
    }
    Ok(AccelRecord { dt_s: dt, channels })
}

/// Reads a record file.
pub fn load_record_csv(path: &std::path::Path) -> Result<AccelRecord, InputError> {
    parse_record_csv(&super::read_text(path)?, &path.display().to_string())
}

/// Writes a record as CSV text (`t_s` and its axes), e.g. for synthetic test data.
pub fn record_csv(r: &AccelRecord) -> String {
    let mut s = String::from("t_s");
    for (a, _) in &r.channels {
        s.push(',');
        s.push_str(a.column());
    }
    s.push('\n');
    for k in 0..r.len() {
        s.push_str(&format!("{}", k as f64 * r.dt_s));
        for (_, v) in &r.channels {
            s.push_str(&format!(",{}", v[k]));
        }
        s.push('\n');
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn text(n: usize, dt: f64) -> String {
        let mut s = String::from("t_s,az_ms2\n");
        for k in 0..n {
            s.push_str(&format!("{},{}\n", k as f64 * dt, (k as f64).sin()));
        }
        s
    }

    #[test]
    fn reads_and_round_trips() {
        let r = parse_record_csv(&text(40, 0.002), "r.csv").unwrap();
        assert_eq!(r.channels.len(), 1);
        assert!((r.dt_s - 0.002).abs() < 1e-12);
        let back = parse_record_csv(&record_csv(&r), "r2.csv").unwrap();
        assert_eq!(back.channels[0].1.len(), 40);
    }

    #[test]
    fn errors_name_file_field_and_line() {
        let e = parse_record_csv(&text(10, 0.002), "r.csv")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("r.csv") && e.contains("'t_s'") && e.contains("16"),
            "{e}"
        );
        let mut s = text(40, 0.002);
        s = s.replace("\n0.01,", "\n0.0105,");
        let e = parse_record_csv(&s, "r.csv").unwrap_err().to_string();
        assert!(e.contains("line") && e.contains("uniformly"), "{e}");
        // Out of ±1000 m/s²: refused as `comfort --time-history` refuses it.
        let s: String = std::iter::once("t_s,az_ms2\n".to_string())
            .chain((0..40).map(|k| {
                format!(
                    "{},{}\n",
                    k as f64 * 0.002,
                    if k == 5 { -9.2e18 } else { 0.1 }
                )
            }))
            .collect();
        let e = parse_record_csv(&s, "r.csv").unwrap_err().to_string();
        assert!(
            e.contains("r.csv")
                && e.contains("'line 7, az_ms2'")
                && e.contains("value -9.2e18")
                && e.contains("1000 m/s²"),
            "{e}"
        );
        let th = format!(
            "t_s,accel_ms2\n{}",
            (0..40)
                .map(|k| format!(
                    "{},{}\n",
                    k as f64 * 0.002,
                    if k == 5 { -9.2e18 } else { 0.1 }
                ))
                .collect::<String>()
        );
        let e2 = crate::io::comfort_csv::parse_time_history(&th, "r.csv")
            .unwrap_err()
            .to_string();
        assert!(
            e2.contains("'line 7, accel_ms2'") && e2.contains("value -9.2e18"),
            "{e2}"
        );
        let e = parse_record_csv("t_s\n0\n", "r.csv")
            .unwrap_err()
            .to_string();
        assert!(e.contains("no acceleration column"), "{e}");
    }
}
