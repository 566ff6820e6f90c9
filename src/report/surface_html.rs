//! The HTML report of a surface design (`cushion report SURFACE_DESIGN
//! --out FILE`): one self-contained page with the layout of every layer
//! seen from above, the static pressure map of the design beside the
//! stiff seat's and a homogeneous cushion's on one colour scale, their
//! measures, the dynamic pressure map at the seat resonance beside the
//! cross-section through the tuberosities, the cutting list of its
//! pieces, and, for a surface search's folder, the cost of buildability
//! and the population search's best design per member. Sections, in order:
//! [`SURFACE_SECTION_IDS`].

use super::contact_plots::layout_svg;
use super::html::{esc, figure, html_page, kv_table, na_because, num, sortable};
use super::pressure_map::{dynamic_map_svg, static_map_svg, DEFAULT_SCALE_MMHG};
use super::search_export::population_build_advice;
use super::workshop::cutting::SurfaceCuttingList;
use super::workshop::layout_map::layout_map_svg;
use crate::search::robust::PopulationOutcome;
use crate::surface::pieces::{Piece, SeatLayout};
use crate::surface::section::tuberosity_section;
use crate::surface::simulate::SurfaceRun;

/// Section ids of the surface page, in order.
pub const SURFACE_SECTION_IDS: [&str; 6] = [
    "layout",
    "pressure",
    "section",
    "cutting-list",
    "buildability",
    "population",
];

/// What the surface page shows.
#[derive(Debug, Clone, Copy)]
pub struct SurfaceReport<'a> {
    /// The design on the whole-seat grid.
    pub layout: &'a SeatLayout,
    /// Its pieces.
    pub pieces: &'a [Piece],
    /// Their cutting list.
    pub cutting: &'a SurfaceCuttingList,
    /// The design's run first, then the runs it is compared with (the stiff
    /// seat, a homogeneous cushion), all on the same occupant surface.
    pub runs: &'a [SurfaceRun],
    /// The occupant surface's name.
    pub occupant: &'a str,
    /// The cost of buildability, from a surface search with regions.
    pub buildability: Option<&'a Buildability>,
    /// A surface population search's outcome (`population.json`).
    pub population: Option<&'a PopulationOutcome>,
}

/// The cost of buildability of a surface search's regions design
/// (docs/search.md, "Regions: designs that can be cut").
#[derive(Debug, Clone, PartialEq)]
pub struct Buildability {
    /// How the regions design was found, in words.
    pub method: String,
    /// At most this many pieces per layer.
    pub max_pieces: usize,
    /// Each piece at least this wide in both directions \[mm\].
    pub min_piece_mm: f64,
    /// The per-cell search's proven lower bound of the static PMR.
    pub per_cell_lower_bound: f64,
    /// The per-cell search's certified best static PMR.
    pub per_cell_best: f64,
    /// The regions design's static PMR (None: none was feasible).
    pub regions_pmr: Option<f64>,
    /// `regions_pmr − per_cell_lower_bound`.
    pub gap: Option<f64>,
}

fn layout_section(r: &SurfaceReport) -> String {
    let mut s = String::new();
    for l in 0..r.layout.layers.len() {
        s += &figure(layout_map_svg(r.layout, r.pieces, l));
    }
    let g = &r.layout.modelled;
    s += &kv_table(&[
        ("grid", crate::surface::occupant::describe_grid(g)),
        ("layers", r.layout.layers.len().to_string()),
        (
            "pieces",
            r.pieces
                .iter()
                .map(|p| p.count())
                .sum::<usize>()
                .to_string(),
        ),
    ]);
    s
}

fn pressure_section(r: &SurfaceReport) -> String {
    let mut s = format!(
        "<p>Static interface pressure seen from above, every map on the same 0–{DEFAULT_SCALE_MMHG} mmHg scale (values above it take the top colour).</p>\n"
    );
    for run in r.runs {
        s += &figure(static_map_svg(run, DEFAULT_SCALE_MMHG));
    }
    let head = [
        "design",
        "sink mm",
        "peak mmHg",
        "PPI mmHg",
        "mean mmHg",
        "contact cm²",
        "CV",
        "thighs",
        "band share",
        "seat resonance Hz",
    ];
    let rows: Vec<Vec<(String, Option<f64>)>> = r
        .runs
        .iter()
        .map(|run| {
            let m = run.measures.as_ref();
            let cell = |v: Option<f64>, d: usize| match v {
                Some(v) => (num(v, d), Some(v)),
                None => ("—".to_string(), None),
            };
            vec![
                (run.design.design.name.clone(), None),
                cell(Some(run.report.sink_mm), 2),
                cell(m.map(|m| m.peak_pressure_mmhg), 1),
                cell(m.map(|m| m.peak_pressure_index_mmhg), 1),
                cell(m.map(|m| m.mean_pressure_mmhg), 1),
                cell(m.map(|m| m.contact_area_cm2), 0),
                cell(m.map(|m| m.cv), 3),
                cell(m.map(|m| 100.0 * m.thigh_load_share), 1),
                cell(Some(100.0 * run.strip_band_share), 1),
                cell(run.linear.as_ref().and_then(|l| l.seat_resonance.f_hz()), 2),
            ]
        })
        .collect();
    s += &sortable("surface-measures", &head, &rows);
    s
}

/// The design's dynamic pressure map at the seat resonance and its
/// cross-section through the tuberosities with the static force per cell.
fn tuberosity_section_html(r: &SurfaceReport) -> String {
    let Some(run) = r.runs.first() else {
        return na_because("no design was simulated");
    };
    let mut s = String::new();
    match dynamic_map_svg(run) {
        Some(svg) => s += &figure(svg),
        None => s += &na_because("the linearised response was not computed"),
    }
    match tuberosity_section(&run.surface, &run.design) {
        Ok(Some(sec)) => {
            let forces: Vec<f64> = sec
                .columns
                .iter()
                .map(|&i| run.statics.column_forces_n[i])
                .collect();
            let g = &run.surface.grid;
            s += &format!(
                "<p>Cross-section through the tuberosities: row {} ({:.0} mm from the back of the seat), {} cells of {:.0} mm from the centre line outward, static force per cell below.</p>\n",
                sec.row + 1,
                g.fore_aft_centre_m(sec.row) * 1e3,
                sec.columns.len(),
                g.lateral_pitch_m * 1e3
            );
            s += &figure(layout_svg(
                &format!(
                    "{}: section through the tuberosities",
                    run.design.design.name
                ),
                &sec.occupant,
                &sec.design,
                Some(&forces),
            ));
        }
        Ok(None) => {
            s += &na_because(
                "the body covers no cell at the centre of the row through the tuberosities",
            )
        }
        Err(e) => s += &na_because(&e.to_string()),
    }
    s
}

fn cutting_section(r: &SurfaceReport) -> String {
    let c = r.cutting;
    let head = [
        "layer",
        "piece",
        "material",
        "count",
        "x mm",
        "y mm",
        "area cm²",
        "thickness mm",
        "volume cm³",
        "mass kg",
        "cost",
    ];
    let mut rows: Vec<Vec<(String, Option<f64>)>> = c
        .pieces
        .iter()
        .map(|p| {
            vec![
                (p.layer.to_string(), Some(p.layer as f64)),
                (p.piece.to_string(), Some(p.piece as f64)),
                (p.material.clone(), None),
                (p.count.to_string(), Some(p.count as f64)),
                (
                    format!("{} to {}", p.x_min_mm, p.x_max_mm),
                    Some(p.x_min_mm),
                ),
                (
                    format!("{} to {}", p.y_min_mm, p.y_max_mm),
                    Some(p.y_min_mm),
                ),
                (p.area_cm2.to_string(), Some(p.area_cm2)),
                (
                    format!("{}–{}", p.thickness_min_mm, p.thickness_max_mm),
                    Some(p.thickness_max_mm),
                ),
                (p.total_volume_cm3.to_string(), Some(p.total_volume_cm3)),
                (p.total_mass_kg.to_string(), Some(p.total_mass_kg)),
                (
                    p.total_cost.map(|c| c.to_string()).unwrap_or_default(),
                    p.total_cost,
                ),
            ]
        })
        .collect();
    for t in &c.totals {
        let mut row: Vec<(String, Option<f64>)> = vec![
            ("total".into(), None),
            (String::new(), None),
            (t.material.clone().unwrap_or_else(|| "all".into()), None),
            (t.count.to_string(), Some(t.count as f64)),
        ];
        row.extend(std::iter::repeat_n((String::new(), None), 4));
        row.push((t.total_volume_cm3.to_string(), Some(t.total_volume_cm3)));
        row.push((t.total_mass_kg.to_string(), Some(t.total_mass_kg)));
        row.push((
            t.total_cost.map(|c| c.to_string()).unwrap_or_default(),
            t.total_cost,
        ));
        rows.push(row);
    }
    "<p>One row per piece (count 2: a mirrored pair), the bounding box of the first copy; `cushion report DESIGN --cutting-list FILE --dxf FILE --stl DIR` writes the files.</p>\n".to_string()
        + &sortable("surface-cutting-list", &head, &rows)
}

fn buildability_section(r: &SurfaceReport) -> String {
    let Some(b) = r.buildability else {
        return na_because("a design file carries no search bound; the cost of buildability is the gap between a regions design and the per-cell lower bound of a surface search with assignment = \"regions\"");
    };
    let opt = |v: Option<f64>, d: usize| v.map_or("none feasible".to_string(), |v| num(v, d));
    let mut s = kv_table(&[
        ("pieces per layer, at most", b.max_pieces.to_string()),
        ("piece width, at least", format!("{} mm", b.min_piece_mm)),
        (
            "per-cell lower bound (static PMR, proven)",
            num(b.per_cell_lower_bound, 6),
        ),
        (
            "per-cell best (static PMR, certified)",
            num(b.per_cell_best, 6),
        ),
        ("regions design found (static PMR)", opt(b.regions_pmr, 6)),
        ("cost of buildability, at most", opt(b.gap, 6)),
    ]);
    s += &format!(
        "<p>The regions design is the best found, not proven optimal: {}. Its gap to the per-cell lower bound bounds both what buildability costs and how far it is from the best regions design.</p>\n",
        super::html::esc(&b.method)
    );
    s
}

/// The population search's best design for every member (its own scaled
/// occupant surface), and which design to build.
fn population_section(r: &SurfaceReport) -> String {
    let Some(p) = r.population else {
        return na_because("the folder holds no population search (one occupant surface)");
    };
    let mut s = format!(
        "<p class=\"build\"><b>Which design to build.</b> {}</p>\n",
        esc(&population_build_advice(p))
    );
    if let Some(best) = p.ranking.first() {
        s += &format!(
            "<p>The population's best design ({}, <code>designs/population-01.toml</code>) for each member on the member's own occupant surface: aggregate ({}) static PMR {}.</p>\n",
            esc(&best.family),
            esc(&p.certificate.objective),
            num(best.aggregate_static_pmr, 4)
        );
        let cell = |v: Option<f64>, d: usize| match v {
            Some(v) => (num(v, d), Some(v)),
            None => ("—".to_string(), None),
        };
        let rows: Vec<Vec<(String, Option<f64>)>> = best
            .members
            .iter()
            .map(|m| {
                vec![
                    (m.label.clone(), None),
                    cell(Some(m.body_mass_kg), 1),
                    cell(m.static_pmr, 3),
                    cell(m.sink_mm, 2),
                    cell(m.resonance_hz, 2),
                    (
                        if m.flags.is_empty() {
                            "—".into()
                        } else {
                            m.flags.join(", ")
                        },
                        None,
                    ),
                ]
            })
            .collect();
        s += &sortable(
            "surface-population",
            &[
                "member",
                "body mass kg",
                "static PMR",
                "sink mm",
                "resonance Hz",
                "constraints violated",
            ],
            &rows,
        );
    }
    s
}

/// The page (see the module docs).
pub fn surface_report_html(r: &SurfaceReport) -> String {
    let titles = [
        "Layout per layer",
        "Pressure maps",
        "Dynamics and the section through the tuberosities",
        "Cutting list",
        "Cost of buildability",
        "Population",
    ];
    let bodies = [
        layout_section(r),
        pressure_section(r),
        tuberosity_section_html(r),
        cutting_section(r),
        buildability_section(r),
        population_section(r),
    ];
    let sections: Vec<(&str, &str, String)> = SURFACE_SECTION_IDS
        .iter()
        .zip(titles)
        .zip(bodies)
        .map(|((id, t), b)| (*id, t, b))
        .collect();
    html_page(
        &format!("cushion report: {}", r.layout.name),
        &format!("surface design on {}", r.occupant),
        &[],
        &sections,
    )
}
