//! The serialisation boundary guard: no NaN or infinity reaches a JSON or
//! CSV export. JSON has no encoding for them (serde_json would silently
//! write `null`) and a CSV reader would take `NaN` or `inf` for a number, so
//! every export goes through [`to_json_string`] or [`check_csv`], which turn
//! a non-finite number into a [`NonFiniteError`] naming the field.

use serde::Serialize;
use serde_value::Value;

/// A non-finite number found in an export.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field}: the value {value} is not a finite number, so it is not exported (the model gave no usable result here)")]
pub struct NonFiniteError {
    /// Path of the offending field, e.g. `linear.column_amplitude_n_per_ms2[3][7]`
    /// or, for CSV, `row 12, column pressure_kpa`.
    pub field: String,
    /// The value as printed by Rust (`NaN`, `inf`, `-inf`).
    pub value: String,
}

/// A JSON export failure: a non-finite number, or serde_json's own error.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    /// A NaN or infinity in the value.
    #[error(transparent)]
    NonFinite(#[from] NonFiniteError),
    /// The value could not be serialised.
    #[error("cannot serialise the export: {0}")]
    Serialise(String),
}

/// Checks that every number in `value` is finite; the error names the first
/// offending field by its path (`a.b[2].c`).
pub fn check_finite<T: Serialize + ?Sized>(value: &T) -> Result<(), ExportError> {
    let v = serde_value::to_value(value).map_err(|e| ExportError::Serialise(e.to_string()))?;
    walk(&v, &mut String::new()).map_err(ExportError::from)
}

/// Pretty JSON of `value` with a final newline, after [`check_finite`].
pub fn to_json_string<T: Serialize + ?Sized>(value: &T) -> Result<String, ExportError> {
    check_finite(value)?;
    let mut s =
        serde_json::to_string_pretty(value).map_err(|e| ExportError::Serialise(e.to_string()))?;
    s.push('\n');
    Ok(s)
}

fn walk(v: &Value, path: &mut String) -> Result<(), NonFiniteError> {
    let bad = |x: f64, path: &str| NonFiniteError {
        field: if path.is_empty() {
            "(top level)".into()
        } else {
            path.to_string()
        },
        value: format!("{x}"),
    };
    match v {
        Value::F64(x) if !x.is_finite() => Err(bad(*x, path)),
        Value::F32(x) if !x.is_finite() => Err(bad(f64::from(*x), path)),
        Value::Option(Some(b)) | Value::Newtype(b) => walk(b, path),
        Value::Seq(items) => {
            for (i, item) in items.iter().enumerate() {
                let len = path.len();
                path.push_str(&format!("[{i}]"));
                walk(item, path)?;
                path.truncate(len);
            }
            Ok(())
        }
        Value::Map(m) => {
            for (k, item) in m {
                let len = path.len();
                let key = match k {
                    Value::String(s) => s.clone(),
                    other => format!("{other:?}"),
                };
                if !path.is_empty() {
                    path.push('.');
                }
                path.push_str(&key);
                walk(k, path)?;
                walk(item, path)?;
                path.truncate(len);
            }
            Ok(())
        }
        _ => Ok(()),
    }
}

/// Checks a CSV text (header line first; lines starting with `#` are
/// comments): every cell that reads as a non-finite number (`NaN`, `inf`,
/// `-inf`, `infinity`, any case) is an error naming its row and column.
pub fn check_csv(text: &str) -> Result<(), NonFiniteError> {
    let mut rdr = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .flexible(true)
        .has_headers(true)
        .from_reader(text.as_bytes());
    let header: Vec<String> = rdr
        .headers()
        .map(|h| h.iter().map(String::from).collect())
        .unwrap_or_default();
    for (r, rec) in rdr.records().enumerate() {
        let Ok(rec) = rec else { continue };
        for (c, cell) in rec.iter().enumerate() {
            if let Ok(x) = cell.trim().parse::<f64>() {
                if !x.is_finite() {
                    let col = header
                        .get(c)
                        .cloned()
                        .unwrap_or_else(|| format!("#{}", c + 1));
                    return Err(NonFiniteError {
                        field: format!("row {}, column {col}", r + 1),
                        value: cell.to_string(),
                    });
                }
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeMap;

    #[derive(Serialize)]
    struct Inner {
        ok_hz: f64,
        rows: Vec<Vec<f64>>,
        maybe: Option<f64>,
    }

    #[derive(Serialize)]
    struct Outer {
        name: String,
        linear: Inner,
    }

    #[test]
    fn json_guard_names_the_field() {
        let good = Outer {
            name: "x".into(),
            linear: Inner {
                ok_hz: 1.0,
                rows: vec![vec![1.0, 2.0]],
                maybe: None,
            },
        };
        let text = to_json_string(&good).unwrap();
        assert!(text.contains("\"ok_hz\": 1.0"));
        let bad = Outer {
            name: "x".into(),
            linear: Inner {
                ok_hz: 1.0,
                rows: vec![vec![1.0], vec![2.0, f64::NAN]],
                maybe: None,
            },
        };
        let e = to_json_string(&bad).unwrap_err().to_string();
        assert!(e.starts_with("linear.rows[1][1]: the value NaN"), "{e}");
        let bad = Outer {
            name: "x".into(),
            linear: Inner {
                ok_hz: 1.0,
                rows: vec![],
                maybe: Some(f64::NEG_INFINITY),
            },
        };
        let e = to_json_string(&bad).unwrap_err().to_string();
        assert!(e.starts_with("linear.maybe: the value -inf"), "{e}");
        let mut m = BTreeMap::new();
        m.insert("vdv_ms175", f64::INFINITY);
        assert!(to_json_string(&m)
            .unwrap_err()
            .to_string()
            .starts_with("vdv_ms175: the value inf"));
        assert!(to_json_string(&f64::NAN)
            .unwrap_err()
            .to_string()
            .starts_with("(top level)"));
        // serde_json alone writes these as null: the guard is what stops them.
        assert_eq!(serde_json::to_string(&f64::NAN).unwrap(), "null");
    }

    #[test]
    fn csv_guard_names_row_and_column() {
        assert!(check_csv("# c\nf_hz,psd\n1,2\n3,4e-5\n").is_ok());
        let e = check_csv("f_hz,psd\n1,2\n3,NaN\n").unwrap_err();
        assert_eq!(e.field, "row 2, column psd");
        assert_eq!(
            check_csv("a,b\n-inf,1\n").unwrap_err().field,
            "row 1, column a"
        );
        assert!(check_csv("a,b\ninfo,1\n").is_ok(), "text is not a number");
    }
}
