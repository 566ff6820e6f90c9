//! The nonlinear curve of shaped-3mat at a = 1 m/s² over 0.25–20 Hz, side by
//! side in one run: the 80-frequency time-integration sweep (from static rest,
//! docs/model.md §2.4) and the harmonic-balance continuation curve
//! (docs/harmonic-balance.md), with and without its stability analysis.
//! The search's nonlinear stage side by side with both methods of
//! `contact::nonlinear_peak` (`sweep`: every frequency integrated; `guided`:
//! harmonic balance first), on the units of the strip search's stage
//! (`designs/search-strip.toml`: the stiff seat and its five best designs,
//! `tests/data/search-top/`) in parallel as the stage runs them, and the
//! whole strip search with each.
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

fn search_stage(c: &mut Criterion) {
    use cushion::contact::nonlinear::HarmonicStart;
    use cushion::contact::nonlinear_peak::{refined_peak, PeakGrid, PeakMethod};
    use cushion::contact::resonance::ResonanceMeasure;
    use rayon::prelude::*;
    let occ = cushion::io::defaults::reference_occupant();
    let lib = cushion::io::defaults::embedded_library();
    let mut designs = vec![cushion::cushion::Design::stiff()];
    for k in 1..=5 {
        let p = format!(
            "{}/tests/data/search-top/rank-0{k}.toml",
            env!("CARGO_MANIFEST_DIR")
        );
        designs
            .push(cushion::io::design_file::load_design(std::path::Path::new(&p), &lib).unwrap());
    }
    let units: Vec<_> = designs
        .iter()
        .map(|d| {
            let sys = ContactSystem::new(&occ, d, &lib).unwrap();
            let st = solve_static(&sys).unwrap();
            (sys, st)
        })
        .collect();
    let grid = PeakGrid {
        f_min_hz: 0.25,
        f_max_hz: 20.0,
        step_hz: 0.25,
        refine_hz: 0.01,
    };
    let o = HarmonicOptions {
        start: HarmonicStart::LinearSteadyState,
        ..Default::default()
    };
    let mut g = c.benchmark_group("search_nonlinear_stage");
    g.sample_size(10).measurement_time(Duration::from_secs(20));
    for (label, m) in [("sweep", PeakMethod::Sweep), ("guided", PeakMethod::Guided)] {
        g.bench_function(format!("units/{label}"), |b| {
            b.iter(|| {
                units
                    .par_iter()
                    .map(|(sys, st)| {
                        refined_peak(sys, st, &grid, &o, m, ResonanceMeasure::LargestColumn)
                            .unwrap()
                            .peak
                            .peak_n_per_ms2
                    })
                    .sum::<f64>()
            })
        });
    }
    for (label, m) in [("sweep", PeakMethod::Sweep), ("guided", PeakMethod::Guided)] {
        let mut spec = cushion::io::search_spec_file::strip_spec();
        spec.fidelity.nonlinear_method = m;
        let spec = cushion::io::search_spec_file::validate_spec(spec, "strip", &lib).unwrap();
        let setup =
            cushion::search::SearchSetup::new(spec, lib.clone(), occ.clone(), vec![]).unwrap();
        g.bench_function(format!("strip_search/{label}"), |b| {
            b.iter(|| {
                let mut st = setup.initial_state();
                let out =
                    cushion::search::run_search(&setup, &mut st, &mut cushion::search::NoObserver)
                        .unwrap();
                black_box(matches!(out, cushion::search::RunOutcome::Finished(_)))
            })
        });
    }
    g.finish();
}

criterion_group!(benches, curves, search_stage);
criterion_main!(benches);
