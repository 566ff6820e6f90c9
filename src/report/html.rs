//! The HTML report (`cushion report`): one self-contained page with every
//! drawing inline as SVG and every table as HTML, nothing fetched from the
//! network, readable on screen and in print.
//!
//! The page always holds the sections of [`SECTION_IDS`], in that order; a
//! section whose data are missing says "not available" rather than being
//! left out, so a reader (and the browser test) always finds the same
//! structure. The only script sorts the tables with class `sortable` when a
//! header is clicked; it records any script error in `#js-errors`.

use super::comfort_plots::transmissibility_svg;
use super::contact_plots::{force_distribution_svg, frequency_map_svg, layout_svg};
use super::cutting_list::{CutBlock, CuttingSpec, Mirroring};
use super::material_plots::material_curves_svg;
use super::simulation_plots::{linear_peak_svg, nonlinear_peak_svg, SimulatedDesign};
use super::svg::{line_chart_svg, Series};
use crate::comfort::assess::ComfortAssessment;
use crate::guidelines::{CheckReport, Outcome};
use crate::io::material_meta::MaterialMeta;
use crate::io::search_folder::ranking::{RankingRow, ReferenceRow};
use crate::io::search_folder::report_input::SearchOutput;
use crate::materials::Material;
use crate::occupant::Occupant;
use crate::pressure::PressureMeasures;
use crate::search::objectives::{Fidelity, Objectives};
use std::fmt::Write;

/// Section ids of the page, in order (each is an `<section id=…>`).
pub const SECTION_IDS: [&str; 12] = [
    "layout",
    "pressure",
    "linear",
    "nonlinear",
    "comfort",
    "ranking",
    "pareto",
    "guidelines",
    "cutting-list",
    "materials",
    "spec",
    "population",
];

/// Text shown where data are missing.
pub const NOT_AVAILABLE: &str = "not available";

/// The detailed results of the design the report is about.
#[derive(Debug, Clone, Copy)]
pub struct DesignResults<'a> {
    /// Static, linear and nonlinear results.
    pub sim: SimulatedDesign<'a>,
    /// Its interface-pressure measures.
    pub pressure: Option<&'a PressureMeasures>,
    /// Its comfort assessment.
    pub comfort: Option<&'a ComfortAssessment>,
    /// Its cutting list and the spec it was made with.
    pub cutting: Option<(&'a [CutBlock], CuttingSpec)>,
    /// Its guideline check.
    pub check: Option<&'a CheckReport>,
}

/// One occupant's results for the design.
#[derive(Debug, Clone, PartialEq)]
pub struct OccupantRow {
    /// Occupant name.
    pub occupant: String,
    /// Seated mass \[kg\].
    pub seated_mass_kg: f64,
    /// Sink \[mm\].
    pub sink_mm: f64,
    /// Static PMR.
    pub static_pmr: f64,
    /// Peak pressure \[mmHg\].
    pub peak_pressure_mmhg: Option<f64>,
    /// Contact resonance \[Hz\].
    pub resonance_hz: Option<f64>,
    /// Peak dynamic force [N per m/s²].
    pub peak_force_n_per_ms2: Option<f64>,
    /// Guidelines failed (None: not checked).
    pub guidelines_failed: Option<usize>,
}

/// Everything the page shows.
#[derive(Debug, Clone)]
pub struct ReportData<'a> {
    /// Page title.
    pub title: String,
    /// One line under the title (what was run, with which program version).
    pub subtitle: String,
    /// The occupant the design results are for.
    pub occupant: &'a Occupant,
    /// The design in detail (the top design of a search).
    pub design: Option<DesignResults<'a>>,
    /// A search output, when the report is of a search.
    pub search: Option<&'a SearchOutput>,
    /// The search rank of the design shown in detail (None: not from a search).
    pub rank: Option<usize>,
    /// Materials to list (curves drawn for these).
    pub materials: Vec<&'a Material>,
    /// Their descriptive fields (provenance, price).
    pub material_meta: &'a [MaterialMeta],
    /// The spec: `(heading, text)` blocks shown preformatted.
    pub spec: Vec<(String, String)>,
    /// Per-occupant results (empty: no population).
    pub population: Vec<OccupantRow>,
}

/// Escapes text for HTML.
pub fn esc(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&#39;"),
            _ => o.push(c),
        }
    }
    o
}

/// A resonance for the tables: the located frequency, or the band edge
/// holding the largest response when the resonance lies outside the band.
fn resonance_text(resonance_hz: Option<f64>, peak_frequency_hz: f64) -> String {
    match resonance_hz {
        Some(f) => format!("{} Hz", num(f, 2)),
        None => format!(
            "outside the band (largest response at the edge, {} Hz)",
            num(peak_frequency_hz, 2)
        ),
    }
}

pub(crate) fn num(v: f64, decimals: usize) -> String {
    if v.is_finite() {
        format!("{v:.decimals$}")
    } else {
        NOT_AVAILABLE.into()
    }
}

/// `v` to 4 significant digits, in scientific notation when it is below
/// 10⁻³ or from 10⁶ on (a certificate's gap of 6.58 × 10⁻⁸ is not "0").
fn significant(v: f64) -> String {
    if !v.is_finite() {
        return NOT_AVAILABLE.into();
    }
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-3..1e6).contains(&a) {
        let t = format!("{v:.3e}");
        let (m, e) = t.split_once('e').expect("scientific notation");
        let m = m.trim_end_matches('0').trim_end_matches('.');
        return format!("{m} × 10^{e}");
    }
    let decimals = (3 - a.log10().floor() as i32).max(0) as usize;
    super::csv_text::decimal(v, decimals)
}

/// `v` to 7 significant digits (a certificate's best and bound, which
/// differ in the 8th).
fn precise(v: f64) -> String {
    if !v.is_finite() || v == 0.0 || !(1e-3..1e6).contains(&v.abs()) {
        return significant(v);
    }
    let decimals = (6 - v.abs().log10().floor() as i32).max(0) as usize;
    super::csv_text::decimal(v, decimals)
}

/// A count with thousands separators and its order of magnitude:
/// `284,670,358,561,792 (2.85 × 10^14)`.
fn count_text(v: f64) -> String {
    if !(v.is_finite() && v >= 0.0) {
        return NOT_AVAILABLE.into();
    }
    let digits = format!("{v:.0}");
    let mut grouped = String::new();
    for (k, c) in digits.chars().enumerate() {
        if k > 0 && (digits.len() - k) % 3 == 0 {
            grouped.push(',');
        }
        grouped.push(c);
    }
    if v >= 1e6 {
        format!("{grouped} ({})", significant_short(v))
    } else {
        grouped
    }
}

/// `v` as `m × 10^e` with 3 significant digits.
fn significant_short(v: f64) -> String {
    let t = format!("{v:.2e}");
    let (m, e) = t.split_once('e').expect("scientific notation");
    format!("{m} × 10^{e}")
}

fn opt(v: Option<f64>, decimals: usize) -> String {
    v.map_or_else(|| NOT_AVAILABLE.to_string(), |x| num(x, decimals))
}

fn na() -> String {
    format!("<p class=\"na\">{NOT_AVAILABLE}</p>\n")
}

pub(crate) fn na_because(why: &str) -> String {
    format!("<p class=\"na\">{NOT_AVAILABLE}: {}</p>\n", esc(why))
}

/// Makes plotters' SVG scale with the page: adds a `viewBox` from its size.
pub(crate) fn inline_svg(svg: &str) -> String {
    let body = svg.trim_start_matches(|c| c != '<');
    let body = if body.starts_with("<?xml") {
        body.split_once("?>").map_or(body, |x| x.1).trim_start()
    } else {
        body
    };
    let dims = |attr: &str| -> Option<String> {
        let head = &body[..body.find('>')?];
        let i = head.find(&format!(" {attr}=\""))? + attr.len() + 3;
        Some(head[i..].split('"').next()?.to_string())
    };
    match (dims("width"), dims("height"), body.contains("viewBox")) {
        (Some(w), Some(h), false) => format!(
            "<div class=\"fig\">{}</div>\n",
            body.replacen("<svg", &format!("<svg viewBox=\"0 0 {w} {h}\""), 1)
        ),
        _ => format!("<div class=\"fig\">{body}</div>\n"),
    }
}

pub(crate) fn figure(result: Result<String, super::svg::PlotError>) -> String {
    match result {
        Ok(svg) => inline_svg(&svg),
        Err(e) => na_because(&e.to_string()),
    }
}

pub(crate) fn kv_table(rows: &[(&str, String)]) -> String {
    let mut s = String::from("<table class=\"kv\">\n");
    for (k, v) in rows {
        let _ = writeln!(s, "<tr><th>{}</th><td>{}</td></tr>", esc(k), esc(v));
    }
    s.push_str("</table>\n");
    s
}

/// A sortable table: `head` labels, rows of `(display, sort key)` cells.
pub(crate) fn sortable(id: &str, head: &[&str], rows: &[Vec<(String, Option<f64>)>]) -> String {
    let mut s = format!("<table class=\"sortable\" id=\"{id}\">\n<thead><tr>");
    for h in head {
        let _ = write!(s, "<th title=\"click to sort\">{}</th>", esc(h));
    }
    s.push_str("</tr></thead>\n<tbody>\n");
    for r in rows {
        s.push_str("<tr>");
        for (text, key) in r {
            match key {
                Some(k) => {
                    let _ = write!(s, "<td data-v=\"{k}\">{}</td>", esc(text));
                }
                None => {
                    let _ = write!(s, "<td>{}</td>", esc(text));
                }
            }
        }
        s.push_str("</tr>\n");
    }
    s.push_str("</tbody></table>\n");
    s
}

pub(crate) fn section(id: &str, title: &str, body: &str) -> String {
    format!(
        "<section id=\"{id}\">\n<h2>{}</h2>\n{body}</section>\n",
        esc(title)
    )
}

fn layout_section(d: &ReportData) -> String {
    let Some(r) = &d.design else {
        return na_because("no design");
    };
    let des = r.sim.design;
    let mut s = String::new();
    if !des.description.is_empty() {
        let _ = writeln!(s, "<p>{}</p>", esc(&des.description));
    }
    let layers: Vec<String> = des
        .layers
        .iter()
        .enumerate()
        .map(|(l, layer)| {
            let mut mats: Vec<&str> = layer.materials.iter().map(|m| m.as_str()).collect();
            mats.dedup();
            format!(
                "layer {} ({}): {}",
                l + 1,
                if l == 0 { "top" } else { "bottom" },
                mats.join(" / ")
            )
        })
        .collect();
    let _ = writeln!(
        s,
        "<p>{} geometry; {}.</p>",
        des.geometry.as_str(),
        if layers.is_empty() {
            "no cushion (stiff seat)".to_string()
        } else {
            esc(&layers.join("; "))
        }
    );
    let title = format!("{}: cross-section and static contact forces", des.name);
    s += &figure(layout_svg(
        &title,
        d.occupant,
        des,
        Some(&r.sim.statics.column_forces_n),
    ));
    s
}

fn pressure_section(d: &ReportData) -> String {
    let Some(r) = &d.design else {
        return na_because("no design");
    };
    let st = r.sim.statics;
    let mut s = String::new();
    s += &kv_table(&[
        ("sink", format!("{} mm", num(st.sink_mm, 2))),
        ("static PMR (max F / mean F)", num(st.pmr, 3)),
        ("static CV", num(st.cv, 3)),
        (
            "columns in contact (half strip)",
            st.contact_columns.to_string(),
        ),
        (
            "largest foam strain, top / bottom layer",
            format!(
                "{} / {}",
                opt(st.max_strain_upper, 3),
                opt(st.max_strain_lower, 3)
            ),
        ),
        (
            "flags",
            if st.flags.is_clear() {
                "none".into()
            } else {
                st.flags.labels().join(", ")
            },
        ),
    ]);
    s.push_str("<h3>Interface-pressure measures</h3>\n");
    match r.pressure {
        Some(p) => {
            s += &kv_table(&[
                (
                    "peak pressure",
                    format!(
                        "{} mmHg ({} kPa)",
                        num(p.peak_pressure_mmhg, 1),
                        num(p.peak_pressure_kpa, 2)
                    ),
                ),
                (
                    "mean pressure (loaded columns)",
                    format!(
                        "{} mmHg ({} kPa)",
                        num(p.mean_pressure_mmhg, 1),
                        num(p.mean_pressure_kpa, 2)
                    ),
                ),
                (
                    "contact area (whole strip)",
                    format!("{} cm²", num(p.contact_area_cm2, 1)),
                ),
                (
                    "dispersion index (share under the ischial tuberosities)",
                    num(p.dispersion_index, 3),
                ),
                (
                    "peak-concentration index (peak / mean)",
                    num(p.peak_concentration_index, 3),
                ),
                (
                    "peak pressure index (≈10 cm² around the peak)",
                    format!("{} mmHg", num(p.peak_pressure_index_mmhg, 1)),
                ),
                (
                    "ischial-tuberosity region",
                    format!(
                        "columns {}–{}",
                        p.it_region_columns[0], p.it_region_columns[1]
                    ),
                ),
            ]);
        }
        None => s += &na_because("no column in contact"),
    }
    s.push_str("<h3>Per column</h3>\n");
    let rows: Vec<Vec<(String, Option<f64>)>> = (0..st.column_forces_n.len())
        .map(|i| {
            let c = |v: f64, k: usize| (num(v, k), Some(v));
            vec![
                c((i + 1) as f64, 0),
                c(d.occupant.column_centre_m(i) * 1e3, 0),
                c(st.column_forces_n[i], 2),
                c(st.pressures_kpa[i], 2),
                c(st.pressures_mmhg[i], 1),
                c(st.tissue_compression[i], 3),
            ]
        })
        .collect();
    s += &sortable(
        "column-table",
        &[
            "column",
            "centre [mm]",
            "force [N]",
            "pressure [kPa]",
            "pressure [mmHg]",
            "tissue compression [-]",
        ],
        &rows,
    );
    let series = vec![(r.sim.design.name.clone(), st.column_forces_n.clone())];
    s += &figure(force_distribution_svg(
        "Static contact force distribution (cf. paper Fig. 5)",
        d.occupant,
        &series,
    ));
    s
}

fn linear_section(d: &ReportData) -> String {
    let Some(l) = d.design.and_then(|r| r.sim.linear) else {
        return na_because("the linearised sweep was not run");
    };
    let name = &d
        .design
        .map(|r| r.sim.design.name.clone())
        .unwrap_or_default();
    let mut s = String::from(
        "<p>The model linearised about the static equilibrium (docs/model.md), swept 0.25–20 Hz.</p>\n",
    );
    if let Some((_, note)) = search_dynamics_note(d) {
        let _ = writeln!(s, "<p>{}</p>", esc(&note));
    }
    s += &kv_table(&[
        (
            "contact resonance (linearised)",
            resonance_text(l.resonance_hz, l.peak_frequency_hz),
        ),
        (
            "peak column force at resonance (linearised)",
            format!("{} N per m/s²", num(l.peak_amplitude_n_per_ms2, 2)),
        ),
    ]);
    s += &figure(
        linear_peak_svg(&[d.design.expect("checked").sim])
            .and_then(|o| o.ok_or_else(|| super::svg::PlotError::new("linear", "no sweep"))),
    );
    let title = format!(
        "{name}: linearised dynamic force |F̂ᵢ(f)| (resonance {:.2} Hz)",
        l.peak_frequency_hz
    );
    s += &figure(frequency_map_svg(
        &title,
        d.occupant,
        &l.frequencies_hz,
        &l.column_amplitude_n_per_ms2,
        "|F̂ᵢ| [N per m/s²]",
    ));
    s
}

fn nonlinear_section(d: &ReportData) -> String {
    let Some(n) = d.design.and_then(|r| r.sim.nonlinear) else {
        // The search may have swept the design: show its values.
        if let Some(("nonlinear", note)) = search_dynamics_note(d)
            .as_ref()
            .map(|(f, t)| (f.as_str(), t.as_str()))
        {
            let r = detailed_row(d).expect("the note has a row");
            let mut s = format!("<p>{}</p>\n", esc(note));
            s += &kv_table(&[
                (
                    "nonlinear resonance (search)",
                    format!("{} Hz", opt(resonance_hz(&r.objectives), 2)),
                ),
                (
                    "peak first-harmonic column force (search)",
                    format!("{} N at 1 m/s²", opt(peak_force(&r.objectives), 2)),
                ),
            ]);
            s += "<p class=\"small\">The sweep's curves are drawn when the report runs the sweep itself: cushion report … --nonlinear.</p>\n";
            return s;
        }
        return na_because("the nonlinear sweep was not run (cushion report … --nonlinear)");
    };
    let name = &d
        .design
        .map(|r| r.sim.design.name.clone())
        .unwrap_or_default();
    let unsteady = n.points.iter().filter(|p| !p.steady).count();
    let mut s = kv_table(&[
        (
            "nonlinear resonance",
            resonance_text(n.resonance_hz, n.peak_frequency_hz),
        ),
        (
            "peak first-harmonic column force",
            format!("{} N", num(n.peak_first_harmonic_n, 2)),
        ),
        (
            "frequencies without steady state",
            format!("{unsteady} of {}", n.frequencies_hz.len()),
        ),
    ]);
    s += &figure(
        nonlinear_peak_svg(&[d.design.expect("checked").sim])
            .and_then(|o| o.ok_or_else(|| super::svg::PlotError::new("nonlinear", "no sweep"))),
    );
    let title = format!("{name}: nonlinear first-harmonic contact force");
    s += &figure(frequency_map_svg(
        &title,
        d.occupant,
        &n.frequencies_hz,
        &n.column_first_harmonic_n,
        "first harmonic [N]",
    ));
    s
}

fn comfort_section(d: &ReportData) -> String {
    let Some(a) = d.design.and_then(|r| r.comfort) else {
        return na_because("no comfort assessment");
    };
    let mut s = kv_table(&[
        (
            "input",
            format!(
                "{} ({} method, {} domain, {} weighting)",
                a.spectrum, a.method, a.domain, a.weighting
            ),
        ),
        ("SEAT", format!("{} %", num(a.seat_percent, 1))),
        (
            "weighted r.m.s., floor / seat",
            format!(
                "{} / {} m/s²",
                num(a.input_weighted_rms_ms2, 4),
                num(a.seat_weighted_rms_ms2, 4)
            ),
        ),
        (
            "transmissibility peak",
            format!(
                "{} at {} Hz",
                num(a.transmissibility_peak, 3),
                num(a.transmissibility_peak_hz, 2)
            ),
        ),
    ]);
    s += &figure(transmissibility_svg(a));
    s
}

/// A numeric column of a table of search rows: its heading, the value of
/// a row (None: not computed for that row) and the decimals shown.
type Column<R> = (&'static str, fn(&R) -> Option<f64>, usize);

/// The contact resonance of a row's objectives \[Hz\] (None: static fidelity).
fn resonance_hz(o: &Objectives) -> Option<f64> {
    o.dynamics.as_ref().map(|d| d.resonance_hz)
}

/// The peak dynamic column force of a row's objectives \[N per m/s²\].
fn peak_force(o: &Objectives) -> Option<f64> {
    o.dynamics.as_ref().map(|d| d.peak_force_n_per_ms2)
}

/// The SEAT of a row's objectives \[%\] (None: not computed).
fn seat_percent(o: &Objectives) -> Option<f64> {
    o.dynamics.as_ref().and_then(|d| d.seat_percent)
}

/// The dynamic PMR of a row's objectives.
fn dynamic_pmr(o: &Objectives) -> Option<f64> {
    o.dynamics.as_ref().map(|d| d.dynamic_pmr)
}

/// Columns of the ranking table, from the rows of `ranking.json`.
const RANKING_COLUMNS: [Column<RankingRow>; 12] = [
    ("rank", |r| Some(r.rank as f64), 0),
    ("score", |r| Some(r.score), 4),
    ("static PMR", |r| Some(r.objectives.statics.static_pmr), 3),
    ("static CV", |r| Some(r.objectives.statics.static_cv), 3),
    ("sink [mm]", |r| Some(r.objectives.statics.sink_mm), 1),
    ("dynamic PMR", |r| dynamic_pmr(&r.objectives), 3),
    ("resonance [Hz]", |r| resonance_hz(&r.objectives), 2),
    ("peak force [N per m/s²]", |r| peak_force(&r.objectives), 2),
    ("SEAT [%]", |r| seat_percent(&r.objectives), 1),
    (
        "max strain top",
        |r| Some(r.objectives.statics.max_strain_upper),
        3,
    ),
    (
        "max strain bottom",
        |r| r.objectives.statics.max_strain_lower,
        3,
    ),
    (
        "height [mm]",
        |r| Some(r.objectives.statics.max_height_mm),
        1,
    ),
];

/// The ranking row of the design shown in detail, when it comes from a search.
fn detailed_row<'a>(d: &ReportData<'a>) -> Option<&'a RankingRow> {
    let rank = d.rank?;
    d.search?
        .ranking_file
        .ranking
        .iter()
        .find(|r| r.rank == rank)
}

/// The search's own dynamic values of the design shown in detail, as a
/// note for the Linear and Nonlinear sections: `(fidelity, text)`.
fn search_dynamics_note(d: &ReportData) -> Option<(String, String)> {
    let r = detailed_row(d)?;
    let fid = r.fidelity.as_str().to_string();
    let text = format!(
        "The ranking's values for rank {} are from the search's {} evaluation: resonance {} Hz, peak force {} N per m/s², dynamic PMR {}.",
        d.rank?,
        if fid == "nonlinear" { "nonlinear sweep (first harmonic at 1 m/s²)" } else { "linearised" },
        opt(resonance_hz(&r.objectives), 2),
        opt(peak_force(&r.objectives), 2),
        opt(dynamic_pmr(&r.objectives), 3),
    );
    Some((fid, text))
}

fn ranking_section(d: &ReportData) -> String {
    let Some(search) = d.search else {
        return na_because("the report is of a single design, not a search");
    };
    let rows = &search.ranking_file.ranking;
    if rows.is_empty() {
        return na_because("ranking.json is missing or has no rows");
    }
    let mut s = String::new();
    let _ = writeln!(
        s,
        "<p class=\"small\">Score: {}</p>",
        esc(&search.ranking_file.score_definition)
    );
    // A column no row has (SEAT when its weight is 0) is left out, with a note.
    let cols: Vec<Column<RankingRow>> = RANKING_COLUMNS
        .iter()
        .copied()
        .filter(|&(_, value, _)| rows.iter().any(|r| value(r).is_some()))
        .collect();
    let mut head: Vec<&str> = cols.iter().map(|c| c.0).collect();
    head.insert(2, "family");
    head.insert(3, "fidelity");
    let table: Vec<Vec<(String, Option<f64>)>> = rows
        .iter()
        .map(|r| {
            let mut cells: Vec<(String, Option<f64>)> = cols
                .iter()
                .map(|&(_, value, dec)| {
                    let v = value(r);
                    (opt(v, dec), v)
                })
                .collect();
            cells.insert(2, (r.family.clone(), None));
            cells.insert(3, (r.fidelity.as_str().to_string(), None));
            cells
        })
        .collect();
    let nonlinear = rows
        .iter()
        .filter(|r| r.fidelity == Fidelity::Nonlinear)
        .count();
    let _ = writeln!(
        s,
        "<p>{} ranked designs; click a column heading to sort. The dynamic columns (dynamic PMR, resonance, peak force) are at each row's fidelity: {nonlinear} rows from the nonlinear sweep (first harmonic at 1 m/s²), the others from the linearised model, so they can differ from the Linear section, which is always linearised.</p>",
        rows.len()
    );
    let left_out: Vec<&str> = RANKING_COLUMNS
        .iter()
        .filter(|c| !cols.iter().any(|k| k.0 == c.0))
        .map(|c| c.0)
        .collect();
    if !left_out.is_empty() {
        let _ = writeln!(
            s,
            "<p class=\"small\">Not computed by this search, so not shown: {}{}.</p>",
            esc(&left_out.join(", ")),
            if left_out.iter().any(|c| c.starts_with("SEAT")) {
                " (SEAT enters the search only with a positive weight w_seat; the Comfort section gives the SEAT of the design shown in detail)"
            } else {
                ""
            }
        );
    }
    s += &sortable("ranking-table", &head, &table);
    s
}

fn pareto_section(d: &ReportData) -> String {
    let Some(search) = d.search else {
        return na_because("the report is of a single design, not a search");
    };
    let file = &search.ranking_file;
    let mut s = String::from("<h3>Certificate</h3>\n");
    let c = &file.certificate;
    s += &kv_table(&[
        ("objective", c.objective.clone()),
        ("best (incumbent)", precise(c.best)),
        ("lower bound", precise(c.lower_bound)),
        ("gap (best − lower bound)", significant(c.gap)),
        ("designs in the space", count_text(c.designs_in_space)),
        (
            "of those, over the height limit (not solved)",
            count_text(c.designs_pruned_by_height),
        ),
        ("families", count_text(c.families as f64)),
    ]);
    let front = search
        .pareto_file
        .as_ref()
        .map_or(&[][..], |p| &p.front[..]);
    let refs = &file.references;
    s.push_str("<h3>Pareto front</h3>\n");
    // (static PMR, peak dynamic force) of the rows that have both.
    let both = |o: &Objectives| Some((o.statics.static_pmr, peak_force(o)?));
    let mut series = Vec::new();
    for (label, points) in [
        (
            "ranked designs",
            file.ranking
                .iter()
                .filter_map(|r| both(&r.objectives))
                .collect::<Vec<_>>(),
        ),
        (
            "Pareto front",
            front
                .iter()
                .map(|p| (p.static_pmr, p.peak_force_n_per_ms2))
                .collect(),
        ),
        (
            "paper's reference cushions",
            refs.iter().filter_map(|r| both(&r.objectives)).collect(),
        ),
    ] {
        if !points.is_empty() {
            series.push(Series {
                label: label.into(),
                points,
                markers: true,
            });
        }
    }
    if series.is_empty() {
        s += &na_because("no point has both static_pmr and peak_force_n_per_ms2");
    } else {
        let title = "Pareto front: static PMR against peak dynamic force";
        s += &figure(line_chart_svg(
            title,
            "static PMR [-]",
            "peak dynamic column force [N per m/s²]",
            &series,
        ));
    }
    let _ = writeln!(s, "<p>{} designs on the front.</p>", front.len());
    s.push_str("<h3>Reference cushions (stiff seat and the paper's six)</h3>\n");
    let all_cols: [Column<ReferenceRow>; 5] = [
        ("static PMR", |r| Some(r.objectives.statics.static_pmr), 3),
        ("resonance [Hz]", |r| resonance_hz(&r.objectives), 2),
        ("peak force [N per m/s²]", |r| peak_force(&r.objectives), 2),
        ("SEAT [%]", |r| seat_percent(&r.objectives), 1),
        ("score", |r| Some(r.score), 4),
    ];
    // SEAT only when some reference has it (see the ranking's note).
    let cols: Vec<Column<ReferenceRow>> = all_cols
        .iter()
        .copied()
        .filter(|&(h, value, _)| !h.starts_with("SEAT") || refs.iter().any(|r| value(r).is_some()))
        .collect();
    let mut head = vec!["name", "fidelity"];
    head.extend(cols.iter().map(|c| c.0));
    let mut table: Vec<Vec<(String, Option<f64>)>> = Vec::new();
    // The stiff seat: the reference of the ratios, not scored. Its static PMR
    // is that of the linear entry; the nonlinear entry has the dynamics only.
    let stiff = &file.stiff_seat;
    let stiff_rows = std::iter::once((
        "linear",
        stiff.linear.resonance_hz,
        stiff.linear.peak_force_n_per_ms2,
    ))
    .chain(
        stiff
            .nonlinear
            .as_ref()
            .map(|n| ("nonlinear", n.resonance_hz, n.peak_force_n_per_ms2)),
    );
    for (fid, resonance, peak) in stiff_rows {
        let mut row = vec![("stiff seat".to_string(), None), (fid.to_string(), None)];
        row.extend(cols.iter().map(|&(h, _, dec)| {
            let x = match h {
                "static PMR" => Some(stiff.linear.static_pmr),
                "resonance [Hz]" => Some(resonance),
                "peak force [N per m/s²]" => Some(peak),
                _ => None,
            };
            let text = match h {
                "score" => "not scored (the reference of the ratios)".to_string(),
                _ => opt(x, dec),
            };
            (text, x)
        }));
        table.push(row);
    }
    for r in refs {
        let mut v = vec![
            (r.name.clone(), None),
            (r.fidelity.as_str().to_string(), None),
        ];
        v.extend(cols.iter().map(|&(_, value, dec)| {
            let x = value(r);
            (opt(x, dec), x)
        }));
        table.push(v);
    }
    s += &sortable("reference-table", &head, &table);
    s
}

fn guidelines_section(d: &ReportData) -> String {
    let Some(c) = d.design.and_then(|r| r.check) else {
        return na_because("no guidelines were checked");
    };
    let failed = c.failures().count();
    let mut s = format!(
        "<p>Guideline set <b>{}</b>: {} of {} {}.</p>\n",
        esc(&c.guidelines),
        c.results.len() - failed,
        c.results.len(),
        if failed == 0 {
            "pass"
        } else {
            "pass; the failures are marked"
        }
    );
    s.push_str("<table><thead><tr><th>guideline</th><th>metric</th><th>value</th><th>min</th><th>max</th><th>result</th><th>source</th></tr></thead><tbody>\n");
    for r in &c.results {
        let (class, word) = match r.outcome {
            Outcome::Pass => ("pass", "pass"),
            Outcome::Fail => ("fail", "FAIL"),
            Outcome::NotApplicable => ("na", "n/a"),
        };
        let _ = writeln!(
            s,
            "<tr class=\"{class}\"><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{word}</td><td class=\"small\">{}</td></tr>",
            esc(&r.guideline),
            esc(&r.metric),
            opt(r.value, 3),
            r.min.map_or(String::new(), |v| format!("{v}")),
            r.max.map_or(String::new(), |v| format!("{v}")),
            esc(&r.source)
        );
    }
    s.push_str("</tbody></table>\n");
    s
}

fn cutting_section(d: &ReportData) -> String {
    let Some((blocks, spec)) = d.design.and_then(|r| r.cutting) else {
        return na_because("no cutting list");
    };
    if blocks.is_empty() {
        return na_because("the design has no foam (stiff seat)");
    }
    let mut s = format!(
        "<p>Cross-section extruded over a cushion depth of {} mm; a centre piece spans the centre line, other zones are cut as mirrored pairs.</p>\n",
        spec.cushion_depth_mm
    );
    let rows: Vec<Vec<(String, Option<f64>)>> = blocks
        .iter()
        .map(|b| {
            let c = |v: f64, k: usize| (num(v, k), Some(v));
            let profile: Vec<String> = b
                .thickness_profile_mm
                .iter()
                .map(|&t| super::csv_text::decimal_mm(t))
                .collect();
            vec![
                c(b.layer as f64, 0),
                c(b.zone as f64, 0),
                (b.material.clone(), None),
                (format!("{}–{}", b.first_column, b.last_column), None),
                (
                    match b.mirroring {
                        Mirroring::CentrePiece => "centre piece".into(),
                        Mirroring::MirroredPair => "mirrored pair".into(),
                    },
                    None,
                ),
                c(b.count as f64, 0),
                c(b.block_width_mm, 1),
                c(b.block_depth_mm, 0),
                (profile.join(" "), None),
                c(b.total_volume_cm3, 1),
                c(b.total_mass_kg, 3),
                (
                    b.total_cost.map_or_else(
                        || NOT_AVAILABLE.into(),
                        |x| format!("{x:.2} {}", b.currency.clone().unwrap_or_default()),
                    ),
                    b.total_cost,
                ),
            ]
        })
        .collect();
    s += &sortable(
        "cutting-table",
        &[
            "layer",
            "zone",
            "material",
            "columns",
            "cut as",
            "count",
            "block width [mm]",
            "depth [mm]",
            "thickness profile [mm]",
            "volume [cm³]",
            "mass [kg]",
            "cost",
        ],
        &rows,
    );
    let vol: f64 = blocks.iter().map(|b| b.total_volume_cm3).sum();
    let mass: f64 = blocks.iter().map(|b| b.total_mass_kg).sum();
    let cost: Option<f64> = blocks.iter().map(|b| b.total_cost).sum();
    s += &kv_table(&[
        ("total volume", format!("{} cm³", num(vol, 1))),
        ("total mass", format!("{} kg", num(mass, 3))),
        (
            "total material cost",
            cost.map_or_else(
                || format!("{NOT_AVAILABLE} (a material file gives no price_per_m3)"),
                |c| format!("{c:.2}"),
            ),
        ),
    ]);
    s
}

fn materials_section(d: &ReportData) -> String {
    if d.materials.is_empty() {
        return na_because("no material in use");
    }
    let mut s = String::from("<table><thead><tr><th>material</th><th>description</th><th>density [kg/m³]</th><th>viscosity [Pa s]</th><th>source</th><th>reference</th><th>price per m³</th></tr></thead><tbody>\n");
    for m in &d.materials {
        let meta = d.material_meta.iter().find(|x| x.name == m.name);
        let text = |v: Option<&String>| v.map_or_else(|| NOT_AVAILABLE.to_string(), |x| esc(x));
        let _ = writeln!(
            s,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            esc(&m.name),
            esc(&m.description),
            num(m.density_kg_m3, 1),
            num(m.viscosity_pa_s, 0),
            text(meta.and_then(|x| x.source.as_ref())),
            text(meta.and_then(|x| x.reference.as_ref())),
            meta.and_then(|x| x.price_per_m3)
                .map_or_else(|| NOT_AVAILABLE.to_string(), |p| format!("{p} {}", esc(meta.and_then(|x| x.currency.as_deref()).unwrap_or("")))),
        );
    }
    s.push_str("</tbody></table>\n");
    let owned: Vec<Material> = d.materials.iter().map(|m| (*m).clone()).collect();
    s += &figure(material_curves_svg(
        "Stress–strain curves of the materials",
        &owned,
        crate::contact::statics::DEFAULT_DENSIFICATION_STRAIN,
    ));
    s
}

fn spec_section(d: &ReportData) -> String {
    if d.spec.is_empty() {
        return na();
    }
    let mut s = String::new();
    for (h, text) in &d.spec {
        let _ = writeln!(s, "<h3>{}</h3>\n<pre>{}</pre>", esc(h), esc(text));
    }
    s
}

fn population_section(d: &ReportData) -> String {
    let mut s = String::new();
    if !d.population.is_empty() {
        let rows: Vec<Vec<(String, Option<f64>)>> = d
            .population
            .iter()
            .map(|r| {
                let c = |v: Option<f64>, k: usize| (opt(v, k), v);
                vec![
                    (r.occupant.clone(), None),
                    c(Some(r.seated_mass_kg), 1),
                    c(Some(r.sink_mm), 2),
                    c(Some(r.static_pmr), 3),
                    c(r.peak_pressure_mmhg, 1),
                    c(r.resonance_hz, 2),
                    c(r.peak_force_n_per_ms2, 2),
                    c(r.guidelines_failed.map(|x| x as f64), 0),
                ]
            })
            .collect();
        s += &sortable(
            "population-table",
            &[
                "occupant",
                "seated mass [kg]",
                "sink [mm]",
                "static PMR",
                "peak pressure [mmHg]",
                "resonance [Hz]",
                "peak force [N per m/s²]",
                "guidelines failed",
            ],
            &rows,
        );
    }
    if let Some(p) = d.search.and_then(|x| x.population.as_ref()) {
        let _ = writeln!(
            s,
            "<p class=\"build\"><b>Which design to build.</b> {}</p>",
            esc(&crate::report::search_export::population_build_advice(p))
        );
    }
    if s.is_empty() {
        return na_because("no population was given (one occupant)");
    }
    s
}

const STYLE: &str = r#"
:root { --ink: #1d2430; --muted: #5a6473; --line: #d6dbe3; --accent: #2c5d8f; }
* { box-sizing: border-box; }
body { font-family: "DejaVu Sans", "Helvetica Neue", Arial, sans-serif; color: var(--ink); margin: 0; line-height: 1.45; background: #fff; }
header { background: #f3f5f8; border-bottom: 1px solid var(--line); padding: 1.2rem 2rem; }
header h1 { margin: 0 0 .3rem 0; font-size: 1.6rem; }
header p { margin: 0; color: var(--muted); }
nav { position: sticky; top: 0; background: #fff; border-bottom: 1px solid var(--line); padding: .5rem 2rem; font-size: .9rem; z-index: 2; }
nav a { margin-right: 1rem; color: var(--accent); text-decoration: none; }
main { max-width: 1100px; margin: 0 auto; padding: 1rem 2rem 3rem 2rem; }
section { border-bottom: 1px solid var(--line); padding: 1rem 0 1.5rem 0; }
h2 { font-size: 1.3rem; margin: .5rem 0 .8rem 0; color: var(--accent); }
h3 { font-size: 1.05rem; margin: 1rem 0 .5rem 0; }
table { border-collapse: collapse; margin: .5rem 0 1rem 0; font-size: .88rem; }
th, td { border: 1px solid var(--line); padding: .25rem .5rem; text-align: left; vertical-align: top; }
thead th { background: #eef1f5; }
table.sortable thead th { cursor: pointer; user-select: none; }
table.sortable thead th[data-dir="asc"]::after { content: " ▲"; }
table.sortable thead th[data-dir="desc"]::after { content: " ▼"; }
table.kv th { background: #f7f8fa; font-weight: normal; color: var(--muted); }
td[data-v] { text-align: right; font-variant-numeric: tabular-nums; }
tr.fail td { background: #fde8e6; }
tr.pass td:nth-child(6) { color: #2a7a3a; }
.na { color: var(--muted); font-style: italic; }
.small { font-size: .8rem; color: var(--muted); }
.fig { margin: .6rem 0 1rem 0; }
.fig svg { max-width: 100%; height: auto; display: block; }
pre { background: #f7f8fa; border: 1px solid var(--line); padding: .6rem; overflow-x: auto; font-size: .8rem; }
#js-errors { color: #a00; white-space: pre-wrap; }
@media print {
  nav { display: none; }
  header { background: none; }
  main { max-width: none; padding: 0; }
  section { page-break-inside: auto; border: none; }
  .fig, table { page-break-inside: avoid; }
  h2 { page-break-after: avoid; }
  a { color: inherit; text-decoration: none; }
}
"#;

/// Script: error hook first, then the table sorter (no network, no libraries).
const SCRIPT_HEAD: &str = r#"window.addEventListener('error', function (e) {
  var box = document.getElementById('js-errors');
  if (box) { box.hidden = false; box.textContent += String(e.message) + '\n'; }
});"#;

const SCRIPT_BODY: &str = r#"(function () {
  function key(cell) {
    var v = cell.getAttribute('data-v');
    if (v !== null && v !== '' && !isNaN(Number(v))) { return Number(v); }
    return cell.textContent.trim().toLowerCase();
  }
  function sortBy(table, col, th) {
    var body = table.tBodies[0];
    var rows = Array.prototype.slice.call(body.rows);
    var asc = th.getAttribute('data-dir') !== 'asc';
    rows.sort(function (a, b) {
      var x = key(a.cells[col]), y = key(b.cells[col]);
      var nx = typeof x === 'number', ny = typeof y === 'number';
      var c = (nx && ny) ? x - y : (nx ? -1 : (ny ? 1 : (x < y ? -1 : (x > y ? 1 : 0))));
      return asc ? c : -c;
    });
    rows.forEach(function (r) { body.appendChild(r); });
    Array.prototype.forEach.call(th.parentNode.children, function (h) { h.removeAttribute('data-dir'); });
    th.setAttribute('data-dir', asc ? 'asc' : 'desc');
  }
  Array.prototype.forEach.call(document.querySelectorAll('table.sortable'), function (table) {
    Array.prototype.forEach.call(table.tHead.rows[0].cells, function (th, col) {
      th.addEventListener('click', function () { sortBy(table, col, th); });
    });
  });
  document.body.setAttribute('data-script', 'ready');
})();"#;

/// The whole page as one HTML string.
pub fn report_html(d: &ReportData) -> String {
    let titles = [
        "Layout cross-section",
        "Contact forces and interface pressure",
        "Linearised frequency response",
        "Nonlinear frequency response",
        "Comfort: SEAT and transmissibility",
        "Ranking",
        "Pareto front and certificate",
        "Design guidelines",
        "Cutting list",
        "Materials and provenance",
        "Spec",
        "Population",
    ];
    let bodies = [
        layout_section(d),
        pressure_section(d),
        linear_section(d),
        nonlinear_section(d),
        comfort_section(d),
        ranking_section(d),
        pareto_section(d),
        guidelines_section(d),
        cutting_section(d),
        materials_section(d),
        spec_section(d),
        population_section(d),
    ];
    let problems: Vec<String> = d.search.map(|s| s.problems.clone()).unwrap_or_default();
    let sections: Vec<(&str, &str, String)> = SECTION_IDS
        .iter()
        .zip(titles)
        .zip(bodies)
        .map(|((id, t), b)| (*id, t, b))
        .collect();
    html_page(&d.title, &d.subtitle, &problems, &sections)
}

/// A whole page: the header, a navigation bar of the sections, the
/// `problems` as warnings, then each `(id, title, body)` section.
pub(crate) fn html_page(
    title: &str,
    subtitle: &str,
    problems: &[String],
    sections: &[(&str, &str, String)],
) -> String {
    let mut page = String::with_capacity(1 << 20);
    let _ = write!(
        page,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>{}</title>\n<style>{STYLE}</style>\n<script>{SCRIPT_HEAD}</script>\n</head>\n<body>\n<header><h1>{}</h1><p>{}</p></header>\n<nav>",
        esc(title),
        esc(title),
        esc(subtitle)
    );
    for (id, t, _) in sections {
        let _ = write!(page, "<a href=\"#{id}\">{}</a>", esc(t));
    }
    page.push_str("</nav>\n<main>\n<p id=\"js-errors\" hidden></p>\n");
    for p in problems {
        let _ = writeln!(page, "<p class=\"na\">{}</p>", esc(p));
    }
    for (id, t, b) in sections {
        page += &section(id, t, b);
    }
    let _ = write!(
        page,
        "</main>\n<script>{SCRIPT_BODY}</script>\n</body>\n</html>\n"
    );
    page
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn empty_report_has_every_section_saying_not_available() {
        let o = crate::io::defaults::reference_occupant();
        let d = ReportData {
            title: "t <x>".into(),
            subtitle: String::new(),
            occupant: &o,
            design: None,
            search: None,
            rank: None,
            materials: vec![],
            material_meta: &[],
            spec: vec![],
            population: vec![],
        };
        let html = report_html(&d);
        for id in SECTION_IDS {
            assert!(html.contains(&format!("<section id=\"{id}\">")), "{id}");
        }
        assert_eq!(
            html.matches("<p class=\"na\">not available").count(),
            SECTION_IDS.len()
        );
        assert!(html.contains("<title>t &lt;x&gt;</title>"));
        assert!(!html.contains("http://") || !html.contains("src=\"http"));
    }

    /// The objectives of a ranking row: static PMR `pmr`, and the dynamic
    /// PMR, resonance \[Hz\] and peak force \[N per m/s²\] when given; SEAT
    /// not computed.
    fn objectives(pmr: f64, dynamics: Option<(f64, f64, f64)>) -> serde_json::Value {
        let mut o = serde_json::json!({"static_pmr": pmr, "static_cv": 0.1, "sink_mm": 50.0,
            "pelvis_height_mm": 40.0, "contact_columns": 13, "max_strain_upper": 0.6,
            "max_strain_lower": 0.5, "max_tissue_compression": 0.9, "max_height_mm": 80.0});
        if let Some((dynamic_pmr, resonance_hz, peak)) = dynamics {
            let d = serde_json::json!({"dynamic_pmr": dynamic_pmr, "resonance_hz": resonance_hz,
                "peak_force_n_per_ms2": peak, "resonance_ratio": 0.5, "peak_force_ratio": 0.2,
                "seat_percent": null});
            o.as_object_mut()
                .unwrap()
                .extend(d.as_object().unwrap().clone());
        }
        o
    }

    /// A ranking row of a one-layer design of 13 columns.
    fn row(
        rank: usize,
        score: f64,
        fidelity: &str,
        family: &str,
        pmr: f64,
        dynamics: (f64, f64, f64),
    ) -> serde_json::Value {
        serde_json::json!({"rank": rank, "score": score, "fidelity": fidelity, "family": family,
            "origin": "exact", "objectives": objectives(pmr, Some(dynamics)),
            "layout": {"geometry": "flat", "upper_materials": vec!["A"; 13],
                "upper_thickness_mm": vec![40.0; 13], "lower_materials": null, "lower_thickness_mm": null},
            "column_forces_n": vec![10.0; 13], "notes": []})
    }

    /// A search folder as `ranking.json` holds it (values typed by hand): rank 1
    /// swept nonlinearly, rank 2 linear, SEAT not computed, the stiff seat
    /// beside the references, a gap of 6.58e-8 over 284670358561792 designs.
    fn search_fixture() -> SearchOutput {
        let ranking = serde_json::json!({
            "name": "fixture", "score_definition": "S",
            "certificate": {"objective": "static_pmr", "best": 1.0777134, "lower_bound": 1.0777133,
                "gap": 6.58e-8, "designs_in_space": 284670358561792.0,
                "designs_pruned_by_height": 0.0, "families": 336, "families_solved": 64, "families_pruned": 272},
            "stiff_seat": {"linear": {"resonance_hz": 4.23, "peak_force_n_per_ms2": 17.30, "static_pmr": 7.01},
                "nonlinear": {"resonance_hz": 4.25, "peak_force_n_per_ms2": 17.42}, "note": "n"},
            "summary": {"candidates": 2, "families": 336, "linear_evaluations": 2, "nonlinear_attempted": 1,
                "nonlinear_failed": 0, "representative_materials": [], "static_evaluations": 2,
                "static_infeasible": 0, "static_violations": {},
                "stiff": {"peak_force_n_per_ms2": 17.3, "resonance_hz": 4.23, "static_pmr": 7.01},
                "stiff_nonlinear": null},
            "ranking": [
                row(1, 0.5, "nonlinear", "shaped/2L/41.297+40mm/A", 1.08, (1.3, 2.05, 3.21)),
                row(2, 0.6, "linear", "flat/1L/40mm/A", 1.1, (1.4, 2.2, 3.5)),
            ],
            "references": [{"name": "shaped-3mat", "score": 0.99, "fidelity": "linear", "feasible": true,
                "violations": [], "objectives": objectives(1.363, Some((1.5, 1.99, 3.46)))}],
            "smooth": []
        });
        SearchOutput {
            ranking_file: serde_json::from_value(ranking).unwrap(),
            ..Default::default()
        }
    }

    #[test]
    fn search_report_says_what_each_number_is() {
        let o = crate::io::defaults::reference_occupant();
        let search = search_fixture();
        let d = ReportData {
            title: "t".into(),
            subtitle: String::new(),
            occupant: &o,
            design: None,
            search: Some(&search),
            rank: Some(1),
            materials: vec![],
            material_meta: &[],
            spec: vec![],
            population: vec![],
        };
        let ranking = ranking_section(&d);
        // No column that is "not available" on every row: SEAT is left out, with why.
        assert!(
            !ranking.contains("<th title=\"click to sort\">SEAT"),
            "{ranking}"
        );
        assert!(!ranking.contains(NOT_AVAILABLE), "{ranking}");
        let note = &ranking[ranking
            .find("Not computed by this search, so not shown:")
            .unwrap()..];
        assert!(
            note[..note.find("</p>").unwrap()].contains("SEAT [%]"),
            "{note}"
        );
        // Each row says its fidelity.
        assert!(ranking.contains("<th title=\"click to sort\">fidelity</th>"));
        assert!(ranking.contains("<td>nonlinear</td>") && ranking.contains("<td>linear</td>"));
        let pareto = pareto_section(&d);
        assert!(pareto.contains("<td>6.58 × 10^-8</td>"), "{pareto}");
        assert!(pareto.contains("<td>284,670,358,561,792 (2.85 × 10^14)</td>"));
        assert!(pareto.contains("<td>1.077713</td>") && pareto.contains("<td>1.077713</td>"));
        // The stiff seat is in the table that names it, both fidelities.
        let refs = &pareto[pareto.find("Reference cushions").unwrap()..];
        assert!(refs.contains("<td>stiff seat</td><td>linear</td><td data-v=\"7.01\">7.010</td>"));
        assert!(refs.contains("<td>stiff seat</td><td>nonlinear</td>"));
        assert!(refs.contains("<td>shaped-3mat</td><td>linear</td>"));
        assert!(!refs.contains("SEAT"));
        // The nonlinear section gives the search's sweep of rank 1 instead of "not available".
        let nl = nonlinear_section(&d);
        assert!(!nl.contains(NOT_AVAILABLE), "{nl}");
        assert!(
            nl.contains("2.05 Hz") && nl.contains("3.21 N at 1 m/s²"),
            "{nl}"
        );
        assert!(nl.contains("nonlinear sweep"));
        // A linear-fidelity rank has no nonlinear values to show.
        let d2 = ReportData { rank: Some(2), ..d };
        assert!(nonlinear_section(&d2).contains(NOT_AVAILABLE));
    }

    #[test]
    fn certificate_numbers_keep_their_digits() {
        assert_eq!(significant(6.58e-8), "6.58 × 10^-8");
        assert_eq!(significant(0.0), "0");
        assert_eq!(significant(1.0777), "1.078");
        assert_eq!(precise(1.07771349), "1.077713");
        assert_eq!(count_text(336.0), "336");
        assert_eq!(count_text(1234567.0), "1,234,567 (1.23 × 10^6)");
    }

    #[test]
    fn inline_svg_gets_a_viewbox() {
        let s = inline_svg(
            "<svg width=\"900\" height=\"560\" xmlns=\"http://www.w3.org/2000/svg\"><rect/></svg>",
        );
        assert!(
            s.contains("<svg viewBox=\"0 0 900 560\" width=\"900\""),
            "{s}"
        );
    }
}
