//! Search exports: `ranking.json`, `ranking.csv`, `pareto.json` and one
//! design file per top design (`designs/rank-NN.toml`, readable by
//! `cushion simulate`). Thicknesses in the CSV are the actual per-column
//! thicknesses `TC_l,i` \[mm\] (the shaped rule applied); design files hold the
//! base thicknesses with the geometry rule, as every design file does.

use crate::io::design_file::design_to_toml;
use crate::io::search_folder::ranking::{
    LayoutRow, ParetoFile, ParetoPoint, RankingFile, RankingRow, ReferenceRow, StiffLinear,
    StiffNonlinear, StiffSeat, SCORE_DEFINITION,
};
use crate::materials::MaterialLibrary;
use crate::occupant::Occupant;
use crate::report::csv_text::decimal_mm;
use crate::search::evaluate::Evaluation;
use crate::search::state::{RankedDesign, SearchResult};
use serde::Serialize;
use std::path::{Path, PathBuf};

/// An export failure, with the file.
#[derive(Debug, thiserror::Error)]
#[error("{file}: {reason}")]
pub struct ExportError {
    /// Path of the file that could not be written.
    pub file: String,
    /// The I/O error or the value that could not be written.
    pub reason: String,
}

fn ioerr(p: &Path, e: impl std::fmt::Display) -> ExportError {
    ExportError {
        file: p.display().to_string(),
        reason: e.to_string(),
    }
}

fn write(p: &Path, text: &str) -> Result<(), ExportError> {
    if let Some(d) = p.parent() {
        std::fs::create_dir_all(d).map_err(|e| ioerr(d, e))?;
    }
    let mut f = std::fs::File::create(p).map_err(|e| ioerr(p, e))?;
    std::io::Write::write_all(&mut f, text.as_bytes()).map_err(|e| ioerr(p, e))?;
    f.sync_all().map_err(|e| ioerr(p, e))
}

/// The layout of an evaluation.
pub fn layout(e: &Evaluation, occ: &Occupant, lib: &MaterialLibrary) -> LayoutRow {
    let names = lib.names();
    let c = &e.candidate;
    let shaped = c.shaped;
    LayoutRow {
        geometry: if shaped {
            "shaped".into()
        } else {
            "flat".into()
        },
        upper_materials: c
            .upper_materials
            .iter()
            .map(|&m| names[m as usize].clone())
            .collect(),
        upper_thickness_mm: c
            .upper_thickness_um
            .iter()
            .enumerate()
            .map(|(i, &t)| {
                let v = t as f64 / 1000.0
                    + if shaped {
                        occ.columns[i].clearance_m * 1e3
                    } else {
                        0.0
                    };
                (v * 1e6).round() / 1e6
            })
            .collect(),
        lower_materials: c.lower.as_ref().map(|l| {
            l.materials
                .iter()
                .map(|&m| names[m as usize].clone())
                .collect()
        }),
        // Divided, not multiplied by 1e-3: the quotient of the integer µm is the
        // double nearest the exact millimetres, and prints as such (41.297).
        lower_thickness_mm: c.lower.as_ref().map(|l| l.thickness_um as f64 / 1000.0),
    }
}

/// Design file name of rank `r`.
pub fn design_file_name(r: usize) -> String {
    format!("designs/rank-{r:02}.toml")
}

/// Writes every export into `dir`; returns the files written.
pub fn write_search_exports(
    dir: &Path,
    result: &SearchResult,
    occ: &Occupant,
    lib: &MaterialLibrary,
    top_k: usize,
) -> Result<Vec<PathBuf>, ExportError> {
    let mut files = Vec::new();
    // Design files of the top designs.
    for r in result.ranking.iter().take(top_k) {
        let name = format!("{}-rank-{:02}", result.name, r.rank);
        let desc = format!(
            "search '{}' rank {}: {} ({:?}), score {:.4} ({}), static PMR {:.3}",
            result.name,
            r.rank,
            r.family,
            r.evaluation.origin,
            r.evaluation.score,
            r.evaluation.fidelity.as_str(),
            r.evaluation.objectives.statics.static_pmr
        );
        let d = r.evaluation.candidate.to_design(&name, &desc, lib);
        let p = dir.join(design_file_name(r.rank));
        write(&p, &design_to_toml(&d))?;
        files.push(p);
    }
    let file = ranking_file(result, occ, lib, top_k);
    let json = serde_json::to_value(&file).expect("the ranking serialises");
    let p = dir.join("ranking.json");
    write(
        &p,
        &crate::report::finite::to_json_string(&json).map_err(|e| ioerr(&p, e))?,
    )?;
    files.push(p);
    let p = dir.join("ranking.csv");
    let csv = ranking_csv(&result.ranking, occ, lib).map_err(|e| ioerr(&p, e))?;
    crate::report::finite::check_csv(&csv).map_err(|e| ioerr(&p, e))?;
    write(&p, &csv)?;
    files.push(p);
    let p = dir.join("pareto.json");
    let names = lib.names();
    let front = ParetoFile {
        objectives: ["static_pmr", "resonance_hz", "peak_force_n_per_ms2"]
            .map(String::from)
            .to_vec(),
        sense: "all minimised; each point at its design's final fidelity, the same values as ranking.json".into(),
        front: result
            .pareto
            .iter()
            .map(|e| ParetoPoint {
                static_pmr: e.static_pmr,
                resonance_hz: e.resonance_hz,
                peak_force_n_per_ms2: e.peak_force_n_per_ms2,
                fidelity: e.fidelity,
                rank: e.rank,
                family: e.family.clone(),
                upper_materials: e
                    .candidate
                    .upper_materials
                    .iter()
                    .map(|&m| names[m as usize].clone())
                    .collect(),
                lower_materials: e
                    .candidate
                    .lower
                    .as_ref()
                    .map(|l| l.materials.iter().map(|&m| names[m as usize].clone()).collect()),
            })
            .collect(),
    };
    let text = crate::report::finite::to_json_string(
        &serde_json::to_value(&front).expect("the front serialises"),
    )
    .map_err(|e| ioerr(&p, e))?;
    write(&p, &text)?;
    files.push(p);
    Ok(files)
}

/// The typed contents of `ranking.json` for `result`.
pub fn ranking_file(
    result: &SearchResult,
    occ: &Occupant,
    lib: &MaterialLibrary,
    top_k: usize,
) -> RankingFile {
    RankingFile {
        name: result.name.clone(),
        score_definition: SCORE_DEFINITION.into(),
        certificate: result.certificate.clone(),
        stiff_seat: StiffSeat {
            linear: StiffLinear {
                resonance_hz: result.summary.stiff.resonance_hz,
                peak_force_n_per_ms2: result.summary.stiff.peak_force_n_per_ms2,
                static_pmr: result.summary.stiff.static_pmr,
            },
            nonlinear: result.summary.stiff_nonlinear.map(|(f, p)| StiffNonlinear {
                resonance_hz: f,
                peak_force_n_per_ms2: p,
            }),
            note: "resonance_ratio and peak_force_ratio of a row divide by the stiff seat's values of the row's fidelity".into(),
        },
        summary: result.summary.clone(),
        ranking: result
            .ranking
            .iter()
            .map(|r| row(r, occ, lib, top_k))
            .collect(),
        references: result
            .references
            .iter()
            .map(|(n, e)| ReferenceRow {
                name: n.clone(),
                score: e.score,
                fidelity: e.fidelity,
                feasible: e.feasible(),
                violations: e.violations.iter().map(|v| v.as_str().to_string()).collect(),
                objectives: e.objectives.clone(),
            })
            .collect(),
        smooth: result.smooth.clone(),
    }
}

fn row(r: &RankedDesign, occ: &Occupant, lib: &MaterialLibrary, top_k: usize) -> RankingRow {
    let e = &r.evaluation;
    RankingRow {
        rank: r.rank,
        score: e.score,
        fidelity: e.fidelity,
        family: r.family.clone(),
        origin: e.origin,
        objectives: e.objectives.clone(),
        layout: layout(e, occ, lib),
        column_forces_n: e.column_forces_n.clone(),
        dynamic_amplitudes_n_per_ms2: e.dynamic_amplitudes_n_per_ms2.clone(),
        notes: e.notes.clone(),
        design_file: (r.rank <= top_k).then(|| design_file_name(r.rank)),
    }
}

/// The ranking as CSV text (units in the column names).
pub fn ranking_csv(
    ranking: &[RankedDesign],
    occ: &Occupant,
    lib: &MaterialLibrary,
) -> Result<String, csv::Error> {
    let n = occ.n_columns();
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut head: Vec<String> = [
        "rank",
        "score",
        "fidelity",
        "family",
        "origin",
        "geometry",
        "layers",
        "static_pmr",
        "static_cv",
        "sink_mm",
        "dynamic_pmr",
        "resonance_hz",
        "peak_force_n_per_ms2",
        "resonance_ratio",
        "peak_force_ratio",
        "seat_percent",
        "max_strain_upper",
        "max_strain_lower",
        "max_height_mm",
        "pelvis_height_mm",
        "lower_thickness_mm",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    head.extend((1..=n).map(|i| format!("upper_material_c{i}")));
    head.extend((1..=n).map(|i| format!("upper_thickness_mm_c{i}")));
    head.extend((1..=n).map(|i| format!("lower_material_c{i}")));
    head.extend((1..=n).map(|i| format!("force_n_c{i}")));
    w.write_record(&head)?;
    let f = |v: Option<f64>| v.map_or(String::new(), |x| format!("{x:.6}"));
    for r in ranking {
        let e = &r.evaluation;
        let (o, d) = (&e.objectives.statics, e.objectives.dynamics.as_ref());
        let l = layout(e, occ, lib);
        let mut rec = vec![
            r.rank.to_string(),
            format!("{:.6}", e.score),
            e.fidelity.as_str().to_string(),
            r.family.clone(),
            format!("{:?}", e.origin).to_lowercase(),
            l.geometry.clone(),
            e.candidate.n_layers().to_string(),
            format!("{:.6}", o.static_pmr),
            format!("{:.6}", o.static_cv),
            format!("{:.4}", o.sink_mm),
            f(d.map(|d| d.dynamic_pmr)),
            f(d.map(|d| d.resonance_hz)),
            f(d.map(|d| d.peak_force_n_per_ms2)),
            f(d.map(|d| d.resonance_ratio)),
            f(d.map(|d| d.peak_force_ratio)),
            f(d.and_then(|d| d.seat_percent)),
            format!("{:.6}", o.max_strain_upper),
            f(o.max_strain_lower),
            format!("{:.3}", o.max_height_mm),
            format!("{:.4}", o.pelvis_height_mm),
            l.lower_thickness_mm.map_or(String::new(), decimal_mm),
        ];
        rec.extend(l.upper_materials.iter().cloned());
        rec.extend(l.upper_thickness_mm.iter().map(|&t| decimal_mm(t)));
        rec.extend((0..n).map(|i| {
            l.lower_materials
                .as_ref()
                .map_or(String::new(), |m| m[i].clone())
        }));
        rec.extend(e.column_forces_n.iter().map(|x| format!("{x:.4}")));
        w.write_record(&rec)?;
    }
    crate::report::csv_text::writer_text(w)
}

/// Which design of a population search to build, and why: the first of
/// its robust ranking (feasible for every member, best by the aggregate
/// score), set against the reference occupant's best design and the
/// certified least aggregate static PMR.
pub fn population_build_advice(p: &crate::search::robust::PopulationOutcome) -> String {
    let c = &p.certificate;
    let Some(b) = p.ranking.first() else {
        return format!(
            "no design is feasible for every member of population '{}': none to build; widen the space or relax the constraints",
            p.population
        );
    };
    let mut s = format!(
        "build: {} (robust rank 1) — feasible for every member of '{}' and best by the aggregate score; aggregate ({}) static PMR {:.3}",
        b.family, p.population, c.objective, b.aggregate_static_pmr
    );
    if let Some(n) = &p.nominal {
        if n.candidate != b.candidate {
            s += &format!(
                "; the reference occupant's best design ({}) is tuned to one occupant: aggregate static PMR {:.3}{}",
                n.family,
                n.aggregate_static_pmr,
                if n.feasible { "" } else { ", and it violates a constraint for some member" }
            );
        } else {
            s += "; it is also the reference occupant's best design";
        }
    }
    if let (Some(best), Some(lb)) = (c.best, c.lower_bound) {
        s += &format!(
            "; the certified least aggregate static PMR is {best:.3} (lower bound {lb:.3}), the objective alone without the rest of the score"
        );
    }
    s
}

/// File names of the population search's exports in the out directory.
pub const POPULATION_FILES: [&str; 2] = ["population.json", "population.csv"];

/// One CSV row of the population exports: a design (by robust rank, or
/// `nominal`) for one member.
#[derive(Serialize)]
struct PopulationRow<'a> {
    design: String,
    family: &'a str,
    aggregate_static_pmr: f64,
    aggregate_score: Option<f64>,
    member: &'a str,
    body_mass_kg: f64,
    static_pmr: Option<f64>,
    sink_mm: Option<f64>,
    resonance_hz: Option<f64>,
    score: Option<f64>,
    flags: String,
}

/// Writes `population.json` (the whole outcome), `population.csv` (one row
/// per design and member, the nominal design last) and
/// `plots/population.svg` (static PMR per member against body mass, the
/// best robust design against the nominal one) into `dir`.
pub fn write_population_exports(
    dir: &Path,
    out: &crate::search::robust::PopulationOutcome,
) -> anyhow::Result<()> {
    use anyhow::Context;
    let json = crate::report::finite::to_json_string(out)?;
    write(&dir.join(POPULATION_FILES[0]), &json)?;
    let mut w = csv::Writer::from_writer(Vec::new());
    let rows = out
        .ranking
        .iter()
        .enumerate()
        .map(|(i, d)| (format!("{}", i + 1), d))
        .chain(out.nominal.iter().map(|d| ("nominal".to_string(), d)));
    for (label, d) in rows {
        for m in &d.members {
            w.serialize(PopulationRow {
                design: label.clone(),
                family: &d.family,
                aggregate_static_pmr: d.aggregate_static_pmr,
                aggregate_score: d.aggregate_score,
                member: &m.label,
                body_mass_kg: m.body_mass_kg,
                static_pmr: m.static_pmr,
                sink_mm: m.sink_mm,
                resonance_hz: m.resonance_hz,
                score: m.score,
                flags: m.flags.join(";"),
            })?;
        }
    }
    let text = crate::report::csv_text::writer_text(w).context("population.csv")?;
    crate::report::finite::check_csv(&text)?;
    write(&dir.join(POPULATION_FILES[1]), &text)?;
    let series = |name: &str, d: &crate::search::robust::RobustDesign| {
        let mut pts: Vec<(f64, f64)> = d
            .members
            .iter()
            .filter_map(|m| m.static_pmr.map(|p| (m.body_mass_kg, p)))
            .collect();
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        crate::report::svg::Series {
            label: name.into(),
            points: pts,
            markers: true,
        }
    };
    let mut s = Vec::new();
    if let Some(b) = out.ranking.first() {
        s.push(series("best robust design", b));
    }
    if let Some(n) = &out.nominal {
        s.push(series("best design for the reference occupant", n));
    }
    if !s.is_empty() {
        std::fs::create_dir_all(dir.join("plots")).context("plots")?;
        crate::report::svg::line_chart(
            &dir.join("plots/population.svg"),
            &format!("Static PMR across population '{}'", out.population),
            "body mass [kg]",
            "static PMR",
            &s,
        )?;
    }
    Ok(())
}

/// Writes, for each of the `top_k` ranked designs, what a workshop builds
/// from: `designs/rank-NN-cutting-list.csv` (blocks per layer and zone,
/// volumes, masses and costs where `meta` has prices) and
/// `designs/rank-NN.dxf` (cross-section and top view), with the cushion
/// depth `depth_mm` (the spec's `space.depth_mm`).
pub fn write_buildable_exports(
    dir: &Path,
    result: &SearchResult,
    occ: &Occupant,
    lib: &MaterialLibrary,
    meta: &[crate::io::material_meta::MaterialMeta],
    depth_mm: f64,
    top_k: usize,
) -> anyhow::Result<Vec<PathBuf>> {
    use crate::report::cutting_list::{cutting_list, cutting_list_csv, CuttingSpec};
    use crate::report::dxf_drawing::{design_drawing, drawing_to_string};
    let spec = CuttingSpec {
        cushion_depth_mm: depth_mm,
    };
    let mut files = Vec::new();
    for r in result.ranking.iter().take(top_k) {
        let name = format!("{}-rank-{:02}", result.name, r.rank);
        let d = r.evaluation.candidate.to_design(&name, "", lib);
        let blocks = cutting_list(&d, occ, lib, meta, &spec)?;
        let csv = cutting_list_csv(&name, &blocks)?;
        let p = dir.join(format!("designs/rank-{:02}-cutting-list.csv", r.rank));
        write(&p, &csv)?;
        files.push(p);
        let dxf = drawing_to_string(&design_drawing(&d, occ, &blocks, &spec))
            .map_err(|e| anyhow::anyhow!("{name}: DXF drawing: {e}"))?;
        let p = dir.join(format!("designs/rank-{:02}.dxf", r.rank));
        write(&p, &dxf)?;
        files.push(p);
    }
    Ok(files)
}

/// Writes the results of a finished search of `spec` into `dir` (the
/// staging folder of its out directory): the exports
/// ([`write_search_exports`]), the plots
/// ([`crate::report::search_plots::write_search_plots`]), the buildable
/// exports of the top designs ([`write_buildable_exports`], with the prices
/// of the spec's material folder or the embedded library) and, when the
/// spec names a population, the population's exports
/// ([`write_population_exports`]). `cushion search` and the Python
/// package's `search` write the same folder with it.
pub fn write_search_folder(
    dir: &Path,
    spec: &crate::search::spec::SearchSpec,
    result: &SearchResult,
    population: Option<&crate::search::robust::PopulationOutcome>,
    occ: &Occupant,
    lib: &MaterialLibrary,
) -> anyhow::Result<()> {
    let k = spec.top_k;
    write_search_exports(dir, result, occ, lib, k)?;
    crate::report::search_plots::write_search_plots(dir, result, occ, lib, k)?;
    let meta = match &spec.materials_dir {
        Some(d) => crate::io::material_meta::material_meta_dir(Path::new(d)),
        None => crate::io::material_meta::embedded_material_meta(),
    };
    write_buildable_exports(dir, result, occ, lib, &meta, spec.space.depth_mm, k)?;
    if let Some(p) = population {
        write_population_exports(dir, p)?;
    }
    Ok(())
}
