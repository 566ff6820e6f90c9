//! The fit of an occupant surface to recorded maps (docs/pressure-mat.md §4,
//! docs/performance.md): the reference surface's simulated map on the
//! default 12 mm grid (608 covered cells of the half seat) refitted, from
//! one map and from two (flat homogeneous foam and the stiff seat). Each fit
//! ends with a static solve per recording for the residual report. Run:
//! `cargo bench --bench pressure_mat`.
use criterion::{criterion_group, criterion_main, Criterion};
use cushion::io::defaults::{
    embedded_library, reference_surface, reference_surface_design, reference_surface_shape,
};
use cushion::surface::fit_map::{fit_occupant, FitRecording};
use cushion::surface::simulate::run_surface;
use std::hint::black_box;

fn fit(c: &mut Criterion) {
    let lib = embedded_library();
    let s = reference_surface();
    let prior = reference_surface_shape().0;
    let designs: Vec<_> = ["surface-flat-homogeneous", "surface-stiff"]
        .iter()
        .map(|n| reference_surface_design(n).unwrap())
        .collect();
    let maps: Vec<_> = designs
        .iter()
        .map(|d| run_surface(&s, d, &lib, 0.8, None).unwrap().map)
        .collect();
    let recs: Vec<FitRecording> = maps
        .iter()
        .zip(&designs)
        .map(|(map, design)| FitRecording { map, design })
        .collect();
    for n in [1, 2] {
        c.bench_function(&format!("fit_occupant/{n}-recording"), |b| {
            b.iter(|| fit_occupant(black_box(&recs[..n]), &prior, &lib, Some(51.6), 0.12).unwrap())
        });
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = fit
}
criterion_main!(benches);
