//! `-` means standard output for every file-valued output option, and no
//! command ever creates a file named `-`. Each command runs in its own
//! temporary directory, so nothing is left in the repository.

use crate::util;
use serde_json::Value;
use std::path::Path;

struct Run {
    code: Option<i32>,
    stdout: String,
    stderr: String,
}

fn run_in(dir: &Path, args: &[&str]) -> Run {
    let out = util::cushion()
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

/// Every file in `dir`, recursively, relative to it.
fn files(dir: &Path) -> Vec<String> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p.clone());
            }
            out.push(p.strip_prefix(dir).unwrap().display().to_string());
        }
    }
    out
}

fn assert_no_dash_file(dir: &Path, args: &[&str]) {
    let f = files(dir);
    assert!(
        !f.iter().any(|p| p == "-" || p.ends_with("/-")),
        "{args:?} created a file named '-': {f:?}"
    );
}

/// A measured apparent-mass CSV for `fit`, from the CLI itself.
fn write_am_csv(dir: &Path) {
    let r = run_in(
        dir,
        &[
            "apparent-mass",
            "--condition",
            "reference",
            "--axis",
            "z",
            "--format",
            "csv",
        ],
    );
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    std::fs::write(dir.join("am.csv"), r.stdout).unwrap();
}

/// Issue 9 reproduction: `comfort --json -` wrote a file named `-`.
#[test]
fn comfort_json_to_stdout() {
    let t = tempfile::tempdir().unwrap();
    let r = run_in(
        t.path(),
        &[
            "comfort",
            "stiff",
            "--spectrum",
            "EM6",
            "--duration",
            "10",
            "--settle",
            "1",
            "--json",
            "-",
        ],
    );
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let v: Value = serde_json::from_str(&r.stdout).expect("stdout is the JSON report alone");
    assert_eq!(v["design"], "stiff");
    assert!(v["seat_percent"].as_f64().unwrap() > 0.0);
    assert!(
        r.stderr.contains("SEAT"),
        "the summary moves to stderr: {}",
        r.stderr
    );
    assert_no_dash_file(t.path(), &["comfort --json -"]);
}

/// `comfort --write-record -`: the floor record as CSV on stdout.
#[test]
fn comfort_record_to_stdout() {
    let t = tempfile::tempdir().unwrap();
    let r = run_in(
        t.path(),
        &[
            "comfort",
            "stiff",
            "--spectrum",
            "EM6",
            "--duration",
            "4",
            "--settle",
            "1",
            "--write-record",
            "-",
        ],
    );
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let mut lines = r.stdout.lines();
    assert_eq!(lines.next(), Some("t_s,accel_ms2"));
    // 4 s at the default 400 Hz.
    assert_eq!(lines.count(), 1600);
    assert_no_dash_file(t.path(), &["comfort --write-record -"]);
}

/// Issue 9 reproduction: `simulate --csv -` and `--json -`.
#[test]
fn simulate_csv_and_json_to_stdout() {
    let t = tempfile::tempdir().unwrap();
    let r = run_in(t.path(), &["simulate", "stiff", "--csv", "-"]);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let mut rdr = csv::Reader::from_reader(r.stdout.as_bytes());
    assert_eq!(&rdr.headers().unwrap()[3], "force_n");
    assert_eq!(rdr.records().count(), 13, "one row per column");
    assert!(r.stderr.contains("static: sink"));
    let r = run_in(t.path(), &["simulate", "stiff", "--json", "-"]);
    let v: Value = serde_json::from_str(&r.stdout).unwrap();
    assert_eq!(v["design"], "stiff");
    assert_no_dash_file(t.path(), &["simulate --csv - / --json -"]);
}

/// Issue 9 reproduction: `--plot -` for a directory of plots is refused as
/// a usage error, and creates nothing.
#[test]
fn plot_directory_cannot_be_stdout() {
    let t = tempfile::tempdir().unwrap();
    for args in [
        &["simulate", "stiff", "--plot", "-"][..],
        &["comfort", "stiff", "--spectrum", "EM6", "--plot", "-"],
    ] {
        let r = run_in(t.path(), args);
        assert_eq!(r.code, Some(2), "{args:?}: {}", r.stderr);
        assert!(
            r.stderr.contains("--plot takes a directory"),
            "{}",
            r.stderr
        );
        assert!(r.stdout.is_empty());
    }
    assert!(files(t.path()).is_empty(), "{:?}", files(t.path()));
}

/// A single-SVG plot option writes the SVG to stdout; the command's usual
/// stdout text moves to stderr.
#[test]
fn single_svg_to_stdout() {
    let t = tempfile::tempdir().unwrap();
    write_am_csv(t.path());
    for args in [
        &[
            "apparent-mass",
            "--condition",
            "reference",
            "--format",
            "json",
            "--plot",
            "-",
        ][..],
        &["materials", "--plot", "-"],
        &["fit", "--data", "am.csv", "--starts", "2", "--plot", "-"],
    ] {
        let r = run_in(t.path(), args);
        assert_eq!(r.code, Some(0), "{args:?}: {}", r.stderr);
        let body = r.stdout.trim_start();
        assert!(
            body.starts_with("<svg") || body.starts_with("<?xml"),
            "{args:?}: {}",
            &body[..body.len().min(80)]
        );
        assert!(r.stdout.trim_end().ends_with("</svg>"));
        assert!(!r.stderr.is_empty(), "{args:?}: the report goes to stderr");
    }
    assert_no_dash_file(t.path(), &["--plot -"]);
}

/// Issue 9 reproduction: `smooth --out -` writes the smoothed design file to
/// stdout, and it reads back as a design.
#[test]
fn smooth_out_to_stdout() {
    let t = tempfile::tempdir().unwrap();
    let r = run_in(
        t.path(),
        &[
            "smooth",
            "shaped-3mat",
            "--max-iterations",
            "2",
            "--out",
            "-",
        ],
    );
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let v: toml::Value = toml::from_str(&r.stdout).expect("stdout is the design file alone");
    assert_eq!(v["name"].as_str(), Some("shaped-3mat-smoothed"));
    assert!(
        r.stderr.contains("QP thickness stage"),
        "the log moves to stderr"
    );
    std::fs::write(t.path().join("s.toml"), &r.stdout).unwrap();
    let r = run_in(t.path(), &["simulate", "s.toml", "--static"]);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    assert_no_dash_file(t.path(), &["smooth --out -"]);
}

/// `fit --save-params -` writes the parameter file to stdout.
#[test]
fn fit_params_to_stdout() {
    let t = tempfile::tempdir().unwrap();
    write_am_csv(t.path());
    let r = run_in(
        t.path(),
        &[
            "fit",
            "--data",
            "am.csv",
            "--starts",
            "2",
            "--save-params",
            "-",
        ],
    );
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let v: toml::Value = toml::from_str(&r.stdout).unwrap();
    assert_eq!(v["set"][0]["id"].as_str(), Some("fitted"));
    assert!(r.stderr.contains("RMS modulus error"));
    assert_no_dash_file(t.path(), &["fit --save-params -"]);
}

/// Two outputs on standard output would mix: a usage error (exit 2).
#[test]
fn two_outputs_on_stdout_are_refused() {
    let t = tempfile::tempdir().unwrap();
    let r = run_in(
        t.path(),
        &["simulate", "stiff", "--json", "-", "--csv", "-"],
    );
    assert_eq!(r.code, Some(2), "{}", r.stderr);
    assert!(r.stderr.contains("--json and --csv"), "{}", r.stderr);
    assert!(r.stdout.is_empty());
    assert!(files(t.path()).is_empty());
}

/// The repository holds no file named `-` (one was committed by mistake once).
#[test]
fn repository_has_no_dash_file() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    assert!(
        !root.join("-").exists(),
        "a file named '-' is at the repository root"
    );
}
