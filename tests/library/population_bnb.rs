//! The population search's branch and bound against enumeration: on strip
//! spaces small enough to solve every design for every member with the
//! full static solver, the certified best equals the enumerated best
//! aggregate, the lower bound is at most it, and the gap reached is within
//! the target with every node settled.
//!
//! The enumeration is independent of the search's rule machine: each
//! layer's zone layouts are listed directly (runs from the centre line
//! outward, neighbouring runs of different materials), and a design of a
//! family is a pair of layouts whose materials are exactly the family's set.

use cushion::io::defaults::{embedded_library, reference_designs, reference_occupant};
use cushion::io::population_file::load_population;
use cushion::io::search_spec_file::{parse_spec, validate_spec};
use cushion::population::{Anthropometry, Population};
use cushion::search::evaluate::{Evaluator, Origin};
use cushion::search::robust::{aggregate, search_population, PopulationOutcome};
use cushion::search::space::Candidate;
use cushion::search::spec::{AssignmentRule, PopulationObjective};
use cushion::search::{run_search, NoObserver};
use cushion::search::{RunOutcome, SearchSetup};
use std::path::Path;

fn spec_text(space: &str) -> String {
    format!(
        r#"
name = "bnb"
top_k = 1
ranking_size = 4
[space]
{space}
assignment = "zones"
max_zones = 2
[fidelity]
candidates = 8
nonlinear_f_min_hz = 1.0
nonlinear_f_max_hz = 3.0
nonlinear_f_step_hz = 1.0
nonlinear_refine_hz = 0.5
[smooth]
top = 0
"#
    )
}

fn three_members() -> Population {
    let people = [(55.0, 350.0), (68.8, 374.0), (95.0, 410.0)]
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

fn ansur_percentiles() -> Population {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("designs/occupants/ansur2-percentiles.toml");
    load_population(&path, &reference_occupant()).unwrap()
}

fn setup_of(space: &str) -> SearchSetup {
    setup_of_text(&spec_text(space))
}

/// The setup of `space` under a material per column.
fn per_column_setup_of(space: &str) -> SearchSetup {
    setup_of_text(
        &spec_text(space).replace("assignment = \"zones\"", "assignment = \"per-column\""),
    )
}

fn setup_of_text(text: &str) -> SearchSetup {
    let lib = embedded_library();
    let spec = validate_spec(parse_spec(text, "bnb.toml").unwrap(), "bnb.toml", &lib).unwrap();
    SearchSetup::new(spec, lib, reference_occupant(), reference_designs()).unwrap()
}

/// The population search on top of the reference search of `setup`.
fn searched(
    setup: &SearchSetup,
    pop: &Population,
    objective: PopulationObjective,
) -> PopulationOutcome {
    let mut st = setup.initial_state();
    let RunOutcome::Finished(r) = run_search(setup, &mut st, &mut NoObserver).unwrap() else {
        panic!("finished")
    };
    search_population(setup, &st, &r, pop, objective).unwrap()
}

/// Every layout of `n` columns in at most `zones` runs over `materials`.
fn layouts(n: usize, zones: usize, materials: &[u16]) -> Vec<Vec<u16>> {
    let mut out = Vec::new();
    // Cut positions: a run ends before column c (1 ≤ c < n).
    fn cuts(n: usize, k: usize, start: usize, cur: &mut Vec<usize>, out: &mut Vec<Vec<usize>>) {
        if cur.len() == k {
            out.push(cur.clone());
            return;
        }
        for c in start..n {
            cur.push(c);
            cuts(n, k, c + 1, cur, out);
            cur.pop();
        }
    }
    for runs in 1..=zones.min(n) {
        let mut cs = Vec::new();
        cuts(n, runs - 1, 1, &mut Vec::new(), &mut cs);
        // Materials per run, neighbours different.
        let mut mats: Vec<Vec<u16>> = vec![vec![]];
        for _ in 0..runs {
            mats = mats
                .into_iter()
                .flat_map(|m| {
                    materials
                        .iter()
                        .filter(|&&x| m.last() != Some(&x))
                        .map(|&x| {
                            let mut v = m.clone();
                            v.push(x);
                            v
                        })
                        .collect::<Vec<_>>()
                })
                .collect();
        }
        for c in &cs {
            for m in &mats {
                let mut layout = Vec::with_capacity(n);
                let mut run = 0;
                for i in 0..n {
                    if run < c.len() && i == c[run] {
                        run += 1;
                    }
                    layout.push(m[run]);
                }
                out.push(layout);
            }
        }
    }
    out
}

/// Every design of the setup's space, family by family.
fn every_design(setup: &SearchSetup) -> Vec<Candidate> {
    let n = setup.evaluator.occupant.n_columns();
    // A material per column is every layout, whatever its runs.
    let z = match setup.spec.space.assignment {
        AssignmentRule::PerColumn => n,
        _ => setup.spec.space.max_zones,
    };
    let mut all = Vec::new();
    for fam in &setup.families {
        let ls = layouts(n, z, &fam.set);
        let lowers: Vec<Vec<u16>> = if fam.context.n_layers() == 2 {
            ls.clone()
        } else {
            vec![vec![]]
        };
        for u in &ls {
            for l in &lowers {
                let c = Candidate::new(&fam.context, u, l);
                if *c.material_set() == *fam.set {
                    all.push(c);
                }
            }
        }
    }
    all
}

/// Per design, each member's static PMR and whether it is feasible for all.
fn solve_all(
    setup: &SearchSetup,
    pop: &Population,
    designs: &[Candidate],
) -> Vec<Option<Vec<f64>>> {
    use rayon::prelude::*;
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
    designs
        .par_iter()
        .map(|c| {
            let per: Vec<_> = evs
                .iter()
                .map(|e| e.evaluate_static(c, Origin::Exact).0)
                .collect();
            per.iter().all(|e| e.feasible()).then(|| {
                per.iter()
                    .map(|e| e.objectives.statics.static_pmr)
                    .collect()
            })
        })
        .collect()
}

fn enumerated_best(solved: &[Option<Vec<f64>>], objective: PopulationObjective) -> f64 {
    solved
        .iter()
        .flatten()
        .map(|pmr| aggregate(objective, pmr))
        .fold(f64::INFINITY, f64::min)
}

fn check(out: &PopulationOutcome, truth: f64, what: &str) {
    let c = &out.certificate;
    let (best, lower) = (c.best.unwrap(), c.lower_bound.unwrap());
    eprintln!(
        "{what}: best {best}, lower bound {lower}, gap {:?}, {} nodes, {} designs solved (enumerated {truth})",
        c.gap, c.nodes, c.designs_solved
    );
    assert!(
        (best - truth).abs() <= 1e-12,
        "{what}: certified best {best}, enumerated best {truth}"
    );
    assert!(
        lower <= truth + 1e-12,
        "{what}: bound {lower} above {truth}"
    );
    assert!(c.complete, "{what}: the branch and bound stopped early");
    assert!(
        c.gap.unwrap() <= c.gap_target + 1e-15,
        "{what}: gap {:?}",
        c.gap
    );
    assert!(c.bound_method.starts_with("branch and bound"), "{what}");
}

#[test]
fn one_layer_three_foams_two_zones_every_objective_matches_enumeration() {
    let setup = setup_of(
        "geometry = [\"flat\"]\nlayers = [1]\nmaterials = [\"MAT1\", \"MAT2\", \"MAT3\"]\nset_sizes = [2]\nupper_thickness_mm = [40.0]",
    );
    let designs = every_design(&setup);
    // 3 pairs, each 2 material orders × 12 places of the zone boundary.
    assert_eq!(designs.len(), 72);
    assert_eq!(designs.len() as f64, setup.designs_in_space.0);
    let pop = three_members();
    let solved = solve_all(&setup, &pop, &designs);
    for objective in [
        PopulationObjective::Worst,
        PopulationObjective::Mean,
        PopulationObjective::Percentile(75.0),
    ] {
        let out = searched(&setup, &pop, objective);
        check(
            &out,
            enumerated_best(&solved, objective),
            &format!("{objective}"),
        );
    }
}

#[test]
fn two_layers_shaped_two_foams_every_objective_matches_enumeration() {
    let setup = setup_of(
        "geometry = [\"shaped\"]\nlayers = [2]\nmaterials = [\"MAT1\", \"MAT3\"]\nset_sizes = [2]",
    );
    let designs = every_design(&setup);
    // 26 layouts per layer (2 of one zone, 2 × 12 of two), less the 2
    // designs of one material: 674.
    assert_eq!(designs.len(), 674);
    assert_eq!(designs.len() as f64, setup.designs_in_space.0);
    let pop = three_members();
    let solved = solve_all(&setup, &pop, &designs);
    for objective in [
        PopulationObjective::Worst,
        PopulationObjective::Mean,
        PopulationObjective::Percentile(90.0),
    ] {
        let out = searched(&setup, &pop, objective);
        check(
            &out,
            enumerated_best(&solved, objective),
            &format!("{objective}"),
        );
    }
}

/// The issue's space: shaped, two layers, MAT1–MAT3, at most 2 zones, sets
/// of 2 or 3 (5,622 designs), the six ANSUR II percentile members, worst.
#[test]
fn ansur_percentiles_two_zones_worst_matches_enumeration() {
    let setup = setup_of(
        "geometry = [\"shaped\"]\nlayers = [2]\nmaterials = [\"MAT1\", \"MAT2\", \"MAT3\"]\nset_sizes = [2, 3]",
    );
    let designs = every_design(&setup);
    assert_eq!(designs.len(), 5622);
    assert_eq!(designs.len() as f64, setup.designs_in_space.0);
    let pop = ansur_percentiles();
    assert_eq!(pop.members.len(), 6);
    let solved = solve_all(&setup, &pop, &designs);
    let truth = enumerated_best(&solved, PopulationObjective::Worst);
    let out = searched(&setup, &pop, PopulationObjective::Worst);
    check(&out, truth, "ansur worst");
    // The family bounds alone leave a gap (1.6973 against 1.5807 before the
    // branch and bound): the tree is explored.
    assert!(out.certificate.nodes > 0);
    // The enumerated optimum is the one the issue quotes.
    assert!((truth - 1.6789).abs() < 5e-5, "enumerated best {truth}");
}

/// A material per column (every one of the 2¹³ − 2 layouts of two foams
/// in one flat layer), the six ANSUR II percentile members, worst: the
/// pair tests bound the nodes, and the certified best is the enumerated
/// one, with the same certificate on one thread and on two.
#[test]
fn per_column_worst_matches_enumeration_and_threads_do_not_matter() {
    let setup = per_column_setup_of(
        "geometry = [\"flat\"]\nlayers = [1]\nmaterials = [\"MAT1\", \"MAT3\"]\nset_sizes = [2]",
    );
    let designs = every_design(&setup);
    assert_eq!(designs.len(), (1 << 13) - 2);
    assert_eq!(designs.len() as f64, setup.designs_in_space.0);
    let pop = ansur_percentiles();
    let solved = solve_all(&setup, &pop, &designs);
    let truth = enumerated_best(&solved, PopulationObjective::Worst);
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| searched(&setup, &pop, PopulationObjective::Worst))
    };
    let one = run(1);
    check(&one, truth, "per-column worst");
    assert!(one.certificate.bound_method.contains("pair of members"));
    assert_eq!(one, run(2));
}

/// The setup with the branch and bound's `gap` and `max_nodes` set.
fn with_targets(
    mut setup: SearchSetup,
    objective: PopulationObjective,
    gap: f64,
    max_nodes: usize,
) -> SearchSetup {
    setup.spec.population = Some(cushion::search::spec::PopulationSpec {
        file: "unused.toml".into(),
        objective,
        gap,
        max_nodes,
    });
    setup
}

const TWO_LAYERS: &str =
    "geometry = [\"shaped\"]\nlayers = [2]\nmaterials = [\"MAT1\", \"MAT3\"]\nset_sizes = [2]";

/// A tighter target is reached too, and the certificate's numbers do not
/// depend on the thread count.
#[test]
fn a_gap_of_1e_6_is_reached_and_threads_do_not_matter() {
    let pop = three_members();
    let objective = PopulationObjective::Mean;
    let setup = with_targets(setup_of(TWO_LAYERS), objective, 1e-6, 200_000);
    let solved = solve_all(&setup, &pop, &every_design(&setup));
    let truth = enumerated_best(&solved, objective);
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| searched(&setup, &pop, objective))
    };
    let one = run(1);
    check(&one, truth, "mean, gap 1e-6");
    assert!(
        one.certificate.gap.unwrap() <= 1e-6,
        "{:?}",
        one.certificate.gap
    );
    assert_eq!(one, run(2));
}

/// Stopped by the node budget, the bound is still a bound and the best is
/// still a design's aggregate.
#[test]
fn a_node_budget_stops_with_a_valid_bound() {
    let pop = ansur_percentiles();
    let objective = PopulationObjective::Worst;
    let space = "geometry = [\"shaped\"]\nlayers = [2]\nmaterials = [\"MAT1\", \"MAT2\", \"MAT3\"]\nset_sizes = [2, 3]";
    let setup = with_targets(setup_of(space), objective, 1e-6, 1);
    let solved = solve_all(&setup, &pop, &every_design(&setup));
    let truth = enumerated_best(&solved, objective);
    let out = searched(&setup, &pop, objective);
    let c = &out.certificate;
    assert!(!c.complete, "one node does not settle this space");
    assert!(
        c.lower_bound.unwrap() <= truth + 1e-12,
        "{:?} vs {truth}",
        c.lower_bound
    );
    assert!(c.best.unwrap() >= truth - 1e-12, "{:?} vs {truth}", c.best);
    assert!(c.gap.unwrap() > 1e-6, "{:?}", c.gap);
}
