//! `search` and `resume`: the design search of a spec
//! ([`cushion::search::run::run_whole`], as `cushion search` runs it) on a
//! worker thread, with the interpreter's lock released. The calling thread
//! wakes every 50 ms to let Python see signals: on Ctrl-C the search is
//! asked to stop, checkpoints its state and `SearchInterrupted` (a
//! `KeyboardInterrupt`) names the folder to resume from.

use crate::errors::{input_error, raise, raise_with, Failure};
use cushion::io::search_folder::checkpoint;
use cushion::io::atomic::write_atomic;
use cushion::io::search_folder::out_dir::OutDir;
use cushion::io::search_folder::CHECKPOINT_FILE;
use cushion::io::search_spec_file::{
    parse_spec, resolve_paths, validate_spec, STRIP_SPEC_NAME, STRIP_SPEC_TOML,
};
use cushion::io::{defaults, InputError};
use cushion::search::run::{run_whole, RunOptions, SearchInputs};
use cushion::search::spec::{SearchSpec, ValidSpec};
use cushion::search::{Control, Progress, RunOutcome, SearchObserver, SearchState, Stage};
use pyo3::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// How progress is shown.
enum ProgressSink {
    /// Not at all.
    Quiet,
    /// One line per stage on standard error, updated at most twice a second.
    Stderr { last: Option<Instant> },
    /// A Python callable `f(stage, done, total, evaluations)`.
    Callback(Py<PyAny>),
}

/// The search's observer: progress, the stop flag, checkpoints.
struct Observer {
    progress: ProgressSink,
    stop: Arc<AtomicBool>,
    /// Where checkpoints go (None: kept in memory only).
    checkpoint: Option<PathBuf>,
    /// An exception raised by the progress callback (the search stops).
    callback_error: Option<PyErr>,
}

impl SearchObserver for Observer {
    fn stage_started(&mut self, stage: Stage, total: u64) {
        if let ProgressSink::Stderr { last } = &mut self.progress {
            if last.is_some() {
                eprintln!();
            }
            eprint!("\r{:>10}: 0/{total}", stage.as_str());
            *last = Some(Instant::now());
        }
    }
    fn progress(&mut self, p: &Progress) -> Control {
        match &mut self.progress {
            ProgressSink::Quiet => {}
            ProgressSink::Stderr { last } => {
                let due = last.is_none_or(|t| t.elapsed() >= Duration::from_millis(500));
                if due || p.done == p.total {
                    eprint!(
                        "\r{:>10}: {}/{} ({} evaluations)",
                        p.stage.as_str(),
                        p.done,
                        p.total,
                        p.evaluations
                    );
                    *last = Some(Instant::now());
                }
            }
            ProgressSink::Callback(f) => {
                let r = Python::attach(|py| {
                    f.call1(py, (p.stage.as_str(), p.done, p.total, p.evaluations))
                        .map(drop)
                });
                if let Err(e) = r {
                    self.callback_error = Some(e);
                    self.stop.store(true, Ordering::SeqCst);
                }
            }
        }
        if self.stop.load(Ordering::SeqCst) {
            Control::Stop
        } else {
            Control::Continue
        }
    }
    fn checkpoint(&mut self, state: &SearchState) -> Result<(), String> {
        match &self.checkpoint {
            Some(p) => write_atomic(p, &checkpoint::to_json(state)).map_err(|e| e.to_string()),
            None => Ok(()),
        }
    }
    fn note(&mut self, text: &str) {
        if let ProgressSink::Stderr { last } = &mut self.progress {
            if last.take().is_some() {
                eprintln!();
            }
            eprintln!("{text}");
        }
    }
}

/// A finished or stopped run, as the calling thread gets it.
enum Ended {
    /// The ranking file's JSON, and the population outcome's.
    Finished(String, Option<String>),
    /// Stopped; the state to resume from.
    Interrupted(Box<SearchState>),
}

/// The spec's inputs, loaded as `cushion search` loads them (strip and
/// surface specs alike).
fn load_inputs(spec: &SearchSpec) -> Result<SearchInputs, InputError> {
    Ok(cushion::io::search_inputs::load_search_inputs(spec)?.0)
}

/// The spec of a `spec` argument: None (the embedded strip spec,
/// `designs/search-strip.toml`: the package searches strips, and
/// `cushion search`'s default is the whole seat), a path to a spec file (its
/// paths relative to its folder), or TOML text made from a dict by the
/// Python side (`kind == "toml"`).
fn spec_from(py: Python<'_>, spec: Option<&Bound<'_, PyAny>>) -> PyResult<(SearchSpec, String)> {
    let parse = |text: &str, file: &str| {
        parse_spec(text, file)
            .map(|s| (s, file.to_string()))
            .map_err(|e| input_error(py, &e))
    };
    let Some(s) = spec.filter(|s| !s.is_none()) else {
        return parse(STRIP_SPEC_TOML, STRIP_SPEC_NAME);
    };
    if let Ok((kind, text)) = s.extract::<(String, String)>() {
        if kind == "toml" {
            return parse(&text, "<spec dict>");
        }
    }
    let p: PathBuf = s.extract()?;
    let text = cushion::io::read_text(&p).map_err(|e| input_error(py, &e))?;
    let (mut spec, file) = parse(&text, &p.display().to_string())?;
    resolve_paths(&mut spec, &p);
    Ok((spec, file))
}

/// Runs the search of `spec` from `initial` (None: a fresh state), writing
/// checkpoints and, when it finishes, the results into `out` (None: no
/// files). Returns the ranking's JSON and the population outcome's.
fn run(
    py: Python<'_>,
    spec: ValidSpec,
    initial: Option<SearchState>,
    out: Option<PathBuf>,
    progress: Option<&Bound<'_, PyAny>>,
    threads: Option<usize>,
) -> PyResult<(String, Option<String>)> {
    let inputs = load_inputs(&spec).map_err(|e| input_error(py, &e))?;
    let sink = match progress {
        None => ProgressSink::Stderr { last: None },
        Some(p) if p.is_callable() => ProgressSink::Callback(p.clone().unbind()),
        Some(p) if p.is_truthy()? => ProgressSink::Stderr { last: None },
        Some(_) => ProgressSink::Quiet,
    };
    if threads == Some(0) {
        return Err(raise(py, "InputError", "threads: must be at least 1"));
    }
    let resuming = initial.is_some();
    let locked = match &out {
        Some(dir) => Some(
            OutDir::lock(dir, resuming).map_err(|e| raise(py, "SearchError", &format!("{e:#}")))?,
        ),
        None => None,
    };
    let stop = Arc::new(AtomicBool::new(false));
    let mut obs = Observer {
        progress: sink,
        stop: stop.clone(),
        checkpoint: out.as_ref().map(|d| d.join(CHECKPOINT_FILE)),
        callback_error: None,
    };
    let out_for_thread = out.clone();
    let worker = move || -> Result<Ended, Failure> {
        let pool = {
            let mut b = rayon::ThreadPoolBuilder::new();
            if let Some(t) = threads {
                b = b.num_threads(t);
            }
            b.build()
                .map_err(|e| Failure::Search(format!("cannot start the worker threads: {e}")))?
        };
        let (occ, lib) = (inputs.occupant.clone(), inputs.library.clone());
        let run = pool.install(|| {
            run_whole(
                &spec,
                inputs,
                RunOptions::default(),
                |setup| -> Result<SearchState, Failure> {
                    match initial {
                        Some(st) => {
                            setup
                                .check_state(&st)
                                .map_err(|e| Failure::Search(e.to_string()))?;
                            Ok(st)
                        }
                        None => Ok(setup.initial_state()),
                    }
                },
                &mut obs,
            )
        });
        if let ProgressSink::Stderr { last: Some(_) } = obs.progress {
            eprintln!();
        }
        if let Some(e) = obs.callback_error.take() {
            return Err(Failure::Python(e));
        }
        let run = run?;
        match run.outcome {
            RunOutcome::Finished(result) => {
                if let (Some(dir), Some(locked)) = (&out_for_thread, &locked) {
                    let staging = locked
                        .staging()
                        .map_err(|e| Failure::Search(format!("{e:#}")))?;
                    cushion::report::search_export::write_search_folder(
                        &staging,
                        &run.setup.spec,
                        &result,
                        run.population.as_ref(),
                        &occ,
                        &lib,
                    )
                    .map_err(|e| Failure::Search(format!("{}: {e:#}", dir.display())))?;
                    locked
                        .publish(&staging)
                        .map_err(|e| Failure::Search(format!("{e:#}")))?;
                }
                let file = cushion::report::search_export::ranking_file(
                    &result,
                    &occ,
                    &lib,
                    run.setup.spec.top_k,
                );
                let ranking = serde_json::to_string(&file)
                    .map_err(|e| Failure::Search(format!("cannot serialise the ranking: {e}")))?;
                let population = run
                    .population
                    .as_ref()
                    .map(serde_json::to_string)
                    .transpose()
                    .map_err(|e| Failure::Search(format!("cannot serialise the population: {e}")))?;
                Ok(Ended::Finished(ranking, population))
            }
            RunOutcome::Interrupted => Ok(Ended::Interrupted(Box::new(run.state))),
            RunOutcome::ShardFinished | RunOutcome::Screened => Err(Failure::Search(
                "the search stopped at a shard's or a screen's end; run shards with `cushion search --shard`"
                    .into(),
            )),
        }
    };
    let handle = std::thread::Builder::new()
        .name("cushion-search".into())
        .spawn(worker)
        .map_err(|e| {
            raise(
                py,
                "SearchError",
                &format!("cannot start the search thread: {e}"),
            )
        })?;
    let mut signal: Option<PyErr> = None;
    while !handle.is_finished() {
        py.detach(|| {
            let t0 = Instant::now();
            while !handle.is_finished() && t0.elapsed() < Duration::from_millis(50) {
                std::thread::sleep(Duration::from_millis(2));
            }
        });
        if signal.is_none() {
            if let Err(e) = py.check_signals() {
                stop.store(true, Ordering::SeqCst);
                signal = Some(e);
            }
        }
    }
    let ended = py
        .detach(|| handle.join())
        .map_err(|_| raise(py, "SearchError", "the search thread panicked"))?;
    match ended {
        Ok(Ended::Finished(ranking, population)) => {
            // A signal that came as the search finished is not lost.
            if let Some(e) = signal {
                return Err(e);
            }
            Ok((ranking, population))
        }
        Ok(Ended::Interrupted(state)) => {
            let dir = match &out {
                Some(d) => d.clone(),
                None => {
                    // No out folder: the checkpoint goes to a fresh temporary one.
                    let d = std::env::temp_dir().join(format!(
                        "cushion-search-{}-{}",
                        std::process::id(),
                        std::time::SystemTime::now()
                            .duration_since(std::time::UNIX_EPOCH)
                            .map_or(0, |t| t.as_millis())
                    ));
                    std::fs::create_dir_all(&d).map_err(|e| {
                        raise(
                            py,
                            "SearchError",
                            &format!("{}: cannot create: {e}", d.display()),
                        )
                    })?;
                    let p = d.join(CHECKPOINT_FILE);
                    write_atomic(&p, &checkpoint::to_json(&state)).map_err(|e| {
                        raise(
                            py,
                            "SearchError",
                            &format!("{}: cannot write: {e}", p.display()),
                        )
                    })?;
                    d
                }
            };
            let why = match &signal {
                Some(_) => "interrupted",
                None => "stopped",
            };
            let dir_obj = dir.clone().into_pyobject(py)?.into_any().unbind();
            Err(raise_with(
                py,
                "SearchInterrupted",
                &format!(
                    "{why}; the work done is checkpointed in {}. Continue with: cushion.resume({:?}) (or cushion search --resume {})",
                    dir.join(CHECKPOINT_FILE).display(),
                    dir.display().to_string(),
                    dir.display()
                ),
                &[("checkpoint_dir", dir_obj)],
            ))
        }
        Err(e) => Err(signal.unwrap_or_else(|| e.into_py(py))),
    }
}

/// Runs the design search of `spec` (None: the embedded strip spec; a
/// path to a spec file; or `("toml", text)`), writing the out folder of
/// `cushion search` into `out` when given. Returns the JSON of
/// `ranking.json` and of the population outcome (None: no population).
#[pyfunction]
#[pyo3(signature = (spec = None, out = None, progress = None, threads = None))]
fn search_json(
    py: Python<'_>,
    spec: Option<&Bound<'_, PyAny>>,
    out: Option<PathBuf>,
    progress: Option<&Bound<'_, PyAny>>,
    threads: Option<usize>,
) -> PyResult<(String, Option<String>)> {
    let (spec, file) = spec_from(py, spec)?;
    let lib = defaults::library_or_embedded(spec.materials_dir.as_deref().map(Path::new))
        .map_err(|e| input_error(py, &e))?;
    let spec = validate_spec(spec, &file, &lib).map_err(|e| input_error(py, &e))?;
    strip_only(py, &spec, &file)?;
    run(py, spec, None, out, progress, threads)
}

/// Refuses a surface spec: its folder (surface designs, regions, pieces)
/// is written by `cushion search`, not by this package.
fn strip_only(py: Python<'_>, spec: &SearchSpec, file: &str) -> PyResult<()> {
    if spec.space.is_surface() {
        return Err(input_error(
            py,
            &InputError::Field {
                file: file.to_string(),
                field: "space.surface".into(),
                reason: "a surface search runs from the command line (`cushion search SPEC`), which writes its surface designs; the Python package searches strips".into(),
            },
        ));
    }
    Ok(())
}

/// Resumes the interrupted search whose out folder (or checkpoint folder)
/// is `out`; returns what `search_json` returns.
#[pyfunction]
#[pyo3(signature = (out, progress = None, threads = None))]
fn resume_json(
    py: Python<'_>,
    out: PathBuf,
    progress: Option<&Bound<'_, PyAny>>,
    threads: Option<usize>,
) -> PyResult<(String, Option<String>)> {
    let path = out.join(CHECKPOINT_FILE);
    let text = std::fs::read(&path).map_err(|e| {
        input_error(
            py,
            &InputError::Read {
                file: path.display().to_string(),
                reason: e.to_string(),
            },
        )
    })?;
    let state = checkpoint::from_json(&text, &path.display().to_string())
        .map_err(|e| raise(py, "SearchError", &e.to_string()))?;
    if state.shard.is_some() {
        return Err(raise(
            py,
            "SearchError",
            &format!(
                "{}: the checkpoint of a shard; resume it with `cushion search --resume`",
                path.display()
            ),
        ));
    }
    let lib = defaults::library_or_embedded(state.spec.materials_dir.as_deref().map(Path::new))
        .map_err(|e| input_error(py, &e))?;
    let spec = validate_spec(
        state.spec.clone(),
        &format!("{} (spec)", path.display()),
        &lib,
    )
    .map_err(|e| input_error(py, &e))?;
    strip_only(py, &spec, &format!("{} (spec)", path.display()))?;
    run(py, spec, Some(state), Some(out), progress, threads)
}

/// Registers the functions of this file.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(search_json, m)?)?;
    m.add_function(wrap_pyfunction!(resume_json, m)?)?;
    Ok(())
}
