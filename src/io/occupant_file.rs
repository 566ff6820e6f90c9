//! Occupant files (`designs/occupants/*.toml`), lengths in mm. Every number
//! is checked against its physical range in [`crate::io::limits`].

use super::limits::*;
use super::range::check_count;
use super::{field_err, parse_toml, read_text, InputError};
use crate::occupant::{Occupant, TissueColumn};
use serde::Deserialize;
use std::path::Path;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Raw {
    name: String,
    seated_mass_kg: f64,
    strip_fraction: f64,
    mass_ratio: f64,
    upper_body_fn_hz: f64,
    upper_body_zeta: f64,
    column_pitch_mm: f64,
    column_depth_mm: f64,
    tissue_exponent_r: f64,
    tissue_damping_ns_per_m: f64,
    thickness_mm: Vec<f64>,
    clearance_mm: Vec<f64>,
    f0_n: Vec<f64>,
}

/// Parses an occupant from TOML text; `file` names it in errors.
pub fn parse_occupant(text: &str, file: &str) -> Result<Occupant, InputError> {
    let r: Raw = parse_toml(text, file)?;
    if r.name.trim().is_empty() {
        return Err(field_err(file, "name", "must not be empty"));
    }
    let n = r.thickness_mm.len();
    check_count(
        file,
        "thickness_mm",
        n,
        OCCUPANT_COLUMNS.0,
        OCCUPANT_COLUMNS.1,
        "values (one per column)",
    )?;
    for (field, len) in [
        ("clearance_mm", r.clearance_mm.len()),
        ("f0_n", r.f0_n.len()),
    ] {
        if len != n {
            return Err(field_err(
                file,
                field,
                format!("has {len} values but thickness_mm has {n}"),
            ));
        }
    }
    let seated_mass_kg = SEATED_MASS_KG.check(file, "seated_mass_kg", r.seated_mass_kg)?;
    let strip_fraction = STRIP_FRACTION.check(file, "strip_fraction", r.strip_fraction)?;
    let mass_ratio = MASS_RATIO.check(file, "mass_ratio", r.mass_ratio)?;
    let upper_body_fn_hz = UPPER_BODY_FN_HZ.check(file, "upper_body_fn_hz", r.upper_body_fn_hz)?;
    let upper_body_zeta = UPPER_BODY_ZETA.check(file, "upper_body_zeta", r.upper_body_zeta)?;
    let column_pitch_m = COLUMN_PITCH_MM.check(file, "column_pitch_mm", r.column_pitch_mm)? * 1e-3;
    let column_depth_m = COLUMN_DEPTH_MM.check(file, "column_depth_mm", r.column_depth_mm)? * 1e-3;
    let tissue_exponent_r =
        TISSUE_EXPONENT_R.check(file, "tissue_exponent_r", r.tissue_exponent_r)?;
    let tissue_damping_ns_per_m = TISSUE_DAMPING_NS_PER_M.check(
        file,
        "tissue_damping_ns_per_m",
        r.tissue_damping_ns_per_m,
    )?;
    TISSUE_THICKNESS_MM.check_all(file, "thickness_mm", &r.thickness_mm)?;
    CLEARANCE_MM.check_all(file, "clearance_mm", &r.clearance_mm)?;
    TISSUE_F0_N.check_all(file, "f0_n", &r.f0_n)?;
    let columns = (0..n)
        .map(|i| TissueColumn {
            thickness_m: r.thickness_mm[i] * 1e-3,
            clearance_m: r.clearance_mm[i] * 1e-3,
            f0_n: r.f0_n[i],
        })
        .collect();
    Ok(Occupant {
        name: r.name,
        seated_mass_kg,
        strip_fraction,
        mass_ratio,
        upper_body_fn_hz,
        upper_body_zeta,
        column_pitch_m,
        column_depth_m,
        tissue_exponent_r,
        tissue_damping_ns_per_m,
        columns,
    })
}

/// Loads an occupant file.
pub fn load_occupant(path: &Path) -> Result<Occupant, InputError> {
    parse_occupant(&read_text(path)?, &path.display().to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::defaults::REFERENCE_OCCUPANT_TOML;

    #[test]
    fn reference_parses_with_model_md_values() {
        let o = parse_occupant(REFERENCE_OCCUPANT_TOML, "r.toml").unwrap();
        assert_eq!(
            (o.seated_mass_kg, o.strip_fraction, o.mass_ratio),
            (51.6, 0.6, 7.6)
        );
        assert_eq!(o.columns[5].f0_n, 50.0);
        assert!((o.columns[12].thickness_m - 0.058).abs() < 1e-15);
    }

    #[test]
    fn out_of_range_values_name_field_value_and_range() {
        for (from, to, parts) in [
            (
                "seated_mass_kg = 51.6",
                "seated_mass_kg = 5000",
                &["'seated_mass_kg'", "value 5000", "20 ≤ x ≤ 250 kg"][..],
            ),
            (
                "tissue_damping_ns_per_m = 50.0",
                "tissue_damping_ns_per_m = 1e308",
                &["'tissue_damping_ns_per_m'", "value 1e308"],
            ),
            (
                "clearance_mm = [14,",
                "clearance_mm = [1e9,",
                &["'clearance_mm[1]'", "value 1e9", "0 ≤ x ≤ 150 mm"],
            ),
            (
                "thickness_mm = [40,",
                "thickness_mm = [40000,",
                &["'thickness_mm[1]'", "value 40000"],
            ),
        ] {
            let e = parse_occupant(&REFERENCE_OCCUPANT_TOML.replacen(from, to, 1), "o.toml")
                .unwrap_err()
                .to_string();
            assert!(e.starts_with("o.toml: "), "{e}");
            for p in parts {
                assert!(e.contains(p), "{p}: {e}");
            }
        }
    }
}
