//! `cushion material fit` and `cushion material from-datasheet`: a material
//! file from a compression test or from a foam datasheet
//! ([`cushion::materials::fit`], [`cushion::materials::datasheet`]).

use super::output::{Console, OutputTarget};
use anyhow::Context;
use cushion::fitting::LmOptions;
use cushion::io::compression_csv::{load_compression_csv, SampleGeometry};
use cushion::io::material_writer::material_toml;
use cushion::materials::datasheet::{
    from_datasheet, Datasheet, DatasheetAssumptions, DatasheetConversion,
};
use cushion::materials::fit::{
    fit_analytic, fit_tabulated, viscosity_from_loss_factor, FitQuality, DEFAULT_TABLE_POINTS,
};
use cushion::materials::{Material, Source, StressStrainLaw};
use cushion::report::measure_plots::{datasheet_plot, fit_plot};
use cushion::report::svg::PlotError;
use serde::Serialize;
use std::path::{Path, PathBuf};

/// Arguments of `cushion material`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// What to do.
    #[command(subcommand)]
    pub command: MaterialCommand,
}

/// Subcommands of `cushion material`.
#[derive(Debug, clap::Subcommand)]
pub enum MaterialCommand {
    /// Fit a material law to a compression test (strain,stress_kpa or displacement_mm,force_n).
    Fit(FitArgs),
    /// Convert a foam datasheet (ISO 3386-1 CLD40, ISO 2439 ILD) into a material, with its uncertainty band.
    FromDatasheet(DatasheetArgs),
}

/// Law kinds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum LawArg {
    /// the analytic law of docs/model.md §2.2, fitted by Levenberg–Marquardt.
    Analytic,
    /// A resampled, monotone table.
    Tabulated,
}

/// The outputs both subcommands write: the material file, and on request
/// a plot and a JSON report (each subcommand's `--help` says what its plot
/// and report hold).
#[derive(Debug, clap::Args)]
pub struct MaterialOutputs {
    /// Write the material file here (- for standard output).
    #[arg(long, value_name = "FILE.toml")]
    pub out: OutputTarget,
    /// Plot the data and the law.
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<OutputTarget>,
    /// Write the JSON report here (- for standard output).
    #[arg(long, value_name = "FILE")]
    pub json: Option<OutputTarget>,
}

impl MaterialOutputs {
    /// The console of the run, once it is checked that at most one output is `-`.
    fn console(&self) -> anyhow::Result<Console> {
        Console::new(&[
            ("--out", Some(&self.out)),
            ("--json", self.json.as_ref()),
            ("--plot", self.plot.as_ref()),
        ])
    }

    /// Prints `summary` on `console`, then writes the material file (`m`
    /// after the `comment` lines), the plot `draw` renders into the file it
    /// is given, and the JSON report `report` builds (each only when asked
    /// for), noting each file written.
    fn write<R: Serialize>(
        &self,
        console: &Console,
        summary: &str,
        m: &Material,
        comment: &[String],
        draw: impl FnOnce(&Path) -> Result<(), PlotError>,
        report: impl FnOnce() -> anyhow::Result<R>,
    ) -> anyhow::Result<()> {
        console.print(summary)?;
        self.out.write_str(&material_toml(m, comment))?;
        self.out.note_written();
        if let Some(p) = &self.plot {
            p.write_svg(draw)?;
            p.note_written();
        }
        if let Some(p) = &self.json {
            p.write_json("--json", &report()?)?;
            p.note_written();
        }
        Ok(())
    }
}

/// Arguments of `cushion material fit`.
#[derive(Debug, clap::Args)]
#[command(mut_arg("plot", |a| a.help("Plot the loading branch and the fitted law")))]
pub struct FitArgs {
    /// Compression test CSV: strain,stress_kpa or displacement_mm,force_n (rows as recorded; cycles allowed).
    #[arg(long, value_name = "FILE.csv")]
    pub data: PathBuf,
    /// Material name.
    #[arg(long)]
    pub name: String,
    /// Density ρ (kg/m³).
    #[arg(
        long = "density-kg-m3",
        value_name = "R",
        allow_negative_numbers = true
    )]
    pub density_kg_m3: f64,
    /// Viscosity η (Pa s) of the Voigt element.
    #[arg(
        long = "viscosity-pa-s",
        value_name = "ETA",
        conflicts_with = "loss_factor",
        allow_negative_numbers = true
    )]
    pub viscosity_pa_s: Option<f64>,
    /// Loss factor tan δ measured at --at-hz; η = tan δ · E_t(--at-strain) / (2π f).
    #[arg(
        long = "loss-factor",
        value_name = "TAN_D",
        requires = "at_hz",
        allow_negative_numbers = true
    )]
    pub loss_factor: Option<f64>,
    /// Frequency of the loss factor (Hz).
    #[arg(long = "at-hz", value_name = "F", allow_negative_numbers = true)]
    pub at_hz: Option<f64>,
    /// Working strain at which the tangent modulus E_t is taken for the loss-factor conversion.
    #[arg(
        long = "at-strain",
        value_name = "EPS",
        default_value_t = 0.4,
        allow_negative_numbers = true
    )]
    pub at_strain: f64,
    /// Law to write.
    #[arg(long, value_enum, default_value_t = LawArg::Analytic)]
    pub law: LawArg,
    /// Points of a tabulated law.
    #[arg(long, default_value_t = DEFAULT_TABLE_POINTS)]
    pub points: usize,
    /// Sample thickness (mm) (displacement_mm,force_n files).
    #[arg(
        long = "thickness-mm",
        value_name = "MM",
        allow_negative_numbers = true
    )]
    pub thickness_mm: Option<f64>,
    /// Loaded area (mm²) (displacement_mm,force_n files).
    #[arg(long = "area-mm2", value_name = "MM2", allow_negative_numbers = true)]
    pub area_mm2: Option<f64>,
    /// The material file, the plot and the JSON report.
    #[command(flatten)]
    pub outputs: MaterialOutputs,
    /// Reference written into the material file (default: the data file and the cycle used).
    #[arg(long)]
    pub reference: Option<String>,
    /// Description written into the material file.
    #[arg(long, default_value = "fitted to a compression test")]
    pub description: String,
    /// Levenberg–Marquardt starts.
    #[arg(long, default_value_t = 12)]
    pub starts: usize,
}

/// Arguments of `cushion material from-datasheet`.
#[derive(Debug, clap::Args)]
#[command(mut_arg("plot", |a| a.help("Plot the datasheet points, the nominal law and its band")))]
#[command(mut_arg("json", |a| a.help("Write the JSON report (law, band, assumptions) here (- for standard output)")))]
pub struct DatasheetArgs {
    /// Material name.
    #[arg(long)]
    pub name: String,
    /// Density ρ (kg/m³).
    #[arg(
        long = "density-kg-m3",
        value_name = "R",
        allow_negative_numbers = true
    )]
    pub density_kg_m3: f64,
    /// ISO 3386-1 compression stress value at 40 % (kPa).
    #[arg(long = "cld40-kpa", value_name = "KPA", allow_negative_numbers = true)]
    pub cld40_kpa: f64,
    /// ISO 2439 indentation hardness at 25 % (N).
    #[arg(long = "ild25-n", value_name = "N", allow_negative_numbers = true)]
    pub ild25_n: Option<f64>,
    /// ISO 2439 indentation hardness at 40 % (N).
    #[arg(long = "ild40-n", value_name = "N", allow_negative_numbers = true)]
    pub ild40_n: Option<f64>,
    /// ISO 2439 indentation hardness at 65 % (N).
    #[arg(long = "ild65-n", value_name = "N", allow_negative_numbers = true)]
    pub ild65_n: Option<f64>,
    /// Hysteresis loss (%) (gives the viscosity; otherwise the reference 2000 Pa s).
    #[arg(
        long = "hysteresis-percent",
        value_name = "H",
        allow_negative_numbers = true
    )]
    pub hysteresis_percent: Option<f64>,
    /// Frequency at which the hysteresis is turned into a Voigt viscosity (Hz).
    #[arg(
        long = "at-hz",
        value_name = "F",
        default_value_t = 3.0,
        allow_negative_numbers = true
    )]
    pub at_hz: f64,
    /// Tolerance of each reading (%) (widens the band).
    #[arg(
        long = "tolerance-percent",
        value_name = "P",
        default_value_t = 15.0,
        allow_negative_numbers = true
    )]
    pub tolerance_percent: f64,
    /// The material file, the plot and the JSON report.
    #[command(flatten)]
    pub outputs: MaterialOutputs,
    /// Reference written into the material file (default: the readings).
    #[arg(long)]
    pub reference: Option<String>,
}

/// Runs `cushion material`.
pub fn run(args: Args) -> anyhow::Result<()> {
    match args.command {
        MaterialCommand::Fit(a) => run_fit(a),
        MaterialCommand::FromDatasheet(a) => run_datasheet(a),
    }
}

fn check_name(name: &str) -> anyhow::Result<()> {
    if name.trim().is_empty() {
        anyhow::bail!("--name: must not be empty");
    }
    Ok(())
}

fn check_positive(flag: &str, v: f64) -> anyhow::Result<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        anyhow::bail!("{flag}: {v} must be a positive number")
    }
}

#[derive(Serialize)]
struct FitReport<'a> {
    name: &'a str,
    data: String,
    law: &'static str,
    parameters: serde_json::Value,
    quality: FitQuality,
    status: serde_json::Value,
    parameters_at_bound: Vec<&'static str>,
    branch_points: usize,
    cycles_found: usize,
    branch_first_line: u64,
    strain_range: (f64, f64),
    viscosity_pa_s: f64,
    viscosity_from: String,
    source: &'static str,
    reference: &'a str,
}

fn law_parameters(law: &StressStrainLaw) -> serde_json::Value {
    match law {
        StressStrainLaw::Analytic(a) => serde_json::json!({
            "a_m_kpa": a.a_m_pa / 1e3, "e_kpa": a.e_pa / 1e3, "m": a.m, "b_kpa": a.b_pa / 1e3, "n": a.n
        }),
        StressStrainLaw::Tabulated(t) => serde_json::json!({
            "strain": t.strains(), "stress_kpa": t.stresses_pa().iter().map(|s| s / 1e3).collect::<Vec<_>>()
        }),
    }
}

fn run_fit(a: FitArgs) -> anyhow::Result<()> {
    let console = a.outputs.console()?;
    check_name(&a.name)?;
    let density = check_positive("--density-kg-m3", a.density_kg_m3)?;
    let geometry = match (a.thickness_mm, a.area_mm2) {
        (Some(t), Some(ar)) => Some(SampleGeometry {
            thickness_mm: t,
            area_mm2: ar,
        }),
        (None, None) => None,
        _ => anyhow::bail!("--thickness-mm and --area-mm2 go together"),
    };
    let rec = load_compression_csv(&a.data, geometry)?;
    let branch = rec.loading_branch()?;
    let file = a.data.display().to_string();
    let (law, quality, status, at_bound) = match a.law {
        LawArg::Analytic => {
            let opts = LmOptions {
                starts: a.starts.max(1),
                ..LmOptions::default()
            };
            let f = fit_analytic(&branch, &opts).map_err(|e| rec.curve_error(e))?;
            (
                StressStrainLaw::Analytic(f.law),
                f.quality,
                serde_json::to_value(&f.status)?,
                f.at_bound,
            )
        }
        LawArg::Tabulated => {
            let t =
                fit_tabulated(&branch, a.points).map_err(|e| anyhow::anyhow!("--points: {e}"))?;
            (
                StressStrainLaw::Tabulated(t.law),
                t.quality,
                serde_json::json!({"status": "resampled"}),
                Vec::new(),
            )
        }
    };
    let (viscosity, viscosity_from) = match (a.viscosity_pa_s, a.loss_factor) {
        (Some(v), _) => (check_positive("--viscosity-pa-s", v)?, "given".to_string()),
        (None, Some(td)) => {
            let f = a.at_hz.context("--loss-factor needs --at-hz")?;
            let v = viscosity_from_loss_factor(&law, td, f, a.at_strain)
                .map_err(|e| anyhow::anyhow!("--loss-factor/--at-hz/--at-strain: {e}"))?;
            (
                v,
                format!(
                    "loss factor tan δ = {td} at {f} Hz, E_t at strain {}",
                    a.at_strain
                ),
            )
        }
        (None, None) => (
            cushion::materials::datasheet::DEFAULT_VISCOSITY_PA_S,
            "not measured: the reference foams' 2000 Pa s (docs/model.md §2.2)".to_string(),
        ),
    };
    let first_line = rec.table.line(branch.first_index);
    let reference = a.reference.clone().unwrap_or_else(|| {
        format!(
            "compression test {file}: loading branch from line {first_line}, cycle {} of {}; viscosity {viscosity_from}",
            branch.cycles, branch.cycles
        )
    });
    let m = Material {
        name: a.name.clone(),
        description: a.description.clone(),
        density_kg_m3: density,
        viscosity_pa_s: viscosity,
        law: law.clone(),
        source: Source::Measured,
        reference: reference.clone(),
    };
    if let Err(e) = m.law.check_monotone() {
        anyhow::bail!("{file}: the fitted law is not strictly increasing at strain {e:.3}; try --law tabulated");
    }
    let kind = if matches!(law, StressStrainLaw::Analytic(_)) {
        "analytic"
    } else {
        "tabulated"
    };
    let comment = vec![
        format!("{} law fitted by `cushion material fit` to {file}", kind),
        format!(
            "fit error over {} points: RMS {:.4} kPa, max {:.4} kPa, R² = {:.6}",
            quality.points, quality.rms_error_kpa, quality.max_error_kpa, quality.r_squared
        ),
    ];
    let mut text = format!(
        "{}: {kind} law from {} points of {file} (cycle {} of {}, strain {:.3}–{:.3})\n",
        a.name,
        branch.strain.len(),
        branch.cycles,
        branch.cycles,
        branch.strain[0],
        branch.strain[branch.strain.len() - 1]
    );
    if let StressStrainLaw::Analytic(l) = &law {
        text += &format!(
            "  A_m = {:.4} kPa, E = {:.4} kPa, m = {:.4}, B = {:.4} kPa, n = {:.4}\n",
            l.a_m_pa / 1e3,
            l.e_pa / 1e3,
            l.m,
            l.b_pa / 1e3,
            l.n
        );
    }
    text += &format!(
        "  fit error: RMS {:.4} kPa, max {:.4} kPa, R² = {:.6}\n  viscosity {viscosity:.1} Pa s ({viscosity_from})\n",
        quality.rms_error_kpa, quality.max_error_kpa, quality.r_squared
    );
    if !at_bound.is_empty() {
        text += &format!(
            "  warning: parameters on a bound of the fit: {} (the data do not determine them)\n",
            at_bound.join(", ")
        );
    }
    if status.get("status").and_then(|s| s.as_str()) == Some("stopped") {
        text += &format!(
            "  warning: the fit did not meet its convergence test ({})\n",
            status["reason"]
        );
    }
    let title = format!("{}: compression test and fitted {kind} law", a.name);
    a.outputs.write(
        &console,
        &text,
        &m,
        &comment,
        |path| fit_plot(path, &title, &branch.strain, &branch.stress_pa, &law),
        || {
            Ok(FitReport {
                name: &a.name,
                data: file.clone(),
                law: kind,
                parameters: law_parameters(&law),
                quality,
                status,
                parameters_at_bound: at_bound,
                branch_points: branch.strain.len(),
                cycles_found: branch.cycles,
                branch_first_line: first_line,
                strain_range: (branch.strain[0], branch.strain[branch.strain.len() - 1]),
                viscosity_pa_s: viscosity,
                viscosity_from,
                source: Source::Measured.as_str(),
                reference: &reference,
            })
        },
    )
}

/// Strains at which the datasheet summary prints the band.
const BAND_STRAINS: [f64; 6] = [0.1, 0.25, 0.4, 0.5, 0.65, 0.8];

fn datasheet_summary(name: &str, c: &DatasheetConversion) -> String {
    let l = &c.law;
    let mut s = format!(
        "{name}: analytic law from a datasheet ({} scenarios in the band)\n",
        c.band.scenarios
    );
    for p in &c.points {
        s += &format!(
            "  point {}: σ({:.2}) = {:.3} kPa\n",
            p.from, p.strain, p.stress_kpa
        );
    }
    s += &format!(
        "  effective indenter area factor k = {:.3} ({})\n",
        c.edge_factor,
        if c.edge_factor_measured {
            "from ILD40/CLD40"
        } else {
            "assumed"
        }
    );
    if let Some(sag) = c.sag_factor {
        s += &format!("  SAG factor ILD65/ILD25 = {sag:.3}\n");
    }
    s += &format!(
        "  A_m = {:.4} kPa, E = {:.4} kPa, m = {}, B = {:.4} kPa, n = {}\n",
        l.a_m_pa / 1e3,
        l.e_pa / 1e3,
        l.m,
        l.b_pa / 1e3,
        l.n
    );
    s += &format!(
        "  viscosity {:.1} Pa s{}\n",
        c.viscosity_pa_s,
        c.loss_factor
            .map(|t| format!(" (tan δ = {t:.4})"))
            .unwrap_or_default()
    );
    s += "  band (kPa):  strain   low      nominal  high\n";
    for e in BAND_STRAINS {
        let k = c
            .band
            .strain
            .iter()
            .position(|&x| (x - e).abs() < 1e-9)
            .unwrap_or(0);
        s += &format!(
            "               {e:.2}   {:<8.3} {:<8.3} {:<8.3}\n",
            c.band.low_kpa[k], c.band.nominal_kpa[k], c.band.high_kpa[k]
        );
    }
    for n in &c.notes {
        s += &format!("  note: {n}\n");
    }
    s
}

fn run_datasheet(a: DatasheetArgs) -> anyhow::Result<()> {
    let console = a.outputs.console()?;
    check_name(&a.name)?;
    let tol = a.tolerance_percent;
    if !(tol.is_finite() && (0.0..100.0).contains(&tol)) {
        anyhow::bail!("--tolerance-percent: {tol} must lie in [0, 100)");
    }
    check_positive("--at-hz", a.at_hz)?;
    let d = Datasheet {
        density_kg_m3: a.density_kg_m3,
        cld40_kpa: a.cld40_kpa,
        ild25_n: a.ild25_n,
        ild40_n: a.ild40_n,
        ild65_n: a.ild65_n,
        hysteresis_percent: a.hysteresis_percent,
    };
    let assumptions = DatasheetAssumptions {
        tolerance: tol / 100.0,
        viscosity_at_hz: a.at_hz,
        ..Default::default()
    };
    let c = from_datasheet(&d, &assumptions).map_err(|e| {
        let msg = e.to_string();
        let flag = msg.split(' ').next().unwrap_or("").replace('_', "-");
        anyhow::anyhow!("--{flag}: {msg}")
    })?;
    let readings = {
        let mut v = vec![format!("CLD40 {} kPa", a.cld40_kpa)];
        for (n, x) in [
            ("ILD25", a.ild25_n),
            ("ILD40", a.ild40_n),
            ("ILD65", a.ild65_n),
        ] {
            if let Some(x) = x {
                v.push(format!("{n} {x} N"));
            }
        }
        if let Some(h) = a.hysteresis_percent {
            v.push(format!("hysteresis {h} %"));
        }
        v.join(", ")
    };
    let reference = a
        .reference
        .clone()
        .unwrap_or_else(|| format!("datasheet: {readings}"));
    let m = Material {
        name: a.name.clone(),
        description: "converted from a datasheet (ISO 3386-1 / ISO 2439)".into(),
        density_kg_m3: a.density_kg_m3,
        viscosity_pa_s: c.viscosity_pa_s,
        law: StressStrainLaw::Analytic(c.law),
        source: Source::Datasheet,
        reference,
    };
    let comment = vec![
        format!("converted by `cushion material from-datasheet` from {readings}"),
        format!(
            "the law may lie in a band: at 10 % strain {:.2}–{:.2} kPa, at 80 % {:.2}–{:.2} kPa (see docs/materials.md)",
            c.band.low_kpa[9], c.band.high_kpa[9], c.band.low_kpa[79], c.band.high_kpa[79]
        ),
    ];
    let title = format!(
        "{}: datasheet points, nominal law and band (ε ≤ 0.75)",
        a.name
    );
    a.outputs.write(
        &console,
        &datasheet_summary(&a.name, &c),
        &m,
        &comment,
        |path| datasheet_plot(path, &title, &c),
        || {
            let mut v = serde_json::to_value(&c)?;
            v["name"] = serde_json::Value::String(a.name.clone());
            v["law_kpa"] = law_parameters(&m.law);
            v["source"] = serde_json::Value::String("datasheet".into());
            Ok(v)
        },
    )
}
