//! Pressure-mat recordings (docs/pressure-mat.md §1): a Tekscan ASCII
//! export ([`tekscan`]) or a CSV grid, wide or long ([`grid_csv`]), read
//! into a [`Recording`] of pressures in kPa.
//!
//! Every sensel value is checked: a value that is not a number, negative or
//! beyond [`RECORDED_PRESSURE_KPA`] is an [`InputError`] naming the file,
//! the frame, the row and the column (1-based, as the file prints them),
//! the value and the reason.

pub mod grid_csv;
pub mod tekscan;

use super::limits::RECORDED_PRESSURE_KPA;
use super::{read_text, InputError};
use crate::pressure::recording::{PressureUnit, Recording};
use grid_csv::GridMeta;
use std::path::{Path, PathBuf};

/// A recording and the warnings its reading raised (printed by the caller).
#[derive(Debug, Clone, PartialEq)]
pub struct ReadRecording {
    /// The recording.
    pub recording: Recording,
    /// Things worth knowing that do not stop the reading (with their numbers).
    pub warnings: Vec<String>,
}

/// The sidecar of a CSV grid: `RECORDING.toml` beside `RECORDING.csv`.
pub fn sidecar(path: &Path) -> PathBuf {
    path.with_extension("toml")
}

/// Reads the recording at `path`: Tekscan ASCII when it has a `ROWS`
/// header, else a CSV grid whose spacing and unit are `meta` when given,
/// else its sidecar's ([`sidecar`]). A CSV grid with neither is an error
/// naming the file and the sidecar it looked for.
pub fn load_recording(path: &Path, meta: Option<&GridMeta>) -> Result<ReadRecording, InputError> {
    let text = read_text(path)?;
    let file = path.display().to_string();
    if is_tekscan(&text) {
        return tekscan::parse_tekscan(&text, &file);
    }
    let side = sidecar(path);
    let meta = match meta {
        Some(m) => *m,
        None if side.is_file() => {
            grid_csv::parse_grid_meta(&read_text(&side)?, &side.display().to_string())?
        }
        None => {
            return Err(InputError::Field {
                file,
                field: "unit".into(),
                reason: format!(
                    "a CSV grid needs its unit and sensel spacing: give them with the reading's options (pressure-map --unit and --spacing-mm), or write them into {}",
                    side.display()
                ),
            })
        }
    };
    grid_csv::parse_grid_csv(&text, &file, &meta)
}

/// Whether `text` is a Tekscan ASCII export: a `ROWS` line before any data.
pub fn is_tekscan(text: &str) -> bool {
    text.lines()
        .map(|l| l.split_whitespace().next().unwrap_or(""))
        .take_while(|k| !k.eq_ignore_ascii_case("frame"))
        .any(|k| k.eq_ignore_ascii_case("ROWS"))
}

/// The field path of a sensel: `frame F, row R, column C` (as the file numbers them).
fn sensel(frame: i64, row: usize, column: usize) -> String {
    format!("frame {frame}, row {row}, column {column}")
}

/// A sensel's text `raw` in `unit`, as kPa, or an error naming its place.
fn sensel_kpa(
    file: &str,
    frame: i64,
    row: usize,
    column: usize,
    raw: &str,
    unit: PressureUnit,
) -> Result<f64, InputError> {
    let raw = raw.trim();
    let v: f64 = raw.parse().map_err(|_| InputError::Field {
        file: file.to_string(),
        field: sensel(frame, row, column),
        reason: format!("'{raw}' is not a number"),
    })?;
    if v < 0.0 {
        return Err(InputError::Field {
            file: file.to_string(),
            field: sensel(frame, row, column),
            reason: format!(
                "pressure {v} is negative: a mat reads contact pressure, never below 0"
            ),
        });
    }
    RECORDED_PRESSURE_KPA.check(file, &sensel(frame, row, column), v * unit.kpa())
}

/// A unit's name, or an error naming the field and the known units.
fn unit_of(file: &str, field: &str, name: &str) -> Result<PressureUnit, InputError> {
    PressureUnit::parse(name).ok_or_else(|| InputError::Field {
        file: file.to_string(),
        field: field.to_string(),
        reason: format!(
            "unknown pressure unit '{}': give one of {} (raw, uncalibrated readings cannot be used)",
            name.trim(),
            PressureUnit::NAMES
        ),
    })
}

/// Splits a data line into its fields, dropping trailing empty ones
/// (exports end rows with a comma).
fn fields(line: &str) -> Vec<&str> {
    let mut v: Vec<&str> = line.split(',').collect();
    while v.last().is_some_and(|s| s.trim().is_empty()) {
        v.pop();
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tekscan_header_is_told_from_a_csv_grid() {
        assert!(is_tekscan(
            "FRAME_RATE 10\r\nROWS 2\r\nCOLS 2\r\nFrame 1\r\n1,2\r\n"
        ));
        assert!(!is_tekscan("1,2\n3,4\n"));
        assert!(!is_tekscan("Frame 1\nROWS 2\n"));
        assert_eq!(fields("1, 2,,"), ["1", " 2"]);
    }
}
