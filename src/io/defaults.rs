//! The embedded defaults, assembled in one place: the reference occupant,
//! the material library, the seven reference designs and the 25 condition
//! sets of Table 1. The files are compiled in (`designs/`, `materials/`,
//! `src/body/table1.toml`), so the binary runs anywhere, and they are the
//! user's templates. The physics modules never call up here; the report
//! ([`crate::report::prepare`]), the CLI, the tests, the benchmarks and the
//! examples do. [`design_or_reference`] and
//! [`library_or_embedded`] resolve a command-line argument to a file or to
//! the embedded default.
//!
//! ```
//! use cushion::io::defaults::{embedded_library, reference_design, reference_occupant};
//! let occupant = reference_occupant();
//! assert_eq!(occupant.seated_mass_kg, 51.6);
//! assert!(embedded_library().get("MAT3").is_some());
//! assert_eq!(reference_design("shaped-3mat").unwrap().layers.len(), 2);
//! ```

use super::design_file::parse_design;
use super::material_file::parse_material;
use super::occupant_file::parse_occupant;
use super::param_file::{load_param_file, parse_param_file};
use super::InputError;
use crate::body::{Axis, ConditionSet, ConditionSets};
use crate::cushion::Design;
use crate::materials::MaterialLibrary;
use crate::occupant::Occupant;
use std::path::Path;

/// The embedded reference occupant file (docs/model.md §2.1).
pub const REFERENCE_OCCUPANT_TOML: &str = include_str!("../../designs/occupants/reference.toml");

/// The materials the binary embeds: `(file name, text)`.
pub const EMBEDDED_MATERIALS: &[(&str, &str)] = &[
    ("MAT1.toml", include_str!("../../materials/MAT1.toml")),
    ("MAT2.toml", include_str!("../../materials/MAT2.toml")),
    ("MAT3.toml", include_str!("../../materials/MAT3.toml")),
    ("PU-SOFT.toml", include_str!("../../materials/PU-SOFT.toml")),
    ("PU-FIRM.toml", include_str!("../../materials/PU-FIRM.toml")),
    (
        "HR-TABULATED.toml",
        include_str!("../../materials/HR-TABULATED.toml"),
    ),
    (
        "VISCO-MEMORY.toml",
        include_str!("../../materials/VISCO-MEMORY.toml"),
    ),
    ("GEL-PAD.toml", include_str!("../../materials/GEL-PAD.toml")),
];

/// The seven reference cushions of docs/model.md §2.2, embedded: `(name, text)`.
pub const REFERENCE_DESIGNS: &[(&str, &str)] = &[
    ("stiff", include_str!("../../designs/stiff.toml")),
    (
        "flat-homogeneous",
        include_str!("../../designs/flat-homogeneous.toml"),
    ),
    (
        "shaped-homogeneous",
        include_str!("../../designs/shaped-homogeneous.toml"),
    ),
    ("flat-2mat", include_str!("../../designs/flat-2mat.toml")),
    (
        "shaped-2mat",
        include_str!("../../designs/shaped-2mat.toml"),
    ),
    ("flat-3mat", include_str!("../../designs/flat-3mat.toml")),
    (
        "shaped-3mat",
        include_str!("../../designs/shaped-3mat.toml"),
    ),
];

/// The embedded Table 1 data (TOML, 25 rows), the format of a user's
/// apparent-mass parameter file.
pub const TABLE1_TOML: &str = include_str!("../body/table1.toml");

/// The reference occupant of docs/model.md §2.1 (`designs/occupants/reference.toml`).
pub fn reference_occupant() -> Occupant {
    parse_occupant(
        REFERENCE_OCCUPANT_TOML,
        "designs/occupants/reference.toml (embedded)",
    )
    .expect("embedded reference occupant is valid (checked by the unit tests)")
}

/// The embedded material library (MAT1–MAT3 of docs/model.md §2.2 and the extra seat materials).
pub fn embedded_library() -> MaterialLibrary {
    let mut lib = MaterialLibrary::new();
    for (f, text) in EMBEDDED_MATERIALS {
        lib.insert(
            parse_material(text, &format!("materials/{f} (embedded)"))
                .expect("embedded material is valid (checked by the unit tests)"),
        );
    }
    lib
}

/// The names of the reference designs, in the order of docs/model.md §2.2.
pub fn reference_design_names() -> Vec<&'static str> {
    REFERENCE_DESIGNS.iter().map(|(n, _)| *n).collect()
}

/// A reference design by name (`stiff`, `flat-homogeneous`, …), or `None`.
pub fn reference_design(name: &str) -> Option<Design> {
    REFERENCE_DESIGNS
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(n, t)| {
            parse_design(t, &format!("designs/{n}.toml (embedded)"), None)
                .expect("embedded design is valid (checked by the unit tests)")
        })
}

/// The design of a command-line argument: the design file at `arg` when
/// it exists, else the reference design named `arg` (`shaped-3mat`). An
/// argument that is neither is refused, listing the reference names.
pub fn design_or_reference(arg: &str, library: &MaterialLibrary) -> Result<Design, InputError> {
    let p = Path::new(arg);
    if p.exists() {
        return super::design_file::load_design(p, library);
    }
    reference_design(arg).ok_or_else(|| InputError::Parse {
        file: arg.to_string(),
        reason: format!(
            "no such design file, and not a reference design name ({})",
            reference_design_names().join(", ")
        ),
    })
}

/// The material library of `path` (a folder of material files and
/// catalogues, or one catalogue or material file), or the embedded one
/// when `path` is `None`.
pub fn library_or_embedded(path: Option<&Path>) -> Result<MaterialLibrary, InputError> {
    match path {
        Some(p) => super::catalogue::load_library(p),
        None => Ok(embedded_library()),
    }
}

/// All seven reference designs in the order of docs/model.md §2.2.
pub fn reference_designs() -> Vec<Design> {
    REFERENCE_DESIGNS
        .iter()
        .filter_map(|(n, _)| reference_design(n))
        .collect()
}

/// The 25 embedded condition sets of Table 1.
pub fn conditions() -> ConditionSets {
    parse_param_file(TABLE1_TOML, "src/body/table1.toml (embedded)")
        .expect("the embedded Table 1 data is valid (checked by the unit tests)")
        .sets
}

/// The condition sets to use: the embedded Table 1, extended by the
/// parameter file at `path` when given (a set with the same id and axis
/// replaces the embedded one in place), or replaced by it when the file says
/// `replace_defaults = true`.
pub fn load_condition_sets(path: Option<&Path>) -> Result<ConditionSets, InputError> {
    let mut sets = conditions();
    if let Some(p) = path {
        let f = load_param_file(p)?;
        if f.replace_defaults {
            sets = f.sets;
        } else {
            sets.merge(f.sets);
        }
    }
    Ok(sets)
}

/// The Z reference row of Table 1 (m1 = 45.6 kg, m2 = 6.0 kg,
/// K_b = 45005.3 N/m, C_b = 1360 N s/m; seated mass 51.6 kg), the global
/// model the local contact model's occupant derives from (docs/model.md §2.1).
pub fn reference_z() -> ConditionSet {
    conditions()
        .get("reference", Axis::Z)
        .expect("Table 1 has a Z reference row")
        .clone()
}

/// The embedded reference occupant surface (docs/surface.md §3).
pub const REFERENCE_SURFACE_TOML: &str =
    include_str!("../../designs/occupants/reference-surface.toml");

/// The reference surface designs, embedded: `(name, text)` (docs/surface.md §4).
pub const REFERENCE_SURFACE_DESIGNS: &[(&str, &str)] = &[
    (
        "surface-stiff",
        include_str!("../../designs/surface/stiff.toml"),
    ),
    (
        "surface-flat-homogeneous",
        include_str!("../../designs/surface/flat-homogeneous.toml"),
    ),
    (
        "surface-shaped-homogeneous",
        include_str!("../../designs/surface/shaped-homogeneous.toml"),
    ),
    (
        "surface-flat-2mat",
        include_str!("../../designs/surface/flat-2mat.toml"),
    ),
    (
        "surface-shaped-2mat",
        include_str!("../../designs/surface/shaped-2mat.toml"),
    ),
    (
        "surface-flat-3mat",
        include_str!("../../designs/surface/flat-3mat.toml"),
    ),
    (
        "surface-shaped-3mat",
        include_str!("../../designs/surface/shaped-3mat.toml"),
    ),
    (
        "surface-tuberosity-insert",
        include_str!("../../designs/surface/tuberosity-insert.toml"),
    ),
];

/// The reference body shape over the strip occupant `strip`, and its default grid.
pub fn surface_shape_over(
    strip: &Occupant,
) -> (crate::surface::SurfaceShape, crate::surface::SurfaceGrid) {
    super::surface_file::parse_surface_shape(
        REFERENCE_SURFACE_TOML,
        "designs/occupants/reference-surface.toml (embedded)",
        strip,
    )
    .expect("embedded reference surface is valid (checked by the unit tests)")
}

/// The reference body shape (over [`reference_occupant`]) and its default grid.
pub fn reference_surface_shape() -> (crate::surface::SurfaceShape, crate::surface::SurfaceGrid) {
    surface_shape_over(&reference_occupant())
}

/// The reference occupant surface on the default grid (12 × 12 mm cells, half seat).
pub fn reference_surface() -> crate::surface::OccupantSurface {
    let (shape, grid) = reference_surface_shape();
    shape
        .on(grid)
        .expect("the reference surface covers cells (checked by the unit tests)")
}

/// A reference surface design by name (`surface-stiff`, `surface-shaped-3mat`, …), or `None`.
pub fn reference_surface_design(name: &str) -> Option<crate::surface::SurfaceDesign> {
    REFERENCE_SURFACE_DESIGNS
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(n, t)| {
            super::surface_file::parse_surface_design(
                t,
                &format!(
                    "designs/surface/{}.toml (embedded)",
                    n.trim_start_matches("surface-")
                ),
                None,
                &reference_design,
                Some(&embedded_library()),
            )
            .expect("embedded surface design is valid (checked by the unit tests)")
        })
}

/// The names of the reference surface designs.
pub fn reference_surface_design_names() -> Vec<&'static str> {
    REFERENCE_SURFACE_DESIGNS.iter().map(|(n, _)| *n).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_embedded_surface_files_pass_their_own_validation() {
        let s = reference_surface();
        assert_eq!((s.grid.columns, s.grid.rows), (20, 38));
        assert_eq!(s.occupant.n_columns(), 608);
        for name in reference_surface_design_names() {
            let d = reference_surface_design(name).unwrap();
            assert_eq!(d.grid, s.grid, "{name}");
            assert!(d.on(&s).is_ok(), "{name}");
        }
    }

    #[test]
    fn every_embedded_file_passes_its_own_validation() {
        let occ = reference_occupant();
        assert_eq!(occ.n_columns(), 13);
        let lib = embedded_library();
        assert_eq!(lib.len(), EMBEDDED_MATERIALS.len());
        let designs = reference_designs();
        assert_eq!(designs.len(), 7);
        assert_eq!(
            reference_design_names(),
            [
                "stiff",
                "flat-homogeneous",
                "shaped-homogeneous",
                "flat-2mat",
                "shaped-2mat",
                "flat-3mat",
                "shaped-3mat"
            ]
        );
        for (n, t) in REFERENCE_DESIGNS {
            parse_design(t, n, Some(&lib)).unwrap();
        }
        assert!(reference_design("stiff").unwrap().layers.is_empty());
        assert!(reference_design("nope").is_none());
        assert_eq!(conditions().len(), 25);
        assert_eq!(reference_z().static_mass_kg(), 51.6);
    }

    #[test]
    fn a_user_file_extends_or_replaces_the_embedded_sets() {
        use crate::body::Condition;
        use crate::io::param_file::tests::ONE;
        let dir = tempfile::tempdir().unwrap();
        let (add, same, only) = (
            dir.path().join("add.toml"),
            dir.path().join("same.toml"),
            dir.path().join("only.toml"),
        );
        std::fs::write(&add, ONE).unwrap();
        std::fs::write(&same, ONE.replace("\"me\"", "\"reference\"")).unwrap();
        std::fs::write(&only, format!("replace_defaults = true\n{ONE}")).unwrap();
        assert_eq!(load_condition_sets(None).unwrap().len(), 25);
        let all = load_condition_sets(Some(&add)).unwrap();
        assert_eq!(all.len(), 26);
        assert_eq!(all.get("me", Axis::Z).unwrap().condition, Condition::Custom);
        let all = load_condition_sets(Some(&same)).unwrap();
        assert_eq!(all.len(), 25);
        assert_eq!(
            all.get("reference", Axis::Z).unwrap().m1_kg,
            40.0,
            "the user's row replaces Table 1's 45.6 kg"
        );
        assert_eq!(
            all.get("reference", Axis::X).unwrap().m1_kg,
            conditions().get("reference", Axis::X).unwrap().m1_kg
        );
        let all = load_condition_sets(Some(&only)).unwrap();
        assert_eq!(all.ids(), ["me"]);
        let e = load_condition_sets(Some(&dir.path().join("missing.toml")))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("missing.toml") && e.contains("cannot read"),
            "{e}"
        );
    }
}
