//! The error type of the input layer.

/// A problem with an input file (or an input value that came from one).
///
/// Every variant names the file. [`InputError::Field`] and
/// [`InputError::Value`] also name the field path (`layer[2].thickness_mm`,
/// `set[3] 'reference' (z).kb_n_per_m`), and [`InputError::Value`] gives the
/// offending number, the allowed range with its reason, and a hint.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InputError {
    /// The file could not be read.
    #[error("{file}: cannot read: {reason}")]
    Read {
        /// Path of the file.
        file: String,
        /// The OS error.
        reason: String,
    },
    /// The file is not valid TOML/CSV, or misses or misspells a field.
    #[error("{file}: {reason}")]
    Parse {
        /// Path of the file.
        file: String,
        /// Parser message, with the field path, line and column where known.
        reason: String,
    },
    /// A field has an unusable value (a wrong count, an unknown name, …).
    #[error("{file}: field '{field}': {reason}")]
    Field {
        /// Path of the file.
        file: String,
        /// Field path in the file (`layer[2].thickness_mm`, 1-based indices).
        field: String,
        /// Why it is unusable.
        reason: String,
    },
    /// A number outside its physical range (see [`crate::io::range`]).
    #[error("{file}: field '{field}': value {}: {reason}{}", show_number(*.value), hint_suffix(.hint))]
    Value {
        /// Path of the file.
        file: String,
        /// Field path in the file (`layer[2].thickness_mm`, 1-based indices).
        field: String,
        /// The offending value, in the file's unit.
        value: f64,
        /// Why it is refused: the allowed range and its physical reason.
        reason: String,
        /// What to do about it (empty when there is nothing to add).
        hint: String,
    },
}

impl InputError {
    /// The file the error is about.
    pub fn file(&self) -> &str {
        match self {
            InputError::Read { file, .. }
            | InputError::Parse { file, .. }
            | InputError::Field { file, .. }
            | InputError::Value { file, .. } => file,
        }
    }

    /// The field path, where the error names one.
    pub fn field(&self) -> Option<&str> {
        match self {
            InputError::Field { field, .. } | InputError::Value { field, .. } => Some(field),
            _ => None,
        }
    }
}

/// A number as a person reads it: plain for ordinary magnitudes, with an
/// exponent for very large or very small ones (`1e308`, not 309 digits).
pub fn show_number(v: f64) -> String {
    let a = v.abs();
    if v.is_finite() && a != 0.0 && !(1e-4..1e5).contains(&a) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

fn hint_suffix(hint: &str) -> String {
    if hint.is_empty() {
        String::new()
    } else {
        format!(" (hint: {hint})")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_shown_readably() {
        assert_eq!(show_number(1e308), "1e308");
        assert_eq!(show_number(1e-300), "1e-300");
        assert_eq!(show_number(40.0), "40");
        assert_eq!(show_number(0.5), "0.5");
        assert_eq!(show_number(f64::NAN), "NaN");
        assert_eq!(show_number(-1e9), "-1e9");
    }

    #[test]
    fn value_errors_name_file_field_value_reason_and_hint() {
        let e = InputError::Value {
            file: "d.toml".into(),
            field: "layer[1].thickness_mm".into(),
            value: 1e9,
            reason: "must lie in 1 ≤ x ≤ 300 mm".into(),
            hint: "thicknesses are in mm".into(),
        };
        assert_eq!(e.to_string(), "d.toml: field 'layer[1].thickness_mm': value 1e9: must lie in 1 ≤ x ≤ 300 mm (hint: thicknesses are in mm)");
        assert_eq!(e.file(), "d.toml");
        assert_eq!(e.field(), Some("layer[1].thickness_mm"));
    }
}
