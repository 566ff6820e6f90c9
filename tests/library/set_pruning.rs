//! The exact stage's incumbent tests change no answer: the certificate and
//! the certified best design of the strip search
//! (`designs/search-strip.toml`) on the 8- and 16-material variant
//! libraries equal the regression values recorded from the exact stage
//! before them (every relaxed step at its bracket's
//! midpoint). The 64-material values are checked by the ignored test
//! below and by the `search_scale` benchmark (too slow for the suite).

use cushion::io::search_spec_file::{strip_spec, validate_spec};
use cushion::materials::variants::with_stiffer_variants;
use cushion::search::{run_search, NoObserver, RunOutcome, SearchSetup};

/// The certificate and the certified best design(s) of the strip search
/// on the `n`-material variant library, as text (floats to 17 digits).
pub fn certified(n: usize) -> String {
    let lib = with_stiffer_variants(&cushion::io::defaults::embedded_library(), n);
    let spec = validate_spec(strip_spec(), "strip", &lib).unwrap();
    let setup = SearchSetup::new(
        spec,
        lib,
        cushion::io::defaults::reference_occupant(),
        vec![],
    )
    .unwrap();
    let mut st = setup.initial_state();
    let RunOutcome::Finished(r) = run_search(&setup, &mut st, &mut NoObserver).unwrap() else {
        panic!("the search did not finish")
    };
    let c = &r.certificate;
    let mut out = format!(
        "best {:.17e}\nlower {:.17e}\ngap {:.17e}\nfamilies {} solved {} pruned {}\n",
        c.best, c.lower_bound, c.gap, c.families, c.families_solved, c.families_pruned
    );
    let mut best: Vec<String> = st
        .statics
        .iter()
        .filter(|e| e.feasible() && e.objectives.statics.static_pmr == c.best)
        .map(|e| format!("design {:?}\n", e.candidate))
        .collect();
    best.sort();
    out.extend(best);
    out
}

/// Regression values of the 8-material strip search, recorded from
/// the exact stage before incumbent tests (every relaxed step at the
/// bracket's midpoint).
pub const REFERENCE_8: &str = "\
best 1.07771297876260297e0\n\
lower 1.07771291291944760e0\n\
gap 6.58431553723914931e-8\n\
families 336 solved 64 pruned 272\n\
design Candidate { shaped: true, upper_materials: [0, 5, 5, 5, 6, 6, 6, 5, 5, 0, 0, 0, 0], upper_thickness_um: [40000, 40000, 40000, 40000, 40000, 40000, 40000, 40000, 40000, 40000, 40000, 40000, 40000], lower: Some(LowerLayer { materials: [5, 5, 5, 6, 5, 6, 6, 6, 6, 6, 5, 5, 0], thickness_um: 40000 }) }\n";

/// Regression values of the 16-material strip search, recorded from
/// the exact stage before incumbent tests (every relaxed step at the
/// bracket's midpoint).
pub const REFERENCE_16: &str = "\
best 1.03022735314590719e0\n\
lower 1.03022729636727450e0\n\
gap 5.67786326843844336e-8\n\
families 2720 solved 64 pruned 2656\n\
design Candidate { shaped: true, upper_materials: [10, 10, 10, 10, 10, 6, 6, 10, 10, 10, 8, 8, 8], upper_thickness_um: [40000, 40000, 40000, 40000, 40000, 40000, 40000, 40000, 40000, 40000, 40000, 40000, 40000], lower: Some(LowerLayer { materials: [8, 10, 10, 6, 6, 6, 6, 6, 10, 10, 10, 10, 8], thickness_um: 40000 }) }\n";

/// Regression values of the 64-material strip search, recorded from
/// the exact stage before incumbent tests (every relaxed step at the
/// bracket's midpoint).
pub const REFERENCE_64: &str = "\
best 1.02236099303417016e0\n\
lower 1.02236089536563446e0\n\
gap 9.76685357034767776e-8\n\
families 174720 solved 64 pruned 174656\n\
design Candidate { shaped: true, upper_materials: [24, 10, 10, 10, 10, 33, 33, 10, 10, 24, 24, 24, 24], upper_thickness_um: [40000, 40000, 40000, 40000, 40000, 40000, 40000, 40000, 40000, 40000, 40000, 40000, 40000], lower: Some(LowerLayer { materials: [10, 24, 10, 10, 33, 33, 33, 33, 10, 33, 10, 10, 24], thickness_um: 40000 }) }\n";

#[test]
fn certified_best_and_certificate_of_8_materials_are_the_regression_values() {
    assert_eq!(certified(8), REFERENCE_8);
}

#[test]
fn certified_best_and_certificate_of_16_materials_are_the_regression_values() {
    assert_eq!(certified(16), REFERENCE_16);
}

/// About 15 s in release on 2 cores: `cargo test --release --test library
/// set_pruning -- --ignored`.
#[test]
#[ignore]
fn certified_best_and_certificate_of_64_materials_are_the_regression_values() {
    assert_eq!(certified(64), REFERENCE_64);
}
