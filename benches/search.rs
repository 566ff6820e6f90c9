//! Search benchmarks.
//!
//! - `exact/chains-shaped-2L-mat123`: building the chains of one context
//!   and tabulating all of them, options in parallel (13 columns × 9
//!   stacks of MAT1–MAT3, exact tables);
//! - `exact/context-64-one-family`: a context of 64 materials (the library
//!   and its stiffer variants, 4096 stacks) built, and only one 3-set
//!   family's 9 stacks tabulated and tested once: the chains are lazy, so
//!   this is what a process touching a single family pays;
//! - `exact/set-screen-build-64`: the 64-material context built and its
//!   set screen's pair tables made at the ladder's first rung (PMR
//!   1.03125): every one of the 4096 stacks read once;
//! - `exact/set-screen-3sets-64`: that screen's test of all 41,664
//!   3-material sets;
//! - `exact/relaxed-test`: one rigorous relaxed threshold test of the
//!   3-set family of that context (per-column rule);
//! - `exact/relaxed-order-8mat`: the exact stage's ordering pass, where
//!   most relaxed tests are spent: five bisection steps on PMR in [1, 2]
//!   for each of the 92 families of 1–3 of the 8 embedded materials in
//!   that context;
//! - `exact/family-solve`: the family's proven optimum (bisection with the
//!   exact test, 1e-7 in PMR);
//! - `exact-static/shaped-3mat`: one full static solve, what every candidate costs;
//! - `smooth/shaped-3mat`: the QP thickness stage on the paper's best cushion;
//! - `population/reference` and `population/ansur-10`: the small spec
//!   (`designs/search-small.toml`) searched for the reference occupant, and
//!   for a 10-member ANSUR II sample (reference search plus the population
//!   stage, with its branch and bound to a gap of 1e-3; docs/performance.md).
//!
//! The scaling of the whole strip search (`designs/search-strip.toml`) with
//! the library size is measured by `examples/scale.rs` (docs/performance.md).
use criterion::{criterion_group, criterion_main, Criterion};
use cushion::contact::statics::solve_static;
use cushion::contact::ContactSystem;
use cushion::io::defaults::reference_design;
use cushion::search::bottleneck::{ContextChains, FamilyProblem, StaticLimits};
use cushion::search::set_screen::SetScreen;
use cushion::search::space::{Context, Family, MaterialSet, RuleMachine};
use cushion::search::spec::AssignmentRule;
use cushion::smooth::{smooth_design, SmoothOptions};
use rayon::prelude::*;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let occ = cushion::io::defaults::reference_occupant();
    let lib = cushion::io::defaults::embedded_library();
    let names = lib.names();
    let ix = |s: &str| names.iter().position(|n| n == s).unwrap() as u16;
    let mats = vec![ix("MAT1"), ix("MAT2"), ix("MAT3")];
    let ctx = Context {
        shaped: true,
        upper_thickness_um: 40_000,
        lower_thickness_um: Some(40_000),
    };
    let limits = StaticLimits {
        max_foam_strain: 0.8,
        no_tissue_bottoming: true,
        max_sink_mm: 80.0,
    };
    let mut g = c.benchmark_group("exact");
    g.sample_size(10);
    let build_all = |mats: &[u16]| {
        let c = ContextChains::build(&occ, &lib, &ctx, mats, &limits).unwrap();
        // In parallel, as a search's families touch them.
        (0..c.n_options())
            .into_par_iter()
            .map(|o| c.option(o).len())
            .sum::<usize>()
    };
    g.bench_function("chains-shaped-2L-mat123", |b| {
        b.iter(|| black_box(build_all(&mats)))
    });
    // 64 materials (the library and its stiffer variants): the shared part
    // of the context, then one 3-set family's 9 options, what a merge that
    // narrows a single family pays.
    let lib64 = cushion::materials::variants::with_stiffer_variants(&lib, 64);
    let mats64: Vec<u16> = (0..64).collect();
    let fam64 = Family {
        context: ctx,
        set: MaterialSet::new(&[0, 1, 2]),
    };
    g.bench_function("context-64-one-family", |b| {
        b.iter(|| {
            let c = ContextChains::build(&occ, &lib64, &ctx, &mats64, &limits).unwrap();
            black_box(
                FamilyProblem::new(
                    &c,
                    &fam64,
                    RuleMachine::new(AssignmentRule::PerColumn, 1, 3, 2),
                )
                .may_be_feasible(c.force_of(1.2)),
            )
        })
    });
    // The set screen on the 64-material context: its pair tables at the
    // ladder's first rung (every option read once, tabulated for it), and
    // the test of every 3-set against them.
    g.bench_function("set-screen-build-64", |b| {
        b.iter(|| {
            let c = ContextChains::build(&occ, &lib64, &ctx, &mats64, &limits).unwrap();
            black_box(SetScreen::build(&c, c.force_of(1.03125)))
        })
    });
    let c64 = ContextChains::build(&occ, &lib64, &ctx, &mats64, &limits).unwrap();
    let screen = SetScreen::build(&c64, c64.force_of(1.03125));
    let triples: Vec<[usize; 3]> = (0..64)
        .flat_map(|a| (a + 1..64).flat_map(move |b| (b + 1..64).map(move |c| [a, b, c])))
        .collect();
    g.bench_function("set-screen-3sets-64", |b| {
        b.iter(|| {
            black_box(
                triples
                    .iter()
                    .filter(|s| screen.may_be_feasible(&s[..]))
                    .count(),
            )
        })
    });
    let chains = ContextChains::build(&occ, &lib, &ctx, &mats, &limits).unwrap();
    let fam = Family {
        context: ctx,
        set: MaterialSet::new(&mats),
    };
    let p = FamilyProblem::new(
        &chains,
        &fam,
        RuleMachine::new(AssignmentRule::PerColumn, 1, 3, 2),
    );
    let t = chains.force_of(1.2);
    g.bench_function("relaxed-test", |b| {
        b.iter(|| black_box(p.may_be_feasible(t)))
    });
    // The exact stage's ordering pass (what most relaxed tests are): five
    // bisection steps on PMR in [1, 2] for every family of 1–3 of the 8
    // embedded materials in that context (92 families).
    let all: Vec<u16> = (0..lib.materials().len() as u16).collect();
    let chains8 = ContextChains::build(&occ, &lib, &ctx, &all, &limits).unwrap();
    let mut sets: Vec<Vec<u16>> = Vec::new();
    for a in 0..all.len() as u16 {
        sets.push(vec![a]);
        for b in a + 1..all.len() as u16 {
            sets.push(vec![a, b]);
            sets.extend((b + 1..all.len() as u16).map(|c| vec![a, b, c]));
        }
    }
    let problems: Vec<FamilyProblem> = sets
        .iter()
        .map(|set| {
            FamilyProblem::new(
                &chains8,
                &Family {
                    context: ctx,
                    set: MaterialSet::new(set),
                },
                RuleMachine::new(AssignmentRule::PerColumn, 1, set.len(), 2),
            )
        })
        .collect();
    g.bench_function("relaxed-order-8mat", |b| {
        b.iter(|| {
            problems
                .iter()
                .map(|p| {
                    let (mut lo, mut hi) = (1.0, 2.0);
                    for _ in 0..5 {
                        let mid = 0.5 * (lo + hi);
                        if p.may_be_feasible(chains8.force_of(mid)) {
                            hi = mid;
                        } else {
                            lo = mid;
                        }
                    }
                    lo
                })
                .sum::<f64>()
        })
    });
    g.bench_function("family-solve", |b| {
        b.iter(|| black_box(p.solve(f64::INFINITY, chains.force_of(1e-7))))
    });
    g.finish();
    let d = reference_design("shaped-3mat").unwrap();
    let sys = ContactSystem::new(&occ, &d, &lib).unwrap();
    c.bench_function("exact-static/shaped-3mat", |b| {
        b.iter(|| black_box(solve_static(&sys).unwrap().x2_m))
    });
    let mut g = c.benchmark_group("smooth");
    g.sample_size(10);
    g.bench_function("shaped-3mat", |b| {
        b.iter(|| {
            black_box(
                smooth_design(&occ, &d, &lib, &SmoothOptions::default())
                    .unwrap()
                    .final_point
                    .pmr,
            )
        })
    });
    g.finish();
}

fn search_small(pop: Option<&cushion::population::Population>) -> f64 {
    use cushion::search::{RunOutcome, SearchSetup};
    let lib = cushion::io::defaults::embedded_library();
    let spec = cushion::io::search_spec_file::parse_spec(
        cushion::io::search_spec_file::SMALL_SPEC_TOML,
        "search-small.toml",
    )
    .unwrap();
    let spec =
        cushion::io::search_spec_file::validate_spec(spec, "search-small.toml", &lib).unwrap();
    let setup = SearchSetup::new(
        spec,
        lib,
        cushion::io::defaults::reference_occupant(),
        vec![],
    )
    .unwrap();
    let mut st = setup.initial_state();
    let RunOutcome::Finished(r) =
        cushion::search::run_search(&setup, &mut st, &mut cushion::search::NoObserver).unwrap()
    else {
        panic!()
    };
    match pop {
        None => r.certificate.best,
        Some(p) => cushion::search::robust::search_population(
            &setup,
            &st,
            &r,
            p,
            cushion::search::spec::PopulationObjective::Worst,
        )
        .unwrap()
        .certificate
        .best
        .unwrap(),
    }
}

fn bench_population(c: &mut Criterion) {
    let survey =
        cushion::io::anthropometry_csv::load_anthropometry_csv(std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/designs/occupants/ansur2-seated.csv"
        )))
        .unwrap();
    let people = cushion::population::sampling::sample_people(&survey, None, 10, 1).unwrap();
    let pop = cushion::population::Population::from_anthropometry(
        "ansur-10",
        "bench",
        &cushion::io::defaults::reference_occupant(),
        people,
    );
    let mut g = c.benchmark_group("population");
    g.sample_size(10);
    g.bench_function("reference", |b| b.iter(|| black_box(search_small(None))));
    g.bench_function("ansur-10", |b| {
        b.iter(|| black_box(search_small(Some(&pop))))
    });
    g.finish();
}

criterion_group!(benches, bench, bench_population);
criterion_main!(benches);
