//! Contact simulator benchmarks (issue 3, item 10). Targets on the 2-core
//! machine: static equilibrium of a two-layer design ≤ 20 µs; linearised
//! 80-frequency sweep ≤ 200 µs; full nonlinear 80-frequency sweep of a
//! two-layer design ≤ 2 s wall. Run: `cargo bench --bench contact`.
use criterion::{criterion_group, criterion_main, Criterion};
use cushion::contact::linear::frequency_grid;
use cushion::contact::nonlinear::{
    harmonic_response, nonlinear_sweep, HarmonicOptions, HarmonicStart,
};
use cushion::contact::statics::solve_static;
use cushion::contact::{ContactSystem, LinearModel};
use cushion::io::defaults::reference_design;
use std::hint::black_box;
use std::time::Duration;

fn system(name: &str) -> ContactSystem {
    let occ = cushion::io::defaults::reference_occupant();
    let lib = cushion::io::defaults::embedded_library();
    ContactSystem::new(&occ, &reference_design(name).unwrap(), &lib).unwrap()
}

fn statics(c: &mut Criterion) {
    for name in ["shaped-3mat", "stiff"] {
        let sys = system(name);
        c.bench_function(&format!("static/{name}"), |b| {
            b.iter(|| solve_static(black_box(&sys)).unwrap())
        });
    }
}

fn linear(c: &mut Criterion) {
    let sys = system("shaped-3mat");
    let st = solve_static(&sys).unwrap();
    c.bench_function("linear_sweep_80/shaped-3mat", |b| {
        b.iter(|| LinearModel::new(black_box(&sys), black_box(&st)).sweep(0.25, 20.0, 0.25))
    });
}

/// What one `cushion.simulate` call of the Python package computes, from
/// the loaded design, occupant and library: the system, the static
/// solution and its report, the linearised sweep when asked, and the JSON
/// report's sections (`SimulationJson::of`, checked finite). The Python
/// side's cost against it is in docs/performance.md ("Python").
fn simulate_call(c: &mut Criterion) {
    use cushion::report::contact_json::SimulationJson;
    let occ = cushion::io::defaults::reference_occupant();
    let lib = cushion::io::defaults::embedded_library();
    let d = reference_design("shaped-3mat").unwrap();
    for linear in [false, true] {
        let label = if linear { "static_linear" } else { "static" };
        c.bench_function(&format!("simulate_call/shaped-3mat/{label}"), |b| {
            b.iter(|| {
                let sys = ContactSystem::new(black_box(&occ), black_box(&d), &lib).unwrap();
                let st = solve_static(&sys).unwrap();
                let report = st.report(&sys, 0.8);
                let lin =
                    linear.then(|| LinearModel::new(&sys, &st).sweep(0.25, 20.0, 0.25).unwrap());
                let j = SimulationJson::of(&d.name, &sys, Some(&report), lin.as_ref(), None, None);
                cushion::report::finite::check_finite(&j).unwrap();
                j
            })
        });
    }
}

fn nonlinear(c: &mut Criterion) {
    let mut g = c.benchmark_group("nonlinear");
    g.sample_size(10).measurement_time(Duration::from_secs(20));
    let freqs = frequency_grid(0.25, 20.0, 0.25);
    for name in ["shaped-3mat", "stiff"] {
        let sys = system(name);
        let st = solve_static(&sys).unwrap();
        for (label, start) in [
            ("static_rest", HarmonicStart::StaticRest),
            ("linear_start", HarmonicStart::LinearSteadyState),
        ] {
            let o = HarmonicOptions {
                start,
                ..Default::default()
            };
            g.bench_function(format!("sweep_80/{name}/{label}"), |b| {
                b.iter(|| nonlinear_sweep(black_box(&sys), black_box(&st), &freqs, &o).unwrap())
            });
        }
        let o = HarmonicOptions::default();
        g.bench_function(format!("harmonic_2hz/{name}"), |b| {
            b.iter(|| harmonic_response(black_box(&sys), black_box(&st), 2.0, &o).unwrap())
        });
    }
    g.finish();
}

criterion_group!(benches, statics, linear, simulate_call, nonlinear);
criterion_main!(benches);
