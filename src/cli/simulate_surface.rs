//! `cushion simulate SURFACE-DESIGN...`: a surface design (a design file with
//! a `[grid]` table, or a reference surface design name) solved on an
//! occupant surface (docs/surface.md): the static pressure map and its
//! measures, the linearised response with the seat resonance and the
//! dynamic map, and the nonlinear sweep when asked. `--json` carries every
//! covered cell (position, area, T⁰, D⁰, F0, stack, force); `--csv` the
//! per-cell table; `--plot DIR` the heat maps (`pressure-map-NAME.svg`,
//! `dynamic-map-NAME.svg`) and the map as a CSV grid (`pressure-map-NAME.csv`).
//! `--nonlinear --nonlinear-method hb` follows the harmonic-balance curve
//! (without its stability analysis, whose finite differences cost one
//! period per degree of freedom: thousands on a surface) and draws
//! `hb-curve.svg`.
//!
//! `--occupant FILE` is an occupant surface given cell by cell (a file with
//! `[grid]`), a body shape (a file with `[thigh]`, like
//! `designs/occupants/reference-surface.toml`), or a strip occupant, whose
//! section then lies under the tuberosities of the reference shape.

use super::common::opt_cell;
use super::output::{Console, OutputTarget};
use super::simulate::{hb_summary, Args, Config, NonlinearMethod};
use anyhow::Context;
use cushion::contact::harmonic_balance::{hb_curve, HbCurve, HbOptions, HbStatus, StabilityMode};
use cushion::contact::linear::frequency_grid;
use cushion::contact::nonlinear::{nonlinear_sweep, HarmonicOptions, NonlinearSweep};
use cushion::contact::resonance::ResonanceMeasure;
use cushion::io::{defaults, occupant_file, population_file, read_text, surface_file};
use cushion::materials::MaterialLibrary;
use cushion::population_eval::surface::{evaluate_surface_population, SurfacePopulationEvaluation};
use cushion::report::hb_plots::hb_curve_svg;
use cushion::report::population_export::surface_population_csv;
use cushion::report::population_plots::population_svg;
use cushion::report::pressure_map::{
    cell_rows, cell_rows_csv, dynamic_map_svg, map_csv, static_map_svg, surface_json,
    DEFAULT_SCALE_MMHG,
};
use cushion::surface::simulate::{run_surface, SurfaceRun};
use cushion::surface::{OccupantSurface, SurfaceDesign, SurfaceGrid, SurfaceShape};
use serde::Serialize;
use std::path::Path;

/// Whether `arg` names a surface design: a reference surface design name,
/// or a readable TOML file with a `[grid]` table.
pub fn is_surface_design(arg: &str) -> bool {
    if defaults::reference_surface_design(arg).is_some() {
        return true;
    }
    let p = Path::new(arg);
    p.is_file()
        && std::fs::read_to_string(p)
            .map(|t| surface_file::is_surface_file(&t))
            .unwrap_or(false)
}

/// The surface design of `arg` (a file or a reference surface design name).
pub fn surface_design(arg: &str, lib: &MaterialLibrary) -> anyhow::Result<SurfaceDesign> {
    if let Some(d) = defaults::reference_surface_design(arg) {
        return Ok(d);
    }
    Ok(surface_file::load_surface_design(
        Path::new(arg),
        &defaults::reference_design,
        lib,
    )?)
}

/// What `--occupant` gives: a body shape (sampled on any grid), or an
/// occupant surface given cell by cell.
enum OccupantArg {
    Shape(SurfaceShape),
    Cells(OccupantSurface),
}

/// The body shape or cell-by-cell surface of `--occupant` (see the module docs).
fn occupant_arg(file: Option<&Path>) -> anyhow::Result<OccupantArg> {
    Ok(match file {
        None => OccupantArg::Shape(defaults::reference_surface_shape().0),
        Some(p) => {
            let text = read_text(p)?;
            let name = p.display().to_string();
            let table: Option<toml::Table> = text.parse().ok();
            let has = |k: &str| table.as_ref().is_some_and(|t| t.contains_key(k));
            if has("thigh") {
                let strip = defaults::reference_occupant();
                OccupantArg::Shape(surface_file::parse_surface_shape(&text, &name, &strip)?.0)
            } else if has("grid") {
                OccupantArg::Cells(surface_file::parse_occupant_surface(
                    &text,
                    &name,
                    p.parent(),
                )?)
            } else {
                let strip = occupant_file::parse_occupant(&text, &name)?;
                OccupantArg::Shape(defaults::surface_shape_over(&strip).0)
            }
        }
    })
}

/// The occupant surface for a design on `grid`, from `--occupant` (see the module docs).
pub fn occupant_surface(file: Option<&Path>, grid: SurfaceGrid) -> anyhow::Result<OccupantSurface> {
    match occupant_arg(file)? {
        OccupantArg::Cells(s) => Ok(s),
        OccupantArg::Shape(shape) => shape
            .on(grid)
            .map_err(|e| anyhow::anyhow!("occupant surface '{}': {e}", shape.name)),
    }
}

/// The body shape of `--occupant` that a population's members are scaled
/// from; an occupant surface given cell by cell cannot be scaled.
pub fn occupant_shape(file: Option<&Path>) -> anyhow::Result<SurfaceShape> {
    match occupant_arg(file)? {
        OccupantArg::Shape(s) => Ok(s),
        OccupantArg::Cells(_) => anyhow::bail!(
            "--occupant {}: an occupant surface given cell by cell cannot be scaled to the members of --population; give a body shape (a file with [thigh]) or a strip occupant",
            file.map_or(String::new(), |p| p.display().to_string())
        ),
    }
}

/// The JSON of one surface run with its nonlinear sweep or curve.
#[derive(Serialize)]
struct RunJson {
    #[serde(flatten)]
    run: cushion::report::pressure_map::SurfaceJson,
    nonlinear: Option<NonlinearJson>,
    harmonic_balance: Option<HbJson>,
}

/// The harmonic-balance curve's summary on a surface: per point the largest
/// cell's values, and per cell the first harmonic at the located maximum.
#[derive(Serialize)]
struct HbJson {
    amplitude_ms2: f64,
    harmonics: usize,
    samples: usize,
    harmonic_check: cushion::contact::harmonic_balance::HarmonicCheck,
    status: HbStatus,
    stability: &'static str,
    frequencies_hz: Vec<f64>,
    max_cell_first_harmonic_n: Vec<f64>,
    max_cell_force_n: Vec<f64>,
    tissue_max_compression_ratio: Vec<f64>,
    turning_points: Vec<cushion::contact::harmonic_balance::TurningPoint>,
    hysteresis_band_hz: Option<[f64; 2]>,
    resonance_hz: Option<f64>,
    resonance_band_edge: Option<cushion::contact::resonance::BandEdge>,
    peak_first_harmonic_n: Option<f64>,
    /// Per covered cell (row and column from 1) at the located maximum.
    resonance_cells: Vec<HbCellJson>,
}

#[derive(Serialize)]
struct HbCellJson {
    row: usize,
    column: usize,
    first_harmonic_n: f64,
}

fn hb_json(run: &SurfaceRun, c: &HbCurve) -> HbJson {
    let grid = &run.surface.grid;
    let resonance_cells = c
        .resonance
        .as_ref()
        .map(|r| {
            r.column_first_harmonic_n
                .iter()
                .enumerate()
                .map(|(i, &v)| {
                    let (row, column) = grid.row_column(run.surface.cell_of_column[i]);
                    HbCellJson {
                        row: row + 1,
                        column: column + 1,
                        first_harmonic_n: v,
                    }
                })
                .collect()
        })
        .unwrap_or_default();
    HbJson {
        amplitude_ms2: c.amplitude_ms2,
        harmonics: c.harmonics,
        samples: c.samples,
        harmonic_check: c.harmonic_check.clone(),
        status: c.status.clone(),
        stability: "not_computed",
        frequencies_hz: c.points.iter().map(|p| p.f_hz).collect(),
        max_cell_first_harmonic_n: c.points.iter().map(|p| p.peak_first_harmonic_n).collect(),
        max_cell_force_n: c
            .points
            .iter()
            .map(|p| p.column_max_n.iter().cloned().fold(0.0, f64::max))
            .collect(),
        tissue_max_compression_ratio: c
            .points
            .iter()
            .map(|p| p.tissue_max_compression_ratio)
            .collect(),
        turning_points: c.turning_points.clone(),
        hysteresis_band_hz: c.hysteresis_band_hz,
        resonance_hz: c.resonance.as_ref().map(|r| r.f_hz),
        resonance_band_edge: c.resonance.as_ref().and_then(|r| r.band_edge),
        peak_first_harmonic_n: c.resonance.as_ref().map(|r| r.peak_first_harmonic_n),
        resonance_cells,
    }
}

/// The nonlinear sweep's summary (per-cell tables stay out: hundreds of cells × frequencies).
#[derive(Serialize)]
struct NonlinearJson {
    amplitude_ms2: f64,
    resonance_hz: Option<f64>,
    peak_frequency_hz: f64,
    peak_first_harmonic_n: f64,
    frequencies_hz: Vec<f64>,
    max_cell_first_harmonic_n: Vec<f64>,
    max_cell_force_n: Vec<f64>,
    /// `mirror · |Σ_k F̂_k,1|` per frequency, the whole seat \[N\].
    seat_first_harmonic_n: Vec<f64>,
    /// The frequency of its largest value; `None` at the first or last frequency.
    seat_resonance_hz: Option<f64>,
    seat_peak_frequency_hz: f64,
    seat_peak_first_harmonic_n: f64,
}

/// The seat's nonlinear response: `mirror · |Σ_k F̂_k,1|` per frequency of
/// the sweep \[N\], and the index of its first largest value.
fn seat_response(s: &NonlinearSweep, mirror: f64) -> (Vec<f64>, usize) {
    let m = ResonanceMeasure::TotalForce { mirror };
    let v: Vec<f64> = s.points.iter().map(|p| m.of_harmonic(p)).collect();
    (v, m.first_peak(&s.points).0)
}

fn nonlinear_json(s: &NonlinearSweep, a: f64, mirror: f64) -> NonlinearJson {
    let (seat, k) = seat_response(s, mirror);
    let mx = |rows: &[Vec<f64>]| {
        rows.iter()
            .map(|r| r.iter().cloned().fold(0.0, f64::max))
            .collect()
    };
    NonlinearJson {
        amplitude_ms2: a,
        resonance_hz: s.resonance_hz,
        peak_frequency_hz: s.peak_frequency_hz,
        peak_first_harmonic_n: s.peak_first_harmonic_n,
        frequencies_hz: s.frequencies_hz.clone(),
        max_cell_first_harmonic_n: mx(&s.column_first_harmonic_n),
        max_cell_force_n: mx(&s.column_max_n),
        seat_resonance_hz: (k > 0 && k + 1 < seat.len()).then(|| s.frequencies_hz[k]),
        seat_peak_frequency_hz: s.frequencies_hz[k],
        seat_peak_first_harmonic_n: seat[k],
        seat_first_harmonic_n: seat,
    }
}

fn summary(run: &SurfaceRun, nl: Option<&NonlinearSweep>) -> String {
    let g = &run.surface.grid;
    let mut s = format!(
        "{} on {} ({} × {} cells of {} × {} mm, {} seat, {} covered):\n  sink {:.2} mm, strip band through the tuberosities carries {:.1} % of the load\n",
        run.design.design.name,
        run.surface.occupant.name,
        g.columns,
        g.rows,
        g.lateral_pitch_m * 1e3,
        g.fore_aft_pitch_m * 1e3,
        g.symmetry.as_str(),
        run.system.n_columns(),
        run.report.sink_mm,
        100.0 * run.strip_band_share,
    );
    match &run.measures {
        Some(m) => {
            s += &super::common::map_measure_lines(
                m,
                &format!(
                    "centre of pressure {:.1} mm from the back, thighs carry {:.1} %",
                    m.cop_fore_aft_mm,
                    100.0 * m.thigh_load_share
                ),
            );
        }
        None => s += "  no cell reaches 5 mmHg: no map measures\n",
    }
    if let Some(l) = &run.linear {
        s += &format!(
            "  seat resonance (total contact force) {}, largest cell amplitude at {:.2} Hz\n",
            l.seat_resonance
                .f_hz()
                .map_or("outside the band".to_string(), |f| format!("{f:.2} Hz")),
            l.sweep.peak_frequency_hz
        );
    }
    if let Some(n) = nl {
        let (seat, k) = seat_response(n, g.symmetry.mirror_factor());
        let inside = k > 0 && k + 1 < seat.len();
        s += &format!(
            "  nonlinear seat resonance (total contact force) {}, its first harmonic {:.3} N; largest cell first harmonic {:.3} N at {:.2} Hz\n",
            if inside {
                format!("{:.2} Hz", n.frequencies_hz[k])
            } else {
                "outside the band".to_string()
            },
            seat[k],
            n.peak_first_harmonic_n,
            n.peak_frequency_hz
        );
    }
    if !run.report.flags.is_clear() {
        s += &format!("  flags: {}\n", run.report.flags.labels().join(", "));
    }
    s
}

/// Runs `cushion simulate` on surface designs.
/// What both forms of the command start from: the options, the console,
/// the plot folder, the library and every design named, each a surface
/// design (loaded before any work).
struct Prepared<'a> {
    cfg: Config,
    console: Console,
    plot_dir: Option<&'a Path>,
    lib: MaterialLibrary,
    designs: Vec<(&'a String, SurfaceDesign)>,
}

fn prepare(args: &Args) -> anyhow::Result<Prepared<'_>> {
    let cfg = Config::from_args(args)?;
    let console = Console::new(&[
        ("--json", args.json.as_ref()),
        ("--csv", args.csv.as_ref()),
        ("--plot", args.plot.as_ref()),
    ])?;
    let plot_dir = args
        .plot
        .as_ref()
        .map(|p: &OutputTarget| p.dir("--plot"))
        .transpose()?;
    let lib = super::common::library(args.materials.as_ref())?;
    let mut designs = Vec::with_capacity(args.designs.len());
    for arg in &args.designs {
        if !is_surface_design(arg) {
            anyhow::bail!("{arg}: a strip design cannot be simulated together with surface designs; run them separately");
        }
        designs.push((arg, surface_design(arg, &lib)?));
    }
    Ok(Prepared {
        cfg,
        console,
        plot_dir,
        lib,
        designs,
    })
}

pub fn run(args: &Args) -> anyhow::Result<()> {
    if let Some(p) = &args.population {
        return run_population(args, p);
    }
    let Prepared {
        cfg,
        console,
        plot_dir,
        lib,
        designs,
    } = prepare(args)?;
    let band = cfg.modes.linear.then(|| cfg.band());
    let mut runs = Vec::new();
    for (arg, d) in &designs {
        let surf = occupant_surface(args.occupant.as_deref(), d.grid)
            .with_context(|| format!("{arg}: design '{}'", d.design.name))?;
        let run = run_surface(&surf, d, &lib, cfg.densification_strain, band)
            .with_context(|| format!("{arg}: design '{}'", d.design.name))?;
        let hb = cfg.modes.nonlinear && cfg.nonlinear_method == NonlinearMethod::Hb;
        let curve = if hb {
            eprintln!(
                "{}: harmonic-balance curve over {}–{} Hz on {} cells at a = {} m/s² (stability not computed on surfaces)…",
                d.design.name,
                cfg.f_min_hz,
                cfg.f_max_hz,
                run.system.n_columns(),
                cfg.amplitude_ms2
            );
            let opts = HbOptions {
                amplitude_ms2: cfg.amplitude_ms2,
                stability: StabilityMode::Off,
                ..HbOptions::default()
            };
            Some(
                hb_curve(&run.system, &run.statics, cfg.f_min_hz, cfg.f_max_hz, &opts)
                    .with_context(|| {
                        format!("{arg}: design '{}': harmonic-balance curve", d.design.name)
                    })?,
            )
        } else {
            None
        };
        let nl = if cfg.modes.nonlinear && !hb {
            let freqs = frequency_grid(cfg.f_min_hz, cfg.f_max_hz, cfg.f_step_hz);
            eprintln!(
                "{}: nonlinear sweep over {} frequencies on {} cells at a = {} m/s²…",
                d.design.name,
                freqs.len(),
                run.system.n_columns(),
                cfg.amplitude_ms2
            );
            let opts = HarmonicOptions {
                amplitude_ms2: cfg.amplitude_ms2,
                ..HarmonicOptions::default()
            };
            Some(
                nonlinear_sweep(&run.system, &run.statics, &freqs, &opts).with_context(|| {
                    format!("{arg}: design '{}': nonlinear sweep", d.design.name)
                })?,
            )
        } else {
            None
        };
        runs.push((run, nl, curve));
    }
    let reports: Vec<RunJson> = runs
        .iter()
        .map(|(r, nl, c)| RunJson {
            run: surface_json(r),
            nonlinear: nl.as_ref().map(|n| {
                nonlinear_json(
                    n,
                    cfg.amplitude_ms2,
                    r.surface.grid.symmetry.mirror_factor(),
                )
            }),
            harmonic_balance: c.as_ref().map(|c| hb_json(r, c)),
        })
        .collect();
    for r in &reports {
        cushion::report::finite::check_finite(r).context("the surface report")?;
    }
    let rows: Vec<_> = runs.iter().flat_map(|(r, _, _)| cell_rows(r)).collect();
    let csv_text = cell_rows_csv(&rows).context("cannot format the per-cell CSV table")?;
    let text: String = runs
        .iter()
        .map(|(r, nl, c)| summary(r, nl.as_ref()) + &c.as_ref().map(hb_summary).unwrap_or_default())
        .collect();
    console.print(&text)?;
    super::output::write_json_csv(args.json.as_ref(), &reports, args.csv.as_ref(), &csv_text)?;
    if let Some(dir) = plot_dir {
        let mut n = 0;
        let curves: Vec<(&str, &HbCurve)> = runs
            .iter()
            .filter_map(|(r, _, c)| c.as_ref().map(|c| (r.design.design.name.as_str(), c)))
            .collect();
        if !curves.is_empty() {
            let title = format!(
                "Harmonic balance on the whole seat at a = {} m/s² (largest cell; stability not computed)",
                cfg.amplitude_ms2
            );
            super::output::write_file(&dir.join("hb-curve.svg"), &hb_curve_svg(&title, &curves)?)?;
            n += 1;
        }
        for (r, _, _) in &runs {
            let name = &r.design.design.name;
            let svg = static_map_svg(r, DEFAULT_SCALE_MMHG)?;
            super::output::write_file(&dir.join(format!("pressure-map-{name}.svg")), &svg)?;
            let csv = map_csv(&r.map);
            cushion::report::finite::check_csv(&csv).context("the pressure-map grid")?;
            super::output::write_file(&dir.join(format!("pressure-map-{name}.csv")), &csv)?;
            n += 2;
            if let Some(svg) = dynamic_map_svg(r) {
                super::output::write_file(&dir.join(format!("dynamic-map-{name}.svg")), &svg?)?;
                n += 1;
            }
        }
        eprintln!("wrote {n} files into {}", dir.display());
    }
    Ok(())
}

/// The console table of one surface design over a population.
fn population_summary(e: &SurfacePopulationEvaluation) -> String {
    let mut s = format!(
        "surface design {} over population '{}' ({} members, scaled from '{}'):\n",
        e.design,
        e.population,
        e.members.len(),
        e.shape
    );
    s += &format!(
        "  {:<20} {:>8} {:>7} {:>7} {:>6} {:>8} {:>7} {:>10} {:>8} {:>13}  flags\n",
        "member",
        "mass_kg",
        "hip_mm",
        "bpl_mm",
        "cells",
        "sink_mm",
        "pmr",
        "peak_mmHg",
        "load_n",
        "resonance_hz"
    );
    for m in &e.members {
        s += &format!(
            "  {:<20} {:>8.1} {:>7.0} {:>7} {:>6} {:>8.2} {:>7.3} {:>10.1} {:>8.1} {:>13}  {}\n",
            m.label,
            m.body_mass_kg,
            m.hip_breadth_mm,
            opt_cell(m.buttock_popliteal_length_mm, 0),
            m.covered_cells,
            m.sink_mm,
            m.pmr,
            m.peak_pressure_mmhg,
            m.load_n,
            opt_cell(m.resonance_hz, 2),
            if m.flags.is_empty() {
                "-".to_string()
            } else {
                m.flags.len().to_string() + " raised"
            }
        );
    }
    s += &super::common::worst_case_lines(&e.worst, "seat resonance");
    s
}

/// `cushion simulate SURFACE_DESIGN... --population FILE|percentiles`: each
/// member's occupant surface (the body shape of `--occupant` scaled to
/// them) on each design, per-member results, the worst case, JSON/CSV and
/// `population.svg`.
fn run_population(args: &Args, path: &Path) -> anyhow::Result<()> {
    let p = prepare(args)?;
    let (cfg, lib) = (&p.cfg, &p.lib);
    let shape = occupant_shape(args.occupant.as_deref())?;
    let pop = population_file::load_population_or_percentiles(path, &shape.strip)?;
    let band = cfg.band();
    let mut evals = Vec::with_capacity(p.designs.len());
    for (arg, d) in &p.designs {
        let e = evaluate_surface_population(&pop, &shape, d, lib, band, cfg.densification_strain)
            .with_context(|| {
            format!(
                "{arg}: design '{}' over the population {}",
                d.design.name,
                path.display()
            )
        })?;
        cushion::report::finite::check_finite(&e)
            .with_context(|| format!("design '{}' over the population", d.design.name))?;
        evals.push(e);
    }
    let csv_text =
        surface_population_csv(&evals).context("cannot format the per-member CSV table")?;
    let summary: String = evals.iter().map(population_summary).collect();
    p.console.print(&summary)?;
    super::output::write_json_csv(args.json.as_ref(), &evals, args.csv.as_ref(), &csv_text)?;
    if let Some(dir) = p.plot_dir {
        let strip: Vec<_> = evals.iter().map(|e| e.as_strip()).collect();
        super::output::write_svgs_noted(dir, [population_svg(&strip)?])?;
    }
    Ok(())
}
