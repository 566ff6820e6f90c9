//! The limits of the numeric flags (docs/cli.md, "Limits"): a value out of
//! range exits 1 at once with a message naming the flag, the value and the
//! range, instead of allocating without bound (issue 9: `--duration 1e9`
//! aborted while allocating 6.4 TB) or running for days.

use crate::util;
use std::time::{Duration, Instant};

fn refused(args: &[&str], flag: &str) {
    let t = tempfile::tempdir().unwrap();
    let start = Instant::now();
    let out = util::cushion()
        .current_dir(t.path())
        .args(args)
        .timeout(Duration::from_secs(60))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
    assert!(
        err.starts_with("error: ") && err.contains(flag),
        "{args:?}: {err}"
    );
    assert!(
        !err.contains("panicked") && !err.contains("memory allocation"),
        "{args:?}: {err}"
    );
    assert!(out.stdout.is_empty(), "{args:?}: nothing is computed");
    assert!(
        start.elapsed() < Duration::from_secs(30),
        "{args:?}: refused before any work"
    );
}

/// Issue 9 reproduction: `comfort shaped-3mat --spectrum EM6 --duration 1e9`
/// and `--sample-rate 1e9`.
#[test]
fn comfort_record_size_is_capped() {
    refused(
        &[
            "comfort",
            "shaped-3mat",
            "--spectrum",
            "EM6",
            "--duration",
            "1e9",
        ],
        "--duration",
    );
    refused(
        &[
            "comfort",
            "shaped-3mat",
            "--spectrum",
            "EM6",
            "--sample-rate",
            "1e9",
        ],
        "--sample-rate",
    );
    // Each within its own range, but 3600 s × 20 kHz = 7.2e7 samples > 1e7.
    refused(
        &[
            "comfort",
            "shaped-3mat",
            "--spectrum",
            "EM6",
            "--duration",
            "3600",
            "--sample-rate",
            "20000",
        ],
        "samples",
    );
    refused(
        &[
            "comfort",
            "shaped-3mat",
            "--spectrum",
            "EM6",
            "--duration",
            "inf",
        ],
        "--duration",
    );
    refused(
        &[
            "comfort",
            "shaped-3mat",
            "--spectrum",
            "EM6",
            "--settle",
            "nan",
        ],
        "--settle",
    );
}

/// Every frequency grid from flags has at most 1e5 points, frequencies at
/// most 1000 Hz.
#[test]
fn frequency_grids_are_capped() {
    refused(&["simulate", "stiff", "--f-step", "1e-9"], "--f-step");
    refused(&["simulate", "stiff", "--f-max", "1e9"], "--f-max");
    refused(&["simulate", "stiff", "--f-min", "-1"], "--f-min");
    refused(
        &["simulate", "stiff", "--nonlinear", "--f-step", "0.001"],
        "nonlinear",
    );
    refused(
        &[
            "apparent-mass",
            "--condition",
            "reference",
            "--f-step",
            "1e-7",
        ],
        "--f-step",
    );
    refused(
        &[
            "apparent-mass",
            "--condition",
            "reference",
            "--f-max",
            "inf",
        ],
        "--f-max",
    );
    refused(&["fit", "--data", "am.csv", "--f-step", "1e-7"], "--f-step");
    refused(&["spectrum", "EM6", "--df", "1e-9"], "--df");
    refused(&["spectrum", "EM6", "--f-max", "1e300"], "--f-max");
    refused(&["weighting", "Wk", "--f", "1,inf"], "--f");
    refused(&["weighting", "Wk", "--f", "1e6"], "--f");
}

/// Other numeric flags: finite and in range.
#[test]
fn other_numeric_flags_are_checked() {
    refused(&["simulate", "stiff", "--amplitude", "1e9"], "--amplitude");
    refused(
        &["simulate", "stiff", "--densification", "1"],
        "--densification",
    );
    refused(&["materials", "--densification", "-0.5"], "--densification");
    refused(
        &["fit", "--data", "am.csv", "--starts", "4294967296"],
        "--starts",
    );
    refused(
        &["fit", "--data", "am.csv", "--masses", "1e308,6"],
        "--masses",
    );
    refused(
        &["smooth", "shaped-3mat", "--max-iterations", "4294967296"],
        "--max-iterations",
    );
    refused(&["smooth", "shaped-3mat", "--lambda", "inf"], "--lambda");
    refused(
        &["smooth", "shaped-3mat", "--min-thickness-mm", "0"],
        "--min-thickness-mm",
    );
    refused(
        &[
            "smooth",
            "shaped-3mat",
            "--min-thickness-mm",
            "50",
            "--max-thickness-mm",
            "40",
        ],
        "--max-thickness-mm",
    );
}

/// Values at the edge of a range are accepted (the limits are not off by one).
#[test]
fn limits_themselves_are_accepted() {
    let t = tempfile::tempdir().unwrap();
    let ok = |args: &[&str]| {
        let out = util::cushion()
            .current_dir(t.path())
            .args(args)
            .output()
            .unwrap();
        assert_eq!(
            out.status.code(),
            Some(0),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    };
    // 1e5 points exactly: 0.01 … 1000 Hz by 0.01 Hz.
    ok(&[
        "spectrum", "EM6", "--f-min", "0.01", "--f-max", "1000", "--df", "0.01", "--format", "csv",
    ]);
    ok(&["weighting", "Wk", "--f", "1000"]);
    ok(&[
        "simulate",
        "stiff",
        "--amplitude",
        "100",
        "--nonlinear",
        "--f-min",
        "2",
        "--f-max",
        "2",
    ]);
}
