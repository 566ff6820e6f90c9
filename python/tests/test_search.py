"""search and resume: the ranking equals `cushion search`'s, the lock is
released while it runs, and an interrupted search resumes to the same result."""

from __future__ import annotations

import json
import os
import signal
import threading
import time

import pytest

import cushion
from conftest import run_cli


@pytest.fixture(scope="module")
def small_spec(root):
    return root / "designs" / "search-small.toml"


@pytest.fixture(scope="module")
def cli_ranking(cli, small_spec, tmp_path_factory):
    out = tmp_path_factory.mktemp("cli") / "run"
    run_cli(cli, "search", str(small_spec), "--quiet", "--threads", "2", "--out", str(out))
    return json.loads((out / "ranking.json").read_text()), out


def test_the_ranking_equals_the_cli_ranking(small_spec, cli_ranking, tmp_path):
    cli, cli_out = cli_ranking
    out = tmp_path / "py"
    r = cushion.search(small_spec, out=out, progress=False, threads=2)
    assert r.data == cli
    assert r.out == str(out) and r.name == "small"
    assert len(r) == len(cli["ranking"]) > 0
    assert r[0]["rank"] == 1 and r.rows[0]["score"] <= r.rows[-1]["score"]
    assert r.certificate["gap"] == cli["certificate"]["gap"]
    # The folder holds what `cushion search` writes, with the same files.
    want = sorted(p.relative_to(cli_out).as_posix() for p in cli_out.rglob("*") if p.is_file())
    got = sorted(p.relative_to(out).as_posix() for p in out.rglob("*") if p.is_file())
    assert got == want
    assert json.loads((out / "ranking.json").read_text()) == cli


def test_a_spec_dict_is_the_spec_file(small_spec, cli_ranking):
    spec = {
        "name": "small",
        "seed": 7,
        "top_k": 2,
        "ranking_size": 10,
        "space": {
            "geometry": ["shaped"],
            "layers": [2],
            "materials": ["MAT1", "MAT2", "MAT3"],
            "set_sizes": [2, 3],
            "assignment": "zones",
            "max_zones": 3,
        },
        "fidelity": {
            "candidates": 8,
            "nonlinear_f_min_hz": 1.0,
            "nonlinear_f_max_hz": 5.0,
            "nonlinear_f_step_hz": 1.0,
            "nonlinear_refine_hz": 0.25,
        },
        "smooth": {"top": 1, "max_iterations": 4},
    }
    r = cushion.search(spec, progress=False)
    assert r.out is None
    assert r.data == cli_ranking[0]


def test_progress_reaches_a_callback(small_spec):
    seen = []
    cushion.search(small_spec, progress=lambda stage, done, total, ev: seen.append((stage, done, total, ev)))
    assert seen, "no progress reported"
    assert all(0 <= done <= total for _, done, total, _ in seen)
    assert seen[-1][3] > 0


def test_to_dataframe_has_a_row_per_design(small_spec):
    pd = pytest.importorskip("pandas")
    r = cushion.search(small_spec, progress=False)
    df = r.to_dataframe()
    assert isinstance(df, pd.DataFrame) and len(df) == len(r)
    assert df["rank"].tolist() == [row["rank"] for row in r.rows]
    assert "objectives.static_pmr" in df.columns


def test_the_lock_is_released_while_the_search_runs(small_spec):
    """A second Python thread keeps counting during the search: were the
    interpreter's lock held, it could not count while the call lasts."""
    counts = []
    running = threading.Event()
    stop = threading.Event()

    def count():
        n = 0
        running.set()
        while not stop.is_set():
            n += 1
            if n % 1000 == 0:
                counts.append((time.perf_counter(), n))

    t = threading.Thread(target=count)
    t.start()
    running.wait()
    # A search long enough to measure: the small spec's, on one thread.
    t0 = time.perf_counter()
    cushion.search(small_spec, progress=False, threads=1)
    t1 = time.perf_counter()
    stop.set()
    t.join()
    during = [n for (ts, n) in counts if t0 < ts < t1]
    assert t1 - t0 > 0.05, "the search was too short to measure"
    # Thousands of increments during the call, spread over it.
    assert len(during) >= 10, f"{len(during)} thousand increments in {t1 - t0:.3f} s"


def test_ctrl_c_leaves_a_checkpoint_that_resumes_to_the_same_ranking(small_spec, cli_ranking, tmp_path):
    out = tmp_path / "interrupted"
    sent = []

    def progress(stage, done, total, evaluations):
        if not sent:
            sent.append(stage)
            # What Ctrl-C does: SIGINT to this process. The search thread
            # waits so that the main thread sees the signal while it runs.
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(0.3)

    with pytest.raises(cushion.SearchInterrupted) as e:
        cushion.search(small_spec, out=out, progress=progress, threads=2)
    assert e.value.checkpoint_dir == out
    assert (out / "checkpoint.json").is_file()
    assert not (out / "ranking.json").exists()
    assert "cushion.resume" in str(e.value)
    r = cushion.resume(out, progress=False, threads=2)
    assert r.data == cli_ranking[0]
    assert json.loads((out / "ranking.json").read_text()) == cli_ranking[0]


def test_an_interrupt_without_an_out_folder_checkpoints_into_a_temporary_one(small_spec, cli_ranking):
    def progress(stage, done, total, evaluations):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        cushion.search(small_spec, progress=progress)

    sent = []

    def ctrl_c(stage, done, total, evaluations):
        if not sent:
            sent.append(1)
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(0.3)

    with pytest.raises(cushion.SearchInterrupted) as e:
        cushion.search(small_spec, progress=ctrl_c)
    d = e.value.checkpoint_dir
    assert (d / "checkpoint.json").is_file()
    assert cushion.resume(d, progress=False).data == cli_ranking[0]
