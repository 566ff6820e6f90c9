//! Population benchmarks: scaling 10 occupants from the reference, and
//! evaluating `shaped-3mat` for 10 sampled ANSUR II occupants (static
//! equilibrium + linearised contact resonance each). Run:
//! `cargo bench --bench population -- --warm-up-time 1 --measurement-time 3`.
use criterion::{criterion_group, criterion_main, Criterion};
use cushion::io::anthropometry_csv::load_anthropometry_csv;
use cushion::io::defaults::{embedded_library, reference_design, reference_occupant};
use cushion::population::sampling::sample_people;
use cushion::population::{scale_occupant, Population};
use cushion::population_eval::contact::{evaluate_population, Band};
use std::hint::black_box;
use std::path::Path;

fn ten_people() -> Vec<(String, cushion::population::Anthropometry)> {
    let csv = Path::new(env!("CARGO_MANIFEST_DIR")).join("designs/occupants/ansur2-seated.csv");
    sample_people(&load_anthropometry_csv(&csv).unwrap(), None, 10, 1).unwrap()
}

fn scaling(c: &mut Criterion) {
    let r = reference_occupant();
    let people = ten_people();
    c.bench_function("population/scale_10", |b| {
        b.iter(|| {
            people
                .iter()
                .map(|(_, a)| scale_occupant(black_box(&r), black_box(a)))
                .collect::<Vec<_>>()
        })
    });
}

fn evaluation(c: &mut Criterion) {
    let r = reference_occupant();
    let lib = embedded_library();
    let d = reference_design("shaped-3mat").unwrap();
    let people = ten_people();
    c.bench_function("population/scale_and_evaluate_10/shaped-3mat", |b| {
        b.iter(|| {
            let p =
                Population::from_anthropometry("bench", "sample", black_box(&r), people.clone());
            evaluate_population(&p, &d, &lib, Band::default(), 0.8).unwrap()
        })
    });
}

criterion_group!(benches, scaling, evaluation);
criterion_main!(benches);
