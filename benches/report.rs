//! The HTML report of a 50-row search: loading the folder, solving the top
//! design (statics, linear sweep, SEAT, guidelines, cutting list) and
//! writing the page. Target: under 1 s and under 5 MB.
//!
//! `cargo bench --bench report -- --warm-up-time 1 --measurement-time 3`
use criterion::{criterion_group, criterion_main, Criterion};
use cushion::report::html::report_html;
use cushion::report::prepare::{prepare_report, ReportOptions, ReportSources};
use std::path::Path;

/// A search folder with `rows` ranked designs, in the format `cushion search` writes.
fn search_folder(dir: &Path, rows: usize) {
    let ranking: Vec<serde_json::Value> = (1..=rows)
        .map(|r| {
            let x = r as f64;
            serde_json::json!({
                "rank": r, "score": 0.4 + 0.01 * x, "fidelity": "linear", "family": format!("shaped/2L/MAT1+MAT2|MAT3 #{r}"),
                "origin": "exhaustive",
                "objectives": {"static_pmr": 1.3 + 0.004 * x, "static_cv": 0.17, "sink_mm": 55.0 + 0.1 * x, "contact_columns": 13,
                               "max_strain_upper": 0.7, "max_strain_lower": 0.64, "max_tissue_compression": 0.9, "max_height_mm": 102.0,
                               "dynamic_pmr": 1.4, "resonance_hz": 2.0 + 0.01 * x, "peak_force_n_per_ms2": 3.5 + 0.05 * x,
                               "resonance_ratio": 0.47, "peak_force_ratio": 0.2, "seat_percent": 28.0},
                "layout": {"geometry": "shaped", "upper_materials": vec!["MAT1"; 13], "upper_thickness_mm": vec![40.0; 13],
                           "lower_material": "MAT3", "lower_thickness_mm": 40.0},
                "column_forces_n": vec![12.0; 13], "notes": [],
            })
        })
        .collect();
    let json = serde_json::json!({"name": "bench", "ranking": ranking, "references": [], "summary": {"evaluated": rows}});
    let front: Vec<serde_json::Value> = (1..=10).map(|r| serde_json::json!({"static_pmr": 1.3 + 0.01 * r as f64, "peak_force_n_per_ms2": 4.0 - 0.1 * r as f64, "resonance_hz": 2.0, "rank": r})).collect();
    std::fs::create_dir_all(dir.join("designs")).unwrap();
    std::fs::write(dir.join("ranking.json"), json.to_string()).unwrap();
    std::fs::write(
        dir.join("pareto.json"),
        serde_json::json!({"front": front}).to_string(),
    )
    .unwrap();
    std::fs::copy(
        concat!(env!("CARGO_MANIFEST_DIR"), "/designs/shaped-3mat.toml"),
        dir.join("designs/rank-01.toml"),
    )
    .unwrap();
}

fn report_50_rows(c: &mut Criterion) {
    let dir = tempfile::tempdir().unwrap();
    search_folder(dir.path(), 50);
    let sources = ReportSources::new(&dir.path().display().to_string());
    let cfg = ReportOptions::default();
    let html = report_html(&prepare_report(&sources, &cfg).unwrap().data());
    assert!(html.len() < 5_000_000, "report is {} bytes", html.len());
    eprintln!("report of a 50-row search: {} bytes", html.len());
    c.bench_function("report_html_50_row_search", |b| {
        b.iter(|| report_html(&prepare_report(&sources, &cfg).unwrap().data()).len())
    });
}

criterion_group!(benches, report_50_rows);
criterion_main!(benches);
