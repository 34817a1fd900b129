"""Benchmark: what the whole book costs for structures across the family.

Executes every notebook (papermill, as ``make book PARAMS=...`` does, without the HTML
build) for each structure file in ``examples/family/`` and ``examples/tall_tower.yaml``,
two at a time on local processes, and prints each notebook's execution time per
structure, each structure's total, and the wall time of the whole run against the sum
(the saving of running them in parallel). Writes the figures as JSON to
``_build/bench/family_books.json``. Run by hand:
``.venv/bin/python benchmarks/bench_family_books.py`` (``make bench`` runs ``bench.py`` only).
"""

import json
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests"))
from conftest import load_script  # noqa: E402

STRUCTURES = [
    ROOT / "examples" / "tall_tower.yaml",
    *sorted((ROOT / "examples" / "family").glob("*.yaml")),
]


def execute_all(path):
    """Execute every notebook for the structure file ``path``; per-notebook seconds."""
    from bva_lib.design.structure import load_structure

    build_book = load_script("build_book")
    system, _ = load_structure(path)
    times = {}
    with tempfile.TemporaryDirectory() as folder:
        for notebook in build_book.source_notebooks():
            started = time.perf_counter()
            build_book.execute_notebooks(
                Path(folder) / notebook.stem,
                notebooks=[notebook],
                parameters=build_book.notebook_parameters(notebook, system),
                quiet=True,
            )
            times[notebook.stem] = time.perf_counter() - started
    return path.stem, times


def main():
    started = time.perf_counter()
    with ProcessPoolExecutor(max_workers=2) as pool:
        results = dict(pool.map(execute_all, STRUCTURES))
    wall = time.perf_counter() - started
    for name, times in results.items():
        slowest = max(times, key=times.get)
        print(
            f"{name:22s} {sum(times.values()):7.1f} s in all, slowest {slowest} "
            f"{times[slowest]:.1f} s"
        )
    total = sum(sum(t.values()) for t in results.values())
    print(f"wall time {wall:.1f} s for {len(results)} structures (sum of runs {total:.1f} s)")
    out = ROOT / "_build" / "bench" / "family_books.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps({"wall_s": wall, "per_structure_s": results}, indent=1))
    print(f"written: {out.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
