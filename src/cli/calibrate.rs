//! `cushion calibrate DESIGN --transmissibility measured.csv --fit
//! viscosity[,tissue-damping] [--out DIR]`: fits the foam viscosities (one
//! scale, or one per material with `viscosity-per-material`) and optionally
//! the tissue damping to a measured seat transmissibility
//! ([`cushion::calibrate`]), and writes the fitted values, a plot and updated
//! material files (`source = "measured"`).

use super::common::{design, library, occupant, write_file};
use super::output::{emit, OutputTarget};
use anyhow::Context;
use cushion::calibrate::{calibrate, Calibration, CalibrationSpec};
use cushion::contact::statics::solve_static;
use cushion::contact::ContactSystem;
use cushion::io::material_writer::material_toml;
use cushion::io::transmissibility_csv::load_transmissibility_csv;
use cushion::materials::Source;
use cushion::report::measure_plots::calibration_plot;
use std::path::PathBuf;

/// Arguments of `cushion calibrate`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Design file (TOML) or reference design name.
    pub design: String,
    /// Measured transmissibility CSV: columns f_hz, modulus and optionally phase_deg (pelvis or seat pad over floor).
    #[arg(long, value_name = "FILE.csv")]
    pub transmissibility: PathBuf,
    /// What to fit, comma-separated: viscosity (one scale for all foams), viscosity-per-material, tissue-damping.
    #[arg(long, value_delimiter = ',', default_value = "viscosity")]
    pub fit: Vec<String>,
    /// Drop the rows whose coherence column is below this (0–1).
    #[arg(
        long = "min-coherence",
        value_name = "C",
        allow_negative_numbers = true
    )]
    pub min_coherence: Option<f64>,
    /// Fit the modulus only even when the data have a phase.
    #[arg(long)]
    pub modulus_only: bool,
    /// Output directory: calibration.json, transmissibility.svg, materials/NAME.toml.
    #[arg(long, value_name = "DIR", default_value = "out/calibrate")]
    pub out: OutputTarget,
    /// Reference written into the updated material files (default: the data file and design).
    #[arg(long)]
    pub reference: Option<String>,
    /// Occupant file (TOML) instead of the embedded reference.
    #[arg(long, value_name = "FILE")]
    pub occupant: Option<PathBuf>,
    /// Material folder or catalogue instead of the embedded library.
    #[arg(long, value_name = "PATH")]
    pub materials: Option<PathBuf>,
}

fn text(design: &str, c: &Calibration) -> String {
    let mut s = format!(
        "calibration of {design} to a measured transmissibility ({} points{})\n",
        c.points.len(),
        if c.used_phase {
            ", modulus and phase"
        } else {
            ", modulus"
        }
    );
    for m in &c.materials {
        s += &format!(
            "  {:<14} η {:.1} → {:.1} Pa s (× {:.4}){}\n",
            m.name,
            m.viscosity_before_pa_s,
            m.viscosity_pa_s,
            m.scale,
            if m.at_bound {
                "  on a bound: not determined by the data"
            } else {
                ""
            }
        );
    }
    if let Some(t) = c.tissue_damping_ns_per_m {
        s += &format!(
            "  tissue damping c {:.2} → {:.2} N s/m{}\n",
            c.tissue_damping_before_ns_per_m,
            t,
            if c.tissue_damping_at_bound {
                "  on a bound: not determined by the data"
            } else {
                ""
            }
        );
    }
    s += &format!(
        "  RMS error of |H|: {:.5} before, {:.5} after (max {:.5})\n",
        c.initial_rms_error, c.rms_error, c.max_error
    );
    if let cushion::fitting::Status::Stopped(r) = &c.status {
        s += &format!("  warning: the fit did not meet its convergence test ({r})\n");
    }
    s
}

/// Runs `cushion calibrate`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let out = args.out.dir("--out")?;
    let mut spec = CalibrationSpec {
        viscosity: false,
        use_phase: !args.modulus_only,
        ..Default::default()
    };
    for f in &args.fit {
        match f.trim() {
            "viscosity" => spec.viscosity = true,
            "viscosity-per-material" => {
                spec.viscosity = true;
                spec.per_material = true;
            }
            "tissue-damping" => spec.tissue_damping = true,
            other => anyhow::bail!(
                "--fit: '{other}' is not one of viscosity, viscosity-per-material, tissue-damping"
            ),
        }
    }
    if let Some(c) = args.min_coherence {
        if !(0.0..=1.0).contains(&c) {
            anyhow::bail!("--min-coherence: {c} must lie in [0, 1]");
        }
    }
    let data = load_transmissibility_csv(&args.transmissibility, args.min_coherence)?;
    let lib = library(args.materials.as_ref())?;
    let occ = occupant(args.occupant.as_ref())?;
    let d = design(&args.design, &lib)?;
    let sys = ContactSystem::new(&occ, &d, &lib).with_context(|| format!("design {}", d.name))?;
    let st =
        solve_static(&sys).with_context(|| format!("design {}: static equilibrium", d.name))?;
    let file = args.transmissibility.display().to_string();
    let c = calibrate(&sys, &st, &data, &spec)
        .with_context(|| format!("{file} on design {}", d.name))?;
    emit(&text(&d.name, &c))?;
    let mut v = serde_json::to_value(&c)?;
    v["design"] = serde_json::Value::String(d.name.clone());
    v["transmissibility"] = serde_json::Value::String(file.clone());
    let json = OutputTarget::File(out.join("calibration.json"));
    json.write_json("--out", &v)?;
    json.note_written();
    let plot = out.join("transmissibility.svg");
    calibration_plot(
        &plot,
        &format!("{}: measured and model transmissibility", d.name),
        &c,
    )?;
    eprintln!("wrote {}", plot.display());
    for cm in &c.materials {
        let Some(orig) = sys.materials.iter().find(|m| m.name == cm.name) else {
            continue;
        };
        let mut m = (**orig).clone();
        m.viscosity_pa_s = cm.viscosity_pa_s;
        m.source = Source::Measured;
        m.reference = args.reference.clone().unwrap_or_else(|| {
            let law_from = if orig.reference.is_empty() { String::new() } else { format!("; law: {}", orig.reference) };
            format!(
                "viscosity calibrated to the transmissibility {file} on design {} (× {:.4} of {} Pa s, RMS |H| error {:.4}){law_from}",
                d.name, cm.scale, cm.viscosity_before_pa_s, c.rms_error
            )
        });
        let comment = vec![format!(
            "viscosity fitted by `cushion calibrate` ({} → {:.1} Pa s)",
            cm.viscosity_before_pa_s, cm.viscosity_pa_s
        )];
        let p = out.join("materials").join(format!("{}.toml", cm.name));
        write_file(&p, &material_toml(&m, &comment))?;
        eprintln!("wrote {}", p.display());
    }
    Ok(())
}
