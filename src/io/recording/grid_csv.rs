//! Pressure maps as CSV: a wide grid or a long table, with the sensel
//! spacing and the unit given beside the file (flags, or a small TOML file).
//!
//! **Wide**: each line a row of the mat as printed, values separated by
//! commas (trailing commas tolerated); frames are separated by blank lines
//! or by `Frame N` lines (without either, the file is one frame numbered 1).
//!
//! **Long**: a header naming the columns `frame`, `row`, `column` and
//! `pressure` (any order, case ignored; other columns ignored), then one
//! line per sensel and frame, rows and columns counted from 1. The grid is
//! the largest row by the largest column; every sensel of every frame must
//! be given once.
//!
//! **Sidecar** (`RECORDING.toml` beside `RECORDING.csv`):
//!
//! ```toml
//! spacing_mm = 10          # or row_spacing_mm and column_spacing_mm
//! unit = "mmHg"            # mmHg, kPa, psi, N/cm^2
//! seconds_per_frame = 0.5  # optional
//! ```

use super::{fields, sensel_kpa, unit_of, ReadRecording};
use crate::io::limits::{SECONDS_PER_FRAME, SENSEL_SPACING_MM};
use crate::io::{parse_toml, InputError};
use crate::pressure::recording::{Frame, PressureUnit, Recording};
use serde::Deserialize;
use std::collections::BTreeMap;

/// What a CSV grid does not say itself: the spacing, the unit, the frame interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridMeta {
    /// Spacing between rows as printed \[mm\].
    pub row_spacing_mm: f64,
    /// Spacing between columns as printed \[mm\].
    pub column_spacing_mm: f64,
    /// The unit of the values.
    pub unit: PressureUnit,
    /// Time between frames \[s\], when known.
    pub seconds_per_frame: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMeta {
    #[serde(default)]
    spacing_mm: Option<f64>,
    #[serde(default)]
    row_spacing_mm: Option<f64>,
    #[serde(default)]
    column_spacing_mm: Option<f64>,
    unit: String,
    #[serde(default)]
    seconds_per_frame: Option<f64>,
}

fn err(file: &str, field: &str, reason: impl Into<String>) -> InputError {
    InputError::Field {
        file: file.to_string(),
        field: field.to_string(),
        reason: reason.into(),
    }
}

/// Checks and assembles a [`GridMeta`] from its parts (`file` names where
/// they came from: the sidecar or the command line).
pub fn grid_meta(
    file: &str,
    row_spacing_mm: Option<f64>,
    column_spacing_mm: Option<f64>,
    unit: &str,
    seconds_per_frame: Option<f64>,
) -> Result<GridMeta, InputError> {
    let (Some(r), Some(c)) = (row_spacing_mm, column_spacing_mm) else {
        return Err(err(
            file,
            "spacing_mm",
            "missing: give the sensel spacing (spacing_mm, or row_spacing_mm and column_spacing_mm)",
        ));
    };
    Ok(GridMeta {
        row_spacing_mm: SENSEL_SPACING_MM.check(file, "row_spacing_mm", r)?,
        column_spacing_mm: SENSEL_SPACING_MM.check(file, "column_spacing_mm", c)?,
        unit: unit_of(file, "unit", unit)?,
        seconds_per_frame: seconds_per_frame
            .map(|s| SECONDS_PER_FRAME.check(file, "seconds_per_frame", s))
            .transpose()?,
    })
}

/// Parses a sidecar TOML (see the module docs).
pub fn parse_grid_meta(text: &str, file: &str) -> Result<GridMeta, InputError> {
    let r: RawMeta = parse_toml(text, file)?;
    if r.spacing_mm.is_some() && (r.row_spacing_mm.is_some() || r.column_spacing_mm.is_some()) {
        return Err(err(
            file,
            "spacing_mm",
            "give either spacing_mm or row_spacing_mm and column_spacing_mm, not both",
        ));
    }
    grid_meta(
        file,
        r.spacing_mm.or(r.row_spacing_mm),
        r.spacing_mm.or(r.column_spacing_mm),
        &r.unit,
        r.seconds_per_frame,
    )
}

fn recording(
    file: &str,
    rows: usize,
    columns: usize,
    meta: &GridMeta,
    frames: Vec<Frame>,
) -> ReadRecording {
    ReadRecording {
        recording: Recording {
            name: file.to_string(),
            rows,
            columns,
            row_spacing_m: meta.row_spacing_mm * 1e-3,
            column_spacing_m: meta.column_spacing_mm * 1e-3,
            seconds_per_frame: meta.seconds_per_frame,
            frames,
        },
        warnings: Vec::new(),
    }
}

/// Whether the first non-blank line is a header (has a field that is not a number).
fn has_header(text: &str) -> bool {
    text.lines()
        .map(str::trim)
        .find(|l| !l.is_empty())
        .is_some_and(|l| {
            !l.to_ascii_lowercase().starts_with("frame ")
                && fields(l).iter().any(|f| f.trim().parse::<f64>().is_err())
        })
}

/// Parses a CSV grid, wide or long (see the module docs).
pub fn parse_grid_csv(
    text: &str,
    file: &str,
    meta: &GridMeta,
) -> Result<ReadRecording, InputError> {
    if has_header(text) {
        parse_long(text, file, meta)
    } else {
        parse_wide(text, file, meta)
    }
}

fn parse_wide(text: &str, file: &str, meta: &GridMeta) -> Result<ReadRecording, InputError> {
    let mut frames: Vec<Frame> = Vec::new();
    let mut columns: Option<usize> = None;
    let mut rows: Option<usize> = None;
    // (number, values, rows so far, the number was given by a `Frame N` line)
    let mut cur: Option<(i64, Vec<f64>, usize)> = None;
    let mut next_number = 1;
    let mut close =
        |cur: Option<(i64, Vec<f64>, usize)>, frames: &mut Vec<Frame>| -> Result<(), InputError> {
            if let Some((n, values, got)) = cur {
                if got == 0 {
                    return Ok(());
                }
                match rows {
                    None => rows = Some(got),
                    Some(r) if r != got => {
                        return Err(err(
                            file,
                            &format!("frame {n}"),
                            format!("has {got} rows; the first frame has {r}"),
                        ))
                    }
                    _ => {}
                }
                frames.push(Frame {
                    number: n,
                    pressures_kpa: values,
                });
            }
            Ok(())
        };
    for (lineno, line) in text.lines().enumerate() {
        let line = line.trim();
        let lower = line.to_ascii_lowercase();
        if line.is_empty() {
            if cur.as_ref().is_some_and(|c| c.2 > 0) {
                close(cur.take(), &mut frames)?;
            }
            continue;
        }
        if let Some(rest) = lower.strip_prefix("frame") {
            let n: i64 = rest
                .trim()
                .trim_end_matches([',', ':'])
                .parse()
                .map_err(|_| {
                    err(
                        file,
                        &format!("line {}", lineno + 1),
                        format!("'{line}' is not a frame header 'Frame N'"),
                    )
                })?;
            close(cur.take(), &mut frames)?;
            cur = Some((n, Vec::new(), 0));
            next_number = n + 1;
            continue;
        }
        let (n, values, got) = cur.get_or_insert_with(|| {
            let n = next_number;
            next_number += 1;
            (n, Vec::new(), 0)
        });
        let f = fields(line);
        match columns {
            None => columns = Some(f.len()),
            Some(c) if c != f.len() => {
                return Err(err(
                    file,
                    &format!("frame {n}, row {}", *got + 1),
                    format!("has {} values; the first row has {c}", f.len()),
                ))
            }
            _ => {}
        }
        for (j, raw) in f.iter().enumerate() {
            values.push(sensel_kpa(file, *n, *got + 1, j + 1, raw, meta.unit)?);
        }
        *got += 1;
    }
    close(cur.take(), &mut frames)?;
    match (rows, columns) {
        (Some(r), Some(c)) if !frames.is_empty() => Ok(recording(file, r, c, meta, frames)),
        _ => Err(err(file, "data", "the file has no rows of values")),
    }
}

fn parse_long(text: &str, file: &str, meta: &GridMeta) -> Result<ReadRecording, InputError> {
    let mut rdr = csv::ReaderBuilder::new()
        .flexible(true)
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let headers = rdr
        .headers()
        .map_err(|e| err(file, "header", e.to_string()))?
        .clone();
    let col = |name: &str| {
        headers
            .iter()
            .position(|h| h.eq_ignore_ascii_case(name))
            .ok_or_else(|| {
                err(
                    file,
                    "header",
                    format!("no '{name}' column: a long table needs frame, row, column and pressure (found: {})", headers.iter().collect::<Vec<_>>().join(", ")),
                )
            })
    };
    let (cf, cr, cc, cp) = (col("frame")?, col("row")?, col("column")?, col("pressure")?);
    let mut cells: BTreeMap<i64, BTreeMap<(usize, usize), f64>> = BTreeMap::new();
    let (mut rows, mut columns) = (0, 0);
    for rec in rdr.records() {
        let rec = rec.map_err(|e| err(file, "data", e.to_string()))?;
        let line = rec.position().map_or(0, |p| p.line());
        let at = |i: usize, what: &str| -> Result<&str, InputError> {
            rec.get(i).ok_or_else(|| {
                err(
                    file,
                    &format!("line {line}"),
                    format!("has no {what} value"),
                )
            })
        };
        let frame: i64 = at(cf, "frame")?.parse().map_err(|_| {
            err(
                file,
                &format!("line {line}, frame"),
                format!("'{}' is not a frame number", rec.get(cf).unwrap_or("")),
            )
        })?;
        let index = |i: usize, what: &str| -> Result<usize, InputError> {
            let s = at(i, what)?;
            match s.parse::<usize>() {
                Ok(v) if (1..=1000).contains(&v) => Ok(v),
                _ => Err(err(
                    file,
                    &format!("line {line}, frame {frame}, {what}"),
                    format!("'{s}' is not a {what} number of 1–1000"),
                )),
            }
        };
        let (r, c) = (index(cr, "row")?, index(cc, "column")?);
        let v = sensel_kpa(file, frame, r, c, at(cp, "pressure")?, meta.unit)?;
        if cells.entry(frame).or_default().insert((r, c), v).is_some() {
            return Err(err(
                file,
                &format!("line {line}, frame {frame}, row {r}, column {c}"),
                "is given twice",
            ));
        }
        rows = rows.max(r);
        columns = columns.max(c);
    }
    if cells.is_empty() {
        return Err(err(file, "data", "the table has no rows of values"));
    }
    let mut frames = Vec::new();
    for (n, m) in cells {
        let mut values = Vec::with_capacity(rows * columns);
        for r in 1..=rows {
            for c in 1..=columns {
                values.push(*m.get(&(r, c)).ok_or_else(|| {
                    err(
                        file,
                        &format!("frame {n}, row {r}, column {c}"),
                        format!("is missing: every frame must give all {rows} × {columns} sensels"),
                    )
                })?);
            }
        }
        frames.push(Frame {
            number: n,
            pressures_kpa: values,
        });
    }
    Ok(recording(file, rows, columns, meta, frames))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn meta() -> GridMeta {
        GridMeta {
            row_spacing_mm: 10.0,
            column_spacing_mm: 10.0,
            unit: PressureUnit::KPa,
            seconds_per_frame: None,
        }
    }

    #[test]
    fn wide_frames_split_on_blank_lines() {
        let r = parse_grid_csv("1,2,\n3,4,\n\n\n5,6\n7,8\n", "w.csv", &meta())
            .unwrap()
            .recording;
        assert_eq!(r.frames.len(), 2);
        assert_eq!(r.frames[1].number, 2);
        assert_eq!(r.frames[1].pressures_kpa, [5., 6., 7., 8.]);
    }

    #[test]
    fn long_tables_need_every_sensel() {
        let t = "Frame,Row,Column,Pressure\n1,1,1,1\n1,1,2,2\n1,2,1,3\n1,2,2,4\n";
        let r = parse_grid_csv(t, "l.csv", &meta()).unwrap().recording;
        assert_eq!(r.frames[0].pressures_kpa, [1., 2., 3., 4.]);
        let e = parse_grid_csv(&t.replace("1,2,2,4\n", ""), "l.csv", &meta())
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("frame 1, row 2, column 2") && e.contains("missing"),
            "{e}"
        );
    }
}
