//! Anthropometric survey tables (CSV), such as the ANSUR II seated measures
//! `designs/occupants/ansur2-seated.csv`. A header names the columns; the
//! reader uses `sex` (`male`/`female`), `body_mass_kg`,
//! `hip_breadth_sitting_mm` and, when present, `stature_mm` and
//! `buttock_popliteal_length_mm`, and ignores any
//! other column. Lines starting with `#` are comments. Every error names the
//! file, the line, the column, the value and the reason.

use super::numeric_csv::LineCounter;
use super::population_file::{BODY_MASS_KG, BUTTOCK_POPLITEAL_MM, HIP_BREADTH_MM, STATURE_MM};
use super::{read_text, InputError};
use crate::population::{Anthropometry, Sex, Survey};
use std::path::Path;

/// The column names the reader needs (`stature_mm` and
/// `buttock_popliteal_length_mm` are optional).
pub const COLUMNS: [&str; 5] = [
    "sex",
    "body_mass_kg",
    "hip_breadth_sitting_mm",
    "stature_mm",
    "buttock_popliteal_length_mm",
];

/// Most rows a survey may have.
pub const MAX_ROWS: usize = 1_000_000;

/// Parses a survey from CSV text; `file` names it in errors (and becomes the
/// survey's source).
pub fn parse_anthropometry_csv(text: &str, file: &str) -> Result<Survey, InputError> {
    let parse_err = |reason: String| InputError::Parse {
        file: file.to_string(),
        reason,
    };
    let mut rdr = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .flexible(true)
        .from_reader(text.as_bytes());
    let header: Vec<String> = rdr
        .headers()
        .map_err(|e| parse_err(format!("cannot read the header: {e}")))?
        .iter()
        .map(String::from)
        .collect();
    let col = |name: &str| header.iter().position(|h| h == name);
    let mut idx = [0usize; 3];
    for (k, name) in COLUMNS[..3].iter().enumerate() {
        idx[k] = col(name).ok_or_else(|| {
            parse_err(format!(
                "the header has no column '{name}' (it needs {}; it has: {})",
                COLUMNS[..3].join(", "),
                header.join(", ")
            ))
        })?;
    }
    let stature = col(COLUMNS[3]);
    let bpl = col(COLUMNS[4]);
    let mut people = Vec::new();
    let mut lines = LineCounter::new(text);
    for rec in rdr.records() {
        let rec = rec.map_err(|e| parse_err(format!("malformed CSV: {e}")))?;
        let line = lines.line_of(rec.position());
        if rec.iter().all(|s| s.is_empty()) {
            continue;
        }
        if rec.len() != header.len() {
            return Err(parse_err(format!(
                "line {line}: {} values for {} columns ({})",
                rec.len(),
                header.len(),
                header.join(", ")
            )));
        }
        if people.len() >= MAX_ROWS {
            return Err(parse_err(format!(
                "line {line}: more than the {MAX_ROWS} rows allowed"
            )));
        }
        let field = |j: usize| format!("line {line}, {}", header[j]);
        let number = |j: usize| -> Result<f64, InputError> {
            let s = &rec[j];
            s.parse::<f64>().map_err(|_| InputError::Field {
                file: file.to_string(),
                field: field(j),
                reason: format!("value '{s}' is not a number"),
            })
        };
        let sex = Sex::parse(&rec[idx[0]]).ok_or_else(|| InputError::Field {
            file: file.to_string(),
            field: field(idx[0]),
            reason: format!("value '{}' is not a sex: use male or female", &rec[idx[0]]),
        })?;
        let body_mass_kg = BODY_MASS_KG.check(file, &field(idx[1]), number(idx[1])?)?;
        let hip_breadth_mm = HIP_BREADTH_MM.check(file, &field(idx[2]), number(idx[2])?)?;
        let stature_mm = match stature {
            Some(j) if !rec[j].is_empty() => Some(STATURE_MM.check(file, &field(j), number(j)?)?),
            _ => None,
        };
        let buttock_popliteal_length_mm = match bpl {
            Some(j) if !rec[j].is_empty() => {
                Some(BUTTOCK_POPLITEAL_MM.check(file, &field(j), number(j)?)?)
            }
            _ => None,
        };
        people.push(Anthropometry {
            body_mass_kg,
            hip_breadth_mm,
            sex: Some(sex),
            stature_mm,
            buttock_popliteal_length_mm,
        });
    }
    if people.is_empty() {
        return Err(parse_err("no data rows".into()));
    }
    Ok(Survey {
        source: file.to_string(),
        people,
    })
}

/// Loads a survey CSV file (see [`parse_anthropometry_csv`]).
pub fn load_anthropometry_csv(path: &Path) -> Result<Survey, InputError> {
    parse_anthropometry_csv(&read_text(path)?, &path.display().to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    const CSV: &str = "# comment\nsex,body_mass_kg,stature_mm,hip_breadth_sitting_mm,other\nmale,81.5,1776,366,1\n\nfemale,60.2,1650,390,2\n";

    #[test]
    fn reads_the_needed_columns() {
        let s = parse_anthropometry_csv(CSV, "a.csv").unwrap();
        assert_eq!(s.people.len(), 2);
        assert_eq!(
            s.people[0],
            Anthropometry {
                body_mass_kg: 81.5,
                hip_breadth_mm: 366.0,
                sex: Some(Sex::Male),
                stature_mm: Some(1776.0),
                buttock_popliteal_length_mm: None,
            }
        );
        assert_eq!(s.people[1].sex, Some(Sex::Female));
        let no_stature = "sex,body_mass_kg,hip_breadth_sitting_mm\nmale,81.5,366\n";
        assert_eq!(
            parse_anthropometry_csv(no_stature, "b.csv").unwrap().people[0].stature_mm,
            None
        );
    }

    #[test]
    fn errors_name_file_line_column_value_and_reason() {
        for (from, to, parts) in [
            (
                "male,81.5",
                "male,815",
                &[
                    "a.csv: ",
                    "'line 3, body_mass_kg'",
                    "value 815",
                    "30 ≤ x ≤ 250 kg",
                ][..],
            ),
            (
                "390,2",
                "39,2",
                &[
                    "'line 5, hip_breadth_sitting_mm'",
                    "value 39",
                    "200 ≤ x ≤ 700 mm",
                ],
            ),
            (
                "female,60.2",
                "woman,60.2",
                &["'line 5, sex'", "'woman'", "male or female"],
            ),
            (
                "81.5,1776",
                "81.5,tall",
                &["'line 3, stature_mm'", "'tall'", "not a number"],
            ),
            (
                "60.2,1650",
                "NaN,1650",
                &["'line 5, body_mass_kg'", "not a finite number"],
            ),
            ("366,1", "366", &["line 3", "4 values for 5 columns"]),
            (
                "hip_breadth_sitting_mm",
                "hip_mm",
                &["no column 'hip_breadth_sitting_mm'"],
            ),
        ] {
            let e = parse_anthropometry_csv(&CSV.replacen(from, to, 1), "a.csv")
                .unwrap_err()
                .to_string();
            for p in parts {
                assert!(e.contains(p), "{p}: {e}");
            }
        }
        assert!(
            parse_anthropometry_csv("sex,body_mass_kg,hip_breadth_sitting_mm\n", "e.csv")
                .unwrap_err()
                .to_string()
                .contains("no data rows")
        );
    }
}
