//! Surface search benchmarks (docs/search.md "The surface search",
//! docs/performance.md): the reference occupant surface at the default
//! 12 × 12 mm pitch (608 covered cells), flat, one and two layers of 40 mm,
//! sets of 2 and 3 materials, per-cell: the exact stage with its
//! certificate (the whole stage: families ordered, solved and pruned).
//!
//! - `surface_exact/mat123`: the paper's three foams (target ≤ 10 s, 2 cores);
//! - `surface_exact/library8`: the embedded library of 8 materials
//!   (target ≤ 60 s, 2 cores);
//! - `surface_exact/library64`: the embedded library extended to 64
//!   materials with stiffened variants (`materials::variants`, 87,360
//!   families; target ≤ 10 min and ≤ 4 GiB, 2 cores). After its samples
//!   the process's peak resident memory is checked against 4 GiB (run it
//!   alone, so that the peak is its own:
//!   `cargo bench --bench surface_search -- library64`; ten samples take
//!   about a quarter of an hour).
//!
//! - `surface_smooth/flat_homogeneous`: the QP stage on one design of the
//!   reference surface (608 covered cells, `smooth::surface::smooth_surface`
//!   with the search's default options): Jacobians, QPs and re-solves.
//!
//! Run: `cargo bench --bench surface_search` (each sample is a whole exact
//! stage; ten samples of the 8-material one take several minutes).
use criterion::{criterion_group, criterion_main, Criterion};
use cushion::io::defaults::{embedded_library, reference_surface};
use cushion::io::search_spec_file::{parse_spec, validate_spec};
use cushion::search::{Control, Progress, SearchObserver, SearchSetup, Stage};
use std::hint::black_box;
use std::time::Duration;

#[path = "common/peak.rs"]
mod peak;
use peak::peak_kib;

/// Stops the run when the exact stage is done.
struct ExactOnly;
impl SearchObserver for ExactOnly {
    fn progress(&mut self, p: &Progress) -> Control {
        if p.stage == Stage::Exact {
            Control::Continue
        } else {
            Control::Stop
        }
    }
}

fn setup(materials: &str, library_size: usize) -> SearchSetup {
    let text = format!(
        "name = \"bench\"\ntop_k = 1\n[space]\nsurface = true\ngeometry = [\"flat\"]\nlayers = [1, 2]\n\
         materials = {materials}\nset_sizes = [2, 3]\n[fidelity]\ncandidates = 16\n"
    );
    let lib =
        cushion::materials::variants::with_stiffer_variants(&embedded_library(), library_size);
    let spec = validate_spec(parse_spec(&text, "bench.toml").unwrap(), "bench.toml", &lib).unwrap();
    SearchSetup::new(spec, lib, reference_surface().occupant, vec![]).unwrap()
}

fn exact(c: &mut Criterion) {
    let mut g = c.benchmark_group("surface_exact");
    g.sample_size(10);
    g.measurement_time(Duration::from_secs(5));
    for (name, mats, size) in [
        ("mat123", "[\"MAT1\", \"MAT2\", \"MAT3\"]", 8),
        ("library8", "[]", 8),
        ("library64", "[]", 64),
    ] {
        let ran = std::cell::Cell::new(false);
        g.bench_function(name, |b| {
            ran.set(true);
            b.iter(|| {
                // A fresh setup each time: the chain tables are part of the work.
                let s = setup(mats, size);
                let mut st = s.initial_state();
                cushion::search::run_search(&s, &mut st, &mut ExactOnly).unwrap();
                if size == 64 {
                    // The least family optimum: a regression value, the
                    // same under the strip's ordering (docs/performance.md).
                    let best = st
                        .families
                        .iter()
                        .flatten()
                        .filter_map(|r| r.designs.first().map(|d| d.0))
                        .fold(f64::INFINITY, f64::min);
                    assert_eq!(
                        format!("{best:.12}"),
                        "1.989102935269",
                        "the 64-material best"
                    );
                }
                black_box(st.candidates.map(|c| c.len()))
            })
        });
        if size == 64 && ran.get() {
            if let Some(kib) = peak_kib() {
                eprintln!("surface_exact/library64: peak resident memory {kib} KiB");
                assert!(
                    kib <= 4 << 20,
                    "the 64-material surface exact stage peaked at {kib} KiB, above the 4 GiB target"
                );
            }
        }
    }
    g.finish();
}

fn smooth(c: &mut Criterion) {
    let mut g = c.benchmark_group("surface_smooth");
    g.sample_size(10);
    g.measurement_time(Duration::from_secs(5));
    let lib = embedded_library();
    let surface = reference_surface();
    let design = cushion::io::defaults::reference_surface_design("surface-flat-homogeneous")
        .expect("a shipped surface design");
    let opts = cushion::smooth::SmoothOptions::default();
    g.bench_function("flat_homogeneous", |b| {
        b.iter(|| {
            let r =
                cushion::smooth::surface::smooth_surface(&surface, &design, &lib, &opts).unwrap();
            black_box(r.result.final_point.pmr)
        })
    });
    g.finish();
}

criterion_group!(benches, exact, smooth);
criterion_main!(benches);
