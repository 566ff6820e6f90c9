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

use super::limits::{LAYER_THICKNESS_MM, MAX_LAYERS};
use super::{field_err, parse_toml, read_text, InputError};
use crate::cushion::{Design, Geometry, LayerSpec};
use crate::materials::MaterialLibrary;
use serde::de::{self, Deserializer, SeqAccess, Visitor};
use serde::Deserialize;
use std::path::Path;

/// A layer's `thickness_mm`: one number for every column, or one per column.
enum Thickness {
    One(f64),
    Many(Vec<f64>),
}

impl<'de> Deserialize<'de> for Thickness {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Thickness;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                write!(f, "a thickness in mm (a number such as 40) or a list of {DESIGN_COLUMNS} numbers, one per column")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<Thickness, E> {
                Ok(Thickness::One(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Thickness, E> {
                Ok(Thickness::One(v as f64))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Thickness, E> {
                Ok(Thickness::One(v as f64))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Thickness, A::Error> {
                let mut v = Vec::new();
                while let Some(x) = seq.next_element::<f64>()? {
                    if v.len() > 10 * DESIGN_COLUMNS {
                        return Err(de::Error::custom(format!(
                            "more than {} values; give 1 or {DESIGN_COLUMNS}",
                            10 * DESIGN_COLUMNS
                        )));
                    }
                    v.push(x);
                }
                Ok(Thickness::Many(v))
            }
        }
        d.deserialize_any(V)
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLayer {
    thickness_mm: Thickness,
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
    stiff_seat: bool,
    #[serde(default)]
    layer: Vec<RawLayer>,
}

/// Number of columns a design file describes (the reference occupant's).
pub const DESIGN_COLUMNS: usize = 13;

/// Parses a design. `library`, when given, is checked for every material name.
///
/// Checks: 1 or 2 layers, or none with `stiff_seat = true` (the stiff seat
/// plate); each thickness in [`LAYER_THICKNESS_MM`]; 1 or 13 thicknesses and
/// materials per layer; known materials.
pub fn parse_design(
    text: &str,
    file: &str,
    library: Option<&MaterialLibrary>,
) -> Result<Design, InputError> {
    let r: Raw = parse_toml(text, file)?;
    let n = DESIGN_COLUMNS;
    if r.name.trim().is_empty() {
        return Err(field_err(file, "name", "must not be empty"));
    }
    if r.layer.len() > MAX_LAYERS {
        return Err(field_err(
            file,
            "layer",
            format!("at most {MAX_LAYERS} layers, found {}", r.layer.len()),
        ));
    }
    match (r.layer.is_empty(), r.stiff_seat) {
        (true, false) => {
            return Err(field_err(
                file,
                "layer",
                "no [[layer]] tables: a cushion needs 1 or 2 layers (top first); for the stiff seat plate without a cushion write `stiff_seat = true`",
            ))
        }
        (false, true) => {
            return Err(field_err(file, "stiff_seat", "is true but the design has [[layer]] tables: the stiff seat has no cushion layers"))
        }
        _ => {}
    }
    let mut layers = Vec::new();
    for (l, raw) in r.layer.into_iter().enumerate() {
        let tag = |f: &str| format!("layer[{}].{f}", l + 1);
        let th: Vec<f64> = match raw.thickness_mm {
            Thickness::One(t) => {
                LAYER_THICKNESS_MM.check(file, &tag("thickness_mm"), t)?;
                vec![t; n]
            }
            Thickness::Many(v) => {
                if v.len() != n {
                    return Err(field_err(
                        file,
                        &tag("thickness_mm"),
                        format!("needs 1 or {n} values, found {}", v.len()),
                    ));
                }
                LAYER_THICKNESS_MM.check_all(file, &tag("thickness_mm"), &v)?;
                v
            }
        };
        let mats = match (raw.material, raw.materials) {
            (Some(m), None) => vec![m; n],
            (None, Some(v)) => v,
            (Some(_), Some(_)) => {
                return Err(field_err(
                    file,
                    &tag("material"),
                    "give either 'material' or 'materials', not both",
                ))
            }
            (None, None) => {
                return Err(field_err(
                    file,
                    &tag("materials"),
                    "missing: give 'material' or 'materials'",
                ))
            }
        };
        if mats.len() != n {
            return Err(field_err(
                file,
                &tag("materials"),
                format!("needs {n} names, found {}", mats.len()),
            ));
        }
        if let Some(lib) = library {
            for (i, m) in mats.iter().enumerate() {
                if lib.get(m).is_none() {
                    return Err(field_err(
                        file,
                        &tag("materials"),
                        format!(
                            "column {}: unknown material '{m}' (library has: {})",
                            i + 1,
                            lib.names().join(", ")
                        ),
                    ));
                }
            }
        }
        layers.push(LayerSpec {
            materials: mats,
            thickness_m: th.iter().map(|t| t * 1e-3).collect(),
        });
    }
    Ok(Design {
        name: r.name,
        description: r.description,
        geometry: r.geometry,
        layers,
    })
}

/// Loads a design file, checking its materials against `library`.
pub fn load_design(path: &Path, library: &MaterialLibrary) -> Result<Design, InputError> {
    parse_design(
        &read_text(path)?,
        &path.display().to_string(),
        Some(library),
    )
}

/// A TOML basic string for `s`, escaped as TOML requires.
fn toml_string(s: &str) -> String {
    toml::Value::String(s.to_string()).to_string()
}

/// Writes a design as TOML text that [`parse_design`] reads back (thicknesses in mm).
pub fn design_to_toml(d: &Design) -> String {
    let mut s = format!(
        "name = {}\ndescription = {}\ngeometry = \"{}\"\n",
        toml_string(&d.name),
        toml_string(&d.description),
        d.geometry.as_str()
    );
    if d.layers.is_empty() {
        s.push_str("stiff_seat = true\n");
    }
    for layer in &d.layers {
        let th: Vec<String> = layer
            .thickness_m
            .iter()
            .map(|t| format!("{}", (t * 1e3 * 1e6).round() / 1e6))
            .collect();
        let ms: Vec<String> = layer.materials.iter().map(|m| toml_string(m)).collect();
        s.push_str(&format!(
            "\n[[layer]]\nthickness_mm = [{}]\nmaterials = [{}]\n",
            th.join(", "),
            ms.join(", ")
        ));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::io::defaults::{embedded_library, reference_design, reference_designs};

    #[test]
    fn reference_designs_parse_and_round_trip() {
        let lib = embedded_library();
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
        let lib = embedded_library();
        let e = parse_design(
            "name='x'\ngeometry='flat'\n[[layer]]\nthickness_mm=40\nmaterial='FOO'\n",
            "d.toml",
            Some(&lib),
        )
        .unwrap_err();
        assert!(
            e.to_string().contains("d.toml") && e.to_string().contains("unknown material 'FOO'"),
            "{e}"
        );
        let e = parse_design(
            "name='x'\ngeometry='flat'\n[[layer]]\nthickness_mm=[40,40]\nmaterial='MAT1'\n",
            "d.toml",
            Some(&lib),
        )
        .unwrap_err();
        assert!(e.to_string().contains("layer[1].thickness_mm"), "{e}");
        let e = parse_design(
            "name='x'\ngeometry='flat'\n[[layer]]\nthickness_mm=-4\nmaterial='MAT1'\n",
            "d.toml",
            Some(&lib),
        )
        .unwrap_err();
        assert!(
            e.to_string().contains("value -4") && e.to_string().contains("1 ≤ x ≤ 300 mm"),
            "{e}"
        );
        let e = parse_design("name='x'\ngeometry='round'\n", "d.toml", Some(&lib)).unwrap_err();
        assert!(
            e.to_string().contains("geometry") || e.to_string().contains("round"),
            "{e}"
        );
        let e = parse_design(
            "name='x'\ngeometry='flat'\n[[layer]]\nmaterial='MAT1'\n",
            "d.toml",
            Some(&lib),
        )
        .unwrap_err();
        assert!(e.to_string().contains("thickness_mm"), "{e}");
    }

    #[test]
    fn thickness_shapes_and_stiff_seat_rule() {
        let e = parse_design(
            "name='x'\ngeometry='flat'\n[[layer]]\nthickness_mm='40'\nmaterial='MAT1'\n",
            "d.toml",
            None,
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("field 'layer[1].thickness_mm'")
                && e.contains("a number such as 40) or a list of 13 numbers"),
            "{e}"
        );
        assert!(!e.contains("untagged"), "{e}");
        let e = parse_design(
            "name='x'\ngeometry='flat'\n[[layer]]\nthickness_mm=[40,'a']\nmaterial='MAT1'\n",
            "d.toml",
            None,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("field 'layer[1].thickness_mm[2]'"), "{e}");
        let e = parse_design("name='x'\ngeometry='flat'\n", "d.toml", None)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("no [[layer]] tables") && e.contains("stiff_seat = true"),
            "{e}"
        );
        let d = parse_design(
            "name='plate'\ngeometry='flat'\nstiff_seat=true\n",
            "d.toml",
            None,
        )
        .unwrap();
        assert!(d.layers.is_empty());
        assert_eq!(parse_design(&design_to_toml(&d), "rt", None).unwrap(), d);
        // Names with control characters and quotes survive the round trip.
        let mut odd = reference_design("flat-2mat").unwrap();
        odd.name = "a\u{1b}\"b\\".into();
        odd.description = "tab\there".into();
        assert_eq!(
            parse_design(&design_to_toml(&odd), "rt", None).unwrap(),
            odd
        );
    }
}
