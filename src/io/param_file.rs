//! Apparent-mass parameter files (TOML, the format of the embedded
//! `table1.toml`): `[[set]]` tables with `id`, `axis`, `condition`,
//! `setting`, `m1_kg`, `m2_kg`, optional `m3_kg`, `kb_n_per_m`,
//! `cb_ns_per_m`, optional `kf_n_per_m` + `cf_ns_per_m`, optional `flag`;
//! and an optional top-level `replace_defaults = true`.
//!
//! Errors name the file, the set and field, the line, the value and the
//! reason. Masses, stiffnesses and damping coefficients are checked against
//! [`BODY_MASS_KG`], [`BODY_STIFFNESS_N_PER_M`] and [`BODY_DAMPING_NS_PER_M`].

use super::limits::{BODY_DAMPING_NS_PER_M, BODY_MASS_KG, BODY_STIFFNESS_N_PER_M};
use super::range::Range;
use super::{parse_toml, read_text, InputError};
use crate::body::{Axis, Condition, ConditionSet, ConditionSets};
use serde::Deserialize;
use std::path::Path;
use toml::Spanned;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    #[serde(default)]
    replace_defaults: bool,
    #[serde(default)]
    set: Vec<RawSet>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSet {
    id: Spanned<String>,
    axis: Axis,
    #[serde(default = "custom")]
    condition: Condition,
    #[serde(default)]
    setting: String,
    m1_kg: Spanned<f64>,
    m2_kg: Spanned<f64>,
    m3_kg: Option<Spanned<f64>>,
    kb_n_per_m: Spanned<f64>,
    cb_ns_per_m: Spanned<f64>,
    kf_n_per_m: Option<Spanned<f64>>,
    cf_ns_per_m: Option<Spanned<f64>>,
    flag: Option<String>,
}

fn custom() -> Condition {
    Condition::Custom
}

/// A parsed parameter file.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamFile {
    /// `replace_defaults = true`: use only this file's sets instead of
    /// extending the embedded Table 1.
    pub replace_defaults: bool,
    /// The file's sets.
    pub sets: ConditionSets,
}

struct Ctx<'a> {
    text: &'a str,
    file: &'a str,
}

impl Ctx<'_> {
    fn line(&self, pos: usize) -> usize {
        self.text[..pos.min(self.text.len())].matches('\n').count() + 1
    }

    fn err(
        &self,
        set: &str,
        field: &str,
        pos: usize,
        reason: impl std::fmt::Display,
    ) -> InputError {
        InputError::Field {
            file: self.file.to_string(),
            field: format!("{set}.{field}"),
            reason: format!("line {}: {reason}", self.line(pos)),
        }
    }

    /// `v` checked against `range`; the error names the set, the field and the line.
    fn checked(
        &self,
        set: &str,
        field: &str,
        v: &Spanned<f64>,
        range: &Range,
    ) -> Result<f64, InputError> {
        range
            .check(self.file, &format!("{set}.{field}"), *v.get_ref())
            .map_err(|e| match e {
                InputError::Value {
                    file,
                    field,
                    value,
                    reason,
                    hint,
                } => InputError::Value {
                    file,
                    field,
                    value,
                    reason: format!("{reason} (line {})", self.line(v.span().start)),
                    hint,
                },
                other => other,
            })
    }

    fn mass(&self, set: &str, field: &str, v: &Spanned<f64>) -> Result<f64, InputError> {
        self.checked(set, field, v, &BODY_MASS_KG)
    }

    fn stiffness(&self, set: &str, field: &str, v: &Spanned<f64>) -> Result<f64, InputError> {
        self.checked(set, field, v, &BODY_STIFFNESS_N_PER_M)
    }

    fn damping(&self, set: &str, field: &str, v: &Spanned<f64>) -> Result<f64, InputError> {
        self.checked(set, field, v, &BODY_DAMPING_NS_PER_M)
    }
}

/// Parses a parameter file from TOML `text`; `file` names it in errors.
///
/// Checks: every `[[set]]` has the required fields (TOML error with its line
/// otherwise); masses, `K` and `C` in their physical ranges; `K`, `C` not both zero
/// for a moving mass; `kf_n_per_m` and `cf_ns_per_m` given together, and
/// given whenever `m3_kg` is; (id, axis) unique; at least one set.
pub fn parse_param_file(text: &str, file: &str) -> Result<ParamFile, InputError> {
    let raw: RawFile = parse_toml(text, file)?;
    let ctx = Ctx { text, file };
    if raw.set.is_empty() {
        return Err(InputError::Parse {
            file: file.to_string(),
            reason: "defines no parameter sets (expected [[set]] tables)".into(),
        });
    }
    let mut sets: Vec<ConditionSet> = Vec::with_capacity(raw.set.len());
    for (i, r) in raw.set.iter().enumerate() {
        let id = r.id.get_ref().trim().to_string();
        let name = format!("set[{}]", i + 1);
        if id.is_empty() {
            return Err(ctx.err(&name, "id", r.id.span().start, "must not be empty"));
        }
        let name = format!("set[{}] '{}' ({})", i + 1, id, r.axis);
        if sets.iter().any(|s| s.id == id && s.axis == r.axis) {
            return Err(ctx.err(
                &name,
                "id",
                r.id.span().start,
                format!(
                    "a set '{id}' for axis {} is already defined in this file",
                    r.axis
                ),
            ));
        }
        let m1 = ctx.mass(&name, "m1_kg", &r.m1_kg)?;
        let m2 = ctx.mass(&name, "m2_kg", &r.m2_kg)?;
        let m3 = r
            .m3_kg
            .as_ref()
            .map(|v| ctx.mass(&name, "m3_kg", v))
            .transpose()?;
        let kb = ctx.stiffness(&name, "kb_n_per_m", &r.kb_n_per_m)?;
        let cb = ctx.damping(&name, "cb_ns_per_m", &r.cb_ns_per_m)?;
        if kb == 0.0 && cb == 0.0 {
            return Err(ctx.err(
                &name,
                "kb_n_per_m",
                r.kb_n_per_m.span().start,
                "kb_n_per_m and cb_ns_per_m are both zero: m1 would be disconnected from the seat",
            ));
        }
        let kf = r
            .kf_n_per_m
            .as_ref()
            .map(|v| ctx.stiffness(&name, "kf_n_per_m", v))
            .transpose()?;
        let cf = r
            .cf_ns_per_m
            .as_ref()
            .map(|v| ctx.damping(&name, "cf_ns_per_m", v))
            .transpose()?;
        let id_pos = r.id.span().start;
        match (kf, cf) {
            (Some(_), None) => {
                return Err(ctx.err(
                    &name,
                    "cf_ns_per_m",
                    id_pos,
                    "missing: kf_n_per_m is given, so cf_ns_per_m is needed too",
                ))
            }
            (None, Some(_)) => {
                return Err(ctx.err(
                    &name,
                    "kf_n_per_m",
                    id_pos,
                    "missing: cf_ns_per_m is given, so kf_n_per_m is needed too",
                ))
            }
            _ => {}
        }
        if let Some(pos) = r.m3_kg.as_ref().map(|v| v.span().start) {
            match (kf, cf) {
                (None, _) => return Err(ctx.err(&name, "kf_n_per_m", pos, "missing: m3_kg is given, so kf_n_per_m and cf_ns_per_m are needed")),
                (Some(k), Some(c)) if k == 0.0 && c == 0.0 => {
                    return Err(ctx.err(&name, "kf_n_per_m", pos, "kf_n_per_m and cf_ns_per_m are both zero: m3 would be disconnected from the seat"))
                }
                _ => {}
            }
        }
        sets.push(ConditionSet {
            id,
            axis: r.axis,
            condition: r.condition,
            setting: r.setting.clone(),
            m1_kg: m1,
            m2_kg: m2,
            m3_kg: m3,
            kb_n_per_m: kb,
            cb_ns_per_m: cb,
            kf_n_per_m: kf,
            cf_ns_per_m: cf,
            flag: r.flag.clone(),
        });
    }
    Ok(ParamFile {
        replace_defaults: raw.replace_defaults,
        sets: ConditionSets::new(sets),
    })
}

/// Loads a parameter file.
pub fn load_param_file(path: &Path) -> Result<ParamFile, InputError> {
    parse_param_file(&read_text(path)?, &path.display().to_string())
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// One user set (also used by the tests of [`crate::io::defaults`]).
    pub(crate) const ONE: &str = r#"
[[set]]
id = "me"
axis = "z"
m1_kg = 40.0
m2_kg = 8.0
kb_n_per_m = 40000.0
cb_ns_per_m = 1200.0
"#;

    #[test]
    fn replace_defaults_keeps_only_the_file() {
        let text = format!("replace_defaults = true\n{ONE}");
        let f = parse_param_file(&text, "u.toml").unwrap();
        assert!(f.replace_defaults);
        assert_eq!(f.sets.len(), 1);
    }

    #[test]
    fn missing_field_names_file_field_and_line() {
        let text = ONE.replace("m2_kg = 8.0\n", "");
        let e = parse_param_file(&text, "u.toml").unwrap_err().to_string();
        assert!(
            e.starts_with("u.toml:") && e.contains("m2_kg") && e.contains("line"),
            "{e}"
        );
    }

    #[test]
    fn non_positive_mass_names_set_field_line_reason() {
        let text = ONE.replace("m1_kg = 40.0", "m1_kg = -40.0");
        let e = parse_param_file(&text, "u.toml").unwrap_err().to_string();
        assert!(
            e.contains("u.toml")
                && e.contains("m1_kg")
                && e.contains("line 5")
                && e.contains("value -40")
                && e.contains("0 < x ≤ 250 kg"),
            "{e}"
        );
        let text = ONE.replace("m2_kg = 8.0", "m2_kg = 0.0");
        assert!(parse_param_file(&text, "u.toml")
            .unwrap_err()
            .to_string()
            .contains("m2_kg"));
    }

    #[test]
    fn other_bad_sets_are_errors() {
        for (bad, needle) in [
            (
                ONE.replace("axis = \"z\"", "axis = \"w\""),
                "unknown variant",
            ),
            (
                ONE.replace("kb_n_per_m = 40000.0", "kb_n_per_m = -1.0"),
                "kb_n_per_m",
            ),
            (
                ONE.replace("cb_ns_per_m = 1200.0", "cb_ns_per_m = nan"),
                "not a finite",
            ),
            (
                ONE.replace("kb_n_per_m = 40000.0", "kb_n_per_m = 1e308"),
                "value 1e308",
            ),
            (
                ONE.replace("m1_kg = 40.0", "m1_kg = [40.0]"),
                "field 'set[1].m1_kg'",
            ),
            (format!("{ONE}m3_kg = 10.0\n"), "kf_n_per_m"),
            (format!("{ONE}kf_n_per_m = 10.0\n"), "cf_ns_per_m"),
            (format!("{ONE}{ONE}"), "already defined"),
            (ONE.replace("id = \"me\"", "id = \" \""), "empty"),
            (ONE.replace("m1_kg", "mass1_kg"), "unknown field"),
            ("replace_defaults = true\n".to_string(), "no parameter sets"),
        ] {
            let e = parse_param_file(&bad, "u.toml").unwrap_err().to_string();
            assert!(e.contains("u.toml") && e.contains(needle), "{needle}: {e}");
        }
    }
}
