//! Everything the HTML report and the buildable exports of `cushion
//! report` show, computed: [`prepare_report`] loads a search folder or a
//! design (file or reference name), the occupants, the material library and
//! the guidelines named by a [`ReportSources`], solves the design shown in
//! detail (statics, the linearised sweep 0.25–20 Hz, and the nonlinear
//! sweep when [`ReportOptions::nonlinear`] asks for it), assesses its comfort,
//! checks the guidelines and cuts the foam blocks; [`Prepared::data`] is what
//! [`super::html::report_html`] draws. The command line, the benchmarks and
//! the examples call the same entry point.
//!
//! ```no_run
//! use cushion::report::html::report_html;
//! use cushion::report::prepare::{prepare_report, ReportOptions, ReportSources};
//!
//! let prepared = prepare_report(&ReportSources::new("shaped-3mat"), &ReportOptions::default())?;
//! std::fs::write("report.html", report_html(&prepared.data()))?;
//! # Ok::<(), anyhow::Error>(())
//! ```

use super::cutting_list::{cutting_list, CutBlock, CuttingSpec, DEFAULT_CUSHION_DEPTH_MM};
use super::html::{DesignResults, OccupantRow, ReportData};
use super::simulation_plots::SimulatedDesign;
use crate::comfort::assess::{assess, ComfortAssessment, ComfortInput, ComfortOptions};
use crate::comfort::spectra::{InputSpectrum, Iso7096Class};
use crate::contact::linear::frequency_grid;
use crate::contact::nonlinear::{nonlinear_sweep, HarmonicOptions, NonlinearSweep};
use crate::contact::statics::{solve_static, DEFAULT_DENSIFICATION_STRAIN};
use crate::contact::{ContactSystem, LinearModel, LinearSweep, StaticReport, StaticSolution};
use crate::cushion::Design;
use crate::guidelines::{check, CheckContext, CheckReport, Guidelines};
use crate::io::defaults::{design_or_reference, library_or_embedded};
use crate::io::design_file::{design_to_toml, parse_design};
use crate::io::guideline_file::{default_guidelines, load_guidelines};
use crate::io::material_meta::{embedded_material_meta, material_meta_dir, MaterialMeta};
use crate::io::search_folder::report_input::{is_search_output, load_search_output, SearchOutput};
use crate::materials::{Material, MaterialLibrary};
use crate::occupant::Occupant;
use crate::pressure::PressureMeasures;
use anyhow::Context;
use std::path::{Path, PathBuf};

/// The linearised and nonlinear sweeps of the design shown in detail: from
/// 0.25 Hz to 20 Hz by 0.25 Hz (`(start, end, step)` \[Hz\]).
pub const REPORT_BAND_HZ: (f64, f64, f64) = (0.25, 20.0, 0.25);

/// Seat acceleration amplitude of the report's nonlinear sweep \[m/s²\].
pub const REPORT_AMPLITUDE_MS2: f64 = 1.0;

/// What a report is of, and the files it reads.
#[derive(Debug, Clone, PartialEq)]
pub struct ReportSources {
    /// A search output folder (with `ranking.json`), a design file, or a
    /// reference design name (`shaped-3mat`).
    pub input: String,
    /// Occupant files; several make a population whose first member is the
    /// occupant of the detailed results (empty: the embedded reference occupant).
    pub occupants: Vec<PathBuf>,
    /// A folder of material files and catalogues, or one such file (None:
    /// the embedded library).
    pub materials: Option<PathBuf>,
    /// A guideline file (None: the shipped default set).
    pub guidelines: Option<PathBuf>,
}

impl ReportSources {
    /// A report of `input` with the embedded occupant, library and guidelines.
    pub fn new(input: &str) -> ReportSources {
        ReportSources {
            input: input.to_string(),
            occupants: Vec::new(),
            materials: None,
            guidelines: None,
        }
    }
}

/// How the report is computed (the command line's defaults: EM6, no
/// nonlinear sweep, the search's cushion depth, rank 1).
#[derive(Debug, Clone, PartialEq)]
pub struct ReportOptions {
    /// ISO 7096 input class of the comfort section.
    pub spectrum: Iso7096Class,
    /// Also run the nonlinear harmonic sweep of the detailed design (seconds).
    pub nonlinear: bool,
    /// Cushion depth (fore-aft) of the cutting list and drawing \[mm\]
    /// (None: the search spec's `space.depth_mm`, else
    /// [`DEFAULT_CUSHION_DEPTH_MM`]; see [`ReportOptions::cutting_spec`]).
    pub cushion_depth_mm: Option<f64>,
    /// Rank of the search design shown in detail (from 1).
    pub rank: usize,
}

impl Default for ReportOptions {
    fn default() -> ReportOptions {
        ReportOptions {
            spectrum: Iso7096Class::parse("EM6").expect("EM6 is a class"),
            nonlinear: false,
            cushion_depth_mm: None,
            rank: 1,
        }
    }
}

impl ReportOptions {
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

/// The design shown in detail, solved for the first occupant.
#[derive(Debug, Clone)]
pub struct ReportRun {
    /// The design as loaded (file, search folder or reference name).
    pub design: Design,
    /// Its assembled contact system.
    pub system: ContactSystem,
    /// Its static equilibrium.
    pub statics: StaticSolution,
    /// Its static report (densification strain [`DEFAULT_DENSIFICATION_STRAIN`]).
    pub report: StaticReport,
    /// Its linearised sweep over [`REPORT_BAND_HZ`].
    pub linear: LinearSweep,
    /// Its nonlinear sweep over [`REPORT_BAND_HZ`] at [`REPORT_AMPLITUDE_MS2`], when asked for.
    pub nonlinear: Option<NonlinearSweep>,
}

impl ReportRun {
    /// Solves `d` for `occ`: statics, the linearised sweep and, when
    /// `nonlinear`, the nonlinear sweep; `source` names the design in errors.
    pub fn new(
        occ: &Occupant,
        d: Design,
        lib: &MaterialLibrary,
        nonlinear: bool,
        source: &str,
    ) -> anyhow::Result<ReportRun> {
        let (f_min, f_max, f_step) = REPORT_BAND_HZ;
        let system = ContactSystem::new(occ, &d, lib)
            .with_context(|| format!("{source}: design '{}'", d.name))?;
        let statics =
            solve_static(&system).with_context(|| format!("{source}: design '{}'", d.name))?;
        let report = statics.report(&system, DEFAULT_DENSIFICATION_STRAIN);
        let linear = LinearModel::new(&system, &statics)
            .sweep(f_min, f_max, f_step)
            .with_context(|| format!("{source}: design '{}': linearised sweep", d.name))?;
        let nonlinear = if nonlinear {
            let opts = HarmonicOptions {
                amplitude_ms2: REPORT_AMPLITUDE_MS2,
                ..HarmonicOptions::default()
            };
            let freqs = frequency_grid(f_min, f_max, f_step);
            Some(
                nonlinear_sweep(&system, &statics, &freqs, &opts)
                    .with_context(|| format!("{source}: design '{}': nonlinear sweep", d.name))?,
            )
        } else {
            None
        };
        Ok(ReportRun {
            design: d,
            system,
            statics,
            report,
            linear,
            nonlinear,
        })
    }

    /// The results the plots and the HTML report draw.
    pub fn view(&self) -> SimulatedDesign<'_> {
        SimulatedDesign {
            design: &self.design,
            statics: &self.report,
            linear: Some(&self.linear),
            nonlinear: self.nonlinear.as_ref(),
        }
    }
}

/// Everything computed for the report, owned, from which [`ReportData`] borrows.
#[derive(Debug, Clone)]
pub struct Prepared {
    /// The page title (`Cushion search report: DIR` or `Cushion design report: NAME`).
    pub title: String,
    /// The line under the title: program version, model and occupant.
    pub subtitle: String,
    /// The occupants (first: the one of the detailed results).
    pub occupants: Vec<Occupant>,
    /// The detailed design's run (None: a search folder without design files).
    pub run: Option<ReportRun>,
    /// Its interface-pressure measures.
    pub pressure: Option<PressureMeasures>,
    /// Its comfort assessment at [`ReportOptions::spectrum`].
    pub comfort: Option<ComfortAssessment>,
    /// Its foam blocks (the cutting list).
    pub cutting: Option<Vec<CutBlock>>,
    /// Its guideline check (first occupant).
    pub check: Option<CheckReport>,
    /// The search folder reported on (`None`: a single design).
    pub search: Option<SearchOutput>,
    /// The materials listed and drawn: those of the design, else the whole library.
    pub materials: Vec<Material>,
    /// The library's descriptive fields (provenance, price).
    pub meta: Vec<MaterialMeta>,
    /// The Spec section's blocks, `(heading, text)`: the design file, the
    /// search spec and the report's own settings.
    pub spec: Vec<(String, String)>,
    /// One row per occupant when there are several (the Population section).
    pub population: Vec<OccupantRow>,
    /// The cushion depth of the cutting list and drawing.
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
    cfg: &ReportOptions,
    title: String,
) -> anyhow::Result<Prepared> {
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
                let sys = ContactSystem::new(occ, &d, lib)?;
                let st = solve_static(&sys)?;
                let rep = st.report(&sys, DEFAULT_DENSIFICATION_STRAIN);
                let res = LinearModel::new(&sys, &st).contact_resonance(0.25, 20.0, 0.25)?;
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
        let r = ReportRun::new(occ, d, lib, cfg.nonlinear, &source)?;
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
    if let Some(s) = &search {
        // The summary as compact JSON, its keys in alphabetical order.
        let summary = serde_json::to_value(&s.ranking_file.summary)?;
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

/// Loads what `sources` names (see the module docs) and prepares the
/// report of its search folder or design.
pub fn prepare_report(sources: &ReportSources, cfg: &ReportOptions) -> anyhow::Result<Prepared> {
    let lib = library_or_embedded(sources.materials.as_deref())?;
    let meta = match &sources.materials {
        Some(d) => material_meta_dir(d),
        None => embedded_material_meta(),
    };
    let occupants: Vec<Occupant> = if sources.occupants.is_empty() {
        vec![crate::io::defaults::reference_occupant()]
    } else {
        sources
            .occupants
            .iter()
            .map(|p| Ok(crate::io::occupant_file::load_occupant(p)?))
            .collect::<anyhow::Result<_>>()?
    };
    let guidelines = match &sources.guidelines {
        Some(p) => load_guidelines(p)?,
        None => default_guidelines(),
    };
    let p = Path::new(&sources.input);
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
        let d = design_or_reference(&sources.input, &lib)?;
        let title = format!("Cushion design report: {}", d.name);
        prepare(
            Some((d, sources.input.clone())),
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A search folder as `cushion search` leaves it: ranking, the top
    /// design, and the checkpoint holding the validated spec (depth 450 mm).
    fn search_folder(dir: &Path) {
        std::fs::create_dir_all(dir.join("designs")).unwrap();
        // A ranking.json with every field and no rows (values from a run of
        // the strip search; only its shape matters here).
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
        let spec = serde_json::to_value(crate::io::search_spec_file::strip_spec()).unwrap();
        assert_eq!(spec["space"]["depth_mm"], 450.0);
        std::fs::write(
            dir.join("checkpoint.json"),
            crate::io::search_folder::sealed::seal(&serde_json::json!({"spec": spec}).to_string()),
        )
        .unwrap();
    }

    #[test]
    fn the_cushion_depth_follows_the_search_spec_unless_given() {
        let dir = tempfile::tempdir().unwrap();
        search_folder(dir.path());
        let sources = ReportSources::new(&dir.path().display().to_string());
        for (depth, want, from) in [
            (None, 450.0, "space.depth_mm"),
            (Some(300.0), 300.0, "--cushion-depth-mm"),
        ] {
            let cfg = ReportOptions {
                cushion_depth_mm: depth,
                ..ReportOptions::default()
            };
            let p = prepare_report(&sources, &cfg).unwrap();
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
        assert_eq!(
            ReportOptions::default().cutting_spec(None),
            (
                CuttingSpec {
                    cushion_depth_mm: DEFAULT_CUSHION_DEPTH_MM
                },
                "default"
            )
        );
        assert_eq!(DEFAULT_CUSHION_DEPTH_MM, 400.0);
    }
}
