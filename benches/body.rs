//! Benchmarks of the global dynamics: one 80-point apparent-mass curve
//! (0.25–20 Hz, 0.25 Hz) and one parameter fit, from Table 1 rows.
use criterion::{criterion_group, criterion_main, Criterion};
use cushion::body::{curve, fit, peaks, Axis, FitSpec, FrequencyGrid, MeasuredData};
use cushion::io::defaults::conditions;
use std::hint::black_box;

fn body(c: &mut Criterion) {
    let sets = conditions();
    let grid = FrequencyGrid::paper();
    let x = sets.get("reference", Axis::X).unwrap().model();
    let z = sets.get("reference", Axis::Z).unwrap().model();

    c.bench_function("curve_80_points_reference_x", |b| {
        b.iter(|| curve(black_box(&x), black_box(&grid)))
    });
    c.bench_function("peaks_80_points_reference_x", |b| {
        b.iter(|| peaks(black_box(&x), black_box(&grid)))
    });

    let dz = MeasuredData::from_model(&z, &grid);
    let sz = FitSpec::new(6.0, vec![45.6]);
    c.bench_function("fit_reference_z_1_moving_16_starts", |b| {
        b.iter(|| fit(black_box(&dz), black_box(&sz)).unwrap())
    });

    let dx = MeasuredData::from_model(&x, &grid);
    let sx = FitSpec::new(6.0, vec![22.8, 22.8]);
    c.bench_function("fit_reference_x_2_moving_16_starts", |b| {
        b.iter(|| fit(black_box(&dx), black_box(&sx)).unwrap())
    });
}

criterion_group!(benches, body);
criterion_main!(benches);
