//! `cushion search [SPEC.toml] [--materials DIR] [--top K] [--seed N]
//! [--threads N] [--shard I/N] [--out DIR] [--resume DIR]`: the design search.
//!
//! With `--shard I/N` the run solves only shard `I`'s families of the exact
//! stage and leaves its checkpoint and `shard.json` in the out directory for
//! `cushion merge` ([`crate::cli::merge`], docs/scale-out.md).
//!
//! Raw flags → a validated spec (file, field and reason in every error) →
//! [`cushion::search::run::run_whole`] on a rayon pool of `--threads` threads,
//! with an indicatif progress bar, Ctrl-C handling and atomic checkpoints in
//! the out directory ([`cushion::io::search_folder`]: locked while written,
//! results staged and renamed into place); then a terminal summary.
//!
//! The CLI parses and configures (flags → a validated spec, its inputs
//! loaded once, the memory limit); `run_whole` runs the whole search (the
//! stages, then the robust stage when the spec names a population); the
//! CLI then writes the folder and prints.

use crate::cli::common;
use anyhow::Context;
use cushion::io::atomic::write_atomic;
use cushion::io::search_folder::checkpoint;
use cushion::io::search_folder::manifest::{manifest_text, ScreenManifest, ShardManifest};
use cushion::io::search_folder::out_dir::OutDir;
pub use cushion::io::search_folder::{CHECKPOINT_FILE, SCREEN_FILE, SHARD_FILE};
use cushion::io::search_spec_file::{
    parse_spec, resolve_paths, validate_spec, DEFAULT_SPEC_NAME, DEFAULT_SPEC_TOML,
};
use cushion::search::run::{run_whole, RunOptions, SearchInputs};
use cushion::search::shard::{Phase, Shard};
use cushion::search::spec::{AssignmentRule, ValidSpec};
use cushion::search::{Control, SearchObserver};
use cushion::search::{Progress, RunOutcome, SearchResult, SearchSetup, SearchState, Stage};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// Arguments of `cushion search`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Search spec (TOML); default: the embedded designs/search-default.toml, the whole seat on every library material (the strip search: designs/search-strip.toml).
    pub spec: Option<PathBuf>,
    /// Material library directory (overrides the spec's materials_dir).
    #[arg(long)]
    pub materials: Option<PathBuf>,
    /// Occupant file (overrides the spec's occupant): a strip occupant, or for a surface spec an occupant surface such as `occupant from-pressure-map` writes.
    #[arg(long, value_name = "FILE")]
    pub occupant: Option<PathBuf>,
    /// Top designs written as design files and drawn (overrides top_k); a strip search also sweeps them nonlinearly, unless fidelity.nonlinear_top_k says otherwise.
    #[arg(long)]
    pub top: Option<usize>,
    /// Seed of the random streams (overrides seed).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Worker threads (default: all cores). The result does not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Run only shard I of N (0-based) of the exact stage, for `cushion merge`.
    #[arg(long, value_name = "I/N", value_parser = Shard::parse)]
    pub shard: Option<Shard>,
    /// Output directory (default out/search; a folder, so not -).
    #[arg(long)]
    pub out: Option<crate::cli::output::OutputTarget>,
    /// Resume the interrupted search (or shard) whose out directory is DIR.
    #[arg(long, value_name = "DIR", conflicts_with_all = ["spec", "materials", "occupant", "top", "seed", "out", "shard"])]
    pub resume: Option<PathBuf>,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Refuse the search when its memory estimate exceeds this, e.g. 4G,
    /// 512M (default: the machine's available memory).
    #[arg(long, value_name = "SIZE", value_parser = parse_memory)]
    pub max_memory: Option<u64>,
}

/// Parses a memory size: a whole number of bytes with an optional suffix
/// K, M, G or T (powers of 1024; `B`, `iB` accepted).
pub fn parse_memory(text: &str) -> Result<u64, String> {
    let t = text.trim();
    let digits = t.find(|c: char| !c.is_ascii_digit()).unwrap_or(t.len());
    let (num, unit) = t.split_at(digits);
    let n: u64 = num
        .parse()
        .map_err(|_| format!("'{text}': expected a size such as 4G, 512M or 1073741824"))?;
    let shift = match unit
        .trim()
        .to_ascii_uppercase()
        .trim_end_matches("IB")
        .trim_end_matches('B')
    {
        "" => 0,
        "K" => 10,
        "M" => 20,
        "G" => 30,
        "T" => 40,
        _ => return Err(format!("'{text}': unknown unit '{unit}'; use K, M, G or T")),
    };
    if n == 0 {
        return Err(format!("'{text}': must be more than 0"));
    }
    n.checked_mul(1 << shift)
        .ok_or_else(|| format!("'{text}': too large"))
}

/// The machine's available memory \[bytes\] (`MemAvailable` of
/// /proc/meminfo; None where there is none).
fn available_memory() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}

/// The process's address-space limit \[bytes\] (`ulimit -v`, RLIMIT_AS;
/// None when unlimited).
fn address_space_limit() -> Option<u64> {
    let mut r = libc::rlimit {
        rlim_cur: 0,
        rlim_max: 0,
    };
    // SAFETY: getrlimit writes the limit into `r`, a valid rlimit.
    let ok = unsafe { libc::getrlimit(libc::RLIMIT_AS, &mut r) } == 0;
    (ok && r.rlim_cur != libc::RLIM_INFINITY).then_some(r.rlim_cur)
}

/// The memory limit of a run: the flag, else the smaller of the machine's
/// available memory and the process's address-space limit.
pub(crate) fn memory_limit(flag: Option<u64>) -> Option<(u64, &'static str)> {
    match flag {
        Some(b) => Some((b, "--max-memory")),
        None => {
            let machine = available_memory().map(|b| (b, "the machine's available memory"));
            let process =
                address_space_limit().map(|b| (b, "the process's memory limit (ulimit -v)"));
            match (machine, process) {
                (Some(m), Some(p)) => Some(if p.0 < m.0 { p } else { m }),
                (m, p) => m.or(p),
            }
        }
    }
}

/// The validated configuration of `cushion search`.
struct Config {
    spec: ValidSpec,
    shard: Option<Shard>,
    out: PathBuf,
    resume: Option<SearchState>,
    threads: Option<usize>,
    quiet: bool,
    max_memory: Option<u64>,
}

fn configure(a: Args) -> anyhow::Result<Config> {
    if let Some(dir) = &a.resume {
        let (path, st) = read_checkpoint(dir, "the checkpoint")?;
        let shard = st.shard;
        let lib = common::library(st.spec.materials_dir.as_ref().map(PathBuf::from).as_ref())?;
        let spec = validate_spec(st.spec.clone(), &format!("{} (spec)", path.display()), &lib)?;
        return Ok(Config {
            spec,
            shard,
            out: dir.clone(),
            resume: Some(st),
            threads: a.threads,
            quiet: a.quiet,
            max_memory: a.max_memory,
        });
    }
    let (text, file) = match &a.spec {
        Some(p) => (
            std::fs::read_to_string(p).with_context(|| format!("{}: cannot read", p.display()))?,
            p.display().to_string(),
        ),
        None => (DEFAULT_SPEC_TOML.to_string(), DEFAULT_SPEC_NAME.to_string()),
    };
    let mut spec = parse_spec(&text, &file)?;
    // Paths in a spec are relative to the spec's own folder.
    if let Some(p) = &a.spec {
        resolve_paths(&mut spec, p);
    }
    if let Some(m) = &a.materials {
        spec.materials_dir = Some(m.display().to_string());
    }
    if let Some(o) = &a.occupant {
        spec.occupant = Some(o.display().to_string());
    }
    if let Some(k) = a.top {
        if k == 0 {
            anyhow::bail!("--top: must be at least 1");
        }
        spec.top_k = k;
        spec.ranking_size = spec.ranking_size.max(k);
    }
    if let Some(s) = a.seed {
        spec.seed = s;
    }
    check_threads(a.threads)?;
    let lib = common::library(spec.materials_dir.as_ref().map(PathBuf::from).as_ref())?;
    let spec = validate_spec(spec, &file, &lib)?;
    if spec.space.is_surface() {
        // The occupant surface and the grid are checked before any work starts.
        cushion::io::surface_search_file::load_search_surface(&spec, &file)?;
    }
    let out = match &a.out {
        Some(o) => o.dir("--out")?.to_path_buf(),
        None => PathBuf::from("out/search"),
    };
    Ok(Config {
        spec,
        shard: a.shard,
        out,
        resume: None,
        threads: a.threads,
        quiet: a.quiet,
        max_memory: a.max_memory,
    })
}

struct CliObserver {
    bar: Option<ProgressBar>,
    stage_clock: Option<(Stage, std::time::Instant)>,
    quiet: bool,
    stop: Arc<AtomicBool>,
    path: PathBuf,
}

impl SearchObserver for CliObserver {
    fn stage_started(&mut self, stage: Stage, total: u64) {
        if let Some(b) = self.bar.take() {
            b.finish_and_clear();
        }
        if let Some((s, t)) = self.stage_clock.take() {
            self.note(&format!(
                "  ({} stage: {:.2} s)",
                s.as_str(),
                t.elapsed().as_secs_f64()
            ));
        }
        self.stage_clock = Some((stage, std::time::Instant::now()));
        let target = if self.quiet {
            ProgressDrawTarget::hidden()
        } else {
            ProgressDrawTarget::stderr()
        };
        let b = ProgressBar::with_draw_target(Some(total), target);
        b.set_style(
            ProgressStyle::with_template(
                "{prefix:>10} [{bar:32}] {pos}/{len} {per_sec} ETA {eta} {msg}",
            )
            .expect("valid template")
            .progress_chars("=> "),
        );
        b.set_prefix(stage.as_str());
        self.bar = Some(b);
    }
    fn progress(&mut self, p: &Progress) -> Control {
        if let Some(b) = &self.bar {
            b.set_position(p.done);
            b.set_message(format!("{} evaluations", p.evaluations));
        }
        if self.stop.load(Ordering::SeqCst) {
            Control::Stop
        } else {
            Control::Continue
        }
    }
    fn checkpoint(&mut self, state: &SearchState) -> Result<(), String> {
        write_atomic(&self.path, &checkpoint::to_json(state)).map_err(|e| e.to_string())
    }
    fn note(&mut self, text: &str) {
        match &self.bar {
            // A hidden bar (stderr not a terminal) prints nothing, not even its lines.
            Some(b) if !self.quiet && !b.is_hidden() => b.println(text),
            _ if !self.quiet => eprintln!("{text}"),
            _ => {}
        }
    }
}

/// Runs `cushion search`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let cfg = configure(args)?;
    let job = Job {
        out: cfg.out.clone(),
        threads: cfg.threads,
        quiet: cfg.quiet,
        resuming: cfg.resume.is_some(),
        screen_only: false,
        max_memory: cfg.max_memory,
    };
    let (spec, shard, resume) = (cfg.spec, cfg.shard, cfg.resume);
    let file = cfg.out.join(CHECKPOINT_FILE);
    execute(
        &job,
        &spec,
        |setup| match resume {
            // Checked here to name the file; the stages check it again.
            Some(st) => match setup.check_state(&st) {
                Ok(()) => Ok(st),
                Err(e) => Err(anyhow::anyhow!("{}: {e}", file.display())),
            },
            None => Ok(setup.initial_state()),
        },
        shard,
    )
}

/// The state checkpointed in `dir` (its `checkpoint.json`), and the file's
/// path for messages; `what` says whose checkpoint it should be.
pub(crate) fn read_checkpoint(dir: &Path, what: &str) -> anyhow::Result<(PathBuf, SearchState)> {
    let path = dir.join(CHECKPOINT_FILE);
    let text =
        std::fs::read(&path).with_context(|| format!("{}: cannot read {what}", path.display()))?;
    let state = checkpoint::from_json(&text, &path.display().to_string())?;
    Ok((path, state))
}

/// [`read_checkpoint`] without the family records
/// ([`checkpoint::from_json_without_families`]): the state with `families`
/// empty, and how many records the file holds.
pub(crate) fn read_checkpoint_without_families(
    dir: &Path,
    what: &str,
) -> anyhow::Result<(PathBuf, SearchState, usize)> {
    let path = dir.join(CHECKPOINT_FILE);
    let text =
        std::fs::read(&path).with_context(|| format!("{}: cannot read {what}", path.display()))?;
    let (state, families) =
        checkpoint::from_json_without_families(&text, &path.display().to_string())?;
    Ok((path, state, families))
}

/// Refuses `--threads 0`.
pub(crate) fn check_threads(threads: Option<usize>) -> anyhow::Result<()> {
    if threads == Some(0) {
        anyhow::bail!("--threads: must be at least 1");
    }
    Ok(())
}

/// Where and how a search (or a merge) runs.
pub(crate) struct Job {
    /// The output folder of the run.
    pub out: PathBuf,
    /// Worker threads (None: all cores).
    pub threads: Option<usize>,
    /// No progress bar or notes.
    pub quiet: bool,
    /// Keep the out directory's checkpoint (a resume).
    pub resuming: bool,
    /// Stop once the nonlinear targets are fixed (`cushion merge --screen`).
    pub screen_only: bool,
    /// `--max-memory` \[bytes\] (None: the machine's available memory).
    pub max_memory: Option<u64>,
}

/// Loads the spec's inputs, runs the whole search of `shard`
/// ([`run_whole`]) on a pool of the job's threads from the state `initial`
/// makes, and writes the locked out directory: the exports when it
/// finishes, `shard.json` when a shard finishes, the checkpoint always.
pub(crate) fn execute(
    job: &Job,
    spec: &ValidSpec,
    initial: impl FnOnce(&SearchSetup) -> anyhow::Result<SearchState> + Send,
    shard: Option<Shard>,
) -> anyhow::Result<()> {
    let (inputs, surface) = load_inputs(spec)?;
    let (occ, lib) = (inputs.occupant.clone(), inputs.library.clone());
    let pool = {
        let mut b = rayon::ThreadPoolBuilder::new();
        if let Some(t) = job.threads {
            b = b.num_threads(t);
        }
        b.build().context("cannot start the worker threads")?
    };
    let out = OutDir::lock(&job.out, job.resuming)?;
    let stop = Arc::new(AtomicBool::new(false));
    {
        let s = stop.clone();
        let _ = ctrlc::set_handler(move || s.store(true, Ordering::SeqCst));
    }
    let started = std::time::Instant::now();
    let mut obs = CliObserver {
        bar: None,
        stage_clock: None,
        quiet: job.quiet,
        stop: stop.clone(),
        path: job.out.join(CHECKPOINT_FILE),
    };
    let options = RunOptions {
        shard,
        screen_only: job.screen_only,
        max_memory: memory_limit(job.max_memory),
    };
    let quiet = job.quiet;
    let resuming = job.resuming;
    // What a shard is doing does not change as it runs.
    let mut manifest = None;
    let run = pool.install(|| {
        run_whole(
            spec,
            inputs,
            options,
            |setup| -> anyhow::Result<SearchState> {
                let state = initial(setup)?;
                manifest = shard.map(|s| ShardManifest::of(setup, s, &state));
                if !quiet {
                    eprintln!("{}", start_line(setup, shard, &state, resuming));
                }
                Ok(state)
            },
            &mut obs,
        )
    })?;
    if let Some(b) = obs.bar.take() {
        b.finish_and_clear();
    }
    if let Some((s, t)) = obs.stage_clock.take() {
        obs.note(&format!(
            "  ({} stage: {:.2} s)",
            s.as_str(),
            t.elapsed().as_secs_f64()
        ));
    }
    let screened = matches!(run.outcome, RunOutcome::Screened)
        .then(|| ScreenManifest::of(&run.setup, &run.state));
    let (outcome, setup, population) = (run.outcome, run.setup, run.population);
    // The setup holds every chain table of the run (hundreds of megabytes
    // and some 10⁵ allocations at 64 materials); freeing them one by one
    // took a tenth of a second, at the end of a process that is about to
    // exit, so they are left to the operating system.
    let setup = std::mem::ManuallyDrop::new(setup);
    match outcome {
        RunOutcome::Interrupted => {
            anyhow::bail!(
                "interrupted; the work done is checkpointed in {}. Continue with: cushion search --resume {}",
                job.out.join(CHECKPOINT_FILE).display(),
                job.out.display()
            )
        }
        RunOutcome::ShardFinished => {
            let manifest = manifest.expect("only a shard finishes as one");
            publish_manifest(&out, SHARD_FILE, &manifest)?;
            println!(
                "{} shard {}/{} of search '{}' finished in {:.1} s: {} of {} {}; wrote {}/{SHARD_FILE} and {CHECKPOINT_FILE}",
                manifest.phase,
                manifest.shard_index,
                manifest.shard_count,
                setup.spec.name,
                started.elapsed().as_secs_f64(),
                manifest.units_in_shard,
                manifest.units_total,
                manifest.phase_units,
                job.out.display()
            );
            Ok(())
        }
        RunOutcome::Screened => {
            let manifest = screened.expect("a screened run has its manifest");
            publish_manifest(&out, SCREEN_FILE, &manifest)?;
            println!(
                "search '{}' screened in {:.1} s: {} nonlinear sweeps left; wrote {}/{SCREEN_FILE} and {CHECKPOINT_FILE}",
                setup.spec.name,
                started.elapsed().as_secs_f64(),
                manifest.sweep_units,
                job.out.display()
            );
            println!(
                "  sweep with: cushion sweep {0} --shard I/N --out DIR_I (I = 0 … N-1), then cushion merge DIR_0 … --out DIR; or finish here: cushion search --resume {0}",
                job.out.display()
            );
            Ok(())
        }
        RunOutcome::Finished(result) => {
            let staging = out.staging()?;
            let mut regions = None;
            match &surface {
                Some(surface) => {
                    if setup.spec.space.assignment == AssignmentRule::Regions {
                        let t = std::time::Instant::now();
                        let r = cushion::search::surface::regions(&setup, &result, surface, 4);
                        if !quiet {
                            eprintln!("  (regions stage: {:.2} s)", t.elapsed().as_secs_f64());
                        }
                        regions = Some(r);
                    }
                    cushion::report::surface_search_export::write_surface_search_folder(
                        &staging,
                        &setup.spec,
                        &result,
                        surface,
                        &lib,
                        regions.as_ref(),
                        population.as_ref(),
                    )?;
                }
                None => cushion::report::search_export::write_search_folder(
                    &staging,
                    &setup.spec,
                    &result,
                    population.as_ref(),
                    &occ,
                    &lib,
                )?,
            }
            out.publish(&staging)?;
            print_summary(
                &result,
                &setup,
                &job.out,
                started.elapsed().as_secs_f64(),
                population.is_some(),
            );
            if let Some(p) = &population {
                print_population(p, &job.out);
            }
            if let Some(r) = &regions {
                print_regions(r, &job.out);
            }
            Ok(())
        }
    }
}

/// Writes `manifest` as `file` into the out directory (staged, then
/// published like every result).
fn publish_manifest(
    out: &OutDir,
    file: &str,
    manifest: &impl serde::Serialize,
) -> anyhow::Result<()> {
    let staging = out.staging()?;
    let text = manifest_text(manifest);
    write_atomic(&staging.join(file), &text)?;
    out.publish(&staging)
}

/// What `cushion search` prints of the regions stage.
fn print_regions(r: &cushion::search::surface::RegionsOutcome, out: &Path) {
    match (&r.best, r.gap) {
        (Some(b), Some(gap)) => println!(
            "regions (at most {} pieces per layer, each at least {} mm across): best found static PMR {:.4}, per-cell lower bound {:.4}, gap {:.4} ({}); wrote {}/designs/regions.toml and regions.json",
            r.max_pieces,
            r.min_piece_mm,
            b.static_pmr,
            r.per_cell_lower_bound,
            gap,
            r.method,
            out.display()
        ),
        _ => println!(
            "regions: no feasible regions design found ({}); per-cell lower bound {:.4}; wrote {}/regions.json",
            r.method,
            r.per_cell_lower_bound,
            out.display()
        ),
    }
}

/// The spec's inputs, loaded ([`cushion::io::search_inputs::load_search_inputs`]).
pub(crate) fn load_inputs(
    spec: &ValidSpec,
) -> anyhow::Result<(SearchInputs, Option<cushion::surface::OccupantSurface>)> {
    Ok(cushion::io::search_inputs::load_search_inputs(spec)?)
}

/// [`count_text`] of `x`, or `10^L` from its `log10` when `x` is beyond a float.
fn designs_text(x: f64, log10: Option<f64>) -> String {
    match log10 {
        Some(l) if !x.is_finite() => format!("10^{l:.1}"),
        _ => count_text(x),
    }
}

/// A count of designs as people read it: whole numbers below a million
/// with thousands separators, larger ones as "2.85 × 10^14".
pub fn count_text(x: f64) -> String {
    if !x.is_finite() || x < 0.0 {
        return format!("{x}");
    }
    if x < 1e6 {
        let digits = format!("{}", x.round() as u64);
        let mut out = String::new();
        for (i, c) in digits.chars().enumerate() {
            if i > 0 && (digits.len() - i) % 3 == 0 {
                out.push(',');
            }
            out.push(c);
        }
        return out;
    }
    let e = x.log10().floor() as i32;
    let m = x / 10f64.powi(e);
    // 9.996e14 rounds to 10.00: carry into the exponent.
    let (m, e) = if (m * 100.0).round() >= 1000.0 {
        (m / 10.0, e + 1)
    } else {
        (m, e)
    };
    format!("{m:.2} × 10^{e}")
}

/// The line a run starts with: the space, the shard's part, the threads.
fn start_line(
    setup: &SearchSetup,
    shard: Option<Shard>,
    state: &SearchState,
    resuming: bool,
) -> String {
    let part = match shard {
        None => String::new(),
        Some(s) => {
            let m = ShardManifest::of(setup, s, state);
            if Phase::of(state) == Some(Phase::Sweeps) {
                format!(
                    " (sweep shard {}/{}: {} of {} sweeps)",
                    m.shard_index, m.shard_count, m.units_in_shard, m.units_total
                )
            } else {
                format!(
                    " ({} in shard {}/{})",
                    m.units_in_shard, m.shard_index, m.shard_count
                )
            }
        }
    };
    let (designs, too_tall) = setup.designs_in_space;
    let log10 = cushion::search::surface::designs_log10(setup);
    let tall = if too_tall > 0.0 {
        format!(
            ", {} more exceed the height limit",
            designs_text(too_tall, log10.map(|l| l.1))
        )
    } else {
        String::new()
    };
    format!(
        "search '{}': {} families{}, {} designs{}; {} threads{}",
        setup.spec.name,
        setup.families.len(),
        part,
        designs_text(designs, log10.map(|l| l.0)),
        tall,
        rayon::current_num_threads(),
        if resuming {
            format!(", resuming at stage {}", state.stage.as_str())
        } else {
            String::new()
        }
    )
}

/// Which design of a population search to build, and why, in one line
/// (the terminal and the report say the same).
pub fn build_advice(p: &cushion::search::robust::PopulationOutcome) -> String {
    cushion::report::search_export::population_build_advice(p)
}

fn print_population(p: &cushion::search::robust::PopulationOutcome, out: &Path) {
    let c = &p.certificate;
    let f = |v: Option<f64>| v.map_or("-".to_string(), |x| format!("{x:.5}"));
    println!(
        "population '{}' ({}): best {}, lower bound {}, certified gap {} (target {:.0e}; branch and bound over every member, {} nodes, {} designs solved for every member{})",
        p.population,
        c.objective,
        f(c.best),
        f(c.lower_bound),
        c.gap.map_or("-".into(), |g| format!("{g:.2e}")),
        c.gap_target,
        c.nodes,
        c.designs_solved,
        if c.complete {
            ""
        } else {
            "; stopped at population.max_nodes before the target"
        }
    );
    println!("  {}", build_advice(p));
    println!(
        "wrote {}/population.json, population.csv, plots/population.svg",
        out.display()
    );
}

fn print_summary(
    r: &SearchResult,
    setup: &SearchSetup,
    out: &Path,
    seconds: f64,
    population: bool,
) {
    let s = &r.summary;
    let c = &r.certificate;
    let lib = &setup.evaluator.library;
    println!("search '{}' finished in {seconds:.1} s", r.name);
    println!(
        "  exact stage: of {} families, {} were solved to optimality and {} ruled out (proven worse), covering {} designs; best static PMR {:.5}, proven lower bound {:.5}, gap {:.1e}",
        c.families, c.families_solved, c.families_pruned, designs_text(c.designs_in_space, c.designs_log10.map(|l| l.0)), c.best, c.lower_bound, c.gap
    );
    println!(
        "  {} candidates re-solved, {} linearised, {} swept nonlinearly",
        s.static_evaluations, s.linear_evaluations, s.nonlinear_attempted
    );
    if s.static_infeasible > 0 {
        let v: Vec<String> = s
            .static_violations
            .iter()
            .map(|(k, n)| format!("{k}: {n}"))
            .collect();
        println!(
            "  {} candidates violated a constraint at full static fidelity: {}",
            s.static_infeasible,
            v.join(", ")
        );
    }
    if s.nonlinear_failed > 0 {
        println!("  nonlinear sweep failed for {} of {} top designs: linear fidelity kept (see notes in ranking.json)", s.nonlinear_failed, s.nonlinear_attempted);
    }
    let names = lib.names();
    if let Some(best) = r.ranking.first() {
        let e = &best.evaluation;
        let (o, d) = (&e.objectives.statics, e.objectives.dynamics.as_ref());
        println!(
            "best design{}: {}, score {:.4} at {} fidelity",
            if population {
                " for the reference occupant alone (not the one to build for the population: see below)"
            } else {
                ""
            },
            best.family,
            e.score,
            e.fidelity.as_str()
        );
        println!(
            "  static PMR {:.3}, CV {:.3}, sink {:.1} mm, pelvis {:.1} mm above the plate, resonance {}, peak dynamic force {}",
            o.static_pmr,
            o.static_cv,
            o.sink_mm,
            o.pelvis_height_mm,
            d.map_or("-".into(), |d| format!("{:.2} Hz", d.resonance_hz)),
            d.map_or("-".into(), |d| format!("{:.2} N per m/s²", d.peak_force_n_per_ms2))
        );
        let up: Vec<&str> = e
            .candidate
            .upper_materials
            .iter()
            .map(|&m| names[m as usize].as_str())
            .collect();
        if setup.spec.space.is_surface() {
            let count = |m: &[u16]| -> String {
                let mut c: std::collections::BTreeMap<&str, usize> = Default::default();
                for &i in m {
                    *c.entry(names[i as usize].as_str()).or_default() += 1;
                }
                c.iter()
                    .map(|(n, k)| format!("{n} {k}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            println!(
                "  upper layer, cells under the body: {} (map: {}/{})",
                count(&e.candidate.upper_materials),
                out.display(),
                cushion::report::search_export::design_file_name(best.rank)
            );
            if let Some(l) = &e.candidate.lower {
                println!(
                    "  lower layer, cells under the body: {}",
                    count(&l.materials)
                );
            }
        } else {
            println!("  upper layer, columns 1..{}: {}", up.len(), up.join(" "));
        }
        if let Some(l) = e
            .candidate
            .lower
            .as_ref()
            .filter(|_| !setup.spec.space.is_surface())
        {
            let lo: Vec<&str> = l
                .materials
                .iter()
                .map(|&m| names[m as usize].as_str())
                .collect();
            println!("  lower layer, columns 1..{}: {}", lo.len(), lo.join(" "));
        }
        if let Some(sh) = r.references.iter().find(|(n, _)| n == "shaped-3mat") {
            println!(
                "  vs the paper's best (shaped-3mat): PMR {:.3} vs {:.3}, score {:.4} vs {:.4}",
                o.static_pmr, sh.1.objectives.statics.static_pmr, e.score, sh.1.score
            );
        }
        println!(
            "  stiff seat: resonance {:.2} Hz, peak {:.2} N per m/s², PMR {:.2}",
            s.stiff.resonance_hz, s.stiff.peak_force_n_per_ms2, s.stiff.static_pmr
        );
    } else {
        println!("no feasible design found: every candidate violated a constraint");
    }
    if !s.representative_materials.is_empty() {
        println!(
            "  note: the ranking rests on representative material data ({}), not on measurements",
            s.representative_materials.join(", ")
        );
    }
    for rec in &r.smooth {
        match (&rec.error, rec.stop, rec.pmr_before, rec.pmr_after, rec.cv_before, rec.cv_after) {
            (Some(e), ..) => println!("  QP stage failed: {e}"),
            (None, Some(stop), Some(p0), Some(p1), Some(c0), Some(c1)) => println!(
                "  QP stage: PMR {p0:.3} → {p1:.3}, CV {c0:.3} → {c1:.3}, {} of {} steps accepted; {}",
                rec.accepted_steps, rec.iterations, stop.describe()
            ),
            _ => {}
        }
    }
    println!(
        "wrote {}/ranking.json, ranking.csv, pareto.json, designs/, plots/, {CHECKPOINT_FILE}",
        out.display()
    );
}
