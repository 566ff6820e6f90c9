//! `cushion smooth DESIGN.toml [--out FILE]`: the QP thickness stage on one
//! design (see [`crate::smooth`]); prints the iteration log and writes the
//! smoothed design file.

use crate::cli::common;
use crate::io::design_file::design_to_toml;
use crate::smooth::{smooth_design, SmoothOptions};
use std::path::PathBuf;

/// Arguments of `cushion smooth`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Design file, or a reference design name (e.g. shaped-3mat).
    pub design: String,
    /// Output design file (default out/smooth/NAME-smoothed.toml).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Material library directory (default: the embedded library).
    #[arg(long)]
    pub materials: Option<PathBuf>,
    /// Occupant file (default: the embedded reference occupant).
    #[arg(long)]
    pub occupant: Option<PathBuf>,
    /// Smoothing weight λ \[N²/mm²\].
    #[arg(long, default_value_t = 0.5)]
    pub lambda: f64,
    /// Smallest upper-layer thickness \[mm\].
    #[arg(long, default_value_t = 20.0)]
    pub min_thickness_mm: f64,
    /// Largest upper-layer thickness \[mm\].
    #[arg(long, default_value_t = 80.0)]
    pub max_thickness_mm: f64,
    /// Largest height change between neighbouring columns \[mm\].
    #[arg(long, default_value_t = 8.0)]
    pub slope_limit_mm: f64,
    /// Largest unloaded column height \[mm\].
    #[arg(long, default_value_t = 120.0)]
    pub max_height_mm: f64,
    /// Sequential-QP iterations at most.
    #[arg(long, default_value_t = 12)]
    pub max_iterations: usize,
}

/// Runs `cushion smooth`.
pub fn run(a: Args) -> anyhow::Result<()> {
    let lib = common::library(a.materials.as_ref())?;
    let occ = common::occupant(a.occupant.as_ref())?;
    let design = common::design(&a.design, &lib)?;
    for (name, v) in [
        ("--lambda", a.lambda),
        ("--min-thickness-mm", a.min_thickness_mm),
        ("--max-thickness-mm", a.max_thickness_mm),
        ("--slope-limit-mm", a.slope_limit_mm),
        ("--max-height-mm", a.max_height_mm),
    ] {
        if !v.is_finite() || v < 0.0 || (v == 0.0 && name != "--lambda") {
            anyhow::bail!("{name}: {v} must be a positive finite number");
        }
    }
    let opts = SmoothOptions {
        lambda_n2_per_mm2: a.lambda,
        min_thickness_mm: a.min_thickness_mm,
        max_thickness_mm: a.max_thickness_mm,
        slope_limit_mm: Some(a.slope_limit_mm),
        max_total_height_mm: a.max_height_mm,
        max_iterations: a.max_iterations,
        ..SmoothOptions::default()
    };
    let res = smooth_design(&occ, &design, &lib, &opts)?;
    println!("QP thickness stage on '{}' (λ = {} N²/mm², slope limit {} mm, thickness {}–{} mm)", design.name, a.lambda, a.slope_limit_mm, a.min_thickness_mm, a.max_thickness_mm);
    for s in &res.steps {
        println!(
            "  iter {:2}: QP {:?}, trust {:.3} mm, {}{}",
            s.iteration,
            s.qp_status,
            s.trust_mm,
            if s.accepted { "accepted" } else { "rejected" },
            if s.accepted { format!(", PMR {:.4}, merit {:.4} N²", s.pmr, s.merit) } else { format!(" ({})", s.reason) }
        );
    }
    let (i, f) = (&res.initial, &res.final_point);
    println!("stopped: {:?}", res.stop);
    println!("  PMR {:.4} → {:.4}, CV {:.4} → {:.4}, roughness ‖D2 t‖ {:.3} → {:.3} mm", i.pmr, f.pmr, i.cv, f.cv, i.roughness_mm, f.roughness_mm);
    println!("  upper thickness [mm]: {}", f.thickness_mm.iter().map(|t| format!("{t:.2}")).collect::<Vec<_>>().join(" "));
    let mut out_design = res.design.clone();
    out_design.name = format!("{}-smoothed", design.name);
    out_design.description = format!(
        "{} smoothed by the QP stage (λ = {} N²/mm², slope ≤ {} mm): PMR {:.4} → {:.4} ({:?})",
        design.name, a.lambda, a.slope_limit_mm, i.pmr, f.pmr, res.stop
    );
    let out = a.out.unwrap_or_else(|| PathBuf::from(format!("out/smooth/{}-smoothed.toml", design.name)));
    common::write_file(&out, &design_to_toml(&out_design))?;
    println!("wrote {}", out.display());
    if matches!(res.stop, crate::smooth::SmoothStop::Infeasible | crate::smooth::SmoothStop::QpFailed) {
        anyhow::bail!("the QP was {:?}: the design cannot meet the bounds and slope limit from its current thicknesses", res.stop);
    }
    Ok(())
}
