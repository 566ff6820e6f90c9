//! The strip search against the library size: `search-scale/strip-N`
//! runs the whole strip search (`designs/search-strip.toml`, every
//! stage) on the embedded library extended to `N` materials with stiffened
//! variants (`materials::variants`), for N = 64, 128 and 256, on all cores.
//! Before timing, the 64-material run's certificate is checked against the
//! regression values of `tests/library/set_pruning.rs`; after the
//! 256-material samples, the process's peak resident memory is checked
//! against the catalogue target of 2 GiB (run that size alone, so that the
//! peak is its own: `cargo bench --bench search_scale -- strip-256`).
//!
//! Select a size, e.g. `cargo bench --bench search_scale -- strip-64`.
use criterion::{criterion_group, criterion_main, Criterion};
use cushion::io::search_spec_file::{strip_spec, validate_spec};
use cushion::materials::variants::with_stiffer_variants;
use cushion::search::{run_search, Certificate, NoObserver, RunOutcome, SearchSetup};
use std::hint::black_box;

#[path = "common/peak.rs"]
mod peak;
use peak::peak_kib;

/// The certificate of the strip search on the `n`-material library.
fn search(n: usize) -> Certificate {
    let lib = with_stiffer_variants(&cushion::io::defaults::embedded_library(), n);
    let spec = validate_spec(strip_spec(), "strip", &lib).expect("the strip spec is valid");
    let setup = SearchSetup::new(
        spec,
        lib,
        cushion::io::defaults::reference_occupant(),
        vec![],
    )
    .expect("setup");
    let mut st = setup.initial_state();
    match run_search(&setup, &mut st, &mut NoObserver).expect("search") {
        RunOutcome::Finished(r) => r.certificate,
        other => panic!("the search did not finish: {other:?}"),
    }
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("search-scale");
    g.sample_size(10);
    for n in [64, 128, 256] {
        g.bench_function(format!("strip-{n}"), |b| {
            if n == 64 {
                let cert = search(64);
                assert_eq!(
                    format!("{:.17e} {:.17e}", cert.best, cert.lower_bound),
                    "1.02236099303417016e0 1.02236089536563446e0",
                    "the 64-material certificate is the regression value"
                );
            }
            b.iter(|| black_box(search(n).best))
        });
        if n == 256 {
            if let Some(kib) = peak_kib() {
                eprintln!("search-scale/strip-256: peak resident memory {kib} KiB");
                assert!(
                    kib <= 2 << 20,
                    "the 256-material search peaked at {kib} KiB, above the 2 GiB target"
                );
            }
        }
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
