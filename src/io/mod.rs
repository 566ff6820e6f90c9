//! Reading the project's files: occupants, materials, designs. The physics
//! modules never see a path; everything here returns typed values or an
//! [`InputError`] naming the file, the field and the reason.

pub mod design_file;
pub mod material_file;
pub mod occupant_file;

use std::path::Path;

/// A problem with an input file.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InputError {
    /// The file could not be read.
    #[error("{file}: cannot read: {reason}")]
    Read {
        /// The file.
        file: String,
        /// The OS error.
        reason: String,
    },
    /// The file is not valid TOML or misses/misspells a field.
    #[error("{file}: {reason}")]
    Parse {
        /// The file.
        file: String,
        /// Parser message, with line and column where known.
        reason: String,
    },
    /// A field has an unusable value.
    #[error("{file}: field '{field}': {reason}")]
    Field {
        /// The file.
        file: String,
        /// The field.
        field: String,
        /// Why it is unusable.
        reason: String,
    },
}

/// Reads a file to a string, mapping the error.
pub fn read_text(path: &Path) -> Result<String, InputError> {
    std::fs::read_to_string(path).map_err(|e| InputError::Read { file: path.display().to_string(), reason: e.to_string() })
}

/// Parses TOML into `T`, mapping the error with the file name and the
/// parser's line/column.
pub fn parse_toml<T: serde::de::DeserializeOwned>(text: &str, file: &str) -> Result<T, InputError> {
    toml::from_str(text).map_err(|e| {
        let mut reason = e.message().to_string();
        if let Some(span) = e.span() {
            let line = text[..span.start.min(text.len())].matches('\n').count() + 1;
            reason = format!("line {line}: {reason}");
        }
        InputError::Parse { file: file.to_string(), reason }
    })
}

pub(crate) fn field_err(file: &str, field: &str, reason: impl Into<String>) -> InputError {
    InputError::Field { file: file.to_string(), field: field.to_string(), reason: reason.into() }
}

/// Checks `v` is finite and positive.
pub(crate) fn positive(file: &str, field: &str, v: f64) -> Result<f64, InputError> {
    if !v.is_finite() {
        Err(field_err(file, field, format!("{v} is not a finite number")))
    } else if v <= 0.0 {
        Err(field_err(file, field, format!("{v} must be positive")))
    } else {
        Ok(v)
    }
}

/// Checks `v` is finite and non-negative.
pub(crate) fn non_negative(file: &str, field: &str, v: f64) -> Result<f64, InputError> {
    if !v.is_finite() {
        Err(field_err(file, field, format!("{v} is not a finite number")))
    } else if v < 0.0 {
        Err(field_err(file, field, format!("{v} must not be negative")))
    } else {
        Ok(v)
    }
}
