"""The cost of a `cushion.simulate` call from Python, and of `simulate_many`
over 1,000 designs (docs/performance.md, "Python").

    python python/bench/bench_simulate.py

against the Rust call it wraps, `simulate_call/shaped-3mat/*` of
`cargo bench --bench contact` (benches/contact.rs). Each figure is the
median over repeats of timeit's mean over `number` calls.
"""

from __future__ import annotations

import os
import statistics
import time
import timeit

import cushion


def median_us(stmt, number: int, repeat: int) -> float:
    times = timeit.repeat(stmt, number=number, repeat=repeat)
    return statistics.median(times) / number * 1e6


def main() -> None:
    d = cushion.Design("shaped-3mat")
    occ = cushion.occupant()
    lib = cushion.library()
    cushion.simulate(d, linear=True)  # warm up: the embedded library is parsed once
    rows = [
        ("simulate(d), static", lambda: cushion.simulate(d), 2000),
        ("simulate(d, occ, materials=lib), static", lambda: cushion.simulate(d, occ, materials=lib), 2000),
        ("simulate(d, linear=True)", lambda: cushion.simulate(d, linear=True), 1000),
        (
            "simulate(d, linear=True) + reading every array",
            lambda: (lambda r: (r.static.column_forces_n, r.static.pressures_kpa, r.linear.column_amplitude_n_per_ms2))(
                cushion.simulate(d, linear=True)
            ),
            1000,
        ),
        ("simulate('shaped-3mat'), by name", lambda: cushion.simulate("shaped-3mat"), 1000),
    ]
    print(f"cushion {cushion.__version__}, {os.cpu_count()} cores")
    for label, f, n in rows:
        print(f"{label:50s} {median_us(f, n, 15):9.1f} µs")
    designs = cushion.reference_designs() * 143  # 1,001 designs
    for threads in (1, None):
        t = []
        for _ in range(5):
            t0 = time.perf_counter()
            cushion.simulate_many(designs, linear=True, threads=threads)
            t.append(time.perf_counter() - t0)
        label = f"simulate_many({len(designs)} designs, linear=True), threads={threads or 'all'}"
        print(f"{label:50s} {statistics.median(t) * 1e3:9.1f} ms")


if __name__ == "__main__":
    main()
