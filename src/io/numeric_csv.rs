//! A CSV table of numbers with a header: the shared reader of the
//! measurement files (compression tests, acceleration records,
//! transmissibilities). Lines starting with `#` are comments; blank lines
//! are skipped; every error names the file, the line and the column.

use super::{field_err, InputError};

/// A numeric table: column names and rows `(file line, values)`.
#[derive(Debug, Clone, PartialEq)]
pub struct NumericTable {
    /// The file, as named in errors.
    pub file: String,
    /// Column names (trimmed).
    pub header: Vec<String>,
    /// Rows: the line in the file and one value per column.
    pub rows: Vec<(u64, Vec<f64>)>,
}

impl NumericTable {
    /// The index of column `name`, if present.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }

    /// The values of column `j`.
    pub fn values(&self, j: usize) -> Vec<f64> {
        self.rows.iter().map(|r| r.1[j]).collect()
    }

    /// The file line of row `i`.
    pub fn line(&self, i: usize) -> u64 {
        self.rows.get(i).map(|r| r.0).unwrap_or(0)
    }

    /// An error on row `i`, column `column`: `FILE: field 'COLUMN': line L: REASON`.
    pub fn row_error(&self, i: usize, column: &str, reason: impl std::fmt::Display) -> InputError {
        field_err(
            &self.file,
            column,
            format!("line {}: {reason}", self.line(i)),
        )
    }
}

/// The 1-based lines of records in `text`, counted incrementally (records
/// must be asked for in order). The csv reader's own line count skips blank
/// lines, and its position may lie before the blank and comment lines it
/// skipped, so those are stepped over here.
pub(crate) struct LineCounter<'a> {
    bytes: &'a [u8],
    byte: usize,
    line: u64,
}

impl<'a> LineCounter<'a> {
    /// A counter at the start of `text`.
    pub(crate) fn new(text: &'a str) -> Self {
        LineCounter {
            bytes: text.as_bytes(),
            byte: 0,
            line: 1,
        }
    }

    /// The line of the record at `pos`.
    pub(crate) fn line_of(&mut self, pos: Option<&csv::Position>) -> u64 {
        let Some(p) = pos else { return 0 };
        let bytes = self.bytes;
        let target = (p.byte() as usize).min(bytes.len()).max(self.byte);
        self.line += bytes[self.byte..target]
            .iter()
            .filter(|&&c| c == b'\n')
            .count() as u64;
        self.byte = target;
        let (mut b, mut line) = (target, self.line);
        while b < bytes.len() {
            match bytes[b] {
                b'\n' => {
                    line += 1;
                    b += 1;
                }
                b'\r' | b' ' | b'\t' => b += 1,
                b'#' => match bytes[b..].iter().position(|&c| c == b'\n') {
                    Some(k) => {
                        b += k + 1;
                        line += 1;
                    }
                    None => break,
                },
                _ => break,
            }
        }
        line
    }
}

/// The header row of a CSV reader as strings; a header the reader cannot
/// read is an [`InputError::Parse`] naming `file`.
pub(crate) fn csv_header<R: std::io::Read>(
    rdr: &mut csv::Reader<R>,
    file: &str,
) -> Result<Vec<String>, InputError> {
    Ok(rdr
        .headers()
        .map_err(|e| InputError::Parse {
            file: file.to_string(),
            reason: format!("cannot read the header: {e}"),
        })?
        .iter()
        .map(String::from)
        .collect())
}

/// Parses CSV `text`; `file` names it in errors. Every cell must be a
/// finite number; every row must have one value per header column.
pub fn parse_numeric_csv(text: &str, file: &str) -> Result<NumericTable, InputError> {
    let mut rdr = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .flexible(true)
        .from_reader(text.as_bytes());
    let header = csv_header(&mut rdr, file)?;
    if header.is_empty() || header.iter().all(|h| h.is_empty()) {
        return Err(InputError::Parse {
            file: file.to_string(),
            reason: "empty file: a header line is needed".into(),
        });
    }
    let mut rows = Vec::new();
    let mut lines = LineCounter::new(text);
    for rec in rdr.records() {
        let rec = rec.map_err(|e| InputError::Parse {
            file: file.to_string(),
            reason: format!("malformed CSV: {e}"),
        })?;
        let line = lines.line_of(rec.position());
        if rec.iter().all(|s| s.is_empty()) {
            continue;
        }
        if rec.len() != header.len() {
            return Err(InputError::Parse {
                file: file.to_string(),
                reason: format!(
                    "line {line}: {} values for {} columns ({})",
                    rec.len(),
                    header.len(),
                    header.join(", ")
                ),
            });
        }
        let mut v = Vec::with_capacity(header.len());
        for (j, s) in rec.iter().enumerate() {
            let x: f64 = s.parse().map_err(|_| {
                field_err(
                    file,
                    &header[j],
                    format!("line {line}: '{s}' is not a number"),
                )
            })?;
            if !x.is_finite() {
                return Err(field_err(
                    file,
                    &header[j],
                    format!("line {line}: {s} is not a finite number"),
                ));
            }
            v.push(x);
        }
        rows.push((line, v));
    }
    Ok(NumericTable {
        file: file.to_string(),
        header,
        rows,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_and_names_bad_cells() {
        let t = parse_numeric_csv("# c\na,b\n1,2\n\n3,4\n", "t.csv").unwrap();
        assert_eq!(t.header, vec!["a", "b"]);
        assert_eq!(t.values(1), vec![2.0, 4.0]);
        assert_eq!(t.line(1), 5);
        let e = parse_numeric_csv("a,b\n1,x\n", "t.csv")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("t.csv") && e.contains("'b'") && e.contains("line 2") && e.contains("'x'"),
            "{e}"
        );
        let e = parse_numeric_csv("a,b\n1,inf\n", "t.csv")
            .unwrap_err()
            .to_string();
        assert!(e.contains("finite"), "{e}");
        let e = parse_numeric_csv("a,b\n1\n", "t.csv")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("line 2") && e.contains("1 values for 2 columns"),
            "{e}"
        );
    }
}
