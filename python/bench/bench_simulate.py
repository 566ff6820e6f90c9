"""The cost of a `cushion.simulate` call from Python against the Rust call
it wraps, and `simulate_many` over 1,000 designs (docs/performance.md,
"Python"). Run after installing a release build (`pip install ./python`):

    python python/bench/bench_simulate.py

The Rust call is timed in the same process, alternating with the Python
calls (`cushion._cushion._time_rust_simulate`: the same solve of the same
loaded design, occupant and library, without the Python side), so that a
machine shared with other work slows both alike. Each figure is the median
over 21 repeats of the mean over `number` calls. `cargo bench --bench
contact -- simulate_call` times the Rust call with criterion.
"""

from __future__ import annotations

import os
import statistics
import time

import cushion
from cushion import _cushion


def per_call_us(f, number: int) -> float:
    t0 = time.perf_counter()
    for _ in range(number):
        f()
    return (time.perf_counter() - t0) / number * 1e6


def compare(label: str, py_call, design, linear: bool, number: int, repeat: int = 21) -> None:
    py, rust = [], []
    for _ in range(repeat):
        py.append(per_call_us(py_call, number))
        rust.append(_cushion._time_rust_simulate(design, linear, number) / number * 1e6)
    p, r = statistics.median(py), statistics.median(rust)
    limit = 2 * r + 20
    print(
        f"{label:44s} Python {p:8.1f} µs   Rust {r:8.1f} µs   overhead {p - r:+7.1f} µs"
        f"   ratio {p / r:5.2f}   (target ≤ 2×Rust + 20 µs = {limit:.1f} µs: {'met' if p <= limit else 'NOT met'})"
    )


def main() -> None:
    d = cushion.Design("shaped-3mat")
    cushion.simulate(d, linear=True)  # warm up: the embedded library is parsed once
    print(f"cushion {cushion.__version__}, {os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f}")
    compare("simulate(d), static", lambda: cushion.simulate(d), d, False, 1000)
    compare("simulate(d, linear=True)", lambda: cushion.simulate(d, linear=True), d, True, 300)
    compare(
        "simulate(d, linear=True), reading its arrays",
        lambda: (lambda r: (r.static.column_forces_n, r.static.pressures_kpa, r.linear.column_amplitude_n_per_ms2))(
            cushion.simulate(d, linear=True)
        ),
        d,
        True,
        300,
    )
    compare("simulate('shaped-3mat'), by name", lambda: cushion.simulate("shaped-3mat"), d, False, 1000)
    designs = cushion.reference_designs() * 143  # 1,001 designs
    for threads in (1, None):
        t, cpu = [], []
        for _ in range(7):
            t0, c0 = time.perf_counter(), time.process_time()
            cushion.simulate_many(designs, linear=True, threads=threads)
            t.append(time.perf_counter() - t0)
            cpu.append(time.process_time() - c0)
        label = f"simulate_many({len(designs)} designs, linear=True), threads={threads or 'all'}"
        # CPU time over wall time: how many cores the batch kept busy.
        print(
            f"{label:60s} {statistics.median(t) * 1e3:8.1f} ms wall,"
            f" {statistics.median(cpu) * 1e3:8.1f} ms CPU ({statistics.median(cpu) / statistics.median(t):.2f} cores busy)"
        )


if __name__ == "__main__":
    main()
