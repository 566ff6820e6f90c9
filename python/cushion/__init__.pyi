"""Type stubs of the cushion package (docs/python.md)."""

import os
from typing import Any, Callable, Dict, Iterator, List, Literal, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

from ._errors import (
    ComfortError as ComfortError,
    CushionError as CushionError,
    InputError as InputError,
    SearchError as SearchError,
    SearchInterrupted as SearchInterrupted,
    SolverError as SolverError,
)

__version__: str

PathLike = Union[str, os.PathLike[str]]
FloatArray = npt.NDArray[np.float64]
ComplexArray = npt.NDArray[np.complex128]
Progress = Union[bool, Callable[[str, int, int, int], Any]]
DesignArg = Union["Design", str, os.PathLike[str]]
OccupantArg = Union["Occupant", str, os.PathLike[str], None]
MaterialsArg = Union["Library", str, os.PathLike[str], None]

class Design:
    """A cushion design: a strip design of 13 columns or a surface design."""

    def __init__(self, name: str) -> None:
        """The reference design ``name`` (``stiff``, ``shaped-3mat``, ``surface-shaped-3mat``, …)."""
    @staticmethod
    def from_toml(text: str, materials: MaterialsArg = None, name: str = "<text>") -> Design:
        """A design from the text of a design file."""
    @property
    def name(self) -> str: ...
    @property
    def description(self) -> str: ...
    @property
    def kind(self) -> Literal["strip", "surface"]: ...
    def to_toml(self) -> str:
        """The design file text of a strip design."""

class Material:
    """A foam material."""

    @property
    def name(self) -> str: ...
    @property
    def description(self) -> str: ...
    @property
    def density_kg_m3(self) -> float: ...
    @property
    def viscosity_pa_s(self) -> float: ...
    def stress(self, strain: npt.ArrayLike) -> FloatArray:
        """Compressive stress [Pa] at each strain (0 ≤ ε < 1)."""

class Library:
    """A material library."""

    @property
    def path(self) -> Optional[os.PathLike[str]]: ...
    def names(self) -> List[str]: ...
    def __len__(self) -> int: ...
    def __contains__(self, name: str) -> bool: ...
    def __getitem__(self, name: str) -> Material: ...

class Occupant:
    """An occupant of the strip model."""

    @property
    def name(self) -> str: ...
    @property
    def seated_mass_kg(self) -> float: ...
    @property
    def n_columns(self) -> int: ...
    def column_centres_mm(self) -> FloatArray:
        """Lateral centre of each tissue column [mm], shape (13,)."""

class StaticResult:
    """The static equilibrium of a strip design."""

    @property
    def sink_mm(self) -> float: ...
    @property
    def column_forces_n(self) -> FloatArray:
        """Contact force per column [N], shape (13,)."""
    @property
    def pressures_kpa(self) -> FloatArray:
        """Contact pressure per column [kPa], shape (13,)."""
    @property
    def pressures_mmhg(self) -> FloatArray:
        """Contact pressure per column [mmHg], shape (13,)."""
    @property
    def tissue_compression(self) -> FloatArray:
        """Tissue compression ratio per column [-], shape (13,)."""
    @property
    def peak_n(self) -> float: ...
    @property
    def pmr(self) -> float: ...
    @property
    def cv(self) -> float: ...
    @property
    def contact_columns(self) -> int: ...
    @property
    def max_strain_upper(self) -> Optional[float]: ...
    @property
    def max_strain_lower(self) -> Optional[float]: ...
    @property
    def total_force_n(self) -> float: ...
    @property
    def weight_n(self) -> float: ...
    @property
    def flags(self) -> List[str]: ...

class LinearResult:
    """The linearised frequency response of a strip design."""

    @property
    def frequencies_hz(self) -> FloatArray:
        """Frequencies [Hz], shape (nf,)."""
    @property
    def column_amplitude_n_per_ms2(self) -> FloatArray:
        """|F_i(f)| [N per m/s²], shape (nf, 13)."""
    @property
    def resonance_hz(self) -> Optional[float]: ...
    @property
    def resonance_band_edge(self) -> Optional[Literal["lower", "upper"]]: ...
    @property
    def peak_frequency_hz(self) -> float: ...
    @property
    def peak_amplitude_n_per_ms2(self) -> float: ...

class NonlinearResult:
    """The nonlinear harmonic sweep of a strip design."""

    @property
    def frequencies_hz(self) -> FloatArray: ...
    @property
    def column_max_n(self) -> FloatArray:
        """Largest contact force [N], shape (nf, 13)."""
    @property
    def column_min_n(self) -> FloatArray:
        """Smallest contact force [N], shape (nf, 13)."""
    @property
    def column_first_harmonic_n(self) -> FloatArray:
        """First-harmonic amplitude [N], shape (nf, 13)."""
    @property
    def resonance_hz(self) -> Optional[float]: ...
    @property
    def resonance_band_edge(self) -> Optional[Literal["lower", "upper"]]: ...
    @property
    def peak_frequency_hz(self) -> float: ...
    @property
    def peak_first_harmonic_n(self) -> float: ...

class SimulationResult:
    """The results of a strip design."""

    @property
    def design(self) -> str: ...
    @property
    def kind(self) -> Literal["strip"]: ...
    @property
    def static(self) -> Optional[StaticResult]: ...
    @property
    def interface_pressure(self) -> Optional[Dict[str, Any]]: ...
    @property
    def linear(self) -> Optional[LinearResult]: ...
    @property
    def nonlinear(self) -> Optional[NonlinearResult]: ...
    def to_dict(self) -> Dict[str, Any]:
        """The object `cushion simulate --json` writes for the design."""

class SurfaceResult:
    """The results of a surface design."""

    @property
    def design(self) -> str: ...
    @property
    def kind(self) -> Literal["surface"]: ...
    @property
    def sink_mm(self) -> float: ...
    @property
    def strip_band_share(self) -> float: ...
    @property
    def cell_forces_n(self) -> FloatArray:
        """Static force of each modelled cell [N], shape (cells,)."""
    @property
    def measures(self) -> Optional[Dict[str, Any]]: ...
    def to_dict(self) -> Dict[str, Any]: ...

class PressureMap:
    """A whole-seat pressure map: row 0 at the back, column 0 at the right edge."""

    @property
    def kind(self) -> Literal["static", "dynamic", "recorded"]: ...
    @property
    def kpa(self) -> FloatArray:
        """Pressure per cell [kPa], shape (rows, columns)."""
    @property
    def mmhg(self) -> FloatArray:
        """Pressure per cell [mmHg], shape (rows, columns)."""
    @property
    def lateral_pitch_mm(self) -> float: ...
    @property
    def fore_aft_pitch_mm(self) -> float: ...
    @property
    def shape(self) -> Tuple[int, int]: ...
    @property
    def lateral_centres_mm(self) -> FloatArray: ...
    @property
    def fore_aft_centres_mm(self) -> FloatArray: ...

class Ranking:
    """The ranking of a search: the contents of its ranking.json."""

    data: Dict[str, Any]
    population: Optional[Dict[str, Any]]
    out: Optional[str]
    def __init__(self, data: Dict[str, Any], population: Optional[Dict[str, Any]], out: Optional[str]) -> None: ...
    @property
    def name(self) -> str: ...
    @property
    def rows(self) -> List[Dict[str, Any]]: ...
    @property
    def certificate(self) -> Dict[str, Any]: ...
    def __len__(self) -> int: ...
    def __getitem__(self, i: int) -> Dict[str, Any]: ...
    def __iter__(self) -> Iterator[Dict[str, Any]]: ...
    def to_dataframe(self) -> Any:
        """The rows as a pandas DataFrame (needs pandas)."""

def load_design(path: PathLike, materials: MaterialsArg = None) -> Design: ...
def reference_designs() -> List[Design]: ...
def reference_design_names() -> List[str]: ...
def load_material(path: PathLike) -> Material: ...
def library(path: Optional[PathLike] = None) -> Library: ...
def occupant(
    path: Optional[PathLike] = None,
    *,
    body_mass_kg: Optional[float] = None,
    hip_breadth_mm: Optional[float] = None,
) -> Occupant: ...
def simulate(
    design: DesignArg,
    occupant: OccupantArg = None,
    static: bool = True,
    linear: bool = False,
    nonlinear: bool = False,
    f: Tuple[float, float, float] = (0.25, 20.0, 0.25),
    *,
    materials: MaterialsArg = None,
    amplitude_ms2: float = 1.0,
    densification: float = 0.8,
) -> Union[SimulationResult, SurfaceResult]: ...
def simulate_many(
    designs: Sequence[DesignArg],
    occupant: OccupantArg = None,
    static: bool = True,
    linear: bool = False,
    nonlinear: bool = False,
    f: Tuple[float, float, float] = (0.25, 20.0, 0.25),
    *,
    materials: MaterialsArg = None,
    amplitude_ms2: float = 1.0,
    densification: float = 0.8,
    threads: Optional[int] = None,
) -> List[Union[SimulationResult, SurfaceResult]]: ...
def pressure_map(
    result: Union[SurfaceResult, PathLike], kind: Literal["static", "dynamic"] = "static"
) -> PressureMap: ...
def read_recording(
    path: PathLike,
    *,
    spacing_mm: Optional[float] = None,
    row_spacing_mm: Optional[float] = None,
    column_spacing_mm: Optional[float] = None,
    unit: Optional[Literal["mmHg", "kPa", "psi", "N/cm^2"]] = None,
    seconds_per_frame: Optional[float] = None,
    front_edge: Literal["top", "bottom", "left", "right"] = "bottom",
    left_edge: Literal["top", "bottom", "left", "right"] = "right",
    frame: Optional[int] = None,
    last_seconds: Optional[float] = None,
) -> PressureMap: ...
def search(
    spec: Union[None, PathLike, Mapping[str, Any]] = None,
    out: Optional[PathLike] = None,
    progress: Progress = True,
    threads: Optional[int] = None,
) -> Ranking: ...
def resume(out: PathLike, progress: Progress = True, threads: Optional[int] = None) -> Ranking: ...
def weighting(name: Literal["Wk", "Wd", "Wc"], f: npt.ArrayLike) -> ComplexArray: ...
def seat(
    floor: npt.ArrayLike,
    seat: npt.ArrayLike,
    dt: float,
    weighting: Literal["Wk", "Wd", "Wc"] = "Wk",
    settle: float = 0.0,
) -> float: ...
def vdv(signal: npt.ArrayLike, dt: float, weighting: Optional[Literal["Wk", "Wd", "Wc"]] = "Wk") -> float: ...
