//! How the default search scales with the size of the material library.
//!
//! Builds the embedded library extended with stiffened variants
//! ([`cushion::materials::variants`]) to 8, 16, 32 and 64 materials, runs
//! the default search on each (every stage, on all cores) and prints the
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
//! library: the one-machine run, then shards `0/N … N-1/N` one after
//! another (each with its own setup, as on separate machines), then the
//! merge, and checks that the merged ranking equals the one-machine one.

use cushion::io::defaults::reference_designs;
use cushion::materials::variants::with_stiffer_variants;
use cushion::io::search_spec_file::{default_spec, validate_spec};
use cushion::search::{run_search, Progress, RunOutcome, SearchObserver, SearchSetup, Stage};
use std::time::Instant;

struct Clock {
    stage: Option<(Stage, Instant)>,
    times: Vec<(Stage, f64)>,
}

impl SearchObserver for Clock {
    fn stage_started(&mut self, stage: Stage, total: u64) {
        self.lap();
        eprintln!("  stage {} ({total} units) after {:?}", stage.as_str(), self.times.iter().map(|t| t.1).sum::<f64>());
        self.stage = Some((stage, Instant::now()));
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
    s.lines().find(|l| l.starts_with("VmHWM:")).and_then(|l| l.split_whitespace().nth(1)).and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.0) / 1024.0
}

fn one(n: usize) {
    let lib = with_stiffer_variants(&cushion::io::defaults::embedded_library(), n);
    let spec = validate_spec(default_spec(), "designs/search-default.toml", &lib).expect("the default spec is valid");
    let t0 = Instant::now();
    let setup = SearchSetup::new(spec, lib, cushion::io::defaults::reference_occupant(), reference_designs()).expect("setup");
    let t_setup = t0.elapsed().as_secs_f64();
    eprintln!("  setup {t_setup:.2} s");
    let mut clock = Clock { stage: None, times: vec![] };
    let mut state = setup.initial_state();
    let out = run_search(&setup, &mut state, &mut clock).expect("search");
    clock.lap();
    let total = t0.elapsed().as_secs_f64();
    let RunOutcome::Finished(r) = out else { panic!("interrupted") };
    let get = |s: Stage| clock.times.iter().filter(|x| x.0 == s).map(|x| x.1).sum::<f64>();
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

fn finished(setup: &SearchSetup, mut state: cushion::search::SearchState) -> cushion::search::SearchResult {
    match run_search(setup, &mut state, &mut cushion::search::NoObserver).expect("search") {
        RunOutcome::Finished(r) => *r,
        _ => panic!("not finished"),
    }
}

fn sharded(m: usize, n: usize) {
    use cushion::search::shard::{merge_states, Shard};
    let lib = with_stiffer_variants(&cushion::io::defaults::embedded_library(), m);
    let occ = cushion::io::defaults::reference_occupant();
    let build = |shard: Option<Shard>| SearchSetup::for_shard(validate_spec(default_spec(), "designs/search-default.toml", &lib).expect("the default spec is valid"), lib.clone(), occ.clone(), reference_designs(), shard).expect("setup");
    let t0 = Instant::now();
    let whole = build(None);
    let straight = finished(&whole, whole.initial_state());
    let t_whole = t0.elapsed().as_secs_f64();
    println!("| shard | wall time [s] | share of the one-machine time |");
    println!("|---|---|---|");
    println!("| one machine ({} families) | {t_whole:.2} | 100 % |", whole.families.len());
    let mut states = Vec::new();
    let mut slowest = 0.0f64;
    for i in 0..n {
        let t = Instant::now();
        let s = build(Some(Shard { index: i, count: n }));
        let mut st = s.initial_state();
        assert_eq!(run_search(&s, &mut st, &mut cushion::search::NoObserver).expect("shard"), RunOutcome::ShardFinished);
        let dt = t.elapsed().as_secs_f64();
        slowest = slowest.max(dt);
        println!("| {i}/{n} ({} families) | {dt:.2} | {:.1} % |", s.order.len(), 100.0 * dt / t_whole);
        states.push((format!("shard-{i}"), st));
    }
    let t = Instant::now();
    let setup = build(None);
    let t_setup = t.elapsed().as_secs_f64();
    let mut merged = merge_states(&setup, &states).expect("merge");
    let t_merge = t.elapsed().as_secs_f64() - t_setup;
    let mut clock = Clock { stage: None, times: vec![] };
    let RunOutcome::Finished(r) = run_search(&setup, &mut merged, &mut clock).expect("merge run") else { panic!("not finished") };
    clock.lap();
    let r = *r;
    let dt = t.elapsed().as_secs_f64();
    eprintln!("merge: setup {t_setup:.2} s, records {t_merge:.2} s, stages {:?}", clock.times);
    println!("| merge | {dt:.2} | {:.1} % |", 100.0 * dt / t_whole);
    println!();
    println!("slowest shard {:.1} % of the one-machine time (1/N = {:.1} %); merged ranking equals the one-machine ranking: {}",
        100.0 * slowest / t_whole, 100.0 / n as f64, serde_json::to_string(&r).unwrap() == serde_json::to_string(&straight).unwrap());
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if let Some(i) = args.iter().position(|a| a == "--shards") {
        let m = args.iter().position(|a| a == "--size").map_or(64, |j| args[j + 1].parse().expect("--size M"));
        sharded(m, args[i + 1].parse().expect("--shards N"));
        return;
    }
    if let Some(i) = args.iter().position(|a| a == "--one") {
        one(args[i + 1].parse().expect("--one N"));
        return;
    }
    let sizes: Vec<usize> = args
        .iter()
        .position(|a| a == "--sizes")
        .map(|i| args[i + 1].split(',').map(|s| s.parse().expect("sizes")).collect())
        .unwrap_or_else(|| vec![8, 16, 32, 64]);
    let plot = args.iter().position(|a| a == "--plot").map(|i| args[i + 1].clone());
    println!("| materials | families | setup [s] | exact stage [s] | static+linear+QP [s] | nonlinear [s] | total [s] | peak memory [MiB] | certified PMR | gap |");
    println!("|---|---|---|---|---|---|---|---|---|---|");
    let mut pts = Vec::new();
    for n in sizes {
        let out = std::process::Command::new(&args[0]).args(["--one", &n.to_string()]).output().expect("child");
        let line = String::from_utf8_lossy(&out.stdout).trim().to_string();
        let f: Vec<&str> = line.split('\t').collect();
        if f.len() < 10 {
            eprintln!("size {n} failed: {}", String::from_utf8_lossy(&out.stderr));
            continue;
        }
        println!("| {} |", f.join(" | "));
        pts.push((n as f64, f[6].parse::<f64>().unwrap_or(0.0), f[3].parse::<f64>().unwrap_or(0.0)));
    }
    if let Some(p) = plot {
        let series = vec![
            cushion::report::svg::Series { label: "total".into(), points: pts.iter().map(|p| (p.0, p.1)).collect(), markers: true },
            cushion::report::svg::Series { label: "exact stage".into(), points: pts.iter().map(|p| (p.0, p.2)).collect(), markers: true },
        ];
        cushion::report::svg::line_chart(std::path::Path::new(&p), "Default search: wall time against library size (2 cores)", "materials in the library", "wall time [s]", &series)
            .expect("plot");
        eprintln!("wrote {p}");
    }
}
