//! Comfort benchmarks (targets from issue 5):
//! - SEAT of one design from its linearised model: ≤ 1 ms;
//! - a 60 s nonlinear time-history run: ≤ 10 s.
//!
//! `cargo bench --bench comfort`
use criterion::{criterion_group, criterion_main, Criterion};
use cushion::comfort::objective::seat_percent_linear;
use cushion::comfort::spectra::{InputSpectrum, Iso7096Class};
use cushion::comfort::synth::{synthesize, DEFAULT_SAMPLE_RATE_HZ};
use cushion::comfort::weighting::{DigitalWeighting, Weighting};
use cushion::comfort::BAND_HZ;
use cushion::contact::nonlinear::time_history;
use cushion::contact::statics::solve_static;
use cushion::contact::{ContactSystem, LinearModel};
use cushion::io::defaults::reference_design;
use std::hint::black_box;
use std::time::Duration;

fn system(name: &str) -> ContactSystem {
    ContactSystem::new(
        &cushion::io::defaults::reference_occupant(),
        &reference_design(name).unwrap(),
        &cushion::io::defaults::embedded_library(),
    )
    .unwrap()
}

fn seat_linear(c: &mut Criterion) {
    let sys = system("shaped-3mat");
    let st = solve_static(&sys).unwrap();
    let lin = LinearModel::new(&sys, &st);
    seat_percent_linear(&lin, "EM6").unwrap(); // builds the class cache outside the timing
    c.bench_function("seat_em6_from_linear_model", |b| {
        b.iter(|| seat_percent_linear(black_box(&lin), "EM6").unwrap())
    });
    c.bench_function("seat_em6_static_linearise_and_seat", |b| {
        b.iter(|| {
            let st = solve_static(black_box(&sys)).unwrap();
            seat_percent_linear(&LinearModel::new(&sys, &st), "EM6").unwrap()
        })
    });
}

fn weighting_filter(c: &mut Criterion) {
    let dt = 1.0 / DEFAULT_SAMPLE_RATE_HZ;
    let rec = synthesize(
        &InputSpectrum::Class(Iso7096Class::EM6),
        60.0,
        dt,
        BAND_HZ,
        1,
    )
    .unwrap();
    let f = DigitalWeighting::new(Weighting::Wk, dt).unwrap();
    c.bench_function("synthesise_em6_60s_400hz", |b| {
        b.iter(|| {
            synthesize(
                &InputSpectrum::Class(Iso7096Class::EM6),
                60.0,
                dt,
                BAND_HZ,
                black_box(1),
            )
            .unwrap()
        })
    });
    c.bench_function("wk_filter_60s_400hz", |b| {
        b.iter(|| f.filter(black_box(&rec.accel_ms2)))
    });
}

fn nonlinear_60s(c: &mut Criterion) {
    let mut g = c.benchmark_group("nonlinear_time_history");
    g.sample_size(10).measurement_time(Duration::from_secs(20));
    let dt = 1.0 / DEFAULT_SAMPLE_RATE_HZ;
    let rec = synthesize(
        &InputSpectrum::Class(Iso7096Class::EM6),
        60.0,
        dt,
        BAND_HZ,
        1,
    )
    .unwrap();
    for name in ["stiff", "shaped-3mat"] {
        let sys = system(name);
        let st = solve_static(&sys).unwrap();
        g.bench_function(format!("{name}_em6_60s"), |b| {
            b.iter(|| time_history(&sys, &st, black_box(&rec.accel_ms2), dt).unwrap())
        });
    }
    g.finish();
}

criterion_group!(benches, seat_linear, weighting_filter, nonlinear_60s);
criterion_main!(benches);
