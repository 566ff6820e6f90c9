//! Material files (`materials/*.toml`), stresses in kPa.
//!
//! ```toml
//! name = "MAT3"
//! description = "medium foam"
//! density_kg_m3 = 50
//! viscosity_pa_s = 2000
//! [law]
//! kind = "analytic"          # σ = A_m(1 − exp(−(E/A_m) ε (1−ε)^m)) + B (ε/(1−ε))^n
//! a_m_kpa = 24
//! e_kpa = 192
//! m = 2
//! b_kpa = 3.6
//! n = 2.5
//! # or: kind = "tabulated", strain = [...], stress_kpa = [...]
//! ```

use super::{field_err, parse_toml, positive, read_text, InputError};
use crate::materials::{AnalyticLaw, Material, MaterialLibrary, StressStrainLaw, TabulatedLaw};
use serde::Deserialize;
use std::path::Path;

/// The materials the binary embeds: `(file name, text)`.
pub const EMBEDDED_MATERIALS: &[(&str, &str)] = &[
    ("MAT1.toml", include_str!("../../materials/MAT1.toml")),
    ("MAT2.toml", include_str!("../../materials/MAT2.toml")),
    ("MAT3.toml", include_str!("../../materials/MAT3.toml")),
];

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Raw {
    name: String,
    #[serde(default)]
    description: String,
    density_kg_m3: f64,
    viscosity_pa_s: f64,
    law: RawLaw,
}

#[derive(Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
enum RawLaw {
    Analytic { a_m_kpa: f64, e_kpa: f64, m: f64, b_kpa: f64, n: f64 },
    Tabulated { strain: Vec<f64>, stress_kpa: Vec<f64> },
}

/// Parses one material from TOML text; `file` names it in errors.
pub fn parse_material(text: &str, file: &str) -> Result<Material, InputError> {
    let r: Raw = parse_toml(text, file)?;
    if r.name.trim().is_empty() {
        return Err(field_err(file, "name", "must not be empty"));
    }
    let density = positive(file, "density_kg_m3", r.density_kg_m3)?;
    let viscosity = positive(file, "viscosity_pa_s", r.viscosity_pa_s)?;
    let law = match r.law {
        RawLaw::Analytic { a_m_kpa, e_kpa, m, b_kpa, n } => {
            let a = AnalyticLaw {
                a_m_pa: positive(file, "law.a_m_kpa", a_m_kpa)? * 1e3,
                e_pa: positive(file, "law.e_kpa", e_kpa)? * 1e3,
                m: super::non_negative(file, "law.m", m)?,
                b_pa: positive(file, "law.b_kpa", b_kpa)? * 1e3,
                n: positive(file, "law.n", n)?,
            };
            StressStrainLaw::Analytic(a)
        }
        RawLaw::Tabulated { strain, stress_kpa } => {
            let pa: Vec<f64> = stress_kpa.iter().map(|s| s * 1e3).collect();
            let t = TabulatedLaw::new(&strain, &pa)
                .map_err(|p| field_err(file, "law.strain/law.stress_kpa", p.to_string()))?;
            StressStrainLaw::Tabulated(t)
        }
    };
    if let Err(e) = law.check_monotone() {
        return Err(field_err(
            file,
            "law",
            format!("stress must increase strictly with strain; it does not at strain {e:.3}"),
        ));
    }
    Ok(Material { name: r.name, description: r.description, density_kg_m3: density, viscosity_pa_s: viscosity, law })
}

/// Loads one material file.
pub fn load_material(path: &Path) -> Result<Material, InputError> {
    parse_material(&read_text(path)?, &path.display().to_string())
}

/// The embedded library (MAT1–MAT3 of MODEL.md §2.2 and the extra seat materials).
pub fn embedded_library() -> MaterialLibrary {
    let mut lib = MaterialLibrary::new();
    for (f, text) in EMBEDDED_MATERIALS {
        lib.insert(parse_material(text, &format!("materials/{f} (embedded)")).expect("embedded material is valid"));
    }
    lib
}

/// Loads every `*.toml` in `dir` (sorted by file name) into a library.
/// Two files with the same material name are an error.
pub fn load_library_dir(dir: &Path) -> Result<MaterialLibrary, InputError> {
    let rd = std::fs::read_dir(dir)
        .map_err(|e| InputError::Read { file: dir.display().to_string(), reason: e.to_string() })?;
    let mut paths: Vec<_> = rd
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().map(|x| x == "toml").unwrap_or(false))
        .collect();
    paths.sort();
    if paths.is_empty() {
        return Err(InputError::Read { file: dir.display().to_string(), reason: "no *.toml material files".into() });
    }
    let mut lib = MaterialLibrary::new();
    for p in paths {
        let m = load_material(&p)?;
        if lib.get(&m.name).is_some() {
            return Err(field_err(&p.display().to_string(), "name", format!("material '{}' is defined twice", m.name)));
        }
        lib.insert(m);
    }
    Ok(lib)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn embedded_library_has_reference_materials() {
        let lib = embedded_library();
        for n in ["MAT1", "MAT2", "MAT3"] {
            assert!(lib.get(n).is_some(), "{n}");
        }
        let m3 = lib.get("MAT3").unwrap();
        match &m3.law {
            StressStrainLaw::Analytic(a) => {
                assert_eq!((a.a_m_pa, a.e_pa, a.m, a.b_pa, a.n), (24e3, 192e3, 2.0, 3.6e3, 2.5));
            }
            _ => panic!("MAT3 is analytic"),
        }
        assert_eq!((m3.density_kg_m3, m3.viscosity_pa_s), (50.0, 2000.0));
    }

    #[test]
    fn bad_material_files_name_field() {
        let base = "name = \"X\"\ndensity_kg_m3 = 50\nviscosity_pa_s = 2000\n[law]\nkind = \"tabulated\"\n";
        let e = parse_material(&format!("{base}strain = [0.1, 0.2, 0.15]\nstress_kpa = [1, 2, 3]\n"), "x.toml").unwrap_err();
        assert!(e.to_string().contains("x.toml") && e.to_string().contains("strictly increasing"), "{e}");
        let e = parse_material(&format!("{base}strain = [0.1, 0.2]\nstress_kpa = [-1, 2]\n"), "x.toml").unwrap_err();
        assert!(e.to_string().contains("negative"), "{e}");
        let e = parse_material(&format!("{base}strain = [0.1, 0.2, 0.3]\nstress_kpa = [1, 3, 2]\n"), "x.toml").unwrap_err();
        assert!(e.to_string().contains("decreases"), "{e}");
        let e = parse_material(&format!("{base}strain = [0.1, nan]\nstress_kpa = [1, 2]\n"), "x.toml").unwrap_err();
        assert!(e.to_string().contains("finite"), "{e}");
        let e = parse_material("name = \"X\"\nviscosity_pa_s = 2000\n[law]\nkind=\"tabulated\"\nstrain=[0.1,0.2]\nstress_kpa=[1,2]\n", "y.toml").unwrap_err();
        assert!(e.to_string().contains("y.toml") && e.to_string().contains("density_kg_m3"), "{e}");
        let e = parse_material(&format!("{base}strain = [0.1, 0.2]\nstress_kpa = [1, 2]\n").replace("50", "-5"), "z.toml").unwrap_err();
        assert!(e.to_string().contains("density_kg_m3") && e.to_string().contains("positive"), "{e}");
    }
}
