//! The sharded search on a real Slurm: runs `tests/slurm/run.sh` with the
//! test-built `cushion`.
//!
//! The script starts a one-node cluster (munged, slurmctld, slurmd) on
//! localhost, runs `tests/slurm/spec.toml` on one machine, submits the
//! two-phase job with `deploy/slurm/submit.sh` (a 4-shard family array, the
//! screen merge, a 3-shard sweep array, the final merge) and compares every
//! merged result file byte for byte with the one-machine run; then it
//! re-submits into the same folder, so that every family and sweep shard
//! resumes from its checkpoint, and compares again; `submit.sh` must refuse
//! the folder for another shard count; merge jobs given three of the four
//! family shards, or two of the three sweep shards, must fail and name the
//! missing one; the one-phase job (`SWEEP_SHARDS=0`) must give the
//! one-machine result too. It stops its daemons by PID and removes its
//! state whatever happens.
//!
//! It needs Debian's slurm-wlm and munge and root (the daemons run as
//! root); without them it says so and returns, or fails under `CI=true`
//! (`real_service` in tests/util/mod.rs); `sudo bash .ci/setup` installs
//! them. `cargo test --test services slurm:: -- --nocapture` shows the job
//! timings.

use crate::util;
use std::process::Command;
use std::sync::Mutex;

/// The two tests run one at a time, so that the timings the Slurm test
/// prints are not those of a machine busy with the other.
static SERIAL: Mutex<()> = Mutex::new(());

/// The commands `tests/slurm/run.sh` runs (Debian's slurm-wlm and munge).
const SLURM_COMMANDS: [&str; 10] = [
    "munged",
    "munge",
    "unmunge",
    "slurmctld",
    "slurmd",
    "sbatch",
    "scontrol",
    "sinfo",
    "squeue",
    "scancel",
];

#[test]
fn sharded_search_on_slurm_merges_to_the_one_machine_result() {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let need = util::commands_on_path(&SLURM_COMMANDS, "slurm-wlm, munge")
        .and_then(|()| util::root("a one-node Slurm cluster (munged, slurmctld, slurmd)"));
    if util::real_service("sharded search on Slurm", need).is_none() {
        return;
    }
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/slurm/run.sh");
    let bin = env!("CARGO_BIN_EXE_cushion");
    // run.sh bounds every step itself (daemons, jobs); this outer
    // bound only guards against a defect in the script. On SIGTERM the script
    // still stops its daemons and removes its state.
    let out = Command::new("timeout")
        .args(["--kill-after=30", "900", "bash", script, bin])
        .env_remove("SLURM_CONF")
        .output()
        .unwrap_or_else(|e| panic!("cannot run {script} under timeout: {e}"));
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    println!("{stdout}");
    eprintln!("{stderr}");
    assert!(
        out.status.success(),
        "{script} failed ({}); see its messages above; the last lines:\n{}",
        out.status,
        stderr
            .lines()
            .rev()
            .take(5)
            .collect::<Vec<_>>()
            .into_iter()
            .rev()
            .collect::<Vec<_>>()
            .join("\n")
    );
    assert!(
        stderr.contains("slurm test: PASSED"),
        "{script} exited 0 without reporting PASSED"
    );
    for what in [
        "two-phase run",
        "resubmitted (shards resume)",
        "one-phase run (SWEEP_SHARDS=0)",
    ] {
        assert!(
            stderr.lines().any(|l| l.contains(&format!("{what}: the "))
                && l.contains("byte-identical to the one-machine run")),
            "{script}: no byte-identical comparison reported for the {what}"
        );
    }
    for said in [
        "every family and sweep shard resumed from its checkpoint",
        "submit.sh refuses to reuse the folder",
        "a merge job with shard 3 missing failed and named it",
        "a merge job with sweep shard 2 missing failed and named it",
    ] {
        assert!(stderr.contains(said), "{script}: did not report: {said}");
    }
    for job in [
        "shard-0", "shard-1", "shard-2", "shard-3", "screen", "sweep-0", "sweep-1", "sweep-2",
        "merge",
    ] {
        assert!(
            stdout.lines().any(|l| l.starts_with(job)),
            "no timing line for {job} in:\n{stdout}"
        );
    }
}

/// The block scalar under `args: - |` of a manifest's container, dedented.
fn container_script(manifest: &str, file: &str) -> String {
    let lines: Vec<&str> = manifest.lines().collect();
    let start = lines
        .iter()
        .position(|l| l.trim() == "- |")
        .unwrap_or_else(|| panic!("{file}: no `- |` script under args"));
    let indent = lines[start + 1].len() - lines[start + 1].trim_start().len();
    let mut script = String::new();
    for l in &lines[start + 1..] {
        if !l.trim().is_empty() && l.len() - l.trim_start().len() < indent {
            break;
        }
        script += l.get(indent..).unwrap_or("");
        script.push('\n');
    }
    script
}

/// The value of the first `key: value` line (quotes removed).
fn field<'a>(manifest: &'a str, key: &str, file: &str) -> &'a str {
    manifest
        .lines()
        .find_map(|l| l.trim().strip_prefix(&format!("{key}:")))
        .map(|v| v.trim().trim_matches('"'))
        .unwrap_or_else(|| panic!("{file}: no `{key}:`"))
}

/// The value of env variable `name` in a manifest (the `value:` line after
/// `- name: NAME`).
fn env_value(yaml: &str, name: &str, file: &str) -> String {
    let mut it = yaml
        .lines()
        .skip_while(|l| l.trim() != format!("- name: {name}"));
    it.next().unwrap_or_else(|| panic!("{file}: no env {name}"));
    field(
        it.next()
            .unwrap_or_else(|| panic!("{file}: env {name} has no value")),
        "value",
        file,
    )
    .to_string()
}

/// Every result file of the one-machine run `one` must be in `result` with
/// the same bytes; returns how many were compared.
fn assert_same_result(one: &std::path::Path, result: &std::path::Path, what: &str) -> usize {
    let mut compared = 0;
    let mut stack = vec![one.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
                continue;
            }
            let rel = p.strip_prefix(one).unwrap();
            if rel == std::path::Path::new("checkpoint.json")
                || rel == std::path::Path::new(".lock")
            {
                continue;
            }
            let merged = result.join(rel);
            assert!(
                std::fs::read(&merged).ok() == std::fs::read(&p).ok(),
                "{what}: {}: the merged file differs from the one-machine run",
                rel.display()
            );
            compared += 1;
        }
    }
    assert!(
        compared >= 5,
        "{what}: only {compared} result files compared"
    );
    compared
}

/// The Kubernetes manifests cannot run here (no cluster), but their pods'
/// shell commands can, in the order of `kubectl apply`: each family shard
/// pod's script with its `JOB_COMPLETION_INDEX` (the volume and the
/// ConfigMap replaced by folders), the screen merge pod's, each sweep
/// shard pod's, then the final merge pod's; the result must equal the
/// one-machine run byte for byte. A second pass over finished shards of
/// either kind must take the resume branch. The merge pod with
/// `SWEEP_SHARDS=0` (the one-phase run) must give the same result from the
/// family shards alone.
#[test]
fn kubernetes_pod_commands_shard_and_merge_to_the_one_machine_result() {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let root = env!("CARGO_MANIFEST_DIR");
    let bin = std::path::Path::new(env!("CARGO_BIN_EXE_cushion"));
    let read = |name: &str| {
        let file = format!("{root}/deploy/k8s/{name}");
        let yaml = std::fs::read_to_string(&file).unwrap_or_else(|e| panic!("{file}: {e}"));
        (file, yaml)
    };
    let (shards_file, shards_yaml) = read("shards.yaml");
    let (screen_file, screen_yaml) = read("screen.yaml");
    let (sweeps_file, sweeps_yaml) = read("sweeps.yaml");
    let (merge_file, merge_yaml) = read("merge.yaml");
    // Both Indexed Jobs: completions = parallelism = the count variable,
    // and the merges agree with them.
    let indexed = |yaml: &str, file: &str, var: &str| -> usize {
        assert_eq!(field(yaml, "completionMode", file), "Indexed", "{file}");
        let n: usize = field(yaml, "completions", file).parse().unwrap();
        assert_eq!(
            field(yaml, "parallelism", file),
            n.to_string(),
            "{file}: parallelism ≠ completions"
        );
        assert_eq!(
            env_value(yaml, var, file),
            n.to_string(),
            "{file}: {var} ≠ completions"
        );
        n
    };
    let n = indexed(&shards_yaml, &shards_file, "SHARDS");
    let m = indexed(&sweeps_yaml, &sweeps_file, "SWEEP_SHARDS");
    assert!(
        n >= 2 && m >= 2,
        "the manifests shard both phases ({n} family shards, {m} sweep shards)"
    );
    assert_eq!(
        env_value(&screen_yaml, "SHARDS", &screen_file),
        n.to_string(),
        "{screen_file}: SHARDS ≠ the shard Job's completions"
    );
    assert_eq!(
        env_value(&merge_yaml, "SHARDS", &merge_file),
        n.to_string(),
        "{merge_file}: SHARDS ≠ the shard Job's completions"
    );
    assert_eq!(
        env_value(&merge_yaml, "SWEEP_SHARDS", &merge_file),
        m.to_string(),
        "{merge_file}: SWEEP_SHARDS ≠ the sweep Job's completions"
    );

    let dir = tempfile::tempdir().unwrap();
    let work = dir.path().join("work");
    std::fs::create_dir_all(&work).unwrap();
    let spec = format!("{root}/tests/slurm/spec.toml");
    let local = |script: String| {
        script
            .replace("/work/", &format!("{}/", work.display()))
            .replace("/spec/spec.toml", &spec)
    };
    let shard_script = local(container_script(&shards_yaml, &shards_file));
    let screen_script = local(container_script(&screen_yaml, &screen_file));
    let sweep_script = local(container_script(&sweeps_yaml, &sweeps_file));
    let merge_script = local(container_script(&merge_yaml, &merge_file));
    let path = format!(
        "{}:{}",
        bin.parent().unwrap().display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let sh = |script: &str, index: Option<usize>, sweep_shards: usize, what: &str| -> String {
        let mut cmd = Command::new("sh");
        cmd.arg("-c")
            .arg(script)
            .env("PATH", &path)
            .env("SHARDS", n.to_string())
            .env("SWEEP_SHARDS", sweep_shards.to_string())
            .env("THREADS", "1");
        if let Some(i) = index {
            cmd.env("JOB_COMPLETION_INDEX", i.to_string());
        }
        let out = cmd.output().unwrap();
        let text = format!(
            "{}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(
            out.status.success(),
            "{what} failed ({}):\n{text}",
            out.status
        );
        text
    };
    for pass in ["fresh", "resumed"] {
        for i in 0..n {
            let log = sh(
                &shard_script,
                Some(i),
                m,
                &format!("family shard pod {i} ({pass})"),
            );
            assert_eq!(
                log.contains("resuming from"),
                pass == "resumed",
                "family shard pod {i} ({pass}):\n{log}"
            );
        }
    }
    sh(&screen_script, None, m, "screen merge pod");
    let screen: serde_json::Value = serde_json::from_slice(
        &std::fs::read(work.join("screen/screen.json"))
            .expect("the screen pod wrote screen/screen.json"),
    )
    .unwrap();
    // Unit 0 is the stiff seat, units 1 … the nonlinear targets: at most
    // top_k = 2 of tests/slurm/spec.toml.
    let units = screen["sweep_units"]
        .as_u64()
        .expect("screen.json: sweep_units") as usize;
    assert!(
        (2..=3).contains(&units),
        "screen.json: {units} sweep units, expected the stiff seat and 1 to top_k = 2 targets"
    );
    assert!(
        !work.join("screen/ranking.json").exists(),
        "the screen merge must stop before the sweeps"
    );
    for pass in ["fresh", "resumed"] {
        for i in 0..m {
            let log = sh(
                &sweep_script,
                Some(i),
                m,
                &format!("sweep shard pod {i} ({pass})"),
            );
            assert_eq!(
                log.contains("resuming from"),
                pass == "resumed",
                "sweep shard pod {i} ({pass}):\n{log}"
            );
            let manifest: serde_json::Value = serde_json::from_slice(
                &std::fs::read(work.join(format!("sweep-{i}/shard.json"))).unwrap(),
            )
            .unwrap();
            assert_eq!(manifest["phase"], "sweep", "sweep-{i}/shard.json");
            assert_eq!(manifest["shard_count"], m, "sweep-{i}/shard.json");
        }
    }
    sh(&merge_script, None, m, "merge pod");

    let one = dir.path().join("one");
    let st = Command::new(bin)
        .args(["search", &spec, "--quiet", "--threads", "1", "--out"])
        .arg(&one)
        .output()
        .unwrap();
    assert!(
        st.status.success(),
        "one-machine search: {}",
        String::from_utf8_lossy(&st.stderr)
    );
    assert_same_result(&one, &work.join("result"), "two-phase pods");

    // The one-phase run: the merge pod with SWEEP_SHARDS=0 merges the family shards.
    std::fs::remove_dir_all(work.join("result")).unwrap();
    sh(&merge_script, None, 0, "merge pod (SWEEP_SHARDS=0)");
    assert_same_result(&one, &work.join("result"), "one-phase pods");
}
