//! Measured apparent-mass data from CSV: a header row naming the columns
//! `frequency_hz` (or `f_hz`, as `cushion apparent-mass --format csv` writes
//! it), `modulus_kg` and optionally `phase_deg` (other columns are ignored;
//! `#` starts a comment line). Frequencies lie in [`MEASURED_FREQUENCY_HZ`]
//! and increase strictly, moduli in [`MEASURED_MODULUS_KG`], phases in
//! [`MEASURED_PHASE_DEG`]; at most [`MAX_GRID_POINTS`] rows.

use super::limits::{MEASURED_FREQUENCY_HZ, MEASURED_MODULUS_KG, MEASURED_PHASE_DEG};
use super::range::{Range, MAX_GRID_POINTS};
use super::{read_text, show_number, InputError};
use crate::body::MeasuredData;
use std::path::Path;

fn parse_err(file: &str, reason: impl Into<String>) -> InputError {
    InputError::Parse {
        file: file.to_string(),
        reason: reason.into(),
    }
}

/// Parses measured data from CSV `text`; `file` names it in errors, which
/// give the line and column of the bad cell and the reason.
pub fn parse_measured_csv(text: &str, file: &str) -> Result<MeasuredData, InputError> {
    let expected = "expected a header row 'frequency_hz,modulus_kg[,phase_deg]'";
    let mut rdr = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    let headers = rdr
        .headers()
        .map_err(|e| parse_err(file, format!("cannot read the header row: {e}")))?
        .clone();
    if headers.iter().all(|h| h.is_empty()) {
        return Err(parse_err(file, format!("the file is empty: {expected}")));
    }
    let col = |name: &str| headers.iter().position(|h| h.eq_ignore_ascii_case(name));
    let fc = col("frequency_hz").or_else(|| col("f_hz")).ok_or_else(|| {
        parse_err(
            file,
            format!(
                "line 1: no column 'frequency_hz' in the header ({}); {expected}",
                headers.iter().collect::<Vec<_>>().join(",")
            ),
        )
    })?;
    let mc = col("modulus_kg").ok_or_else(|| {
        parse_err(
            file,
            format!(
                "line 1: no column 'modulus_kg' in the header ({}); {expected}",
                headers.iter().collect::<Vec<_>>().join(",")
            ),
        )
    })?;
    let pc = col("phase_deg");

    let mut f_hz = Vec::new();
    let mut modulus_kg = Vec::new();
    let mut phase_deg = pc.map(|_| Vec::new());
    for rec in rdr.records() {
        let rec = rec.map_err(|e| {
            let line = e
                .position()
                .map(|p| format!("line {}: ", p.line()))
                .unwrap_or_default();
            parse_err(file, format!("{line}{}", csv_reason(&e)))
        })?;
        let line = rec.position().map(|p| p.line()).unwrap_or(0);
        if f_hz.len() >= MAX_GRID_POINTS {
            return Err(parse_err(
                file,
                format!("line {line}: more than {MAX_GRID_POINTS} data rows"),
            ));
        }
        let cell = |c: usize, name: &str, range: &Range| -> Result<f64, InputError> {
            let s = rec.get(c).unwrap_or("");
            if s.is_empty() {
                return Err(parse_err(
                    file,
                    format!("line {line}, column '{name}': empty cell"),
                ));
            }
            let v: f64 = s.parse().map_err(|_| {
                parse_err(
                    file,
                    format!("line {line}, column '{name}': '{s}' is not a number"),
                )
            })?;
            range.check(file, &format!("line {line}, {name}"), v)
        };
        let f = cell(fc, "frequency_hz", &MEASURED_FREQUENCY_HZ)?;
        if let Some(&prev) = f_hz.last() {
            if f <= prev {
                return Err(InputError::Value {
                    file: file.into(),
                    field: format!("line {line}, frequency_hz"),
                    value: f,
                    reason: format!("does not increase (previous row {} Hz); frequencies must increase strictly", show_number(prev)),
                    hint: String::new(),
                });
            }
        }
        let m = cell(mc, "modulus_kg", &MEASURED_MODULUS_KG)?;
        if let (Some(c), Some(ph)) = (pc, phase_deg.as_mut()) {
            ph.push(cell(c, "phase_deg", &MEASURED_PHASE_DEG)?);
        }
        f_hz.push(f);
        modulus_kg.push(m);
    }
    if f_hz.is_empty() {
        return Err(parse_err(file, "no data rows after the header"));
    }
    MeasuredData::new(f_hz, modulus_kg, phase_deg).map_err(|e| parse_err(file, e.to_string()))
}

fn csv_reason(e: &csv::Error) -> String {
    match e.kind() {
        csv::ErrorKind::UnequalLengths {
            expected_len, len, ..
        } => format!("{len} cells, but the header has {expected_len}"),
        csv::ErrorKind::Utf8 { .. } => "not valid UTF-8".to_string(),
        _ => e.to_string(),
    }
}

/// Loads measured data from a CSV file.
pub fn load_measured_csv(path: &Path) -> Result<MeasuredData, InputError> {
    parse_measured_csv(&read_text(path)?, &path.display().to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_modulus_and_optional_phase() {
        let d = parse_measured_csv("frequency_hz,modulus_kg\n0.5,50\n1.0,52.5\n", "d.csv").unwrap();
        assert_eq!(d.f_hz, vec![0.5, 1.0]);
        assert_eq!(d.modulus_kg, vec![50.0, 52.5]);
        assert!(d.phase_deg.is_none());
        let am = parse_measured_csv("condition,axis,f_hz,modulus_kg,phase_deg,normalized\nreference,z,0.25,51.7,-0.01,1.0\nreference,z,0.5,52.1,-0.05,1.01\n", "am.csv").unwrap();
        assert_eq!(am.f_hz, vec![0.25, 0.5]);
        assert_eq!(am.modulus_kg, vec![51.7, 52.1]);
        let d = parse_measured_csv(
            "# comment\nfrequency_hz, modulus_kg, phase_deg\n0.5, 50, -1\n1.0, 52.5, -3\n",
            "d.csv",
        )
        .unwrap();
        assert_eq!(d.phase_deg, Some(vec![-1.0, -3.0]));
    }

    #[test]
    fn bad_files_name_line_column_reason() {
        for (text, needle) in [
            ("", "empty"),
            ("frequency_hz,modulus_kg\n", "no data rows"),
            ("freq,modulus_kg\n1,2\n", "no column 'frequency_hz'"),
            ("frequency_hz,modulus_kg\n1,2\n2,abc\n", "line 3, column 'modulus_kg': 'abc' is not a number"),
            ("frequency_hz,modulus_kg\n1,2\n2,NaN\n", "field 'line 3, modulus_kg': value NaN: not a finite"),
            ("frequency_hz,modulus_kg\n-1,2\n", "field 'line 2, frequency_hz': value -1: must not be negative; the allowed range is 0 ≤ x ≤ 1000 Hz"),
            ("frequency_hz,modulus_kg\n1,2\n1,3\n", "field 'line 3, frequency_hz': value 1: does not increase"),
            ("frequency_hz,modulus_kg\n1,-2\n", "value -2: must not be negative"),
            ("frequency_hz,modulus_kg\n1,1e300\n", "field 'line 2, modulus_kg': value 1e300"),
            ("frequency_hz,modulus_kg\n1,2,3\n", "line 2: 3 cells"),
            ("frequency_hz,modulus_kg,phase_deg\n1,2,\n", "line 2, column 'phase_deg': empty"),
        ] {
            let e = parse_measured_csv(text, "d.csv").unwrap_err().to_string();
            assert!(e.starts_with("d.csv:") && e.contains(needle), "{needle}: {e}");
        }
    }
}
