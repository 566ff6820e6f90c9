//! Reading and writing the project's files. Every file format is parsed
//! (and, for the files the project writes, serialised) here, and only here;
//! the physics modules never see a path or a file's text. Each parser
//! returns typed values or an [`InputError`] naming the file, the field path,
//! the value and the reason.
//!
//! | file | parser | returns |
//! |---|---|---|
//! | design (`designs/*.toml`) | [`design_file::parse_design`] | [`crate::cushion::Design`] |
//! | material (`materials/*.toml`) | [`material_file::parse_material`] | [`crate::materials::Material`] |
//! | occupant (`designs/occupants/*.toml`) | [`occupant_file::parse_occupant`] | [`crate::occupant::Occupant`] |
//! | apparent-mass parameters (TOML) | [`param_file::parse_param_file`] | [`param_file::ParamFile`] |
//! | measured apparent mass (CSV) | [`measured_csv::parse_measured_csv`] | [`crate::body::MeasuredData`] |
//! | user PSD (CSV) | [`comfort_csv::parse_psd`] | [`crate::comfort::spectra::TabulatedPsd`] |
//! | measured floor record (CSV) | [`comfort_csv::parse_time_history`] | [`crate::comfort::spectra::TimeHistory`] |
//! | population (`designs/occupants/*.toml`) | [`population_file::parse_population`] | [`crate::population::Population`] |
//! | anthropometric survey (CSV) | [`anthropometry_csv::parse_anthropometry_csv`] | [`crate::population::Survey`] |
//! | surface design, occupant surface, body shape (TOML with `[grid]`, CSV grids) | [`surface_file`] | [`crate::surface::SurfaceDesign`], [`crate::surface::OccupantSurface`], [`crate::surface::SurfaceShape`] |
//! | search spec (TOML) | [`search_spec_file::parse_spec`] | [`crate::search::SearchSpec`] (then [`search_spec_file::validate_spec`] → [`crate::search::ValidSpec`]) |
//! | a spec's inputs (library, occupant or occupant surface, population) | [`search_inputs::load_search_inputs`] | [`crate::search::run::SearchInputs`] |
//! | material catalogue (TOML or CSV) | [`catalogue::parse_toml_catalogue`], [`catalogue::parse_csv_catalogue`] | [`crate::materials::Material`]s |
//! | material metadata (prices, suppliers) | [`material_meta::parse_material_meta`] | [`material_meta::MaterialMeta`] |
//! | compression test (CSV) | [`compression_csv::parse_compression_csv`] | [`compression_csv::CompressionRecord`] |
//! | measured seat record (CSV) | [`record_csv::parse_record_csv`] | [`crate::comfort::record::AccelRecord`] |
//! | measured transmissibility (CSV) | [`transmissibility_csv::parse_transmissibility_csv`] | [`crate::calibrate::MeasuredTransmissibility`] |
//! | guidelines (TOML) | [`guideline_file::parse_guidelines`] | [`crate::guidelines::Guidelines`] |
//! | the search output folder (`checkpoint.json`, `ranking.json`, …) | [`search_folder`] | its schema types, written and read back typed |
//!
//! Writers: [`atomic::write_atomic_with`] (every file the project writes, atomically), [`material_writer::material_toml`] (a material file),
//! [`design_file::design_to_toml`] (a design file) and [`search_folder`].
//!
//! [`defaults`] assembles the embedded defaults (reference occupant, material
//! library, reference designs, Table 1), so that no lower module reaches up
//! into this one.
//!
//! ## Validation machinery (reusable by every parser and by the CLI)
//!
//! - [`parse_toml`]: TOML into a serde type; errors give the field path
//!   (`layer[2].thickness_mm`, 1-based indices) via `serde_path_to_error`,
//!   the line, and the parser's reason.
//! - [`range::Range`]: an interval with unit, physical reason and hint;
//!   [`range::Range::check`] turns a value outside it into
//!   [`InputError::Value`] (file, field, value, reason, hint).
//! - [`range::check_count`], [`range::check_increasing`],
//!   [`range::grid_points`] (at most [`range::MAX_GRID_POINTS`] points).
//! - [`limits`]: the physical range of every numeric field of the project's
//!   files, listed in [`limits::TABLE`] and documented in `docs/inputs.md`.
//!
//! A bad input is exit code 1 at the command line (bad usage of the command
//! line itself is 2).

pub mod anthropometry_csv;
pub mod atomic;
pub mod catalogue;
pub mod comfort_csv;
pub mod compression_csv;
pub mod defaults;
pub mod design_file;
mod error;
pub mod guideline_file;
pub mod limits;
pub mod material_file;
pub mod material_meta;
pub mod material_writer;
pub mod measured_csv;
pub(crate) mod numeric_csv;
pub mod occupant_file;
pub mod param_file;
pub mod population_file;
pub mod range;
pub mod record_csv;
pub mod recording;
pub mod search_folder;
pub mod search_inputs;
pub mod search_spec_file;
pub mod surface_file;
pub mod surface_search_file;
pub mod transmissibility_csv;

pub use error::{show_number, InputError};

use std::path::Path;

/// Reads a file to a string, mapping the error.
pub fn read_text(path: &Path) -> Result<String, InputError> {
    std::fs::read_to_string(path).map_err(|e| InputError::Read {
        file: path.display().to_string(),
        reason: e.to_string(),
    })
}

/// Parses TOML into `T`. A failure is an [`InputError::Parse`] whose reason
/// starts with the line and the field path (1-based indices, as every
/// message of this crate counts), e.g.
/// `line 7, field 'layer[2].thickness_mm': invalid type: string "x", expected …`.
pub fn parse_toml<T: serde::de::DeserializeOwned>(text: &str, file: &str) -> Result<T, InputError> {
    let de = toml::Deserializer::parse(text).map_err(|e| toml_error(text, file, &e, None))?;
    serde_path_to_error::deserialize(de).map_err(|e| {
        let path = field_path(e.path());
        toml_error(text, file, e.inner(), Some(path))
    })
}

/// A serde path as this crate writes field paths: `a.b[2].c`, indices from 1.
fn field_path(p: &serde_path_to_error::Path) -> String {
    use serde_path_to_error::Segment;
    let mut s = String::new();
    for seg in p.iter() {
        match seg {
            Segment::Seq { index } => s.push_str(&format!("[{}]", index + 1)),
            // toml's `Spanned` wraps a value in a private map: not a field.
            Segment::Map { key } if key.starts_with("$__") => {}
            Segment::Map { key } => {
                if !s.is_empty() {
                    s.push('.');
                }
                s.push_str(key);
            }
            Segment::Enum { variant } => {
                if !s.is_empty() {
                    s.push('.');
                }
                s.push_str(variant);
            }
            Segment::Unknown => {}
        }
    }
    s
}

fn toml_error(text: &str, file: &str, e: &toml::de::Error, path: Option<String>) -> InputError {
    let mut parts = Vec::new();
    if let Some(span) = e.span() {
        let line = text[..span.start.min(text.len())].matches('\n').count() + 1;
        parts.push(format!("line {line}"));
    }
    if let Some(p) = path.filter(|p| !p.is_empty()) {
        parts.push(format!("field '{p}'"));
    }
    let mut msg = e.message().trim_end().to_string();
    if msg == "duplicate key" {
        if let Some(key) = e.span().and_then(|span| duplicate_key_path(text, span)) {
            msg = format!("duplicate key '{key}': it is already given above; give each key once");
        }
    }
    let reason = if parts.is_empty() {
        msg
    } else {
        format!("{}: {msg}", parts.join(", "))
    };
    InputError::Parse {
        file: file.to_string(),
        reason,
    }
}

/// The full path (`law.e_kpa`) of the key at `span` that a duplicate-key
/// error points at: the key's own text, under the `[table]` or
/// `[[array]]` header above it unless the key is itself a header.
fn duplicate_key_path(text: &str, span: std::ops::Range<usize>) -> Option<String> {
    let key = text.get(span.clone())?.trim();
    let key = key.trim_start_matches('[').trim_end_matches(']').trim();
    if key.is_empty() {
        return None;
    }
    let line_start = text[..span.start].rfind('\n').map_or(0, |i| i + 1);
    if text[line_start..].trim_start().starts_with('[') {
        return Some(key.to_string());
    }
    let header = text[..line_start].lines().rev().find_map(|l| {
        let l = l.trim();
        l.starts_with('[').then(|| {
            let end = l.rfind(']').unwrap_or(l.len());
            l[..end]
                .trim_start_matches('[')
                .trim_end_matches(']')
                .trim()
                .to_string()
        })
    });
    Some(match header {
        Some(h) if !h.is_empty() => format!("{h}.{key}"),
        _ => key.to_string(),
    })
}

pub(crate) fn field_err(file: &str, field: &str, reason: impl Into<String>) -> InputError {
    InputError::Field {
        file: file.to_string(),
        field: field.to_string(),
        reason: reason.into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(serde::Deserialize, Debug)]
    #[allow(dead_code)]
    struct Inner {
        n: usize,
    }
    #[derive(serde::Deserialize, Debug)]
    #[allow(dead_code)]
    struct Outer {
        a: f64,
        item: Vec<Inner>,
    }

    #[test]
    fn toml_errors_give_line_and_one_based_field_path() {
        let e = parse_toml::<Outer>("a = 1\n[[item]]\nn = 2\n[[item]]\nn = [1, 2]\n", "f.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with(
                "f.toml: line 5, field 'item[2].n': invalid type: sequence, expected usize"
            ),
            "{e}"
        );
        let e = parse_toml::<Outer>("a = 'x'\n", "f.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("line 1") && e.contains("field 'a'") && e.contains("expected f64"),
            "{e}"
        );
        // A duplicate key is named with its full path.
        let e = parse_toml::<Outer>("a = 1\n[[item]]\nn = 2\nn = 3\n", "f.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("f.toml: line 4") && e.contains("duplicate key 'item.n'"),
            "{e}"
        );
        let e = parse_toml::<Outer>("a = 1\na = 2\n", "f.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("line 2") && e.contains("duplicate key 'a'"),
            "{e}"
        );
        let e = parse_toml::<Outer>("a = \n", "f.toml")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("f.toml: line 1"), "{e}");
    }
}
