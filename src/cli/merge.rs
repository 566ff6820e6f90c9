//! `cushion merge DIR_0 … DIR_{N-1} --out DIR [--screen] [--threads N] [--quiet]`:
//! puts the shards of a search together (docs/scale-out.md).
//!
//! Each shard folder holds the checkpoint of `cushion search --shard I/N`
//! (family shards) or of `cushion sweep SCREENED --shard I/N` (sweep
//! shards). With `--screen`, a merge of family shards stops once the
//! nonlinear targets are fixed and leaves a screened state for
//! `cushion sweep` ([`crate::cli::sweep`]).
//! The merge reads them, rebuilds the whole search's setup from the spec
//! they record (its material library and occupant are loaded again and
//! must still have the shards' fingerprints), refuses shards of another
//! spec, library or occupant, duplicates and missing shards, naming the
//! folder or the shard, and then runs the rest of the pipeline into `--out`
//! exactly as a one-machine search would: the result files are byte for
//! byte those of `cushion search SPEC --out DIR`.

use crate::cli::search::{check_threads, execute, read_checkpoint, Job};
use crate::search::checkpoint::CHECKPOINT_FILE;
use crate::search::shard::merge_states;
use std::path::PathBuf;

/// Arguments of `cushion merge`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The shard folders (`cushion search --shard I/N --out DIR_I`), in any order.
    #[arg(required = true, value_name = "SHARD_DIR")]
    pub shards: Vec<PathBuf>,
    /// Output directory of the merged search (a folder, so not -).
    #[arg(long)]
    pub out: crate::cli::output::OutputTarget,
    /// Worker threads (default: all cores). The result does not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Stop once the nonlinear targets are fixed, leaving the sweeps to
    /// `cushion sweep` (the first merge of a two-phase job; family shards only).
    #[arg(long)]
    pub screen: bool,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

/// Runs `cushion merge`.
pub fn run(a: Args) -> anyhow::Result<()> {
    check_threads(a.threads)?;
    let out = a.out.dir("--out")?.to_path_buf();
    let mut shards = Vec::new();
    for dir in &a.shards {
        let (_, state) = read_checkpoint(dir, "the shard's checkpoint")?;
        shards.push((dir.display().to_string(), state));
    }
    let (first, state) = &shards[0];
    if a.screen && crate::search::shard::Phase::of(state) == Some(crate::search::shard::Phase::Sweeps) {
        anyhow::bail!("--screen: {first} is a sweep shard, whose search is already screened; merge the sweep shards without --screen");
    }
    let lib = crate::cli::common::library(state.spec.materials_dir.as_ref().map(std::path::PathBuf::from).as_ref())?;
    let spec = crate::io::search_spec_file::validate_spec(state.spec.clone(), &format!("{first}/{CHECKPOINT_FILE} (spec)"), &lib)?;
    let job = Job { out, threads: a.threads, quiet: a.quiet, resuming: false, screen_only: a.screen };
    execute(&job, &spec, |setup| Ok(merge_states(setup, &shards)?), None)
}
