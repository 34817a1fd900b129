"""The whole test suite on both cores against the same suite in one process, in one run.

``make test`` runs ``pytest -n 2 --dist loadgroup``: the tests that read a book are one
group on one xdist worker, the library tests on the other, while two background processes
execute the books (``tests/conftest.py``). The baseline is the arrangement before it,
still what a run without ``-n`` does: one pytest process running the library tests while
the books execute in the background, the book tests last. Both run the same tests, here
one after the other, the parallel one first, from the same state of the build's result
cache (it holds the nonlinear optimum that chapters 08 and 12 share).

The machine's speed varies from hour to hour, so the reference computation of
``bench.py`` is timed before, between and after the two runs, and each time is also given
in units of its mean. Each run's processor time (its processes and theirs) is given too:
the wall time can go no lower than half of it on two cores.

Run by hand (not part of ``make test``; it takes two runs of the suite)::

    .venv/bin/python benchmarks/bench_tests.py

It writes ``_build/bench/bench_tests.json`` and prints a summary.
"""

import json
import resource
import subprocess
import sys
import time
from pathlib import Path

from bench import machine, reference_seconds

ROOT = Path(__file__).resolve().parent.parent

RUNS = {
    "parallel": ["-n", "2", "--dist", "loadgroup"],  # make test
    "one_process": ["-p", "no:xdist"],  # the baseline
}

TARGET_S = 360.0
"""``make test`` under 6 minutes on this machine (issue "A codebase the next engineer can
carry on")."""


def run_suite(options):
    """Wall and processor seconds of ``pytest`` with ``options``, and its last line."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    started = time.perf_counter()
    done = subprocess.run(
        [sys.executable, "-m", "pytest", "-q", *options],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=False,
    )
    wall = time.perf_counter() - started
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    lines = done.stdout.strip().splitlines()
    return {
        "wall_s": wall,
        "cpu_s": cpu,
        "returncode": done.returncode,
        "summary": lines[-1] if lines else "",
        "failed": [line for line in lines if line.startswith(("FAILED", "ERROR"))],
    }


def main():
    references = [reference_seconds()]
    results = {}
    for name, options in RUNS.items():
        print(f"{name}: pytest {' '.join(options)} ...", flush=True)
        results[name] = run_suite(options)
        references.append(reference_seconds())
    reference = sum(references) / len(references)
    for result in results.values():
        result["wall_in_reference_units"] = result["wall_s"] / reference
    report = {
        "machine": machine(),
        "reference_s": references,
        "runs": results,
        "speedup": results["one_process"]["wall_s"] / results["parallel"]["wall_s"],
        "target_s": TARGET_S,
        "met": results["parallel"]["wall_s"] < TARGET_S,
    }
    out = ROOT / "_build" / "bench" / "bench_tests.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(report, indent=1) + "\n")
    print(f"reference: {', '.join(f'{s:.2f}' for s in references)} s")
    for name, result in results.items():
        print(
            f"{name}: {result['wall_s']:.0f} s wall ({result['wall_in_reference_units']:.0f}"
            f" references), {result['cpu_s']:.0f} s of processor time; {result['summary']}"
        )
        for line in result["failed"]:
            print(f"  {line}")
    print(f"speed-up {report['speedup']:.2f}; target {TARGET_S:.0f} s: {report['met']}")
    print(f"written to {out.relative_to(ROOT)}")
    return 0 if all(r["returncode"] == 0 for r in results.values()) else 1


if __name__ == "__main__":
    sys.exit(main())
