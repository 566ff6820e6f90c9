"""cushion: the seated-human/seat-cushion model of Rosen & Arcan (2003) and a
cushion design search, from Python (docs/python.md).

The numbers come from the same Rust library as the ``cushion`` command line,
so they are the same bit for bit. Arrays are numpy float64 arrays in SI-based
units named in the attribute (``column_forces_n``, ``pressures_kpa``).
"""

from __future__ import annotations

import json as _json
import os as _os
from typing import Any, Callable, Dict, List, Mapping, Optional, Union

from . import _cushion
from ._cushion import (
    Design,
    Library,
    LinearResult,
    Material,
    NonlinearResult,
    Occupant,
    PressureMap,
    SimulationResult,
    StaticResult,
    SurfaceResult,
    library,
    load_design,
    load_material,
    occupant,
    pressure_map,
    read_recording,
    reference_design_names,
    reference_designs,
    seat,
    simulate,
    simulate_many,
    vdv,
    weighting,
)
from ._errors import (
    ComfortError,
    CushionError,
    InputError,
    SearchError,
    SearchInterrupted,
    SolverError,
)

__version__: str = _cushion.__version__

__all__ = [
    "ComfortError",
    "CushionError",
    "Design",
    "InputError",
    "Library",
    "LinearResult",
    "Material",
    "NonlinearResult",
    "Occupant",
    "PressureMap",
    "Ranking",
    "SearchError",
    "SearchInterrupted",
    "SimulationResult",
    "SolverError",
    "StaticResult",
    "SurfaceResult",
    "library",
    "load_design",
    "load_material",
    "occupant",
    "pressure_map",
    "read_recording",
    "reference_design_names",
    "reference_designs",
    "resume",
    "search",
    "seat",
    "simulate",
    "simulate_many",
    "vdv",
    "weighting",
]

Progress = Union[bool, Callable[[str, int, int, int], Any]]


class Ranking:
    """The result of a search: the contents of its ``ranking.json``.

    ``rows`` are the ranked designs, best first (each a dict: ``rank``,
    ``score``, ``fidelity``, ``family``, ``objectives``, ``layout``,
    ``column_forces_n``, …); ``data`` is the whole file (``certificate``,
    ``summary``, ``references``, …); ``population`` the outcome of the
    spec's ``[population]`` stage (None without one); ``out`` the results
    folder (None when the search wrote none).
    """

    def __init__(self, data: Dict[str, Any], population: Optional[Dict[str, Any]], out: Optional[str]) -> None:
        self.data = data
        self.population = population
        self.out = out

    @property
    def name(self) -> str:
        """The spec's name."""
        return self.data["name"]

    @property
    def rows(self) -> List[Dict[str, Any]]:
        """The ranked designs, best first."""
        return self.data["ranking"]

    @property
    def certificate(self) -> Dict[str, Any]:
        """The exact stage's certificate (best static PMR, proven lower bound, gap)."""
        return self.data["certificate"]

    def __len__(self) -> int:
        return len(self.rows)

    def __getitem__(self, i: int) -> Dict[str, Any]:
        return self.rows[i]

    def __iter__(self):
        return iter(self.rows)

    def to_dataframe(self):
        """The ranking as a pandas DataFrame, one row per design, the nested
        fields flattened with dots (``objectives.statics.static_pmr``).
        Needs pandas (``pip install pandas``)."""
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - depends on the machine
            raise ImportError("Ranking.to_dataframe needs pandas: pip install pandas") from e
        return pd.json_normalize(self.rows)

    def __repr__(self) -> str:
        best = self.rows[0]["score"] if self.rows else None
        return f"cushion.Ranking('{self.name}', {len(self)} designs, best score {best})"


def _spec_arg(spec: Union[None, str, "_os.PathLike[str]", Mapping[str, Any]]):
    if spec is None or isinstance(spec, (str, _os.PathLike)):
        return spec
    if isinstance(spec, Mapping):
        return ("toml", _to_toml(spec))
    raise TypeError(f"spec must be a path, a dict or None, not {type(spec).__name__}")


def _toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        if isinstance(v, float) and v != v:
            raise ValueError("a spec value is NaN")
        return repr(v)
    if isinstance(v, str):
        return _json.dumps(v, ensure_ascii=False)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if isinstance(v, Mapping):
        return "{ " + ", ".join(f"{_json.dumps(str(k))} = {_toml_value(x)}" for k, x in v.items()) + " }"
    if isinstance(v, _os.PathLike):
        return _json.dumps(_os.fspath(v))
    raise TypeError(f"a spec value of type {type(v).__name__} has no TOML form")


def _to_toml(spec: Mapping[str, Any], prefix: str = "") -> str:
    """A spec dict as TOML text: scalars and lists first, then one table per
    nested dict (``{"space": {"depth_mm": 400}}`` is ``[space]``)."""
    lines = []
    tables = []
    for k, v in spec.items():
        if v is None:
            continue
        if isinstance(v, Mapping):
            tables.append((k, v))
        else:
            lines.append(f"{_json.dumps(str(k))} = {_toml_value(v)}")
    out = "\n".join(lines) + "\n"
    for k, v in tables:
        name = f"{prefix}.{_json.dumps(str(k))}" if prefix else _json.dumps(str(k))
        out += f"\n[{name}]\n" + _to_toml(v, name)
    return out


def search(
    spec: Union[None, str, "_os.PathLike[str]", Mapping[str, Any]] = None,
    out: Optional[Union[str, "_os.PathLike[str]"]] = None,
    progress: Progress = True,
    threads: Optional[int] = None,
) -> Ranking:
    """Runs the design search of ``spec`` (docs/search.md) and returns its ranking.

    ``spec`` is a spec file (TOML, its paths relative to its folder), a dict of
    the same fields (paths relative to the working directory), or None for the
    embedded strip search, ``designs/search-strip.toml`` (the package searches
    strips; ``cushion search`` with no spec runs the whole seat). With ``out`` the search writes the folder
    ``cushion search --out`` writes (checkpoints while it runs, then
    ``ranking.json``, ``ranking.csv``, plots and design files). ``progress``:
    True shows the stages on standard error, False shows nothing, a callable
    is called as ``progress(stage, done, total, evaluations)`` after every
    batch. ``threads``: worker threads (default: all cores).

    The search runs with the interpreter's lock released. Ctrl-C stops it
    cleanly: the state is checkpointed (into ``out``, or a new temporary
    folder without one) and :class:`SearchInterrupted` names the folder that
    :func:`resume` continues.
    """
    ranking, population = _cushion.search_json(_spec_arg(spec), out, progress, threads)
    return Ranking(
        _json.loads(ranking),
        None if population is None else _json.loads(population),
        None if out is None else _os.fspath(out),
    )


def resume(
    out: Union[str, "_os.PathLike[str]"],
    progress: Progress = True,
    threads: Optional[int] = None,
) -> Ranking:
    """Continues the interrupted search whose checkpoint is in the folder
    ``out`` (what :class:`SearchInterrupted` names, or a ``cushion search``
    out folder) and returns its ranking; the results are written into ``out``."""
    ranking, population = _cushion.resume_json(out, progress, threads)
    return Ranking(
        _json.loads(ranking),
        None if population is None else _json.loads(population),
        _os.fspath(out),
    )
