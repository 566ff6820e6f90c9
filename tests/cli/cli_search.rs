//! End-to-end runs of `cushion search` and `cushion smooth` on small inputs.

use crate::util;
use crate::util::cushion;
use predicates::prelude::*;
use std::path::Path;

/// Reads a sealed file of a search folder as JSON, lets `edit` change it,
/// and writes it back sealed again (as a program that knows the format
/// would): the checksum matches, only the contents are wrong.
fn edit_sealed(path: &Path, edit: impl FnOnce(&mut serde_json::Value)) {
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    v.as_object_mut()
        .unwrap()
        .remove("sha256")
        .expect("a sealed file");
    edit(&mut v);
    std::fs::write(
        path,
        cushion::io::search_folder::sealed::seal(&v.to_string()),
    )
    .unwrap();
}

fn small_spec() -> &'static str {
    concat!(env!("CARGO_MANIFEST_DIR"), "/designs/search-small.toml")
}

fn strip_spec() -> &'static str {
    concat!(env!("CARGO_MANIFEST_DIR"), "/designs/search-strip.toml")
}

/// `cushion search` with no spec is the whole-seat search of the embedded
/// library; `designs/search-strip.toml` is the strip search. Told apart,
/// without running either, by the memory estimate each is refused with:
/// the whole seat's 168 families (2 flat contexts × the 84 2- and 3-sets of
/// 8 materials) on 608 cells, the strip's 336 in 4 contexts on 13 columns.
#[test]
fn the_default_search_is_the_whole_seat_and_the_strip_search_is_a_spec_away() {
    let dir = tempfile::tempdir().unwrap();
    let refused = |spec: Option<&str>, out: &str| {
        let mut c = cushion();
        c.arg("search");
        if let Some(s) = spec {
            c.arg(s);
        }
        let o = c
            .args(["--quiet", "--max-memory", "1M", "--out"])
            .arg(dir.path().join(out))
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(1));
        String::from_utf8_lossy(&o.stderr).into_owned()
    };
    let default = refused(None, "default");
    assert!(
        default.contains("(168 families in 2 contexts, up to 43776 column chains)"),
        "{default}"
    );
    let strip = refused(Some(strip_spec()), "strip");
    assert!(
        strip.contains("(336 families in 4 contexts, up to 1872 column chains)"),
        "{strip}"
    );
    cushion()
        .args(["search", "--help"])
        .assert()
        .success()
        .stdout(predicate::str::contains(
            "default: the embedded designs/search-default.toml, the whole seat",
        ));
}

#[test]
fn search_writes_ranking_pareto_designs_plots_and_checkpoint() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    cushion()
        .args([
            "search",
            small_spec(),
            "--top",
            "2",
            "--threads",
            "2",
            "--quiet",
            "--out",
        ])
        .arg(&out)
        .assert()
        .success()
        .stdout(predicate::str::contains("best design"))
        .stdout(predicate::str::contains("shaped-3mat"))
        .stdout(predicate::str::contains("gap"));
    for f in [
        "ranking.json",
        "ranking.csv",
        "pareto.json",
        "checkpoint.json",
        "designs/rank-01.toml",
        "designs/rank-02.toml",
        "plots/pareto.svg",
        "plots/rank-01.svg",
    ] {
        assert!(out.join(f).exists(), "{f} missing");
    }
    // What a workshop builds from, for each top design: the cutting list and a DXF the crate reads back.
    for r in ["01", "02"] {
        let csv = std::fs::read_to_string(out.join(format!("designs/rank-{r}-cutting-list.csv")))
            .unwrap();
        assert!(csv.lines().count() > 1, "{csv}");
        let d = dxf::Drawing::load_file(out.join(format!("designs/rank-{r}.dxf"))).unwrap();
        assert!(d.entities().count() > 0);
    }
    let csv = std::fs::read_to_string(out.join("ranking.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    for col in [
        "rank",
        "score",
        "fidelity",
        "family",
        "static_pmr",
        "sink_mm",
        "resonance_hz",
        "upper_material_c1",
        "upper_thickness_mm_c13",
    ] {
        assert!(header.split(',').any(|h| h == col), "{col} not in {header}");
    }
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("ranking.json")).unwrap()).unwrap();
    let cert = &json["certificate"];
    assert_eq!(cert["objective"], "static_pmr");
    assert!(
        cert["gap"].as_f64().unwrap() <= 1e-4
            && cert["lower_bound"].as_f64().unwrap() <= cert["best"].as_f64().unwrap()
    );
    assert!(
        json["stiff_seat"]["linear"]["resonance_hz"]
            .as_f64()
            .unwrap()
            > 4.0
    );
    assert!(json["stiff_seat"]["nonlinear"]["resonance_hz"]
        .as_f64()
        .is_some());
    let first = &json["ranking"][0];
    assert_eq!(first["rank"], 1);
    assert!(["linear", "nonlinear"].contains(&first["fidelity"].as_str().unwrap()));
    assert_eq!(
        first["layout"]["upper_materials"].as_array().unwrap().len(),
        13
    );
    let svg = std::fs::read_to_string(out.join("plots/pareto.svg")).unwrap();
    assert!(svg.contains("<svg") && svg.contains("Pareto"));
    // The top design file is accepted by `cushion simulate` and gives the ranked static PMR.
    let pmr = first["objectives"]["static_pmr"].as_f64().unwrap();
    cushion()
        .args(["simulate"])
        .arg(out.join("designs/rank-01.toml"))
        .assert()
        .success()
        .stdout(predicate::str::contains(format!("PMR {pmr:.3}")));
    // Ranks are monotone in score within each fidelity, and pareto.json agrees with ranking.json.
    let rows = json["ranking"].as_array().unwrap();
    for fid in ["linear", "nonlinear"] {
        let sc: Vec<f64> = rows
            .iter()
            .filter(|r| r["fidelity"] == fid)
            .map(|r| r["score"].as_f64().unwrap())
            .collect();
        assert!(sc.windows(2).all(|w| w[0] <= w[1]), "{fid}: {sc:?}");
    }
    let pareto: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("pareto.json")).unwrap()).unwrap();
    for p in pareto["front"].as_array().unwrap() {
        if let Some(rank) = p["rank"].as_u64() {
            let r = &rows[rank as usize - 1];
            assert_eq!(p["resonance_hz"], r["objectives"]["resonance_hz"]);
            assert_eq!(
                p["peak_force_n_per_ms2"],
                r["objectives"]["peak_force_n_per_ms2"]
            );
            assert_eq!(p["fidelity"], r["fidelity"]);
        }
    }
    // Resuming a finished run reproduces the same ranking.
    let before = std::fs::read_to_string(out.join("ranking.csv")).unwrap();
    cushion()
        .args(["search", "--quiet", "--resume"])
        .arg(&out)
        .assert()
        .success();
    assert_eq!(
        std::fs::read_to_string(out.join("ranking.csv")).unwrap(),
        before
    );
}

#[test]
fn stage_notes_reach_a_piped_stderr() {
    // stderr is a pipe here, so the progress bar is hidden; the stage notes
    // must still be printed (a hidden bar drops its own lines).
    let dir = tempfile::tempdir().unwrap();
    cushion()
        .args(["search", small_spec(), "--top", "2", "--out"])
        .arg(dir.path().join("run"))
        .assert()
        .success()
        .stderr(
            predicate::str::contains("exact: ")
                .and(predicate::str::contains("solved to optimality")),
        )
        .stderr(predicate::str::contains("(exact stage: "));
}

#[test]
fn a_new_search_replaces_the_old_results_and_a_locked_folder_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    std::fs::create_dir_all(out.join("designs")).unwrap();
    std::fs::write(out.join("designs/rank-09.toml"), "stale").unwrap();
    std::fs::write(out.join("checkpoint.json"), "{}").unwrap();
    // A folder locked by another search is refused at once.
    std::fs::create_dir_all(&out).unwrap();
    let lock = std::fs::File::create(out.join(".lock")).unwrap();
    lock.try_lock().unwrap();
    cushion()
        .args(["search", small_spec(), "--quiet", "--out"])
        .arg(&out)
        .assert()
        .failure()
        .code(1)
        .stderr(predicate::str::contains(
            "another search is writing into this folder",
        ));
    assert!(
        out.join("designs/rank-09.toml").exists(),
        "a refused run touches nothing"
    );
    drop(lock);
    cushion()
        .args(["search", small_spec(), "--top", "1", "--quiet", "--out"])
        .arg(&out)
        .assert()
        .success();
    assert!(
        !out.join("designs/rank-09.toml").exists(),
        "stale rank files are removed"
    );
    assert!(out.join("designs/rank-01.toml").exists());
    let names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(
        !names.iter().any(|n| n.starts_with(".staging")),
        "{names:?}"
    );
}

#[test]
fn resume_with_another_library_says_what_changed() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    cushion()
        .args(["search", small_spec(), "--top", "1", "--quiet", "--out"])
        .arg(&out)
        .assert()
        .success();
    // Edit the checkpoint's library fingerprint as a changed library would.
    let p = out.join("checkpoint.json");
    edit_sealed(&p, |v| {
        v["fingerprint"]["library"] = serde_json::json!("0000000000000000")
    });
    cushion()
        .args(["search", "--quiet", "--resume"])
        .arg(&out)
        .assert()
        .failure()
        .stderr(predicate::str::contains("material library"));
}

#[test]
fn bad_spec_and_bad_flags_give_clear_errors() {
    let dir = tempfile::tempdir().unwrap();
    let spec = dir.path().join("bad.toml");
    std::fs::write(&spec, "[space]\nlayers = [1, 3]\n").unwrap();
    cushion()
        .arg("search")
        .arg(&spec)
        .args(["--out"])
        .arg(dir.path().join("o"))
        .assert()
        .failure()
        .stderr(predicate::str::contains("bad.toml").and(predicate::str::contains("space.layers")));
    cushion()
        .args(["search", "/nonexistent/spec.toml"])
        .assert()
        .failure()
        .stderr(predicate::str::contains("/nonexistent/spec.toml"));
    cushion()
        .args(["search", "--resume"])
        .arg(dir.path().join("nothing-here"))
        .assert()
        .failure()
        .stderr(predicate::str::contains("checkpoint.json"));
}

#[test]
fn smooth_writes_a_more_uniform_design() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s.toml");
    cushion()
        .args(["smooth", "shaped-3mat", "--out"])
        .arg(&out)
        .assert()
        .success()
        .stdout(predicate::str::contains("PMR 1.3630 →"));
    assert!(Path::new(&out).exists());
    let text = std::fs::read_to_string(&out).unwrap();
    let d = cushion::io::design_file::parse_design(
        &text,
        "s.toml",
        Some(&cushion::io::defaults::embedded_library()),
    )
    .unwrap();
    assert_eq!(d.name, "shaped-3mat-smoothed");
    assert!(
        d.layers[0]
            .thickness_m
            .windows(2)
            .any(|w| (w[0] - w[1]).abs() > 1e-6),
        "per-column thicknesses"
    );
}

#[test]
fn shards_merge_into_the_one_machine_result_and_bad_merges_exit_1() {
    let dir = tempfile::tempdir().unwrap();
    let whole = dir.path().join("whole");
    cushion()
        .args(["search", small_spec(), "--quiet", "--out"])
        .arg(&whole)
        .assert()
        .success();
    let shard = |i: usize| dir.path().join(format!("shard-{i}"));
    for i in 0..3 {
        cushion()
            .args([
                "search",
                small_spec(),
                "--quiet",
                "--shard",
                &format!("{i}/3"),
                "--out",
            ])
            .arg(shard(i))
            .assert()
            .success()
            .stdout(predicate::str::contains(format!("shard {i}/3")));
        assert!(shard(i).join("shard.json").exists() && !shard(i).join("ranking.json").exists());
    }
    let merged = dir.path().join("merged");
    cushion()
        .args(["merge", "--quiet", "--out"])
        .arg(&merged)
        .arg(shard(2))
        .arg(shard(0))
        .arg(shard(1))
        .assert()
        .success();
    for f in [
        "ranking.json",
        "ranking.csv",
        "pareto.json",
        "designs/rank-01.toml",
        "designs/rank-01.dxf",
        "designs/rank-01-cutting-list.csv",
        "plots/pareto.svg",
    ] {
        assert_eq!(
            std::fs::read(whole.join(f)).unwrap(),
            std::fs::read(merged.join(f)).unwrap(),
            "{f} differs"
        );
    }
    // A missing shard, and a shard of another spec, are refused by name.
    cushion()
        .args(["merge", "--quiet", "--out"])
        .arg(dir.path().join("m2"))
        .arg(shard(0))
        .arg(shard(2))
        .assert()
        .code(1)
        .stderr(predicate::str::contains("missing shard(s) 1 of 3"));
    let odd = dir.path().join("odd");
    cushion()
        .args([
            "search",
            small_spec(),
            "--quiet",
            "--seed",
            "99",
            "--shard",
            "1/3",
            "--out",
        ])
        .arg(&odd)
        .assert()
        .success();
    cushion()
        .args(["merge", "--quiet", "--out"])
        .arg(dir.path().join("m3"))
        .arg(shard(0))
        .arg(&odd)
        .arg(shard(2))
        .assert()
        .code(1)
        .stderr(predicate::str::contains(format!(
            "{}: made with another spec than {}",
            odd.display(),
            shard(0).display()
        )));
    cushion()
        .args(["search", small_spec(), "--shard", "3/3"])
        .assert()
        .code(predicate::ne(0))
        .stderr(predicate::str::contains("0-based"));
}

#[test]
fn two_phase_shards_screen_sweep_and_merge_into_the_one_machine_result() {
    let dir = tempfile::tempdir().unwrap();
    let p = |name: &str| dir.path().join(name);
    cushion()
        .args(["search", small_spec(), "--quiet", "--out"])
        .arg(p("whole"))
        .assert()
        .success();
    for i in 0..2 {
        cushion()
            .args([
                "search",
                small_spec(),
                "--quiet",
                "--shard",
                &format!("{i}/2"),
                "--out",
            ])
            .arg(p(&format!("shard-{i}")))
            .assert()
            .success();
    }
    cushion()
        .args(["merge", "--quiet", "--screen", "--out"])
        .arg(p("screen"))
        .arg(p("shard-1"))
        .arg(p("shard-0"))
        .assert()
        .success()
        .stdout(predicate::str::contains("nonlinear sweeps left"));
    assert!(p("screen/screen.json").exists() && !p("screen/ranking.json").exists());
    let screen: serde_json::Value =
        serde_json::from_slice(&std::fs::read(p("screen/screen.json")).unwrap()).unwrap();
    let units = screen["sweep_units"].as_u64().unwrap() as usize;
    assert!(units >= 2, "the stiff seat and the targets");
    // A family shard is not a screened search.
    cushion()
        .args(["sweep", "--quiet", "--shard", "0/2", "--out"])
        .arg(p("bad"))
        .arg(p("shard-0"))
        .assert()
        .code(1)
        .stderr(predicate::str::contains("not a screened search"));
    for i in 0..2 {
        cushion()
            .args(["sweep", "--quiet", "--shard", &format!("{i}/2"), "--out"])
            .arg(p(&format!("sweep-{i}")))
            .arg(p("screen"))
            .assert()
            .success()
            .stdout(predicate::str::contains(format!("sweep shard {i}/2")));
    }
    cushion()
        .args(["merge", "--quiet", "--screen", "--out"])
        .arg(p("bad"))
        .arg(p("sweep-0"))
        .arg(p("sweep-1"))
        .assert()
        .code(1)
        .stderr(predicate::str::contains("already screened"));
    cushion()
        .args(["merge", "--quiet", "--out"])
        .arg(p("merged"))
        .arg(p("sweep-0"))
        .arg(p("sweep-1"))
        .assert()
        .success();
    // A sweep shard after the first (read without its family records) of
    // another screened state, or with a damaged checkpoint, is refused by name.
    let ckpt = std::fs::read_to_string(p("sweep-1/checkpoint.json")).unwrap();
    let screen_of = |text: &str| {
        serde_json::from_str::<serde_json::Value>(text).unwrap()["screen"]
            .as_str()
            .unwrap()
            .to_string()
    };
    std::fs::create_dir(p("odd")).unwrap();
    std::fs::write(p("odd/checkpoint.json"), &ckpt).unwrap();
    std::fs::copy(p("sweep-1/shard.json"), p("odd/shard.json")).unwrap();
    let other = screen_of(&ckpt);
    edit_sealed(&p("odd/checkpoint.json"), |v| {
        v["screen"] = serde_json::json!("0000000000000000")
    });
    edit_sealed(&p("odd/shard.json"), |v| {
        v["screen"] = serde_json::json!("0000000000000000")
    });
    assert_ne!(other, "0000000000000000");
    let merge_odd_refused = |message: String| {
        cushion()
            .args(["merge", "--quiet", "--out"])
            .arg(p("bad"))
            .arg(p("sweep-0"))
            .arg(p("odd"))
            .assert()
            .code(1)
            .stderr(predicate::str::contains(message));
    };
    merge_odd_refused(format!(
        "{}: made with another screened search than {}",
        p("odd").display(),
        p("sweep-0").display()
    ));
    std::fs::write(p("odd/checkpoint.json"), &ckpt[..ckpt.len() / 2]).unwrap();
    merge_odd_refused(format!(
        "{}: not a usable checkpoint: checksum mismatch",
        p("odd/checkpoint.json").display()
    ));
    // Finishing the screened search on one machine gives the same result too.
    cushion()
        .args(["search", "--quiet", "--resume"])
        .arg(p("screen"))
        .assert()
        .success();
    for f in [
        "ranking.json",
        "ranking.csv",
        "pareto.json",
        "designs/rank-01.toml",
        "designs/rank-01.dxf",
        "plots/pareto.svg",
    ] {
        let want = std::fs::read(p("whole").join(f)).unwrap();
        assert_eq!(
            want,
            std::fs::read(p("merged").join(f)).unwrap(),
            "{f} differs after the sweep merge"
        );
        assert_eq!(
            want,
            std::fs::read(p("screen").join(f)).unwrap(),
            "{f} differs after resuming the screened search"
        );
    }
    assert!(
        !p("screen/screen.json").exists(),
        "a finished folder keeps no screen manifest"
    );
}

#[test]
fn sigterm_checkpoints_and_the_resumed_search_gives_the_uninterrupted_result() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    util::terminate_search(&[strip_spec().as_ref()], &out, 300);
    cushion()
        .args(["search", "--quiet", "--resume"])
        .arg(&out)
        .assert()
        .success();
    let straight = dir.path().join("straight");
    cushion()
        .args(["search", strip_spec(), "--quiet", "--out"])
        .arg(&straight)
        .assert()
        .success();
    for f in ["ranking.json", "ranking.csv", "pareto.json"] {
        assert_eq!(
            std::fs::read(out.join(f)).unwrap(),
            std::fs::read(straight.join(f)).unwrap(),
            "{f} differs after SIGTERM and resume"
        );
    }
}

/// The checkpoint of a finished small search, and its folder.
fn finished_search(dir: &Path) -> std::path::PathBuf {
    let out = dir.join("run");
    cushion()
        .args(["search", small_spec(), "--top", "1", "--quiet", "--out"])
        .arg(&out)
        .assert()
        .success();
    out
}

#[test]
fn a_changed_byte_of_the_checkpoint_is_refused_by_its_checksum() {
    let dir = tempfile::tempdir().unwrap();
    let out = finished_search(dir.path());
    let p = out.join("checkpoint.json");
    let good = std::fs::read(&p).unwrap();
    // Six one-byte changes spread over the file: the checksum's digits, the
    // payload's start, middle and end; each is refused by name, exit 1.
    let n = good.len();
    for i in [12, 40, 80, n / 3, n / 2, n - 2] {
        let mut b = good.clone();
        b[i] = if b[i] == b'1' { b'2' } else { b'1' };
        std::fs::write(&p, &b).unwrap();
        cushion()
            .args(["search", "--quiet", "--resume"])
            .arg(&out)
            .assert()
            .code(1)
            .stderr(
                predicate::str::contains(format!("{}: not a usable checkpoint", p.display())).and(
                    predicate::str::contains("checksum")
                        .or(predicate::str::contains("no checksum")),
                ),
            );
    }
    std::fs::write(&p, &good).unwrap();
    cushion()
        .args(["search", "--quiet", "--resume"])
        .arg(&out)
        .assert()
        .success();
}

#[test]
fn a_checkpoint_with_a_short_array_is_refused_by_field_on_resume() {
    let dir = tempfile::tempdir().unwrap();
    let out = finished_search(dir.path());
    let p = out.join("checkpoint.json");
    edit_sealed(&p, |v| {
        v["statics"][0]["candidate"]["upper_materials"]
            .as_array_mut()
            .unwrap()
            .pop();
    });
    cushion()
        .args(["search", "--quiet", "--resume"])
        .arg(&out)
        .assert()
        .code(1)
        .stderr(predicate::str::contains(format!(
            "{}: not a usable checkpoint: statics[0].candidate.upper_materials: 12 entries; the occupant has 13 columns",
            p.display()
        )));
    edit_sealed(&p, |v| {
        v["statics"][0]["candidate"]["upper_materials"]
            .as_array_mut()
            .unwrap()
            .extend([serde_json::json!(0), serde_json::json!(999)]);
    });
    cushion()
        .args(["search", "--quiet", "--resume"])
        .arg(&out)
        .assert()
        .code(1)
        .stderr(predicate::str::contains(
            "statics[0].candidate.upper_materials: 14 entries",
        ));
}

#[test]
fn merge_refuses_a_short_array_and_a_missing_or_bad_shard_json_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let shard = |i: usize| dir.path().join(format!("shard-{i}"));
    for i in 0..2 {
        cushion()
            .args([
                "search",
                small_spec(),
                "--quiet",
                "--shard",
                &format!("{i}/2"),
                "--out",
            ])
            .arg(shard(i))
            .assert()
            .success();
    }
    let merge = |what: &str| {
        cushion()
            .args(["merge", "--quiet", "--out"])
            .arg(dir.path().join(format!("m-{what}")))
            .arg(shard(0))
            .arg(shard(1))
            .assert()
    };
    let manifest = std::fs::read(shard(1).join("shard.json")).unwrap();
    let file = shard(1).join("shard.json").display().to_string();
    for (text, reason) in [
        (&b""[..], "no checksum"),
        (&b"garbage"[..], "no checksum"),
        (&manifest[..manifest.len() - 3], "checksum mismatch"),
    ] {
        std::fs::write(shard(1).join("shard.json"), text).unwrap();
        merge("bad")
            .code(1)
            .stderr(predicate::str::contains(format!("{file}: {reason}")));
    }
    std::fs::remove_file(shard(1).join("shard.json")).unwrap();
    merge("missing")
        .code(1)
        .stderr(predicate::str::contains(format!("{file}: missing")));
    std::fs::write(shard(1).join("shard.json"), &manifest).unwrap();
    edit_sealed(&shard(1).join("shard.json"), |v| {
        v["shard_index"] = serde_json::json!(0)
    });
    merge("odd")
        .code(1)
        .stderr(predicate::str::contains(format!(
            "{file}: shard_index/shard_count is 0/2 but the shard's checkpoint says 1/2"
        )));
    std::fs::write(shard(1).join("shard.json"), &manifest).unwrap();
    // A family record's design one column short.
    let ckpt = shard(1).join("checkpoint.json");
    let mut field = String::new();
    edit_sealed(&ckpt, |v| {
        let families = v["families"].as_array_mut().unwrap();
        let (f, rec) = families
            .iter_mut()
            .enumerate()
            .find(|(_, r)| r["designs"].as_array().is_some_and(|d| !d.is_empty()))
            .unwrap();
        rec["designs"][0][1]["upper_materials"]
            .as_array_mut()
            .unwrap()
            .pop();
        field = format!("families[{f}].designs[0][1].upper_materials: 12 entries");
    });
    merge("short")
        .code(1)
        .stderr(predicate::str::contains(format!(
            "{}: not a usable checkpoint: {field}",
            shard(1).display()
        )));
}

#[test]
fn report_refuses_an_empty_truncated_or_garbage_ranking() {
    let dir = tempfile::tempdir().unwrap();
    let out = finished_search(dir.path());
    let ranking = std::fs::read(out.join("ranking.json")).unwrap();
    cushion()
        .args(["report"])
        .arg(&out)
        .args(["--out", "-"])
        .assert()
        .success();
    for text in [&b""[..], &ranking[..ranking.len() / 2], &b"garbage"[..]] {
        std::fs::write(out.join("ranking.json"), text).unwrap();
        cushion()
            .args(["report"])
            .arg(&out)
            .args(["--out", "-"])
            .assert()
            .code(1)
            .stderr(predicate::str::contains(format!(
                "{}",
                out.join("ranking.json").display()
            )));
    }
}

#[test]
fn a_search_above_the_memory_limit_is_refused_with_the_estimate_and_the_field() {
    let dir = tempfile::tempdir().unwrap();
    cushion()
        .args([
            "search",
            small_spec(),
            "--quiet",
            "--max-memory",
            "1M",
            "--out",
        ])
        .arg(dir.path().join("o"))
        .assert()
        .code(1)
        .stderr(
            predicate::str::contains("the search needs about")
                .and(predicate::str::contains("more than --max-memory (1 MiB)"))
                .and(predicate::str::contains("space.")),
        );
    cushion()
        .args(["search", small_spec(), "--max-memory", "lots"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("--max-memory"));
}

#[test]
fn the_terminal_counts_agree_and_read_as_numbers() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let a = cushion()
        .args(["search", small_spec(), "--top", "1", "--out"])
        .arg(&out)
        .assert()
        .success();
    let o = a.get_output();
    let (stdout, stderr) = (
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    );
    let v: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("ranking.json")).unwrap()).unwrap();
    let c = &v["certificate"];
    let (n, solved, pruned) = (
        c["families"].as_u64().unwrap(),
        c["families_solved"].as_u64().unwrap(),
        c["families_pruned"].as_u64().unwrap(),
    );
    assert_eq!(solved + pruned, n);
    let note = format!("exact: of {n} families, {solved} hold a design");
    assert!(stderr.contains(&note), "{note}\n{stderr}");
    let summary =
        format!("of {n} families, {solved} were solved to optimality and {pruned} ruled out");
    assert!(stdout.contains(&summary), "{summary}\n{stdout}");
    assert!(!stderr.contains("pruned by height"), "{stderr}");
}

/// Without `--max-memory`, the process's own limit (`ulimit -v`) bounds the
/// search too: the estimate (119 MiB for the default, whole-seat search)
/// above a 39 MiB limit is refused before anything is built, naming the
/// limit, exit 1.
#[test]
fn the_process_memory_limit_refuses_a_search_before_it_starts() {
    let t = tempfile::tempdir().unwrap();
    let out = crate::util::cushion_under_ulimit(t.path(), "-v 40000", "search --out out");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("the process's memory limit (ulimit -v)"),
        "{stderr}"
    );
    assert!(stderr.contains("the search needs about"), "{stderr}");
    assert!(!t.path().join("out/ranking.json").exists());
}

/// A population search names its last two parts in the stage timings
/// (members' bounds and candidates, then the branch and bound), not as two
/// "done" stages.
#[test]
fn population_search_names_its_stages() {
    let dir = tempfile::tempdir().unwrap();
    let spec = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/designs/search-population.toml"
    );
    let out = cushion()
        .args(["search", spec, "--threads", "2", "--out"])
        .arg(dir.path().join("run"))
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(text.contains("(population stage: "), "{text}");
    assert!(text.contains("(branch-and-bound stage: "), "{text}");
    assert!(!text.contains("(done stage: "), "{text}");
}
