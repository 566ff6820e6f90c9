//! How the strip search (`designs/search-strip.toml`) scales with the size
//! of the material library.
//!
//! Builds the embedded library extended with stiffened variants
//! ([`cushion::materials::variants`]) to 8, 16, 32 and 64 materials, runs
//! the strip search on each (every stage, on all cores) and prints the
//! wall time of each stage, the total and the peak resident memory, as a
//! Markdown table. `--plot FILE` also draws the cost-growth SVG.
//!
//! ```sh
//! cargo run --release --example scale -- [--sizes 8,16,32,64] [--plot docs/scale.svg]
//! ```
//!
//! Each size runs in a child process (this program re-executes itself with
//! `--one N`), so that the peak memory (`VmHWM`) is that size's alone.
//!
//! `--shards N --size M` instead times the sharded search on the M-material
//! library through the command line (`target/release/cushion`, or
//! `CUSHION_BIN`), each step a separate process run one after another: the
//! one-machine run, the family shards `0/N … N-1/N`, the screen merge, the
//! sweep shards, the final merge (and a one-phase merge for comparison), and
//! checks that the merged results equal the one-machine one; `--threads T`
//! gives every process `T` threads (default: all cores), `--repeat R` runs the
//! whole sequence `R` times and times each process by its median (on a
//! shared machine single runs vary by ±10 %).

use cushion::io::defaults::reference_designs;
use cushion::io::search_spec_file::{strip_spec, validate_spec, STRIP_SPEC_TOML};
use cushion::materials::variants::with_stiffer_variants;
use cushion::search::{run_search, Progress, RunOutcome, SearchObserver, SearchSetup, Stage};
use std::time::Instant;

struct Clock {
    stage: Option<(Stage, Instant)>,
    times: Vec<(Stage, f64)>,
}

impl SearchObserver for Clock {
    fn stage_started(&mut self, stage: Stage, total: u64) {
        self.lap();
        eprintln!(
            "  stage {} ({total} units) after {:?}",
            stage.as_str(),
            self.times.iter().map(|t| t.1).sum::<f64>()
        );
        self.stage = Some((stage, Instant::now()));
    }
    fn note(&mut self, text: &str) {
        if std::env::var_os("SCALE_TRACE").is_some() {
            eprintln!("    {text}");
        }
    }
    fn progress(&mut self, p: &Progress) -> cushion::search::Control {
        if std::env::var_os("SCALE_TRACE").is_some() {
            eprintln!("    {} {}/{}", p.stage.as_str(), p.done, p.total);
        }
        cushion::search::Control::Continue
    }
}

impl Clock {
    fn lap(&mut self) {
        if let Some((s, t)) = self.stage.take() {
            self.times.push((s, t.elapsed().as_secs_f64()));
        }
    }
}

fn peak_rss_mib() -> f64 {
    let s = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    s.lines()
        .find(|l| l.starts_with("VmHWM:"))
        .and_then(|l| l.split_whitespace().nth(1))
        .and_then(|v| v.parse::<f64>().ok())
        .unwrap_or(0.0)
        / 1024.0
}

fn one(n: usize) {
    let lib = with_stiffer_variants(&cushion::io::defaults::embedded_library(), n);
    let spec = validate_spec(strip_spec(), "designs/search-strip.toml", &lib)
        .expect("the strip spec is valid");
    let t0 = Instant::now();
    let setup = SearchSetup::new(
        spec,
        lib,
        cushion::io::defaults::reference_occupant(),
        reference_designs(),
    )
    .expect("setup");
    let t_setup = t0.elapsed().as_secs_f64();
    eprintln!("  setup {t_setup:.2} s");
    let mut clock = Clock {
        stage: None,
        times: vec![],
    };
    let mut state = setup.initial_state();
    let out = run_search(&setup, &mut state, &mut clock).expect("search");
    clock.lap();
    let total = t0.elapsed().as_secs_f64();
    let RunOutcome::Finished(r) = out else {
        panic!("interrupted")
    };
    let get = |s: Stage| {
        clock
            .times
            .iter()
            .filter(|x| x.0 == s)
            .map(|x| x.1)
            .sum::<f64>()
    };
    println!(
        "{n}\t{}\t{t_setup:.2}\t{:.2}\t{:.2}\t{:.2}\t{total:.2}\t{:.0}\t{:.6}\t{:.1e}",
        r.certificate.families,
        get(Stage::Exact),
        get(Stage::Static) + get(Stage::Linear) + get(Stage::Smooth),
        get(Stage::Nonlinear),
        peak_rss_mib(),
        r.certificate.best,
        r.certificate.gap
    );
}

/// Runs `bin args` (with `--threads T` if `threads` is set) into a fresh
/// `--out` folder and returns its wall time \[s\]; panics with its stderr
/// if it fails.
fn timed(bin: &std::path::Path, args: &[String], threads: Option<usize>) -> f64 {
    let extra: Vec<String> = threads
        .map(|t| vec!["--threads".into(), t.to_string()])
        .unwrap_or_default();
    if let Some(i) = args.iter().position(|a| a == "--out") {
        let _ = std::fs::remove_dir_all(&args[i + 1]);
    }
    let t = Instant::now();
    let out = std::process::Command::new(bin)
        .args(args)
        .args(&extra)
        .output()
        .expect("run cushion");
    assert!(
        out.status.success(),
        "cushion {}: {}",
        args.join(" "),
        String::from_utf8_lossy(&out.stderr)
    );
    t.elapsed().as_secs_f64()
}

/// The sharded search on the `m`-material library through the command
/// line, every step a separate `cushion` process run one after another:
/// the one-machine run, the `n` family shards, the screen merge, the `n`
/// sweep shards and the final merge; then the one-phase merge of the same
/// family shards. Checks that both merged results equal the one-machine one.
/// Every process gets `--threads T` if `threads` is set (else all cores).
/// The whole sequence runs `repeat` times and each process is timed by its
/// median, so that a slow spell of a shared machine weighs on every
/// process alike.
fn sharded(m: usize, n: usize, threads: Option<usize>, repeat: usize) {
    let timed = |bin: &std::path::Path, args: &[String]| timed(bin, args, threads);
    let bin = std::env::var_os("CUSHION_BIN").map_or_else(
        || std::path::PathBuf::from("target/release/cushion"),
        std::path::PathBuf::from,
    );
    // SCALE_KEEP=DIR keeps the folders there (to look at or profile them).
    let kept = std::env::var_os("SCALE_KEEP").map(std::path::PathBuf::from);
    let temp = tempfile::tempdir().expect("temporary folder");
    let root = kept.unwrap_or_else(|| temp.path().to_path_buf());
    let w = |name: &str| root.join(name).display().to_string();
    std::fs::create_dir(w("lib")).expect("library folder");
    let lib = with_stiffer_variants(&cushion::io::defaults::embedded_library(), m);
    for mat in lib.materials() {
        let text = cushion::io::material_writer::material_toml(
            mat,
            &["scaling variant library (examples/scale.rs)".into()],
        );
        std::fs::write(root.join("lib").join(format!("{}.toml", mat.name)), text)
            .expect("write material");
    }
    // The strip spec, written out: `cushion search` with no spec runs the whole seat.
    std::fs::write(w("strip.toml"), STRIP_SPEC_TOML).expect("write the strip spec");
    let search = |extra: &[&str], out: &str| -> Vec<String> {
        let mut a: Vec<String> = [
            "search",
            &w("strip.toml"),
            "--quiet",
            "--materials",
            &w("lib"),
            "--out",
            out,
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        a.extend(extra.iter().map(|s| s.to_string()));
        a
    };
    let shards: Vec<String> = (0..n).map(|i| w(&format!("shard-{i}"))).collect();
    let sweeps: Vec<String> = (0..n).map(|i| w(&format!("sweep-{i}"))).collect();
    // One pass: (process, wall time) in order.
    let pass = || -> Vec<(String, f64)> {
        let mut t = vec![(
            "one machine".to_string(),
            timed(&bin, &search(&[], &w("one"))),
        )];
        for (i, d) in shards.iter().enumerate() {
            t.push((
                format!("family shard {i}/{n}"),
                timed(&bin, &search(&["--shard", &format!("{i}/{n}")], d)),
            ));
        }
        let mut merge: Vec<String> = ["merge", "--quiet", "--screen", "--out", &w("screen")]
            .iter()
            .map(|s| s.to_string())
            .collect();
        merge.extend(shards.iter().cloned());
        t.push((
            "screen merge (`merge --screen`)".into(),
            timed(&bin, &merge),
        ));
        for (i, d) in sweeps.iter().enumerate() {
            let a: Vec<String> = [
                "sweep",
                "--quiet",
                &w("screen"),
                "--shard",
                &format!("{i}/{n}"),
                "--out",
                d,
            ]
            .iter()
            .map(|s| s.to_string())
            .collect();
            t.push((format!("sweep shard {i}/{n}"), timed(&bin, &a)));
        }
        let mut merge2: Vec<String> = ["merge", "--quiet", "--out", &w("result")]
            .iter()
            .map(|s| s.to_string())
            .collect();
        merge2.extend(sweeps.iter().cloned());
        t.push(("final merge".into(), timed(&bin, &merge2)));
        let mut merge1: Vec<String> = ["merge", "--quiet", "--out", &w("one-phase")]
            .iter()
            .map(|s| s.to_string())
            .collect();
        merge1.extend(shards.iter().cloned());
        t.push((
            "one-phase merge (for comparison)".into(),
            timed(&bin, &merge1),
        ));
        t
    };
    let passes: Vec<Vec<(String, f64)>> = (0..repeat.max(1)).map(|_| pass()).collect();
    let median = |j: usize| {
        let mut v: Vec<f64> = passes.iter().map(|p| p[j].1).collect();
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let t_whole = median(0);
    let row = |what: &str, t: f64| println!("| {what} | {t:.2} | {:.1} % |", 100.0 * t / t_whole);
    println!(
        "| process | wall time [s] (median of {}) | share of the one-machine time |",
        passes.len()
    );
    println!("|---|---|---|");
    let labels: Vec<String> = passes[0].iter().map(|p| p.0.clone()).collect();
    let (screen, last) = (n + 1, 2 * n + 2);
    for (j, label) in labels.iter().enumerate() {
        row(label, median(j));
        if j == last {
            // The merges of the two-phase job, pass by pass.
            let mut both: Vec<f64> = passes.iter().map(|p| p[screen].1 + p[last].1).collect();
            both.sort_by(f64::total_cmp);
            row("both merges", both[both.len() / 2]);
        }
    }
    println!();
    for dir in ["result", "one-phase"] {
        let same = ["ranking.json", "ranking.csv", "pareto.json"]
            .iter()
            .all(|f| {
                std::fs::read(root.join("one").join(f)).ok()
                    == std::fs::read(root.join(dir).join(f)).ok()
            });
        println!(
            "{dir}: ranking.json, ranking.csv and pareto.json equal to the one-machine run's: {}",
            if same { "yes" } else { "NO" }
        );
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if let Some(i) = args.iter().position(|a| a == "--shards") {
        let m = args
            .iter()
            .position(|a| a == "--size")
            .map_or(64, |j| args[j + 1].parse().expect("--size M"));
        let threads = args
            .iter()
            .position(|a| a == "--threads")
            .map(|j| args[j + 1].parse().expect("--threads T"));
        let repeat = args
            .iter()
            .position(|a| a == "--repeat")
            .map_or(1, |j| args[j + 1].parse().expect("--repeat R"));
        sharded(m, args[i + 1].parse().expect("--shards N"), threads, repeat);
        return;
    }
    if let Some(i) = args.iter().position(|a| a == "--one") {
        one(args[i + 1].parse().expect("--one N"));
        return;
    }
    let sizes: Vec<usize> = args
        .iter()
        .position(|a| a == "--sizes")
        .map(|i| {
            args[i + 1]
                .split(',')
                .map(|s| s.parse().expect("sizes"))
                .collect()
        })
        .unwrap_or_else(|| vec![8, 16, 32, 64]);
    let plot = args
        .iter()
        .position(|a| a == "--plot")
        .map(|i| args[i + 1].clone());
    println!("| materials | families | setup [s] | exact stage [s] | static+linear+QP [s] | nonlinear [s] | total [s] | peak memory [MiB] | certified PMR | gap |");
    println!("|---|---|---|---|---|---|---|---|---|---|");
    let mut pts = Vec::new();
    for n in sizes {
        let out = std::process::Command::new(&args[0])
            .args(["--one", &n.to_string()])
            .output()
            .expect("child");
        let line = String::from_utf8_lossy(&out.stdout).trim().to_string();
        let f: Vec<&str> = line.split('\t').collect();
        if f.len() < 10 {
            eprintln!("size {n} failed: {}", String::from_utf8_lossy(&out.stderr));
            continue;
        }
        println!("| {} |", f.join(" | "));
        pts.push((
            n as f64,
            f[6].parse::<f64>().unwrap_or(0.0),
            f[3].parse::<f64>().unwrap_or(0.0),
        ));
    }
    if let Some(p) = plot {
        let series = vec![
            cushion::report::svg::Series {
                label: "total".into(),
                points: pts.iter().map(|p| (p.0, p.1)).collect(),
                markers: true,
            },
            cushion::report::svg::Series {
                label: "exact stage".into(),
                points: pts.iter().map(|p| (p.0, p.2)).collect(),
                markers: true,
            },
        ];
        cushion::report::svg::line_chart(
            std::path::Path::new(&p),
            "Strip search: wall time against library size (2 cores)",
            "materials in the library",
            "wall time [s]",
            &series,
        )
        .expect("plot");
        eprintln!("wrote {p}");
    }
}
