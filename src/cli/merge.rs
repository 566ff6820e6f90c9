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
//!
//! The checkpoints are read in parallel. Every sweep shard holds the family
//! records of its screened state (one per family of the space, nearly all of
//! its checkpoint); they are read from the first shard only, the others
//! without them (their number and everything else still checked).
//!
//! Every finished shard's `shard.json` is read too and must agree with its
//! checkpoint (shard, phase, fingerprints); a missing, damaged or
//! mismatched one is refused naming the file. Both files carry a checksum.

use crate::cli::search::{
    check_threads, execute, read_checkpoint, read_checkpoint_without_families, Job,
};
use anyhow::Context;
use cushion::io::search_folder::manifest::read_shard_manifest;
use cushion::io::search_folder::CHECKPOINT_FILE;
use cushion::search::shard::{merge_shards, Phase, ShardState};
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
    let shards = read_shards(&a.shards, a.threads)?;
    let ShardState {
        label: first,
        state,
        ..
    } = &shards[0];
    if a.screen && Phase::of(state) == Some(Phase::Sweeps) {
        anyhow::bail!("--screen: {first} is a sweep shard, whose search is already screened; merge the sweep shards without --screen");
    }
    let lib = crate::cli::common::library(
        state
            .spec
            .materials_dir
            .as_ref()
            .map(std::path::PathBuf::from)
            .as_ref(),
    )?;
    let spec = cushion::io::search_spec_file::validate_spec(
        state.spec.clone(),
        &format!("{first}/{CHECKPOINT_FILE} (spec)"),
        &lib,
    )?;
    let job = Job {
        out,
        threads: a.threads,
        quiet: a.quiet,
        resuming: false,
        screen_only: a.screen,
        max_memory: None,
    };
    execute(
        &job,
        &spec,
        move |setup| Ok(merge_shards(setup, shards)?),
        None,
    )
}

/// Reads the shards' checkpoints, in parallel on `threads` threads. Sweep
/// shards hold the family records of their screened state, alike in all of
/// them, so those of a merge of sweep shards are read from the first only:
/// the others are read without them, and read again whole if the first turns
/// out to be a family shard. The first unreadable folder in the order given
/// is named.
fn read_shards(dirs: &[PathBuf], threads: Option<usize>) -> anyhow::Result<Vec<ShardState>> {
    use rayon::prelude::*;
    let what = "the shard's checkpoint";
    let whole = |dir: &PathBuf| -> anyhow::Result<ShardState> {
        Ok(ShardState::whole(
            dir.display().to_string(),
            read_checkpoint(dir, what)?.1,
        ))
    };
    let without_families = |dir: &PathBuf| -> anyhow::Result<ShardState> {
        let (_, state, families) = read_checkpoint_without_families(dir, what)?;
        Ok(ShardState {
            label: dir.display().to_string(),
            state,
            families,
        })
    };
    let mut b = rayon::ThreadPoolBuilder::new();
    if let Some(t) = threads {
        b = b.num_threads(t);
    }
    let pool = b.build().context("cannot start the worker threads")?;
    pool.install(|| {
        let read: Vec<anyhow::Result<ShardState>> = dirs
            .par_iter()
            .enumerate()
            .map(|(i, dir)| {
                if i == 0 {
                    whole(dir)
                } else {
                    without_families(dir)
                }
            })
            .collect();
        let mut shards = read
            .into_iter()
            .collect::<anyhow::Result<Vec<ShardState>>>()?;
        if Phase::of(&shards[0].state) != Some(Phase::Sweeps) {
            let rest: Vec<anyhow::Result<ShardState>> = dirs[1..].par_iter().map(whole).collect();
            shards.truncate(1);
            for s in rest {
                shards.push(s?);
            }
        }
        check_manifests(dirs, &shards)?;
        Ok(shards)
    })
}

/// Reads every finished shard's `shard.json` and checks it against the
/// shard's checkpoint (an unfinished shard is refused by the merge itself,
/// with the way to finish it).
fn check_manifests(dirs: &[PathBuf], shards: &[ShardState]) -> anyhow::Result<()> {
    let phase = Phase::of(&shards[0].state);
    for (dir, s) in dirs.iter().zip(shards) {
        let finished = match (phase, s.state.shard) {
            (Some(ph), Some(sh)) => {
                let (done, owned) = s.progress(ph, sh);
                done == owned
            }
            _ => false,
        };
        if finished {
            read_shard_manifest(dir, &s.state)?;
        }
    }
    Ok(())
}
