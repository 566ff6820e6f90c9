"""Shared by the tests of the cushion package: the `cushion` command line
they compare with, and the repository's files.

The command line is the binary the Rust test `services::python` passes in
``CUSHION_BIN`` (cargo's build of it); without it the repository's
``target/debug/cushion`` is used. Where neither exists the comparisons are
skipped, and under ``CI=true`` they fail instead.
"""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _under_ci() -> bool:
    return os.environ.get("CI", "").lower() in ("true", "1")


@pytest.fixture(scope="session")
def root() -> Path:
    """The repository's root folder."""
    return ROOT


@pytest.fixture(scope="session")
def cli() -> Path:
    """The `cushion` binary to compare with."""
    env = os.environ.get("CUSHION_BIN")
    candidates = [Path(env)] if env else [ROOT / "target" / "debug" / "cushion"]
    for c in candidates:
        if c.is_file() and os.access(c, os.X_OK):
            return c
    reason = f"no cushion binary (CUSHION_BIN={env!r}, or {candidates[0]}); `cargo build` makes it"
    if _under_ci():
        pytest.fail(reason + " (under CI=true this fails)")
    pytest.skip(reason)


def run_cli(cli: Path, *args: str, cwd: Path | None = None) -> str:
    """Runs the command line and returns its standard output; fails with its
    standard error when it exits non-zero."""
    p = subprocess.run([str(cli), *args], capture_output=True, text=True, cwd=cwd)
    assert p.returncode == 0, f"cushion {' '.join(args)} exited {p.returncode}:\n{p.stderr}"
    return p.stdout


def cli_json(cli: Path, *args: str):
    """The JSON the command line writes on standard output with ``--json -``."""
    return json.loads(run_cli(cli, *args))
