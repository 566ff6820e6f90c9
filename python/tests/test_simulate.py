"""simulate, simulate_many and the result arrays against `cushion simulate --json`."""

from __future__ import annotations

import math

import numpy as np
import pytest

import cushion
from conftest import ROOT, cli_json

REFERENCE = [
    "stiff",
    "flat-homogeneous",
    "shaped-homogeneous",
    "flat-2mat",
    "shaped-2mat",
    "flat-3mat",
    "shaped-3mat",
]


def test_the_seven_reference_cushions_are_the_papers():
    assert [d.name for d in cushion.reference_designs()] == REFERENCE
    assert all(d.kind == "strip" for d in cushion.reference_designs())


@pytest.fixture(scope="module")
def cli_reports(cli):
    """`cushion simulate` of the seven cushions (static + linear), one JSON object each."""
    reports = cli_json(cli, "simulate", *REFERENCE, "--json", "-")
    assert [r["design"] for r in reports] == REFERENCE
    return {r["design"]: r for r in reports}


def assert_same_section(py: dict, cli: dict, where: str):
    """Every field the CLI writes has the same value (bit for bit) in Python,
    except the CLI's own `resonance_outside_band` remark."""
    for k, v in cli.items():
        if k == "resonance_outside_band":
            continue
        assert k in py, f"{where}: {k} missing"
        assert py[k] == v, f"{where}.{k}: {py[k]!r} != {v!r}"


@pytest.mark.parametrize("name", REFERENCE)
def test_results_equal_the_cli_json_bit_for_bit(name, cli_reports):
    r = cushion.simulate(name, linear=True)
    cli = cli_reports[name]
    d = r.to_dict()
    assert d["design"] == name
    for section in ("static", "interface_pressure", "linear"):
        assert_same_section(d[section], cli[section], f"{name}.{section}")
    # The arrays are the same numbers as the JSON's (not merely close ones).
    s = r.static
    assert s.column_forces_n.tolist() == cli["static"]["column_forces_n"]
    assert s.pressures_kpa.tolist() == cli["static"]["pressures_kpa"]
    assert s.pressures_mmhg.tolist() == cli["static"]["pressures_mmhg"]
    assert s.tissue_compression.tolist() == cli["static"]["tissue_compression"]
    assert (s.sink_mm, s.pmr, s.cv, s.peak_n) == tuple(
        cli["static"][k] for k in ("sink_mm", "pmr", "cv", "peak_n")
    )
    assert s.flags == cli["static"]["flags"]
    lin = r.linear
    assert lin.frequencies_hz.tolist() == cli["linear"]["frequencies_hz"]
    assert lin.column_amplitude_n_per_ms2.tolist() == cli["linear"]["column_amplitude_n_per_ms2"]
    assert lin.resonance_hz == cli["linear"]["resonance_hz"]
    assert r.interface_pressure == cli["interface_pressure"]


def test_the_stiff_seat_meets_the_check_values_of_the_model():
    # docs/model.md §2.4: sink 11.85 mm, column 6 carries 81.86 N, resonance 4.23 Hz.
    r = cushion.simulate(cushion.Design("stiff"), linear=True)
    assert abs(r.static.sink_mm - 11.85) < 0.005
    assert abs(r.static.column_forces_n[5] - 81.86) < 0.005
    assert abs(r.linear.resonance_hz - 4.23) < 0.005
    # The column forces carry the weight.
    assert math.isclose(r.static.column_forces_n.sum(), r.static.weight_n, rel_tol=1e-9)


def test_arrays_have_the_documented_shapes_and_dtypes():
    r = cushion.simulate("shaped-3mat", linear=True, nonlinear=True, f=(1.0, 6.0, 1.0))
    s = r.static
    for a in (s.column_forces_n, s.pressures_kpa, s.pressures_mmhg, s.tissue_compression):
        assert a.dtype == np.float64 and a.shape == (13,)
        assert np.all(np.isfinite(a))
    assert r.linear.frequencies_hz.tolist() == [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
    assert r.linear.column_amplitude_n_per_ms2.shape == (6, 13)
    n = r.nonlinear
    for a in (n.column_max_n, n.column_min_n, n.column_first_harmonic_n):
        assert a.dtype == np.float64 and a.shape == (6, 13)
        assert np.all(np.isfinite(a))
    # kPa and mmHg are the same pressures: 1 mmHg = 133.322 Pa.
    assert np.allclose(s.pressures_kpa * 1e3, s.pressures_mmhg * 133.322387415, rtol=1e-12)
    assert np.all(n.column_min_n <= n.column_max_n)


def test_modes_choose_the_sections():
    r = cushion.simulate("stiff")
    assert r.static is not None and r.linear is None and r.nonlinear is None
    r = cushion.simulate("stiff", static=False, linear=True)
    assert r.static is None and r.linear is not None
    assert "static" not in r.to_dict()


def test_the_nonlinear_sweep_equals_the_cli(cli):
    args = ["--f-min", "2", "--f-max", "6", "--f-step", "1"]
    c = cli_json(cli, "simulate", "flat-2mat", "--nonlinear", *args, "--json", "-")
    r = cushion.simulate("flat-2mat", static=False, nonlinear=True, f=(2.0, 6.0, 1.0))
    assert_same_section(r.to_dict()["nonlinear"], c["nonlinear"], "flat-2mat.nonlinear")
    assert r.nonlinear.column_first_harmonic_n.tolist() == c["nonlinear"]["column_first_harmonic_n"]


def test_a_design_file_and_an_occupant_file_give_the_cli_result(cli, root):
    design = root / "designs" / "flat-3mat.toml"
    occ_file = root / "designs" / "occupants" / "reference.toml"
    c = cli_json(cli, "simulate", str(design), "--occupant", str(occ_file), "--json", "-")
    d = cushion.load_design(design)
    r = cushion.simulate(d, occupant=cushion.occupant(occ_file), linear=True)
    assert r.static.column_forces_n.tolist() == c["static"]["column_forces_n"]
    assert r.linear.column_amplitude_n_per_ms2.tolist() == c["linear"]["column_amplitude_n_per_ms2"]


def test_a_scaled_occupant_sinks_deeper_when_heavier():
    ref = cushion.occupant()
    same = cushion.occupant(body_mass_kg=51.6 / 0.75, hip_breadth_mm=374)
    heavy = cushion.occupant(body_mass_kg=100.0)
    assert same.seated_mass_kg == ref.seated_mass_kg
    assert cushion.simulate("flat-3mat", occupant=same).static.column_forces_n.tolist() == (
        cushion.simulate("flat-3mat").static.column_forces_n.tolist()
    )
    assert heavy.seated_mass_kg > ref.seated_mass_kg
    assert cushion.simulate("flat-3mat", occupant=heavy).static.sink_mm > cushion.simulate("flat-3mat").static.sink_mm


def test_simulate_many_equals_simulate_one_by_one():
    designs = cushion.reference_designs() * 3
    many = cushion.simulate_many(designs, linear=True)
    assert len(many) == len(designs)
    for d, r in zip(designs, many):
        one = cushion.simulate(d, linear=True)
        assert r.design == d.name
        assert r.to_dict() == one.to_dict()
    assert cushion.simulate_many([], linear=True) == []


def test_a_surface_design_gives_the_cli_map(cli):
    name = "surface-shaped-3mat"
    c = cli_json(cli, "simulate", name, "--static", "--json", "-")
    r = cushion.simulate(name)
    assert r.kind == "surface"
    d = r.to_dict()
    for k in ("sink_mm", "total_force_n", "weight_n", "strip_band_share", "contact_cells", "pressure_map", "cells"):
        assert d[k] == c[k], k
    assert r.cell_forces_n.tolist() == [cell["force_n"] for cell in c["cells"]]
    m = cushion.pressure_map(r)
    g = c["grid"]
    cols = g["columns"] * (2 if g["symmetry"] == "half" else 1)
    assert m.kpa.shape == (g["rows"], cols) and m.kpa.dtype == np.float64
    assert m.shape == (g["rows"], cols)
    assert (m.lateral_pitch_mm, m.fore_aft_pitch_mm) == (g["lateral_pitch_mm"], g["fore_aft_pitch_mm"])
    assert np.all(np.isfinite(m.kpa)) and np.all(m.kpa >= 0)
    # The map is the whole seat, mirrored about the centre line.
    assert np.array_equal(m.kpa, m.kpa[:, ::-1])
    # Its load is the weight carried (both halves), and its peak the measures'.
    area_m2 = m.lateral_pitch_mm * m.fore_aft_pitch_mm * 1e-6
    assert math.isclose(m.kpa.sum() * 1e3 * area_m2, d["pressure_map"]["load_n"], rel_tol=1e-9)
    assert math.isclose(m.mmhg.max(), d["pressure_map"]["peak_pressure_mmhg"], rel_tol=1e-12)
    assert m.lateral_centres_mm.shape == (cols,) and m.fore_aft_centres_mm.shape == (g["rows"],)
    assert np.allclose(m.lateral_centres_mm, -m.lateral_centres_mm[::-1])


def test_the_dynamic_map_needs_the_linear_response():
    with pytest.raises(cushion.InputError, match="linear=True"):
        cushion.pressure_map(cushion.simulate("surface-stiff"), "dynamic")
    m = cushion.pressure_map(cushion.simulate("surface-stiff", linear=True, f=(1.0, 10.0, 0.5)), "dynamic")
    assert m.kind == "dynamic" and np.all(np.isfinite(m.kpa)) and m.kpa.max() > 0


def test_a_strip_result_has_no_map():
    with pytest.raises(cushion.InputError, match="strip design"):
        cushion.pressure_map(cushion.simulate("stiff"))
    with pytest.raises(cushion.InputError, match="mat-export.csv"):
        cushion.pressure_map("mat-export.csv")


RECORDINGS = ROOT / "tests" / "data" / "recordings"


def test_recordings_read_as_the_cli_reads_them(cli):
    """small-tekscan.asf (docs/pressure-mat.md): 3 rows × 4 columns of 10 mm
    in mmHg, frame 2 twice frame 1 (peak 40 mmHg in frame 1, so 60 in the
    mean of both); the map and its peak are the CLI's."""
    tek = RECORDINGS / "small-tekscan.asf"
    m = cushion.pressure_map(str(tek))
    assert m.kind == "recorded" and m.shape == (3, 4)
    assert (m.lateral_pitch_mm, m.fore_aft_pitch_mm) == (10.0, 10.0)
    c = cli_json(cli, "pressure-map", str(tek), "--json", "-")
    assert math.isclose(m.mmhg.max(), c["measures"]["peak_pressure_mmhg"], rel_tol=1e-12)
    assert math.isclose(m.mmhg.max(), 60.0, rel_tol=1e-12)
    f1 = cushion.read_recording(tek, frame=1)
    assert math.isclose(f1.mmhg.max(), 40.0, rel_tol=1e-12)
    assert np.allclose(m.mmhg, 1.5 * f1.mmhg, rtol=1e-12)
    # Turned: the front at the top of the print mirrors the rows.
    top = cushion.read_recording(tek, frame=1, front_edge="top", left_edge="left")
    assert np.allclose(top.mmhg, f1.mmhg[::-1, ::-1], rtol=1e-12)
    # A CSV grid reads its spacing and unit from its sidecar, or from the arguments.
    grid = RECORDINGS / "small-grid.csv"
    a = cushion.read_recording(grid)
    b = cushion.read_recording(grid, spacing_mm=10, unit="mmHg")
    assert np.array_equal(a.kpa, b.kpa)
    cg = cli_json(cli, "pressure-map", str(grid), "--json", "-")
    assert math.isclose(a.mmhg.max(), cg["measures"]["peak_pressure_mmhg"], rel_tol=1e-12)


def test_bad_recording_arguments_raise_input_errors():
    tek = RECORDINGS / "small-tekscan.asf"
    with pytest.raises(cushion.InputError, match="without unit"):
        cushion.read_recording(RECORDINGS / "small-grid.csv", spacing_mm=10)
    with pytest.raises(cushion.InputError, match="front_edge"):
        cushion.read_recording(tek, front_edge="back")
    with pytest.raises(cushion.InputError, match="no frame 9"):
        cushion.read_recording(tek, frame=9)
    with pytest.raises(cushion.InputError, match="kind 'dynamic'"):
        cushion.pressure_map(str(tek), "dynamic")


def test_materials_and_the_library():
    lib = cushion.library()
    assert {"MAT1", "MAT2", "MAT3"} <= set(lib.names())
    assert len(lib) == len(lib.names()) and "MAT1" in lib and "nope" not in lib
    m = lib["MAT1"]
    s = m.stress(np.array([0.0, 0.1, 0.3]))
    assert s.dtype == np.float64 and s[0] == 0.0 and 0 < s[1] < s[2]
    with pytest.raises(KeyError):
        lib["nope"]
