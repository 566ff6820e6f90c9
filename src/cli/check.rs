//! `cushion check DESIGN... [--guidelines FILE] [--junit FILE] [--json FILE]
//! [--occupant FILE]... [--materials DIR]`
//!
//! Holds every design to a guideline set (default: the shipped
//! `designs/guidelines/default.toml`). Several `--occupant` files make a
//! population, and each guideline is then judged on its worst occupant.
//! Prints one line per guideline and design; exits 1 when any guideline
//! fails, naming the guideline, the value and the threshold. `-` writes to
//! stdout (the summary then goes to stderr).

use super::common::{design, library};
use super::report::write_out;
use anyhow::Context;
use cushion::guidelines::junit::{junit_xml, TimedCheck};
use cushion::guidelines::{check, CheckContext, CheckReport, Outcome};
use cushion::io::guideline_file::{default_guidelines, load_guidelines};
use cushion::occupant::Occupant;
use std::path::{Path, PathBuf};

/// Raw arguments of `cushion check`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Design files or reference design names (strip or surface designs).
    #[arg(required = true, value_name = "DESIGN")]
    pub designs: Vec<String>,
    /// Guideline file (default: the shipped designs/guidelines/default.toml).
    #[arg(long, value_name = "FILE")]
    pub guidelines: Option<PathBuf>,
    /// Write a JUnit XML report here (- for standard output).
    #[arg(long, value_name = "FILE")]
    pub junit: Option<PathBuf>,
    /// Write the results as JSON here (- for standard output).
    #[arg(long, value_name = "FILE")]
    pub json: Option<PathBuf>,
    /// Occupant file; repeat for a population (default: the embedded reference occupant).
    #[arg(long, value_name = "FILE")]
    pub occupant: Vec<PathBuf>,
    /// Directory of material files (default: the embedded library).
    #[arg(long, value_name = "DIR")]
    pub materials: Option<PathBuf>,
}

/// The terminal lines of `reports`.
pub fn summary(reports: &[CheckReport]) -> String {
    let mut s = String::new();
    for r in reports {
        let failed = r.failures().count();
        s += &format!(
            "{}: {} ({} of {} guidelines of '{}' pass; occupants: {})\n",
            r.design,
            if failed == 0 { "PASS" } else { "FAIL" },
            r.results.len() - failed,
            r.results.len(),
            r.guidelines,
            r.occupants.join(", ")
        );
        for g in &r.results {
            let tag = match g.outcome {
                Outcome::Pass => "pass",
                Outcome::Fail => "FAIL",
                Outcome::NotApplicable => "n/a ",
            };
            s += &format!("  {tag}  {}\n", g.message);
        }
    }
    s
}

/// Runs `cushion check`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let lib = library(args.materials.as_ref())?;
    let guidelines = match &args.guidelines {
        Some(p) => load_guidelines(p)?,
        None => default_guidelines(),
    };
    let surface = |arg: &str| super::simulate_surface::is_surface_design(arg);
    // Strip occupants, read only when a strip design is checked (an
    // occupant surface file is not a strip occupant).
    let occupants: Vec<Occupant> = if args.occupant.is_empty() {
        vec![cushion::io::defaults::reference_occupant()]
    } else if args.designs.iter().all(|d| surface(d)) {
        Vec::new()
    } else {
        args.occupant
            .iter()
            .map(|p| Ok(cushion::io::occupant_file::load_occupant(p)?))
            .collect::<anyhow::Result<_>>()?
    };
    let ctx = CheckContext::new(&occupants, &lib);
    let mut reports = Vec::with_capacity(args.designs.len());
    let mut timing = Vec::with_capacity(args.designs.len());
    for arg in &args.designs {
        let (started, clock) = (chrono::Utc::now(), std::time::Instant::now());
        if surface(arg) {
            // A whole-seat design is held to the guidelines on its occupant
            // surface's contact model (one column per covered cell).
            if args.occupant.len() > 1 {
                anyhow::bail!("--occupant: a surface design is checked for one occupant surface, not a population");
            }
            let sd = super::simulate_surface::surface_design(arg, &lib)?;
            let surf = super::simulate_surface::occupant_surface(
                args.occupant.first().map(|p| p.as_path()),
                sd.grid,
            )
            .with_context(|| format!("{arg}: design '{}'", sd.design.name))?;
            let strip = sd
                .on(&surf)
                .with_context(|| format!("{arg}: design '{}'", sd.design.name))?;
            let one = [surf.occupant.clone()];
            let sctx = CheckContext::new(&one, &lib);
            reports.push(check(&strip, &guidelines, &sctx).with_context(|| arg.clone())?);
        } else {
            let d = design(arg, &lib)?;
            reports.push(check(&d, &guidelines, &ctx).with_context(|| arg.clone())?);
        }
        timing.push((started, clock.elapsed().as_secs_f64()));
    }
    let to_stdout = |p: &Option<PathBuf>| p.as_deref() == Some(Path::new("-"));
    let text = summary(&reports);
    if to_stdout(&args.json) || to_stdout(&args.junit) {
        eprint!("{text}");
    } else {
        print!("{text}");
    }
    if let Some(p) = &args.json {
        let v = if reports.len() == 1 {
            serde_json::to_value(&reports[0])?
        } else {
            serde_json::to_value(&reports)?
        };
        write_out(p, &(serde_json::to_string_pretty(&v)? + "\n"))?;
    }
    if let Some(p) = &args.junit {
        write_out(
            p,
            &junit_xml(
                &reports
                    .iter()
                    .zip(&timing)
                    .map(|(report, &(started, seconds))| TimedCheck {
                        report,
                        started,
                        seconds,
                    })
                    .collect::<Vec<_>>(),
            )
            .with_context(|| format!("{}: cannot write JUnit XML", p.display()))?,
        )?;
    }
    let failed: usize = reports.iter().map(|r| r.failures().count()).sum();
    let total: usize = reports.iter().map(|r| r.results.len()).sum();
    if failed > 0 {
        let mut msg = format!("{failed} of {total} guideline checks failed:\n");
        for r in &reports {
            msg += &r.failures_text();
        }
        anyhow::bail!(msg.trim_end().to_string());
    }
    Ok(())
}
