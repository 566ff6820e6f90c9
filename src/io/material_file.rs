//! Material files (`materials/*.toml`), stresses in kPa.
//!
//! ```toml
//! name = "MAT3"
//! description = "medium foam"
//! density_kg_m3 = 50
//! viscosity_pa_s = 2000
//! source = "representative"  # or "measured", "datasheet" (default: representative)
//! reference = "docs/model.md §2.2 reference case"
//! [law]
//! kind = "analytic"          # σ = A_m(1 − exp(−(E/A_m) ε (1−ε)^m)) + B (ε/(1−ε))^n
//! a_m_kpa = 24
//! e_kpa = 192
//! m = 2
//! b_kpa = 3.6
//! n = 2.5
//! # or: kind = "tabulated", strain = [...], stress_kpa = [...]
//! ```

use super::limits::*;
use super::range::check_count;
use super::{field_err, parse_toml, read_text, InputError};
use crate::materials::tabulated::TableProblem;
use crate::materials::{AnalyticLaw, Material, Source, StressStrainLaw, TabulatedLaw};
use serde::Deserialize;
use std::path::Path;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Raw {
    name: String,
    #[serde(default)]
    description: String,
    density_kg_m3: f64,
    viscosity_pa_s: f64,
    #[serde(default)]
    source: Source,
    #[serde(default)]
    reference: String,
    law: RawLaw,
}

/// The `[law]` table, read as one flat table so that an error inside it
/// names its full path (`law.e_kpa`; an internally tagged enum would
/// report only `law`). [`RawLaw::into_kind`] checks that the fields match
/// the `kind`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLaw {
    kind: LawKind,
    a_m_kpa: Option<f64>,
    e_kpa: Option<f64>,
    m: Option<f64>,
    b_kpa: Option<f64>,
    n: Option<f64>,
    strain: Option<Vec<f64>>,
    stress_kpa: Option<Vec<f64>>,
}

#[derive(Deserialize, Clone, Copy)]
#[serde(rename_all = "lowercase")]
enum LawKind {
    Analytic,
    Tabulated,
}

/// The law's fields for its kind.
enum LawFields {
    Analytic {
        a_m_kpa: f64,
        e_kpa: f64,
        m: f64,
        b_kpa: f64,
        n: f64,
    },
    Tabulated {
        strain: Vec<f64>,
        stress_kpa: Vec<f64>,
    },
}

impl RawLaw {
    fn into_kind(self, file: &str) -> Result<LawFields, InputError> {
        let analytic = [
            ("a_m_kpa", self.a_m_kpa.is_some()),
            ("e_kpa", self.e_kpa.is_some()),
            ("m", self.m.is_some()),
            ("b_kpa", self.b_kpa.is_some()),
            ("n", self.n.is_some()),
        ];
        let tabulated = [
            ("strain", self.strain.is_some()),
            ("stress_kpa", self.stress_kpa.is_some()),
        ];
        // (field name, whether the file gives it), for each kind of law.
        type Fields<'a> = &'a [(&'a str, bool)];
        let (kind, own, other): (&str, Fields, Fields) = match self.kind {
            LawKind::Analytic => ("analytic", &analytic, &tabulated),
            LawKind::Tabulated => ("tabulated", &tabulated, &analytic),
        };
        if let Some((f, _)) = other.iter().find(|f| f.1) {
            return Err(field_err(
                file,
                &format!("law.{f}"),
                format!("not a field of a law of kind = \"{kind}\""),
            ));
        }
        if let Some((f, _)) = own.iter().find(|f| !f.1) {
            let names: Vec<&str> = own.iter().map(|f| f.0).collect();
            return Err(field_err(
                file,
                &format!("law.{f}"),
                format!(
                    "missing: a law of kind = \"{kind}\" needs {}",
                    names.join(", ")
                ),
            ));
        }
        let v = |x: Option<f64>| x.expect("checked above");
        Ok(match self.kind {
            LawKind::Analytic => LawFields::Analytic {
                a_m_kpa: v(self.a_m_kpa),
                e_kpa: v(self.e_kpa),
                m: v(self.m),
                b_kpa: v(self.b_kpa),
                n: v(self.n),
            },
            LawKind::Tabulated => LawFields::Tabulated {
                strain: self.strain.expect("checked above"),
                stress_kpa: self.stress_kpa.expect("checked above"),
            },
        })
    }
}

/// Parses one material from TOML text; `file` names it in errors.
pub fn parse_material(text: &str, file: &str) -> Result<Material, InputError> {
    let r: Raw = parse_toml(text, file)?;
    if r.name.trim().is_empty() {
        return Err(field_err(file, "name", "must not be empty"));
    }
    let density = DENSITY_KG_M3.check(file, "density_kg_m3", r.density_kg_m3)?;
    let viscosity = VISCOSITY_PA_S.check(file, "viscosity_pa_s", r.viscosity_pa_s)?;
    let law = match r.law.into_kind(file)? {
        LawFields::Analytic {
            a_m_kpa,
            e_kpa,
            m,
            b_kpa,
            n,
        } => {
            let a = AnalyticLaw {
                a_m_pa: PLATEAU_KPA.check(file, "law.a_m_kpa", a_m_kpa)? * 1e3,
                e_pa: MODULUS_KPA.check(file, "law.e_kpa", e_kpa)? * 1e3,
                m: PLATEAU_EXPONENT_M.check(file, "law.m", m)?,
                b_pa: DENSIFICATION_KPA.check(file, "law.b_kpa", b_kpa)? * 1e3,
                n: DENSIFICATION_EXPONENT_N.check(file, "law.n", n)?,
            };
            StressStrainLaw::Analytic(a)
        }
        LawFields::Tabulated { strain, stress_kpa } => {
            check_table(file, &strain, &stress_kpa)?;
            let pa: Vec<f64> = stress_kpa.iter().map(|s| s * 1e3).collect();
            let t = TabulatedLaw::new(&strain, &pa).map_err(|p| {
                let field = match p {
                    TableProblem::StrainNotIncreasing(i) | TableProblem::NegativeStrain(i) => {
                        format!("law.strain[{}]", i + 1)
                    }
                    TableProblem::NegativeStress(i) | TableProblem::StressDecreasing(i) => {
                        format!("law.stress_kpa[{}]", i + 1)
                    }
                    TableProblem::NotFinite(i) => format!("law[{}]", i + 1),
                    TableProblem::FlatEnd => "law.stress_kpa".to_string(),
                    TableProblem::TooFewPoints | TableProblem::LengthMismatch => {
                        "law.strain".to_string()
                    }
                };
                field_err(file, &field, p.to_string())
            })?;
            StressStrainLaw::Tabulated(t)
        }
    };
    if let Err(e) = law.check_monotone() {
        let h = 1e-3;
        let (s0, s1) = (law.stress(e - h) / 1e3, law.stress(e) / 1e3);
        let hint = match law {
            StressStrainLaw::Analytic(_) => {
                "; the densification term B (ε/(1−ε))^n must outweigh the fall of the plateau term (raise b_kpa or n, or lower m)"
            }
            StressStrainLaw::Tabulated(_) => "",
        };
        return Err(field_err(
            file,
            "law",
            format!(
                "stress must increase strictly with strain on 0 < ε ≤ 0.95; it does not at strain {e:.3} \
                 (σ({:.3}) = {s0:.4} kPa, σ({e:.3}) = {s1:.4} kPa){hint}",
                e - h
            ),
        ));
    }
    Ok(Material {
        name: r.name,
        description: r.description,
        density_kg_m3: density,
        viscosity_pa_s: viscosity,
        law,
        source: r.source,
        reference: r.reference,
    })
}

/// Checks a table's lists before interpolation, naming the list and the
/// point (1-based) of the first problem: equal lengths, 2 to 1000 points,
/// strains in [`TABLE_STRAIN`] (`0 ≤ ε < 1`), stresses in
/// [`TABLE_STRESS_KPA`]. Monotonicity is checked by [`TabulatedLaw::new`].
fn check_table(file: &str, strain: &[f64], stress_kpa: &[f64]) -> Result<(), InputError> {
    if strain.len() != stress_kpa.len() {
        return Err(field_err(
            file,
            "law.stress_kpa",
            format!(
                "has {} values but law.strain has {}",
                stress_kpa.len(),
                strain.len()
            ),
        ));
    }
    if strain.len() < TABLE_POINTS.0 {
        return Err(field_err(
            file,
            "law.strain",
            "needs at least two (strain, stress) points",
        ));
    }
    check_count(
        file,
        "law.strain",
        strain.len(),
        TABLE_POINTS.0,
        TABLE_POINTS.1,
        "points",
    )?;
    TABLE_STRAIN.check_all(file, "law.strain", strain)?;
    TABLE_STRESS_KPA.check_all(file, "law.stress_kpa", stress_kpa)?;
    Ok(())
}

/// Loads one material file.
pub fn load_material(path: &Path) -> Result<Material, InputError> {
    parse_material(&read_text(path)?, &path.display().to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::defaults::{embedded_library, EMBEDDED_MATERIALS};

    #[test]
    fn embedded_library_has_reference_materials() {
        let lib = embedded_library();
        for n in ["MAT1", "MAT2", "MAT3"] {
            assert!(lib.get(n).is_some(), "{n}");
        }
        let m3 = lib.get("MAT3").unwrap();
        match &m3.law {
            StressStrainLaw::Analytic(a) => {
                assert_eq!(
                    (a.a_m_pa, a.e_pa, a.m, a.b_pa, a.n),
                    (24e3, 192e3, 2.0, 3.6e3, 2.5)
                );
            }
            _ => panic!("MAT3 is analytic"),
        }
        assert_eq!((m3.density_kg_m3, m3.viscosity_pa_s), (50.0, 2000.0));
    }

    /// A type error inside `[law]` names the full path, a duplicate key its
    /// full path too, and fields of the other kind are refused by name.
    #[test]
    fn law_errors_give_the_full_field_path() {
        let head =
            "name = \"X\"\ndensity_kg_m3 = 50\nviscosity_pa_s = 2000\n[law]\nkind = \"analytic\"\n";
        let law = "a_m_kpa = 24\nm = 2\nb_kpa = 3.6\nn = 2.5\n";
        let e = parse_material(&format!("{head}{law}e_kpa = \"192\"\n"), "m.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("m.toml") && e.contains("line 10") && e.contains("field 'law.e_kpa'"),
            "{e}"
        );
        let e = parse_material(&format!("{head}{law}e_kpa = 1\ne_kpa = 2\n"), "m.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("line 11") && e.contains("duplicate key 'law.e_kpa'"),
            "{e}"
        );
        let e = parse_material(&format!("{head}{law}"), "m.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("'law.e_kpa'") && e.contains("missing"), "{e}");
        let e = parse_material(&format!("{head}{law}e_kpa = 1\nstrain = [0.1]\n"), "m.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("'law.strain'") && e.contains("not a field"),
            "{e}"
        );
        let e = parse_material(&format!("{head}{law}e_kpa = 1\nbogus = 1\n"), "m.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("bogus"), "{e}");
    }

    #[test]
    fn bad_material_files_name_field() {
        let base = "name = \"X\"\ndensity_kg_m3 = 50\nviscosity_pa_s = 2000\n[law]\nkind = \"tabulated\"\n";
        let e = parse_material(
            &format!("{base}strain = [0.1, 0.2, 0.15]\nstress_kpa = [1, 2, 3]\n"),
            "x.toml",
        )
        .unwrap_err();
        assert!(
            e.to_string().contains("x.toml") && e.to_string().contains("strictly increasing"),
            "{e}"
        );
        let e = parse_material(
            &format!("{base}strain = [0.1, 0.2]\nstress_kpa = [-1, 2]\n"),
            "x.toml",
        )
        .unwrap_err();
        assert!(
            e.to_string().contains("'law.stress_kpa[1]'") && e.to_string().contains("value -1"),
            "{e}"
        );
        let e = parse_material(
            &format!("{base}strain = [0.1, 1.5]\nstress_kpa = [1, 2]\n"),
            "x.toml",
        )
        .unwrap_err();
        assert!(
            e.to_string().contains("'law.strain[2]'")
                && e.to_string().contains("value 1.5")
                && e.to_string().contains("0 ≤ x < 1"),
            "{e}"
        );
        let e = parse_material(
            &format!("{base}strain = [0.1, 0.2, 0.3]\nstress_kpa = [1, 3, 2]\n"),
            "x.toml",
        )
        .unwrap_err();
        assert!(e.to_string().contains("decreases"), "{e}");
        let e = parse_material(
            &format!("{base}strain = [0.1, nan]\nstress_kpa = [1, 2]\n"),
            "x.toml",
        )
        .unwrap_err();
        assert!(e.to_string().contains("finite"), "{e}");
        let e = parse_material("name = \"X\"\nviscosity_pa_s = 2000\n[law]\nkind=\"tabulated\"\nstrain=[0.1,0.2]\nstress_kpa=[1,2]\n", "y.toml").unwrap_err();
        assert!(
            e.to_string().contains("y.toml") && e.to_string().contains("density_kg_m3"),
            "{e}"
        );
        let e = parse_material(
            &format!("{base}strain = [0.1, 0.2]\nstress_kpa = [1, 2]\n").replace("50", "-5"),
            "z.toml",
        )
        .unwrap_err();
        assert!(
            e.to_string().contains("density_kg_m3") && e.to_string().contains("value -5"),
            "{e}"
        );
    }

    #[test]
    fn table_errors_name_the_list_and_point() {
        let base = "name = \"X\"\ndensity_kg_m3 = 50\nviscosity_pa_s = 2000\n[law]\nkind = \"tabulated\"\n";
        let e = parse_material(
            &format!("{base}strain = [0.1, 0.2, 0.3]\nstress_kpa = [1, nan, 3]\n"),
            "x.toml",
        )
        .unwrap_err();
        assert!(
            e.to_string().contains("'law.stress_kpa[2]'") && e.to_string().contains("finite"),
            "{e}"
        );
        let e = parse_material(
            &format!("{base}strain = [0.1, 0.2, 0.3]\nstress_kpa = [1, 3]\n"),
            "x.toml",
        )
        .unwrap_err();
        assert!(
            e.to_string().contains("has 2 values but law.strain has 3"),
            "{e}"
        );
        let e = parse_material(
            &format!("{base}strain = [0.1, 0.3, 0.2]\nstress_kpa = [1, 2, 3]\n"),
            "x.toml",
        )
        .unwrap_err();
        assert!(e.to_string().contains("'law.strain[3]'"), "{e}");
        let e = parse_material(
            &format!("{base}strain = [0.1, 0.2, 0.3]\nstress_kpa = [1, 3, 2]\n"),
            "x.toml",
        )
        .unwrap_err();
        assert!(e.to_string().contains("'law.stress_kpa[3]'"), "{e}");
        // An analytic law whose plateau falls faster than densification rises.
        let e = parse_material(
            "name='Y'\ndensity_kg_m3=50\nviscosity_pa_s=2000\n[law]\nkind='analytic'\na_m_kpa=40\ne_kpa=320\nm=6\nb_kpa=0.001\nn=2.5\n",
            "y.toml",
        )
        .unwrap_err();
        assert!(
            e.to_string().contains("y.toml")
                && e.to_string().contains("'law'")
                && e.to_string().contains("raise b_kpa"),
            "{e}"
        );
    }

    #[test]
    fn library_materials_have_the_stated_character() {
        let lib = embedded_library();
        assert_eq!(lib.len(), EMBEDDED_MATERIALS.len());
        assert_eq!(
            lib.len(),
            8,
            "keep the embedded library small: the design search enumerates it"
        );
        for m in lib.materials() {
            assert!(m.law.check_monotone().is_ok(), "{}", m.name);
            assert!(!m.description.is_empty(), "{}", m.name);
        }
        let s = |n: &str, e: f64| lib.get(n).unwrap().law.stress(e);
        for k in 1..=95 {
            let e = k as f64 / 100.0;
            assert!(
                s("PU-SOFT", e) < s("MAT2", e),
                "PU-SOFT softer than the softest reference foam at {e}"
            );
            assert!(
                s("PU-FIRM", e) > s("MAT1", e),
                "PU-FIRM firmer than the firmest reference foam at {e}"
            );
        }
        // Tabulated curves pass through their points (kPa → Pa).
        assert!((s("HR-TABULATED", 0.5) - 23.6e3).abs() < 1e-6);
        assert!((s("GEL-PAD", 0.8) - 165e3).abs() < 1e-6);
        assert!(matches!(
            lib.get("HR-TABULATED").unwrap().law,
            StressStrainLaw::Tabulated(_)
        ));
        let reference_eta = lib.get("MAT3").unwrap().viscosity_pa_s;
        let visco = lib.get("VISCO-MEMORY").unwrap();
        assert!(visco.viscosity_pa_s >= 4.0 * reference_eta && visco.density_kg_m3 >= 70.0);
        let gel = lib.get("GEL-PAD").unwrap();
        assert!(gel.viscosity_pa_s >= 10.0 * reference_eta && gel.density_kg_m3 >= 900.0);
    }
}
