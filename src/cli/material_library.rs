//! `cushion materials [--materials DIR] [--plot FILE.svg] [--format json]`:
//! lists the material library (embedded, or every `*.toml` in DIR) and draws
//! the stress–strain curves `σ(ε)`.

use super::common::library;
use super::output::{Console, OutputTarget};
use cushion::materials::{Material, StressStrainLaw};
use cushion::report::material_plots::material_curves;
use serde::Serialize;
use std::path::PathBuf;

/// Output format of the listing.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// A human-readable table.
    Table,
    /// A JSON array, one object per material.
    Json,
}

/// Arguments of `cushion materials`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Material folder (`*.toml` files and catalogues) or one catalogue file to use instead of the embedded library.
    #[arg(long, value_name = "PATH")]
    pub materials: Option<PathBuf>,
    /// Draw the σ(ε) curves into this SVG file (- for standard output; the
    /// listing then goes to standard error).
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<OutputTarget>,
    /// Listing format on stdout.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// Densification strain limit marked on the plot (docs/model.md §3).
    #[arg(long, default_value_t = cushion::contact::statics::DEFAULT_DENSIFICATION_STRAIN, value_name = "STRAIN", allow_negative_numbers = true)]
    pub densification: f64,
}

/// Strains at which the listing samples each curve.
pub const SAMPLE_STRAINS: [f64; 5] = [0.1, 0.25, 0.4, 0.6, 0.8];

/// One material in the JSON listing.
#[derive(Debug, Serialize)]
struct Entry<'a> {
    name: &'a str,
    description: &'a str,
    law: &'static str,
    density_kg_m3: f64,
    viscosity_pa_s: f64,
    /// Provenance: measured, datasheet or representative.
    source: &'static str,
    /// What the numbers rest on.
    reference: &'a str,
    /// `(strain, stress_kpa)` at [`SAMPLE_STRAINS`].
    stress_kpa_at_strain: Vec<(f64, f64)>,
}

fn law_kind(m: &Material) -> &'static str {
    match m.law {
        StressStrainLaw::Analytic(_) => "analytic",
        StressStrainLaw::Tabulated(_) => "tabulated",
    }
}

fn samples(m: &Material) -> Vec<(f64, f64)> {
    SAMPLE_STRAINS
        .iter()
        .map(|&e| (e, m.law.stress(e) / 1e3))
        .collect()
}

/// Runs `cushion materials`.
pub fn run(args: Args) -> anyhow::Result<()> {
    if !(args.densification > 0.0 && args.densification < 1.0) {
        anyhow::bail!(
            "--densification: {} is out of range: it must lie strictly between 0 and 1",
            args.densification
        );
    }
    let console = Console::new(&[("--plot", args.plot.as_ref())])?;
    let lib = library(args.materials.as_ref())?;
    match args.format {
        Format::Json => {
            let v: Vec<Entry> = lib
                .materials()
                .iter()
                .map(|m| Entry {
                    name: &m.name,
                    description: &m.description,
                    law: law_kind(m),
                    density_kg_m3: m.density_kg_m3,
                    viscosity_pa_s: m.viscosity_pa_s,
                    source: m.source.as_str(),
                    reference: &m.reference,
                    stress_kpa_at_strain: samples(m),
                })
                .collect();
            console.print(&cushion::report::finite::to_json_string(&v)?)?;
        }
        Format::Table => {
            use std::fmt::Write as _;
            let head: Vec<String> = SAMPLE_STRAINS
                .iter()
                .map(|e| format!("σ({e:.2})"))
                .collect();
            let mut o = String::new();
            let _ = writeln!(
                o,
                "{:<14} {:<9} {:>8} {:>8}  {}   (σ in kPa)",
                "name",
                "law",
                "ρ kg/m³",
                "η Pa s",
                head.iter().map(|h| format!("{h:>8}")).collect::<String>()
            );
            for m in lib.materials() {
                let s: String = samples(m)
                    .iter()
                    .map(|(_, s)| format!("{s:>8.2}"))
                    .collect();
                let _ = writeln!(
                    o,
                    "{:<14} {:<9} {:>8.0} {:>8.0}  {s}   {}",
                    m.name,
                    law_kind(m),
                    m.density_kg_m3,
                    m.viscosity_pa_s,
                    m.description
                );
            }
            console.print(&o)?;
        }
    }
    if let Some(t) = &args.plot {
        t.write_svg(|p| {
            material_curves(
                p,
                "Material library: stress–strain curves σ(ε)",
                lib.materials(),
                args.densification,
            )
        })?;
        t.note_written();
    }
    Ok(())
}
