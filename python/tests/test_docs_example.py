"""The worked example of docs/python.md, run as it is written: every
```python block of its "A worked example" section, in order, in one
namespace, in a folder laid out like the repository root."""

from __future__ import annotations

import importlib.util
import re
import shutil

import pytest


def example_blocks(root):
    text = (root / "docs" / "python.md").read_text()
    section = text.split("## A worked example", 1)[1].split("\n## ", 1)[0]
    blocks = re.findall(r"```python\n(.*?)```", section, flags=re.S)
    assert len(blocks) >= 5, "the worked example lost its code blocks"
    return blocks


def test_the_docs_example_runs_as_written(root, tmp_path, monkeypatch, capsys):
    (tmp_path / "designs").mkdir()
    shutil.copy(root / "designs" / "search-small.toml", tmp_path / "designs")
    monkeypatch.chdir(tmp_path)
    missing = [m for m in ("matplotlib", "pandas") if importlib.util.find_spec(m) is None]
    namespace: dict = {}
    skipped = []
    for block in example_blocks(root):
        uses = {"matplotlib": "import matplotlib" in block, "pandas": "to_dataframe" in block}
        needs = [m for m in missing if uses[m]]
        if needs:
            skipped.append(needs[0])
            continue
        exec(compile(block, "docs/python.md", "exec"), namespace)
    out = capsys.readouterr().out
    # What the example prints: the seven cushions, the best design, the map.
    for name in ("stiff", "flat-homogeneous", "shaped-3mat"):
        assert name in out
    assert "gap" in out and "mmHg" in out and "SEAT 60.0 %" in out
    assert (tmp_path / "out" / "small" / "ranking.json").is_file()
    if "matplotlib" not in missing:
        assert (tmp_path / "column-forces.png").stat().st_size > 10_000
    if "pandas" not in missing:
        assert "objectives.static_pmr" in out
    if skipped:
        pytest.skip(f"ran the example without its {', '.join(sorted(set(skipped)))} blocks: not installed")
