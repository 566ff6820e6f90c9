//! A DXF drawing of a design for foam cutting (millimetres, `dxf` crate):
//!
//! - layer `CROSS_SECTION`: the mirrored cross-section (x lateral from the
//!   centre line, y height above the seat plate): one closed outline per
//!   block of the [cutting list](super::cutting_list), labelled with its
//!   material;
//! - layer `THICKNESS_PROFILE`: the top-surface profile (the QP thickness
//!   profile of a smoothed design) as one polyline through the column
//!   centres, both halves, from −x to +x;
//! - layer `TOP_VIEW`: the top layer's blocks seen from above (x lateral,
//!   y fore-aft over the cushion depth), drawn below the cross-section with
//!   its origin at `y = −(depth + 50 mm)`.

use super::cutting_list::{CutBlock, CuttingSpec, Mirroring};
use crate::cushion::Design;
use crate::occupant::Occupant;
use dxf::entities::{Entity, EntityType, LwPolyline, Text};
use dxf::enums::{AcadVersion, DrawingUnits, Units};
use dxf::tables::Layer;
use dxf::{Drawing, LwPolylineVertex, Point};

/// Layer of the cross-section outlines.
pub const LAYER_CROSS_SECTION: &str = "CROSS_SECTION";
/// Layer of the top-surface thickness profile.
pub const LAYER_PROFILE: &str = "THICKNESS_PROFILE";
/// Layer of the top view.
pub const LAYER_TOP_VIEW: &str = "TOP_VIEW";
/// Gap between the cross-section and the top view \[mm\].
pub const TOP_VIEW_GAP_MM: f64 = 50.0;

/// A column cell `(x_left, x_right, bottom, top)` \[mm\].
type Cell = (f64, f64, f64, f64);

/// Closed outline of adjacent cells ordered left to right: the bottom edges
/// left to right, then the top edges right to left (a staircase polygon).
fn outline(cells: &[Cell]) -> Vec<(f64, f64)> {
    let mut v: Vec<(f64, f64)> = Vec::with_capacity(4 * cells.len());
    for &(a, c, lo, _) in cells {
        v.push((a, lo));
        v.push((c, lo));
    }
    for &(a, c, _, hi) in cells.iter().rev() {
        v.push((c, hi));
        v.push((a, hi));
    }
    v.dedup_by(|p, q| (p.0 - q.0).abs() < 1e-12 && (p.1 - q.1).abs() < 1e-12);
    v
}

/// A polyline through `points` \[mm\] on `layer`, closed or open.
pub(crate) fn polyline(points: &[(f64, f64)], closed: bool, layer: &str) -> Entity {
    let mut p = LwPolyline {
        vertices: points
            .iter()
            .map(|&(x, y)| LwPolylineVertex {
                x,
                y,
                ..Default::default()
            })
            .collect(),
        ..Default::default()
    };
    p.set_is_closed(closed);
    let mut e = Entity::new(EntityType::LwPolyline(p));
    e.common.layer = layer.to_string();
    e
}

/// A text of `height` \[mm\] at `(x, y)` \[mm\] on `layer`.
pub(crate) fn label(text: &str, x: f64, y: f64, height: f64, layer: &str) -> Entity {
    let t = Text {
        location: Point::new(x, y, 0.0),
        text_height: height,
        value: text.to_string(),
        ..Default::default()
    };
    let mut e = Entity::new(EntityType::Text(t));
    e.common.layer = layer.to_string();
    e
}

/// The top-surface profile `(x, y)` \[mm\]: both halves through the column
/// centres, from the outermost left column to the outermost right one.
pub fn top_profile_mm(design: &Design, occupant: &Occupant) -> Vec<(f64, f64)> {
    let h: Vec<f64> = design.heights_m(occupant).iter().map(|m| m * 1e3).collect();
    let x: Vec<f64> = (0..occupant.n_columns())
        .map(|i| occupant.column_centre_m(i) * 1e3)
        .collect();
    let mut v: Vec<(f64, f64)> = x.iter().zip(&h).rev().map(|(&x, &y)| (-x, y)).collect();
    v.extend(x.iter().zip(&h).map(|(&x, &y)| (x, y)));
    v
}

/// The drawing of `design` with its cutting-list `blocks` (see the module docs).
pub fn design_drawing(
    design: &Design,
    occupant: &Occupant,
    blocks: &[CutBlock],
    spec: &CuttingSpec,
) -> Drawing {
    let mut d = Drawing::new();
    d.header.version = AcadVersion::R2000;
    for name in [LAYER_CROSS_SECTION, LAYER_PROFILE, LAYER_TOP_VIEW] {
        d.add_layer(Layer {
            name: name.to_string(),
            ..Default::default()
        });
    }
    let pitch = occupant.column_pitch_m * 1e3;
    let th: Vec<Vec<f64>> = design
        .thicknesses_m(occupant)
        .iter()
        .map(|l| l.iter().map(|t| t * 1e3).collect())
        .collect();
    let n_layers = th.len();
    // Base height of each layer per column: the layers below it.
    let base = |l: usize, i: usize| -> f64 { (l + 1..n_layers).map(|k| th[k][i]).sum() };
    for b in blocks {
        let l = b.layer - 1;
        let cols: Vec<usize> = (b.first_column - 1..b.last_column).collect();
        // Cells (x_left, x_right, bottom, top) of the right half, and of the mirrored left half, left to right.
        let right: Vec<Cell> = cols
            .iter()
            .map(|&i| {
                (
                    i as f64 * pitch,
                    (i + 1) as f64 * pitch,
                    base(l, i),
                    base(l, i) + th[l][i],
                )
            })
            .collect();
        let left: Vec<Cell> = right
            .iter()
            .rev()
            .map(|&(a, c, lo, hi)| (-c, -a, lo, hi))
            .collect();
        let mid_y = cols
            .iter()
            .map(|&i| base(l, i) + 0.5 * th[l][i])
            .sum::<f64>()
            / cols.len() as f64;
        let x0 = (b.first_column - 1) as f64 * pitch;
        let x1 = b.last_column as f64 * pitch;
        match b.mirroring {
            Mirroring::CentrePiece => {
                let whole: Vec<Cell> = left.iter().chain(&right).cloned().collect();
                d.add_entity(polyline(&outline(&whole), true, LAYER_CROSS_SECTION));
                d.add_entity(label(
                    &b.material,
                    -0.4 * x1,
                    mid_y,
                    4.0,
                    LAYER_CROSS_SECTION,
                ));
            }
            Mirroring::MirroredPair => {
                d.add_entity(polyline(&outline(&right), true, LAYER_CROSS_SECTION));
                d.add_entity(polyline(&outline(&left), true, LAYER_CROSS_SECTION));
                for s in [-1.0, 1.0] {
                    d.add_entity(label(
                        &b.material,
                        s * 0.5 * (x0 + x1) - 8.0,
                        mid_y,
                        4.0,
                        LAYER_CROSS_SECTION,
                    ));
                }
            }
        }
        if b.layer == 1 {
            let y0 = -(spec.cushion_depth_mm + TOP_VIEW_GAP_MM);
            let y1 = y0 + spec.cushion_depth_mm;
            let rect = |a: f64, c: f64| vec![(a, y0), (c, y0), (c, y1), (a, y1)];
            match b.mirroring {
                Mirroring::CentrePiece => {
                    d.add_entity(polyline(&rect(-x1, x1), true, LAYER_TOP_VIEW))
                }
                Mirroring::MirroredPair => {
                    d.add_entity(polyline(&rect(x0, x1), true, LAYER_TOP_VIEW));
                    d.add_entity(polyline(&rect(-x1, -x0), true, LAYER_TOP_VIEW))
                }
            };
        }
    }
    if !design.layers.is_empty() {
        d.add_entity(polyline(
            &top_profile_mm(design, occupant),
            false,
            LAYER_PROFILE,
        ));
    }
    let title = format!(
        "{}: cross-section (mm), top view below; depth {} mm",
        design.name, spec.cushion_depth_mm
    );
    let top = design
        .heights_m(occupant)
        .iter()
        .cloned()
        .fold(0.0, f64::max)
        * 1e3;
    d.add_entity(label(
        &title,
        -(occupant.n_columns() as f64) * pitch,
        top + 15.0,
        5.0,
        LAYER_CROSS_SECTION,
    ));
    set_units_and_extents(&mut d);
    d
}

/// Sets millimetres (`$INSUNITS` 4, `$MEASUREMENT` metric) and the extents
/// and limits to the drawing's bounds ([`drawing_bounds`]).
pub(crate) fn set_units_and_extents(d: &mut Drawing) {
    d.header.default_drawing_units = Units::Millimeters;
    d.header.drawing_units = DrawingUnits::Metric;
    if let Some((lo, hi)) = drawing_bounds(d) {
        d.header.minimum_drawing_extents = lo.clone();
        d.header.maximum_drawing_extents = hi.clone();
        d.header.minimum_drawing_limits = lo;
        d.header.maximum_drawing_limits = hi;
    }
}

/// The bounds `(lower-left, upper-right)` \[mm\] of the drawing's geometry:
/// every polyline vertex, and every text's insertion point and the point a
/// text height above it (a text's width depends on the font the viewer
/// uses). None for an empty drawing.
pub fn drawing_bounds(d: &Drawing) -> Option<(Point, Point)> {
    let mut pts: Vec<(f64, f64)> = Vec::new();
    for e in d.entities() {
        match &e.specific {
            EntityType::LwPolyline(p) => pts.extend(p.vertices.iter().map(|v| (v.x, v.y))),
            EntityType::Text(t) => {
                pts.push((t.location.x, t.location.y));
                pts.push((t.location.x, t.location.y + t.text_height));
            }
            _ => {}
        }
    }
    let first = *pts.first()?;
    let (lo, hi) = pts.iter().fold((first, first), |(lo, hi), &(x, y)| {
        ((lo.0.min(x), lo.1.min(y)), (hi.0.max(x), hi.1.max(y)))
    });
    Some((Point::new(lo.0, lo.1, 0.0), Point::new(hi.0, hi.1, 0.0)))
}

/// The drawing as DXF text.
///
/// The text is reproducible: the header's creation and update times (which
/// the crate sets to the clock) are written as the fixed Julian date
/// [`FIXED_JULIAN_DATE`], and its two GUIDs (random per drawing) as the nil
/// GUID, so the same design always gives the same file (a search and the
/// merge of its shards write identical drawings).
///
/// Each table head (`0/TABLE`) gets a handle of its own (code 5, from
/// `$HANDSEED` on, which is moved past them) and its owner (code 330, `0`):
/// the crate writes table heads without them, which DXF readers such as
/// ezdxf then repair.
pub fn drawing_to_string(d: &Drawing) -> Result<String, dxf::DxfError> {
    let mut buf: Vec<u8> = Vec::new();
    d.save(&mut buf)?;
    Ok(with_table_handles(&reproducible(&String::from_utf8_lossy(
        &buf,
    ))))
}

/// The group-code/value pairs of DXF text, as `(code line, value line)`.
fn pairs(text: &str) -> Vec<(&str, &str)> {
    let lines: Vec<&str> = text.split_inclusive('\n').collect();
    lines
        .chunks(2)
        .map(|c| (c[0], c.get(1).copied().unwrap_or("")))
        .collect()
}

/// Gives every table head a handle and an owner (see [`drawing_to_string`]).
fn with_table_handles(text: &str) -> String {
    let p = pairs(text);
    let eol = if text.contains("\r\n") { "\r\n" } else { "\n" };
    let seed_at = p
        .windows(2)
        .position(|w| w[0].0.trim() == "9" && w[0].1.trim() == "$HANDSEED")
        .map(|i| i + 1);
    let Some(seed_at) = seed_at else {
        return text.to_string();
    };
    let Ok(mut next) = u64::from_str_radix(p[seed_at].1.trim(), 16) else {
        return text.to_string();
    };
    let mut out: Vec<String> = Vec::with_capacity(p.len() + 32);
    let mut k = 0;
    while k < p.len() {
        let (c, v) = p[k];
        out.push(format!("{c}{v}"));
        let head = c.trim() == "0" && v.trim() == "TABLE";
        let named = p.get(k + 1).is_some_and(|n| n.0.trim() == "2");
        let handled = p.get(k + 2).is_some_and(|n| n.0.trim() == "5");
        if head && named && !handled {
            let (c2, v2) = p[k + 1];
            out.push(format!("{c2}{v2}"));
            out.push(format!("  5{eol}{next:X}{eol}330{eol}0{eol}"));
            next += 1;
            k += 2;
            continue;
        }
        k += 1;
    }
    out[seed_at] = format!("{}{next:X}{eol}", p[seed_at].0);
    out.concat()
}

/// 2000-01-01 12:00 (J2000.0), the time written into every drawing's header.
pub const FIXED_JULIAN_DATE: &str = "2451545.0";

/// Replaces the values of the clock- and random-valued header variables.
fn reproducible(text: &str) -> String {
    let lines: Vec<&str> = text.split_inclusive('\n').collect();
    let mut out = String::with_capacity(text.len());
    let mut replace_at: Option<(usize, &str)> = None;
    for (i, line) in lines.iter().enumerate() {
        if let Some((at, value)) = replace_at {
            if i == at {
                let eol = if line.ends_with("\r\n") { "\r\n" } else { "\n" };
                out.push_str(value);
                out.push_str(eol);
                replace_at = None;
                continue;
            }
        }
        match line.trim() {
            "$TDCREATE" | "$TDUCREATE" | "$TDUPDATE" | "$TDUUPDATE" => {
                replace_at = Some((i + 2, FIXED_JULIAN_DATE))
            }
            "$FINGERPRINTGUID" | "$VERSIONGUID" => {
                replace_at = Some((i + 2, "00000000-0000-0000-0000-000000000000"))
            }
            _ => {}
        }
        out.push_str(line);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::defaults::reference_design;
    use crate::report::cutting_list::cutting_list;

    /// `shaped-3mat` under the reference occupant and its cutting list (default spec).
    fn shaped_3mat() -> (Design, Occupant, Vec<CutBlock>, CuttingSpec) {
        let o = crate::io::defaults::reference_occupant();
        let lib = crate::io::defaults::embedded_library();
        let d = reference_design("shaped-3mat").unwrap();
        let spec = CuttingSpec::default();
        let blocks = cutting_list(&d, &o, &lib, &[], &spec).unwrap();
        (d, o, blocks, spec)
    }

    fn area(p: &[(f64, f64)]) -> f64 {
        let n = p.len();
        0.5 * (0..n)
            .map(|k| p[k].0 * p[(k + 1) % n].1 - p[(k + 1) % n].0 * p[k].1)
            .sum::<f64>()
            .abs()
    }

    /// The same design drawn twice, a moment apart, gives the same text,
    /// and the fixed header values read back.
    #[test]
    fn drawings_are_reproducible() {
        let (d, o, blocks, spec) = shaped_3mat();
        let a = drawing_to_string(&design_drawing(&d, &o, &blocks, &spec)).unwrap();
        std::thread::sleep(std::time::Duration::from_millis(20));
        let b = drawing_to_string(&design_drawing(&d, &o, &blocks, &spec)).unwrap();
        assert_eq!(a, b);
        assert!(
            a.contains(FIXED_JULIAN_DATE) && a.contains("00000000-0000-0000-0000-000000000000")
        );
        let back = Drawing::load(&mut a.as_bytes()).unwrap();
        assert_eq!(
            back.header
                .creation_date_universal
                .format("%Y-%m-%d")
                .to_string(),
            "2000-01-01"
        );
    }

    /// Table heads lacking a handle (code 5 right after `0/TABLE`, `2/NAME`).
    fn table_heads_without_handle(text: &str) -> usize {
        let p = pairs(text);
        (0..p.len())
            .filter(|&k| p[k].0.trim() == "0" && p[k].1.trim() == "TABLE")
            .filter(|&k| p.get(k + 2).is_none_or(|n| n.0.trim() != "5"))
            .count()
    }

    /// Millimetres and the extents of the geometry, read back from the text:
    /// shaped-3mat spans x = ±13 columns × 12 mm = ±156 mm and, with the
    /// default 400 mm depth, the top view reaches y = −450 mm; its title text
    /// sits 15 mm above the tallest column (94 mm) and is 5 mm high.
    #[test]
    fn header_says_millimetres_and_the_extents_of_the_drawing() {
        let (d, o, blocks, spec) = shaped_3mat();
        let text = drawing_to_string(&design_drawing(&d, &o, &blocks, &spec)).unwrap();
        let back = Drawing::load(&mut text.as_bytes()).unwrap();
        assert_eq!(back.header.default_drawing_units, Units::Millimeters);
        assert_eq!(back.header.drawing_units, DrawingUnits::Metric);
        let (lo, hi) = (
            &back.header.minimum_drawing_extents,
            &back.header.maximum_drawing_extents,
        );
        let top = d.heights_m(&o).iter().cloned().fold(0.0, f64::max) * 1e3;
        assert!(
            (lo.x + 156.0).abs() < 1e-9 && (hi.x - 156.0).abs() < 1e-9,
            "{lo:?} {hi:?}"
        );
        assert!((lo.y + 450.0).abs() < 1e-9, "{lo:?}");
        assert!((hi.y - (top + 20.0)).abs() < 1e-9, "{hi:?} (top {top})");
        // Every table head carries a handle (ezdxf repairs those that lack one).
        let heads = pairs(&text)
            .iter()
            .filter(|(c, v)| c.trim() == "0" && v.trim() == "TABLE")
            .count();
        assert!(heads >= 7, "{heads} table heads");
        assert_eq!(table_heads_without_handle(&text), 0);
    }

    /// Written, read back with the crate's reader: the profile polyline holds
    /// the column heights, and the outlines' areas sum to the cross-section area.
    #[test]
    fn round_trips_through_the_dxf_reader() {
        let (d, o, blocks, spec) = shaped_3mat();
        let text = drawing_to_string(&design_drawing(&d, &o, &blocks, &spec)).unwrap();
        let back = Drawing::load(&mut text.as_bytes()).unwrap();
        let polys: Vec<(&str, &LwPolyline)> = back
            .entities()
            .filter_map(|e| match &e.specific {
                EntityType::LwPolyline(p) => Some((e.common.layer.as_str(), p)),
                _ => None,
            })
            .collect();
        let profile: Vec<&LwPolyline> = polys
            .iter()
            .filter(|(l, _)| *l == LAYER_PROFILE)
            .map(|p| p.1)
            .collect();
        assert_eq!(profile.len(), 1);
        assert_eq!(profile[0].vertices.len(), 26);
        // Column 1 centre at ±6 mm, height 40 + 14 + 40 = 94 mm (docs/model.md §2.1–2.2).
        let v = &profile[0].vertices;
        assert!((v[13].x - 6.0).abs() < 1e-9 && (v[13].y - 94.0).abs() < 1e-9);
        assert!((v[12].x + 6.0).abs() < 1e-9 && (v[12].y - 94.0).abs() < 1e-9);
        let section: f64 = polys
            .iter()
            .filter(|(l, _)| *l == LAYER_CROSS_SECTION)
            .map(|(_, p)| area(&p.vertices.iter().map(|v| (v.x, v.y)).collect::<Vec<_>>()))
            .sum();
        // Both halves: 2 × 12 mm × Σ column heights (520 + 96.5 + 520 mm).
        let by_hand = 2.0 * 12.0 * (520.0 + 96.5 + 520.0);
        assert!((section - by_hand).abs() < 1e-6, "{section} vs {by_hand}");
        let top: usize = polys.iter().filter(|(l, _)| *l == LAYER_TOP_VIEW).count();
        assert_eq!(top, 5); // centre MAT1, pair MAT2, pair MAT1
        assert!(back.layers().any(|l| l.name == LAYER_PROFILE));
    }
}
