//! `cushion smooth DESIGN.toml [--out FILE]`: the QP thickness stage on one
//! design (see [`cushion::smooth`]); prints the iteration log and writes the
//! smoothed design file (`--out -`: the design on standard output, the log
//! on standard error). A surface design (a file with a `[grid]`) is
//! smoothed over its grid in both directions on the occupant surface of
//! `--occupant` ([`cushion::smooth::surface`]).

use crate::cli::common::{self, check_count, check_range, limits};
use crate::cli::output::{Console, OutputTarget};
use crate::cli::simulate_surface::{is_surface_design, occupant_surface, surface_design};
use cushion::io::design_file::design_to_toml;
use cushion::io::surface_search_file::surface_design_toml;
use cushion::smooth::surface::smooth_surface;
use cushion::smooth::{smooth_design, SmoothOptions, SmoothResult};
use std::path::PathBuf;

/// Arguments of `cushion smooth`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Design file, or a reference design name (e.g. shaped-3mat); a surface design file (with a [grid]) is smoothed over its grid.
    pub design: String,
    /// Output design file (default out/smooth/NAME-smoothed.toml; - for standard output).
    #[arg(long, value_name = "FILE")]
    pub out: Option<OutputTarget>,
    /// Material library directory (default: the embedded library).
    #[arg(long, value_name = "DIR")]
    pub materials: Option<PathBuf>,
    /// Occupant file (default: the embedded reference occupant); for a surface design, a body shape, occupant surface or strip occupant file, sampled on the design's grid.
    #[arg(long, value_name = "FILE")]
    pub occupant: Option<PathBuf>,
    /// Smoothing weight λ, in N²/mm² (0 … 1e6).
    #[arg(
        long,
        value_name = "X",
        default_value_t = 0.5,
        allow_negative_numbers = true
    )]
    pub lambda: f64,
    /// Smallest upper-layer thickness, in mm (1 … 300).
    #[arg(
        long,
        value_name = "MM",
        default_value_t = 20.0,
        allow_negative_numbers = true
    )]
    pub min_thickness_mm: f64,
    /// Largest upper-layer thickness, in mm (1 … 300).
    #[arg(
        long,
        value_name = "MM",
        default_value_t = 80.0,
        allow_negative_numbers = true
    )]
    pub max_thickness_mm: f64,
    /// Largest height change between neighbouring columns, in mm (0 … 300).
    #[arg(
        long,
        value_name = "MM",
        default_value_t = 8.0,
        allow_negative_numbers = true
    )]
    pub slope_limit_mm: f64,
    /// Largest unloaded column height, in mm (0 … 600).
    #[arg(
        long,
        value_name = "MM",
        default_value_t = 120.0,
        allow_negative_numbers = true
    )]
    pub max_height_mm: f64,
    /// Sequential-QP iterations at most (1 … 1000).
    #[arg(long, value_name = "N", default_value_t = 12)]
    pub max_iterations: usize,
    /// Let the profile get rougher than the input's in exchange for more uniform forces (weighed by --lambda); by default the result is never rougher.
    #[arg(long)]
    pub allow_rougher: bool,
}

/// Runs `cushion smooth`.
pub fn run(a: Args) -> anyhow::Result<()> {
    check_range("--lambda", a.lambda, 0.0, 1e6, true, "N²/mm²")?;
    check_range(
        "--min-thickness-mm",
        a.min_thickness_mm,
        1.0,
        300.0,
        true,
        "mm",
    )?;
    check_range(
        "--max-thickness-mm",
        a.max_thickness_mm,
        1.0,
        300.0,
        true,
        "mm",
    )?;
    check_range(
        "--slope-limit-mm",
        a.slope_limit_mm,
        0.0,
        300.0,
        false,
        "mm",
    )?;
    check_range("--max-height-mm", a.max_height_mm, 0.0, 600.0, false, "mm")?;
    check_count(
        "--max-iterations",
        a.max_iterations,
        1,
        limits::MAX_ITERATIONS,
    )?;
    if a.max_thickness_mm < a.min_thickness_mm {
        anyhow::bail!(
            "--max-thickness-mm: {} mm is below --min-thickness-mm {} mm",
            a.max_thickness_mm,
            a.min_thickness_mm
        );
    }
    let console = Console::new(&[("--out", a.out.as_ref())])?;
    let lib = common::library(a.materials.as_ref())?;
    let opts = SmoothOptions {
        lambda_n2_per_mm2: a.lambda,
        min_thickness_mm: a.min_thickness_mm,
        max_thickness_mm: a.max_thickness_mm,
        slope_limit_mm: Some(a.slope_limit_mm),
        max_total_height_mm: a.max_height_mm,
        max_iterations: a.max_iterations,
        allow_rougher: a.allow_rougher,
        ..SmoothOptions::default()
    };
    if is_surface_design(&a.design) {
        return run_surface(&a, &console, &lib, &opts);
    }
    let occ = common::occupant(a.occupant.as_ref())?;
    let design = common::design(&a.design, &lib)?;
    let res = smooth_design(&occ, &design, &lib, &opts)
        .map_err(|e| anyhow::anyhow!("{}: {e}", a.design))?;
    let mut log = step_log(&a, &design.name, &res);
    use std::fmt::Write as _;
    let _ = writeln!(
        log,
        "  upper thickness [mm]: {}",
        res.final_point
            .thickness_mm
            .iter()
            .map(|t| format!("{t:.2}"))
            .collect::<Vec<_>>()
            .join(" ")
    );
    console.print(&log)?;
    let (i, f) = (&res.initial, &res.final_point);
    let mut out_design = res.design.clone();
    out_design.name = format!("{}-smoothed", design.name);
    out_design.description = format!(
        "{} smoothed by the QP stage (λ = {} N²/mm², slope ≤ {} mm): PMR {:.4} → {:.4}, roughness {:.3} → {:.3} mm",
        design.name, a.lambda, a.slope_limit_mm, i.pmr, f.pmr, i.roughness_mm, f.roughness_mm
    );
    let out = a.out.unwrap_or_else(|| {
        OutputTarget::File(PathBuf::from(format!(
            "out/smooth/{}-smoothed.toml",
            design.name
        )))
    });
    cushion::report::finite::check_finite(&out_design)
        .map_err(|e| anyhow::anyhow!("smoothed design '{}': {e}", out_design.name))?;
    out.write_str(&design_to_toml(&out_design))?;
    out.note_written();
    if matches!(
        res.stop,
        cushion::smooth::SmoothStop::Infeasible | cushion::smooth::SmoothStop::QpFailed
    ) {
        anyhow::bail!("{}: {}", a.design, res.stop.describe());
    }
    Ok(())
}

/// The QP's iteration log and result lines (strip and surface alike).
fn step_log(a: &Args, name: &str, res: &SmoothResult) -> String {
    use std::fmt::Write as _;
    let mut log = String::new();
    let _ = writeln!(
        log,
        "QP thickness stage on '{name}' (λ = {} N²/mm², slope limit {} mm, thickness {}–{} mm)",
        a.lambda, a.slope_limit_mm, a.min_thickness_mm, a.max_thickness_mm
    );
    for s in &res.steps {
        let _ = writeln!(
            log,
            "  step {:2} (at most {:.3} mm per column): {}",
            s.iteration,
            s.trust_mm,
            if s.accepted {
                format!("accepted, PMR {:.4}, merit {:.4} N²", s.pmr, s.merit)
            } else if s.qp_status.is_solved() {
                format!("rejected, {}", s.reason)
            } else {
                s.reason.clone()
            }
        );
    }
    let (i, f) = (&res.initial, &res.final_point);
    let accepted = res.steps.iter().filter(|s| s.accepted).count();
    let _ = writeln!(
        log,
        "result: {}; {accepted} of {} steps accepted{}",
        res.stop.describe(),
        res.steps.len(),
        if accepted == 0 {
            ", the design is unchanged"
        } else {
            ""
        }
    );
    let _ = writeln!(
        log,
        "  PMR {:.4} → {:.4}, CV {:.4} → {:.4}, roughness ‖D t‖ {:.3} → {:.3} mm{}",
        i.pmr,
        f.pmr,
        i.cv,
        f.cv,
        i.roughness_mm,
        f.roughness_mm,
        if a.allow_rougher {
            " (rougher allowed)"
        } else {
            " (never rougher than the input)"
        }
    );
    log
}

/// `cushion smooth` on a surface design: the top layer over the cells the
/// body covers, smoothed in both directions (`smooth::surface`), on the
/// occupant surface of `--occupant` sampled on the design's grid.
fn run_surface(
    a: &Args,
    console: &Console,
    lib: &cushion::materials::MaterialLibrary,
    opts: &SmoothOptions,
) -> anyhow::Result<()> {
    let design = surface_design(&a.design, lib)?;
    let surface = occupant_surface(a.occupant.as_deref(), design.grid)?;
    let res = smooth_surface(&surface, &design, lib, opts)
        .map_err(|e| anyhow::anyhow!("{}: {e}", a.design))?;
    let r = &res.result;
    let mut log = step_log(a, &design.design.name, r);
    let t = &r.final_point.thickness_mm;
    let (lo, hi) = t
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &x| {
            (l.min(x), h.max(x))
        });
    use std::fmt::Write as _;
    let _ = writeln!(
        log,
        "  top-layer thickness over the {} cells under the body: {lo:.2}–{hi:.2} mm",
        t.len()
    );
    console.print(&log)?;
    let (i, f) = (&r.initial, &r.final_point);
    let mut out_design = res.design.clone();
    out_design.design.name = format!("{}-smoothed", design.design.name);
    let comment = format!(
        "{} smoothed by the QP stage over the grid (λ = {} N²/mm², slope ≤ {} mm in both directions): PMR {:.4} → {:.4}, roughness {:.3} → {:.3} mm",
        design.design.name, a.lambda, a.slope_limit_mm, i.pmr, f.pmr, i.roughness_mm, f.roughness_mm
    );
    out_design.design.description = comment.clone();
    cushion::report::finite::check_finite(&out_design.design)
        .map_err(|e| anyhow::anyhow!("smoothed design '{}': {e}", out_design.design.name))?;
    let out = a.out.clone().unwrap_or_else(|| {
        OutputTarget::File(PathBuf::from(format!(
            "out/smooth/{}.toml",
            out_design.design.name
        )))
    });
    out.write_str(&surface_design_toml(&out_design, None, &comment))?;
    out.note_written();
    if matches!(
        r.stop,
        cushion::smooth::SmoothStop::Infeasible | cushion::smooth::SmoothStop::QpFailed
    ) {
        anyhow::bail!("{}: {}", a.design, r.stop.describe());
    }
    Ok(())
}
