//! The `--population FILE` option of `cushion simulate` and `cushion
//! comfort`: every design is evaluated for every member of the population
//! (each an occupant scaled from the reference, `docs/occupants.md`), with
//! per-member results and the worst case in the summary, the JSON and the
//! CSV, and a plot against body mass.

use super::comfort as comfort_cli;
use super::common::{design, library, occupant};
use super::output::{Console, OutputTarget};
use super::simulate;
use crate::contact::ContactSystem;
use crate::io::population_file::load_population;
use crate::population::comfort::{evaluate_comfort, ComfortEvaluation};
use crate::population::evaluate::{evaluate_population, Band, PopulationEvaluation};
use crate::population::Population;
use crate::report::population_export::{comfort_population_csv, population_csv};
use crate::report::population_plots::{comfort_population_svg, population_svg};
use anyhow::Context;
use std::path::Path;

fn load(path: &Path, occupant_file: Option<&std::path::PathBuf>) -> anyhow::Result<Population> {
    let reference = occupant(occupant_file)?;
    Ok(load_population(path, &reference)?)
}

fn opt(v: Option<f64>, prec: usize) -> String {
    v.map_or("–".to_string(), |x| format!("{x:.prec$}"))
}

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
            opt(m.resonance_hz, 2),
            m.peak_dynamic_force_n_per_ms2,
            if m.flags.is_empty() {
                "-".to_string()
            } else {
                m.flags.join(",")
            }
        );
    }
    let w = &e.worst;
    s += &format!("  worst PMR {:.3} ({}), worst sink {:.2} mm ({}), worst peak dynamic force {:.2} N per m/s² ({})\n",
        w.pmr.value, w.pmr.label, w.sink_mm.value, w.sink_mm.label, w.peak_dynamic_force_n_per_ms2.value, w.peak_dynamic_force_n_per_ms2.label);
    if let (Some(hi), Some(lo)) = (&w.resonance_hz, &w.lowest_resonance_hz) {
        s += &format!(
            "  contact resonance {:.2} Hz ({}) to {:.2} Hz ({})\n",
            lo.value, lo.label, hi.value, hi.label
        );
    }
    if !w.resonance_outside_band.is_empty() {
        s += &format!(
            "  warning: resonance outside the swept band for {}\n",
            w.resonance_outside_band.join(", ")
        );
    }
    if !w.flagged.is_empty() {
        s += &format!("  warning: flags raised for {}\n", w.flagged.join(", "));
    }
    s
}

/// `cushion simulate DESIGN... --population FILE`: static and linearised
/// results per member, the worst case, JSON/CSV and `population.svg`.
pub fn run_simulate(args: &simulate::Args, path: &Path) -> anyhow::Result<()> {
    let cfg = simulate::Config::from_args(args)?;
    let console = Console::new(&[
        ("--json", args.json.as_ref()),
        ("--csv", args.csv.as_ref()),
        ("--plot", args.plot.as_ref()),
    ])?;
    let plot_dir = args.plot.as_ref().map(|p| p.dir("--plot")).transpose()?;
    let lib = library(args.materials.as_ref())?;
    let pop = load(path, args.occupant.as_ref())?;
    let band = Band {
        f_min_hz: cfg.f_min_hz,
        f_max_hz: cfg.f_max_hz,
        f_step_hz: cfg.f_step_hz,
    };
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
        crate::report::finite::check_finite(&e)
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

/// The console table of a comfort evaluation.
pub fn comfort_summary(e: &ComfortEvaluation) -> String {
    let mut s = format!(
        "comfort of {} over population '{}', input {} ({} members):\n",
        e.design,
        e.population,
        e.input,
        e.members.len()
    );
    s += &format!(
        "  {:<28} {:>8} {:>9} {:>14} {:>10} {:>10}\n",
        "member", "mass_kg", "seat_pct", "seat_rms_ms2", "vdv", "peak_hz"
    );
    for m in &e.members {
        s += &format!(
            "  {:<28} {:>8.1} {:>9.2} {:>14.4} {:>10} {:>10.2}\n",
            m.label,
            m.body_mass_kg,
            m.seat_percent,
            m.seat_weighted_rms_ms2,
            opt(m.vdv_ms175, 4),
            m.transmissibility_peak_hz
        );
    }
    let w = &e.worst;
    s += &format!(
        "  worst SEAT {:.2} % ({}), worst seat weighted r.m.s. {:.4} m/s² ({})\n",
        w.seat_percent.value,
        w.seat_percent.label,
        w.seat_weighted_rms_ms2.value,
        w.seat_weighted_rms_ms2.label
    );
    if let Some(v) = &w.vdv_ms175 {
        s += &format!("  worst VDV {:.4} m/s^1.75 ({})\n", v.value, v.label);
    }
    if !w.tissue_bottoming_out.is_empty() {
        s += &format!(
            "  warning: tissue bottoming out for {}\n",
            w.tissue_bottoming_out.join(", ")
        );
    }
    s
}

/// `cushion comfort DESIGN --population FILE`: comfort per member, the worst
/// case, JSON/CSV and `population-comfort.svg`.
pub fn run_comfort(
    args: &comfort_cli::Args,
    path: &Path,
    csv: Option<&OutputTarget>,
) -> anyhow::Result<()> {
    let cfg = comfort_cli::configure(args)?;
    let console = Console::new(&[
        ("--json", args.json.as_ref()),
        ("--csv", csv),
        ("--plot", args.plot.as_ref()),
    ])?;
    let plot_dir = args.plot.as_ref().map(|p| p.dir("--plot")).transpose()?;
    let lib = library(args.materials.as_ref())?;
    let pop = load(path, args.occupant.as_ref())?;
    let d = design(&args.design, &lib)?;
    // The design must assemble for the reference first: its own errors name it.
    ContactSystem::new(&occupant(args.occupant.as_ref())?, &d, &lib)
        .with_context(|| format!("design {}", d.name))?;
    let e = evaluate_comfort(&pop, &d, &lib, &cfg.input, &cfg.label, &cfg.options).map_err(
        |(label, err)| {
            anyhow::anyhow!(
                "design {}: member '{label}' of {}: {err}",
                d.name,
                path.display()
            )
        },
    )?;
    crate::report::finite::check_finite(&e)
        .with_context(|| format!("design {}: comfort over the population", d.name))?;
    console.print(&comfort_summary(&e))?;
    if let Some(t) = &args.json {
        t.write_json("--json", &e)?;
        t.note_written();
    }
    if let Some(t) = csv {
        t.write_csv(
            "--csv",
            &comfort_population_csv(&e).context("cannot format the per-member CSV table")?,
        )?;
        t.note_written();
    }
    if let Some(dir) = plot_dir {
        super::output::write_svgs_noted(dir, [comfort_population_svg(&e)?])?;
    }
    Ok(())
}
