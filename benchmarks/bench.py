"""Benchmark of the whole pipeline, in one run, written as one JSON file.

``make bench`` runs this script. It measures, on this machine and in this order:

- the **reference computation**: 10 brute-force steady states of the paper's system
  (``bva_lib.steady_state`` from rest on SciPy's ``solve_ivp``, ``compiled=False``, ten
  frequencies from 1.1 to 1.5 rad/s), timed at the start and at the end of the run;
  every other time is also given as a ratio to its mean, so that figures from different
  machines can be compared (the reference does not change when the library gets faster);
- ``frequency_response`` per frequency (61 frequencies, best of 5) against the
  brute-force baseline (``steady_state`` at the same frequencies on ``solve_ivp``, the
  baseline of the target), with their agreement, and against the same brute force on the
  library's compiled integrator;
- the explorer's time per slider move (processor time of this process), in the linear
  view and in the nonlinear views, at the smallest and the largest force of its slider;
- every notebook's execution (wall and processor time, kernel included), as
  ``make book`` runs them (all cores), and their wall time in all; the wall times are
  also written to ``benchmarks/notebook_seconds.json``, the order (the longest first) in
  which a build with no executed notebooks of its own starts them;
- the HTML build of the book from those notebooks, and the built site's size;
- ``make book PARAMS=examples/tall_tower.yaml`` (the whole book for a lightly damped tall
  tower), executed and built after that ``make book``, as a reader runs it: with an empty
  cache of results (a new tower's results are in no cache), reusing the chapter that does
  not depend on the system (chapter 14) from the notebooks just executed; against
  :data:`PARAMS_BASELINE_S`.

Each measurement is compared with its target (issue "A book that rebuilds in about a
minute"). The JSON goes to ``_build/bench/bench.json``; a summary is printed.

Usage::

    python benchmarks/bench.py [--skip-params] [--out PATH]
"""

import argparse
import json
import os
import platform
import shutil
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import scipy

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "scripts"))
import build_book  # noqa: E402

import bva_lib  # noqa: E402

REFERENCE_OMEGA = np.linspace(1.1, 1.5, 10)
TARGETS = {
    "notebooks_wall_s": 120.0,  # all notebooks of a clean `make book`
    "chapter_cpu_s": 20.0,  # no chapter over this
    "params_rebuild_s": 60.0,  # `make book PARAMS=...`, quiet
    "explorer_s": 0.3,  # per slider move, every view, every force
    "frequency_response_speedup": 300.0,  # against brute force, at the same agreement
    "site_mb": 16.5,  # the budget of tests/test_browser.py (SITE_BUDGET)
}


PARAMS_BASELINE_S = 130.0
"""``make book PARAMS=`` for a tall tower, quiet, as issue 30 measured it, s."""


def machine():
    """One line on the processor, the system and the numerical libraries."""
    cpu = platform.processor() or "unknown CPU"
    try:
        with open("/proc/cpuinfo") as info:
            names = [
                line.split(":", 1)[1].strip()
                for line in info
                if line.startswith("model") and "name" in line
            ]
        cpu = f"{names[0]} ({len(names)} logical cores)" if names else cpu
    except OSError:
        pass
    versions = f"NumPy {np.__version__}, SciPy {scipy.__version__}"
    system = f"{platform.system()} {platform.release()}"
    return f"{cpu}; {system}; Python {platform.python_version()}, {versions}"


def reference_seconds():
    """Wall time of the reference computation: 10 brute-force steady states, s."""
    started = time.perf_counter()
    for omega in REFERENCE_OMEGA:
        bva_lib.steady_state(bva_lib.PAPER, float(omega), compiled=False)
    return time.perf_counter() - started


def frequency_response_speed():
    """Time per frequency of frequency_response and of brute force, and their agreement."""
    params, omega = bva_lib.PAPER, np.linspace(1.0, 1.6, 61)
    bva_lib.frequency_response(params, omega[:2])  # warm-up
    runs = []
    for _ in range(5):
        started = time.perf_counter()
        response = bva_lib.frequency_response(params, omega)
        runs.append(time.perf_counter() - started)
    started = time.perf_counter()
    brute = [bva_lib.steady_state(params, w, rtol=1e-9, atol=1e-11, compiled=False) for w in omega]
    brute_s = (time.perf_counter() - started) / omega.size
    started = time.perf_counter()
    compiled = [bva_lib.steady_state(params, w, rtol=1e-9, atol=1e-11) for w in omega]
    compiled_s = (time.perf_counter() - started) / omega.size
    new_s = min(runs) / omega.size
    x = np.array([s.x_amplitude for s in brute])
    mu = np.array([s.mu_max for s in brute])
    return {
        "frequencies": int(omega.size),
        "harmonic_balance_ms_per_frequency": 1e3 * new_s,
        "brute_force_ms_per_frequency": 1e3 * brute_s,
        "speedup": brute_s / new_s,
        "compiled_brute_force_ms_per_frequency": 1e3 * compiled_s,
        "speedup_over_compiled_brute_force": compiled_s / new_s,
        "largest_relative_difference_compiled_x": float(
            np.max(
                np.abs(
                    np.array([s.x_amplitude for s in compiled])
                    / np.array([s.x_amplitude for s in brute])
                    - 1
                )
            )
        ),
        "largest_relative_difference_x": float(np.max(np.abs(response.x_amplitude / x - 1))),
        "largest_relative_difference_mu": float(np.max(np.abs(response.mu_max / mu - 1))),
    }


def explorer_moves():
    """Processor time per slider move of the explorer, per view and force level, s."""
    from bva_lib.book.widgets import Explorer

    explorer = Explorer()
    force = explorer.sliders["f0"]
    levels = {"smallest": force.min + force.step, "largest": force.max}
    found = {}
    for name, level in levels.items():
        for view, automatic in (("linear", False), ("nonlinear", True)):
            explorer.auto_nonlinear.value = automatic
            force.value = level
            times = []
            for slider, factor in (("n_eta", 1.1), ("n_eta", 1 / 1.1), ("rbar", 1.02)):
                widget = explorer.sliders[slider]
                started = time.process_time()
                widget.value = min(widget.max, max(widget.min, widget.value * factor))
                times.append(time.process_time() - started)
            found[f"{view}, {name} force ({level / bva_lib.G:.3g} g)"] = max(times)
            explorer.reset()
    return found


def notebooks_and_site(folder):
    """Execute every notebook as a clean ``make book`` does (an empty cache), build the site;
    times and size."""
    executed = Path(folder) / "executed"
    started = time.perf_counter()
    build_book.execute_notebooks(executed, quiet=True, cache=Path(folder) / "cache")
    wall = time.perf_counter() - started
    per_chapter = {}
    for path in sorted(executed.glob("*.ipynb")):
        meta = json.loads(path.read_text())["metadata"]
        per_chapter[path.stem] = {
            "wall_s": float(meta["papermill"]["duration"]),
            "cpu_s": meta.get("bva", {}).get("cpu_s"),
        }
    source = Path(folder) / "book"
    shutil.copytree(build_book.BOOK, source, ignore=shutil.ignore_patterns("executed", ".*"))
    shutil.copytree(executed, source / "executed")
    started = time.perf_counter()
    index = build_book.build_site(source, Path(folder) / "html")
    build_s = time.perf_counter() - started
    size = sum(p.stat().st_size for p in index.parent.rglob("*") if p.is_file())
    return {
        "notebooks_wall_s": wall,
        "chapters": per_chapter,
        "book_build_s": build_s,
        "site_mb": size / 1e6,
    }


def params_rebuild(folder, reuse):
    """Wall time of ``make book PARAMS=examples/tall_tower.yaml`` (execution and build) with
    an empty cache, reusing the default book's notebooks in ``reuse`` where they are
    current, s."""
    started = time.perf_counter()
    build_book.build_for_parameters(
        ROOT / "examples" / "tall_tower.yaml",
        target=Path(folder) / "params",
        cache=Path(folder) / "params-cache",
        reuse=reuse,
    )
    return time.perf_counter() - started


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--skip-params", action="store_true", help="no PARAMS rebuild")
    parser.add_argument("--out", default=str(ROOT / "_build" / "bench" / "bench.json"))
    args = parser.parse_args(argv)
    result = {"machine": machine(), "cores": os.cpu_count()}
    first = reference_seconds()
    result["frequency_response"] = frequency_response_speed()
    result["explorer_s"] = explorer_moves()
    with tempfile.TemporaryDirectory() as folder:
        result |= notebooks_and_site(folder)
        # the order of a later build with no executed notebooks to go by: the longest first
        seconds = {name: round(times["wall_s"], 1) for name, times in result["chapters"].items()}
        build_book.NOTEBOOK_SECONDS.write_text(json.dumps(seconds, indent=1) + "\n")
        if not args.skip_params:
            result["params_rebuild_s"] = params_rebuild(folder, Path(folder) / "executed")
            result["params_rebuild_baseline_s"] = PARAMS_BASELINE_S
    last = reference_seconds()
    reference = (first + last) / 2
    result["reference"] = {
        "what": "10 brute-force steady states of the paper's system (bva_lib.steady_state "
        "from rest at 1.1 to 1.5 rad/s, on solve_ivp), wall time",
        "first_s": first,
        "last_s": last,
        "mean_s": reference,
    }

    def ratio(seconds):
        return None if seconds is None else seconds / reference

    result["in_reference_units"] = {
        "notebooks_wall": ratio(result["notebooks_wall_s"]),
        "book_build": ratio(result["book_build_s"]),
        "params_rebuild": ratio(result.get("params_rebuild_s")),
        "chapters_cpu": {k: ratio(v["cpu_s"]) for k, v in result["chapters"].items()},
        "explorer": {k: ratio(v) for k, v in result["explorer_s"].items()},
        "frequency_response_per_frequency": ratio(
            result["frequency_response"]["harmonic_balance_ms_per_frequency"] / 1e3
        ),
    }
    cpu = [v["cpu_s"] for v in result["chapters"].values() if v["cpu_s"] is not None]
    met = {
        "notebooks_wall_s": result["notebooks_wall_s"] <= TARGETS["notebooks_wall_s"],
        "chapter_cpu_s": bool(cpu) and max(cpu) <= TARGETS["chapter_cpu_s"],
        "explorer_s": max(result["explorer_s"].values()) <= TARGETS["explorer_s"],
        "frequency_response_speedup": result["frequency_response"]["speedup"]
        >= TARGETS["frequency_response_speedup"],
        "site_mb": result["site_mb"] <= TARGETS["site_mb"],
    }
    if "params_rebuild_s" in result:
        met["params_rebuild_s"] = result["params_rebuild_s"] <= TARGETS["params_rebuild_s"]
    result["targets"] = {k: {"target": TARGETS[k], "met": v} for k, v in met.items()}
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(result, indent=1))
    print(f"machine: {result['machine']}")
    print(f"reference: {reference:.2f} s (first {first:.2f}, last {last:.2f})")
    fr = result["frequency_response"]
    print(
        f"frequency_response: {fr['harmonic_balance_ms_per_frequency']:.2f} ms per frequency, "
        f"{fr['speedup']:.0f} times brute force on solve_ivp "
        f"({fr['brute_force_ms_per_frequency']:.1f} ms), "
        f"{fr['speedup_over_compiled_brute_force']:.1f} times brute force compiled "
        f"({fr['compiled_brute_force_ms_per_frequency']:.2f} ms)"
    )
    for name, seconds in result["explorer_s"].items():
        print(f"explorer, {name}: {seconds:.3f} s")
    for name, times in result["chapters"].items():
        cpu_text = "?" if times["cpu_s"] is None else f"{times['cpu_s']:.1f}"
        print(f"{name:24s} {times['wall_s']:6.1f} s wall, {cpu_text} s CPU")
    print(
        f"notebooks in all: {result['notebooks_wall_s']:.1f} s; book build "
        f"{result['book_build_s']:.1f} s; site {result['site_mb']:.1f} MB"
    )
    if "params_rebuild_s" in result:
        print(
            f"PARAMS rebuild (tall tower): {result['params_rebuild_s']:.1f} s, against "
            f"{PARAMS_BASELINE_S:.0f} s before (issue 30)"
        )
    for name, verdict in result["targets"].items():
        print(
            f"target {name} <= or >= {verdict['target']}: {'met' if verdict['met'] else 'NOT met'}"
        )
    print(f"written: {out}")


if __name__ == "__main__":
    main()
