//! `cushion report SURFACE_DESIGN [--out report.html] [--cutting-list FILE]
//! [--dxf FILE] [--stl DIR] [--occupant FILE] [--materials DIR]`
//!
//! The workshop's files of a surface design (docs/workshop.md): its pieces
//! as a cutting list, a DXF drawing and STL solids, and the HTML page of
//! its layout and pressure maps. `-` writes a file to stdout; `--stl`
//! takes a directory, locked while written, from which the STL files of a
//! previous report are removed first.

use super::report::{write_out, Args};
use super::simulate_surface::{occupant_surface, surface_design};
use anyhow::Context;
use cushion::contact::statics::DEFAULT_DENSIFICATION_STRAIN;
use cushion::cushion::Design;
use cushion::io::defaults;
use cushion::io::material_meta::{embedded_material_meta, material_meta_dir};
use cushion::report::dxf_drawing::drawing_to_string;
use cushion::report::surface_html::{surface_report_html, Buildability, SurfaceReport};
use cushion::report::workshop::cutting::{surface_cutting_csv, surface_cutting_list};
use cushion::report::workshop::drawing::surface_drawing;
use cushion::report::workshop::stl::surface_stl_files;
use cushion::search::robust::PopulationOutcome;
use cushion::surface::pieces::SeatLayout;
use cushion::surface::simulate::{run_surface, Band};
use cushion::surface::SurfaceDesign;
use std::fs::File;
use std::path::Path;

/// Whether `name` is a file a previous `--stl` report wrote.
fn is_report_stl(name: &str) -> bool {
    name == "cushion.stl"
        || (name.starts_with("layer") && name.contains("-piece") && name.ends_with(".stl"))
}

/// Writes the STL files into `dir`: locks `dir/.lock`, removes the STL
/// files of a previous report, writes each file atomically.
fn write_stl_dir(
    dir: &Path,
    files: &[cushion::report::workshop::stl::StlFile],
) -> anyhow::Result<()> {
    std::fs::create_dir_all(dir)
        .with_context(|| format!("--stl {}: cannot create the directory", dir.display()))?;
    let lock = File::create(dir.join(".lock"))
        .with_context(|| format!("--stl {}: cannot create its lock file", dir.display()))?;
    lock.try_lock().map_err(|_| {
        anyhow::anyhow!(
            "--stl {}: another report is writing into this directory",
            dir.display()
        )
    })?;
    for e in std::fs::read_dir(dir)
        .with_context(|| format!("--stl {}: cannot list it", dir.display()))?
    {
        let e = e?;
        if e.file_name().to_str().is_some_and(is_report_stl) {
            std::fs::remove_file(e.path())
                .with_context(|| format!("--stl: cannot remove {}", e.path().display()))?;
        }
    }
    for f in files {
        super::output::write_file_bytes(&dir.join(&f.name), &f.bytes)?;
    }
    eprintln!("wrote {} STL files into {}", files.len(), dir.display());
    Ok(())
}

/// Whether `input` is the folder of a surface search: a `ranking.json`
/// and a surface design file as `designs/rank-01.toml`.
pub fn is_surface_search_folder(input: &str) -> bool {
    let dir = Path::new(input);
    dir.join("ranking.json").is_file()
        && std::fs::read_to_string(dir.join("designs/rank-01.toml"))
            .map(|t| cushion::io::surface_file::is_surface_file(&t))
            .unwrap_or(false)
}

/// The cost of buildability from a surface search folder's `regions.json`.
fn buildability(dir: &Path) -> anyhow::Result<Option<Buildability>> {
    let p = dir.join("regions.json");
    if !p.is_file() {
        return Ok(None);
    }
    let text =
        std::fs::read_to_string(&p).with_context(|| format!("{}: cannot read", p.display()))?;
    let v: serde_json::Value =
        serde_json::from_str(&text).with_context(|| format!("{}: not JSON", p.display()))?;
    let num = |k: &str| -> anyhow::Result<f64> {
        v[k].as_f64()
            .filter(|x| x.is_finite())
            .ok_or_else(|| anyhow::anyhow!("{}: {k}: a finite number is missing", p.display()))
    };
    Ok(Some(Buildability {
        method: v["method"].as_str().unwrap_or_default().to_string(),
        max_pieces: num("max_pieces")? as usize,
        min_piece_mm: num("min_piece_mm")?,
        per_cell_lower_bound: num("per_cell_lower_bound")?,
        per_cell_best: num("per_cell_best")?,
        regions_pmr: v["best"]["static_pmr"].as_f64(),
        gap: v["gap"].as_f64(),
    }))
}

/// Runs `cushion report` on a surface search folder: the regions design
/// (`designs/regions.toml`) when the search made one, else the design of
/// `--rank`, with the cost of buildability from `regions.json`. The
/// occupant surface is `--occupant`, else the search's own (`spec.occupant`
/// of its checkpoint, when that file is there), else the reference one.
pub fn run_folder(args: &Args) -> anyhow::Result<()> {
    let dir = Path::new(&args.input);
    let regions = dir.join("designs/regions.toml");
    let design = if regions.is_file() {
        regions
    } else {
        dir.join(format!("designs/rank-{:02}.toml", args.rank))
    };
    if !design.is_file() {
        anyhow::bail!(
            "{}: --rank {}: the folder has no {}",
            args.input,
            args.rank,
            design.display()
        );
    }
    let mut occupant = args.occupant.first().cloned();
    if occupant.is_none() {
        let spec_occupant = std::fs::read_to_string(dir.join("checkpoint.json"))
            .ok()
            .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
            .and_then(|v| v["spec"]["occupant"].as_str().map(std::path::PathBuf::from));
        occupant = spec_occupant.filter(|p| p.is_file());
    }
    run_design(
        args,
        &design.display().to_string(),
        occupant.as_deref(),
        buildability(dir)?,
        population(dir)?,
    )
}

/// The population outcome of a surface population search's folder
/// (`population.json`), when it has one.
fn population(dir: &Path) -> anyhow::Result<Option<PopulationOutcome>> {
    let p = dir.join("population.json");
    if !p.is_file() {
        return Ok(None);
    }
    let text =
        std::fs::read_to_string(&p).with_context(|| format!("{}: cannot read", p.display()))?;
    let outcome = serde_json::from_str(&text)
        .with_context(|| format!("{}: not a population search's outcome", p.display()))?;
    Ok(Some(outcome))
}

/// Runs `cushion report` on a surface design.
pub fn run(args: &Args) -> anyhow::Result<()> {
    run_design(
        args,
        &args.input,
        args.occupant.first().map(|p| p.as_path()),
        None,
        None,
    )
}

/// The report of the surface design `input` for `occupant` (see the module docs).
fn run_design(
    args: &Args,
    input: &str,
    occupant: Option<&Path>,
    build: Option<Buildability>,
    population: Option<PopulationOutcome>,
) -> anyhow::Result<()> {
    if args.out.is_none() && args.cutting_list.is_none() && args.dxf.is_none() && args.stl.is_none()
    {
        return Err(super::output::clap_usage(
            "nothing to write: give --out, --cutting-list, --dxf or --stl",
        ));
    }
    if args.occupant.len() > 1 {
        anyhow::bail!(
            "--occupant: a surface design's report takes one occupant surface, not a population"
        );
    }
    let lib = super::common::library(args.materials.as_ref())?;
    let meta = match &args.materials {
        Some(dir) => material_meta_dir(dir),
        None => embedded_material_meta(),
    };
    let d = surface_design(input, &lib)?;
    let surf = occupant_surface(occupant, d.grid)
        .with_context(|| format!("{input}: design '{}'", d.design.name))?;
    let layout = SeatLayout::new(&d, &surf)
        .with_context(|| format!("{input}: design '{}'", d.design.name))?;
    let pieces = layout.pieces();
    // The cutting list serves both the CSV and the page.
    let cutting = surface_cutting_list(&layout, &pieces, &lib, &meta)?;
    if let Some(p) = &args.cutting_list {
        let text = surface_cutting_csv(&cutting)
            .with_context(|| format!("{}: cannot format CSV", p.display()))?;
        cushion::report::finite::check_csv(&text).context("the cutting list")?;
        write_out(p, &text)?;
    }
    if let Some(p) = &args.dxf {
        let text = drawing_to_string(&surface_drawing(&layout, &pieces))
            .with_context(|| format!("{}: cannot write DXF", p.display()))?;
        write_out(p, &text)?;
    }
    if let Some(dir) = &args.stl {
        let files = surface_stl_files(&layout, &pieces);
        write_stl_dir(dir.dir("--stl")?, &files)?;
    }
    if let Some(out) = &args.out {
        // The linearised band of `cushion simulate`: 0.25–20 Hz by 0.25 Hz.
        let band = Some(Band::default());
        let stiff = defaults::reference_surface_design("surface-stiff").expect("embedded");
        let homogeneous = SurfaceDesign::extruded(
            &defaults::reference_design("flat-homogeneous").expect("embedded"),
            d.grid,
            surf.occupant.column_pitch_m,
        );
        let compared = [
            d.clone(),
            SurfaceDesign {
                grid: d.grid,
                ..stiff
            },
            SurfaceDesign {
                design: Design {
                    name: "surface-flat-homogeneous".into(),
                    ..homogeneous.design
                },
                ..homogeneous
            },
        ];
        let mut runs = Vec::new();
        for design in &compared {
            runs.push(
                run_surface(&surf, design, &lib, DEFAULT_DENSIFICATION_STRAIN, band)
                    .with_context(|| format!("{}: design '{}'", args.input, design.design.name))?,
            );
        }
        let html = surface_report_html(&SurfaceReport {
            layout: &layout,
            pieces: &pieces,
            cutting: &cutting,
            runs: &runs,
            occupant: &surf.occupant.name,
            buildability: build.as_ref(),
            population: population.as_ref(),
        });
        write_out(out, &html)?;
    }
    Ok(())
}
