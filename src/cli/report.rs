//! `cushion report SEARCH_DIR|DESIGN --out report.html [--cutting-list FILE]
//! [--dxf FILE] [--occupant FILE]... [--materials DIR] [--nonlinear]
//! [--spectrum EM6] [--guidelines FILE] [--rank N] [--cushion-depth-mm MM]`
//!
//! The HTML report of a search folder (its ranking, Pareto front and
//! certificate, with the top design — or `--rank N` — in detail) or of one
//! design, plus the buildable exports of that design: the cutting list (CSV)
//! and a DXF drawing. Several `--occupant` files make a population: the
//! first is the occupant of the detailed results, and every one gets a row
//! of the population table. `-` writes to stdout.

use super::common::write_file;
use anyhow::Context;
use cushion::comfort::spectra::Iso7096Class;
use cushion::report::cutting_list::cutting_list_csv;
use cushion::report::dxf_drawing::{design_drawing, drawing_to_string};
use cushion::report::html::report_html;
use cushion::report::prepare::{prepare_report, ReportOptions, ReportSources};
use std::path::{Path, PathBuf};

/// Raw arguments of `cushion report`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// A search output folder (with `ranking.json`), a design file, or a reference design name.
    #[arg(value_name = "SEARCH_DIR|DESIGN")]
    pub input: String,
    /// Write the HTML report here (- for standard output).
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Write the cutting list (CSV) of the detailed design here (- for standard output).
    #[arg(long = "cutting-list", value_name = "FILE")]
    pub cutting_list: Option<PathBuf>,
    /// Write a DXF drawing (cross-section, top view, thickness profile) of the detailed design here (- for standard output).
    #[arg(long, value_name = "FILE")]
    pub dxf: Option<PathBuf>,
    /// Write STL solids of every foam piece and of the whole cushion into this directory (surface designs).
    #[arg(long, value_name = "DIR")]
    pub stl: Option<super::output::OutputTarget>,
    /// Occupant file; repeat for a population (default: the embedded reference occupant).
    #[arg(long, value_name = "FILE")]
    pub occupant: Vec<PathBuf>,
    /// Directory of material files (default: the embedded library).
    #[arg(long, value_name = "DIR")]
    pub materials: Option<PathBuf>,
    /// Also run the nonlinear harmonic sweep (0.25–20 Hz; takes seconds).
    #[arg(long)]
    pub nonlinear: bool,
    /// ISO 7096 class of the comfort section.
    #[arg(long, default_value = "EM6", value_name = "CLASS")]
    pub spectrum: String,
    /// Guideline file of the guidelines section (default: the shipped default set).
    #[arg(long, value_name = "FILE")]
    pub guidelines: Option<PathBuf>,
    /// Rank of the search design shown in detail.
    #[arg(long, default_value_t = 1, value_name = "N")]
    pub rank: usize,
    /// Cushion depth (fore-aft) of the cutting list and drawing, in mm (default: the search spec's space.depth_mm for a search folder, else 400).
    #[arg(
        long = "cushion-depth-mm",
        value_name = "MM",
        allow_negative_numbers = true
    )]
    pub cushion_depth_mm: Option<f64>,
}

impl Args {
    /// The files the report reads.
    pub fn sources(&self) -> ReportSources {
        ReportSources {
            input: self.input.clone(),
            occupants: self.occupant.clone(),
            materials: self.materials.clone(),
            guidelines: self.guidelines.clone(),
        }
    }
}

/// Writes `text` to `path`, or to stdout for `-`.
pub fn write_out(path: &Path, text: &str) -> anyhow::Result<()> {
    if path == Path::new("-") {
        super::weighting::emit(text)
    } else {
        write_file(path, text)?;
        eprintln!("wrote {}", path.display());
        Ok(())
    }
}

/// Validates the raw arguments into the library's report options (the
/// flag's name in every error).
pub fn options(a: &Args) -> anyhow::Result<ReportOptions> {
    if a.out.is_none() && a.cutting_list.is_none() && a.dxf.is_none() {
        return Err(super::output::clap_usage(
            "nothing to write: give --out, --cutting-list or --dxf",
        ));
    }
    let spectrum = Iso7096Class::parse(&a.spectrum)
        .with_context(|| format!("--spectrum: '{}'", a.spectrum))?;
    if let Some(d) = a.cushion_depth_mm {
        super::common::check_range("--cushion-depth-mm", d, 0.0, 10_000.0, false, "mm")?;
    }
    if a.rank == 0 {
        anyhow::bail!("--rank: ranks start at 1");
    }
    Ok(ReportOptions {
        spectrum,
        nonlinear: a.nonlinear,
        cushion_depth_mm: a.cushion_depth_mm,
        rank: a.rank,
    })
}

/// Runs `cushion report`.
pub fn run(args: Args) -> anyhow::Result<()> {
    if super::simulate_surface::is_surface_design(&args.input) {
        return super::report_surface::run(&args);
    }
    if super::report_surface::is_surface_search_folder(&args.input) {
        return super::report_surface::run_folder(&args);
    }
    if args.stl.is_some() {
        anyhow::bail!("--stl: STL solids are made of surface designs (docs/workshop.md); '{}' is a strip design or a strip search folder", args.input);
    }
    let cfg = options(&args)?;
    if cfg.nonlinear {
        eprintln!("the detailed design's nonlinear sweep (0.25–20 Hz at a = 1 m/s²)…");
    }
    let prepared = prepare_report(&args.sources(), &cfg)?;
    if let Some(out) = &args.out {
        write_out(out, &report_html(&prepared.data()))?;
    }
    if args.cutting_list.is_some() || args.dxf.is_some() {
        let (Some(r), Some(blocks)) = (&prepared.run, &prepared.cutting) else {
            anyhow::bail!(
                "{}: no design to export (the search folder has no designs/rank-01.toml)",
                args.input
            );
        };
        if let Some(p) = &args.cutting_list {
            write_out(
                p,
                &cutting_list_csv(&r.design.name, blocks)
                    .with_context(|| format!("{}: cannot format CSV", p.display()))?,
            )?;
        }
        if let Some(p) = &args.dxf {
            let drawing = design_drawing(
                &r.design,
                &prepared.occupants[0],
                blocks,
                &prepared.cutting_spec,
            );
            write_out(
                p,
                &drawing_to_string(&drawing)
                    .with_context(|| format!("{}: cannot write DXF", p.display()))?,
            )?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cli::common::parse_args;

    fn args(argv: &[&str]) -> Args {
        parse_args(argv).unwrap()
    }

    #[test]
    fn the_flags_default_to_the_library_defaults() {
        let a = args(&["shaped-3mat", "--out", "-"]);
        assert_eq!(options(&a).unwrap(), ReportOptions::default());
        assert_eq!(a.sources(), ReportSources::new("shaped-3mat"));
    }

    #[test]
    fn bad_flags_are_refused_by_name() {
        for bad in ["0", "-5", "NaN", "1e9"] {
            let e = options(&args(&[
                "shaped-3mat",
                "--out",
                "-",
                "--cushion-depth-mm",
                bad,
            ]))
            .unwrap_err()
            .to_string();
            assert!(e.contains("--cushion-depth-mm"), "{bad}: {e}");
        }
        let e = options(&args(&["shaped-3mat", "--out", "-", "--rank", "0"]))
            .unwrap_err()
            .to_string();
        assert!(e.contains("--rank"), "{e}");
        let e = options(&args(&["shaped-3mat"])).unwrap_err();
        assert!(e.downcast_ref::<clap::Error>().is_some(), "{e}");
    }
}
