//! The population search's branch and bound against the single-occupant
//! search on the same space: `designs/search-population.toml` (MAT1–MAT3,
//! shaped, two layers, at most 3 zones, sets of 2 or 3) and its six ANSUR II
//! percentile members, worst static PMR, gap target 1e-3.
//!
//! - `population_search/single-occupant`: the whole search for the
//!   reference occupant (exact stage, static, linear, QP and nonlinear
//!   stages), what `cushion search` runs before the population stage;
//! - `population_search/population-stage`: the population stage on top of
//!   it (`search_population`: the family bounds, the candidates solved for
//!   every member, and the branch and bound to the gap target);
//!
//! - `population_search/per-column/…`: the same two on the strip search's
//!   space (`designs/search-strip.toml`: a material per column, 336
//!   families, 2.8·10¹⁴ designs), where the pair tests close the gap.
//!
//! The target is the population stage within 10× the single-occupant
//! search. Run:
//! `cargo bench --bench population_search -- --warm-up-time 1 --measurement-time 10`.
use criterion::{criterion_group, criterion_main, Criterion};
use cushion::io::defaults::{embedded_library, reference_occupant};
use cushion::io::population_file::load_population;
use cushion::io::search_spec_file::{load_spec, resolve_paths, strip_spec, validate_spec};
use cushion::search::robust::search_population;
use cushion::search::spec::PopulationObjective;
use cushion::search::{run_search, NoObserver, RunOutcome, SearchSetup};
use std::hint::black_box;
use std::path::Path;

fn setup() -> SearchSetup {
    let lib = embedded_library();
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("designs/search-population.toml");
    let mut spec = load_spec(&path).unwrap();
    resolve_paths(&mut spec, &path);
    let spec = validate_spec(spec, "search-population.toml", &lib).unwrap();
    SearchSetup::new(spec, lib, reference_occupant(), vec![]).unwrap()
}

/// The strip search with the population of `designs/search-population.toml`.
fn per_column_setup(population: &SearchSetup) -> SearchSetup {
    let lib = embedded_library();
    let mut spec = strip_spec();
    spec.population = population.spec.population.clone();
    let spec = validate_spec(spec, "search-strip.toml", &lib).unwrap();
    SearchSetup::new(spec, lib, reference_occupant(), vec![]).unwrap()
}

fn bench(c: &mut Criterion) {
    let zones = setup();
    let per_column = per_column_setup(&zones);
    for (name, s) in [("", &zones), ("per-column/", &per_column)] {
        stage_pair(c, name, s);
    }
}

/// The single-occupant search and the population stage on `s`.
fn stage_pair(c: &mut Criterion, name: &str, s: &SearchSetup) {
    let pop_file = s.spec.population.as_ref().unwrap().file.clone();
    let pop = load_population(&pop_file, &reference_occupant()).unwrap();
    let single = || {
        let mut st = s.initial_state();
        let RunOutcome::Finished(r) = run_search(s, &mut st, &mut NoObserver).unwrap() else {
            panic!("finished")
        };
        (st, r)
    };
    let (st, r) = single();
    let mut g = c.benchmark_group("population_search");
    g.sample_size(10);
    g.bench_function(format!("{name}single-occupant"), |b| {
        b.iter(|| black_box(single().1.certificate.best))
    });
    g.bench_function(format!("{name}population-stage"), |b| {
        b.iter(|| {
            let out = search_population(s, &st, &r, &pop, PopulationObjective::Worst).unwrap();
            black_box(out.certificate.gap)
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
