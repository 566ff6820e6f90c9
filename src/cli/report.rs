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

use super::common::{design, library, write_file};
use super::simulate::{run_design, Config as SimConfig, DesignRun, Modes};
use crate::comfort::assess::{assess, ComfortAssessment, ComfortInput, ComfortOptions};
use crate::comfort::spectra::{InputSpectrum, Iso7096Class};
use crate::contact::statics::DEFAULT_DENSIFICATION_STRAIN;
use crate::cushion::Design;
use crate::guidelines::{check, CheckContext, CheckReport, Guidelines};
use crate::io::design_file::{design_to_toml, parse_design};
use crate::io::guideline_file::{default_guidelines, load_guidelines};
use crate::io::material_meta::{embedded_material_meta, material_meta_dir, MaterialMeta};
use crate::io::search_folder::report_input::{is_search_output, load_search_output, SearchOutput};
use crate::materials::{Material, MaterialLibrary};
use crate::occupant::Occupant;
use crate::pressure::PressureMeasures;
use crate::report::cutting_list::{
    cutting_list, cutting_list_csv, CutBlock, CuttingSpec, DEFAULT_CUSHION_DEPTH_MM,
};
use crate::report::dxf_drawing::{design_drawing, drawing_to_string};
use crate::report::html::{report_html, DesignResults, OccupantRow, ReportData};
use anyhow::Context;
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
    /// The arguments of `cushion report INPUT` with every option at its
    /// command-line default (the library's way to build a report).
    pub fn with_input(input: &str) -> Args {
        #[derive(clap::Parser)]
        struct Command {
            #[command(flatten)]
            args: Args,
        }
        <Command as clap::Parser>::try_parse_from(["report", input])
            .expect("the defaults parse")
            .args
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

/// The validated configuration of a report.
#[derive(Debug, Clone)]
pub struct Config {
    /// Comfort input class.
    pub spectrum: Iso7096Class,
    /// Run the nonlinear sweep.
    pub nonlinear: bool,
    /// The cushion depth given on the command line \[mm\] (None: the
    /// search's, else [`DEFAULT_CUSHION_DEPTH_MM`]; see [`Config::cutting_spec`]).
    pub cushion_depth_mm: Option<f64>,
    /// Rank shown in detail.
    pub rank: usize,
}

impl Config {
    /// Validates the raw arguments.
    pub fn from_args(a: &Args) -> anyhow::Result<Config> {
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
        Ok(Config {
            spectrum,
            nonlinear: a.nonlinear,
            cushion_depth_mm: a.cushion_depth_mm,
            rank: a.rank,
        })
    }

    /// The cutting spec and where its depth comes from: `--cushion-depth-mm`
    /// when given, else the search spec's `space.depth_mm` when the report
    /// is of a search folder that holds one, else [`DEFAULT_CUSHION_DEPTH_MM`].
    pub fn cutting_spec(&self, search: Option<&SearchOutput>) -> (CuttingSpec, &'static str) {
        let (d, from) = match (
            self.cushion_depth_mm,
            search.and_then(|s| s.cushion_depth_mm),
        ) {
            (Some(d), _) => (d, "--cushion-depth-mm"),
            (None, Some(d)) => (d, "the search spec's space.depth_mm"),
            (None, None) => (DEFAULT_CUSHION_DEPTH_MM, "default"),
        };
        (
            CuttingSpec {
                cushion_depth_mm: d,
            },
            from,
        )
    }
}

/// Everything computed for the report, owned, from which [`ReportData`] borrows.
#[derive(Debug, Clone)]
pub struct Prepared {
    /// Title.
    pub title: String,
    /// Subtitle.
    pub subtitle: String,
    /// The occupants (first: the detailed one).
    pub occupants: Vec<Occupant>,
    /// The detailed design's run.
    pub run: Option<DesignRun>,
    /// Its pressure measures.
    pub pressure: Option<PressureMeasures>,
    /// Its comfort assessment.
    pub comfort: Option<ComfortAssessment>,
    /// Its cutting list.
    pub cutting: Option<Vec<CutBlock>>,
    /// Its guideline check (first occupant).
    pub check: Option<CheckReport>,
    /// The search folder reported on (`None`: a single design).
    pub search: Option<SearchOutput>,
    /// Materials shown.
    pub materials: Vec<Material>,
    /// Their descriptive fields.
    pub meta: Vec<MaterialMeta>,
    /// Spec blocks.
    pub spec: Vec<(String, String)>,
    /// Population rows.
    pub population: Vec<OccupantRow>,
    /// Cutting spec.
    pub cutting_spec: CuttingSpec,
    /// The search rank of the detailed design (None: not from a search).
    pub rank: Option<usize>,
}

impl Prepared {
    /// What the HTML page shows, borrowed from the prepared results.
    pub fn data(&self) -> ReportData<'_> {
        let design = self.run.as_ref().map(|r| DesignResults {
            sim: r.view(),
            pressure: self.pressure.as_ref(),
            comfort: self.comfort.as_ref(),
            cutting: self.cutting.as_deref().map(|c| (c, self.cutting_spec)),
            check: self.check.as_ref(),
        });
        ReportData {
            title: self.title.clone(),
            subtitle: self.subtitle.clone(),
            occupant: &self.occupants[0],
            design,
            search: self.search.as_ref(),
            rank: self.rank,
            materials: self.materials.iter().collect(),
            material_meta: &self.meta,
            spec: self.spec.clone(),
            population: self.population.clone(),
        }
    }
}

fn used_materials(d: Option<&Design>, lib: &MaterialLibrary) -> Vec<Material> {
    match d {
        Some(d) if !d.layers.is_empty() => {
            let mut names: Vec<&String> =
                d.layers.iter().flat_map(|l| l.materials.iter()).collect();
            names.sort();
            names.dedup();
            names.iter().filter_map(|n| lib.get(n).cloned()).collect()
        }
        _ => lib.materials().to_vec(),
    }
}

/// Solves `design` and assembles everything the report shows.
#[allow(clippy::too_many_arguments)]
pub fn prepare(
    design: Option<(Design, String)>,
    search: Option<SearchOutput>,
    occupants: Vec<Occupant>,
    lib: &MaterialLibrary,
    meta: Vec<MaterialMeta>,
    guidelines: &Guidelines,
    cfg: &Config,
    title: String,
) -> anyhow::Result<Prepared> {
    let sim_cfg = SimConfig {
        modes: Modes {
            static_eq: true,
            linear: true,
            nonlinear: cfg.nonlinear,
        },
        amplitude_ms2: 1.0,
        f_min_hz: 0.25,
        f_max_hz: 20.0,
        f_step_hz: 0.25,
        densification_strain: DEFAULT_DENSIFICATION_STRAIN,
        nonlinear_method: crate::cli::simulate::NonlinearMethod::Time,
    };
    let (cutting_spec, depth_from) = cfg.cutting_spec(search.as_ref());
    let mut spec = Vec::new();
    let (mut run, mut pressure, mut comfort, mut cutting, mut check_report) =
        (None, None, None, None, None);
    let mut population = Vec::new();
    if let Some((d, source)) = design {
        spec.push((format!("design ({source})"), design_to_toml(&d)));
        for (k, occ) in occupants.iter().enumerate() {
            let c = check(
                &d,
                guidelines,
                &CheckContext::new(std::slice::from_ref(occ), lib),
            )
            .with_context(|| format!("{source}: guidelines"))?;
            if occupants.len() > 1 {
                let sys = crate::contact::ContactSystem::new(occ, &d, lib)?;
                let st = crate::contact::statics::solve_static(&sys)?;
                let rep = st.report(&sys, DEFAULT_DENSIFICATION_STRAIN);
                let res = crate::contact::LinearModel::new(&sys, &st)
                    .contact_resonance(0.25, 20.0, 0.25)?;
                population.push(OccupantRow {
                    occupant: occ.name.clone(),
                    seated_mass_kg: occ.seated_mass_kg,
                    sink_mm: rep.sink_mm,
                    static_pmr: rep.pmr,
                    peak_pressure_mmhg: PressureMeasures::from_forces(
                        &rep.column_forces_n,
                        sys.strip_area_m2(),
                    )
                    .ok()
                    .map(|m| m.peak_pressure_mmhg),
                    resonance_hz: res.f_hz(),
                    peak_force_n_per_ms2: Some(res.peak()),
                    guidelines_failed: Some(c.failures().count()),
                });
            }
            if k == 0 {
                check_report = Some(c);
            }
        }
        let occ = &occupants[0];
        let r = run_design(occ, d, lib, &sim_cfg, &source)?;
        pressure =
            PressureMeasures::from_forces(&r.report.column_forces_n, r.system.strip_area_m2()).ok();
        let input = ComfortInput::Spectrum(InputSpectrum::Class(cfg.spectrum));
        comfort = Some(
            assess(
                &r.system,
                &r.statics,
                &input,
                cfg.spectrum.name(),
                &ComfortOptions::default(),
            )
            .with_context(|| format!("{source}: comfort"))?,
        );
        cutting = Some(cutting_list(&r.design, occ, lib, &meta, &cutting_spec)?);
        run = Some(r);
    }
    if let Some(s) = search.as_ref().and_then(|s| s.spec_toml.clone()) {
        spec.push(("search spec".into(), s));
    }
    let mut run_settings = format!(
        "occupants: {}\nmaterial library: {} materials\nlinear sweep: 0.25–20 Hz by 0.25 Hz\nnonlinear sweep: {}\ncomfort input: {} (linearised, frequency domain, Wk)\ndensification strain: {DEFAULT_DENSIFICATION_STRAIN}\ncushion depth: {} mm ({depth_from})\nguidelines: {}\n",
        occupants.iter().map(|o| o.name.as_str()).collect::<Vec<_>>().join(", "),
        lib.len(),
        if cfg.nonlinear { "0.25–20 Hz by 0.25 Hz at a = 1 m/s²" } else { "not run" },
        cfg.spectrum.name(),
        cutting_spec.cushion_depth_mm,
        guidelines.name
    );
    if let Some(summary) = search
        .as_ref()
        .and_then(|s| s.ranking.as_ref())
        .and_then(|r| r.get("summary"))
    {
        run_settings += &format!("search summary: {summary}\n");
    }
    spec.push(("report settings".into(), run_settings));
    let materials = used_materials(run.as_ref().map(|r| &r.design), lib);
    let rank = (search.is_some() && run.is_some()).then_some(cfg.rank);
    Ok(Prepared {
        subtitle: format!(
            "cushion {} — Rosen & Arcan (2003) seated body/cushion model; occupant {}",
            env!("CARGO_PKG_VERSION"),
            occupants[0].name
        ),
        title,
        occupants,
        run,
        pressure,
        comfort,
        cutting,
        check: check_report,
        search,
        materials,
        meta,
        spec,
        population,
        cutting_spec,
        rank,
    })
}

/// Loads the input named on the command line and prepares the report.
pub fn prepare_from_args(args: &Args, cfg: &Config) -> anyhow::Result<Prepared> {
    let lib = library(args.materials.as_ref())?;
    let meta = match &args.materials {
        Some(d) => material_meta_dir(d),
        None => embedded_material_meta(),
    };
    let occupants: Vec<Occupant> = if args.occupant.is_empty() {
        vec![crate::io::defaults::reference_occupant()]
    } else {
        args.occupant
            .iter()
            .map(|p| Ok(crate::io::occupant_file::load_occupant(p)?))
            .collect::<anyhow::Result<_>>()?
    };
    let guidelines = match &args.guidelines {
        Some(p) => load_guidelines(p)?,
        None => default_guidelines(),
    };
    let p = Path::new(&args.input);
    if is_search_output(p) {
        let search = load_search_output(p)?;
        let want = format!("rank-{:02}.toml", cfg.rank);
        let design = match search.design_files.iter().find(|(n, _)| *n == want) {
            Some((name, text)) => {
                let file = p.join("designs").join(name).display().to_string();
                Some((parse_design(text, &file, Some(&lib))?, file))
            }
            None if cfg.rank == 1 => None,
            None => anyhow::bail!("--rank {}: {} has no designs/{want}", cfg.rank, p.display()),
        };
        let title = format!("Cushion search report: {}", p.display());
        prepare(
            design,
            Some(search),
            occupants,
            &lib,
            meta,
            &guidelines,
            cfg,
            title,
        )
    } else if p.is_dir() {
        anyhow::bail!(
            "{}: a folder without ranking.json is not a search output",
            p.display()
        )
    } else {
        let d = design(&args.input, &lib)?;
        let title = format!("Cushion design report: {}", d.name);
        prepare(
            Some((d, args.input.clone())),
            None,
            occupants,
            &lib,
            meta,
            &guidelines,
            cfg,
            title,
        )
    }
}

/// Runs `cushion report`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let cfg = Config::from_args(&args)?;
    let prepared = prepare_from_args(&args, &cfg)?;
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

    fn args(input: &str, depth: Option<f64>) -> Args {
        Args {
            out: Some("-".into()),
            cushion_depth_mm: depth,
            ..Args::with_input(input)
        }
    }

    #[test]
    fn with_input_gives_the_command_line_defaults() {
        let a = Args::with_input("shaped-3mat");
        assert_eq!(
            (a.input.as_str(), a.spectrum.as_str(), a.rank, a.nonlinear),
            ("shaped-3mat", "EM6", 1, false)
        );
        assert!(
            a.out.is_none()
                && a.cutting_list.is_none()
                && a.dxf.is_none()
                && a.cushion_depth_mm.is_none()
                && a.occupant.is_empty()
        );
    }

    /// A search folder as `cushion search` leaves it: ranking, the top
    /// design, and the checkpoint holding the validated spec (depth 450 mm).
    fn search_folder(dir: &Path) {
        std::fs::create_dir_all(dir.join("designs")).unwrap();
        // A ranking.json with every field and no rows (values from a run of
        // the default search; only its shape matters here).
        std::fs::write(
            dir.join("ranking.json"),
            serde_json::json!({
                "name": "fixture", "score_definition": "S", "ranking": [], "references": [], "smooth": [],
                "certificate": {"best": 1.0777, "designs_in_space": 2.8e14, "designs_pruned_by_height": 0.0,
                    "families": 336, "families_pruned": 272, "families_solved": 64, "gap": 6.6e-08,
                    "lower_bound": 1.0777, "objective": "static_pmr"},
                "stiff_seat": {"linear": {"peak_force_n_per_ms2": 17.3, "resonance_hz": 4.23, "static_pmr": 7.0},
                    "nonlinear": null, "note": "n"},
                "summary": {"candidates": 64, "families": 336, "linear_evaluations": 68, "nonlinear_attempted": 5,
                    "nonlinear_failed": 0, "representative_materials": [], "static_evaluations": 64,
                    "static_infeasible": 0, "static_violations": {},
                    "stiff": {"peak_force_n_per_ms2": 17.3, "resonance_hz": 4.23, "static_pmr": 7.0},
                    "stiff_nonlinear": null}
            })
            .to_string(),
        )
        .unwrap();
        let design = crate::io::defaults::REFERENCE_DESIGNS
            .iter()
            .find(|(n, _)| *n == "shaped-3mat")
            .unwrap()
            .1;
        std::fs::write(dir.join("designs/rank-01.toml"), design).unwrap();
        let spec = serde_json::to_value(crate::io::search_spec_file::default_spec()).unwrap();
        assert_eq!(spec["space"]["depth_mm"], 450.0);
        std::fs::write(
            dir.join("checkpoint.json"),
            crate::io::search_folder::sealed::seal(&serde_json::json!({"spec": spec}).to_string()),
        )
        .unwrap();
    }

    #[test]
    fn the_cushion_depth_follows_the_search_spec_unless_the_flag_is_given() {
        let dir = tempfile::tempdir().unwrap();
        search_folder(dir.path());
        let input = dir.path().display().to_string();
        for (flag, want, from) in [
            (None, 450.0, "space.depth_mm"),
            (Some(300.0), 300.0, "--cushion-depth-mm"),
        ] {
            let a = args(&input, flag);
            let p = prepare_from_args(&a, &Config::from_args(&a).unwrap()).unwrap();
            assert_eq!(p.cutting_spec.cushion_depth_mm, want);
            let blocks = p.cutting.as_ref().unwrap();
            assert!(
                blocks.iter().all(|b| b.block_depth_mm == want),
                "{:?}",
                blocks.iter().map(|b| b.block_depth_mm).collect::<Vec<_>>()
            );
            let settings = &p
                .spec
                .iter()
                .find(|(k, _)| k == "report settings")
                .unwrap()
                .1;
            assert!(
                settings.contains(&format!("cushion depth: {want} mm")) && settings.contains(from),
                "{settings}"
            );
        }
        // A design file alone has no spec: the documented default, 400 mm.
        let a = args("shaped-3mat", None);
        let cfg = Config::from_args(&a).unwrap();
        assert_eq!(
            cfg.cutting_spec(None),
            (
                CuttingSpec {
                    cushion_depth_mm: DEFAULT_CUSHION_DEPTH_MM
                },
                "default"
            )
        );
        assert_eq!(DEFAULT_CUSHION_DEPTH_MM, 400.0);
        for bad in [0.0, -5.0, f64::NAN, 1e9] {
            let e = Config::from_args(&args("shaped-3mat", Some(bad)))
                .unwrap_err()
                .to_string();
            assert!(e.contains("--cushion-depth-mm"), "{e}");
        }
    }
}
