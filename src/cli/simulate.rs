//! `cushion simulate DESIGN... [--occupant FILE] [--materials DIR] [--static]
//! [--linear] [--nonlinear] [--nonlinear-method time|hb] [--amplitude A]
//! [--f-min F --f-max F --f-step F]
//! [--densification E] [--json FILE] [--csv FILE] [--plot DIR]`
//!
//! Runs the contact model (docs/model.md §2.3–2.4) for one or several designs
//! (files or reference design names): the static equilibrium, the
//! linearised frequency response and the nonlinear harmonic sweep. With no
//! mode flag it runs static + linear. The raw [`Args`] are validated into a
//! [`Config`] first; then every design is solved and reported.
//!
//! A resonance found at an end of the swept band is not a resonance (the
//! response still rises beyond the band): it is reported as `null` with
//! `resonance_outside_band: true` in the JSON and a warning on standard error.

use super::common::{
    check_range, design, library, limits, load_population_for, occupant, opt_cell,
};
use super::output::{Console, OutputTarget};
use anyhow::Context;
use cushion::contact::harmonic_balance::{hb_curve, HbCurve, HbOptions, HbStatus, StabilitySource};
use cushion::contact::linear::frequency_grid;
use cushion::contact::nonlinear::{nonlinear_sweep, HarmonicOptions, NonlinearSweep};
use cushion::contact::statics::{solve_static, DEFAULT_DENSIFICATION_STRAIN};
use cushion::contact::{ContactSystem, LinearModel, LinearSweep, StaticReport, StaticSolution};
use cushion::cushion::Design;
use cushion::occupant::Occupant;
use cushion::population_eval::contact::{evaluate_population, Band, PopulationEvaluation};
use cushion::report::contact_json::{column_rows, hb_rows, rows_to_csv, HbRow, SimulationJson};
use cushion::report::hb_plots::hb_curve_svg;
use cushion::report::population_export::population_csv;
use cushion::report::population_plots::population_svg;
use cushion::report::simulation_plots::{simulation_plots, SimulatedDesign};
use cushion::report::svg::NamedSvg;
use std::path::{Path, PathBuf};

/// Raw arguments of `cushion simulate`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Design files (`designs/*.toml`) or reference design names (`stiff`, `shaped-3mat`, …).
    /// Several designs share the plots (e.g. `stiff flat-3mat shaped-3mat`). Surface designs
    /// (a `[grid]` table, `designs/surface/*.toml`, or `surface-shaped-3mat`, …) give whole-seat
    /// pressure maps (docs/surface.md).
    #[arg(required = true, value_name = "DESIGN")]
    pub designs: Vec<String>,
    /// Occupant file (default: the embedded reference occupant of docs/model.md §2.1).
    #[arg(long, value_name = "FILE")]
    pub occupant: Option<PathBuf>,
    /// Directory of material files (default: the embedded library).
    #[arg(long, value_name = "DIR")]
    pub materials: Option<PathBuf>,
    /// Report the static equilibrium.
    #[arg(long = "static")]
    pub static_mode: bool,
    /// Report the linearised frequency response.
    #[arg(long)]
    pub linear: bool,
    /// Run and report the nonlinear harmonic sweep.
    #[arg(long)]
    pub nonlinear: bool,
    /// Method of the nonlinear response: `time` integrates from rest at every frequency of the grid; `hb` follows the curve over --f-min..--f-max by harmonic balance with continuation (its own steps; turning points and stability, docs/harmonic-balance.md).
    #[arg(long, value_enum, default_value_t = NonlinearMethod::Time, value_name = "METHOD", hide_possible_values = true)]
    pub nonlinear_method: NonlinearMethod,
    /// Seat acceleration amplitude `a` of the nonlinear sweep, in m/s².
    #[arg(
        long,
        default_value_t = 1.0,
        value_name = "M/S2",
        allow_negative_numbers = true
    )]
    pub amplitude: f64,
    /// Frequency grid `--f-min`, `--f-max`, `--f-step`, in Hz.
    #[command(flatten)]
    pub freq: super::common::FrequencyArgs,
    /// Foam strain above which a column is flagged as densified.
    #[arg(long, default_value_t = DEFAULT_DENSIFICATION_STRAIN, value_name = "STRAIN", allow_negative_numbers = true)]
    pub densification: f64,
    /// Write the JSON report to FILE (- for standard output).
    #[arg(long, value_name = "FILE")]
    pub json: Option<OutputTarget>,
    /// Write the per-column CSV table to FILE (- for standard output).
    #[arg(long, value_name = "FILE")]
    pub csv: Option<OutputTarget>,
    /// Write SVG plots into the directory DIR.
    #[arg(long, value_name = "DIR")]
    pub plot: Option<OutputTarget>,
    /// Population file, or `percentiles` (the shipped ANSUR II percentiles): solve every
    /// design for each member (static and linearised), with per-member results, the
    /// worst case and population.svg (docs/occupants.md); on a surface design each
    /// member's occupant surface is the body shape scaled to them (docs/surface.md §3).
    #[arg(long, value_name = "FILE", conflicts_with = "nonlinear")]
    pub population: Option<PathBuf>,
}

/// How the nonlinear response is computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum NonlinearMethod {
    /// Time integration from rest at every grid frequency (docs/model.md §2.4).
    #[default]
    Time,
    /// Harmonic balance with continuation over the band.
    Hb,
}

/// Which solutions to report.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Modes {
    /// Static equilibrium.
    pub static_eq: bool,
    /// Linearised response.
    pub linear: bool,
    /// Nonlinear sweep.
    pub nonlinear: bool,
}

/// The validated configuration of a run (SI units).
#[derive(Debug, Clone, PartialEq)]
pub struct Config {
    /// Modes to report (static + linear when none was asked).
    pub modes: Modes,
    /// Seat acceleration amplitude \[m/s²\].
    pub amplitude_ms2: f64,
    /// Sweep start \[Hz\].
    pub f_min_hz: f64,
    /// Sweep end \[Hz\].
    pub f_max_hz: f64,
    /// Sweep step \[Hz\].
    pub f_step_hz: f64,
    /// Densification strain limit for the flags.
    pub densification_strain: f64,
    /// Method of the nonlinear response.
    pub nonlinear_method: NonlinearMethod,
}

impl Config {
    /// The frequency band of the sweep and its resonance search.
    pub fn band(&self) -> Band {
        Band {
            f_min_hz: self.f_min_hz,
            f_max_hz: self.f_max_hz,
            f_step_hz: self.f_step_hz,
        }
    }

    /// Validates the raw arguments: amplitude in (0, [`limits::MAX_AMPLITUDE_MS2`]],
    /// a frequency grid of [`super::common::FrequencyArgs::grid`] (at most
    /// [`limits::MAX_NONLINEAR_FREQUENCIES`] for a nonlinear sweep) and a
    /// densification limit in (0, 1).
    pub fn from_args(a: &Args) -> anyhow::Result<Config> {
        let amplitude_ms2 = check_range(
            "--amplitude",
            a.amplitude,
            0.0,
            limits::MAX_AMPLITUDE_MS2,
            false,
            "m/s²",
        )?;
        let grid = a.freq.grid()?;
        let (f_min_hz, f_max_hz, f_step_hz) = (a.freq.f_min, a.freq.f_max, a.freq.f_step);
        if !(a.densification > 0.0 && a.densification < 1.0) {
            anyhow::bail!(
                "--densification: {} is out of range: it must lie strictly between 0 and 1",
                a.densification
            );
        }
        let any = a.static_mode || a.linear || a.nonlinear;
        let modes = if any {
            Modes {
                static_eq: a.static_mode,
                linear: a.linear,
                nonlinear: a.nonlinear,
            }
        } else {
            Modes {
                static_eq: true,
                linear: true,
                nonlinear: false,
            }
        };
        if a.nonlinear_method == NonlinearMethod::Hb && !a.nonlinear {
            anyhow::bail!("--nonlinear-method hb needs --nonlinear (it chooses how the nonlinear response is computed)");
        }
        let time_grid = a.nonlinear_method == NonlinearMethod::Time;
        if modes.nonlinear && time_grid && grid.len > limits::MAX_NONLINEAR_FREQUENCIES {
            anyhow::bail!(
                "--f-step: the nonlinear sweep over {f_min_hz}–{f_max_hz} Hz by {f_step_hz} Hz has {} frequencies, more than the {} allowed (each is a time integration); use a larger step",
                grid.len,
                limits::MAX_NONLINEAR_FREQUENCIES
            );
        }
        Ok(Config {
            modes,
            amplitude_ms2,
            f_min_hz,
            f_max_hz,
            f_step_hz,
            densification_strain: a.densification,
            nonlinear_method: a.nonlinear_method,
        })
    }
}

/// Whether a resonance `f_hz` found on a sweep over `frequencies_hz` lies at
/// an end of the band (within half the finest resolution of the search,
/// [`cushion::contact::linear::RESONANCE_RESOLUTION_HZ`]): the response still
/// rises beyond the band there, so the true resonance is outside it.
pub fn at_band_edge(f_hz: f64, frequencies_hz: &[f64]) -> bool {
    let tol = 0.5 * cushion::contact::linear::RESONANCE_RESOLUTION_HZ;
    match (frequencies_hz.first(), frequencies_hz.last()) {
        (Some(&lo), Some(&hi)) if frequencies_hz.len() > 1 => {
            (f_hz - lo).abs() <= tol || (f_hz - hi).abs() <= tol
        }
        _ => true,
    }
}

/// Which resonances of a run lie at the band edge: `(linear, nonlinear)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct EdgeFlags {
    /// The linearised resonance is at the band edge.
    pub linear: bool,
    /// The nonlinear resonance is at the band edge.
    pub nonlinear: bool,
}

/// Sets `resonance_hz` to `null` and adds `resonance_outside_band` in the
/// `section` object of a report.
fn mark_resonance(v: &mut serde_json::Value, section: &str, outside: bool) {
    if let Some(obj) = v.get_mut(section).and_then(|s| s.as_object_mut()) {
        if outside {
            obj.insert("resonance_hz".into(), serde_json::Value::Null);
        }
        obj.insert(
            "resonance_outside_band".into(),
            serde_json::Value::Bool(outside),
        );
    }
}

/// The band of a sweep as text, `5–10 Hz`.
fn band(f: &[f64]) -> String {
    match (f.first(), f.last()) {
        (Some(a), Some(b)) => format!("{a}–{b} Hz"),
        _ => "(empty band)".into(),
    }
}

/// The resonance of a sweep over the frequencies `f` \[Hz\] as the summary
/// prints it: `PEAK Hz`, or `outside the band A–B Hz` when the largest
/// response lies at an edge of the band.
fn resonance(at_edge: bool, f: &[f64], peak_hz: f64) -> String {
    if at_edge {
        format!("outside the band {}", band(f))
    } else {
        format!("{peak_hz:.2} Hz")
    }
}

/// Everything computed for one design.
#[derive(Debug, Clone)]
pub struct DesignRun {
    /// The design as loaded (file or reference name).
    pub design: Design,
    /// Its assembled contact system.
    pub system: ContactSystem,
    /// Static solution (always computed: the other modes start from it).
    pub statics: StaticSolution,
    /// Static report.
    pub report: StaticReport,
    /// Linearised sweep, when asked for.
    pub linear: Option<LinearSweep>,
    /// Nonlinear sweep, when asked for with the time method.
    pub nonlinear: Option<NonlinearSweep>,
    /// Nonlinear curve, when asked for with the harmonic-balance method.
    pub harmonic_balance: Option<HbCurve>,
}

/// Solves one design under `cfg`; `source` names it in errors.
pub fn run_design(
    occ: &Occupant,
    d: Design,
    lib: &cushion::materials::MaterialLibrary,
    cfg: &Config,
    source: &str,
) -> anyhow::Result<DesignRun> {
    let system = ContactSystem::new(occ, &d, lib)
        .with_context(|| format!("{source}: design '{}'", d.name))?;
    let statics =
        solve_static(&system).with_context(|| format!("{source}: design '{}'", d.name))?;
    let report = statics.report(&system, cfg.densification_strain);
    let linear = cfg
        .modes
        .linear
        .then(|| {
            LinearModel::new(&system, &statics).sweep(cfg.f_min_hz, cfg.f_max_hz, cfg.f_step_hz)
        })
        .transpose()
        .with_context(|| format!("{source}: design '{}': linearised sweep", d.name))?;
    let hb = cfg.modes.nonlinear && cfg.nonlinear_method == NonlinearMethod::Hb;
    let harmonic_balance = if hb {
        eprintln!(
            "{}: harmonic-balance curve over {}–{} Hz at a = {} m/s²…",
            d.name, cfg.f_min_hz, cfg.f_max_hz, cfg.amplitude_ms2
        );
        let opts = HbOptions {
            amplitude_ms2: cfg.amplitude_ms2,
            ..HbOptions::default()
        };
        Some(
            hb_curve(&system, &statics, cfg.f_min_hz, cfg.f_max_hz, &opts).with_context(|| {
                format!("{source}: design '{}': harmonic-balance curve", d.name)
            })?,
        )
    } else {
        None
    };
    let nonlinear = if cfg.modes.nonlinear && !hb {
        let freqs = frequency_grid(cfg.f_min_hz, cfg.f_max_hz, cfg.f_step_hz);
        eprintln!(
            "{}: nonlinear sweep over {} frequencies at a = {} m/s²…",
            d.name,
            freqs.len(),
            cfg.amplitude_ms2
        );
        let opts = HarmonicOptions {
            amplitude_ms2: cfg.amplitude_ms2,
            ..HarmonicOptions::default()
        };
        Some(
            nonlinear_sweep(&system, &statics, &freqs, &opts)
                .with_context(|| format!("{source}: design '{}': nonlinear sweep", d.name))?,
        )
    } else {
        None
    };
    Ok(DesignRun {
        design: d,
        system,
        statics,
        report,
        linear,
        nonlinear,
        harmonic_balance,
    })
}

impl DesignRun {
    /// The results the plots and the HTML report draw.
    pub fn view(&self) -> SimulatedDesign<'_> {
        SimulatedDesign {
            design: &self.design,
            statics: &self.report,
            linear: self.linear.as_ref(),
            nonlinear: self.nonlinear.as_ref(),
        }
    }

    /// The JSON report of this run (only the sections `modes` asks for).
    pub fn to_json(&self, modes: Modes) -> SimulationJson {
        SimulationJson::of(
            &self.design.name,
            &self.system,
            modes.static_eq.then_some(&self.report),
            self.linear.as_ref(),
            self.nonlinear.as_ref(),
            self.harmonic_balance.as_ref(),
        )
    }

    /// Which resonances of this run lie at the band edge.
    pub fn edges(&self) -> EdgeFlags {
        EdgeFlags {
            linear: self
                .linear
                .as_ref()
                .is_some_and(|l| at_band_edge(l.peak_frequency_hz, &l.frequencies_hz)),
            nonlinear: self
                .nonlinear
                .as_ref()
                .is_some_and(|n| at_band_edge(n.peak_frequency_hz, &n.frequencies_hz)),
        }
    }

    /// The JSON report as written: [`DesignRun::to_json`] after the
    /// finite-number guard, with `resonance_hz: null` and
    /// `resonance_outside_band: true` for a resonance at the band edge.
    pub fn export(&self, modes: Modes) -> anyhow::Result<serde_json::Value> {
        let j = self.to_json(modes);
        cushion::report::finite::check_finite(&j)
            .with_context(|| format!("design '{}'", self.design.name))?;
        let mut v = serde_json::to_value(&j)?;
        let e = self.edges();
        mark_resonance(&mut v, "linear", e.linear);
        mark_resonance(&mut v, "nonlinear", e.nonlinear);
        Ok(v)
    }

    /// Warnings for resonances at the band edge.
    pub fn warnings(&self) -> Vec<String> {
        let e = self.edges();
        let mut w = Vec::new();
        let name = &self.design.name;
        if let (true, Some(l)) = (e.linear, &self.linear) {
            w.push(format!(
                "warning: {name}: the linearised contact resonance lies outside the swept band {} (the response is largest at the {} Hz edge); widen --f-min/--f-max",
                band(&l.frequencies_hz),
                l.peak_frequency_hz
            ));
        }
        if let Some(r) = self
            .harmonic_balance
            .as_ref()
            .and_then(|c| c.resonance.as_ref())
            .filter(|r| r.band_edge.is_some())
        {
            w.push(format!(
                "warning: {name}: the harmonic-balance curve is largest at the {:.2} Hz edge of the band: the resonance lies outside it; widen --f-min/--f-max",
                r.f_hz
            ));
        }
        if let Some(HbStatus::Stopped { f_hz, reason }) =
            self.harmonic_balance.as_ref().map(|c| &c.status)
        {
            w.push(format!(
                "warning: {name}: the harmonic-balance continuation stopped at {f_hz:.3} Hz: {reason}"
            ));
        }
        if let (true, Some(n)) = (e.nonlinear, &self.nonlinear) {
            w.push(format!(
                "warning: {name}: no nonlinear resonance inside the swept band {}: the response is largest at the {} Hz edge, so the resonance lies outside the band or within one step of its edge; widen --f-min/--f-max or use a finer --f-step",
                band(&n.frequencies_hz),
                n.peak_frequency_hz
            ));
        }
        w
    }

    /// A few lines for the terminal.
    pub fn summary(&self, modes: Modes) -> String {
        let r = &self.report;
        let mut s = self.design.name.clone();
        if !self.design.description.is_empty() {
            s.push_str(&format!(" — {}", self.design.description));
        }
        s.push('\n');
        if modes.static_eq {
            let strain =
                |v: Option<f64>| v.map(|e| format!("{e:.3}")).unwrap_or_else(|| "-".into());
            s.push_str(&format!(
                "  static: sink {:.2} mm, peak {:.2} N ({:.1} kPa, {:.0} mmHg), PMR {:.3}, CV {:.3}, {} columns in contact, max strain upper {} lower {}\n",
                r.sink_mm,
                r.peak_n,
                r.peak_n / self.system.strip_area_m2() / 1e3,
                r.peak_n / self.system.strip_area_m2() / cushion::contact::statics::PA_PER_MMHG,
                r.pmr,
                r.cv,
                r.contact_columns,
                strain(r.max_strain_upper),
                strain(r.max_strain_lower)
            ));
            let f: Vec<String> = r
                .column_forces_n
                .iter()
                .map(|f| format!("{f:.2}"))
                .collect();
            s.push_str(&format!("  column forces [N]: {}\n", f.join(" ")));
            let flags = r.flags.labels();
            s.push_str(&format!(
                "  flags: {}\n",
                if flags.is_empty() {
                    "none".to_string()
                } else {
                    flags.join(", ")
                }
            ));
        }
        let edges = self.edges();
        if let Some(l) = &self.linear {
            let res = resonance(edges.linear, &l.frequencies_hz, l.peak_frequency_hz);
            s.push_str(&format!(
                "  linear: contact resonance {res}, peak column amplitude {:.2} N per m/s²\n",
                l.peak_amplitude_n_per_ms2
            ));
        }
        if let Some(n) = &self.nonlinear {
            let unsteady = n.points.iter().filter(|p| !p.steady).count();
            let bottom = n.points.iter().filter(|p| p.tissue_bottoming_out).count();
            let res = resonance(edges.nonlinear, &n.frequencies_hz, n.peak_frequency_hz);
            s.push_str(&format!(
                "  nonlinear: resonance {res}, peak first-harmonic force {:.2} N ({} of {} frequencies not steady, tissue bottoming out at {})\n",
                n.peak_first_harmonic_n,
                unsteady,
                n.points.len(),
                bottom
            ));
        }
        if let Some(c) = &self.harmonic_balance {
            s.push_str(&hb_summary(c));
        }
        s
    }
}

/// The terminal lines of a harmonic-balance curve.
pub fn hb_summary(c: &HbCurve) -> String {
    let unstable = c.points.iter().filter(|p| !p.stable).count();
    let computed = c
        .points
        .iter()
        .any(|p| p.stability_source != StabilitySource::NotComputed);
    let mut s = format!(
        "  harmonic balance: {} points, H = {} (change at 2H {}), {}, {}\n",
        c.points.len(),
        c.harmonics,
        c.harmonic_check
            .at_resonance
            .map(|v| format!("{v:.1e}"))
            .unwrap_or_else(|| "not measured".into()),
        if computed {
            format!("{unstable} unstable")
        } else {
            "stability not computed".to_string()
        },
        match &c.status {
            HbStatus::Complete => "complete".to_string(),
            HbStatus::Stopped { f_hz, reason } => format!("stopped at {f_hz:.3} Hz ({reason})"),
        }
    );
    if let Some(r) = &c.resonance {
        s.push_str(&format!(
            "    resonance {:.3} Hz{}, peak first-harmonic force {:.2} N ({})\n",
            r.f_hz,
            if r.band_edge.is_some() {
                " (band edge)"
            } else {
                ""
            },
            r.peak_first_harmonic_n,
            if !computed {
                "stability not computed"
            } else if r.stable {
                "stable"
            } else {
                "unstable"
            }
        ));
    }
    let stopped = matches!(c.status, HbStatus::Stopped { .. });
    if stopped {
        s.push_str(
            "    the curve is incomplete: `--nonlinear-method time` integrates every frequency in time (docs/harmonic-balance.md)\n",
        );
    }
    if c.turning_points.is_empty() && stopped {
        s.push_str("    turning points: none before it stopped\n");
    } else if c.turning_points.is_empty() {
        s.push_str("    turning points: none (no fold, no hysteresis)\n");
    } else {
        let t: Vec<String> = c
            .turning_points
            .iter()
            .map(|t| format!("{:.3} Hz", t.f_hz))
            .collect();
        s.push_str(&format!("    turning points: {}\n", t.join(", ")));
    }
    for (what, sw) in [("up", &c.up_sweep), ("down", &c.down_sweep)] {
        if let Some(p) = sw {
            s.push_str(&format!(
                "    {what}-sweep peak {:.3} Hz, {:.2} N\n",
                p.f_hz, p.peak_first_harmonic_n
            ));
        }
    }
    if let Some([lo, hi]) = c.hysteresis_band_hz {
        s.push_str(&format!("    hysteresis band {lo:.3}–{hi:.3} Hz\n"));
    }
    s
}

/// Writes the plots of `runs` into `dir` (`amplitude_ms2`: the nonlinear
/// sweep's seat amplitude, for the titles); returns the files written. The
/// drawings come from [`cushion::report::simulation_plots::simulation_plots`].
pub fn write_plots(
    dir: &Path,
    occ: &Occupant,
    runs: &[DesignRun],
    amplitude_ms2: f64,
) -> anyhow::Result<Vec<PathBuf>> {
    let views: Vec<SimulatedDesign> = runs.iter().map(DesignRun::view).collect();
    let mut out = Vec::new();
    let mut plots = simulation_plots(occ, &views, amplitude_ms2)?;
    let curves: Vec<(&str, &HbCurve)> = runs
        .iter()
        .filter_map(|r| {
            r.harmonic_balance
                .as_ref()
                .map(|c| (r.design.name.as_str(), c))
        })
        .collect();
    if !curves.is_empty() {
        let title = format!(
            "Harmonic balance at a = {amplitude_ms2} m/s² (dashed: unstable, ×: turning point)"
        );
        plots.push(NamedSvg::new(
            "hb-curve.svg",
            hb_curve_svg(&title, &curves)?,
        ));
    }
    for plot in plots {
        let p = dir.join(&plot.file_name);
        super::output::write_file(&p, &plot.svg)?;
        out.push(p);
    }
    Ok(out)
}

/// Runs `cushion simulate`.
pub fn run(args: Args) -> anyhow::Result<()> {
    if args
        .designs
        .iter()
        .any(|d| super::simulate_surface::is_surface_design(d))
    {
        return super::simulate_surface::run(&args);
    }
    if let Some(p) = &args.population {
        return run_population(&args, p);
    }
    let cfg = Config::from_args(&args)?;
    let console = Console::new(&[
        ("--json", args.json.as_ref()),
        ("--csv", args.csv.as_ref()),
        ("--plot", args.plot.as_ref()),
    ])?;
    let plot_dir = args.plot.as_ref().map(|p| p.dir("--plot")).transpose()?;
    let lib = library(args.materials.as_ref())?;
    let occ = occupant(args.occupant.as_ref())?;
    let mut runs = Vec::with_capacity(args.designs.len());
    for arg in &args.designs {
        let d = design(arg, &lib)?;
        runs.push(run_design(&occ, d, &lib, &cfg, arg)?);
    }
    // The guard runs on every report, written or not: no NaN reaches the summary either.
    let reports: Vec<serde_json::Value> = runs
        .iter()
        .map(|r| r.export(cfg.modes))
        .collect::<anyhow::Result<_>>()?;
    let rows: Vec<_> = runs
        .iter()
        .flat_map(|r| {
            column_rows(
                &occ,
                &r.system,
                &r.statics,
                &r.report,
                r.linear.as_ref(),
                r.nonlinear.as_ref(),
            )
        })
        .collect();
    let csv_text = if cfg.modes.nonlinear && cfg.nonlinear_method == NonlinearMethod::Hb {
        // Per point of every curve, per column (docs/cli.md).
        let hb: Vec<HbRow> = runs
            .iter()
            .filter_map(|r| {
                r.harmonic_balance
                    .as_ref()
                    .map(|c| hb_rows(&r.design.name, c))
            })
            .flatten()
            .collect();
        cushion::report::csv_text::rows_text(&hb).context("cannot format the CSV table")?
    } else {
        rows_to_csv(&rows).context("cannot format the CSV table")?
    };
    cushion::report::finite::check_csv(&csv_text).context("the per-column table")?;
    let summary: String = runs.iter().map(|r| r.summary(cfg.modes)).collect();
    console.print(&summary)?;
    for r in &runs {
        for w in r.warnings() {
            eprintln!("{w}");
        }
    }
    super::output::write_json_csv(args.json.as_ref(), &reports, args.csv.as_ref(), &csv_text)?;
    if let Some(dir) = plot_dir {
        let files = write_plots(dir, &occ, &runs, cfg.amplitude_ms2)?;
        eprintln!("wrote {} plots into {}", files.len(), dir.display());
    }
    Ok(())
}

// ------------------------------------------------ --population FILE

/// The console table of one design over a population.
pub fn simulate_summary(e: &PopulationEvaluation) -> String {
    let mut s = format!(
        "design {} over population '{}' ({} members):\n",
        e.design,
        e.population,
        e.members.len()
    );
    s += &format!(
        "  {:<28} {:>8} {:>7} {:>8} {:>7} {:>13} {:>14}  flags\n",
        "member", "mass_kg", "hip_mm", "sink_mm", "pmr", "resonance_hz", "peak_n_per_ms2"
    );
    for m in &e.members {
        s += &format!(
            "  {:<28} {:>8.1} {:>7.0} {:>8.2} {:>7.3} {:>13} {:>14.2}  {}\n",
            m.label,
            m.body_mass_kg,
            m.hip_breadth_mm,
            m.sink_mm,
            m.pmr,
            opt_cell(m.resonance_hz, 2),
            m.peak_dynamic_force_n_per_ms2,
            if m.flags.is_empty() {
                "-".to_string()
            } else {
                m.flags.join(",")
            }
        );
    }
    s += &super::common::worst_case_lines(&e.worst, "contact resonance");
    s
}

/// `cushion simulate DESIGN... --population FILE`: static and linearised
/// results per member, the worst case, JSON/CSV and `population.svg`.
pub fn run_population(args: &Args, path: &Path) -> anyhow::Result<()> {
    let cfg = Config::from_args(args)?;
    let console = Console::new(&[
        ("--json", args.json.as_ref()),
        ("--csv", args.csv.as_ref()),
        ("--plot", args.plot.as_ref()),
    ])?;
    let plot_dir = args.plot.as_ref().map(|p| p.dir("--plot")).transpose()?;
    let lib = library(args.materials.as_ref())?;
    let pop = load_population_for(path, args.occupant.as_ref())?;
    let band = cfg.band();
    let mut evals = Vec::with_capacity(args.designs.len());
    for arg in &args.designs {
        let d = design(arg, &lib)?;
        let e = evaluate_population(&pop, &d, &lib, band, cfg.densification_strain).with_context(
            || {
                format!(
                    "{arg}: design '{}' over the population {}",
                    d.name,
                    path.display()
                )
            },
        )?;
        cushion::report::finite::check_finite(&e)
            .with_context(|| format!("design '{}' over the population", d.name))?;
        evals.push(e);
    }
    let csv_text = population_csv(&evals).context("cannot format the per-member CSV table")?;
    let summary: String = evals.iter().map(simulate_summary).collect();
    console.print(&summary)?;
    super::output::write_json_csv(args.json.as_ref(), &evals, args.csv.as_ref(), &csv_text)?;
    if let Some(dir) = plot_dir {
        super::output::write_svgs_noted(dir, [population_svg(&evals)?])?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cli::common::parse_args;

    fn cfg(argv: &[&str]) -> anyhow::Result<Config> {
        Config::from_args(&parse_args::<Args>(argv).unwrap())
    }

    #[test]
    fn default_modes_and_validation() {
        let c = cfg(&["stiff"]).unwrap();
        assert_eq!(
            c.modes,
            Modes {
                static_eq: true,
                linear: true,
                nonlinear: false
            }
        );
        assert_eq!(
            (c.f_min_hz, c.f_max_hz, c.f_step_hz, c.amplitude_ms2),
            (0.25, 20.0, 0.25, 1.0)
        );
        let c = cfg(&["stiff", "--nonlinear"]).unwrap();
        assert_eq!(
            c.modes,
            Modes {
                static_eq: false,
                linear: false,
                nonlinear: true
            }
        );
        for bad in [
            &["stiff", "--f-step", "0"][..],
            &["stiff", "--f-max", "0.1"],
            &["stiff", "--amplitude", "nan"],
            &["stiff", "--densification", "1.2"],
        ] {
            let e = cfg(bad).unwrap_err().to_string();
            assert!(e.contains("--"), "{e}");
        }
    }

    #[test]
    fn band_edges() {
        let f = [5.0, 6.0, 7.0];
        assert!(at_band_edge(5.0, &f) && at_band_edge(7.0, &f) && at_band_edge(6.996, &f));
        assert!(!at_band_edge(5.01, &f) && !at_band_edge(6.0, &f) && !at_band_edge(6.99, &f));
        assert!(
            at_band_edge(5.0, &[5.0]),
            "a one-frequency sweep cannot locate a resonance"
        );
    }
}
