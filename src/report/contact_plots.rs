//! SVG plots of the contact model (docs/model.md §2.4):
//!
//! - [`force_distribution_svg`]: static contact force `F_i` \[N\] against the
//!   lateral column centre `(i − 0.5)·pitch` \[mm\] for one or several designs
//!   (the paper's Fig. 5);
//! - [`frequency_map_svg`]: a heat map of a per-column, per-frequency quantity
//!   (linearised amplitude `|F̂_i(f)|` [N per m/s²] or nonlinear max force \[N\]),
//!   the paper's Fig. 6;
//! - [`layout_svg`]: a cross-section of a design: seat plate, cushion
//!   columns coloured by material, the unloaded tissue and pelvis contour, and
//!   optional contact-force bars.
//!
//! Every function calls [`ensure_font`] first and returns the SVG text; the
//! caller decides where it goes (a file, or inline in the HTML report).

use super::svg::{ensure_font, palette, PlotError, FONT_FAMILY};
use crate::cushion::Design;
use crate::occupant::Occupant;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;

/// Fill colour of a material: fixed for the embedded library's names, so the
/// same material looks the same in every drawing; other names take palette
/// colours in order of first appearance (`fallback_index`).
pub fn material_colour(name: &str, fallback_index: usize) -> RGBColor {
    match name {
        "MAT1" => RGBColor(74, 112, 169),
        "MAT2" => RGBColor(247, 208, 112),
        "MAT3" => RGBColor(122, 182, 136),
        "PU-SOFT" => RGBColor(250, 236, 190),
        "PU-FIRM" => RGBColor(52, 78, 120),
        "HR-TABULATED" => RGBColor(171, 205, 239),
        "VISCO-MEMORY" => RGBColor(196, 150, 206),
        "GEL-PAD" => RGBColor(120, 196, 214),
        _ => palette(fallback_index),
    }
}

const TISSUE_FILL: RGBColor = RGBColor(244, 190, 178);
const TISSUE_EDGE: RGBColor = RGBColor(170, 60, 60);
const BONE_FILL: RGBColor = RGBColor(232, 226, 208);
const BONE_EDGE: RGBColor = RGBColor(120, 110, 90);
const PLATE_FILL: RGBColor = RGBColor(90, 90, 90);
const FORCE_FILL: RGBColor = RGBColor(200, 60, 50);

fn err(path: &str) -> impl Fn(DrawingAreaErrorKind<std::io::Error>) -> PlotError + '_ {
    move |e| PlotError::new(path, e)
}

/// Column centres `(i − 0.5)·pitch` \[mm\] of the occupant.
pub fn column_centres_mm(occupant: &Occupant) -> Vec<f64> {
    (0..occupant.n_columns())
        .map(|i| occupant.column_centre_m(i) * 1e3)
        .collect()
}

/// Static force distribution (paper Fig. 5): force \[N\] against the lateral
/// distance of the column centre from the centre line \[mm\], one line with
/// markers per `(label, forces_n)` series (each with one force per column).
pub fn force_distribution_svg(
    title: &str,
    occupant: &Occupant,
    series: &[(String, Vec<f64>)],
) -> Result<String, PlotError> {
    ensure_font();
    let path = title;
    let n = occupant.n_columns();
    if series.is_empty() {
        return Err(PlotError::new(path, "no series to plot"));
    }
    for (label, f) in series {
        if f.len() != n {
            return Err(PlotError::new(
                path,
                format!(
                    "series '{label}' has {} forces, the occupant {n} columns",
                    f.len()
                ),
            ));
        }
        if f.iter().any(|v| !v.is_finite()) {
            return Err(PlotError::new(
                path,
                format!("series '{label}' has a non-finite force"),
            ));
        }
    }
    let x = column_centres_mm(occupant);
    let pitch = occupant.column_pitch_m * 1e3;
    let fmax = series
        .iter()
        .flat_map(|(_, f)| f.iter())
        .cloned()
        .fold(0.0f64, f64::max);
    let ymax = nice_ceiling(fmax * 1.08).max(1e-6);
    let mut buf = String::new();
    {
        let root = SVGBackend::with_string(&mut buf, (900, 560)).into_drawing_area();
        root.fill(&WHITE).map_err(err(path))?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, (FONT_FAMILY, 22))
            .margin(18)
            .x_label_area_size(48)
            .y_label_area_size(64)
            .build_cartesian_2d(0.0..(n as f64 * pitch), 0.0..ymax)
            .map_err(err(path))?;
        chart
            .configure_mesh()
            .x_desc("lateral distance of column centre from the centre line [mm]")
            .y_desc("static contact force per column [N]")
            .x_label_formatter(&tick_label)
            .y_label_formatter(&tick_label)
            .label_style((FONT_FAMILY, 14))
            .axis_desc_style((FONT_FAMILY, 15))
            .bold_line_style(RGBColor(225, 225, 225))
            .light_line_style(WHITE)
            .draw()
            .map_err(err(path))?;
        for (k, (label, f)) in series.iter().enumerate() {
            let c = palette(k);
            let pts: Vec<(f64, f64)> = x.iter().cloned().zip(f.iter().cloned()).collect();
            chart
                .draw_series(LineSeries::new(pts.clone(), c.stroke_width(2)))
                .map_err(err(path))?
                .label(label.clone())
                .legend(move |(x, y)| {
                    EmptyElement::at((x, y))
                        + PathElement::new(vec![(0, 0), (22, 0)], c.stroke_width(2))
                        + Circle::new((11, 0), 4, c.filled())
                });
            chart
                .draw_series(pts.iter().map(|&p| Circle::new(p, 4, c.filled())))
                .map_err(err(path))?;
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.9))
            .border_style(RGBColor(160, 160, 160))
            .label_font((FONT_FAMILY, 14))
            .draw()
            .map_err(err(path))?;
        root.present().map_err(err(path))?;
    }
    Ok(buf)
}

/// Axis tick text: up to two decimals, trailing zeros dropped (`100`, `2.5`).
pub fn tick_label(v: &f64) -> String {
    let t = format!("{:.2}", v);
    let t = t.trim_end_matches('0').trim_end_matches('.');
    if t == "-0" {
        "0".into()
    } else {
        t.to_string()
    }
}

/// A round number ≥ `v` (1, 2, 2.5, 5 × 10^k) for axis limits.
fn nice_ceiling(v: f64) -> f64 {
    if v.is_nan() || v <= 0.0 || !v.is_finite() {
        return 1.0;
    }
    let p = 10f64.powf(v.log10().floor());
    for m in [1.0, 1.2, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0] {
        if m * p >= v {
            return m * p;
        }
    }
    10.0 * p
}

/// Colour of `t ∈ [0, 1]` on a perceptually ordered map (viridis stops,
/// linear between them).
pub fn heat_colour(t: f64) -> RGBColor {
    const STOPS: [(f64, f64, f64); 6] = [
        (68.0, 1.0, 84.0),
        (65.0, 68.0, 135.0),
        (42.0, 120.0, 142.0),
        (34.0, 168.0, 132.0),
        (122.0, 209.0, 81.0),
        (253.0, 231.0, 37.0),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let s = t * (STOPS.len() - 1) as f64;
    let i = (s.floor() as usize).min(STOPS.len() - 2);
    let u = s - i as f64;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    let mix = |x: f64, y: f64| (x + (y - x) * u).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Heat map of `values[k][i]` (frequency `frequencies_hz[k]`, column `i + 1`),
/// the paper's Fig. 6: frequency \[Hz\] on x, column (with its lateral centre
/// \[mm\]) on y, colour = value in `unit`, with a colour bar.
pub fn frequency_map_svg(
    title: &str,
    occupant: &Occupant,
    frequencies_hz: &[f64],
    values: &[Vec<f64>],
    unit: &str,
) -> Result<String, PlotError> {
    ensure_font();
    let path = title;
    let n = occupant.n_columns();
    if frequencies_hz.is_empty() || values.len() != frequencies_hz.len() {
        return Err(PlotError::new(
            path,
            "one row of column values per frequency is needed",
        ));
    }
    if values.iter().any(|r| r.len() != n) {
        return Err(PlotError::new(
            path,
            format!("every row needs {n} column values"),
        ));
    }
    let vmax = values
        .iter()
        .flatten()
        .cloned()
        .filter(|v| v.is_finite())
        .fold(0.0f64, f64::max);
    let vmax = if vmax > 0.0 { vmax } else { 1.0 };
    // Cell edges: half-way between frequencies.
    let nf = frequencies_hz.len();
    let step = if nf > 1 {
        frequencies_hz[1] - frequencies_hz[0]
    } else {
        1.0
    };
    let edge = |k: usize| -> (f64, f64) {
        let lo = if k == 0 {
            frequencies_hz[0] - 0.5 * step
        } else {
            0.5 * (frequencies_hz[k - 1] + frequencies_hz[k])
        };
        let hi = if k + 1 == nf {
            frequencies_hz[k] + 0.5 * step
        } else {
            0.5 * (frequencies_hz[k] + frequencies_hz[k + 1])
        };
        (lo, hi)
    };
    let (x0, x1) = (edge(0).0, edge(nf - 1).1);
    let mut buf = String::new();
    {
        let root = SVGBackend::with_string(&mut buf, (960, 560)).into_drawing_area();
        root.fill(&WHITE).map_err(err(path))?;
        let (main, bar) = root.split_horizontally(850);
        let mut chart = ChartBuilder::on(&main)
            .caption(title, (FONT_FAMILY, 22))
            .margin(18)
            .x_label_area_size(48)
            .y_label_area_size(110)
            .build_cartesian_2d(x0..x1, 0.5..(n as f64 + 0.5))
            .map_err(err(path))?;
        let centres = column_centres_mm(occupant);
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("frequency [Hz]")
            .y_desc("column (centre from the centre line)")
            .x_label_formatter(&tick_label)
            .y_labels(n)
            .y_label_formatter(&|y| {
                let i = y.round() as usize;
                if i >= 1 && i <= centres.len() && (y - i as f64).abs() < 1e-6 {
                    format!("{i} ({:.0} mm)", centres[i - 1])
                } else {
                    String::new()
                }
            })
            .label_style((FONT_FAMILY, 13))
            .axis_desc_style((FONT_FAMILY, 15))
            .draw()
            .map_err(err(path))?;
        chart
            .draw_series(
                (0..nf)
                    .flat_map(|k| {
                        let (lo, hi) = edge(k);
                        (0..n).map(move |i| (k, i, lo, hi))
                    })
                    .map(|(k, i, lo, hi)| {
                        let v = values[k][i];
                        Rectangle::new(
                            [(lo, i as f64 + 0.5), (hi, i as f64 + 1.5)],
                            heat_colour(v / vmax).filled(),
                        )
                    }),
            )
            .map_err(err(path))?;
        // Colour bar.
        let mut cb = ChartBuilder::on(&bar)
            .margin_top(58)
            .margin_bottom(66)
            .margin_right(45)
            .margin_left(4)
            .y_label_area_size(0)
            .set_label_area_size(LabelAreaPosition::Right, 40)
            .build_cartesian_2d(0.0..1.0, 0.0..vmax)
            .map_err(err(path))?;
        cb.configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_label_formatter(&tick_label)
            .label_style((FONT_FAMILY, 12))
            .axis_desc_style((FONT_FAMILY, 13))
            .draw()
            .map_err(err(path))?;
        let steps = 100;
        cb.draw_series((0..steps).map(|s| {
            let a = s as f64 / steps as f64 * vmax;
            let b = (s + 1) as f64 / steps as f64 * vmax;
            Rectangle::new(
                [(0.0, a), (1.0, b)],
                heat_colour((s as f64 + 0.5) / steps as f64).filled(),
            )
        }))
        .map_err(err(path))?;
        let unit_style = TextStyle::from((FONT_FAMILY, 13).into_font())
            .color(&BLACK)
            .pos(Pos::new(HPos::Center, VPos::Bottom));
        bar.draw(&Text::new(unit.to_string(), (52, 52), unit_style))
            .map_err(err(path))?;
        root.present().map_err(err(path))?;
    }
    Ok(buf)
}

/// Cross-section of `design` under `occupant`, mirrored about the centre line
/// so the whole strip is seen: the seat plate, each cushion column piece
/// coloured by its material (heights `TC_l,i` with the shaped rule applied),
/// the unloaded soft tissue from `H_i + D_i` to `H_i + D_i + T_i⁰` \[mm\] over
/// it (`H_i` the cushion height, `D_i` the effective clearance) and the
/// pelvis contour above. With `forces_n` (one per column) a panel below draws
/// the contact force of every column as a bar \[N\].
pub fn layout_svg(
    title: &str,
    occupant: &Occupant,
    design: &Design,
    forces_n: Option<&[f64]>,
) -> Result<String, PlotError> {
    ensure_font();
    let path = title;
    let n = occupant.n_columns();
    design
        .check(occupant)
        .map_err(|e| PlotError::new(path, e))?;
    if let Some(f) = forces_n {
        if f.len() != n {
            return Err(PlotError::new(
                path,
                format!("{} forces given, the occupant has {n} columns", f.len()),
            ));
        }
        if f.iter().any(|v| !v.is_finite()) {
            return Err(PlotError::new(path, "a force is not finite"));
        }
    }
    let pitch = occupant.column_pitch_m * 1e3;
    let thick_mm: Vec<Vec<f64>> = design
        .thicknesses_m(occupant)
        .iter()
        .map(|l| l.iter().map(|t| t * 1e3).collect())
        .collect();
    let clear_mm: Vec<f64> = design
        .clearances_m(occupant)
        .iter()
        .map(|d| d * 1e3)
        .collect();
    let height_mm: Vec<f64> = (0..n)
        .map(|i| thick_mm.iter().map(|l| l[i]).sum())
        .collect();
    let tissue_lo: Vec<f64> = (0..n).map(|i| height_mm[i] + clear_mm[i]).collect();
    let tissue_hi: Vec<f64> = (0..n)
        .map(|i| tissue_lo[i] + occupant.columns[i].thickness_m * 1e3)
        .collect();
    let top = tissue_hi.iter().cloned().fold(0.0f64, f64::max);
    let half_w = n as f64 * pitch;
    let plate = 6.0;
    let (y0, y1) = (-plate - 2.0, top + 14.0);
    // Equal scale in x and y for a true cross-section.
    let plot_w = 880.0;
    let px_per_mm = plot_w / (2.0 * half_w);
    let section_h = ((y1 - y0) * px_per_mm) as u32 + 110;
    let bars_h = if forces_n.is_some() { 230 } else { 0 };
    let mut names: Vec<String> = Vec::new();
    for layer in &design.layers {
        for m in &layer.materials {
            if !names.contains(m) {
                names.push(m.clone());
            }
        }
    }
    let legend_rows = legend_layout(&legend_labels(&names), plot_w as i32 + 30)
        .last()
        .map(|e| e.1 + 1)
        .unwrap_or(1);
    let legend_h = 22 + 26 * legend_rows as u32;
    let width = plot_w as u32 + 100;
    let mut buf = String::new();
    {
        let root = SVGBackend::with_string(&mut buf, (width, section_h + bars_h + legend_h))
            .into_drawing_area();
        root.fill(&WHITE).map_err(err(path))?;
        let (upper, lower) = root.split_vertically(section_h);
        let (bars_area, legend_area) = lower.split_vertically(bars_h);

        let mut chart = ChartBuilder::on(&upper)
            .caption(title, (FONT_FAMILY, 22))
            .margin_left(10)
            .margin_right(20)
            .margin_top(12)
            .x_label_area_size(if forces_n.is_some() { 0 } else { 40 })
            .y_label_area_size(60)
            .build_cartesian_2d(-half_w..half_w, y0..y1)
            .map_err(err(path))?;
        let mut mesh = chart.configure_mesh();
        mesh.disable_mesh()
            .x_label_formatter(&tick_label)
            .y_label_formatter(&tick_label)
            .y_desc("height above the seat plate [mm]")
            .label_style((FONT_FAMILY, 13))
            .axis_desc_style((FONT_FAMILY, 14));
        if forces_n.is_none() {
            mesh.x_desc("lateral position from the centre line [mm]");
        }
        mesh.draw().map_err(err(path))?;

        // Seat plate.
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [(-half_w, -plate), (half_w, 0.0)],
                PLATE_FILL.filled(),
            )))
            .map_err(err(path))?;
        // Cushion columns, bottom layer first; mirrored.
        let colour_of =
            |m: &str| material_colour(m, names.iter().position(|x| x == m).unwrap_or(0));
        let n_layers = design.layers.len();
        let mut base = vec![0.0; n];
        for l in (0..n_layers).rev() {
            let mut rects = Vec::new();
            for i in 0..n {
                let (a, b) = (base[i], base[i] + thick_mm[l][i]);
                let c = colour_of(&design.layers[l].materials[i]);
                for s in [-1.0, 1.0] {
                    let (xa, xb) = (s * i as f64 * pitch, s * (i + 1) as f64 * pitch);
                    rects.push(Rectangle::new([(xa, a), (xb, b)], c.filled()));
                    rects.push(Rectangle::new(
                        [(xa, a), (xb, b)],
                        WHITE.mix(0.9).stroke_width(1),
                    ));
                }
                base[i] = b;
            }
            chart.draw_series(rects).map_err(err(path))?;
            // Zone labels: runs of equal material in the right half.
            let mats = &design.layers[l].materials;
            let mut start = 0;
            for i in 1..=n {
                if i == n || mats[i] != mats[start] {
                    let run = (i - start) as f64 * pitch;
                    let lo = if l + 1 < n_layers {
                        (start..i)
                            .map(|k| base[k] - thick_mm[l][k])
                            .fold(f64::NEG_INFINITY, f64::max)
                    } else {
                        (start..i)
                            .map(|k| base[k] - thick_mm[l][k])
                            .fold(f64::NEG_INFINITY, f64::max)
                    };
                    let hi = (start..i).map(|k| base[k]).fold(f64::INFINITY, f64::min);
                    let text_px = mats[start].chars().count() as f64 * 7.2 + 6.0;
                    if run * px_per_mm >= text_px && hi - lo > 7.0 {
                        let xm = 0.5 * (start as f64 + i as f64) * pitch;
                        let label = mats[start].clone();
                        let dark = is_dark(colour_of(&label));
                        let style = TextStyle::from((FONT_FAMILY, 12).into_font())
                            .color(if dark { &WHITE } else { &BLACK })
                            .pos(Pos::new(HPos::Center, VPos::Center));
                        for s in [-1.0, 1.0] {
                            chart
                                .draw_series(std::iter::once(Text::new(
                                    label.clone(),
                                    (s * xm, 0.5 * (lo + hi)),
                                    style.clone(),
                                )))
                                .map_err(err(path))?;
                        }
                    }
                    start = i;
                }
            }
        }
        // Soft tissue (staircase per column) and the pelvis above it.
        let mut tissue = Vec::new();
        let mut bone = Vec::new();
        for i in 0..n {
            for s in [-1.0, 1.0] {
                let (xa, xb) = (s * i as f64 * pitch, s * (i + 1) as f64 * pitch);
                tissue.push(Rectangle::new(
                    [(xa, tissue_lo[i]), (xb, tissue_hi[i])],
                    TISSUE_FILL.filled(),
                ));
                bone.push(Rectangle::new(
                    [(xa, tissue_hi[i]), (xb, y1)],
                    BONE_FILL.filled(),
                ));
            }
        }
        chart.draw_series(bone).map_err(err(path))?;
        chart.draw_series(tissue).map_err(err(path))?;
        // Contours of the lumped columns (staircase), mirrored.
        let contour = |ys: &[f64]| -> Vec<(f64, f64)> {
            let mut v: Vec<(f64, f64)> = Vec::with_capacity(4 * n);
            for i in (0..n).rev() {
                v.push((-((i + 1) as f64) * pitch, ys[i]));
                v.push((-(i as f64) * pitch, ys[i]));
            }
            for (i, &y) in ys[..n].iter().enumerate() {
                v.push((i as f64 * pitch, y));
                v.push(((i + 1) as f64 * pitch, y));
            }
            v
        };
        chart
            .draw_series(LineSeries::new(
                contour(&tissue_lo),
                TISSUE_EDGE.stroke_width(2),
            ))
            .map_err(err(path))?;
        chart
            .draw_series(LineSeries::new(
                contour(&tissue_hi),
                BONE_EDGE.stroke_width(2),
            ))
            .map_err(err(path))?;
        chart
            .draw_series(DashedLineSeries::new(
                vec![(0.0, y0), (0.0, y1)],
                6,
                4,
                BLACK.mix(0.6).stroke_width(1),
            ))
            .map_err(err(path))?;
        let note = TextStyle::from((FONT_FAMILY, 12).into_font())
            .color(&BONE_EDGE)
            .pos(Pos::new(HPos::Left, VPos::Top));
        chart
            .draw_series(std::iter::once(Text::new(
                "pelvis".to_string(),
                (-half_w + 3.0, y1 - 2.0),
                note,
            )))
            .map_err(err(path))?;

        if let Some(f) = forces_n {
            draw_force_bars(&bars_area, path, occupant, f)?;
        }
        draw_legend(&legend_area, path, &names, &colour_of)?;
        root.present().map_err(err(path))?;
    }
    Ok(buf)
}

/// Writes [`layout_svg`] to the file `path` (for callers that draw one file).
pub fn layout_drawing(
    path: &Path,
    title: &str,
    occupant: &Occupant,
    design: &Design,
    forces_n: Option<&[f64]>,
) -> Result<(), PlotError> {
    super::svg::write_svg(path, &layout_svg(title, occupant, design, forces_n)?)
}

fn is_dark(c: RGBColor) -> bool {
    0.299 * c.0 as f64 + 0.587 * c.1 as f64 + 0.114 * c.2 as f64 <= 128.0
}

fn draw_force_bars(
    area: &DrawingArea<SVGBackend, Shift>,
    path: &str,
    occupant: &Occupant,
    f: &[f64],
) -> Result<(), PlotError> {
    let n = occupant.n_columns();
    let pitch = occupant.column_pitch_m * 1e3;
    let half_w = n as f64 * pitch;
    let fmax = nice_ceiling(f.iter().cloned().fold(0.0f64, f64::max) * 1.15).max(1e-6);
    let mut chart = ChartBuilder::on(area)
        .margin_left(10)
        .margin_right(20)
        .margin_bottom(4)
        .x_label_area_size(42)
        .y_label_area_size(60)
        .build_cartesian_2d(-half_w..half_w, 0.0..fmax)
        .map_err(err(path))?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .light_line_style(RGBColor(235, 235, 235))
        .x_desc("lateral position from the centre line [mm]")
        .y_desc("contact force [N]")
        .x_label_formatter(&tick_label)
        .y_label_formatter(&tick_label)
        .label_style((FONT_FAMILY, 13))
        .axis_desc_style((FONT_FAMILY, 14))
        .draw()
        .map_err(err(path))?;
    let mut bars = Vec::new();
    for (i, &fi) in f[..n].iter().enumerate() {
        for s in [-1.0, 1.0] {
            let (xa, xb) = (s * (i as f64 + 0.15) * pitch, s * (i as f64 + 0.85) * pitch);
            bars.push(Rectangle::new([(xa, 0.0), (xb, fi)], FORCE_FILL.filled()));
        }
    }
    chart.draw_series(bars).map_err(err(path))?;
    let style = TextStyle::from((FONT_FAMILY, 10).into_font())
        .color(&BLACK)
        .pos(Pos::new(HPos::Center, VPos::Bottom));
    chart
        .draw_series((0..n).map(|i| {
            Text::new(
                format_force(f[i]),
                ((i as f64 + 0.5) * pitch, f[i] + 0.01 * fmax),
                style.clone(),
            )
        }))
        .map_err(err(path))?;
    chart
        .draw_series(DashedLineSeries::new(
            vec![(0.0, 0.0), (0.0, fmax)],
            6,
            4,
            BLACK.mix(0.6).stroke_width(1),
        ))
        .map_err(err(path))?;
    Ok(())
}

fn format_force(f: f64) -> String {
    if f >= 100.0 {
        format!("{f:.0}")
    } else if f >= 0.05 {
        format!("{f:.1}")
    } else {
        "0".into()
    }
}

/// Legend labels: the materials, then the tissue, the pelvis and the plate.
fn legend_labels(names: &[String]) -> Vec<String> {
    let mut v: Vec<String> = names.to_vec();
    v.extend(
        ["soft tissue (unloaded)", "pelvis", "seat plate"]
            .iter()
            .map(|s| s.to_string()),
    );
    v
}

/// Legend entry positions `(x [px], row)`, wrapping at `width` px.
fn legend_layout(labels: &[String], width: i32) -> Vec<(i32, usize)> {
    let mut out = Vec::with_capacity(labels.len());
    let (mut x, mut row) = (70, 0);
    for l in labels {
        let w = 24 + (l.chars().count() as i32) * 7 + 26;
        if x + w > width && x > 70 {
            x = 70;
            row += 1;
        }
        out.push((x, row));
        x += w;
    }
    out
}

fn draw_legend(
    area: &DrawingArea<SVGBackend, Shift>,
    path: &str,
    names: &[String],
    colour_of: &dyn Fn(&str) -> RGBColor,
) -> Result<(), PlotError> {
    let font = TextStyle::from((FONT_FAMILY, 13).into_font())
        .color(&BLACK)
        .pos(Pos::new(HPos::Left, VPos::Center));
    let labels = legend_labels(names);
    let width = area.dim_in_pixel().0 as i32 - 20;
    let fixed = [TISSUE_FILL, BONE_FILL, PLATE_FILL];
    for (k, (label, (x, row))) in labels.iter().zip(legend_layout(&labels, width)).enumerate() {
        let c = if k < names.len() {
            colour_of(label)
        } else {
            fixed[k - names.len()]
        };
        let y = 20 + 26 * row as i32;
        area.draw(&Rectangle::new([(x, y - 8), (x + 18, y + 8)], c.filled()))
            .map_err(err(path))?;
        area.draw(&Rectangle::new(
            [(x, y - 8), (x + 18, y + 8)],
            RGBColor(120, 120, 120).stroke_width(1),
        ))
        .map_err(err(path))?;
        area.draw(&Text::new(label.clone(), (x + 24, y), font.clone()))
            .map_err(err(path))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::defaults::reference_design;

    #[test]
    fn layout_and_distribution_draw_svg() {
        let o = crate::io::defaults::reference_occupant();
        let d = reference_design("shaped-3mat").unwrap();
        let f: Vec<f64> = (0..13).map(|i| 10.0 + i as f64).collect();
        let text = layout_svg("shaped-3mat", &o, &d, Some(&f)).unwrap();
        assert!(
            text.starts_with("<svg")
                && text.contains("MAT2")
                && text.trim_end().ends_with("</svg>")
        );
        let dist =
            force_distribution_svg("t", &o, &[("a".into(), f.clone()), ("b".into(), f.clone())])
                .unwrap();
        assert!(dist.contains("</svg>"));
        assert!(force_distribution_svg("t", &o, &[("a".into(), vec![1.0; 3])]).is_err());
        assert!(layout_svg("x", &o, &d, Some(&[f64::NAN; 13])).is_err());
        let map =
            frequency_map_svg("m", &o, &[1.0, 2.0], &[vec![1.0; 13], vec![2.0; 13]], "N").unwrap();
        assert!(map.contains("</svg>"));
    }

    #[test]
    fn heat_colour_ends_and_nice_ceiling() {
        assert_eq!(heat_colour(0.0), RGBColor(68, 1, 84));
        assert_eq!(heat_colour(1.0), RGBColor(253, 231, 37));
        assert_eq!(heat_colour(f64::NAN), RGBColor(68, 1, 84));
        assert_eq!(nice_ceiling(81.9), 100.0);
        assert_eq!(nice_ceiling(17.3), 20.0);
        assert_eq!(nice_ceiling(0.0), 1.0);
    }
}
