"""The comfort functions on numpy signals: the CLI's weighting, and analytic values."""

from __future__ import annotations

import math

import numpy as np

import cushion
from conftest import cli_json


def test_the_weighting_equals_the_cli(cli):
    f = [0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 31.5, 80.0]
    for name in ("Wk", "Wd", "Wc"):
        c = cli_json(cli, "weighting", name, "--f", ",".join(map(str, f)), "--format", "json")
        w = cushion.weighting(name, np.array(f))
        assert w.dtype == np.complex128 and w.shape == (len(f),)
        for p, wi in zip(c["points"], w):
            assert math.isclose(abs(wi), p["magnitude"], rel_tol=1e-15)
            assert math.isclose(math.degrees(math.atan2(wi.imag, wi.real)), p["phase_deg"], rel_tol=1e-12, abs_tol=1e-12)


def test_vdv_of_a_weighted_constant_signal_is_analytic():
    # VDV = (sum a^4 dt)^(1/4) = a (N dt)^(1/4) for a constant a.
    a, dt, n = 0.7, 0.002, 5000
    assert math.isclose(cushion.vdv(np.full(n, a), dt, weighting=None), a * (n * dt) ** 0.25, rel_tol=1e-12)


def test_vdv_of_a_sine_is_the_weighted_amplitude_times_three_eighths():
    # A sine of amplitude A weighted by |W(f)|: VDV = |W| A (3T/8)^(1/4).
    f, dt, t_s = 4.0, 1e-3, 40.0
    t = np.arange(int(t_s / dt)) * dt
    x = np.sin(2 * np.pi * f * t)
    w = abs(cushion.weighting("Wk", np.array([f]))[0])
    assert math.isclose(cushion.vdv(x, dt, "Wk"), w * (3 * t_s / 8) ** 0.25, rel_tol=0.01)


def test_seat_of_a_seat_that_halves_the_floor_is_fifty_percent():
    rng = np.random.default_rng(3)
    floor = rng.normal(size=20_000)
    dt = 1e-3
    assert math.isclose(cushion.seat(floor, 0.5 * floor, dt), 50.0, rel_tol=1e-9)
    assert math.isclose(cushion.seat(floor, floor, dt, weighting="Wd", settle=2.0), 100.0, rel_tol=1e-12)
