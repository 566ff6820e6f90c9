//! The Python package (`python/`, docs/python.md): its wheel built with
//! maturin for the validators' interpreter, installed into that
//! environment, and its pytest suite (`python/tests`) run against the
//! `cushion` binary under test. Needs `CUSHION_VALIDATOR_PYTHON` with
//! maturin, pytest, numpy, pandas and matplotlib (`.ci/setup` installs
//! them); the rule for a missing one is `util::real_service`'s.

use crate::util;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// What the build and the suite import.
const MODULES: [&str; 5] = ["maturin", "pytest", "numpy", "pandas", "matplotlib"];

/// The validators' interpreter, when it has [`MODULES`] too.
fn package_python() -> Result<PathBuf, String> {
    let python = util::validator_python()?;
    let import = format!("import {}", MODULES.join(", "));
    let out = Command::new(&python)
        .args(["-c", &import])
        .output()
        .map_err(|e| format!("{}: cannot run: {e}", python.display()))?;
    if !out.status.success() {
        let err = String::from_utf8_lossy(&out.stderr);
        return Err(format!(
            "{}: `{import}` failed: {}",
            python.display(),
            err.lines().last().unwrap_or("").trim()
        ));
    }
    Ok(python)
}

/// Standard output and error of `out`, for a failure message.
fn text(out: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    )
}

/// Runs `cmd`; panics with its output unless it exits 0.
fn run(what: &str, cmd: &mut Command) -> Output {
    let out = cmd
        .output()
        .unwrap_or_else(|e| panic!("{what}: cannot run: {e}"));
    assert!(out.status.success(), "{what} failed:\n{}", text(&out));
    out
}

#[test]
fn python_package_builds_installs_and_passes_its_pytest_suite() {
    let Some(python) = util::real_service("python package", package_python()) else {
        return;
    };
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    // The root's target folder: the extension is built in the dev profile
    // with the root's profile settings, so the dependencies compiled for
    // these tests are reused where their features agree.
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target"));
    let wheels = target.join("python-wheels");
    let _ = std::fs::remove_dir_all(&wheels);
    run(
        "maturin build",
        Command::new(&python)
            .args(["-m", "maturin", "build", "--profile", "dev", "--quiet"])
            .arg("--manifest-path")
            .arg(root.join("python/Cargo.toml"))
            .arg("--interpreter")
            .arg(&python)
            .arg("--out")
            .arg(&wheels)
            .env("CARGO_TARGET_DIR", &target),
    );
    let wheel: Vec<PathBuf> = std::fs::read_dir(&wheels)
        .unwrap_or_else(|e| panic!("{}: {e}", wheels.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "whl"))
        .collect();
    assert_eq!(
        wheel.len(),
        1,
        "one wheel in {}: {wheel:?}",
        wheels.display()
    );
    run(
        "pip install of the wheel",
        Command::new(&python)
            .args(["-m", "pip", "install", "--quiet", "--no-index", "--no-deps"])
            .args(["--force-reinstall", "--disable-pip-version-check"])
            .arg(&wheel[0]),
    );
    // From the root, so that `import cushion` finds the installed package
    // and not the sources in python/cushion.
    let out = Command::new(&python)
        .args([
            "-m",
            "pytest",
            "-q",
            "-rs",
            "-p",
            "no:cacheprovider",
            "python/tests",
        ])
        .current_dir(root)
        .env("CUSHION_BIN", util::cushion_bin())
        .env("PYTHONDONTWRITEBYTECODE", "1")
        .env("MPLBACKEND", "Agg")
        .output()
        .unwrap_or_else(|e| panic!("pytest: cannot run: {e}"));
    let report = text(&out);
    assert!(
        out.status.success(),
        "pytest python/tests failed:\n{report}"
    );
    let summary = report
        .lines()
        .rev()
        .find(|l| l.contains(" passed"))
        .unwrap_or_else(|| panic!("pytest ran no test:\n{report}"));
    // Under CI every test runs: .ci/setup installs what the suite imports.
    if util::under_ci() {
        assert!(
            !summary.contains("skipped"),
            "pytest skipped tests under CI=true:\n{report}"
        );
    }
}
