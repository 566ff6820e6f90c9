//! The inputs and design files of a surface search (docs/search.md, "The
//! surface search"): the search's grid from `[space.grid]`, the occupant
//! surface it runs on, and surface design files of its results.
//!
//! The occupant of a surface search is, from the spec's `occupant`:
//! - none: the reference body shape (`designs/occupants/reference-surface.toml`)
//!   sampled on `[space.grid]`, or on its default grid (12 × 12 mm, half seat);
//! - a body shape (a file with `[thigh]`): sampled the same way;
//! - an occupant surface given cell by cell (a file with `[grid]`): its own
//!   grid, which `[space.grid]`, when given, must equal.
//!
//! A strip occupant file is refused: a surface search needs the body over
//! the whole seat, and a strip's section alone does not say it.

use super::surface_file::{grid_from_mm, parse_occupant_surface, parse_surface_shape};
use super::{field_err, read_text, InputError};
use crate::cushion::Geometry;
use crate::search::spec::{AssignmentRule, SearchSpec, SurfaceGridSpec};
use crate::surface::occupant::describe_grid;
use crate::surface::{OccupantSurface, SurfaceDesign, SurfaceGrid};
use std::path::Path;

/// The grid of `[space.grid]`, checked as a surface file's `[grid]` is
/// (pitches 1–100 mm, seat size a whole number of pitches); errors name
/// `space.grid.FIELD` in `file`.
pub fn spec_grid(file: &str, g: &SurfaceGridSpec) -> Result<SurfaceGrid, InputError> {
    grid_from_mm(
        file,
        g.lateral_pitch_mm,
        g.fore_aft_pitch_mm,
        g.width_mm,
        g.depth_mm,
        g.symmetry,
    )
    .map_err(|e| match e {
        InputError::Field {
            file,
            field,
            reason,
        } => InputError::Field {
            file,
            field: format!("space.{field}"),
            reason,
        },
        other => other,
    })
}

/// The occupant surface of the surface search `spec` (see the module docs);
/// `spec_file` names the spec in errors. Checks, before any work starts,
/// that the occupant is a surface, that its grid matches `[space.grid]`,
/// and that a regions piece of `space.min_piece_mm` fits on the seat.
pub fn load_search_surface(
    spec: &SearchSpec,
    spec_file: &str,
) -> Result<OccupantSurface, InputError> {
    let wanted = match &spec.space.grid {
        Some(g) => Some(spec_grid(spec_file, g)?),
        None => None,
    };
    let on = |shape: crate::surface::SurfaceShape, default: SurfaceGrid, file: &str| {
        shape
            .on(wanted.unwrap_or(default))
            .map_err(|e| field_err(file, "occupant", e.to_string()))
    };
    let surface = match &spec.occupant {
        None => {
            let (shape, grid) = super::defaults::reference_surface_shape();
            on(shape, grid, spec_file)?
        }
        Some(path) => {
            let p = Path::new(path);
            let text = read_text(p)?;
            let name = p.display().to_string();
            let table: Option<toml::Table> = text.parse().ok();
            let has = |k: &str| table.as_ref().is_some_and(|t| t.contains_key(k));
            if has("thigh") {
                let strip = super::defaults::reference_occupant();
                let (shape, grid) = parse_surface_shape(&text, &name, &strip)?;
                on(shape, grid, &name)?
            } else if has("grid") {
                let s = parse_occupant_surface(&text, &name, p.parent())?;
                if let Some(g) = wanted {
                    if g != s.grid {
                        return Err(field_err(
                            spec_file,
                            "space.grid",
                            format!(
                                "{} differs from the grid of the occupant surface {name} ({}); give the occupant's grid or leave [space.grid] out",
                                describe_grid(&g),
                                describe_grid(&s.grid)
                            ),
                        ));
                    }
                }
                s
            } else {
                return Err(field_err(
                    spec_file,
                    "occupant",
                    format!(
                        "'{path}' is a strip occupant (it has neither [grid] nor [thigh]); a surface search needs an occupant surface: a body shape like designs/occupants/reference-surface.toml, or an occupant surface given cell by cell"
                    ),
                ));
            }
        }
    };
    if spec.space.assignment == AssignmentRule::Regions {
        let g = &surface.grid;
        let (w, d) = (
            g.columns as f64 * g.lateral_pitch_m * 1e3,
            g.seat_depth_m() * 1e3,
        );
        let v = spec.space.min_piece_mm;
        if v > w.min(d) + 1e-9 {
            return Err(field_err(
                spec_file,
                "space.min_piece_mm",
                format!(
                    "{v} mm is larger than the seat: the grid models {w} × {d} mm ({}), so no piece can be {v} mm across in both directions",
                    describe_grid(g)
                ),
            ));
        }
    }
    Ok(surface)
}

/// The body shape a surface search's population is scaled from: the
/// reference shape, or the spec's `occupant` when it is a body shape (a file
/// with `[thigh]`). An occupant surface given cell by cell cannot be scaled
/// to the members: refused naming the spec's `occupant` field.
pub fn search_shape(
    spec: &SearchSpec,
    spec_file: &str,
) -> Result<crate::surface::SurfaceShape, InputError> {
    let Some(path) = &spec.occupant else {
        return Ok(super::defaults::reference_surface_shape().0);
    };
    let p = Path::new(path);
    let text = read_text(p)?;
    let table: Option<toml::Table> = text.parse().ok();
    if table.as_ref().is_some_and(|t| t.contains_key("thigh")) {
        let strip = super::defaults::reference_occupant();
        return Ok(parse_surface_shape(&text, &p.display().to_string(), &strip)?.0);
    }
    Err(field_err(
        spec_file,
        "occupant",
        format!(
            "'{path}' is not a body shape: [population] scales the body shape of the search's occupant to each member (docs/surface.md §3), and an occupant surface given cell by cell cannot be scaled; give a body shape like designs/occupants/reference-surface.toml, or remove [population]"
        ),
    ))
}

/// A rectangular piece of one layer of a regions design: cells of rows
/// `rows.0..=rows.1` and columns `columns.0..=columns.1` (0-based), one material.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct PieceRect {
    /// Region name in the design file (unique in the file).
    pub name: String,
    /// First and last row (0-based, from the back).
    pub rows: (usize, usize),
    /// First and last column (0-based).
    pub columns: (usize, usize),
    /// Material name.
    pub material: String,
}

/// A surface design as a file [`super::surface_file::parse_surface_design`]
/// reads back: the `[grid]`, and per layer the thickness (one number when
/// uniform, else an inline grid, mm) and the materials. With `pieces` (per
/// layer: the base material and its rectangular inserts), each insert is a
/// `[[region]]` of the cell centres inside it and the layer is
/// `material = BASE` with `regions = { NAME = MATERIAL }`, the pieces a
/// workshop cuts; without, the materials are an inline grid (rows back to
/// front). `comment` heads the file.
pub fn surface_design_toml(
    d: &SurfaceDesign,
    pieces: Option<&[(String, Vec<PieceRect>)]>,
    comment: &str,
) -> String {
    use toml::Value;
    let g = &d.grid;
    let mm = |m: f64| {
        let v = (m * 1e6).round() / 1e3;
        if v.fract() == 0.0 && v.abs() < 1e9 {
            Value::Integer(v as i64)
        } else {
            Value::Float(v)
        }
    };
    let mut grid = toml::Table::new();
    grid.insert("lateral_pitch_mm".into(), mm(g.lateral_pitch_m));
    grid.insert("fore_aft_pitch_mm".into(), mm(g.fore_aft_pitch_m));
    grid.insert("width_mm".into(), mm(g.seat_width_m()));
    grid.insert("depth_mm".into(), mm(g.seat_depth_m()));
    grid.insert("symmetry".into(), Value::String(g.symmetry.as_str().into()));
    let rows_of = |v: &dyn Fn(usize) -> Value| -> Value {
        Value::Array(
            (0..g.rows)
                .map(|r| Value::Array((0..g.columns).map(|c| v(g.index(r, c))).collect()))
                .collect(),
        )
    };
    let mut t = toml::Table::new();
    t.insert("name".into(), Value::String(d.design.name.clone()));
    if !d.design.description.is_empty() {
        t.insert(
            "description".into(),
            Value::String(d.design.description.clone()),
        );
    }
    t.insert(
        "geometry".into(),
        Value::String(
            match d.design.geometry {
                Geometry::Shaped => "shaped",
                Geometry::Flat => "flat",
            }
            .into(),
        ),
    );
    t.insert("grid".into(), Value::Table(grid));
    let mut regions = Vec::new();
    let mut layers = Vec::new();
    for (l, layer) in d.design.layers.iter().enumerate() {
        let mut lt = toml::Table::new();
        let th = &layer.thickness_m;
        if th.windows(2).all(|w| w[0] == w[1]) {
            lt.insert("thickness_mm".into(), mm(th[0]));
        } else {
            lt.insert("thickness_mm".into(), rows_of(&|k| mm(th[k])));
        }
        match pieces.and_then(|p| p.get(l)) {
            Some((base, inserts)) => {
                lt.insert("material".into(), Value::String(base.clone()));
                let mut over = toml::Table::new();
                for p in inserts {
                    let (x0, _) = g.lateral_extent_m(p.columns.0);
                    let (_, x1) = g.lateral_extent_m(p.columns.1);
                    let y0 = p.rows.0 as f64 * g.fore_aft_pitch_m;
                    let y1 = (p.rows.1 + 1) as f64 * g.fore_aft_pitch_m;
                    let mut rt = toml::Table::new();
                    rt.insert("name".into(), Value::String(p.name.clone()));
                    rt.insert("lateral_mm".into(), Value::Array(vec![mm(x0), mm(x1)]));
                    rt.insert("fore_aft_mm".into(), Value::Array(vec![mm(y0), mm(y1)]));
                    regions.push(Value::Table(rt));
                    over.insert(p.name.clone(), Value::String(p.material.clone()));
                }
                if !over.is_empty() {
                    lt.insert("regions".into(), Value::Table(over));
                }
            }
            None => {
                lt.insert(
                    "materials".into(),
                    rows_of(&|k| Value::String(layer.materials[k].clone())),
                );
            }
        }
        layers.push(Value::Table(lt));
    }
    if !regions.is_empty() {
        t.insert("region".into(), Value::Array(regions));
    }
    t.insert("layer".into(), Value::Array(layers));
    let head: String = comment.lines().map(|l| format!("# {l}\n")).collect();
    head + &toml::to_string(&t).expect("a surface design serialises")
}
