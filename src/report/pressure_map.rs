//! Whole-seat pressure maps as a pressure mat shows them: the SVG heat map,
//! the CSV grid, and the per-cell JSON of a surface run (docs/surface.md §5).
//!
//! The heat map draws the seat pan from above (the occupant's right on the
//! left of the picture, the back of the seat at the bottom, in mm), each cell
//! coloured on a fixed scale (0–200 mmHg by default, so that maps compare),
//! the outline of contact (the edges between cells at or above the contact
//! threshold and cells below it), the two tuberosity regions' peaks as
//! crosses, and a colour bar.

use super::contact_plots::{heat_colour, tick_label};
use super::csv_text::neutralise_cell;
use super::svg::{ensure_font, PlotError, FONT_FAMILY};
use crate::contact::statics::PA_PER_MMHG;
use crate::pressure::map::{MapMeasures, PressureMap, CONTACT_THRESHOLD_MMHG};
use crate::surface::simulate::SurfaceRun;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use serde::Serialize;

/// Default top of the colour scale of static maps \[mmHg\].
pub const DEFAULT_SCALE_MMHG: f64 = 200.0;

/// The heat map of `map` with values `value(k)` in `unit`, coloured from 0
/// to `scale_max` (values above it take the top colour), with the contact
/// outline of `outline` (cells at or above the threshold) and the
/// tuberosity peaks of `measures`.
pub fn heat_map_svg(
    title: &str,
    map: &PressureMap,
    value: &dyn Fn(usize) -> f64,
    unit: &str,
    scale_max: f64,
    outline: Option<&[bool]>,
    measures: Option<&MapMeasures>,
) -> Result<String, PlotError> {
    map_svg(title, map, value, unit, scale_max, false, outline, measures)
}

/// A signed map (`value(k)` in `unit`, e.g. simulated − recorded) on a
/// diverging scale from `−scale_max` (blue) through 0 (white) to
/// `+scale_max` (red), with the contact outline of `outline`.
pub fn difference_map_svg(
    title: &str,
    map: &PressureMap,
    value: &dyn Fn(usize) -> f64,
    unit: &str,
    scale_max: f64,
    outline: Option<&[bool]>,
) -> Result<String, PlotError> {
    map_svg(title, map, value, unit, scale_max, true, outline, None)
}

/// The diverging colour of `t` in \[−1, 1\]: blue, white, red.
fn diverging_colour(t: f64) -> RGBColor {
    let t = if t.is_finite() {
        t.clamp(-1.0, 1.0)
    } else {
        0.0
    };
    let (end, u) = if t < 0.0 {
        ((33.0, 102.0, 172.0), -t)
    } else {
        ((178.0, 24.0, 43.0), t)
    };
    let mix = |e: f64| (255.0 + (e - 255.0) * u).round() as u8;
    RGBColor(mix(end.0), mix(end.1), mix(end.2))
}

/// A chart of the seat pan seen from above with its axes drawn: x lateral
/// from the centre line in mm over `±half_w` (the occupant's right at the
/// left), y fore-aft from the back over `[0, depth]` mm, captioned `title`
/// at `caption_px`. Shared by the pressure maps and the layout maps.
pub(crate) fn seat_pan_chart<'a, 'b>(
    area: &'a DrawingArea<SVGBackend<'b>, Shift>,
    title: &str,
    caption_px: u32,
    half_w: f64,
    depth: f64,
) -> Result<
    ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    DrawingAreaErrorKind<std::io::Error>,
> {
    let mut chart = ChartBuilder::on(area)
        .caption(title, (FONT_FAMILY, caption_px))
        .margin(14)
        .x_label_area_size(40)
        .y_label_area_size(56)
        .build_cartesian_2d(-half_w..half_w, 0.0..depth)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("lateral [mm] (occupant's right at the left)")
        .y_desc("fore-aft from the back [mm]")
        .x_label_formatter(&tick_label)
        .y_label_formatter(&tick_label)
        .label_style((FONT_FAMILY, 12))
        .axis_desc_style((FONT_FAMILY, 13))
        .draw()?;
    Ok(chart)
}

#[allow(clippy::too_many_arguments)]
fn map_svg(
    title: &str,
    map: &PressureMap,
    value: &dyn Fn(usize) -> f64,
    unit: &str,
    scale_max: f64,
    diverging: bool,
    outline: Option<&[bool]>,
    measures: Option<&MapMeasures>,
) -> Result<String, PlotError> {
    ensure_font();
    let g = &map.grid;
    let err = |e: DrawingAreaErrorKind<std::io::Error>| PlotError::new(title, e);
    if !(scale_max.is_finite() && scale_max > 0.0) {
        return Err(PlotError::new(
            title,
            format!("colour scale top {scale_max} must be positive"),
        ));
    }
    let half_w = 0.5 * g.seat_width_m() * 1e3;
    let depth = g.seat_depth_m() * 1e3;
    let plot_h = 620u32;
    let plot_w =
        ((plot_h as f64 - 90.0) * (2.0 * half_w) / depth + 120.0).clamp(360.0, 1400.0) as u32;
    let mut buf = String::new();
    {
        let root = SVGBackend::with_string(&mut buf, (plot_w + 110, plot_h)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let (main, bar) = root.split_horizontally(plot_w);
        let mut chart = seat_pan_chart(&main, title, 20, half_w, depth).map_err(err)?;
        let (px, py) = (g.lateral_pitch_m * 1e3, g.fore_aft_pitch_m * 1e3);
        let cell_box = |k: usize| {
            let (r, c) = g.row_column(k);
            let x = g.lateral_centre_m(c) * 1e3;
            let y = g.fore_aft_centre_m(r) * 1e3;
            (x - 0.5 * px, y - 0.5 * py, x + 0.5 * px, y + 0.5 * py)
        };
        chart
            .draw_series((0..g.n_cells()).map(|k| {
                let (x0, y0, x1, y1) = cell_box(k);
                let v = value(k);
                let colour = if diverging {
                    diverging_colour(v / scale_max)
                } else if v > 0.0 {
                    heat_colour(v / scale_max)
                } else {
                    RGBColor(245, 245, 245)
                };
                Rectangle::new([(x0, y0), (x1, y1)], colour.filled())
            }))
            .map_err(err)?;
        if let Some(inside) = outline {
            let mut edges = Vec::new();
            for k in 0..g.n_cells() {
                if !inside[k] {
                    continue;
                }
                let (r, c) = g.row_column(k);
                let (x0, y0, x1, y1) = cell_box(k);
                let out = |rr: Option<usize>, cc: Option<usize>| match (rr, cc) {
                    (Some(rr), Some(cc)) if rr < g.rows && cc < g.columns => {
                        !inside[g.index(rr, cc)]
                    }
                    _ => true,
                };
                if out(r.checked_sub(1), Some(c)) {
                    edges.push([(x0, y0), (x1, y0)]);
                }
                if out(Some(r + 1), Some(c)) {
                    edges.push([(x0, y1), (x1, y1)]);
                }
                if out(Some(r), c.checked_sub(1)) {
                    edges.push([(x0, y0), (x0, y1)]);
                }
                if out(Some(r), Some(c + 1)) {
                    edges.push([(x1, y0), (x1, y1)]);
                }
            }
            chart
                .draw_series(
                    edges
                        .into_iter()
                        .map(|e| PathElement::new(e.to_vec(), BLACK.stroke_width(2))),
                )
                .map_err(err)?;
        }
        if let Some(m) = measures {
            for t in &m.tuberosities {
                let (x, y) = (t.lateral_mm, t.fore_aft_mm);
                let s = 0.8 * px.max(py).max(8.0);
                for seg in [
                    [(x - s, y - s), (x + s, y + s)],
                    [(x - s, y + s), (x + s, y - s)],
                ] {
                    chart
                        .draw_series(std::iter::once(PathElement::new(
                            seg.to_vec(),
                            RED.stroke_width(3),
                        )))
                        .map_err(err)?;
                }
            }
        }
        colour_bar(&bar, scale_max, unit, diverging).map_err(err)?;
        root.present().map_err(err)?;
    }
    Ok(buf)
}

fn colour_bar(
    bar: &DrawingArea<SVGBackend, Shift>,
    vmax: f64,
    unit: &str,
    diverging: bool,
) -> Result<(), DrawingAreaErrorKind<std::io::Error>> {
    let vmin = if diverging { -vmax } else { 0.0 };
    let mut cb = ChartBuilder::on(bar)
        .margin_top(50)
        .margin_bottom(54)
        .margin_right(50)
        .margin_left(4)
        .y_label_area_size(0)
        .set_label_area_size(LabelAreaPosition::Right, 44)
        .build_cartesian_2d(0.0..1.0, vmin..vmax)?;
    cb.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_label_formatter(&tick_label)
        .label_style((FONT_FAMILY, 12))
        .draw()?;
    let steps = 100;
    cb.draw_series((0..steps).map(|s| {
        let a = vmin + s as f64 / steps as f64 * (vmax - vmin);
        let b = vmin + (s + 1) as f64 / steps as f64 * (vmax - vmin);
        let u = (s as f64 + 0.5) / steps as f64;
        let colour = if diverging {
            diverging_colour(2.0 * u - 1.0)
        } else {
            heat_colour(u)
        };
        Rectangle::new([(0.0, a), (1.0, b)], colour.filled())
    }))?;
    let style = TextStyle::from((FONT_FAMILY, 13).into_font())
        .color(&BLACK)
        .pos(Pos::new(HPos::Center, VPos::Bottom));
    bar.draw(&Text::new(unit.to_string(), (40, 44), style))?;
    Ok(())
}

/// The static pressure map of a run \[mmHg\], on a fixed scale to `scale_mmhg`.
pub fn static_map_svg(run: &SurfaceRun, scale_mmhg: f64) -> Result<String, PlotError> {
    let inside: Vec<bool> = (0..run.map.grid.n_cells())
        .map(|k| run.map.mmhg(k) >= CONTACT_THRESHOLD_MMHG)
        .collect();
    heat_map_svg(
        &format!("{}: static interface pressure", run.design.design.name),
        &run.map,
        &|k| run.map.mmhg(k),
        "mmHg",
        scale_mmhg,
        Some(&inside),
        run.measures.as_ref(),
    )
}

/// The dynamic pressure amplitude map at the seat resonance [mmHg per m/s²]
/// (scaled to its own largest value), or `None` without a linear result.
pub fn dynamic_map_svg(run: &SurfaceRun) -> Option<Result<String, PlotError>> {
    let lin = run.linear.as_ref()?;
    let m = &lin.dynamic_map;
    let top = (0..m.grid.n_cells())
        .map(|k| m.mmhg(k))
        .fold(0.0f64, f64::max);
    let f = lin.seat_resonance.peak_frequency_hz();
    Some(heat_map_svg(
        &format!("{}: dynamic pressure at {f:.2} Hz", run.design.design.name),
        m,
        &|k| m.mmhg(k),
        "mmHg/(m/s²)",
        if top > 0.0 { top } else { 1.0 },
        None,
        None,
    ))
}

/// The map as a CSV grid: a header `fore_aft_mm` then one `lateral_<x>_mm`
/// per column; one line per row, back to front; values in mmHg.
pub fn map_csv(map: &PressureMap) -> String {
    let g = &map.grid;
    let mut s = String::from("fore_aft_mm");
    for c in 0..g.columns {
        s += &format!(
            ",pressure_mmhg_at_lateral_{}_mm",
            fmt(g.lateral_centre_m(c) * 1e3)
        );
    }
    s.push('\n');
    for r in 0..g.rows {
        s += &fmt(g.fore_aft_centre_m(r) * 1e3);
        for c in 0..g.columns {
            s += &format!(",{}", fmt(map.mmhg(g.index(r, c))));
        }
        s.push('\n');
    }
    s
}

/// A number for the CSV and JSON: six decimals, trailing zeros dropped.
fn fmt(v: f64) -> String {
    let t = format!("{:.6}", v);
    let t = t.trim_end_matches('0').trim_end_matches('.');
    if t == "-0" {
        "0".into()
    } else {
        t.to_string()
    }
}

/// One covered cell of a surface run, for the JSON and the per-cell CSV.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CellRow {
    /// Design name.
    pub design: String,
    /// Row, 1-based from the back.
    pub row: usize,
    /// Column, 1-based (from the centre line on a half seat).
    pub column: usize,
    /// Lateral centre \[mm\].
    pub lateral_mm: f64,
    /// Fore-aft centre from the back \[mm\].
    pub fore_aft_mm: f64,
    /// Cell area \[mm²\].
    pub area_mm2: f64,
    /// Unloaded tissue thickness `T⁰` \[mm\].
    pub tissue_thickness_mm: f64,
    /// Unloaded clearance `D⁰` \[mm\].
    pub clearance_unloaded_mm: f64,
    /// Effective clearance `D` on this cushion \[mm\].
    pub clearance_mm: f64,
    /// Tissue-law scale `F0` of the cell \[N\].
    pub f0_n: f64,
    /// `F0 / A` \[kPa\].
    pub f0_kpa: f64,
    /// Whether the cell counts as thigh.
    pub thigh: bool,
    /// Top layer's material (empty for the stiff seat).
    pub layer1_material: String,
    /// Top layer's thickness \[mm\] (0 for the stiff seat).
    pub layer1_thickness_mm: f64,
    /// Bottom layer's material (empty for fewer than two layers).
    pub layer2_material: String,
    /// Bottom layer's thickness \[mm\] (0 for fewer than two layers).
    pub layer2_thickness_mm: f64,
    /// Contact force \[N\].
    pub force_n: f64,
    /// Contact pressure \[kPa\].
    pub pressure_kpa: f64,
    /// Contact pressure \[mmHg\].
    pub pressure_mmhg: f64,
    /// Tissue compression ratio `δ/T⁰` (0 out of contact).
    pub tissue_compression: f64,
}

/// The covered cells of a run, in the contact model's column order.
pub fn cell_rows(run: &SurfaceRun) -> Vec<CellRow> {
    let s = &run.surface;
    let g = &s.grid;
    let a = g.cell_area_m2();
    (0..run.system.n_columns())
        .map(|i| {
            let (r, c) = g.row_column(s.cell_of_column[i]);
            let t = &s.occupant.columns[i];
            let col = &run.system.columns[i];
            let piece = |j: usize| {
                col.pieces()
                    .get(j)
                    .map(|p| {
                        (
                            run.system.materials[p.material].name.clone(),
                            p.thickness_m * 1e3,
                        )
                    })
                    .unwrap_or_default()
            };
            let (m1, t1) = piece(0);
            let (m2, t2) = piece(1);
            let f = run.statics.column_forces_n[i];
            CellRow {
                design: run.design.design.name.clone(),
                row: r + 1,
                column: c + 1,
                lateral_mm: g.lateral_centre_m(c) * 1e3,
                fore_aft_mm: g.fore_aft_centre_m(r) * 1e3,
                area_mm2: a * 1e6,
                tissue_thickness_mm: t.thickness_m * 1e3,
                clearance_unloaded_mm: t.clearance_m * 1e3,
                clearance_mm: col.clearance_m * 1e3,
                f0_n: t.f0_n,
                f0_kpa: t.f0_n / a / 1e3,
                thigh: s.is_thigh(i),
                layer1_material: m1,
                layer1_thickness_mm: t1,
                layer2_material: m2,
                layer2_thickness_mm: t2,
                force_n: f,
                pressure_kpa: f.max(0.0) / a / 1e3,
                pressure_mmhg: f.max(0.0) / a / PA_PER_MMHG,
                tissue_compression: run.report.tissue_compression[i],
            }
        })
        .collect()
}

/// The per-cell rows as CSV (units in the header names).
pub fn cell_rows_csv(rows: &[CellRow]) -> Result<String, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in rows {
        let mut r = r.clone();
        r.design = neutralise_cell(&r.design).into_owned();
        r.layer1_material = neutralise_cell(&r.layer1_material).into_owned();
        r.layer2_material = neutralise_cell(&r.layer2_material).into_owned();
        w.serialize(r)?;
    }
    let bytes = w
        .into_inner()
        .map_err(|e| csv::Error::from(e.into_error()))?;
    Ok(String::from_utf8(bytes).unwrap_or_default())
}

/// The grid of a surface run, for the JSON.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GridJson {
    /// Lateral pitch \[mm\].
    pub lateral_pitch_mm: f64,
    /// Fore-aft pitch \[mm\].
    pub fore_aft_pitch_mm: f64,
    /// Columns of the modelled grid.
    pub columns: usize,
    /// Rows.
    pub rows: usize,
    /// `"half"` (mirrored) or `"full"`.
    pub symmetry: &'static str,
}

/// The linearised part of the JSON.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SurfaceLinearJson {
    /// Frequency of the largest total contact force `|Σ F̂|` \[Hz\] (`None` at a band edge).
    pub seat_resonance_hz: Option<f64>,
    /// Where the total force is largest in the band \[Hz\].
    pub seat_peak_frequency_hz: f64,
    /// Largest total contact force amplitude, both halves [N per m/s²].
    pub seat_peak_total_force_n_per_ms2: f64,
    /// The strip's contact resonance, `max_k |F̂_k|` \[Hz\] (`None` at a band edge).
    pub cell_resonance_hz: Option<f64>,
    /// Largest cell amplitude in the band [N per m/s²].
    pub cell_peak_amplitude_n_per_ms2: f64,
    /// Frequencies of the sweep \[Hz\].
    pub frequencies_hz: Vec<f64>,
    /// Total contact force amplitude per frequency, both halves [N per m/s²].
    pub total_force_n_per_ms2: Vec<f64>,
    /// Cell amplitude at the seat resonance per covered cell [N per m/s²], in the order of `cells`.
    pub cell_amplitude_at_seat_resonance_n_per_ms2: Vec<f64>,
}

/// The JSON report of one surface run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SurfaceJson {
    /// Design name.
    pub design: String,
    /// Occupant surface name.
    pub occupant: String,
    /// The grid.
    pub grid: GridJson,
    /// Pelvis sink \[mm\].
    pub sink_mm: f64,
    /// Sum of the modelled cells' forces \[N\] (half of the seat's on a half seat).
    pub total_force_n: f64,
    /// Weight the modelled cells carry \[N\].
    pub weight_n: f64,
    /// Share of the load on the 48 mm band through the tuberosities.
    pub strip_band_share: f64,
    /// Cells in contact (force above 1e-6 N), modelled cells.
    pub contact_cells: usize,
    /// Flags of the static result (columns are the cells' positions in `cells`).
    pub flags: Vec<String>,
    /// The whole-seat map's measures (`None`: no cell reaches 5 mmHg).
    pub pressure_map: Option<MapMeasures>,
    /// The linearised response, when asked.
    pub linear: Option<SurfaceLinearJson>,
    /// Every covered cell.
    pub cells: Vec<CellRow>,
}

/// The JSON report of `run`.
pub fn surface_json(run: &SurfaceRun) -> SurfaceJson {
    let g = &run.surface.grid;
    let linear = run.linear.as_ref().map(|l| {
        let m = &l.dynamic_map;
        let a = g.cell_area_m2();
        let full = g.mirror_map();
        // The dynamic map is the whole seat; read each modelled cell back.
        let mut of_cell = vec![0.0; g.n_cells()];
        for (k_full, &k) in full.iter().enumerate() {
            of_cell[k] = m.pressures_kpa[k_full] * 1e3 * a;
        }
        SurfaceLinearJson {
            seat_resonance_hz: l.seat_resonance.f_hz(),
            seat_peak_frequency_hz: l.seat_resonance.peak_frequency_hz(),
            seat_peak_total_force_n_per_ms2: g.symmetry.mirror_factor() * l.seat_resonance.peak(),
            cell_resonance_hz: l.sweep.resonance_hz,
            cell_peak_amplitude_n_per_ms2: l.sweep.peak_amplitude_n_per_ms2,
            frequencies_hz: l.sweep.frequencies_hz.clone(),
            total_force_n_per_ms2: l.total_force_n_per_ms2.clone(),
            cell_amplitude_at_seat_resonance_n_per_ms2: run
                .surface
                .cell_of_column
                .iter()
                .map(|&k| of_cell[k])
                .collect(),
        }
    });
    SurfaceJson {
        design: run.design.design.name.clone(),
        occupant: run.surface.occupant.name.clone(),
        grid: GridJson {
            lateral_pitch_mm: g.lateral_pitch_m * 1e3,
            fore_aft_pitch_mm: g.fore_aft_pitch_m * 1e3,
            columns: g.columns,
            rows: g.rows,
            symmetry: g.symmetry.as_str(),
        },
        sink_mm: run.report.sink_mm,
        total_force_n: run.report.total_force_n,
        weight_n: run.report.weight_n,
        strip_band_share: run.strip_band_share,
        contact_cells: run.report.contact_columns,
        flags: run.report.flags.labels(),
        pressure_map: run.measures.clone(),
        linear,
        cells: cell_rows(run),
    }
}
