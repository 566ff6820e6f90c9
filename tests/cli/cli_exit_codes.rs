//! Exit codes: 0 success, 1 bad input (a file, field or value that cannot be
//! used, including a numeric flag out of its range), 2 bad usage (clap's
//! argument errors), as docs/cli.md says.

use crate::util;

fn code(args: &[&str]) -> (Option<i32>, String) {
    let t = tempfile::tempdir().unwrap();
    let out = util::cushion()
        .current_dir(t.path())
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

#[test]
fn usage_errors_exit_2() {
    for args in [
        &["simulate", "stiff", "--no-such-flag"][..],
        &["simulate"], // missing DESIGN
        &["no-such-command"],
        &["comfort", "stiff", "--duration", "abc"], // not a number
        &["fit", "--data", "x.csv", "--starts", "-3"], // not an unsigned integer
        &[
            "apparent-mass",
            "--condition",
            "reference",
            "--format",
            "xml",
        ],
        &[
            "comfort",
            "stiff",
            "--spectrum",
            "EM6",
            "--time-history",
            "r.csv",
        ], // conflicting flags
        &["simulate", "stiff", "--json", ""], // empty output path
    ] {
        let (c, err) = code(args);
        assert_eq!(c, Some(2), "{args:?}: {err}");
        assert!(err.contains("error"), "{args:?}: {err}");
    }
}

#[test]
fn bad_input_exits_1() {
    for (args, needle) in [
        (
            &["simulate", "no-such-design.toml"][..],
            "no-such-design.toml",
        ),
        (&["simulate", "stiff", "--f-step", "0"], "--f-step"),
        (&["simulate", "stiff", "--amplitude", "nan"], "--amplitude"),
        (&["comfort", "stiff", "--spectrum", "EM42"], "--spectrum"),
        (
            &["apparent-mass", "--condition", "no-such-condition"],
            "no-such-condition",
        ),
        (&["fit", "--data", "missing.csv"], "missing.csv"),
        (&["weighting", "Wq"], "Wq"),
        (&["spectrum", "EM6", "--df", "-1"], "--df"),
    ] {
        let (c, err) = code(args);
        assert_eq!(c, Some(1), "{args:?}: {err}");
        assert!(
            err.starts_with("error: ") && err.contains(needle),
            "{args:?}: {err}"
        );
    }
}

#[test]
fn help_and_version_exit_0() {
    for args in [
        &["--help"][..],
        &["--version"],
        &["simulate", "--help"],
        &["help", "comfort"],
    ] {
        assert_eq!(code(args).0, Some(0), "{args:?}");
    }
}
