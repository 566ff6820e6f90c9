//! What the integration-test binaries share: the `cushion` binary under
//! test, writing input files, and the rule for tests that need a real
//! service (a Slurm cluster, a browser, the Python validators).
//!
//! **Real services.** A test that needs a program this crate does not build
//! asks [`real_service`] whether it may run. When what it needs is missing,
//! a plain `cargo test` prints one line naming the test and the reason and
//! the test returns without checking anything; under CI (`CI=true`) the same
//! test fails with that reason, so that CI never passes a test it did not
//! run. `sudo bash .ci/setup` installs every such service (docs/testing.md).

// Each binary uses part of this module only.
#![allow(dead_code)]

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command as Proc;

/// The `cushion` binary that cargo built for these tests.
pub fn cushion_bin() -> &'static Path {
    Path::new(env!("CARGO_BIN_EXE_cushion"))
}

/// A command running the `cushion` binary under test.
pub fn cushion() -> assert_cmd::Command {
    assert_cmd::Command::new(cushion_bin())
}

/// The subcommands of the binary under test, in the order `cushion --help`
/// lists them (its `Commands:` section, without clap's own `help`).
pub fn subcommands() -> Vec<String> {
    let out = cushion().arg("--help").output().unwrap();
    assert!(out.status.success(), "cushion --help");
    let help = String::from_utf8(out.stdout).unwrap();
    let names = commands_in(&help);
    assert!(
        !names.is_empty(),
        "cushion --help lists no commands:\n{help}"
    );
    names
}

/// The command names of a `--help` text's `Commands:` section, without
/// clap's own `help` (empty when it has none).
pub fn commands_in(help: &str) -> Vec<String> {
    help.lines()
        .skip_while(|l| l.trim_end() != "Commands:")
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        .filter_map(|l| l.split_whitespace().next())
        .filter(|n| *n != "help")
        .map(str::to_string)
        .collect()
}

/// Starts `cushion search ARGS… --quiet --threads 1 --out OUT`, sends it
/// SIGTERM `after_ms` after its first checkpoint, and checks that it
/// stopped as an interrupted search should: exit 1, a message that says so
/// and names `--resume`, and no ranking written.
pub fn terminate_search(args: &[&std::ffi::OsStr], out: &Path, after_ms: u64) {
    let child = std::process::Command::new(cushion_bin())
        .arg("search")
        .args(args)
        .args(["--quiet", "--threads", "1", "--out"])
        .arg(out)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // The first checkpoint is written as the run starts.
    let t0 = std::time::Instant::now();
    while !out.join("checkpoint.json").exists() {
        assert!(t0.elapsed().as_secs() < 60, "no checkpoint after 60 s");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    std::thread::sleep(std::time::Duration::from_millis(after_ms));
    let ok = std::process::Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(ok.success());
    let got = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&got.stderr);
    assert_eq!(
        got.status.code(),
        Some(1),
        "a terminated search exits 1: {stderr}"
    );
    assert!(
        stderr.contains("interrupted") && stderr.contains("--resume"),
        "{stderr}"
    );
    assert!(!out.join("ranking.json").exists());
}

/// Writes `text` to `dir/name` and returns the file's path.
pub fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    p
}

/// Whether this is a CI run: the environment variable `CI` is `true` (or `1`).
pub fn under_ci() -> bool {
    std::env::var("CI").is_ok_and(|v| v.eq_ignore_ascii_case("true") || v == "1")
}

/// How to install the real services, for the messages.
pub const SETUP_HINT: &str = "`sudo bash .ci/setup` installs it (docs/testing.md)";

/// The rule for a test that needs a real service: `Some(value)` when
/// `need` is `Ok(value)`; otherwise a panic naming `test` and the reason
/// under CI, and outside CI one line on standard error (written past the
/// test harness's capture, so that `cargo test` shows it) and `None`.
///
/// ```ignore
/// let Some(chromium) = util::real_service("report in chromium", find_chromium()) else {
///     return;
/// };
/// ```
pub fn real_service<T>(test: &str, need: Result<T, String>) -> Option<T> {
    match need {
        Ok(v) => Some(v),
        Err(reason) if under_ci() => {
            panic!("{test}: cannot run under CI=true: {reason}; {SETUP_HINT}")
        }
        Err(reason) => {
            let _ = writeln!(
                std::io::stderr(),
                "SKIPPED (real service unavailable) {test}: {reason}; {SETUP_HINT}; under CI=true this fails"
            );
            None
        }
    }
}

/// The full path of command `name` on `PATH`, if there is one.
pub fn which(name: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|d| d.join(name))
        .find(|p| p.is_file() && is_executable(p))
}

fn is_executable(p: &Path) -> bool {
    use std::os::unix::fs::PermissionsExt;
    p.metadata()
        .is_ok_and(|m| m.permissions().mode() & 0o111 != 0)
}

/// `Ok(())` when every command in `names` is on `PATH`, else the reason
/// naming the missing ones and the package(s) that provide them.
pub fn commands_on_path(names: &[&str], packages: &str) -> Result<(), String> {
    let missing: Vec<&str> = names
        .iter()
        .copied()
        .filter(|n| which(n).is_none())
        .collect();
    if missing.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "{} not on PATH (Debian package(s) {packages})",
            missing.join(", ")
        ))
    }
}

/// `Ok(())` when this process runs as root, else the reason (`what` needs root).
pub fn root(what: &str) -> Result<(), String> {
    let uid = Proc::new("id")
        .arg("-u")
        .output()
        .ok()
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string());
    match uid.as_deref() {
        Some("0") => Ok(()),
        Some(u) => Err(format!("{what} needs root (this is uid {u})")),
        None => Err(format!("{what} needs root (`id -u` cannot run)")),
    }
}

/// The Python modules the validators import.
pub const VALIDATOR_MODULES: [&str; 4] = ["ezdxf", "trimesh", "xmlschema", "numpy"];

/// The Python interpreter of the validators, from `CUSHION_VALIDATOR_PYTHON`
/// (`.ci/run` sets it to the virtual environment `.ci/setup` makes), or the
/// reason it cannot be used: unset, not runnable, or missing one of
/// [`VALIDATOR_MODULES`].
pub fn validator_python() -> Result<PathBuf, String> {
    const VAR: &str = "CUSHION_VALIDATOR_PYTHON";
    let python = std::env::var_os(VAR)
        .filter(|v| !v.is_empty())
        .map(PathBuf::from)
        .ok_or_else(|| format!("{VAR} is not set"))?;
    let import = format!("import {}", VALIDATOR_MODULES.join(", "));
    let out = Proc::new(&python)
        .args(["-c", &import])
        .output()
        .map_err(|e| format!("{VAR}={}: cannot run: {e}", python.display()))?;
    if !out.status.success() {
        let err = String::from_utf8_lossy(&out.stderr);
        return Err(format!(
            "{VAR}={}: `{import}` failed: {}",
            python.display(),
            err.lines().last().unwrap_or("").trim()
        ));
    }
    Ok(python)
}

/// `tests/validators/NAME`: a Python validator script.
pub fn validator_script(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/validators")
        .join(name)
}

/// `tests/data/NAME`: a data file of the tests (a vendored schema, …).
pub fn test_data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

/// The validators' interpreter under the real-service rule
/// ([`real_service`]): `None` (the check is skipped with a reason) outside
/// CI when [`validator_python`] cannot give one, a failure under CI.
pub fn validators(test: &str) -> Option<PathBuf> {
    real_service(test, validator_python())
}

/// Runs validator script `name` with `args` under `python`; panics with its
/// output unless it exits 0.
pub fn run_validator(python: &Path, name: &str, args: &[&std::ffi::OsStr]) -> std::process::Output {
    let out = Proc::new(python)
        .arg(validator_script(name))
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

/// Runs the `cushion` binary in `dir` with `args` under a shell resource
/// limit (`ulimit` with `limit`, e.g. `-f 8` or `-v 40000`), and returns
/// its output.
pub fn cushion_under_ulimit(dir: &Path, limit: &str, args: &str) -> std::process::Output {
    Proc::new("sh")
        .current_dir(dir)
        .arg("-c")
        .arg(format!(
            "ulimit {limit} && exec '{}' {args}",
            cushion_bin().display()
        ))
        .output()
        .unwrap_or_else(|e| panic!("cannot run sh: {e}"))
}
