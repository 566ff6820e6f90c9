//! Whole-seat surface benchmarks (docs/surface.md, docs/performance.md).
//! Targets on the 2-core machine, reference surface at the default 12 mm
//! pitch (608 covered cells), two layers: static equilibrium ≤ 1 ms;
//! linearised 80-frequency sweep ≤ 5 ms; the nonlinear curve 0.25–20 Hz by
//! harmonic balance (without stability) ≤ 2 s; the workshop's files of a
//! design (pieces, cutting list, STL) well under a second. Run: `cargo bench --bench surface`.
use criterion::{criterion_group, criterion_main, Criterion};
use cushion::contact::statics::solve_static;
use cushion::contact::{ContactSystem, LinearModel};
use cushion::io::defaults::{embedded_library, reference_surface, reference_surface_design};
use cushion::report::pressure_map::{static_map_svg, DEFAULT_SCALE_MMHG};
use cushion::report::workshop::cutting::surface_cutting_list;
use cushion::report::workshop::stl::surface_stl_files;
use cushion::surface::pieces::SeatLayout;
use cushion::surface::simulate::{run_surface, Band};
use cushion::surface::system::{pressure_map, surface_system};
use std::hint::black_box;

fn system(name: &str) -> ContactSystem {
    let d = reference_surface_design(name).unwrap();
    surface_system(&reference_surface(), &d, &embedded_library()).unwrap()
}

fn statics(c: &mut Criterion) {
    for name in ["surface-shaped-3mat", "surface-flat-3mat", "surface-stiff"] {
        let sys = system(name);
        c.bench_function(&format!("surface_static/{name}"), |b| {
            b.iter(|| solve_static(black_box(&sys)).unwrap())
        });
    }
}

fn linear(c: &mut Criterion) {
    for name in ["surface-shaped-3mat", "surface-flat-3mat"] {
        let sys = system(name);
        let st = solve_static(&sys).unwrap();
        c.bench_function(&format!("surface_linear_sweep_80/{name}"), |b| {
            b.iter(|| {
                LinearModel::new(black_box(&sys), black_box(&st))
                    .sweep(0.25, 20.0, 0.25)
                    .unwrap()
            })
        });
    }
}

fn maps(c: &mut Criterion) {
    let s = reference_surface();
    let lib = embedded_library();
    let d = reference_surface_design("surface-shaped-3mat").unwrap();
    let sys = surface_system(&s, &d, &lib).unwrap();
    let st = solve_static(&sys).unwrap();
    c.bench_function("surface_map_measures/surface-shaped-3mat", |b| {
        b.iter(|| {
            pressure_map(black_box(&s), black_box(&st.column_forces_n))
                .measures(s.thigh_from_m)
                .unwrap()
        })
    });
    let band = Some(Band {
        f_min_hz: 0.25,
        f_max_hz: 20.0,
        f_step_hz: 0.25,
    });
    c.bench_function("surface_run_static_linear/surface-shaped-3mat", |b| {
        b.iter(|| run_surface(black_box(&s), black_box(&d), &lib, 0.8, band).unwrap())
    });
    let run = run_surface(&s, &d, &lib, 0.8, band).unwrap();
    c.bench_function("surface_heat_map_svg/surface-shaped-3mat", |b| {
        b.iter(|| static_map_svg(black_box(&run), DEFAULT_SCALE_MMHG).unwrap())
    });
}

fn harmonic_balance(c: &mut Criterion) {
    use cushion::contact::harmonic_balance::{hb_curve, HbOptions, StabilityMode};
    let mut g = c.benchmark_group("surface_hb_curve");
    g.sample_size(10)
        .measurement_time(std::time::Duration::from_secs(20));
    let o = HbOptions {
        stability: StabilityMode::Off,
        ..Default::default()
    };
    for name in ["surface-shaped-3mat", "surface-stiff"] {
        let sys = system(name);
        let st = solve_static(&sys).unwrap();
        g.bench_function(name, |b| {
            b.iter(|| hb_curve(black_box(&sys), black_box(&st), 0.25, 20.0, &o).unwrap())
        });
    }
    g.finish();
}

/// The workshop's files of a surface design (docs/workshop.md): the layout
/// on the whole seat, its pieces, the cutting list and every STL solid.
fn workshop(c: &mut Criterion) {
    let s = reference_surface();
    let lib = embedded_library();
    for name in ["surface-tuberosity-insert", "surface-shaped-3mat"] {
        let d = reference_surface_design(name).unwrap();
        c.bench_function(&format!("surface_workshop/{name}"), |b| {
            b.iter(|| {
                let layout = SeatLayout::new(black_box(&d), &s).unwrap();
                let pieces = layout.pieces();
                let list = surface_cutting_list(&layout, &pieces, &lib, &[]).unwrap();
                (list, surface_stl_files(&layout, &pieces))
            })
        });
    }
}

criterion_group!(benches, statics, linear, maps, harmonic_balance, workshop);
criterion_main!(benches);
