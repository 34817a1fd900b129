"""Benchmark: the nonlinear frequency response by harmonic balance against brute force.

Both run in this process on the same machine, over the same 61 frequencies
(1.0 <= omega <= 1.6 rad/s, the paper's system):

- baseline, brute force: ``bva_lib.steady_state`` at each frequency, i.e.
  ``scipy.integrate.solve_ivp`` (DOP853, rtol 1e-9, atol 1e-11, ``compiled=False``)
  from rest until the once-per-period state has converged;
- new: ``bva_lib.frequency_response`` (harmonic balance, pseudo-arclength
  continuation, Floquet stability), all 61 frequencies in one call.

Prints the time per frequency of both, their ratio and the largest relative
differences in ``x_amplitude`` and ``mu_max``; and the cost of the planar-stability
check (the out-of-plane Floquet multipliers of every orbit) as the ratio of
``frequency_response`` with it to ``frequency_response(..., planar_stability=False)``
over the same frequencies (target: at most 1.5). Run by hand,
``.venv/bin/python benchmarks/bench_frequency_response.py``: ``make bench`` runs
``bench.py``, which measures the same speed among the rest.
"""

import platform
import time

import numpy as np
import scipy

import bva_lib


def machine():
    cpu = platform.processor() or "unknown CPU"
    try:
        with open("/proc/cpuinfo") as info:
            names = [
                line.split(":", 1)[1].strip() for line in info if line.startswith("model name")
            ]
        cpu = f"{names[0]} ({len(names)} logical cores)" if names else cpu
    except OSError:
        pass
    return (
        f"{cpu}; {platform.system()} {platform.release()}; Python {platform.python_version()}, "
        f"NumPy {np.__version__}, SciPy {scipy.__version__}"
    )


def main():
    params = bva_lib.PAPER
    omega = np.linspace(1.0, 1.6, 61)
    print(f"machine: {machine()}")
    print(f"system: the paper's; {omega.size} frequencies, {omega[0]} to {omega[-1]} rad/s\n")

    bva_lib.frequency_response(params, omega[:2])  # warm-up: imports, caches
    runs, planar_only = [], []
    for _ in range(5):
        start = time.perf_counter()
        response = bva_lib.frequency_response(params, omega)
        runs.append(time.perf_counter() - start)
        start = time.perf_counter()
        bva_lib.frequency_response(params, omega, planar_stability=False)
        planar_only.append(time.perf_counter() - start)
    new_time = min(runs) / omega.size
    check_cost = min(runs) / min(planar_only)

    start = time.perf_counter()
    brute = [bva_lib.steady_state(params, w, rtol=1e-9, atol=1e-11, compiled=False) for w in omega]
    brute_time = (time.perf_counter() - start) / omega.size

    x_brute = np.array([s.x_amplitude for s in brute])
    mu_brute = np.array([s.mu_max for s in brute])
    dx = np.max(np.abs(response.x_amplitude / x_brute - 1))
    dmu = np.max(np.abs(response.mu_max / mu_brute - 1))
    periods = np.array([s.periods for s in brute])
    print(
        f"brute force (steady_state, DOP853 rtol 1e-9): {brute_time * 1e3:8.2f} ms per frequency"
        f" ({periods.min()}-{periods.max()} periods from rest)"
    )
    print(
        f"harmonic balance (frequency_response):        {new_time * 1e3:8.2f} ms per frequency"
        f" (best of {len(runs)} runs)"
    )
    print(f"ratio: {brute_time / new_time:.0f} times faster per frequency")
    print(f"largest relative difference: x_amplitude {dx:.1e}, mu_max {dmu:.1e}")
    ok = brute_time / new_time >= 100 and dx < 1e-4 and dmu < 1e-4
    print("target (>= 100 times faster, agreement within 1e-4):", "met" if ok else "NOT met")
    print(
        f"planar-stability check: {check_cost:.2f} times the time without it "
        f"({min(planar_only) / omega.size * 1e3:.2f} ms per frequency without; target <= 1.5: "
        f"{'met' if check_cost <= 1.5 else 'NOT met'})"
    )


if __name__ == "__main__":
    main()
