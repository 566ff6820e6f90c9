//! Running the Python validators of `tests/validators/` from a Rust test.
//!
//! The interpreter is the one named by `CUSHION_VALIDATOR_PYTHON` (CI points
//! it at a venv with the validators' packages, made by `.ci/setup`). When it
//! is unset, or lacks a package the validator needs, the check cannot run:
//! under `CI=true` that fails the test; elsewhere the test prints one line
//! saying what it could not check and why, and returns.

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// `tests/validators/NAME`.
pub fn script(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/validators")
        .join(name)
}

/// `tests/data/NAME`.
pub fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

fn cannot_check(what: &str, why: &str) -> Option<PathBuf> {
    if std::env::var("CI").is_ok_and(|v| v == "true") {
        panic!("cannot check {what}: {why}; run .ci/setup to make the validator venv and set CUSHION_VALIDATOR_PYTHON to its python");
    }
    println!(
        "not checked: {what} ({why}; set CUSHION_VALIDATOR_PYTHON to a python with the package)"
    );
    None
}

/// The validator interpreter, if it is set and imports every one of
/// `packages`; otherwise see the module docs (`what` names the check).
pub fn python_with(what: &str, packages: &[&str]) -> Option<PathBuf> {
    let Some(py) = std::env::var_os("CUSHION_VALIDATOR_PYTHON") else {
        return cannot_check(what, "CUSHION_VALIDATOR_PYTHON is not set");
    };
    let py = PathBuf::from(py);
    for p in packages {
        let ok = Command::new(&py)
            .args(["-c", &format!("import {p}")])
            .output()
            .is_ok_and(|o| o.status.success());
        if !ok {
            return cannot_check(
                what,
                &format!("{} cannot import the Python package '{p}'", py.display()),
            );
        }
    }
    Some(py)
}

/// Runs validator `name` with `args` under `python`; panics with its output
/// unless it exits 0.
pub fn run(python: &Path, name: &str, args: &[&std::ffi::OsStr]) -> Output {
    let out = Command::new(python)
        .arg(script(name))
        .args(args)
        .output()
        .unwrap_or_else(|e| panic!("cannot run {}: {e}", python.display()));
    assert!(
        out.status.success(),
        "{name} failed:\n{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    out
}
