//! Tekscan ASCII exports (`.asf`, `.csv` "ASCII movie" files).
//!
//! ```text
//! ROWS 4                      header: KEY value lines, any order;
//! COLS 3                      unknown keys are kept out of the way
//! ROW_SPACING 0.508 cm        spacing with its unit: mm, cm, m, in
//! COL_SPACING 0.508 cm
//! SENSEL_AREA 0.258064 cm2    checked against the spacings (a warning)
//! UNITS mmHg                  mmHg, kPa, psi, N/cm^2
//! SECONDS_PER_FRAME 0.5
//! START_FRAME 1
//! END_FRAME 2
//! Frame 1                     then per frame a `Frame N` line and ROWS
//! 0,0,0,                      lines of COLS comma-separated values
//! ...
//! ```
//!
//! CRLF line ends, blank lines, trailing commas and lines without a value
//! (`ASCII_DATA @@`, `@@`) are tolerated. `ROWS`, `COLS`, `ROW_SPACING`,
//! `COL_SPACING` and `UNITS` are required; a frame with another number of
//! rows or a row with another number of values than the header states is
//! an error naming the frame and the row.

use super::{fields, sensel_kpa, unit_of, ReadRecording};
use crate::io::limits::{SECONDS_PER_FRAME, SENSEL_SPACING_MM};
use crate::io::InputError;
use crate::pressure::recording::{Frame, Recording};
use std::collections::HashMap;

fn err(file: &str, field: &str, reason: impl Into<String>) -> InputError {
    InputError::Field {
        file: file.to_string(),
        field: field.to_string(),
        reason: reason.into(),
    }
}

/// A length with its unit (`0.508 cm`) in mm.
fn length_mm(file: &str, key: &str, value: &str) -> Result<f64, InputError> {
    let mut it = value.split_whitespace();
    let (num, unit) = (it.next().unwrap_or(""), it.next().unwrap_or(""));
    let v: f64 = num
        .parse()
        .map_err(|_| err(file, key, format!("'{value}' is not a length")))?;
    let scale = match unit.to_ascii_lowercase().as_str() {
        "mm" => 1.0,
        "cm" => 10.0,
        "m" => 1000.0,
        "in" | "inch" | "inches" => 25.4,
        "" => {
            return Err(err(
                file,
                key,
                format!("'{value}' has no unit: give mm, cm, m or in"),
            ))
        }
        u => {
            return Err(err(
                file,
                key,
                format!("unknown length unit '{u}': give mm, cm, m or in"),
            ))
        }
    };
    SENSEL_SPACING_MM.check(file, key, v * scale)
}

/// An area with its unit (`0.258064 cm2`, `cm^2`, `mm2`, `in2`) in mm².
fn area_mm2(file: &str, value: &str) -> Result<f64, InputError> {
    let mut it = value.split_whitespace();
    let (num, unit) = (it.next().unwrap_or(""), it.next().unwrap_or(""));
    let v: f64 = num
        .parse()
        .map_err(|_| err(file, "SENSEL_AREA", format!("'{value}' is not an area")))?;
    let scale = match unit.to_ascii_lowercase().replace(['^', '²'], "2").as_str() {
        "mm2" | "sq_mm" => 1.0,
        "cm2" | "sq_cm" => 100.0,
        "in2" | "sq_in" => 645.16,
        "m2" => 1e6,
        u => {
            return Err(err(
                file,
                "SENSEL_AREA",
                format!("unknown area unit '{u}': give mm2, cm2, in2 or m2"),
            ))
        }
    };
    let a = v * scale;
    if !(a.is_finite() && a > 0.0) {
        return Err(err(
            file,
            "SENSEL_AREA",
            format!("{value} must be positive"),
        ));
    }
    Ok(a)
}

/// A `Frame N` line's number, if `line` is one.
fn frame_number(line: &str) -> Option<Result<i64, ()>> {
    let mut it = line.split_whitespace();
    let head = it.next()?;
    if !head.eq_ignore_ascii_case("frame") {
        return None;
    }
    let n = it.next().unwrap_or("").trim_end_matches([',', ':']);
    Some(n.parse().map_err(|_| ()))
}

/// Parses a Tekscan ASCII export (see the module docs).
pub fn parse_tekscan(text: &str, file: &str) -> Result<ReadRecording, InputError> {
    let mut header: HashMap<String, String> = HashMap::new();
    let mut lines = text.lines().enumerate().peekable();
    while let Some((_, line)) = lines.peek() {
        let line = line.trim();
        if frame_number(line).is_some() {
            break;
        }
        lines.next();
        let mut it = line.splitn(2, char::is_whitespace);
        let key = it.next().unwrap_or("").to_ascii_uppercase();
        let value = it.next().unwrap_or("").trim();
        if !key.is_empty() && !value.is_empty() {
            header.entry(key).or_insert_with(|| value.to_string());
        }
    }
    let get = |k: &str| {
        header
            .get(k)
            .map(String::as_str)
            .ok_or_else(|| err(file, k, "missing from the header"))
    };
    let count = |k: &str| -> Result<usize, InputError> {
        let v = get(k)?;
        match v.parse::<usize>() {
            Ok(n) if (1..=1000).contains(&n) => Ok(n),
            _ => Err(err(file, k, format!("'{v}' is not a count of 1–1000"))),
        }
    };
    let rows = count("ROWS")?;
    let cols = count("COLS")?;
    let row_mm = length_mm(file, "ROW_SPACING", get("ROW_SPACING")?)?;
    let col_mm = length_mm(file, "COL_SPACING", get("COL_SPACING")?)?;
    let unit = unit_of(file, "UNITS", get("UNITS")?)?;
    let seconds_per_frame = match header.get("SECONDS_PER_FRAME") {
        None => None,
        Some(v) => {
            let s: f64 = v
                .parse()
                .map_err(|_| err(file, "SECONDS_PER_FRAME", format!("'{v}' is not a number")))?;
            Some(SECONDS_PER_FRAME.check(file, "SECONDS_PER_FRAME", s)?)
        }
    };
    let mut warnings = Vec::new();
    if let Some(a) = header.get("SENSEL_AREA") {
        let a = area_mm2(file, a)?;
        let pitch = row_mm * col_mm;
        if (a / pitch - 1.0).abs() > 0.02 {
            warnings.push(format!(
                "{file}: SENSEL_AREA {a} mm² differs from ROW_SPACING × COL_SPACING = {pitch} mm² by {:.1} %: the load is computed over the spacing's area",
                100.0 * (a / pitch - 1.0)
            ));
        }
    }
    let mut frames: Vec<Frame> = Vec::new();
    let mut current: Option<(i64, Vec<f64>, usize)> = None;
    let close =
        |cur: Option<(i64, Vec<f64>, usize)>, frames: &mut Vec<Frame>| -> Result<(), InputError> {
            if let Some((n, values, got)) = cur {
                if got != rows {
                    return Err(err(
                        file,
                        &format!("frame {n}"),
                        format!("has {got} rows of data; the header's ROWS is {rows}"),
                    ));
                }
                frames.push(Frame {
                    number: n,
                    pressures_kpa: values,
                });
            }
            Ok(())
        };
    for (lineno, line) in lines {
        let line = line.trim();
        if line.is_empty() || line.starts_with("@@") {
            continue;
        }
        if let Some(n) = frame_number(line) {
            let n = n.map_err(|_| {
                err(
                    file,
                    &format!("line {}", lineno + 1),
                    format!("'{line}' is not a frame header 'Frame N'"),
                )
            })?;
            close(current.take(), &mut frames)?;
            current = Some((n, Vec::with_capacity(rows * cols), 0));
            continue;
        }
        let Some((n, values, got)) = current.as_mut() else {
            continue;
        };
        let f = fields(line);
        if *got == rows {
            return Err(err(
                file,
                &format!("frame {n}"),
                format!(
                    "has more than {rows} rows of data (the header's ROWS) at line {}",
                    lineno + 1
                ),
            ));
        }
        if f.len() != cols {
            return Err(err(
                file,
                &format!("frame {n}, row {}", *got + 1),
                format!("has {} values; the header's COLS is {cols}", f.len()),
            ));
        }
        for (j, raw) in f.iter().enumerate() {
            values.push(sensel_kpa(file, *n, *got + 1, j + 1, raw, unit)?);
        }
        *got += 1;
    }
    close(current, &mut frames)?;
    if frames.is_empty() {
        return Err(err(
            file,
            "Frame",
            "the file has no 'Frame N' block of data",
        ));
    }
    Ok(ReadRecording {
        recording: Recording {
            name: file.to_string(),
            rows,
            columns: cols,
            row_spacing_m: row_mm * 1e-3,
            column_spacing_m: col_mm * 1e-3,
            seconds_per_frame,
            frames,
        },
        warnings,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const SMALL: &str = "ROWS 2\r\nCOLS 3\r\nROW_SPACING 0.5 cm\r\nCOL_SPACING 5 mm\r\nUNITS kPa\r\nFrame 1\r\n1,2,3,\r\n4,5,6,\r\n";

    #[test]
    fn the_smallest_export() {
        let r = parse_tekscan(SMALL, "a.asf").unwrap().recording;
        assert_eq!((r.rows, r.columns), (2, 3));
        assert!((r.row_spacing_m - 0.005).abs() < 1e-15);
        assert_eq!(r.frames[0].pressures_kpa, [1., 2., 3., 4., 5., 6.]);
        assert_eq!(r.seconds_per_frame, None);
    }

    /// Unknown keys (one that begins like a frame line), blank lines
    /// between frames, no trailing commas, a frame header with its time, `@@`.
    #[test]
    fn tolerated_variations() {
        let t = "FRAME_RATE 2\nROWS 1\nCOLS 2\nROW_SPACING 0.2 in\nCOL_SPACING 5.08 mm\nUNITS PSI\nSENSITIVITY Default\n\nFrame 7 (0.000 sec)\n1,2\n\n\nFrame 8\n0,1,\n@@\n";
        let r = parse_tekscan(t, "b.asf").unwrap().recording;
        assert_eq!(r.frames.len(), 2);
        assert_eq!((r.frames[0].number, r.frames[1].number), (7, 8));
        assert!((r.row_spacing_m - 0.00508).abs() < 1e-12);
        let psi = crate::pressure::recording::PressureUnit::Psi.kpa();
        assert!((r.frames[0].pressures_kpa[1] - 2.0 * psi).abs() < 1e-12);
        assert_eq!(r.frames[1].pressures_kpa[0], 0.0);
    }

    #[test]
    fn rows_and_columns_must_match_the_header() {
        let e = parse_tekscan(&SMALL.replace("4,5,6,", "4,5,"), "a.asf")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("frame 1, row 2") && e.contains("2 values"),
            "{e}"
        );
        let e = parse_tekscan(&SMALL.replace("4,5,6,\r\n", ""), "a.asf")
            .unwrap_err()
            .to_string();
        assert!(e.contains("frame 1") && e.contains("1 rows"), "{e}");
        let e = parse_tekscan(&SMALL.replace("UNITS kPa", "UNITS Raw"), "a.asf")
            .unwrap_err()
            .to_string();
        assert!(e.contains("UNITS") && e.contains("Raw"), "{e}");
        let e = parse_tekscan(&SMALL.replace("0.5 cm", "0.5"), "a.asf")
            .unwrap_err()
            .to_string();
        assert!(e.contains("ROW_SPACING") && e.contains("no unit"), "{e}");
    }
}
