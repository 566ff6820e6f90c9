//! The search for a population against brute force: on a space small enough
//! to solve every design for every member, the certified lower bound is
//! below the true optimum of the aggregate, the reported best is attained,
//! and the robust design is never worse over the population than the design
//! that is best for the reference occupant.

use cushion::io::defaults::{embedded_library, reference_designs, reference_occupant};
use cushion::io::search_spec_file::{parse_spec, validate_spec};
use cushion::population::{Anthropometry, Population};
use cushion::search::evaluate::{Evaluator, Origin};
use cushion::search::robust::{aggregate, search_population};
use cushion::search::space::Candidate;
use cushion::search::spec::PopulationObjective;
use cushion::search::{run_search, NoObserver};
use cushion::search::{RunOutcome, SearchResult, SearchSetup, SearchState};

/// One flat layer of 40 mm, two of the paper's foams in at most two zones.
const SPEC: &str = r#"
name = "tiny"
top_k = 1
ranking_size = 6
[space]
geometry = ["flat"]
layers = [1]
materials = ["MAT1", "MAT3"]
set_sizes = [2]
assignment = "zones"
max_zones = 2
upper_thickness_mm = [40.0]
[fidelity]
candidates = 8
nonlinear_f_min_hz = 1.0
nonlinear_f_max_hz = 5.0
nonlinear_f_step_hz = 1.0
nonlinear_refine_hz = 0.5
[smooth]
top = 0
"#;

fn population(masses: &[(f64, f64)]) -> Population {
    let people = masses
        .iter()
        .enumerate()
        .map(|(i, &(m, b))| {
            (
                format!("p{i}"),
                Anthropometry {
                    body_mass_kg: m,
                    hip_breadth_mm: b,
                    sex: None,
                    stature_mm: None,
                    buttock_popliteal_length_mm: None,
                },
            )
        })
        .collect();
    Population::from_anthropometry("test", "test", &reference_occupant(), people)
}

fn nominal() -> (SearchSetup, SearchState, SearchResult) {
    let lib = embedded_library();
    let spec = validate_spec(parse_spec(SPEC, "tiny.toml").unwrap(), "tiny.toml", &lib).unwrap();
    let setup = SearchSetup::new(spec, lib, reference_occupant(), reference_designs()).unwrap();
    let mut st = setup.initial_state();
    let RunOutcome::Finished(r) = run_search(&setup, &mut st, &mut NoObserver).unwrap() else {
        panic!("finished")
    };
    (setup, st, *r)
}

/// Every design of the space: material a inside (columns 0..j), b outside.
fn every_design(setup: &SearchSetup) -> Vec<Candidate> {
    let n = 13;
    let lib = &setup.evaluator.library;
    let idx = |name: &str| lib.names().iter().position(|x| x == name).unwrap() as u16;
    let (m1, m3) = (idx("MAT1"), idx("MAT3"));
    let mut v = Vec::new();
    for (a, b) in [(m1, m3), (m3, m1)] {
        for j in 1..n {
            v.push(Candidate {
                shaped: false,
                upper_materials: (0..n).map(|i| if i < j { a } else { b }).collect(),
                upper_thickness_um: vec![40_000; n],
                lower: None,
            });
        }
    }
    v
}

/// The brute-force optimum of the aggregate static PMR (feasible for every member).
fn brute(setup: &SearchSetup, pop: &Population, objective: PopulationObjective) -> f64 {
    let s = &setup.spec;
    let evs: Vec<Evaluator> = pop
        .members
        .iter()
        .map(|m| {
            Evaluator::new(
                m.occupant.clone(),
                setup.evaluator.library.clone(),
                s.constraints.clone(),
                s.objectives.clone(),
                s.fidelity.clone(),
                setup.evaluator.resonance,
            )
            .unwrap()
        })
        .collect();
    every_design(setup)
        .iter()
        .filter_map(|c| {
            let per: Vec<_> = evs
                .iter()
                .map(|e| e.evaluate_static(c, Origin::Exact).0)
                .collect();
            per.iter().all(|e| e.feasible()).then(|| {
                aggregate(
                    objective,
                    &per.iter()
                        .map(|e| e.objectives.statics.static_pmr)
                        .collect::<Vec<_>>(),
                )
            })
        })
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn certificate_brackets_the_brute_force_optimum_and_robust_beats_nominal() {
    let (setup, st, r) = nominal();
    assert_eq!(setup.families.len(), 1);
    let pop = population(&[(55.0, 350.0), (68.8, 374.0), (95.0, 410.0)]);
    for objective in [
        PopulationObjective::Worst,
        PopulationObjective::Mean,
        PopulationObjective::Percentile(90.0),
    ] {
        let out = search_population(&setup, &st, &r, &pop, objective).unwrap();
        let c = &out.certificate;
        let truth = brute(&setup, &pop, objective);
        let (best, lower) = (c.best.unwrap(), c.lower_bound.unwrap());
        assert!(
            lower <= truth + 1e-9,
            "{objective}: bound {lower} above the optimum {truth}"
        );
        assert!(
            best >= truth - 1e-9,
            "{objective}: best {best} below the optimum {truth}"
        );
        // On this space the candidates contain the optimum.
        assert!(
            (best - truth).abs() < 1e-9,
            "{objective}: best {best}, optimum {truth}"
        );
        // Robust against nominal: the nominal best design over the same population.
        let nominal = out.nominal.as_ref().unwrap();
        assert!(best <= nominal.aggregate_static_pmr + 1e-12, "{objective}");
        // The per-member values are the aggregate's inputs.
        let d = out.ranking.first().unwrap();
        let pmr: Vec<f64> = d.members.iter().map(|m| m.static_pmr.unwrap()).collect();
        assert!((aggregate(objective, &pmr) - d.aggregate_static_pmr).abs() < 1e-12);
    }
}

#[test]
fn a_population_of_the_reference_alone_is_the_certified_single_occupant_search() {
    let (setup, st, r) = nominal();
    let pop = population(&[(
        cushion::population::Anthropometry::reference().body_mass_kg,
        cushion::population::REFERENCE_HIP_BREADTH_MM,
    )]);
    let out = search_population(&setup, &st, &r, &pop, PopulationObjective::Worst).unwrap();
    let c = &out.certificate;
    assert!(
        (c.best.unwrap() - r.certificate.best).abs() < 1e-12,
        "{} vs {}",
        c.best.unwrap(),
        r.certificate.best
    );
    // The population's bounds are the exact stage's first-pass family
    // bounds, to 1e-3 in PMR (the proof refinement is the nominal search's).
    assert!(c.gap.unwrap() < 2e-3, "gap {}", c.gap.unwrap());
}

/// The one design to build is the robust ranking's first, named with the
/// reason; the reference occupant's own best design is named beside it when
/// it differs, and the certified least aggregate is quoted.
#[test]
fn the_design_to_build_is_the_robust_first_and_says_why() {
    let (setup, st, r) = nominal();
    let pop = population(&[(55.0, 350.0), (68.8, 374.0), (95.0, 410.0)]);
    let out = search_population(&setup, &st, &r, &pop, PopulationObjective::Worst).unwrap();
    let advice = cushion::report::search_export::population_build_advice(&out);
    let first = out.ranking.first().unwrap();
    assert!(
        advice.starts_with(&format!("build: {} (robust rank 1)", first.family)),
        "{advice}"
    );
    assert!(advice.contains("feasible for every member"), "{advice}");
    let nominal = out.nominal.as_ref().unwrap();
    if nominal.candidate != first.candidate {
        assert!(advice.contains(&nominal.family), "{advice}");
    } else {
        assert!(
            advice.contains("also the reference occupant's best design"),
            "{advice}"
        );
    }
    let best = out.certificate.best.unwrap();
    assert!(advice.contains(&format!("{best:.3}")), "{advice}");
    // With no design feasible for every member there is nothing to build.
    let mut none = out.clone();
    none.ranking.clear();
    let advice = cushion::report::search_export::population_build_advice(&none);
    assert!(advice.contains("none to build"), "{advice}");
}
