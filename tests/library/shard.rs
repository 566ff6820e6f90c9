//! Sharded searches merge exactly: for several shard counts, including more
//! shards than families, the merged result equals the one-machine result
//! (its JSON, byte for byte), and bad merges are refused by name.

use cushion::io::search_spec_file::{parse_spec, validate_spec, SMALL_SPEC_TOML};
use cushion::search::shard::{merge_shards, merge_states, MergeError, Shard, ShardState};
use cushion::search::spec::SearchSpec;
use cushion::search::{run_search, NoObserver};
use cushion::search::{RunOutcome, SearchResult, SearchSetup, SearchState};

/// The small spec over six of the embedded materials: 35 families of one
/// context, enough for the exact stage to prune.
fn spec() -> SearchSpec {
    let mut s = parse_spec(SMALL_SPEC_TOML, "search-small.toml").unwrap();
    s.space.materials = ["MAT1", "MAT2", "MAT3", "PU-SOFT", "PU-FIRM", "HR-TABULATED"]
        .iter()
        .map(|m| m.to_string())
        .collect();
    s
}

fn setup(spec: SearchSpec, shard: Option<Shard>) -> SearchSetup {
    let lib = cushion::io::defaults::embedded_library();
    let spec = validate_spec(spec, "test spec", &lib).unwrap();
    let occ = cushion::io::defaults::reference_occupant();
    SearchSetup::for_shard(
        spec,
        lib,
        occ,
        cushion::io::defaults::reference_designs(),
        shard,
    )
    .unwrap()
}

fn finish(s: &SearchSetup, mut st: SearchState) -> (SearchResult, SearchState) {
    match run_search(s, &mut st, &mut NoObserver).unwrap() {
        RunOutcome::Finished(r) => (*r, st),
        other => panic!("expected the end, got {other:?}"),
    }
}

/// Runs shard `i` of `n` to its end and returns its state, through JSON as
/// a merge in another process would read it.
fn run_shard(spec: &SearchSpec, i: usize, n: usize) -> SearchState {
    let s = setup(spec.clone(), Some(Shard { index: i, count: n }));
    let mut st = s.initial_state();
    assert_eq!(
        run_search(&s, &mut st, &mut NoObserver).unwrap(),
        RunOutcome::ShardFinished
    );
    serde_json::from_str(&cushion::io::search_folder::checkpoint::to_json(&st)).unwrap()
}

fn json(r: &SearchResult) -> String {
    serde_json::to_string(r).unwrap()
}

#[test]
fn merged_shards_equal_the_one_machine_run_for_every_shard_count() {
    let spec = spec();
    let whole = setup(spec.clone(), None);
    let (straight, straight_state) = finish(&whole, whole.initial_state());
    assert!(
        straight.certificate.families_pruned > 0,
        "the test must exercise pruning"
    );
    let families = whole.families.len();
    let mut some_record_differs = false;
    for n in [1, 2, 3, 4, 7, families + 3] {
        let shards: Vec<(String, SearchState)> = (0..n)
            .map(|i| (format!("shard-{i}"), run_shard(&spec, i, n)))
            .collect();
        let merged = merge_states(&whole, &shards).unwrap();
        let (r, st) = finish(&whole, merged);
        assert_eq!(json(&r), json(&straight), "{n} shards");
        some_record_differs |= st.families != straight_state.families;
    }
    // The shards pruned differently from the one-machine run, yet the results agree.
    assert!(
        some_record_differs,
        "every shard count reproduced the same family records: the test proves nothing"
    );
}

#[test]
fn bad_merges_are_refused_naming_the_shard() {
    let spec = spec();
    let whole = setup(spec.clone(), None);
    let a = run_shard(&spec, 0, 3);
    let b = run_shard(&spec, 1, 3);
    let c = run_shard(&spec, 2, 3);
    let named = |v: Vec<(&str, &SearchState)>| {
        v.into_iter()
            .map(|(l, s)| (l.to_string(), s.clone()))
            .collect::<Vec<_>>()
    };

    let e = merge_states(&whole, &named(vec![("d0", &a), ("d2", &c)])).unwrap_err();
    assert_eq!(
        e,
        MergeError::Missing {
            missing: "1".into(),
            count: 3
        }
    );
    assert!(e.to_string().contains("missing shard(s) 1 of 3"));

    let e = merge_states(
        &whole,
        &named(vec![("d0", &a), ("d1", &b), ("again", &b), ("d2", &c)]),
    )
    .unwrap_err();
    assert!(
        e.to_string().contains("again and d1 both hold shard 1/3"),
        "{e}"
    );

    let mut other = spec.clone();
    other.seed += 1;
    let odd = run_shard(&other, 1, 3);
    let e = merge_states(&whole, &named(vec![("d0", &a), ("odd", &odd), ("d2", &c)])).unwrap_err();
    assert!(
        e.to_string()
            .contains("odd: made with another spec than d0"),
        "{e}"
    );

    let four = run_shard(&spec, 1, 4);
    let e = merge_states(
        &whole,
        &named(vec![("d0", &a), ("four", &four), ("d2", &c)]),
    )
    .unwrap_err();
    assert!(
        e.to_string()
            .contains("four: made with another shard count"),
        "{e}"
    );

    let mut unfinished = b.clone();
    let f = (0..unfinished.families.len())
        .find(|&f| f % 3 == 1)
        .unwrap();
    unfinished.families[f] = None;
    let e = merge_states(
        &whole,
        &named(vec![("d0", &a), ("half", &unfinished), ("d2", &c)]),
    )
    .unwrap_err();
    assert!(e.to_string().contains("half: shard 1/3 has done"), "{e}");

    let (_, done) = finish(&whole, whole.initial_state());
    let e = merge_states(&whole, &named(vec![("whole", &done)])).unwrap_err();
    assert!(e.to_string().contains("whole: not a shard's state"), "{e}");

    // The inputs changed since the shards ran: another occupant.
    let mut occ = cushion::io::defaults::reference_occupant();
    occ.seated_mass_kg *= 1.01;
    let lib = cushion::io::defaults::embedded_library();
    let moved = SearchSetup::new(
        validate_spec(spec.clone(), "test spec", &lib).unwrap(),
        lib,
        occ,
        vec![],
    )
    .unwrap();
    let e = merge_states(&moved, &named(vec![("d0", &a), ("d1", &b), ("d2", &c)])).unwrap_err();
    assert!(
        e.to_string()
            .contains("the occupant has changed since the shards ran"),
        "{e}"
    );
}

#[test]
fn a_shard_resumes_on_its_own() {
    let spec = spec();
    let s = setup(spec.clone(), Some(Shard { index: 1, count: 2 }));
    // Stop after the first batch, resume from the JSON checkpoint.
    struct StopOnce(bool, Option<String>);
    impl cushion::search::SearchObserver for StopOnce {
        fn progress(&mut self, _: &cushion::search::Progress) -> cushion::search::Control {
            if self.0 {
                cushion::search::Control::Continue
            } else {
                self.0 = true;
                cushion::search::Control::Stop
            }
        }
        fn checkpoint(&mut self, st: &SearchState) -> Result<(), String> {
            self.1 = Some(cushion::io::search_folder::checkpoint::to_json(st));
            Ok(())
        }
    }
    let mut obs = StopOnce(false, None);
    let mut st = s.initial_state();
    assert_eq!(
        run_search(&s, &mut st, &mut obs).unwrap(),
        RunOutcome::Interrupted
    );
    let mut st: SearchState =
        cushion::io::search_folder::checkpoint::from_json(obs.1.as_deref().unwrap(), "ckpt")
            .unwrap();
    assert!(st.families.iter().any(|r| r.is_none()));
    assert_eq!(
        run_search(&s, &mut st, &mut obs).unwrap(),
        RunOutcome::ShardFinished
    );
    let straight = run_shard(&spec, 1, 2);
    assert_eq!(st.families, straight.families);
    // A shard's checkpoint is refused by another shard's setup, by name.
    let other = setup(spec, Some(Shard { index: 0, count: 2 }));
    assert!(other
        .check_state(&st)
        .unwrap_err()
        .to_string()
        .contains("another shard"));
}

/// The screened state of a search (the first merge of a two-phase job),
/// from `n` family shards, through JSON.
fn screened(spec: &SearchSpec, whole: &SearchSetup, n: usize) -> SearchState {
    let shards: Vec<(String, SearchState)> = (0..n)
        .map(|i| (format!("shard-{i}"), run_shard(spec, i, n)))
        .collect();
    let mut st = merge_states(whole, &shards).unwrap();
    let mut screen = whole.clone();
    screen.screen_only = true;
    assert_eq!(
        run_search(&screen, &mut st, &mut NoObserver).unwrap(),
        RunOutcome::Screened
    );
    assert!(cushion::search::shard::is_screened(&st));
    serde_json::from_str(&cushion::io::search_folder::checkpoint::to_json(&st)).unwrap()
}

/// Sweep shard `i` of `n` of a screened state, run to its end, through JSON.
fn run_sweep(spec: &SearchSpec, screened: &SearchState, i: usize, n: usize) -> SearchState {
    let shard = Shard { index: i, count: n };
    let s = setup(spec.clone(), Some(shard));
    let mut st = cushion::search::shard::sweep_shard(screened, shard);
    assert_eq!(
        run_search(&s, &mut st, &mut NoObserver).unwrap(),
        RunOutcome::ShardFinished
    );
    serde_json::from_str(&cushion::io::search_folder::checkpoint::to_json(&st)).unwrap()
}

/// A search screened from 2 family shards, and its 2 sweep shards.
struct TwoSweepShards {
    spec: SearchSpec,
    whole: SearchSetup,
    screened: SearchState,
    a: SearchState,
    b: SearchState,
}

fn two_sweep_shards() -> TwoSweepShards {
    let spec = spec();
    let whole = setup(spec.clone(), None);
    let screened = screened(&spec, &whole, 2);
    let a = run_sweep(&spec, &screened, 0, 2);
    let b = run_sweep(&spec, &screened, 1, 2);
    TwoSweepShards {
        spec,
        whole,
        screened,
        a,
        b,
    }
}

/// Labelled shard states, as `merge_states` takes them.
fn named(v: Vec<(&str, &SearchState)>) -> Vec<(String, SearchState)> {
    v.into_iter()
        .map(|(l, s)| (l.to_string(), s.clone()))
        .collect()
}

#[test]
fn two_phase_merge_equals_the_one_machine_run() {
    let spec = spec();
    let whole = setup(spec.clone(), None);
    let (straight, straight_state) = finish(&whole, whole.initial_state());
    for families in [2, 3] {
        let sc = screened(&spec, &whole, families);
        let units = sc.sweeps.len();
        assert!(units >= 3, "the stiff seat and at least two targets");
        // Finished on one machine, the screened state gives the result too.
        assert_eq!(
            json(&finish(&whole, sc.clone()).0),
            json(&straight),
            "screened from {families} shards, finished at once"
        );
        for n in [1, 2, 3, units, units + 2] {
            let shards: Vec<(String, SearchState)> = (0..n)
                .map(|i| (format!("sweep-{i}"), run_sweep(&spec, &sc, i, n)))
                .collect();
            // Each sweep shard did its own units and no other.
            for (i, (_, s)) in shards.iter().enumerate() {
                for u in 0..units {
                    assert_eq!(
                        s.sweeps[u].is_some(),
                        u % n == i,
                        "sweep shard {i}/{n}, unit {u}"
                    );
                }
            }
            let merged = merge_states(&whole, &shards).unwrap();
            let (r, st) = finish(&whole, merged);
            assert_eq!(
                json(&r),
                json(&straight),
                "{families} family shards, {n} sweep shards"
            );
            // Beyond the family records (which shards prune differently), the final state is the one-machine state.
            let rest = |s: &SearchState| SearchState {
                families: vec![],
                ..s.clone()
            };
            assert!(
                rest(&st) == rest(&straight_state),
                "{families} family shards, {n} sweep shards: the final state differs"
            );
        }
    }
}

#[test]
fn bad_sweep_merges_are_refused_naming_the_shard() {
    let TwoSweepShards {
        spec,
        whole,
        screened: sc,
        a,
        b,
    } = two_sweep_shards();
    assert!(merge_states(&whole, &named(vec![("w0", &a), ("w1", &b)])).is_ok());

    let e = merge_states(&whole, &named(vec![("w0", &a)])).unwrap_err();
    assert_eq!(
        e,
        MergeError::Missing {
            missing: "1".into(),
            count: 2
        }
    );

    let family = run_shard(&spec, 1, 2);
    let e = merge_states(&whole, &named(vec![("w0", &a), ("f1", &family)])).unwrap_err();
    assert!(
        e.to_string()
            .contains("f1 is a family shard but w0 is a sweep shard"),
        "{e}"
    );

    let mut other = b.clone();
    other.screen = Some("0000000000000000".into());
    let e = merge_states(&whole, &named(vec![("w0", &a), ("other", &other)])).unwrap_err();
    assert!(
        e.to_string()
            .contains("other: made with another screened search than w0"),
        "{e}"
    );

    let mut half = b.clone();
    let u = (0..half.sweeps.len()).find(|&u| u % 2 == 1).unwrap();
    half.sweeps[u] = None;
    let e = merge_states(&whole, &named(vec![("w0", &a), ("half", &half)])).unwrap_err();
    assert!(e.to_string().contains("half: shard 1/2 has done"), "{e}");
    assert!(e.to_string().contains("sweeps; resume it"), "{e}");

    // The screened state itself is not a shard.
    let e = merge_states(&whole, &named(vec![("screened", &sc)])).unwrap_err();
    assert!(
        e.to_string().contains("screened: not a shard's state"),
        "{e}"
    );

    // A sweep shard resumes: a unit taken back is swept again, to the same outcome.
    let s1 = setup(spec.clone(), Some(Shard { index: 1, count: 2 }));
    assert_eq!(
        run_search(&s1, &mut half, &mut NoObserver).unwrap(),
        RunOutcome::ShardFinished
    );
    assert!(
        half == b,
        "the resumed sweep shard differs from the one run straight"
    );
}

/// A shard's state as `cushion merge` reads every sweep shard after the
/// first: through JSON, without its family records.
fn without_families(label: &str, s: &SearchState) -> ShardState {
    let text = cushion::io::search_folder::checkpoint::to_json(s);
    let (state, families) =
        cushion::io::search_folder::checkpoint::from_json_without_families(&text, label).unwrap();
    assert!(state.families.is_empty());
    assert_eq!(families, s.families.len());
    assert!(
        state
            == SearchState {
                families: vec![],
                ..s.clone()
            },
        "{label}: read without its families, the rest of the state differs"
    );
    ShardState {
        label: label.into(),
        state,
        families,
    }
}

#[test]
fn sweep_shards_read_without_their_family_records_merge_and_are_refused_as_whole_ones() {
    let TwoSweepShards {
        spec,
        whole,
        screened: sc,
        a,
        b,
    } = two_sweep_shards();
    // The first shard whole, the others without their records: the merge `cushion merge` makes.
    let skimmed = |v: Vec<(&str, &SearchState)>| {
        v.iter()
            .enumerate()
            .map(|(i, &(l, s))| {
                if i == 0 {
                    ShardState::whole(l, s.clone())
                } else {
                    without_families(l, s)
                }
            })
            .collect::<Vec<_>>()
    };
    let (straight, _) = finish(&whole, whole.initial_state());
    let merged = merge_shards(&whole, skimmed(vec![("w0", &a), ("w1", &b)])).unwrap();
    assert!(merged == merge_states(&whole, &named(vec![("w0", &a), ("w1", &b)])).unwrap());
    assert_eq!(json(&finish(&whole, merged).0), json(&straight));

    // Every refusal is the one of the shards read whole, with the same message.
    let mut other = b.clone();
    other.screen = Some("0000000000000000".into());
    let mut half = b.clone();
    let u = (0..half.sweeps.len()).find(|&u| u % 2 == 1).unwrap();
    half.sweeps[u] = None;
    let mut fewer = b.clone();
    fewer.families.pop();
    let mut seed = spec.clone();
    seed.seed += 1;
    let odd = run_sweep(&seed, &screened(&seed, &setup(seed.clone(), None), 2), 1, 2);
    let family = run_shard(&spec, 1, 2);
    let three = run_sweep(&spec, &sc, 1, 3);
    let cases: Vec<(Vec<(&str, &SearchState)>, &str)> = vec![
        (
            vec![("w0", &a), ("other", &other)],
            "other: made with another screened search than w0",
        ),
        (
            vec![("w0", &a), ("half", &half)],
            "half: shard 1/2 has done",
        ),
        (
            vec![("w0", &a), ("fewer", &fewer)],
            "fewer: made with another occupant than w0",
        ),
        (
            vec![("w0", &a), ("odd", &odd)],
            "odd: made with another spec than w0",
        ),
        (
            vec![("w0", &a), ("f1", &family)],
            "f1 is a family shard but w0 is a sweep shard",
        ),
        (
            vec![("w0", &a), ("three", &three)],
            "three: made with another shard count than w0",
        ),
        (
            vec![("w0", &a), ("again", &a)],
            "again and w0 both hold shard 0/2",
        ),
        (
            vec![("w1", &b), ("screened", &sc)],
            "screened: not a shard's state",
        ),
        (
            vec![("w1", &b), ("w1 again", &b)],
            "w1 again and w1 both hold shard 1/2",
        ),
    ];
    for (shards, message) in cases {
        let e = merge_shards(&whole, skimmed(shards.clone())).unwrap_err();
        assert!(e.to_string().contains(message), "{e}");
        assert_eq!(e, merge_states(&whole, &named(shards)).unwrap_err());
    }
    let e = merge_shards(&whole, skimmed(vec![("w1", &b)])).unwrap_err();
    assert_eq!(
        e,
        MergeError::Missing {
            missing: "0".into(),
            count: 2
        }
    );

    // A family shard whose records were not read has done none of its families.
    let f0 = run_shard(&spec, 0, 2);
    let e = merge_shards(&whole, skimmed(vec![("f0", &f0), ("f1", &family)])).unwrap_err();
    assert!(
        e.to_string().contains("f1: shard 1/2 has done 0 of its"),
        "{e}"
    );
}
