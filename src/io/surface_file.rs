//! Surface files: surface designs, occupant surfaces given cell by cell, and
//! body shapes (docs/surface.md §6). Lengths in mm, pressures in kPa.
//!
//! Every surface file has a `[grid]` table:
//!
//! ```toml
//! [grid]
//! lateral_pitch_mm = 12
//! fore_aft_pitch_mm = 12
//! width_mm = 480        # the whole seat pan; a half seat models 240 mm of it
//! depth_mm = 456
//! symmetry = "half"     # or "full"
//! ```
//!
//! Per-cell grids are given inline as arrays of rows (back to front, each
//! row from the centre line outward on a half seat, from the right on a full
//! one), or as CSV files of the same layout (`*_csv = "file.csv"`, relative
//! to the TOML file). In an occupant surface `"-"` marks a cell with no body
//! above it.
//!
//! A **surface design**:
//!
//! ```toml
//! name = "tuberosity-insert"
//! geometry = "shaped"
//! [grid] ...
//! [[region]]                          # cells whose centres lie inside
//! name = "tuberosities"
//! lateral_mm = [48, 96]
//! fore_aft_mm = [72, 168]
//! [[layer]]                           # top first
//! thickness_mm = 40                   # a number, an inline grid, or thickness_csv
//! material = "MAT1"                   # a name, `materials` (inline grid) or materials_csv
//! regions = { tuberosities = "MAT2" } # overrides per region, in file order
//! ```
//!
//! or `extrude = "shaped-3mat"` (a strip design name or a strip design file):
//! the strip's layout in every row. The stiff seat is `stiff_seat = true`.

use super::design_file::parse_design;
use super::limits::*;
use super::{field_err, parse_toml, read_text, InputError};
use crate::cushion::{Design, Geometry, LayerSpec};
use crate::materials::MaterialLibrary;
use crate::occupant::{Occupant, TissueColumn};
use crate::surface::occupant::check_grid;
use crate::surface::{OccupantSurface, SurfaceDesign, SurfaceGrid, SurfaceShape, Symmetry};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Whether a TOML text is a surface file (it has a `[grid]` table).
pub fn is_surface_file(text: &str) -> bool {
    text.parse::<toml::Table>()
        .map(|t| t.get("grid").is_some_and(|g| g.is_table()))
        .unwrap_or(false)
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawGrid {
    lateral_pitch_mm: f64,
    fore_aft_pitch_mm: f64,
    width_mm: f64,
    depth_mm: f64,
    #[serde(default)]
    symmetry: Symmetry,
}

/// A whole number of pitches `extent / pitch`, or an error naming the field.
fn count(file: &str, field: &str, extent: f64, pitch: f64) -> Result<usize, InputError> {
    let n = extent / pitch;
    if !(n.is_finite() && n >= 0.5 && (n - n.round()).abs() < 1e-6) {
        return Err(field_err(
            file,
            field,
            format!(
                "{extent} mm is not a whole number of cells of {pitch} mm ({n:.4}); the seat size must be a multiple of the pitch"
            ),
        ));
    }
    Ok(n.round() as usize)
}

fn grid_of(file: &str, g: &RawGrid) -> Result<SurfaceGrid, InputError> {
    let px = CELL_PITCH_MM.check(file, "grid.lateral_pitch_mm", g.lateral_pitch_mm)?;
    let py = CELL_PITCH_MM.check(file, "grid.fore_aft_pitch_mm", g.fore_aft_pitch_mm)?;
    let w = SEAT_SIZE_MM.check(file, "grid.width_mm", g.width_mm)?;
    let d = SEAT_SIZE_MM.check(file, "grid.depth_mm", g.depth_mm)?;
    let modelled = w / g.symmetry.mirror_factor();
    let grid = SurfaceGrid {
        lateral_pitch_m: px * 1e-3,
        fore_aft_pitch_m: py * 1e-3,
        columns: count(file, "grid.width_mm", modelled, px)?,
        rows: count(file, "grid.depth_mm", d, py)?,
        symmetry: g.symmetry,
    };
    check_grid(&grid).map_err(|e| field_err(file, "grid", e.to_string()))?;
    Ok(grid)
}

/// The grid of a `[grid]` table given by its values (pitches and seat size
/// in mm), checked as a surface file's is; errors name `grid.FIELD`.
pub(crate) fn grid_from_mm(
    file: &str,
    lateral_pitch_mm: f64,
    fore_aft_pitch_mm: f64,
    width_mm: f64,
    depth_mm: f64,
    symmetry: Symmetry,
) -> Result<SurfaceGrid, InputError> {
    grid_of(
        file,
        &RawGrid {
            lateral_pitch_mm,
            fore_aft_pitch_mm,
            width_mm,
            depth_mm,
            symmetry,
        },
    )
}

/// One cell's value in a grid: a number or `"-"` (no body / not given).
#[derive(Deserialize, Clone)]
#[serde(untagged)]
enum Cell {
    Number(f64),
    Text(String),
}

/// A per-cell field: one value for every cell, an inline grid, or a CSV file.
#[derive(Deserialize)]
#[serde(untagged)]
enum RawField<T> {
    One(T),
    Rows(Vec<Vec<Cell>>),
}

/// Reads a CSV grid `path` (relative to `base`) into rows of cells.
fn read_csv_grid(base: Option<&Path>, rel: &str) -> Result<(String, Vec<Vec<Cell>>), InputError> {
    let path: PathBuf = match base {
        Some(b) => b.join(rel),
        None => PathBuf::from(rel),
    };
    let name = path.display().to_string();
    let text = read_text(&path)?;
    let mut rdr = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let mut rows = Vec::new();
    for (r, rec) in rdr.records().enumerate() {
        let rec = rec.map_err(|e| InputError::Parse {
            file: name.clone(),
            reason: format!("row {}: {e}", r + 1),
        })?;
        let mut row = Vec::new();
        for (c, f) in rec.iter().enumerate() {
            if f.is_empty() && c + 1 == rec.len() && c > 0 {
                continue; // a trailing comma
            }
            row.push(match f.parse::<f64>() {
                Ok(v) => Cell::Number(v),
                Err(_) => Cell::Text(f.to_string()),
            });
        }
        rows.push(row);
    }
    Ok((name, rows))
}

/// Flattens rows of cells into row-major values for `grid`; `"-"` becomes
/// `None` when `allow_none`. Errors name `file`, the field, the cell (row,
/// column) and the value.
fn flatten(
    file: &str,
    field: &str,
    grid: &SurfaceGrid,
    rows: &[Vec<Cell>],
    allow_none: bool,
) -> Result<Vec<Option<f64>>, InputError> {
    check_shape(file, field, grid, rows, "values")?;
    let mut out = Vec::with_capacity(grid.n_cells());
    for (r, row) in rows.iter().enumerate() {
        for (c, v) in row.iter().enumerate() {
            let at = || format!("{field} (row {}, column {})", r + 1, c + 1);
            match v {
                Cell::Number(x) if x.is_finite() => out.push(Some(*x)),
                Cell::Number(x) => {
                    return Err(field_err(file, &at(), format!("value {x} is not finite")))
                }
                Cell::Text(t) if allow_none && t == "-" => out.push(None),
                Cell::Text(t) => {
                    return Err(field_err(
                        file,
                        &at(),
                        format!(
                            "'{t}' is not a number{}",
                            if allow_none {
                                " (\"-\" marks a cell without body)"
                            } else {
                                ""
                            }
                        ),
                    ))
                }
            }
        }
    }
    Ok(out)
}

/// Reads a per-cell numeric field given as `field` (a number or inline grid)
/// or `field_csv`; `None` entries only when `allow_none`.
fn numeric_field(
    file: &str,
    base: Option<&Path>,
    field: &str,
    inline: Option<RawField<f64>>,
    csv: Option<String>,
    grid: &SurfaceGrid,
    allow_none: bool,
) -> Result<Vec<Option<f64>>, InputError> {
    match (inline, csv) {
        (Some(_), Some(_)) => Err(field_err(
            file,
            field,
            format!("give either '{field}' or '{field}_csv', not both"),
        )),
        (None, None) => Err(field_err(
            file,
            field,
            format!("missing: give '{field}' or '{field}_csv'"),
        )),
        (Some(RawField::One(v)), None) => Ok(vec![Some(v); grid.n_cells()]),
        (Some(RawField::Rows(rows)), None) => flatten(file, field, grid, &rows, allow_none),
        (None, Some(rel)) => {
            let (name, rows) = read_csv_grid(base, &rel)?;
            flatten(&name, &format!("{field}_csv"), grid, &rows, allow_none)
        }
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRegion {
    name: String,
    lateral_mm: [f64; 2],
    fore_aft_mm: [f64; 2],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSurfaceLayer {
    #[serde(default)]
    thickness_mm: Option<RawField<f64>>,
    #[serde(default)]
    thickness_mm_csv: Option<String>,
    #[serde(default)]
    material: Option<String>,
    #[serde(default)]
    materials: Option<Vec<Vec<String>>>,
    #[serde(default)]
    materials_csv: Option<String>,
    #[serde(default)]
    regions: BTreeMap<String, String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSurfaceDesign {
    name: String,
    #[serde(default)]
    description: String,
    #[serde(default)]
    geometry: Option<Geometry>,
    grid: RawGrid,
    #[serde(default)]
    stiff_seat: bool,
    #[serde(default)]
    extrude: Option<String>,
    #[serde(default)]
    region: Vec<RawRegion>,
    #[serde(default)]
    layer: Vec<RawSurfaceLayer>,
}

/// Parses a surface design. `base` is the directory CSV grids and an
/// `extrude` file are relative to; `strip_designs` resolves `extrude` names
/// (the reference designs); `library`, when given, is checked for every
/// material name.
pub fn parse_surface_design(
    text: &str,
    file: &str,
    base: Option<&Path>,
    strip_design: &dyn Fn(&str) -> Option<Design>,
    library: Option<&MaterialLibrary>,
) -> Result<SurfaceDesign, InputError> {
    let r: RawSurfaceDesign = parse_toml(text, file)?;
    if r.name.trim().is_empty() {
        return Err(field_err(file, "name", "must not be empty"));
    }
    let grid = grid_of(file, &r.grid)?;
    let n = grid.n_cells();
    let given = [r.stiff_seat, r.extrude.is_some(), !r.layer.is_empty()];
    if given.iter().filter(|g| **g).count() != 1 {
        return Err(field_err(
            file,
            "layer",
            "give exactly one of: [[layer]] tables, `extrude = \"STRIP-DESIGN\"`, or `stiff_seat = true`",
        ));
    }
    if let Some(src) = &r.extrude {
        let strip = match strip_design(src) {
            Some(d) => d,
            None => {
                let path = base.map_or_else(|| PathBuf::from(src), |b| b.join(src));
                let text = read_text(&path).map_err(|_| {
                    field_err(
                        file,
                        "extrude",
                        format!(
                            "'{src}' is neither a reference design name nor a readable design file"
                        ),
                    )
                })?;
                parse_design(&text, &path.display().to_string(), library)?
            }
        };
        let mut d = SurfaceDesign::extruded(&strip, grid, 0.012);
        d.design.name = r.name;
        if !r.description.is_empty() {
            d.design.description = r.description;
        }
        if let Some(g) = r.geometry {
            d.design.geometry = g;
        }
        return Ok(d);
    }
    let mut regions: Vec<(String, Vec<bool>)> = Vec::new();
    for (i, reg) in r.region.iter().enumerate() {
        let tag = format!("region[{}]", i + 1);
        if regions.iter().any(|(n, _)| n == &reg.name) {
            return Err(field_err(
                file,
                &format!("{tag}.name"),
                format!("'{}' is named twice", reg.name),
            ));
        }
        for (f, [a, b]) in [
            ("lateral_mm", reg.lateral_mm),
            ("fore_aft_mm", reg.fore_aft_mm),
        ] {
            if !(a.is_finite() && b.is_finite() && a <= b) {
                return Err(field_err(
                    file,
                    &format!("{tag}.{f}"),
                    format!(
                        "[{a}, {b}] must be two finite numbers, the first not above the second"
                    ),
                ));
            }
        }
        let inside: Vec<bool> = (0..n)
            .map(|k| {
                let (row, c) = grid.row_column(k);
                let x = grid.lateral_centre_m(c) * 1e3;
                let y = grid.fore_aft_centre_m(row) * 1e3;
                (reg.lateral_mm[0]..=reg.lateral_mm[1]).contains(&x)
                    && (reg.fore_aft_mm[0]..=reg.fore_aft_mm[1]).contains(&y)
            })
            .collect();
        if !inside.iter().any(|&b| b) {
            return Err(field_err(
                file,
                &tag,
                format!("region '{}' contains no cell centre", reg.name),
            ));
        }
        regions.push((reg.name.clone(), inside));
    }
    if r.layer.len() > MAX_LAYERS {
        return Err(field_err(
            file,
            "layer",
            format!("at most {MAX_LAYERS} layers, found {}", r.layer.len()),
        ));
    }
    let mut layers = Vec::new();
    for (l, raw) in r.layer.into_iter().enumerate() {
        let tag = |f: &str| format!("layer[{}].{f}", l + 1);
        let th = numeric_field(
            file,
            base,
            &tag("thickness_mm"),
            raw.thickness_mm,
            raw.thickness_mm_csv,
            &grid,
            false,
        )?;
        let th: Vec<f64> = th.into_iter().map(|v| v.unwrap_or(f64::NAN)).collect();
        for (k, &t) in th.iter().enumerate() {
            let (row, c) = grid.row_column(k);
            LAYER_THICKNESS_MM.check(
                file,
                &format!(
                    "{} (row {}, column {})",
                    tag("thickness_mm"),
                    row + 1,
                    c + 1
                ),
                t,
            )?;
        }
        let mut mats: Vec<String> = match (raw.material, raw.materials, raw.materials_csv) {
            (Some(m), None, None) => vec![m; n],
            (None, Some(rows), None) => {
                let cells: Vec<Vec<Cell>> = rows
                    .into_iter()
                    .map(|r| r.into_iter().map(Cell::Text).collect())
                    .collect();
                names(file, &tag("materials"), &grid, &cells)?
            }
            (None, None, Some(rel)) => {
                let (name, cells) = read_csv_grid(base, &rel)?;
                names(&name, &tag("materials_csv"), &grid, &cells)?
            }
            (None, None, None) => {
                return Err(field_err(
                    file,
                    &tag("material"),
                    "missing: give 'material', 'materials' or 'materials_csv'",
                ))
            }
            _ => {
                return Err(field_err(
                    file,
                    &tag("material"),
                    "give one of 'material', 'materials' and 'materials_csv'",
                ))
            }
        };
        for (name, m) in &raw.regions {
            let Some((_, inside)) = regions.iter().find(|(n, _)| n == name) else {
                return Err(field_err(
                    file,
                    &tag("regions"),
                    format!(
                        "unknown region '{name}' (the file defines: {})",
                        regions
                            .iter()
                            .map(|(n, _)| n.as_str())
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                ));
            };
            for k in 0..n {
                if inside[k] {
                    mats[k] = m.clone();
                }
            }
        }
        if let Some(lib) = library {
            if let Some(k) = mats.iter().position(|m| lib.get(m).is_none()) {
                let (row, c) = grid.row_column(k);
                return Err(field_err(
                    file,
                    &format!("{} (row {}, column {})", tag("materials"), row + 1, c + 1),
                    format!(
                        "unknown material '{}' (library has: {})",
                        mats[k],
                        lib.names().join(", ")
                    ),
                ));
            }
        }
        layers.push(LayerSpec {
            materials: mats,
            thickness_m: th.iter().map(|t| t * 1e-3).collect(),
        });
    }
    let geometry = r.geometry.unwrap_or(Geometry::Flat);
    Ok(SurfaceDesign {
        grid,
        design: Design {
            name: r.name,
            description: r.description,
            geometry,
            layers,
        },
    })
}

fn names(
    file: &str,
    field: &str,
    grid: &SurfaceGrid,
    rows: &[Vec<Cell>],
) -> Result<Vec<String>, InputError> {
    check_shape(file, field, grid, rows, "names")?;
    Ok(rows
        .iter()
        .flatten()
        .map(|v| match v {
            Cell::Text(t) => t.clone(),
            Cell::Number(x) => x.to_string(),
        })
        .collect())
}

/// Checks that `rows` has one row per grid row and one entry (`what`:
/// "values", "names") per grid column.
fn check_shape(
    file: &str,
    field: &str,
    grid: &SurfaceGrid,
    rows: &[Vec<Cell>],
    what: &str,
) -> Result<(), InputError> {
    if rows.len() != grid.rows {
        return Err(field_err(
            file,
            field,
            format!(
                "has {} rows; the grid has {} (depth / fore-aft pitch)",
                rows.len(),
                grid.rows
            ),
        ));
    }
    if let Some((r, row)) = rows
        .iter()
        .enumerate()
        .find(|(_, row)| row.len() != grid.columns)
    {
        return Err(field_err(
            file,
            field,
            format!(
                "row {} has {} {what}; the grid has {} columns",
                r + 1,
                row.len(),
                grid.columns
            ),
        ));
    }
    Ok(())
}

/// Loads a surface design file (see [`parse_surface_design`]).
pub fn load_surface_design(
    path: &Path,
    strip_design: &dyn Fn(&str) -> Option<Design>,
    library: &MaterialLibrary,
) -> Result<SurfaceDesign, InputError> {
    parse_surface_design(
        &read_text(path)?,
        &path.display().to_string(),
        path.parent(),
        strip_design,
        Some(library),
    )
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawThigh {
    axis_mm: f64,
    half_width_mm: f64,
    clearance_mm: f64,
    rise_mm: f64,
    thickness_mm: f64,
    f0_kpa: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawShape {
    name: String,
    load_fraction: f64,
    tuberosity_from_back_mm: f64,
    half_breadth_mm: f64,
    length_mm: f64,
    buttock_radius_mm: f64,
    thigh_from_mm: f64,
    thigh: RawThigh,
    grid: RawGrid,
}

/// Parses a body shape (`designs/occupants/reference-surface.toml`) over the
/// strip occupant `strip`, and its default grid.
pub fn parse_surface_shape(
    text: &str,
    file: &str,
    strip: &Occupant,
) -> Result<(SurfaceShape, SurfaceGrid), InputError> {
    let r: RawShape = parse_toml(text, file)?;
    if r.name.trim().is_empty() {
        return Err(field_err(file, "name", "must not be empty"));
    }
    let mm =
        |range: &super::range::Range, f: &str, v: f64| range.check(file, f, v).map(|v| v * 1e-3);
    let y_it = mm(
        &SEAT_SIZE_MM,
        "tuberosity_from_back_mm",
        r.tuberosity_from_back_mm,
    )?;
    let thigh_from = mm(&SEAT_SIZE_MM, "thigh_from_mm", r.thigh_from_mm)?;
    if thigh_from < y_it + 0.5 * strip.column_depth_m - 1e-12 {
        return Err(field_err(file, "thigh_from_mm", format!("{} mm lies inside the strip's band through the tuberosities (up to {} mm): the band is the strip's section", r.thigh_from_mm, (y_it + 0.5 * strip.column_depth_m) * 1e3)));
    }
    let shape = SurfaceShape {
        name: r.name,
        strip: strip.clone(),
        load_fraction: LOAD_FRACTION.check(file, "load_fraction", r.load_fraction)?,
        tuberosity_from_back_m: y_it,
        half_breadth_m: mm(&SEAT_SIZE_MM, "half_breadth_mm", r.half_breadth_mm)?,
        length_m: mm(&SEAT_SIZE_MM, "length_mm", r.length_mm)?,
        buttock_radius_m: mm(&SHAPE_RADIUS_MM, "buttock_radius_mm", r.buttock_radius_mm)?,
        thigh_axis_m: mm(&SEAT_SIZE_MM, "thigh.axis_mm", r.thigh.axis_mm)?,
        thigh_half_width_m: mm(
            &SHAPE_RADIUS_MM,
            "thigh.half_width_mm",
            r.thigh.half_width_mm,
        )?,
        thigh_clearance_m: mm(&CLEARANCE_MM, "thigh.clearance_mm", r.thigh.clearance_mm)?,
        thigh_rise_m: mm(&CLEARANCE_MM, "thigh.rise_mm", r.thigh.rise_mm)?,
        thigh_thickness_m: mm(
            &TISSUE_THICKNESS_MM,
            "thigh.thickness_mm",
            r.thigh.thickness_mm,
        )?,
        thigh_f0_pa: TISSUE_F0_KPA.check(file, "thigh.f0_kpa", r.thigh.f0_kpa)? * 1e3,
        thigh_from_m: thigh_from,
    };
    Ok((shape, grid_of(file, &r.grid)?))
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawOccupantSurface {
    name: String,
    seated_mass_kg: f64,
    load_fraction: f64,
    mass_ratio: f64,
    upper_body_fn_hz: f64,
    upper_body_zeta: f64,
    tissue_exponent_r: f64,
    tissue_damping_kpa_s_per_m: f64,
    tuberosity_from_back_mm: f64,
    thigh_from_mm: f64,
    grid: RawGrid,
    #[serde(default)]
    thickness_mm: Option<RawField<f64>>,
    #[serde(default)]
    thickness_mm_csv: Option<String>,
    #[serde(default)]
    clearance_mm: Option<RawField<f64>>,
    #[serde(default)]
    clearance_mm_csv: Option<String>,
    #[serde(default)]
    f0_kpa: Option<RawField<f64>>,
    #[serde(default)]
    f0_kpa_csv: Option<String>,
}

/// Parses an occupant surface given cell by cell (e.g. from a 3-D scan):
/// the body parameters, the grid, and per-cell `thickness_mm`,
/// `clearance_mm` (`"-"`: no body above the cell) and `f0_kpa`.
pub fn parse_occupant_surface(
    text: &str,
    file: &str,
    base: Option<&Path>,
) -> Result<OccupantSurface, InputError> {
    let r: RawOccupantSurface = parse_toml(text, file)?;
    if r.name.trim().is_empty() {
        return Err(field_err(file, "name", "must not be empty"));
    }
    let grid = grid_of(file, &r.grid)?;
    let area = grid.cell_area_m2();
    let damping_per_area = TISSUE_DAMPING_KPA_S_PER_M.check(
        file,
        "tissue_damping_kpa_s_per_m",
        r.tissue_damping_kpa_s_per_m,
    )? * 1e3;
    let body = Occupant {
        name: r.name.clone(),
        seated_mass_kg: SEATED_MASS_KG.check(file, "seated_mass_kg", r.seated_mass_kg)?,
        strip_fraction: 1.0,
        mass_ratio: MASS_RATIO.check(file, "mass_ratio", r.mass_ratio)?,
        upper_body_fn_hz: UPPER_BODY_FN_HZ.check(file, "upper_body_fn_hz", r.upper_body_fn_hz)?,
        upper_body_zeta: UPPER_BODY_ZETA.check(file, "upper_body_zeta", r.upper_body_zeta)?,
        column_pitch_m: grid.lateral_pitch_m,
        column_depth_m: grid.fore_aft_pitch_m,
        tissue_exponent_r: TISSUE_EXPONENT_R.check(
            file,
            "tissue_exponent_r",
            r.tissue_exponent_r,
        )?,
        tissue_damping_ns_per_m: damping_per_area * area,
        columns: vec![],
    };
    let load_fraction = LOAD_FRACTION.check(file, "load_fraction", r.load_fraction)?;
    let y_it =
        SEAT_SIZE_MM.check(file, "tuberosity_from_back_mm", r.tuberosity_from_back_mm)? * 1e-3;
    let thigh_from = SEAT_SIZE_MM.check(file, "thigh_from_mm", r.thigh_from_mm)? * 1e-3;
    let d = numeric_field(
        file,
        base,
        "clearance_mm",
        r.clearance_mm,
        r.clearance_mm_csv,
        &grid,
        true,
    )?;
    let t = numeric_field(
        file,
        base,
        "thickness_mm",
        r.thickness_mm,
        r.thickness_mm_csv,
        &grid,
        true,
    )?;
    let f = numeric_field(file, base, "f0_kpa", r.f0_kpa, r.f0_kpa_csv, &grid, true)?;
    let mut cells = Vec::with_capacity(grid.n_cells());
    for k in 0..grid.n_cells() {
        let (row, c) = grid.row_column(k);
        let at = |f: &str| format!("{f} (row {}, column {})", row + 1, c + 1);
        match (d[k], t[k], f[k]) {
            (None, _, _) => cells.push(None),
            (Some(d), Some(t), Some(f0)) => cells.push(Some(TissueColumn {
                clearance_m: CLEARANCE_MM.check(file, &at("clearance_mm"), d)? * 1e-3,
                thickness_m: TISSUE_THICKNESS_MM.check(file, &at("thickness_mm"), t)? * 1e-3,
                f0_n: TISSUE_F0_KPA.check(file, &at("f0_kpa"), f0)? * 1e3 * area,
            })),
            (Some(_), None, _) => return Err(field_err(
                file,
                &at("thickness_mm"),
                "is \"-\" but the cell has a clearance: a cell with body needs all three values",
            )),
            (Some(_), _, None) => return Err(field_err(
                file,
                &at("f0_kpa"),
                "is \"-\" but the cell has a clearance: a cell with body needs all three values",
            )),
        }
    }
    // The body parameters are per area: `from_cells` scales the tissue
    // damping by the ratio of the cell area to `body`'s column area, which
    // is the cell area itself here.
    OccupantSurface::from_cells(
        &r.name,
        &body,
        load_fraction,
        grid,
        &cells,
        thigh_from,
        y_it,
    )
    .map_err(|e| field_err(file, "clearance_mm", e.to_string()))
}

/// Loads an occupant surface file (see [`parse_occupant_surface`]).
pub fn load_occupant_surface(path: &Path) -> Result<OccupantSurface, InputError> {
    parse_occupant_surface(
        &read_text(path)?,
        &path.display().to_string(),
        path.parent(),
    )
}

/// An occupant surface as a file [`parse_occupant_surface`] reads back: the
/// body parameters, the `[grid]`, and per-cell `thickness_mm`,
/// `clearance_mm` and `f0_kpa` as inline grids (rows back to front, `"-"`
/// where no body covers the cell). `comment` heads the file (`# ` lines).
pub fn occupant_surface_toml(
    s: &OccupantSurface,
    comment: &str,
) -> Result<String, toml::ser::Error> {
    use toml::Value;
    let g = &s.grid;
    let o = &s.occupant;
    let area = g.cell_area_m2();
    let grid_of = |value: &dyn Fn(&TissueColumn) -> f64| -> Value {
        Value::Array(
            (0..g.rows)
                .map(|r| {
                    Value::Array(
                        (0..g.columns)
                            .map(|c| match s.column_of_cell(g.index(r, c)) {
                                Some(i) => Value::Float(value(&o.columns[i])),
                                None => Value::String("-".into()),
                            })
                            .collect(),
                    )
                })
                .collect(),
        )
    };
    let mut grid = toml::Table::new();
    grid.insert(
        "lateral_pitch_mm".into(),
        Value::Float(g.lateral_pitch_m * 1e3),
    );
    grid.insert(
        "fore_aft_pitch_mm".into(),
        Value::Float(g.fore_aft_pitch_m * 1e3),
    );
    grid.insert("width_mm".into(), Value::Float(g.seat_width_m() * 1e3));
    grid.insert("depth_mm".into(), Value::Float(g.seat_depth_m() * 1e3));
    grid.insert("symmetry".into(), Value::String(g.symmetry.as_str().into()));
    let mut t = toml::Table::new();
    t.insert("name".into(), Value::String(o.name.clone()));
    t.insert("seated_mass_kg".into(), Value::Float(o.seated_mass_kg));
    t.insert("load_fraction".into(), Value::Float(s.load_fraction()));
    t.insert("mass_ratio".into(), Value::Float(o.mass_ratio));
    t.insert("upper_body_fn_hz".into(), Value::Float(o.upper_body_fn_hz));
    t.insert("upper_body_zeta".into(), Value::Float(o.upper_body_zeta));
    t.insert(
        "tissue_exponent_r".into(),
        Value::Float(o.tissue_exponent_r),
    );
    t.insert(
        "tissue_damping_kpa_s_per_m".into(),
        Value::Float(o.tissue_damping_ns_per_m / area / 1e3),
    );
    t.insert(
        "tuberosity_from_back_mm".into(),
        Value::Float(s.tuberosity_from_back_m * 1e3),
    );
    t.insert("thigh_from_mm".into(), Value::Float(s.thigh_from_m * 1e3));
    t.insert("thickness_mm".into(), grid_of(&|c| c.thickness_m * 1e3));
    t.insert("clearance_mm".into(), grid_of(&|c| c.clearance_m * 1e3));
    t.insert("f0_kpa".into(), grid_of(&|c| c.f0_n / area / 1e3));
    t.insert("grid".into(), Value::Table(grid));
    let head: String = comment.lines().map(|l| format!("# {l}\n")).collect();
    Ok(head + &toml::to_string(&t)?)
}
