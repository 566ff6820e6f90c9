"""Bad input raises the documented exception, with the library's message."""

from __future__ import annotations

import numpy as np
import pytest

import cushion


def test_the_exceptions_are_value_and_runtime_errors():
    assert issubclass(cushion.InputError, ValueError) and issubclass(cushion.InputError, cushion.CushionError)
    assert issubclass(cushion.ComfortError, ValueError)
    assert issubclass(cushion.SolverError, RuntimeError) and issubclass(cushion.SearchError, RuntimeError)
    assert issubclass(cushion.SearchInterrupted, KeyboardInterrupt)


def test_an_unknown_design_name_lists_the_reference_names():
    with pytest.raises(cushion.InputError, match="not a reference design name") as e:
        cushion.Design("no-such-cushion")
    assert "shaped-3mat" in str(e.value) and e.value.file == "no-such-cushion"


def test_a_value_out_of_range_names_file_field_and_value(tmp_path, root):
    text = (root / "designs" / "flat-2mat.toml").read_text()
    bad = tmp_path / "bad.toml"
    # A 1 km thick layer.
    import re

    bad.write_text(re.sub(r"thickness_mm = [0-9.]+", "thickness_mm = 1e6", text, count=1))
    with pytest.raises(cushion.InputError) as e:
        cushion.load_design(bad)
    err = e.value
    assert err.file == str(bad)
    assert err.field is not None and "thickness_mm" in err.field
    assert err.value == 1e6
    assert str(bad) in str(err) and "thickness_mm" in str(err) and "1e6" in str(err)


def test_a_missing_file_is_an_input_error_naming_it(tmp_path):
    p = tmp_path / "absent.toml"
    for load in (cushion.load_design, cushion.load_material, cushion.occupant):
        with pytest.raises(cushion.InputError, match="cannot read") as e:
            load(p)
        assert e.value.file == str(p)


def test_a_misspelt_field_is_an_input_error(tmp_path, root):
    text = (root / "designs" / "stiff.toml").read_text()
    bad = tmp_path / "typo.toml"
    bad.write_text(text + "\nthicknes_mm = 3\n")
    with pytest.raises(cushion.InputError, match="typo.toml"):
        cushion.load_design(bad)


def test_simulate_arguments_are_checked():
    with pytest.raises(cushion.InputError, match=r"f\[2\]") as e:
        cushion.simulate("stiff", linear=True, f=(1.0, 10.0, 0.0))
    assert e.value.value == 0.0 and e.value.file == "cushion.simulate()"
    with pytest.raises(cushion.InputError, match=r"f\[1\]"):
        cushion.simulate("stiff", linear=True, f=(10.0, 1.0, 0.5))
    with pytest.raises(cushion.InputError, match="amplitude_ms2"):
        cushion.simulate("stiff", nonlinear=True, amplitude_ms2=float("nan"))
    with pytest.raises(cushion.InputError, match="densification"):
        cushion.simulate("stiff", densification=1.5)
    with pytest.raises(cushion.InputError, match="more than the 2000"):
        cushion.simulate("stiff", nonlinear=True, f=(0.25, 20.0, 0.001))
    with pytest.raises(TypeError):
        cushion.simulate(42)


def test_an_occupant_out_of_range_is_refused():
    with pytest.raises(cushion.InputError, match="body_mass_kg") as e:
        cushion.occupant(body_mass_kg=5.0)
    assert e.value.value == 5.0
    with pytest.raises(cushion.InputError, match="hip_breadth_mm"):
        cushion.occupant(hip_breadth_mm=3800)


def test_a_design_that_names_an_unknown_material_is_refused(root):
    text = (root / "designs" / "flat-2mat.toml").read_text().replace("MAT1", "NO-SUCH-FOAM")
    with pytest.raises(cushion.InputError, match="NO-SUCH-FOAM"):
        cushion.Design.from_toml(text)


def test_comfort_inputs_are_checked():
    with pytest.raises(cushion.ComfortError, match="unknown frequency weighting 'Wz'"):
        cushion.weighting("Wz", np.array([1.0]))
    with pytest.raises(cushion.ComfortError, match="not finite"):
        cushion.vdv(np.array([0.0, np.nan] * 20), 0.001)
    with pytest.raises(cushion.ComfortError, match="positive"):
        cushion.vdv(np.zeros(100), 0.0)
    with pytest.raises(cushion.ComfortError, match="16 samples"):
        cushion.seat(np.ones(4), np.ones(4), 0.001)


def test_a_bad_search_spec_names_the_field(tmp_path):
    with pytest.raises(cushion.InputError, match="space"):
        cushion.search({"name": "bad", "space": {"layers": [7]}}, progress=False)
    p = tmp_path / "spec.toml"
    p.write_text('name = "x"\n[space]\nlayers = [7]\n')
    with pytest.raises(cushion.InputError, match="spec.toml"):
        cushion.search(p, progress=False)
    with pytest.raises(TypeError):
        cushion.search(3.5, progress=False)


def test_simulate_of_a_missing_file_says_so(tmp_path):
    p = tmp_path / "missing.toml"
    with pytest.raises(cushion.InputError, match="no such design file, and not a reference design name") as e:
        cushion.simulate(p)
    assert e.value.file == str(p)


def test_a_surface_spec_is_refused_naming_the_field(root):
    # The surface search's folder is written by `cushion search`; the package
    # refuses the spec before any work rather than writing a strip folder.
    spec = str(root / "designs" / "search-surface.toml")
    with pytest.raises(cushion.InputError, match="cushion search") as e:
        cushion.search(spec)
    assert e.value.field == "space.surface" and e.value.file.endswith("search-surface.toml")
