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
use cushion::report::surface_html::{surface_report_html, SurfaceReport};
use cushion::report::workshop::cutting::{surface_cutting_csv, surface_cutting_list};
use cushion::report::workshop::drawing::surface_drawing;
use cushion::report::workshop::stl::surface_stl_files;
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

/// Runs `cushion report` on a surface design.
pub fn run(args: &Args) -> anyhow::Result<()> {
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
    let d = surface_design(&args.input, &lib)?;
    let surf = occupant_surface(args.occupant.first().map(|p| p.as_path()), d.grid)
        .with_context(|| format!("{}: design '{}'", args.input, d.design.name))?;
    let layout = SeatLayout::new(&d, &surf)
        .with_context(|| format!("{}: design '{}'", args.input, d.design.name))?;
    let pieces = layout.pieces();
    if let Some(p) = &args.cutting_list {
        let list = surface_cutting_list(&layout, &pieces, &lib, &meta)?;
        let text = surface_cutting_csv(&list)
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
        let cutting = surface_cutting_list(&layout, &pieces, &lib, &meta)?;
        // The linearised band of `cushion simulate`: 0.25–20 Hz by 0.25 Hz.
        let band = Some(Band {
            f_min_hz: 0.25,
            f_max_hz: 20.0,
            f_step_hz: 0.25,
        });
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
        });
        write_out(out, &html)?;
    }
    Ok(())
}
