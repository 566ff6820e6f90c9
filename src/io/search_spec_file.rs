//! The search spec file (TOML; `designs/search-default.toml`, the whole
//! seat, is the embedded default and `designs/search-strip.toml` the
//! embedded strip search): text into a [`SearchSpec`] ([`parse_spec`]), which
//! [`validate_spec`] checks value by value and turns into a [`ValidSpec`].
//!
//! Keys of earlier spec versions are refused with how to migrate; every
//! other error names the file, the line and the field path
//! ([`crate::io::parse_toml`]). [`resolve_paths`] makes the paths a spec
//! names (`materials_dir`, `occupant`, `population.file`) relative to the
//! spec's own folder.

use super::{field_err, parse_toml, read_text, InputError};
use crate::materials::MaterialLibrary;
use crate::search::spec::{
    PopulationObjective, SearchSpec, ValidSpec, MAX_NONLINEAR_POINTS, PERCENTILE_RANGE,
};
use std::path::Path;

/// The embedded default spec (`designs/search-default.toml`): what
/// `cushion search` runs with no spec, the whole seat (a surface search on
/// every material of the library).
pub const DEFAULT_SPEC_TOML: &str = include_str!("../../designs/search-default.toml");

/// The embedded strip spec (`designs/search-strip.toml`): the paper's
/// 48 mm strip, flat and shaped, every material of the library, a material
/// per column, its five best designs swept nonlinearly.
pub const STRIP_SPEC_TOML: &str = include_str!("../../designs/search-strip.toml");

/// A small spec (MAT1–MAT3, shaped, two layers) used by the tests and as a template.
pub const SMALL_SPEC_TOML: &str = include_str!("../../designs/search-small.toml");

/// How the embedded default spec is named in messages.
pub const DEFAULT_SPEC_NAME: &str = "designs/search-default.toml (embedded)";

/// How the embedded strip spec is named in messages.
pub const STRIP_SPEC_NAME: &str = "designs/search-strip.toml (embedded)";

/// Keys of earlier spec versions, with what to do instead.
const MIGRATIONS: &[(&str, &str)] = &[
    ("space.exhaustive_limit", "remove it: the exact stage needs no enumeration limit"),
    ("stochastic", "remove the [stochastic] table: the exact stage proves the static optimum, so annealing is no longer run"),
    ("fidelity.exact_survivors", "rename it fidelity.candidates (the best family optima handed to the dynamic stages)"),
    ("fidelity.max_linear", "remove it: every candidate gets the linearised response"),
];

/// Parses a spec from TOML text; `file` names it in errors. Keys of earlier
/// spec versions are refused with how to migrate. Validate the result with
/// [`validate_spec`] before use.
pub fn parse_spec(text: &str, file: &str) -> Result<SearchSpec, InputError> {
    if let Ok(v) = text.parse::<toml::Table>() {
        for (key, hint) in MIGRATIONS {
            let mut node: Option<&toml::Value> = None;
            let mut table = Some(&v);
            for part in key.split('.') {
                node = table.and_then(|t| t.get(part));
                table = node.and_then(|n| n.as_table());
            }
            if node.is_some() {
                return Err(field_err(
                    file,
                    key,
                    format!("is from an earlier spec version; {hint}"),
                ));
            }
        }
        if v.get("space")
            .and_then(|s| s.get("assignment"))
            .and_then(|a| a.as_str())
            == Some("free")
        {
            return Err(field_err(
                file,
                "space.assignment",
                "\"free\" is from an earlier spec version; write \"per-column\" (a material per column in each layer)",
            ));
        }
    }
    parse_toml(text, file)
}

/// Reads and parses the spec file at `path` (paths inside it not yet resolved).
pub fn load_spec(path: &Path) -> Result<SearchSpec, InputError> {
    parse_spec(&read_text(path)?, &path.display().to_string())
}

/// The embedded default spec, the whole seat (not yet validated).
pub fn default_spec() -> SearchSpec {
    parse_spec(DEFAULT_SPEC_TOML, DEFAULT_SPEC_NAME).expect("embedded spec parses")
}

/// The embedded strip spec (not yet validated).
pub fn strip_spec() -> SearchSpec {
    parse_spec(STRIP_SPEC_TOML, STRIP_SPEC_NAME).expect("embedded spec parses")
}

/// Makes the relative paths of `spec` (`materials_dir`, `occupant`,
/// `population.file`) relative to `spec_file`'s folder, as a spec file's
/// paths are meant. Absolute paths are kept.
pub fn resolve_paths(spec: &mut SearchSpec, spec_file: &Path) {
    let Some(base) = spec_file.parent() else {
        return;
    };
    for field in [&mut spec.materials_dir, &mut spec.occupant] {
        if let Some(rel) = field.as_ref().filter(|p| Path::new(p).is_relative()) {
            *field = Some(base.join(rel).display().to_string());
        }
    }
    if let Some(p) = spec.population.as_mut().filter(|p| p.file.is_relative()) {
        p.file = base.join(&p.file);
    }
}

fn err(file: &str, field: &str, reason: impl Into<String>) -> InputError {
    field_err(file, field, reason)
}

fn in_range(
    file: &str,
    field: &str,
    v: f64,
    lo: f64,
    hi: f64,
    unit: &str,
) -> Result<(), InputError> {
    if !(v.is_finite() && v >= lo && v <= hi) {
        return Err(err(
            file,
            field,
            format!("{v} {unit} is outside the allowed range {lo}–{hi} {unit}"),
        ));
    }
    Ok(())
}

fn count_in(file: &str, field: &str, v: usize, lo: usize, hi: usize) -> Result<(), InputError> {
    if v < lo || v > hi {
        return Err(err(
            file,
            field,
            format!("{v} is outside the allowed range {lo}–{hi}"),
        ));
    }
    Ok(())
}

/// Most points of the linear frequency grid.
const MAX_GRID_POINTS: f64 = super::range::MAX_GRID_POINTS as f64;

fn grid(
    file: &str,
    prefix: &str,
    min: f64,
    max: f64,
    step: f64,
    most: f64,
) -> Result<(), InputError> {
    in_range(file, &format!("{prefix}_f_min_hz"), min, 0.01, 1000.0, "Hz")?;
    in_range(file, &format!("{prefix}_f_max_hz"), max, 0.01, 1000.0, "Hz")?;
    in_range(
        file,
        &format!("{prefix}_f_step_hz"),
        step,
        1e-4,
        100.0,
        "Hz",
    )?;
    if max < min {
        return Err(err(
            file,
            &format!("{prefix}_f_max_hz"),
            format!("{max} Hz is below {prefix}_f_min_hz = {min} Hz"),
        ));
    }
    let points = (max - min) / step + 1.0;
    if points > most {
        return Err(err(
            file,
            &format!("{prefix}_f_step_hz"),
            format!("{step} Hz gives {points:.0} frequencies from {min} to {max} Hz; at most {most:.0} are allowed (use a larger step)"),
        ));
    }
    Ok(())
}

/// Checks every value of `spec` against its documented range (docs/search.md,
/// "Spec fields"; docs/inputs.md) and the material names against `library`,
/// and returns the spec as a [`ValidSpec`]. `file` names the spec in errors.
pub fn validate_spec(
    spec: SearchSpec,
    file: &str,
    library: &MaterialLibrary,
) -> Result<ValidSpec, InputError> {
    check(&spec, file, library)?;
    Ok(ValidSpec(spec))
}

/// Most entries of each list of a spec (`space.geometry`, …), as
/// `(field, most)`; docs/inputs.md lists them. A list longer than its
/// maximum, or with an entry twice, is refused before any other check.
pub const LIST_LIMITS: &[(&str, usize)] = &[
    ("space.geometry", 2),
    ("space.layers", 2),
    ("space.set_sizes", 3),
    ("space.materials", 100),
    ("space.upper_thickness_mm", 100),
    ("space.lower_thickness_mm", 100),
];

/// Checks one spec list against its entry in [`LIST_LIMITS`] and for
/// duplicates, naming the field and the duplicated value.
fn check_list<T: PartialEq>(
    file: &str,
    field: &str,
    items: &[T],
    show: impl Fn(&T) -> String,
) -> Result<(), InputError> {
    let most = LIST_LIMITS
        .iter()
        .find(|(f, _)| *f == field)
        .map(|l| l.1)
        .expect("every spec list has a limit");
    if items.len() > most {
        return Err(err(
            file,
            field,
            format!("{} entries; at most {most} are allowed", items.len()),
        ));
    }
    for (i, a) in items.iter().enumerate() {
        if let Some(j) = items[..i].iter().position(|b| b == a) {
            return Err(err(
                file,
                field,
                format!(
                    "{} appears twice (entries {} and {}); give each value once",
                    show(a),
                    j + 1,
                    i + 1
                ),
            ));
        }
    }
    Ok(())
}

/// The surface search's fields (docs/search.md, "The surface search"):
/// the assignment rule fits the space, the regions limits, the grid. The
/// occupant and the fit of a piece on the seat are checked when the
/// occupant surface is loaded
/// ([`crate::io::surface_search_file::load_search_surface`]).
fn check_surface(spec: &SearchSpec, file: &str) -> Result<(), InputError> {
    use crate::search::spec::AssignmentRule;
    let s = &spec.space;
    if s.is_surface() {
        if s.assignment == AssignmentRule::Zones {
            return Err(err(
                file,
                "space.assignment",
                "\"zones\" are runs of the strip's columns from the centre line outward; a surface search takes \"per-column\" (a material per cell) or \"regions\" (pieces)",
            ));
        }
        if spec.population.is_some() && s.geometry.contains(&crate::cushion::Geometry::Shaped) {
            return Err(err(
                file,
                "space.geometry",
                "\"shaped\" with [population] on a surface: a shaped top follows one occupant's clearance, and the members' bodies differ; search geometry = [\"flat\"] for a population of occupant surfaces",
            ));
        }
        if let Some(g) = &s.grid {
            crate::io::surface_search_file::spec_grid(file, g)?;
        }
    }
    if s.assignment == AssignmentRule::Regions {
        if !s.is_surface() {
            return Err(err(
                file,
                "space.assignment",
                "\"regions\" are pieces of a surface design: set space.surface = true (or give [space.grid])",
            ));
        }
        if s.max_pieces == 0 {
            return Err(err(
                file,
                "space.max_pieces",
                "0: every layer is at least one piece (K ≥ 1)",
            ));
        }
        count_in(file, "space.max_pieces", s.max_pieces, 1, 1000)?;
        in_range(
            file,
            "space.min_piece_mm",
            s.min_piece_mm,
            1.0,
            2000.0,
            "mm",
        )?;
    }
    Ok(())
}

fn check(spec: &SearchSpec, file: &str, library: &MaterialLibrary) -> Result<(), InputError> {
    if spec.name.trim().is_empty() {
        return Err(err(
            file,
            "name",
            "must not be empty: give the search a name",
        ));
    }
    {
        let s = &spec.space;
        check_list(file, "space.geometry", &s.geometry, |g| {
            format!("\"{}\"", g.as_str())
        })?;
        check_list(file, "space.layers", &s.layers, |v| v.to_string())?;
        check_list(file, "space.set_sizes", &s.set_sizes, |v| v.to_string())?;
        check_list(file, "space.materials", &s.materials, |m| format!("'{m}'"))?;
        let mm = |v: &f64| format!("{} mm", crate::io::show_number(*v));
        check_list(file, "space.upper_thickness_mm", &s.upper_thickness_mm, mm)?;
        check_list(file, "space.lower_thickness_mm", &s.lower_thickness_mm, mm)?;
        if s.geometry.is_empty() {
            return Err(err(
                file,
                "space.geometry",
                "empty: give \"flat\" and/or \"shaped\"",
            ));
        }
        if s.layers.is_empty() || s.layers.iter().any(|&l| l != 1 && l != 2) {
            return Err(err(
                file,
                "space.layers",
                format!("{:?}: each entry must be 1 or 2", s.layers),
            ));
        }
        if s.set_sizes.is_empty() || s.set_sizes.iter().any(|&k| !(1..=3).contains(&k)) {
            return Err(err(
                file,
                "space.set_sizes",
                format!("{:?}: each entry must be 1, 2 or 3", s.set_sizes),
            ));
        }
        for (i, m) in s.materials.iter().enumerate() {
            if library.get(m).is_none() {
                return Err(err(
                    file,
                    &format!("space.materials[{i}]"),
                    format!(
                        "unknown material '{m}' (library has: {})",
                        library.names().join(", ")
                    ),
                ));
            }
        }
        let n_mat = if s.materials.is_empty() {
            library.len()
        } else {
            s.materials.len()
        };
        if n_mat == 0 {
            return Err(err(
                file,
                "space.materials",
                "the material library is empty",
            ));
        }
        if s.set_sizes.iter().all(|&k| k > n_mat) {
            return Err(err(
                file,
                "space.set_sizes",
                format!(
                    "{:?}: no set of that size can be drawn from {n_mat} materials",
                    s.set_sizes
                ),
            ));
        }
        for (field, v) in [
            ("space.upper_thickness_mm", &s.upper_thickness_mm),
            ("space.lower_thickness_mm", &s.lower_thickness_mm),
        ] {
            if v.is_empty() {
                return Err(err(file, field, "empty: give at least one thickness"));
            }
            for (i, &t) in v.iter().enumerate() {
                in_range(file, &format!("{field}[{i}]"), t, 1.0, 300.0, "mm")?;
            }
        }
        count_in(file, "space.max_zones", s.max_zones, 1, 13)?;
        check_surface(spec, file)?;
        in_range(file, "space.depth_mm", s.depth_mm, 48.0, 1000.0, "mm")?;
        let c = &spec.constraints;
        if !(c.max_foam_strain.is_finite() && c.max_foam_strain > 0.0 && c.max_foam_strain < 1.0) {
            return Err(err(
                file,
                "constraints.max_foam_strain",
                format!("{} must lie in (0, 1)", c.max_foam_strain),
            ));
        }
        in_range(
            file,
            "constraints.max_sink_mm",
            c.max_sink_mm,
            1.0,
            1000.0,
            "mm",
        )?;
        in_range(
            file,
            "constraints.max_total_height_mm",
            c.max_total_height_mm,
            1.0,
            1000.0,
            "mm",
        )?;
        let o = &spec.objectives;
        for (f, v) in [
            ("objectives.static_pmr", o.static_pmr),
            ("objectives.static_cv", o.static_cv),
            ("objectives.dynamic_pmr", o.dynamic_pmr),
            ("objectives.resonance", o.resonance),
            ("objectives.peak_force", o.peak_force),
            ("objectives.sink", o.sink),
            ("objectives.seat", o.seat),
        ] {
            in_range(file, f, v, 0.0, 1e6, "")?;
        }
        if o.static_pmr + o.static_cv + o.sink == 0.0 {
            return Err(err(
                file,
                "objectives",
                "at least one static weight (static_pmr, static_cv, sink) must be positive: the static part bounds the score",
            ));
        }
        if crate::comfort::spectra::Iso7096Class::parse(&o.seat_class).is_err() {
            return Err(err(
                file,
                "objectives.seat_class",
                format!(
                    "'{}' is not an ISO 7096 input class; use EM1 … EM9",
                    o.seat_class
                ),
            ));
        }
        let fi = &spec.fidelity;
        count_in(file, "fidelity.candidates", fi.candidates, 1, 100_000)?;
        in_range(
            file,
            "fidelity.candidate_tolerance_pmr",
            fi.candidate_tolerance_pmr,
            0.0,
            100.0,
            "",
        )?;
        grid(
            file,
            "fidelity.linear",
            fi.linear_f_min_hz,
            fi.linear_f_max_hz,
            fi.linear_f_step_hz,
            MAX_GRID_POINTS,
        )?;
        if fi.linear_f_max_hz <= fi.linear_f_min_hz {
            return Err(err(
                file,
                "fidelity.linear_f_max_hz",
                "must exceed linear_f_min_hz",
            ));
        }
        grid(
            file,
            "fidelity.nonlinear",
            fi.nonlinear_f_min_hz,
            fi.nonlinear_f_max_hz,
            fi.nonlinear_f_step_hz,
            MAX_NONLINEAR_POINTS,
        )?;
        if fi.nonlinear_refine_hz != 0.0 {
            in_range(
                file,
                "fidelity.nonlinear_refine_hz",
                fi.nonlinear_refine_hz,
                0.001,
                fi.nonlinear_f_step_hz,
                "Hz",
            )?;
        }
        let sm = &spec.smooth;
        count_in(file, "smooth.top", sm.top, 0, 1000)?;
        in_range(
            file,
            "smooth.lambda_n2_per_mm2",
            sm.lambda_n2_per_mm2,
            0.0,
            1e9,
            "N²/mm²",
        )?;
        in_range(
            file,
            "smooth.min_thickness_mm",
            sm.min_thickness_mm,
            1.0,
            300.0,
            "mm",
        )?;
        in_range(
            file,
            "smooth.max_thickness_mm",
            sm.max_thickness_mm,
            1.0,
            300.0,
            "mm",
        )?;
        in_range(
            file,
            "smooth.slope_limit_mm",
            sm.slope_limit_mm,
            0.01,
            300.0,
            "mm",
        )?;
        count_in(file, "smooth.max_iterations", sm.max_iterations, 0, 1000)?;
        if sm.max_thickness_mm <= sm.min_thickness_mm {
            return Err(err(
                file,
                "smooth.max_thickness_mm",
                "must exceed min_thickness_mm",
            ));
        }
        count_in(file, "top_k", spec.top_k, 1, 1000)?;
        if let Some(k) = spec.fidelity.nonlinear_top_k {
            count_in(file, "fidelity.nonlinear_top_k", k, 0, spec.top_k)?;
        }
        count_in(file, "ranking_size", spec.ranking_size, spec.top_k, 100_000)?;
        if let Some(p) = &spec.population {
            if p.file.as_os_str().is_empty() {
                return Err(err(
                    file,
                    "population.file",
                    "empty: give the population file's path",
                ));
            }
            in_range(file, "population.gap", p.gap, 1e-6, 1.0, "")?;
            count_in(file, "population.max_nodes", p.max_nodes, 1, 100_000_000)?;
            if let PopulationObjective::Percentile(v) = p.objective {
                let (lo, hi) = PERCENTILE_RANGE;
                if !(v.is_finite() && v >= lo && v <= hi) {
                    return Err(InputError::Value {
                        file: file.to_string(),
                        field: "population.objective".into(),
                        value: v,
                        reason: format!("the percentile is outside the allowed range {lo} ≤ P ≤ {hi}"),
                        hint: "use \"percentile:90\" for the 90th percentile, \"worst\" for the worst occupant".into(),
                    });
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    fn invalid(text: &str) -> String {
        let lib = crate::io::defaults::embedded_library();
        validate_spec(parse_spec(text, "s.toml").unwrap(), "s.toml", &lib)
            .unwrap_err()
            .to_string()
    }

    #[test]
    fn embedded_specs_validate() {
        let lib = crate::io::defaults::embedded_library();
        for spec in [default_spec(), strip_spec()] {
            let v = validate_spec(spec.clone(), "embedded", &lib).unwrap();
            assert_eq!(v.space.depth_mm, 450.0);
            assert_eq!(v.into_inner(), spec);
        }
        validate_spec(parse_spec(SMALL_SPEC_TOML, "small").unwrap(), "small", &lib).unwrap();
    }

    /// `cushion search` with no spec runs the whole seat: a per-cell
    /// surface search on the reference occupant surface over every material
    /// of the library, which is `designs/search-surface.toml` with
    /// `materials = []`; it validates against the embedded library.
    #[test]
    fn the_default_spec_is_the_whole_seat_on_every_library_material() {
        use crate::search::spec::AssignmentRule;
        let lib = crate::io::defaults::embedded_library();
        let spec = default_spec();
        assert!(spec.space.is_surface(), "the default is a surface search");
        assert!(spec.space.grid.is_none(), "on the occupant's own grid");
        assert!(spec.occupant.is_none() && spec.materials_dir.is_none());
        assert!(spec.space.materials.is_empty(), "every library material");
        assert_eq!(
            crate::search::space::allowed_materials(&spec.space, &lib).len(),
            lib.len()
        );
        assert_eq!(spec.space.geometry, vec![crate::cushion::Geometry::Flat]);
        assert_eq!(spec.space.layers, vec![1, 2]);
        assert_eq!(spec.space.assignment, AssignmentRule::PerColumn);
        assert_eq!(spec.nonlinear_top_k(), 0, "linear fidelity by default");
        let v = validate_spec(spec.clone(), DEFAULT_SPEC_NAME, &lib).unwrap();
        assert!(v.space.is_surface());
        let mut surface = parse_spec(
            include_str!("../../designs/search-surface.toml"),
            "search-surface.toml",
        )
        .unwrap();
        assert_eq!(surface.space.materials, ["MAT1", "MAT2", "MAT3"]);
        surface.name = spec.name.clone();
        surface.space.materials.clear();
        assert_eq!(
            surface, spec,
            "the default is search-surface.toml on the whole library"
        );
    }

    /// `designs/search-strip.toml` is the strip search of the paper's
    /// strip: not a surface, flat and shaped, one and two layers of 40 mm, a
    /// material per column, sets of 2 and 3 of every library material, its
    /// five best designs swept nonlinearly.
    #[test]
    fn the_strip_spec_is_the_strip_search() {
        use crate::search::spec::AssignmentRule;
        let spec = strip_spec();
        assert_eq!(spec.name, "strip");
        assert!(!spec.space.is_surface());
        assert_eq!(
            spec.space.geometry,
            vec![
                crate::cushion::Geometry::Flat,
                crate::cushion::Geometry::Shaped
            ]
        );
        assert_eq!(spec.space.layers, vec![1, 2]);
        assert!(spec.space.materials.is_empty());
        assert_eq!(spec.space.set_sizes, vec![2, 3]);
        assert_eq!(spec.space.upper_thickness_mm, vec![40.0]);
        assert_eq!(spec.space.lower_thickness_mm, vec![40.0]);
        assert_eq!(spec.space.assignment, AssignmentRule::PerColumn);
        assert_eq!((spec.top_k, spec.nonlinear_top_k()), (5, 5));
        assert_ne!(spec, default_spec());
        // Its every value is the built-in default (docs/inputs.md): a spec
        // that names only what it changes changes it from the strip search.
        assert_eq!(parse_spec("name = \"strip\"\n", "s.toml").unwrap(), spec);
    }

    #[test]
    fn validation_errors_name_file_field_and_reason() {
        let e = invalid("[space]\nlayers = [3]\n");
        assert!(e.contains("s.toml") && e.contains("space.layers"), "{e}");
        assert!(invalid("[space]\nmaterials = ['FOAMX']\n").contains("unknown material 'FOAMX'"));
        assert!(invalid("[constraints]\nmax_foam_strain = 1.5\n")
            .contains("constraints.max_foam_strain"));
        let e = invalid("[objectives]\nseat_class = 'EM42'\n");
        assert!(
            e.contains("s.toml") && e.contains("objectives.seat_class") && e.contains("EM42"),
            "{e}"
        );
        assert!(invalid("[fidelity]\nnonlinear_f_step_hz = 1e-9\n")
            .contains("fidelity.nonlinear_f_step_hz"));
        assert!(invalid("[fidelity]\nlinear_f_step_hz = 1e-308\n")
            .contains("fidelity.linear_f_step_hz"));
        let e = parse_spec("[fidelity]\nnonlinear_method = 'fast'\n", "s.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("s.toml") && e.contains("fidelity.nonlinear_method") && e.contains("fast"),
            "{e}"
        );
        let ok = parse_spec("[fidelity]\nnonlinear_method = 'sweep'\n", "s.toml").unwrap();
        assert_eq!(
            ok.fidelity.nonlinear_method,
            crate::contact::nonlinear_peak::PeakMethod::Sweep
        );
        let e = invalid("[space]\nlower_thickness_mm = [40, 1e9]\n");
        assert!(
            e.contains("space.lower_thickness_mm[1]") && e.contains("1000000000"),
            "{e}"
        );
    }

    /// Each list has a maximum length and refuses duplicates, naming the
    /// field and the value (a `geometry` of 100 000 entries ran for minutes).
    #[test]
    fn spec_lists_have_limits_and_no_duplicates() {
        let long = format!(
            "[space]\ngeometry = [{}]\n",
            vec!["'flat'"; 100_000].join(",")
        );
        let e = invalid(&long);
        assert!(
            e.contains("s.toml")
                && e.contains("'space.geometry'")
                && e.contains("100000 entries; at most 2"),
            "{e}"
        );
        for (text, field, value) in [
            (
                "[space]\ngeometry = ['flat', 'flat']\n",
                "space.geometry",
                "\"flat\" appears twice",
            ),
            (
                "[space]\nlayers = [1, 1]\n",
                "space.layers",
                "1 appears twice",
            ),
            (
                "[space]\nset_sizes = [2, 1, 2]\n",
                "space.set_sizes",
                "2 appears twice (entries 1 and 3)",
            ),
            (
                "[space]\nmaterials = ['MAT1', 'MAT1']\n",
                "space.materials",
                "'MAT1' appears twice",
            ),
            (
                "[space]\nupper_thickness_mm = [40, 60, 40.0]\n",
                "space.upper_thickness_mm",
                "40 mm appears twice",
            ),
            (
                "[space]\nlower_thickness_mm = [20, 20]\n",
                "space.lower_thickness_mm",
                "20 mm appears twice",
            ),
        ] {
            let e = invalid(text);
            assert!(
                e.contains(&format!("'{field}'")) && e.contains(value),
                "{field}: {e}"
            );
        }
        let e = invalid("name = ''\n");
        assert!(
            e.contains("s.toml") && e.contains("'name'") && e.contains("must not be empty"),
            "{e}"
        );
        assert!(invalid("name = '  '\n").contains("'name'"));
    }

    /// docs/inputs.md gives every list limit in a row naming its field.
    #[test]
    fn docs_list_limits_match_the_code() {
        let doc = include_str!("../../docs/inputs.md");
        for (field, most) in LIST_LIMITS {
            assert!(
                doc.lines().any(|l| l == format!("| `{field}` | {most} |")),
                "docs/inputs.md has no row for `{field}` with {most}"
            );
        }
    }

    #[test]
    fn population_is_validated() {
        use crate::search::spec::PopulationSpec;
        let lib = crate::io::defaults::embedded_library();
        let mut spec = strip_spec();
        assert!(spec.population.is_none());
        spec.population = Some(PopulationSpec {
            file: PathBuf::new(),
            objective: PopulationObjective::Mean,
            gap: 1e-3,
            max_nodes: 1000,
        });
        let e = validate_spec(spec.clone(), "s.toml", &lib)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("s.toml") && e.contains("population.file") && e.contains("empty"),
            "{e}"
        );
        spec.population = Some(PopulationSpec {
            file: "p.toml".into(),
            objective: PopulationObjective::Percentile(150.0),
            gap: 1e-3,
            max_nodes: 1000,
        });
        let e = validate_spec(spec.clone(), "s.toml", &lib).unwrap_err();
        assert_eq!(e.field(), Some("population.objective"));
        assert!(matches!(e, InputError::Value { value, .. } if value == 150.0));
        spec.population = Some(PopulationSpec {
            file: "p.toml".into(),
            objective: PopulationObjective::Percentile(90.0),
            gap: 1e-3,
            max_nodes: 1000,
        });
        assert!(validate_spec(spec.clone(), "s.toml", &lib).is_ok());
        for (gap, nodes, field) in [
            (0.0, 1000, "population.gap"),
            (2.0, 1000, "population.gap"),
            (1e-3, 0, "population.max_nodes"),
        ] {
            let mut s = spec.clone();
            let p = s.population.as_mut().unwrap();
            p.gap = gap;
            p.max_nodes = nodes;
            let e = validate_spec(s, "s.toml", &lib).unwrap_err();
            assert_eq!(e.field(), Some(field), "{e}");
            assert!(e.to_string().contains("s.toml"), "{e}");
        }
    }

    #[test]
    fn embedded_specs_parse() {
        for spec in [default_spec(), strip_spec()] {
            assert_eq!(spec.space.depth_mm, 450.0);
            assert!(spec.population.is_none());
        }
        parse_spec(SMALL_SPEC_TOML, "small").unwrap();
    }

    #[test]
    fn parse_errors_name_file_line_and_field() {
        let e = parse_spec("[space]\nbogus = 1\n", "s.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("s.toml") && e.contains("bogus"), "{e}");
        let e = parse_spec("seed = 'x'\n", "s.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 1"), "{e}");
    }

    #[test]
    fn earlier_spec_versions_say_how_to_migrate() {
        for (text, field) in [
            ("[space]\nexhaustive_limit = 10\n", "space.exhaustive_limit"),
            ("[stochastic]\nchains = 2\n", "stochastic"),
            ("[space]\nassignment = 'free'\n", "space.assignment"),
            (
                "[fidelity]\nexact_survivors = 10\n",
                "fidelity.exact_survivors",
            ),
        ] {
            let e = parse_spec(text, "old.toml").unwrap_err().to_string();
            assert!(
                e.contains("old.toml") && e.contains(field) && e.contains("earlier spec version"),
                "{e}"
            );
        }
    }

    #[test]
    fn population_section() {
        let s = parse_spec(
            "[population]\nfile = 'crew.toml'\nobjective = 'percentile:90'\n",
            "s.toml",
        )
        .unwrap();
        let p = s.population.unwrap();
        assert_eq!(
            (p.file, p.objective),
            (
                PathBuf::from("crew.toml"),
                PopulationObjective::Percentile(90.0)
            )
        );
        let s = parse_spec("[population]\nfile = 'crew.toml'\n", "s.toml").unwrap();
        assert_eq!(
            s.population.unwrap().objective,
            PopulationObjective::Worst,
            "the default objective"
        );
        let s = parse_spec(
            "[population]\nfile = 'crew.toml'\nobjective = 'mean'\n",
            "s.toml",
        )
        .unwrap();
        assert_eq!(s.population.unwrap().objective, PopulationObjective::Mean);
        // Bad values: the file, the line, the field path, the value and the reason.
        let e = parse_spec(
            "seed = 1\n[population]\nfile = 'crew.toml'\nobjective = 'percentile:150'\n",
            "s.toml",
        )
        .unwrap_err()
        .to_string();
        for part in [
            "s.toml",
            "line 4",
            "population.objective",
            "percentile:150",
            "outside 1–100",
        ] {
            assert!(e.contains(part), "{part}: {e}");
        }
        let e = parse_spec(
            "[population]\nfile = 'crew.toml'\nobjective = 'median'\n",
            "s.toml",
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("population.objective")
                && e.contains("'median' is not a population objective"),
            "{e}"
        );
        let e = parse_spec("[population]\nobjective = 'mean'\n", "s.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("population") && e.contains("file"), "{e}");
        let e = parse_spec("[population]\nfile = 'a'\ncount = 3\n", "s.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("count"), "{e}");
    }

    #[test]
    fn spec_paths_are_relative_to_the_spec_folder() {
        let mut s = parse_spec(
            "materials_dir = 'lib'\noccupant = '/abs/occ.toml'\n[population]\nfile = 'crew/p.toml'\n",
            "specs/s.toml",
        )
        .unwrap();
        resolve_paths(&mut s, Path::new("specs/s.toml"));
        assert_eq!(
            s.materials_dir.as_deref(),
            Some(
                Path::new("specs")
                    .join("lib")
                    .display()
                    .to_string()
                    .as_str()
            )
        );
        assert_eq!(s.occupant.as_deref(), Some("/abs/occ.toml"));
        assert_eq!(
            s.population.unwrap().file,
            Path::new("specs").join("crew/p.toml")
        );
    }

    #[test]
    fn a_spec_round_trips_through_toml() {
        let mut s = parse_spec(
            "[population]\nfile = 'crew.toml'\nobjective = 'percentile:97.5'\n",
            "s.toml",
        )
        .unwrap();
        let text = toml::to_string(&s).unwrap();
        assert_eq!(parse_spec(&text, "again.toml").unwrap(), s);
        s.population = None;
        let text = toml::to_string(&s).unwrap();
        assert!(!text.contains("population"), "{text}");
        assert_eq!(parse_spec(&text, "again.toml").unwrap(), s);
    }
}
