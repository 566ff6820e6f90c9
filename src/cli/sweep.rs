//! `cushion sweep SCREENED --shard I/N --out DIR [--threads N] [--quiet]`:
//! the nonlinear sweeps of shard `I` of `N` of a screened search (the second
//! phase of a sharded search, docs/scale-out.md).
//!
//! `SCREENED` is the out directory of `cushion merge SHARDS --screen`: its
//! checkpoint holds the whole search up to the fixed nonlinear targets. The
//! shard sweeps the units `u` with `u mod N = I` (unit 0 is the stiff seat,
//! `j + 1` the target `j`) and leaves its checkpoint and `shard.json` in
//! `DIR` for `cushion merge DIR_0 … DIR_{N-1} --out RESULT`, which writes
//! the one-machine result. `cushion search --resume DIR` resumes the shard.

use crate::cli::search::{check_threads, execute, read_checkpoint, Job};
use anyhow::Context;
use cushion::search::shard::{is_screened, sweep_shard, Shard};
use std::path::PathBuf;

/// Arguments of `cushion sweep`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The screened search's folder (`cushion merge … --screen --out SCREENED`).
    #[arg(value_name = "SCREENED")]
    pub screened: PathBuf,
    /// Sweep only shard I of N (0-based) of the nonlinear units.
    #[arg(long, value_name = "I/N", value_parser = Shard::parse)]
    pub shard: Shard,
    /// Output directory of the sweep shard (a folder, so not -).
    #[arg(long)]
    pub out: crate::cli::output::OutputTarget,
    /// Worker threads (default: all cores). The result does not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

/// Runs `cushion sweep`.
pub fn run(a: Args) -> anyhow::Result<()> {
    check_threads(a.threads)?;
    let out = a.out.dir("--out")?.to_path_buf();
    let (path, state) = read_checkpoint(&a.screened, "the screened search's checkpoint")?;
    if !is_screened(&state) {
        anyhow::bail!(
            "{}: not a screened search (stage {}{}); make one with cushion merge SHARD_DIRS… --screen --out {}",
            path.display(),
            state.stage.as_str(),
            if state.shard.is_some() { ", a shard" } else { "" },
            a.screened.display()
        );
    }
    cushion::io::search_folder::manifest::read_screen_manifest(&a.screened, &state)?;
    let lib = crate::cli::common::library(
        state
            .spec
            .materials_dir
            .as_ref()
            .map(PathBuf::from)
            .as_ref(),
    )?;
    let spec = cushion::io::search_spec_file::validate_spec(
        state.spec.clone(),
        &format!("{} (spec)", path.display()),
        &lib,
    )?;
    let shard = a.shard;
    let job = Job {
        out,
        threads: a.threads,
        quiet: a.quiet,
        resuming: false,
        screen_only: false,
        max_memory: None,
    };
    execute(
        &job,
        &spec,
        |setup| {
            let st = sweep_shard(&state, shard);
            setup.check_state(&st).with_context(|| {
                format!(
                    "{}: the inputs at the spec's paths have changed since the search was screened",
                    path.display()
                )
            })?;
            Ok(st)
        },
        Some(shard),
    )
}
