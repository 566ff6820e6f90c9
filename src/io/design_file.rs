//! Design files (`designs/*.toml`), thicknesses in mm.
//!
//! ```toml
//! name = "shaped-3mat"
//! description = "..."
//! geometry = "shaped"            # or "flat"; shaped adds D_i0 to the top layer
//! [[layer]]                      # top first; none = stiff seat
//! thickness_mm = 40              # one value, or one per column
//! materials = ["MAT1", "MAT1", "MAT1", "MAT1", "MAT2", "MAT2", "MAT2", "MAT2",
//!              "MAT1", "MAT1", "MAT1", "MAT1", "MAT1"]
//! [[layer]]
//! thickness_mm = 40
//! material = "MAT3"              # the same material in every column
//! ```

use super::{field_err, parse_toml, read_text, InputError};
use crate::cushion::{Design, Geometry, LayerSpec};
use crate::materials::MaterialLibrary;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The seven reference cushions of MODEL.md §2.2, embedded: `(name, text)`.
pub const REFERENCE_DESIGNS: &[(&str, &str)] = &[
    ("stiff", include_str!("../../designs/stiff.toml")),
    ("flat-homogeneous", include_str!("../../designs/flat-homogeneous.toml")),
    ("shaped-homogeneous", include_str!("../../designs/shaped-homogeneous.toml")),
    ("flat-2mat", include_str!("../../designs/flat-2mat.toml")),
    ("shaped-2mat", include_str!("../../designs/shaped-2mat.toml")),
    ("flat-3mat", include_str!("../../designs/flat-3mat.toml")),
    ("shaped-3mat", include_str!("../../designs/shaped-3mat.toml")),
];

#[derive(Deserialize, Serialize)]
#[serde(untagged)]
enum OneOrMany<T> {
    One(T),
    Many(Vec<T>),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLayer {
    thickness_mm: OneOrMany<f64>,
    #[serde(default)]
    material: Option<String>,
    #[serde(default)]
    materials: Option<Vec<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Raw {
    name: String,
    #[serde(default)]
    description: String,
    geometry: Geometry,
    #[serde(default)]
    layer: Vec<RawLayer>,
}

/// Number of columns a design file describes (the reference occupant's).
pub const DESIGN_COLUMNS: usize = 13;

/// Parses a design. `library`, when given, is checked for every material name.
pub fn parse_design(text: &str, file: &str, library: Option<&MaterialLibrary>) -> Result<Design, InputError> {
    let r: Raw = parse_toml(text, file)?;
    let n = DESIGN_COLUMNS;
    if r.layer.len() > 2 {
        return Err(field_err(file, "layer", format!("at most 2 layers, found {}", r.layer.len())));
    }
    let mut layers = Vec::new();
    for (l, raw) in r.layer.into_iter().enumerate() {
        let tag = |f: &str| format!("layer[{}].{f}", l + 1);
        let th: Vec<f64> = match raw.thickness_mm {
            OneOrMany::One(t) => vec![t; n],
            OneOrMany::Many(v) => v,
        };
        if th.len() != n {
            return Err(field_err(file, &tag("thickness_mm"), format!("needs 1 or {n} values, found {}", th.len())));
        }
        for (i, &t) in th.iter().enumerate() {
            if !t.is_finite() || t <= 0.0 {
                return Err(field_err(
                    file,
                    &tag("thickness_mm"),
                    format!("column {}: {t} mm must be positive and finite", i + 1),
                ));
            }
        }
        let mats = match (raw.material, raw.materials) {
            (Some(m), None) => vec![m; n],
            (None, Some(v)) => v,
            (Some(_), Some(_)) => {
                return Err(field_err(file, &tag("material"), "give either 'material' or 'materials', not both"))
            }
            (None, None) => return Err(field_err(file, &tag("materials"), "missing: give 'material' or 'materials'")),
        };
        if mats.len() != n {
            return Err(field_err(file, &tag("materials"), format!("needs {n} names, found {}", mats.len())));
        }
        if let Some(lib) = library {
            for (i, m) in mats.iter().enumerate() {
                if lib.get(m).is_none() {
                    return Err(field_err(
                        file,
                        &tag("materials"),
                        format!("column {}: unknown material '{m}' (library has: {})", i + 1, lib.names().join(", ")),
                    ));
                }
            }
        }
        layers.push(LayerSpec { materials: mats, thickness_m: th.iter().map(|t| t * 1e-3).collect() });
    }
    Ok(Design { name: r.name, description: r.description, geometry: r.geometry, layers })
}

/// Loads a design file, checking its materials against `library`.
pub fn load_design(path: &Path, library: &MaterialLibrary) -> Result<Design, InputError> {
    parse_design(&read_text(path)?, &path.display().to_string(), Some(library))
}

/// A reference design by name (`stiff`, `flat-homogeneous`, …).
pub fn reference_design(name: &str) -> Option<Design> {
    REFERENCE_DESIGNS
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(n, t)| parse_design(t, &format!("designs/{n}.toml (embedded)"), None).expect("embedded design is valid"))
}

/// All seven reference designs in MODEL.md order.
pub fn reference_designs() -> Vec<Design> {
    REFERENCE_DESIGNS.iter().map(|(n, _)| reference_design(n).unwrap()).collect()
}

/// Writes a design as TOML text that [`parse_design`] reads back (thicknesses in mm).
pub fn design_to_toml(d: &Design) -> String {
    let mut s = format!(
        "name = {:?}\ndescription = {:?}\ngeometry = \"{}\"\n",
        d.name,
        d.description,
        d.geometry.as_str()
    );
    for layer in &d.layers {
        let th: Vec<String> = layer.thickness_m.iter().map(|t| format!("{}", (t * 1e3 * 1e6).round() / 1e6)).collect();
        let ms: Vec<String> = layer.materials.iter().map(|m| format!("{m:?}")).collect();
        s.push_str(&format!("\n[[layer]]\nthickness_mm = [{}]\nmaterials = [{}]\n", th.join(", "), ms.join(", ")));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reference_designs_parse_and_round_trip() {
        let lib = MaterialLibrary::embedded();
        for d in reference_designs() {
            let text = design_to_toml(&d);
            let back = parse_design(&text, "rt", Some(&lib)).unwrap();
            assert_eq!(back.layers.len(), d.layers.len());
            for (a, b) in back.layers.iter().zip(&d.layers) {
                assert_eq!(a.materials, b.materials);
                for (x, y) in a.thickness_m.iter().zip(&b.thickness_m) {
                    assert!((x - y).abs() < 1e-12);
                }
            }
        }
        let d = reference_design("shaped-3mat").unwrap();
        assert_eq!(d.layers[0].materials[4], "MAT2");
        assert_eq!(d.layers[0].materials[3], "MAT1");
        assert_eq!(d.layers[0].materials[8], "MAT1");
        assert_eq!(d.layers[1].materials, vec!["MAT3".to_string(); 13]);
    }

    #[test]
    fn bad_designs_name_the_field() {
        let lib = MaterialLibrary::embedded();
        let e = parse_design("name='x'\ngeometry='flat'\n[[layer]]\nthickness_mm=40\nmaterial='FOO'\n", "d.toml", Some(&lib)).unwrap_err();
        assert!(e.to_string().contains("d.toml") && e.to_string().contains("unknown material 'FOO'"), "{e}");
        let e = parse_design("name='x'\ngeometry='flat'\n[[layer]]\nthickness_mm=[40,40]\nmaterial='MAT1'\n", "d.toml", Some(&lib)).unwrap_err();
        assert!(e.to_string().contains("layer[1].thickness_mm"), "{e}");
        let e = parse_design("name='x'\ngeometry='flat'\n[[layer]]\nthickness_mm=-4\nmaterial='MAT1'\n", "d.toml", Some(&lib)).unwrap_err();
        assert!(e.to_string().contains("positive"), "{e}");
        let e = parse_design("name='x'\ngeometry='round'\n", "d.toml", Some(&lib)).unwrap_err();
        assert!(e.to_string().contains("geometry") || e.to_string().contains("round"), "{e}");
        let e = parse_design("name='x'\ngeometry='flat'\n[[layer]]\nmaterial='MAT1'\n", "d.toml", Some(&lib)).unwrap_err();
        assert!(e.to_string().contains("thickness_mm"), "{e}");
    }
}
