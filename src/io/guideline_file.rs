//! Guideline files (`designs/guidelines/*.toml`): thresholds on a design's
//! results, checked by [`crate::guidelines::check`].
//!
//! ```toml
//! name = "default"
//! description = "..."
//! [[guideline]]
//! id = "peak-pressure"              # unique in the file
//! metric = "peak_pressure_mmhg"     # one of crate::guidelines::Metric, unit in the name
//! max = 260                         # and/or min
//! source = "where the value comes from"
//! [[guideline]]
//! id = "seat-em6"
//! metric = "seat_percent"
//! spectrum = "EM6"                  # ISO 7096 class, for seat_percent only
//! max = 100
//! source = "..."
//! ```

use super::{field_err, parse_toml, read_text, InputError};
use crate::comfort::spectra::Iso7096Class;
use crate::guidelines::{Guideline, Guidelines, Metric};
use serde::Deserialize;
use std::path::Path;

/// The shipped default set, `designs/guidelines/default.toml`.
pub const DEFAULT_GUIDELINES: &str = include_str!("../../designs/guidelines/default.toml");

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawGuideline {
    id: String,
    metric: Metric,
    #[serde(default)]
    min: Option<f64>,
    #[serde(default)]
    max: Option<f64>,
    #[serde(default)]
    spectrum: Option<String>,
    source: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Raw {
    name: String,
    #[serde(default)]
    description: String,
    #[serde(default)]
    guideline: Vec<RawGuideline>,
}

/// Parses a guideline set; `file` names it in errors.
pub fn parse_guidelines(text: &str, file: &str) -> Result<Guidelines, InputError> {
    let raw: Raw = parse_toml(text, file)?;
    if raw.guideline.is_empty() {
        return Err(field_err(
            file,
            "guideline",
            "the file has no [[guideline]] entry",
        ));
    }
    let mut out = Vec::with_capacity(raw.guideline.len());
    for (k, g) in raw.guideline.into_iter().enumerate() {
        let tag = |f: &str| format!("guideline[{}].{f}", k + 1);
        if g.id.trim().is_empty() {
            return Err(field_err(file, &tag("id"), "must not be empty"));
        }
        if out.iter().any(|o: &Guideline| o.id == g.id) {
            return Err(field_err(
                file,
                &tag("id"),
                format!("'{}' is used twice", g.id),
            ));
        }
        for (name, v) in [("min", g.min), ("max", g.max)] {
            if let Some(v) = v {
                if !v.is_finite() {
                    return Err(field_err(
                        file,
                        &tag(name),
                        format!("{v} is not a finite number"),
                    ));
                }
            }
        }
        match (g.min, g.max) {
            (None, None) => return Err(field_err(file, &tag("max"), "give min, max or both")),
            (Some(a), Some(b)) if a > b => {
                return Err(field_err(
                    file,
                    &tag("min"),
                    format!("min {a} is above max {b}"),
                ));
            }
            _ => {}
        }
        let spectrum = match (g.metric, g.spectrum) {
            (Metric::SeatPercent, Some(s)) => Some(
                Iso7096Class::parse(&s)
                    .map_err(|e| field_err(file, &tag("spectrum"), e.to_string()))?,
            ),
            (Metric::SeatPercent, None) => {
                return Err(field_err(
                    file,
                    &tag("spectrum"),
                    "seat_percent needs an ISO 7096 class, e.g. \"EM6\"",
                ));
            }
            (m, Some(s)) => {
                return Err(field_err(
                    file,
                    &tag("spectrum"),
                    format!("'{s}' given, but {} takes no spectrum", m.name()),
                ));
            }
            (_, None) => None,
        };
        out.push(Guideline {
            id: g.id,
            metric: g.metric,
            min: g.min,
            max: g.max,
            spectrum,
            source: g.source,
        });
    }
    Ok(Guidelines {
        name: raw.name,
        description: raw.description,
        guidelines: out,
    })
}

/// Reads and parses a guideline file.
pub fn load_guidelines(path: &Path) -> Result<Guidelines, InputError> {
    parse_guidelines(&read_text(path)?, &path.display().to_string())
}

/// The shipped default set (`designs/guidelines/default.toml`, embedded).
pub fn default_guidelines() -> Guidelines {
    parse_guidelines(DEFAULT_GUIDELINES, "designs/guidelines/default.toml")
        .expect("the shipped default guidelines parse")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_set_parses_and_bad_files_name_the_field() {
        let d = default_guidelines();
        assert!(d.guidelines.len() >= 10);
        let head = "name = \"t\"\n[[guideline]]\nid = \"a\"\nsource = \"s\"\n";
        let cases = [
            (
                format!("{head}metric = \"static_pmr\"\n"),
                "guideline[1].max",
            ),
            (
                format!("{head}metric = \"static_pmr\"\nmin = 2\nmax = 1\n"),
                "guideline[1].min",
            ),
            (
                format!("{head}metric = \"seat_percent\"\nmax = 1\n"),
                "guideline[1].spectrum",
            ),
            (
                format!("{head}metric = \"seat_percent\"\nmax = 1\nspectrum = \"EM12\"\n"),
                "guideline[1].spectrum",
            ),
            (
                format!("{head}metric = \"sink_mm\"\nmax = 1\nspectrum = \"EM6\"\n"),
                "guideline[1].spectrum",
            ),
            (
                format!("{head}metric = \"static_pmr\"\nmax = nan\n"),
                "guideline[1].max",
            ),
            (
                format!(
                    "{head}metric = \"static_pmr\"\nmax = 1\n{}metric = \"sink_mm\"\nmax = 1\n",
                    &head[11..]
                ),
                "guideline[2].id",
            ),
        ];
        for (text, field) in cases {
            let e = parse_guidelines(&text, "g.toml").unwrap_err().to_string();
            assert!(
                e.starts_with("g.toml: field '") && e.contains(field),
                "{e}\n{text}"
            );
        }
        let e = parse_guidelines(&format!("{head}metric = \"pmr\"\nmax = 1\n"), "g.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("g.toml") && e.contains("line 5") && e.contains("static_pmr"),
            "{e}"
        );
    }
}
