//! CSV text built in memory with the `csv` crate: every CSV export is
//! produced as a `String`, then checked ([`super::finite::check_csv`]) and
//! written by the caller.
//!
//! Every cell goes through [`neutralise_cell`] on its way out
//! ([`writer_text`], and [`rows_text`] through it): a text cell that a
//! spreadsheet would take for a formula (one beginning with `=`, `+`, `-`,
//! `@`, a tab or a carriage return) is written with a leading `'`, the rule
//! of OWASP's "CSV Injection" page, so that a material or design name such
//! as `=HYPERLINK(…)` reads as text in a cutting list or a ranking. Numbers
//! (`-3.25`, `+1e-3`) are left as they are.

use serde::Serialize;
use std::borrow::Cow;

/// The characters that make a spreadsheet read a cell as a formula when
/// they open it (OWASP, "CSV Injection").
pub const FORMULA_TRIGGERS: [char; 6] = ['=', '+', '-', '@', '\t', '\r'];

/// `cell` as it is safe to write: prefixed with `'` when it begins with one
/// of [`FORMULA_TRIGGERS`] and is not a number; unchanged otherwise. A
/// non-finite number (`-inf`) is left for the finite-number guard
/// ([`super::finite::check_csv`]) to refuse.
pub fn neutralise_cell(cell: &str) -> Cow<'_, str> {
    let risky = cell.starts_with(FORMULA_TRIGGERS);
    let number = cell.parse::<f64>().is_ok();
    if risky && !number {
        Cow::Owned(format!("'{cell}"))
    } else {
        Cow::Borrowed(cell)
    }
}

/// `text` (CSV, no comment lines) with every cell passed through
/// [`neutralise_cell`]; quoting as the `csv` crate writes it.
pub fn neutralise_csv(text: &[u8]) -> Result<String, csv::Error> {
    let mut rdr = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .from_reader(text);
    let mut w = csv::WriterBuilder::new()
        .flexible(true)
        .from_writer(Vec::new());
    let mut rec = csv::StringRecord::new();
    while rdr.read_record(&mut rec)? {
        let cells: Vec<Cow<'_, str>> = rec.iter().map(neutralise_cell).collect();
        w.write_record(cells.iter().map(|c| c.as_bytes()))?;
    }
    let bytes = w.into_inner().map_err(|e| e.into_error())?;
    Ok(String::from_utf8(bytes).expect("csv writes UTF-8"))
}

/// The text of an in-memory CSV writer (flushed; the `csv` crate writes
/// the UTF-8 of the strings it is given), every cell neutralised
/// ([`neutralise_cell`]).
pub fn writer_text(w: csv::Writer<Vec<u8>>) -> Result<String, csv::Error> {
    let bytes = w.into_inner().map_err(|e| e.into_error())?;
    neutralise_csv(&bytes)
}

/// `v` rounded to `places` decimals and written without trailing zeros
/// (`48.300000000000004` → `48.3` at 3 places, `40.0` → `40`): the printed
/// form of a value whose precision is stated, free of binary float noise.
pub fn decimal(v: f64, places: usize) -> String {
    let s = format!("{v:.places$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s.as_str()
    };
    if s == "-0" {
        "0".into()
    } else {
        s.to_string()
    }
}

/// A length in millimetres to the micrometre (3 decimals, see [`decimal`]),
/// the resolution of the design files' thicknesses.
pub fn decimal_mm(v_mm: f64) -> String {
    decimal(v_mm, 3)
}

/// `rows` as CSV text, one line per row after a header row taken from the
/// field names (which carry the units, e.g. `pressure_kpa`).
pub fn rows_text<T: Serialize>(rows: &[T]) -> Result<String, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in rows {
        w.serialize(r)?;
    }
    writer_text(w)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Serialize)]
    struct Row {
        f_hz: f64,
        label: &'static str,
        value: Option<f64>,
    }

    #[test]
    fn header_from_field_names_and_one_line_per_row() {
        let rows = [
            Row {
                f_hz: 1.5,
                label: "a,b",
                value: None,
            },
            Row {
                f_hz: 2.0,
                label: "c",
                value: Some(-3.25),
            },
        ];
        // Written by hand: RFC 4180 quotes a field holding a comma, `None` is an
        // empty field, and the header comes with the first row (none without rows).
        assert_eq!(
            rows_text(&rows).unwrap(),
            "f_hz,label,value\n1.5,\"a,b\",\n2.0,c,-3.25\n"
        );
        assert_eq!(rows_text::<Row>(&[]).unwrap(), "");
    }

    #[test]
    fn decimals_without_float_noise() {
        assert_eq!(decimal_mm(40.0 + 8.3), "48.3"); // 48.300000000000004 in floating point
        assert_eq!(decimal_mm(41_297.0 * 1e-3), "41.297");
        assert_eq!(decimal_mm(40.0), "40");
        assert_eq!(decimal_mm(-0.0001), "0");
        assert_eq!(decimal(2.0549, 2), "2.05");
        assert_eq!(decimal(1500.0, 0), "1500");
    }

    #[test]
    fn formula_cells_are_written_as_text_and_numbers_stay_numbers() {
        // OWASP "CSV Injection": a cell starting with = + - @ (or tab, CR) gets a leading '.
        for (cell, safe) in [
            ("=HYPERLINK(\"http://x\")", "'=HYPERLINK(\"http://x\")"),
            ("+cmd", "'+cmd"),
            ("-2+3", "'-2+3"),
            ("@SUM(A1)", "'@SUM(A1)"),
            ("\tx", "'\tx"),
            ("-3.25", "-3.25"),
            ("+1e-3", "+1e-3"),
            ("-inf", "-inf"), // left for the finite-number guard
            ("MAT1", "MAT1"),
            ("", ""),
        ] {
            assert_eq!(neutralise_cell(cell), safe, "{cell:?}");
        }
        let rows = [Row {
            f_hz: -1.5,
            label: "=1+1",
            value: Some(-2.0),
        }];
        assert_eq!(
            rows_text(&rows).unwrap(),
            "f_hz,label,value\n-1.5,'=1+1,-2.0\n"
        );
        let mut w = csv::Writer::from_writer(Vec::new());
        w.write_record(["name", "x_mm"]).unwrap();
        w.write_record(["@evil,\"q\"", "-48.3"]).unwrap();
        assert_eq!(
            writer_text(w).unwrap(),
            "name,x_mm\n\"'@evil,\"\"q\"\"\",-48.3\n"
        );
    }
}
