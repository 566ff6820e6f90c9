//! `cushion apparent-mass`: the apparent-mass curve, static mass and peaks of
//! Table 1 condition sets (global dynamics, paper §2.1), as JSON or CSV, with
//! an optional SVG plot of several conditions together (paper Fig. 4).

use super::output::{Console, OutputTarget};
use anyhow::Context;
use cushion::body::{
    curve, peaks, Axis, ConditionSet, ConditionSets, CurvePoint, FrequencyGrid, Peak,
};
use cushion::io::defaults::load_condition_sets;
use cushion::report::svg::{line_chart, Series};
use serde::Serialize;
use std::path::PathBuf;

/// Output formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// JSON: one object per condition (an array for several).
    Json,
    /// CSV: `condition,axis,f_hz,modulus_kg,phase_deg,normalized`, one row per point.
    Csv,
}

/// Arguments of `cushion apparent-mass`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Condition id (see --list); repeat to compute and plot several together.
    #[arg(
        long = "condition",
        value_name = "ID",
        required_unless_present = "list"
    )]
    pub condition: Vec<String>,
    /// Vibration axis: x (fore-and-aft), y (side-to-side) or z (vertical).
    #[arg(long, default_value = "z", value_name = "x|y|z")]
    pub axis: String,
    /// Frequency grid `--f-min`, `--f-max`, `--f-step`, in Hz.
    #[command(flatten)]
    pub freq: super::common::FrequencyArgs,
    /// Table printed on standard output (default json; with --plot, none unless asked for).
    #[arg(long, value_enum)]
    pub format: Option<Format>,
    /// Draw the modulus curves to this SVG file (- for standard output;
    /// a table asked for with --format then goes to standard error).
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<OutputTarget>,
    /// List the condition ids with their axes (text, or JSON with --format json) and exit.
    #[arg(long)]
    pub list: bool,
    /// A parameter file (TOML, the format of the embedded table1.toml) that
    /// extends the defaults, or replaces them with `replace_defaults = true`.
    #[arg(long, value_name = "FILE")]
    pub params: Option<PathBuf>,
}

/// The validated configuration of `cushion apparent-mass`.
#[derive(Debug)]
struct Config {
    sets: Vec<ConditionSet>,
    grid: FrequencyGrid,
    /// The table to print; none with `--plot` and no `--format`.
    format: Option<Format>,
    plot: Option<OutputTarget>,
    console: Console,
}

/// One condition's result, as written in the JSON report.
#[derive(Debug, Serialize)]
pub struct CurveReport {
    /// Condition id.
    pub condition: String,
    /// Axis, `x`, `y` or `z`.
    pub axis: Axis,
    /// m1 + m2 (+ m3) \[kg\].
    pub static_mass_kg: f64,
    /// The apparent-mass curve on the frequency grid.
    pub points: Vec<CurvePoint>,
    /// Local maxima of |M|.
    pub peaks: Vec<Peak>,
}

/// Computes the report of one condition set on `grid`.
pub fn report(set: &ConditionSet, grid: &FrequencyGrid) -> CurveReport {
    let model = set.model();
    CurveReport {
        condition: set.id.clone(),
        axis: set.axis,
        static_mass_kg: model.static_mass_kg(),
        points: curve(&model, grid),
        peaks: peaks(&model, grid),
    }
}

fn list(sets: &ConditionSets, json: bool) -> anyhow::Result<()> {
    use super::output::emit;
    use std::fmt::Write as _;
    if json {
        let rows: Vec<_> = sets.iter().collect();
        return emit(&cushion::report::finite::to_json_string(&rows)?);
    }
    let mut o = String::new();
    let _ = writeln!(o, "{:<24} {:<18} {:<20} axes", "id", "condition", "setting");
    for id in sets.ids() {
        let axes = sets.axes(id);
        let first = sets
            .iter()
            .find(|s| s.id == id)
            .expect("id from the same collection");
        let names: Vec<&str> = axes.iter().map(|a| a.name()).collect();
        let flagged: Vec<&str> = sets
            .iter()
            .filter(|s| s.id == id && s.flag.is_some())
            .map(|s| s.axis.name())
            .collect();
        let flag = if flagged.is_empty() {
            String::new()
        } else {
            format!("   (flagged: {})", flagged.join(", "))
        };
        let _ = writeln!(
            o,
            "{:<24} {:<18} {:<20} {}{}",
            id,
            first.condition.name(),
            first.setting,
            names.join(","),
            flag
        );
    }
    emit(&o)
}

/// Runs `cushion apparent-mass`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let sets = load_condition_sets(args.params.as_deref())?;
    if args.list {
        return list(&sets, args.format == Some(Format::Json));
    }
    let axis: Axis = args.axis.parse()?;
    let grid: FrequencyGrid = args.freq.grid()?;
    let console = Console::new(&[("--plot", args.plot.as_ref())])?;
    let mut chosen = Vec::with_capacity(args.condition.len());
    for id in &args.condition {
        chosen.push(sets.get(id, axis)?.clone());
    }
    let cfg = Config {
        sets: chosen,
        grid,
        format: args.format.or(args.plot.is_none().then_some(Format::Json)),
        plot: args.plot,
        console,
    };

    for s in &cfg.sets {
        if let Some(flag) = &s.flag {
            eprintln!("warning: {} ({}): {flag}", s.id, s.axis);
        }
    }
    let reports: Vec<CurveReport> = cfg.sets.iter().map(|s| report(s, &cfg.grid)).collect();
    match cfg.format {
        None => {}
        Some(Format::Json) => {
            let text = if reports.len() == 1 {
                cushion::report::finite::to_json_string(&reports[0])
            } else {
                cushion::report::finite::to_json_string(&reports)
            };
            cfg.console
                .print(&text.map_err(|e| anyhow::anyhow!("apparent-mass JSON: {e}"))?)?;
        }
        Some(Format::Csv) => {
            let mut w = csv::Writer::from_writer(Vec::new());
            w.write_record([
                "condition",
                "axis",
                "f_hz",
                "modulus_kg",
                "phase_deg",
                "normalized",
            ])?;
            for r in &reports {
                for p in &r.points {
                    w.write_record([
                        r.condition.clone(),
                        r.axis.to_string(),
                        format!("{}", p.f_hz),
                        format!("{}", p.modulus_kg),
                        format!("{}", p.phase_deg),
                        format!("{}", p.modulus_kg / r.static_mass_kg),
                    ])?;
                }
            }
            let text = cushion::report::csv_text::writer_text(w).context("cannot format CSV")?;
            cushion::report::finite::check_csv(&text)
                .map_err(|e| anyhow::anyhow!("apparent-mass CSV: {e}"))?;
            cfg.console.print(&text)?;
        }
    }
    if let Some(path) = &cfg.plot {
        let series: Vec<Series> = reports
            .iter()
            .map(|r| Series {
                label: format!("{} ({})", r.condition, r.axis),
                points: r.points.iter().map(|p| (p.f_hz, p.modulus_kg)).collect(),
                markers: false,
            })
            .collect();
        let axes: Vec<String> = {
            let mut a: Vec<String> = reports
                .iter()
                .map(|r| r.axis.name().to_uppercase())
                .collect();
            a.dedup();
            a
        };
        let title = format!("Apparent mass, {} axis", axes.join("/"));
        path.write_svg(|p| line_chart(p, &title, "frequency [Hz]", "|M| [kg]", &series))?;
        path.note_written();
    }
    Ok(())
}
