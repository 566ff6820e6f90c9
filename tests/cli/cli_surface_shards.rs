//! Surface searches split over machines and interrupted (docs/search.md,
//! "The surface search"): `--shard I/N` then `cushion merge` gives the
//! one-machine folder byte for byte, also through the Slurm job scripts'
//! two-phase path; a SIGTERM checkpoints and `--resume` finishes with the
//! uninterrupted result.

use crate::util;
use std::path::{Path, PathBuf};

/// A regions search of one layer of MAT1–MAT3 on 24 mm cells (0.2 s).
const SPEC: &str = "name = \"s\"\ntop_k = 2\nranking_size = 6\n[space]\nsurface = true\ngeometry = [\"flat\"]\nlayers = [1]\n\
                    materials = [\"MAT1\", \"MAT2\", \"MAT3\"]\nassignment = \"regions\"\nmax_pieces = 3\nmin_piece_mm = 48\nset_sizes = [2]\n[fidelity]\ncandidates = 4\n\
                    [space.grid]\nlateral_pitch_mm = 24\nfore_aft_pitch_mm = 24\nwidth_mm = 480\ndepth_mm = 456\n";

/// Six foams in sets of 2 and 3 on 12 mm cells: a few seconds, long enough
/// to be interrupted.
const LONG_SPEC: &str = "name = \"long\"\ntop_k = 2\nranking_size = 6\n[space]\nsurface = true\ngeometry = [\"flat\"]\nlayers = [1]\n\
                    materials = [\"MAT1\", \"MAT2\", \"MAT3\", \"PU-SOFT\", \"PU-FIRM\", \"HR-TABULATED\"]\nset_sizes = [2, 3]\n[fidelity]\ncandidates = 4\n\
                    [space.grid]\nlateral_pitch_mm = 12\nfore_aft_pitch_mm = 12\nwidth_mm = 480\ndepth_mm = 456\n";

/// Every file under `dir`, relative, sorted.
fn files(dir: &Path) -> Vec<PathBuf> {
    fn walk(root: &Path, d: &Path, out: &mut Vec<PathBuf>) {
        for e in std::fs::read_dir(d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(root, &p, out);
            } else {
                out.push(p.strip_prefix(root).unwrap().to_path_buf());
            }
        }
    }
    let mut v = Vec::new();
    walk(dir, dir, &mut v);
    v.sort();
    v
}

/// `got` holds exactly the files of `want`, byte for byte.
fn assert_same_folder(want: &Path, got: &Path, what: &str) {
    let (a, b) = (files(want), files(got));
    assert_eq!(a, b, "{what}: the file lists differ");
    for f in &a {
        assert!(
            std::fs::read(want.join(f)).unwrap() == std::fs::read(got.join(f)).unwrap(),
            "{what}: {} differs",
            f.display()
        );
    }
}

fn search(args: &[&std::ffi::OsStr]) {
    util::cushion()
        .arg("search")
        .args(args)
        .arg("--quiet")
        .assert()
        .success();
}

#[test]
fn surface_shards_merge_into_the_one_machine_folder() {
    let dir = tempfile::tempdir().unwrap();
    let p = |s: &str| dir.path().join(s);
    let spec = util::write(dir.path(), "spec.toml", SPEC);
    search(&[spec.as_os_str(), "--out".as_ref(), p("whole").as_os_str()]);
    let whole_files = files(&p("whole"));
    for f in [
        "ranking.json",
        "ranking.csv",
        "regions.json",
        "designs/rank-01.toml",
        "designs/regions.toml",
        "plots/pressure-map-rank-01.svg",
    ] {
        assert!(
            whole_files.contains(&PathBuf::from(f)),
            "{f}: {whole_files:?}"
        );
    }
    // Family shards under the layout of deploy/slurm (WORKDIR/shard-I).
    let work = p("work");
    for i in 0..3 {
        let out = work.join(format!("shard-{i}"));
        search(&[
            spec.as_os_str(),
            "--shard".as_ref(),
            format!("{i}/3").as_ref(),
            "--out".as_ref(),
            out.as_os_str(),
        ]);
        assert!(out.join("shard.json").exists() && !out.join("ranking.json").exists());
    }
    util::cushion()
        .args(["merge", "--quiet", "--out"])
        .arg(p("merged"))
        .arg(work.join("shard-2"))
        .arg(work.join("shard-0"))
        .arg(work.join("shard-1"))
        .assert()
        .success();
    assert_same_folder(&p("whole"), &p("merged"), "merge of 3 surface shards");
    // The two-phase path of deploy/slurm: the screen merge finishes a search
    // without nonlinear sweeps, the sweep tasks do nothing and the final
    // merge takes the screened folder.
    let repo = Path::new(env!("CARGO_MANIFEST_DIR"));
    let script = |name: &str, args: &[&str], env: &[(&str, &str)]| {
        let out = std::process::Command::new("bash")
            .arg(repo.join("deploy/slurm").join(name))
            .args(args)
            .envs(env.iter().copied())
            .env("CUSHION_BIN", util::cushion_bin())
            .env("CUSHION_THREADS", "1")
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{name} {args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    };
    let w = work.to_str().unwrap();
    script("merge.sbatch", &["--screen", "3", w], &[]);
    for i in ["0", "1"] {
        script(
            "sweep.sbatch",
            &[w],
            &[("SLURM_ARRAY_TASK_ID", i), ("SLURM_ARRAY_TASK_COUNT", "2")],
        );
    }
    script("merge.sbatch", &["--sweeps", "2", w], &[]);
    assert_same_folder(
        &p("whole"),
        &work.join("result"),
        "the Slurm two-phase path",
    );
}

#[test]
fn sigterm_during_a_surface_search_and_resume_give_the_uninterrupted_result() {
    let dir = tempfile::tempdir().unwrap();
    let spec = util::write(dir.path(), "spec.toml", LONG_SPEC);
    let out = dir.path().join("run");
    util::terminate_search(&[spec.as_os_str()], &out, 600);
    search(&["--resume".as_ref(), out.as_os_str()]);
    let straight = dir.path().join("straight");
    search(&[
        spec.as_os_str(),
        "--threads".as_ref(),
        "1".as_ref(),
        "--out".as_ref(),
        straight.as_os_str(),
    ]);
    for f in [
        "ranking.json",
        "ranking.csv",
        "pareto.json",
        "designs/rank-01.toml",
        "designs/rank-02.toml",
        "plots/pressure-map-rank-01.svg",
    ] {
        assert!(
            std::fs::read(out.join(f)).unwrap() == std::fs::read(straight.join(f)).unwrap(),
            "{f} differs after SIGTERM and resume"
        );
    }
}

/// A surface search over a population (docs/search.md, "A population over
/// occupant surfaces") as 2 merged shards: the merge runs the population
/// stage as the one machine does, and every file (with `population.json`,
/// `population.csv`, `designs/population-01.toml`) is the same; `cushion
/// report` on the folder shows the population's best design per member.
#[test]
fn surface_population_shards_merge_into_the_one_machine_folder() {
    let dir = tempfile::tempdir().unwrap();
    let p = |s: &str| dir.path().join(s);
    let spec = util::write(
        dir.path(),
        "spec.toml",
        &(SPEC
            .replace(
                "assignment = \"regions\"\nmax_pieces = 3\nmin_piece_mm = 48\n",
                "",
            )
            .replace("set_sizes = [2]", "set_sizes = [1, 2]")
            .replace(
                "materials = [\"MAT1\", \"MAT2\", \"MAT3\"]",
                "materials = [\"MAT1\", \"MAT3\"]",
            )
            + "[population]\nfile = \"percentiles\"\nobjective = \"worst\"\n"),
    );
    search(&[spec.as_os_str(), "--out".as_ref(), p("whole").as_os_str()]);
    for f in [
        "population.json",
        "population.csv",
        "designs/population-01.toml",
    ] {
        assert!(p("whole").join(f).is_file(), "{f}");
    }
    // The folder's page shows the population's best design per member, as
    // population.json has it.
    util::cushion()
        .arg("report")
        .arg(p("whole"))
        .arg("--out")
        .arg(p("page.html"))
        .assert()
        .success();
    let page = std::fs::read_to_string(p("page.html")).unwrap();
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(p("whole/population.json")).unwrap())
            .unwrap();
    let best = &v["ranking"][0];
    let section = &page[page
        .find("<section id=\"population\">")
        .expect("a population section")..];
    assert!(section.contains(&format!(
        "{:.4}",
        best["aggregate_static_pmr"].as_f64().unwrap()
    )));
    let members = best["members"].as_array().unwrap();
    assert_eq!(members.len(), 6);
    for m in members {
        assert!(section.contains(m["label"].as_str().unwrap()), "{m}");
    }
    for i in 0..2 {
        search(&[
            spec.as_os_str(),
            "--shard".as_ref(),
            format!("{i}/2").as_ref(),
            "--out".as_ref(),
            p(&format!("shard-{i}")).as_os_str(),
        ]);
    }
    util::cushion()
        .args(["merge", "--quiet", "--out"])
        .arg(p("merged"))
        .arg(p("shard-1"))
        .arg(p("shard-0"))
        .assert()
        .success();
    assert_same_folder(
        &p("whole"),
        &p("merged"),
        "merge of 2 surface population shards",
    );
}
