//! Input checks, write failures, exit codes and generated shell files at the
//! command line: what docs/inputs.md and docs/cli.md promise.

use std::path::Path;

struct Run {
    code: Option<i32>,
    stdout: String,
    stderr: String,
}

fn run_in(dir: &Path, args: &[&str]) -> Run {
    let out = crate::util::cushion()
        .current_dir(dir)
        .args(args)
        .output()
        .unwrap();
    Run {
        code: out.status.code(),
        stdout: String::from_utf8_lossy(&out.stdout).into(),
        stderr: String::from_utf8_lossy(&out.stderr).into(),
    }
}

/// A 2 s z-axis record at 1 kHz, `bad` written at sample 5 when given.
fn record(dir: &Path, bad: Option<f64>) {
    let mut s = String::from("t_s,az_ms2\n");
    for k in 0..2000 {
        let a = match bad {
            Some(v) if k == 5 => v,
            _ => (k as f64 * 0.05).sin(),
        };
        s += &format!("{},{a}\n", k as f64 * 1e-3);
    }
    std::fs::write(dir.join("rec.csv"), s).unwrap();
}

#[test]
fn vibration_settle_is_range_checked_against_the_record() {
    let t = tempfile::tempdir().unwrap();
    record(t.path(), None);
    for settle in ["1e18", "1.99", "-1"] {
        let r = run_in(t.path(), &["vibration", "rec.csv", "--settle", settle]);
        assert_eq!(r.code, Some(1), "{settle}: {}", r.stderr);
        assert!(
            r.stderr.contains("--settle")
                && r.stderr.contains("rec.csv")
                && r.stderr.contains("2.000 s"),
            "{settle}: {}",
            r.stderr
        );
    }
    let r = run_in(t.path(), &["vibration", "rec.csv", "--settle", "1"]);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
}

#[test]
fn vibration_refuses_accelerations_outside_1000_ms2() {
    let t = tempfile::tempdir().unwrap();
    record(t.path(), Some(-9.2e18));
    let r = run_in(t.path(), &["vibration", "rec.csv"]);
    assert_eq!(r.code, Some(1), "{}", r.stderr);
    for part in ["rec.csv", "'line 7, az_ms2'", "value -9.2e18", "1000 m/s²"] {
        assert!(r.stderr.contains(part), "{part}: {}", r.stderr);
    }
    assert!(r.stdout.is_empty(), "{}", r.stdout);
}

/// Every write failure is bad input (exit 1) naming the file, never a panic.
#[test]
fn write_failures_exit_1() {
    let t = tempfile::tempdir().unwrap();
    std::fs::create_dir(t.path().join("adir")).unwrap();
    std::fs::write(t.path().join("afile"), "x").unwrap();
    record(t.path(), None);
    for (args, needle) in [
        (
            &["simulate", "stiff", "--static", "--json", "adir"][..],
            "adir",
        ),
        (&["simulate", "stiff", "--static", "--csv", "adir"], "adir"),
        (
            &["simulate", "stiff", "--static", "--plot", "afile"],
            "afile",
        ),
        (
            &["simulate", "stiff", "--static", "--json", "afile/x.json"],
            "afile",
        ),
        (
            &[
                "apparent-mass",
                "--condition",
                "reference",
                "--plot",
                "adir",
            ],
            "adir",
        ),
        (&["materials", "--plot", "adir"], "adir"),
        (&["vibration", "rec.csv", "--json", "adir"], "adir"),
    ] {
        let r = run_in(t.path(), args);
        assert_eq!(r.code, Some(1), "{args:?}: {}", r.stderr);
        assert!(
            r.stderr.contains("error: ") && r.stderr.contains(needle),
            "{args:?}: {}",
            r.stderr
        );
        assert!(!r.stderr.contains("panicked"), "{args:?}: {}", r.stderr);
    }
}

/// Under a file-size limit the write fails (exit 1) and the previous file
/// is left whole; no temporary file stays behind.
#[cfg(unix)]
#[test]
fn a_failed_write_leaves_the_old_file_whole() {
    let t = tempfile::tempdir().unwrap();
    let good = "{\"previous\": true}\n";
    std::fs::write(t.path().join("old.json"), good).unwrap();
    let out = crate::util::cushion_under_ulimit(
        t.path(),
        "-f 8",
        "simulate stiff shaped-3mat --json old.json",
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("old.json") && stderr.contains("cannot write"),
        "{stderr}"
    );
    assert_eq!(
        std::fs::read_to_string(t.path().join("old.json")).unwrap(),
        good
    );
    let names: Vec<String> = std::fs::read_dir(t.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, vec!["old.json".to_string()]);
}

#[test]
fn report_with_nothing_to_write_is_bad_usage() {
    let t = tempfile::tempdir().unwrap();
    let r = run_in(t.path(), &["report", "shaped-3mat"]);
    assert_eq!(r.code, Some(2), "{}", r.stderr);
    assert!(r.stderr.contains("nothing to write"), "{}", r.stderr);
}

#[test]
fn apparent_mass_plot_prints_json_only_when_asked() {
    let t = tempfile::tempdir().unwrap();
    let r = run_in(
        t.path(),
        &[
            "apparent-mass",
            "--condition",
            "reference",
            "--plot",
            "am.svg",
        ],
    );
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    assert!(
        r.stdout.is_empty(),
        "{}",
        &r.stdout[..r.stdout.len().min(200)]
    );
    assert!(t.path().join("am.svg").exists());
    let r = run_in(
        t.path(),
        &[
            "apparent-mass",
            "--condition",
            "reference",
            "--plot",
            "am.svg",
            "--format",
            "json",
        ],
    );
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    assert_eq!(v["condition"], "reference");
    let r = run_in(t.path(), &["apparent-mass", "--condition", "reference"]);
    assert!(serde_json::from_str::<serde_json::Value>(&r.stdout).is_ok());
}

#[test]
fn smooth_errors_name_the_design() {
    let t = tempfile::tempdir().unwrap();
    let r = run_in(t.path(), &["smooth", "stiff", "--out", "s.toml"]);
    assert_eq!(r.code, Some(1), "{}", r.stderr);
    assert!(r.stderr.starts_with("error: stiff: "), "{}", r.stderr);
}

#[test]
fn completions_and_man_page() {
    let t = tempfile::tempdir().unwrap();
    let r = run_in(t.path(), &["completions", "bash"]);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    for sub in ["simulate", "search", "vibration", "completions", "man"] {
        assert!(r.stdout.contains(sub), "{sub}");
    }
    for shell in ["zsh", "fish", "elvish", "powershell"] {
        let r = run_in(t.path(), &["completions", shell]);
        assert_eq!(r.code, Some(0), "{shell}: {}", r.stderr);
        assert!(r.stdout.contains("cushion"), "{shell}");
    }
    assert_eq!(run_in(t.path(), &["completions", "tcsh"]).code, Some(2));
    let r = run_in(t.path(), &["man"]);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    assert!(
        r.stdout.lines().any(|l| l.starts_with(".TH cushion 1")),
        "{}",
        r.stdout
    );
    for sub in [
        "apparent-mass",
        "fit",
        "materials",
        "simulate",
        "search",
        "merge",
        "sweep",
        "smooth",
        "comfort",
        "weighting",
        "spectrum",
        "report",
        "check",
        "material",
        "vibration",
        "calibrate",
        "population",
        "completions",
        "man",
    ] {
        // roff writes a hyphen as `\-`.
        let name = sub.replace('-', "\\-");
        assert!(r.stdout.contains(&name), "{name}");
    }
    // Where groff is installed, the page also formats without a warning.
    if let Ok(mut child) = std::process::Command::new("groff")
        .args(["-K", "utf8", "-man", "-Tutf8", "-ww", "-z"])
        .stdin(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
    {
        use std::io::Write;
        child
            .stdin
            .take()
            .unwrap()
            .write_all(r.stdout.as_bytes())
            .unwrap();
        let out = child.wait_with_output().unwrap();
        assert!(out.status.success());
        let warnings = String::from_utf8_lossy(&out.stderr);
        assert!(warnings.trim().is_empty(), "groff: {warnings}");
    }
}

/// Fuzz finding: a stress of 1e308 kPa became an infinite stress in Pa.
#[test]
fn compression_values_too_large_for_si_are_refused() {
    let e = cushion::io::compression_csv::parse_compression_csv(
        "strain,stress_kpa\n0,0\n0.1,1e308\n0.2,3\n",
        "c.csv",
        None,
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("c.csv")
            && e.contains("'stress_kpa'")
            && e.contains("line 3")
            && e.contains("too large"),
        "{e}"
    );
}
