//! The nonlinear curve of shaped-3mat at a = 1 m/s² over 0.25–20 Hz, side by
//! side in one run: the 80-frequency time-integration sweep (from static rest,
//! docs/model.md §2.4) and the harmonic-balance continuation curve
//! (docs/harmonic-balance.md), with and without its stability analysis.
//! Run: `cargo bench --bench harmonic_balance`.
use criterion::{criterion_group, criterion_main, Criterion};
use cushion::contact::harmonic_balance::{hb_curve, HbOptions, StabilityMode};
use cushion::contact::linear::frequency_grid;
use cushion::contact::nonlinear::{nonlinear_sweep, HarmonicOptions};
use cushion::contact::statics::solve_static;
use cushion::contact::ContactSystem;
use cushion::io::defaults::reference_design;
use std::hint::black_box;
use std::time::Duration;

fn system(name: &str) -> ContactSystem {
    let occ = cushion::io::defaults::reference_occupant();
    let lib = cushion::io::defaults::embedded_library();
    ContactSystem::new(&occ, &reference_design(name).unwrap(), &lib).unwrap()
}

fn curves(c: &mut Criterion) {
    let mut g = c.benchmark_group("hb_vs_time");
    g.sample_size(10).measurement_time(Duration::from_secs(10));
    let freqs = frequency_grid(0.25, 20.0, 0.25);
    for name in ["shaped-3mat", "stiff"] {
        let sys = system(name);
        let st = solve_static(&sys).unwrap();
        let ti = HarmonicOptions::default();
        g.bench_function(format!("time_sweep_80/{name}"), |b| {
            b.iter(|| nonlinear_sweep(black_box(&sys), black_box(&st), &freqs, &ti).unwrap())
        });
        for (label, stability) in [
            ("no_stability", StabilityMode::Off),
            ("per_branch", StabilityMode::PerBranch),
        ] {
            let o = HbOptions {
                stability,
                ..Default::default()
            };
            g.bench_function(format!("hb_curve/{name}/{label}"), |b| {
                b.iter(|| hb_curve(black_box(&sys), black_box(&st), 0.25, 20.0, &o).unwrap())
            });
        }
    }
    g.finish();
}

criterion_group!(benches, curves);
criterion_main!(benches);
