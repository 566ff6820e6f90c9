//! CSV text built in memory with the `csv` crate: every CSV export is
//! produced as a `String`, then checked ([`super::finite::check_csv`]) and
//! written by the caller.

use serde::Serialize;

/// The text of an in-memory CSV writer (flushed; the `csv` crate writes
/// the UTF-8 of the strings it is given).
pub fn writer_text(w: csv::Writer<Vec<u8>>) -> Result<String, csv::Error> {
    let bytes = w.into_inner().map_err(|e| e.into_error())?;
    Ok(String::from_utf8(bytes).expect("csv writes UTF-8"))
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
}
