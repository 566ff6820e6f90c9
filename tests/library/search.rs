//! Design guidelines the search must rediscover, and its own correctness:
//! the certificate against brute force, determinism, resume, the QP stage.

use cushion::contact::statics::solve_static;
use cushion::contact::ContactSystem;
use cushion::io::defaults::reference_design;
use cushion::io::search_spec_file::{parse_spec, validate_spec, SMALL_SPEC_TOML};
use cushion::materials::MaterialLibrary;
use cushion::search::spec::SearchSpec;
use cushion::search::{run_search, Control, NoObserver, SearchObserver};
use cushion::search::{Progress, RunOutcome, SearchResult, SearchSetup, SearchState};
use cushion::smooth::{roughness, smooth_design, solve_qp, DenseQp, QpStatus, SmoothOptions};

fn setup(spec: SearchSpec) -> SearchSetup {
    let lib = cushion::io::defaults::embedded_library();
    let spec = validate_spec(spec, "test spec", &lib).unwrap();
    SearchSetup::new(
        spec,
        lib,
        cushion::io::defaults::reference_occupant(),
        cushion::io::defaults::reference_designs(),
    )
    .unwrap()
}

fn run_to_end(s: &SearchSetup) -> SearchResult {
    let mut st = s.initial_state();
    match run_search(s, &mut st, &mut NoObserver).unwrap() {
        RunOutcome::Finished(r) => *r,
        other => panic!("expected the end, got {other:?}"),
    }
}

fn small() -> SearchSpec {
    parse_spec(SMALL_SPEC_TOML, "search-small.toml").unwrap()
}

/// Stress at 50 % strain [Pa]: the measure of "softer" here.
fn stress_at_half(lib: &MaterialLibrary, idx: u16) -> f64 {
    lib.materials()[idx as usize].law.stress(0.5)
}

#[test]
fn reference_case_best_beats_shaped_3mat_with_softer_foam_under_the_tuberosities() {
    let s = setup(small());
    let r = run_to_end(&s);
    let best = &r.ranking[0].evaluation;
    let sh3 = &r
        .references
        .iter()
        .find(|(n, _)| n == "shaped-3mat")
        .unwrap()
        .1;
    // The paper's best cushion, evaluated by the same code. Regression value: PMR 1.363 is
    // this code's own output (docs/model.md §2.4 has no cushion check values), kept to catch drift.
    assert!(
        (sh3.objectives.statics.static_pmr - 1.363).abs() < 2e-3,
        "{}",
        sh3.objectives.statics.static_pmr
    );
    assert!(
        best.objectives.statics.static_pmr <= sh3.objectives.statics.static_pmr,
        "{} vs {}",
        best.objectives.statics.static_pmr,
        sh3.objectives.statics.static_pmr
    );
    assert!(best.score <= sh3.score);
    assert!(best.feasible());
    // Softer material under the ischial tuberosities (columns 5–8) than elsewhere in the upper layer.
    let lib = &s.evaluator.library;
    let up = &best.candidate.upper_materials;
    let under: Vec<f64> = (4..8).map(|i| stress_at_half(lib, up[i])).collect();
    let elsewhere: Vec<f64> = (0..13)
        .filter(|i| !(4..8).contains(i))
        .map(|i| stress_at_half(lib, up[i]))
        .collect();
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    assert!(
        mean(&under) < mean(&elsewhere),
        "under {under:?} elsewhere {elsewhere:?}"
    );
    assert!(
        under.iter().cloned().fold(0.0, f64::max)
            <= elsewhere.iter().cloned().fold(f64::INFINITY, f64::min) + 1e-9
            || mean(&under) < 0.8 * mean(&elsewhere)
    );
    // Every ranked design is feasible, sorted, and states its fidelity.
    for w in r.ranking.windows(2) {
        assert!(w[0].rank < w[1].rank);
    }
    assert!(r.ranking.iter().all(|d| d.evaluation.feasible()));
    assert!(r
        .ranking
        .iter()
        .all(|d| d.evaluation.fidelity >= cushion::search::objectives::Fidelity::Linear));
    // The reported static numbers are the exact solver's, not the screen's.
    let sys = s.evaluator.system(&best.candidate).unwrap();
    let st = solve_static(&sys).unwrap();
    assert!((st.uniformity().pmr - best.objectives.statics.static_pmr).abs() < 1e-12);
}

/// Static PMR of a candidate by the full static solver, if feasible under the spec's constraints.
fn brute_pmr(s: &SearchSetup, c: &cushion::search::space::Candidate) -> Option<f64> {
    let (e, _) = s
        .evaluator
        .evaluate_static(c, cushion::search::evaluate::Origin::Exact);
    e.feasible().then_some(e.objectives.statics.static_pmr)
}

#[test]
fn certificate_holds_against_brute_force_on_one_layer_of_three_materials() {
    // 3^13 − 3·2^13 + 3 = 1,569,750 designs, every one solved by the full static solver.
    let text = r#"
        name = "brute3"
        top_k = 1
        ranking_size = 3
        [space]
        geometry = ["shaped"]
        layers = [1]
        materials = ["MAT1", "MAT2", "MAT3"]
        set_sizes = [3]
        upper_thickness_mm = [50]
        [fidelity]
        candidates = 4
        nonlinear_f_min_hz = 2.0
        nonlinear_f_max_hz = 2.0
        nonlinear_refine_hz = 0
        [smooth]
        top = 0
    "#;
    let s = setup(parse_spec(text, "brute3.toml").unwrap());
    let r = run_to_end(&s);
    let lib = &s.evaluator.library;
    let ix: Vec<u16> = ["MAT1", "MAT2", "MAT3"]
        .iter()
        .map(|n| lib.names().iter().position(|x| x == n).unwrap() as u16)
        .collect();
    let ctx = cushion::search::space::Context {
        shaped: true,
        upper_thickness_um: 50_000,
        lower_thickness_um: None,
    };
    use rayon::prelude::*;
    let best = (0..3u32.pow(13))
        .into_par_iter()
        .filter_map(|mut x| {
            let up: Vec<u16> = (0..13)
                .map(|_| {
                    let m = ix[(x % 3) as usize];
                    x /= 3;
                    m
                })
                .collect();
            let c = cushion::search::space::Candidate::new(&ctx, &up, &[]);
            (c.material_set().len() == 3)
                .then(|| brute_pmr(&s, &c))
                .flatten()
        })
        .reduce(|| f64::INFINITY, f64::min);
    let cert = &r.certificate;
    assert_eq!(
        cert.designs_in_space,
        (3u64.pow(13) - 3 * 2u64.pow(13) + 3) as f64
    );
    assert!(
        (cert.best - best).abs() < 1e-6,
        "certified {} vs brute force {best}",
        cert.best
    );
    assert!(
        cert.lower_bound <= best + 1e-9 && cert.gap <= 1e-4,
        "{cert:?}"
    );
    assert!(
        r.ranking
            .iter()
            .any(|d| (d.evaluation.objectives.statics.static_pmr - cert.best).abs() < 1e-9),
        "the optimum is in the ranking"
    );
}

#[test]
fn certificate_holds_against_brute_force_on_random_libraries() {
    use rand::{Rng, SeedableRng};
    let base = cushion::io::defaults::embedded_library();
    let mat1 = base.get("MAT1").unwrap().clone();
    for seed in 0..3u64 {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        // Three random analytic foams around the reference range.
        let mats: Vec<cushion::materials::Material> = (0..3)
            .map(|j| {
                let mut m = mat1.clone();
                m.name = format!("R{seed}-{j}");
                if let cushion::materials::StressStrainLaw::Analytic(a) = &mut m.law {
                    let k: f64 = rng.random_range(0.25..1.2);
                    a.a_m_pa *= k;
                    a.e_pa *= k * rng.random_range(0.7..1.4);
                    a.b_pa *= k * rng.random_range(0.5..2.0);
                }
                m.density_kg_m3 = rng.random_range(30.0..90.0);
                m
            })
            .collect();
        let mut lib = MaterialLibrary::new();
        for m in mats {
            lib.insert(m);
        }
        let names: Vec<String> = lib.names();
        for (layers, rule, zones) in [(1usize, "per-column", 1usize), (2, "zones", 2)] {
            let text = format!(
                "name = 'rnd'\ntop_k = 1\nranking_size = 2\n[space]\ngeometry = ['flat', 'shaped']\nlayers = [{layers}]\nset_sizes = [2]\nassignment = '{rule}'\nmax_zones = {zones}\n[fidelity]\ncandidates = 2\nnonlinear_f_min_hz = 2.0\nnonlinear_f_max_hz = 2.0\nnonlinear_refine_hz = 0\n[smooth]\ntop = 0\n"
            );
            let spec = parse_spec(&text, "rnd.toml").unwrap();
            let spec = validate_spec(spec, "rnd.toml", &lib).unwrap();
            let s = SearchSetup::new(
                spec,
                lib.clone(),
                cushion::io::defaults::reference_occupant(),
                vec![],
            )
            .unwrap();
            let r = run_to_end(&s);
            // Brute force: every family member, through the rule machine.
            let mut best = f64::INFINITY;
            let mut count = 0.0;
            for f in &s.families {
                let m = cushion::search::space::RuleMachine::new(
                    s.spec.space.assignment,
                    zones,
                    f.set.len(),
                    layers,
                );
                let mut stack: Vec<(usize, Vec<usize>)> =
                    (0..m.n_options()).map(|o| (m.start(o), vec![o])).collect();
                while let Some((st, opts)) = stack.pop() {
                    if opts.len() == 13 {
                        if m.mask_of(st) == m.full_mask() {
                            count += 1.0;
                            let up: Vec<u16> = opts.iter().map(|&o| f.set[m.option(o).0]).collect();
                            let lo: Vec<u16> = if layers == 2 {
                                opts.iter().map(|&o| f.set[m.option(o).1]).collect()
                            } else {
                                vec![]
                            };
                            let c = cushion::search::space::Candidate::new(&f.context, &up, &lo);
                            if let Some(p) = brute_pmr(&s, &c) {
                                best = best.min(p);
                            }
                        }
                        continue;
                    }
                    for o in 0..m.n_options() {
                        if let Some(t) = m.step(st, o) {
                            let mut v = opts.clone();
                            v.push(o);
                            stack.push((t, v));
                        }
                    }
                }
            }
            let cert = &r.certificate;
            assert_eq!(cert.designs_in_space, count, "{names:?} {layers} layers");
            assert!(
                (cert.best - best).abs() < 1e-6,
                "seed {seed}, {layers} layers: certified {} vs brute force {best}",
                cert.best
            );
            assert!(cert.lower_bound <= best + 1e-9 && cert.gap <= 1e-4);
        }
    }
}

fn ranking_json(r: &SearchResult) -> String {
    serde_json::to_string(&r.ranking).unwrap()
}

#[test]
fn same_seed_same_ranking_with_one_and_two_threads() {
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| {
                let s = setup(small());
                run_to_end(&s)
            })
    };
    let (a, b) = (run(1), run(2));
    assert_eq!(ranking_json(&a), ranking_json(&b));
    assert_eq!(
        serde_json::to_string(&a.pareto).unwrap(),
        serde_json::to_string(&b.pareto).unwrap()
    );
}

/// Stops the run each time the evaluation count passes the next mark, keeping the checkpoint.
struct Interrupter {
    marks: Vec<u64>,
    saved: Option<String>,
    stops: usize,
}

impl SearchObserver for Interrupter {
    fn progress(&mut self, p: &Progress) -> Control {
        if let Some(&m) = self.marks.first() {
            if p.evaluations >= m {
                self.marks.remove(0);
                self.stops += 1;
                return Control::Stop;
            }
        }
        Control::Continue
    }
    fn checkpoint(&mut self, state: &SearchState) -> Result<(), String> {
        self.saved = Some(serde_json::to_string(state).map_err(|e| e.to_string())?);
        Ok(())
    }
}

#[test]
fn resume_after_interrupts_gives_the_uninterrupted_result() {
    let mut spec = small();
    spec.space.max_zones = 4;
    let s = setup(spec);
    let straight = run_to_end(&s);
    // Interrupt inside the exact stage, then in the static, linear and later stages.
    let nf = s.families.len() as u64;
    let marks = vec![1, nf / 2, nf + 2, nf + 6, nf + 12, u64::MAX];
    let mut obs = Interrupter {
        marks,
        saved: None,
        stops: 0,
    };
    let mut state = s.initial_state();
    let result = loop {
        match run_search(&s, &mut state, &mut obs).unwrap() {
            RunOutcome::Finished(r) => break *r,
            RunOutcome::ShardFinished | RunOutcome::Screened => panic!("not a shard, not screened"),
            RunOutcome::Interrupted => {
                // Resume from the checkpoint as a new process would: through JSON, with a fresh setup.
                let text = obs.saved.clone().expect("checkpoint written on stop");
                state = serde_json::from_str(&text).unwrap();
            }
        }
    };
    assert!(obs.stops >= 3, "interrupted {} times", obs.stops);
    assert_eq!(ranking_json(&result), ranking_json(&straight));
    assert_eq!(result.summary, straight.summary);
}

#[test]
fn qp_stage_is_never_less_uniform_honours_bounds_and_is_smoother_than_equalisation() {
    let occ = cushion::io::defaults::reference_occupant();
    let lib = cushion::io::defaults::embedded_library();
    for name in ["shaped-3mat", "flat-3mat", "shaped-2mat"] {
        let d = reference_design(name).unwrap();
        let opts = SmoothOptions::default();
        let r = smooth_design(&occ, &d, &lib, &opts).unwrap();
        let (i, f) = (&r.initial, &r.final_point);
        assert!(
            f.pmr <= i.pmr && f.cv <= i.cv,
            "{name}: PMR {} → {}, CV {} → {}",
            i.pmr,
            f.pmr,
            i.cv,
            f.cv
        );
        assert!(
            f.pmr < i.pmr - 0.01,
            "{name}: the stage should improve the reference cushion ({} → {})",
            i.pmr,
            f.pmr
        );
        // Bounds, slope limit, height limit: on the design actually returned.
        let th = r.design.thicknesses_m(&occ);
        let h = r.design.heights_m(&occ);
        for c in 0..13 {
            let t = th[0][c] * 1e3;
            assert!(
                t >= opts.min_thickness_mm - 1e-9 && t <= opts.max_thickness_mm + 1e-9,
                "{name} column {c}: {t}"
            );
            assert!(h[c] * 1e3 <= opts.max_total_height_mm + 1e-9);
            assert!(r.design.layers[0].thickness_m[c] > 0.0);
        }
        for c in 0..12 {
            let dh = (h[c + 1] - h[c]).abs() * 1e3;
            assert!(
                dh <= opts.slope_limit_mm.unwrap() + 1e-6,
                "{name}: slope {dh} mm between columns {} and {}",
                c + 1,
                c + 2
            );
        }
        // Every accepted step lowered the merit without raising PMR.
        let mut pmr = i.pmr;
        for s in r.steps.iter().filter(|s| s.accepted) {
            assert!(s.pmr <= pmr);
            pmr = s.pmr;
        }
        // The reported end point is the returned design.
        let sys = ContactSystem::new(&occ, &r.design, &lib).unwrap();
        let st = solve_static(&sys).unwrap();
        assert!((st.uniformity().pmr - f.pmr).abs() < 1e-9);
        // Unconstrained equalisation (no smoothing, no slope limit) is rougher.
        let eq = SmoothOptions {
            lambda_n2_per_mm2: 0.0,
            slope_limit_mm: None,
            allow_rougher: true,
            ..SmoothOptions::default()
        };
        let re = smooth_design(&occ, &d, &lib, &eq).unwrap();
        assert!(
            roughness(&f.thickness_mm) < roughness(&re.final_point.thickness_mm),
            "{name}: smoothed {} vs equalised {}",
            roughness(&f.thickness_mm),
            roughness(&re.final_point.thickness_mm)
        );
    }
}

#[test]
fn qp_stage_reports_an_infeasible_slope_limit() {
    // A 0.1 mm slope limit cannot be met from the shaped contour (steps up to 6 mm) within the trust region.
    let occ = cushion::io::defaults::reference_occupant();
    let lib = cushion::io::defaults::embedded_library();
    let d = reference_design("shaped-2mat").unwrap();
    let opts = SmoothOptions {
        slope_limit_mm: Some(0.1),
        ..SmoothOptions::default()
    };
    let r = smooth_design(&occ, &d, &lib, &opts).unwrap();
    assert_eq!(r.stop, cushion::smooth::SmoothStop::Infeasible);
    assert_eq!(r.steps[0].qp_status, QpStatus::Infeasible);
    assert_eq!(r.design, d);
}

#[test]
fn qp_with_a_known_analytic_solution() {
    // min (x − 2)² + (y − 1)²  s.t. x + y ≤ 2, x ≥ 0  ⇒  (1.5, 0.5), objective value −4.5 + ... :
    // in ½xᵀPx + qᵀx form P = 2I, q = (−4, −2); at (1.5, 0.5): 0.5·2·(2.25 + 0.25) − 6 − 1 = −4.5.
    let qp = DenseQp {
        p: vec![vec![2.0, 0.0], vec![0.0, 2.0]],
        q: vec![-4.0, -2.0],
        le_rows: vec![vec![1.0, 1.0], vec![-1.0, 0.0]],
        le_rhs: vec![2.0, 0.0],
        ..Default::default()
    };
    let out = solve_qp(&qp).unwrap();
    assert_eq!(out.status, QpStatus::Solved);
    assert!(
        (out.x[0] - 1.5).abs() < 1e-7 && (out.x[1] - 0.5).abs() < 1e-7,
        "{:?}",
        out.x
    );
    assert!((out.objective + 4.5).abs() < 1e-7);
}

#[test]
fn bad_specs_give_clear_errors() {
    let lib = cushion::io::defaults::embedded_library();
    let check = |text: &str, want: &[&str]| {
        let e = match parse_spec(text, "bad.toml") {
            Err(e) => e.to_string(),
            Ok(s) => validate_spec(s, "bad.toml", &lib).unwrap_err().to_string(),
        };
        for w in want {
            assert!(e.contains(w), "{e:?} should contain {w:?}");
        }
    };
    check(
        "[space]\nlayers = [0]\n",
        &["bad.toml", "space.layers", "1 or 2"],
    );
    check(
        "[space]\nmaterials = ['MAT1', 'NOPE']\n",
        &["bad.toml", "space.materials", "unknown material 'NOPE'"],
    );
    check(
        "[space]\nupper_thickness_mm = [-5]\n",
        &["bad.toml", "space.upper_thickness_mm[0]", "-5", "1–300 mm"],
    );
    check(
        "[objectives]\nstatic_pmr = -1\n",
        &["objectives.static_pmr"],
    );
    check(
        "[objectives]\nstatic_pmr = 0\nstatic_cv = 0\n",
        &["objectives", "static weight"],
    );
    check(
        "[fidelity]\nlinear_f_max_hz = 0.1\n",
        &["fidelity.linear_f_max_hz"],
    );
    check("top_k = 5\nranking_size = 2\n", &["ranking_size"]);
    check(
        "[constraints]\nmax_sink_mm = 'deep'\n",
        &["bad.toml", "line 2"],
    );
    check("[smooth]\nlambda = 1\n", &["bad.toml", "lambda"]);
}
