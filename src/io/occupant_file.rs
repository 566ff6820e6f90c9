//! Occupant files (`designs/occupants/*.toml`), lengths in mm.

use super::{field_err, non_negative, parse_toml, positive, read_text, InputError};
use crate::occupant::{Occupant, TissueColumn};
use serde::Deserialize;
use std::path::Path;

/// The embedded reference occupant (MODEL.md §2.1).
pub const REFERENCE_OCCUPANT_TOML: &str = include_str!("../../designs/occupants/reference.toml");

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
    let n = r.thickness_mm.len();
    if n == 0 {
        return Err(field_err(file, "thickness_mm", "needs one value per column"));
    }
    for (field, len) in [("clearance_mm", r.clearance_mm.len()), ("f0_n", r.f0_n.len())] {
        if len != n {
            return Err(field_err(file, field, format!("has {len} values but thickness_mm has {n}")));
        }
    }
    let strip_fraction = positive(file, "strip_fraction", r.strip_fraction)?;
    if strip_fraction > 1.0 {
        return Err(field_err(file, "strip_fraction", format!("{strip_fraction} must not exceed 1")));
    }
    let mut columns = Vec::with_capacity(n);
    for i in 0..n {
        columns.push(TissueColumn {
            thickness_m: positive(file, &format!("thickness_mm[{}]", i + 1), r.thickness_mm[i])? * 1e-3,
            clearance_m: non_negative(file, &format!("clearance_mm[{}]", i + 1), r.clearance_mm[i])? * 1e-3,
            f0_n: positive(file, &format!("f0_n[{}]", i + 1), r.f0_n[i])?,
        });
    }
    Ok(Occupant {
        name: r.name,
        seated_mass_kg: positive(file, "seated_mass_kg", r.seated_mass_kg)?,
        strip_fraction,
        mass_ratio: positive(file, "mass_ratio", r.mass_ratio)?,
        upper_body_fn_hz: positive(file, "upper_body_fn_hz", r.upper_body_fn_hz)?,
        upper_body_zeta: positive(file, "upper_body_zeta", r.upper_body_zeta)?,
        column_pitch_m: positive(file, "column_pitch_mm", r.column_pitch_mm)? * 1e-3,
        column_depth_m: positive(file, "column_depth_mm", r.column_depth_mm)? * 1e-3,
        tissue_exponent_r: positive(file, "tissue_exponent_r", r.tissue_exponent_r)?,
        tissue_damping_ns_per_m: positive(file, "tissue_damping_ns_per_m", r.tissue_damping_ns_per_m)?,
        columns,
    })
}

/// Loads an occupant file.
pub fn load_occupant(path: &Path) -> Result<Occupant, InputError> {
    parse_occupant(&read_text(path)?, &path.display().to_string())
}
