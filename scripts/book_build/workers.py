"""Execute notebooks at the same time on persistent worker processes.

Each worker is this build script run again with ``--worker`` (:func:`_start_worker`): it
imports papermill once, then executes one notebook after another as the parent sends
them, each in a kernel of its own (:func:`_worker_main`). The parent hands the notebooks
out longest first, by their times in the previous build or the last ``make bench``
(:func:`_previous_seconds`), and stops every worker as soon as one notebook fails
(:func:`_execute_parallel`).
"""

import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from .execute_one import NotebookFailed, _execute_one
from .layout import ROOT

SCRIPT = ROOT / "scripts" / "build_book.py"
"""The build script; a worker is this script run with ``--worker``."""


def _start_worker():
    """A process that executes notebooks one after another (``--worker``): it imports
    papermill once, reads one job (JSON) a line from its stdin and answers each with a line
    on its stdout. Its stderr goes to a file (a pipe could fill); its kernels' sockets to a
    folder of its own."""
    errors = tempfile.TemporaryFile("w+")
    sockets = tempfile.mkdtemp(prefix="bva-kernel-")  # removed by the parent, even if killed
    worker = subprocess.Popen(
        [sys.executable, str(SCRIPT), "--worker"],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        stderr=errors,
        cwd=ROOT,
        text=True,
    )
    worker.errors, worker.sockets = errors, sockets
    return worker


def _worker_main():
    """``--worker``: execute the notebooks sent on stdin; answer ``{"failed": message}`` or
    ``{"failed": null}`` for each, on the stdout this process had (anything else written to
    stdout goes to stderr)."""
    answers = os.fdopen(os.dup(1), "w")
    os.dup2(2, 1)
    for line in sys.stdin:
        job = json.loads(line)
        try:
            _execute_one(
                Path(job["notebook"]),
                Path(job["target"]),
                job["parameters"],
                job["timeout"],
                job["sockets"],
            )
            failed = None
        except NotebookFailed as error:
            failed = str(error)
        answers.write(json.dumps({"failed": failed}) + "\n")
        answers.flush()
    return 0


NOTEBOOK_SECONDS = ROOT / "benchmarks" / "notebook_seconds.json"
"""Each notebook's wall time in the last ``make bench`` (written by it): the order of a
build that has no executed notebooks of its own to go by, the longest first."""


def _previous_seconds(out_dir, notebook):
    """How long ``notebook`` took in the build that wrote ``out_dir``, else in the last
    ``make bench`` (:data:`NOTEBOOK_SECONDS`), s; inf if neither says."""
    try:
        metadata = json.loads((Path(out_dir) / Path(notebook).name).read_text())["metadata"]
        return float(metadata["papermill"]["duration"])
    except (OSError, ValueError, KeyError, TypeError):
        pass
    try:
        return float(json.loads(NOTEBOOK_SECONDS.read_text())[Path(notebook).stem])
    except (OSError, ValueError, KeyError, TypeError):
        return math.inf


def _execute_parallel(notebooks, staging, given, timeout, quiet, jobs, previous):
    """Run the notebooks on ``jobs`` workers (:func:`_start_worker`), the longest first."""
    import selectors

    waiting = sorted(notebooks, key=lambda nb: -_previous_seconds(previous, nb))
    workers = [_start_worker() for _ in range(min(jobs, len(waiting)))]
    busy = {}  # worker -> (notebook, start time)
    ready = selectors.DefaultSelector()
    try:
        while waiting or busy:
            for worker in workers:
                if worker not in busy and waiting:
                    notebook = waiting.pop(0)
                    job = {
                        "notebook": str(notebook),
                        "target": str(staging / notebook.name),
                        "parameters": given(notebook),
                        "timeout": timeout,
                        "sockets": worker.sockets,
                    }
                    worker.stdin.write(json.dumps(job) + "\n")
                    worker.stdin.flush()
                    busy[worker] = (notebook, time.perf_counter())
                    ready.register(worker.stdout, selectors.EVENT_READ, worker)
            for key, _ in ready.select():
                worker = key.data
                ready.unregister(worker.stdout)
                notebook, started = busy.pop(worker)
                answer = worker.stdout.readline()
                if not answer:  # the worker died
                    worker.errors.seek(0)
                    raise NotebookFailed(
                        f"notebook {notebook.name} failed: {worker.errors.read().strip()[-2000:]}"
                    )
                if json.loads(answer)["failed"]:
                    raise NotebookFailed(json.loads(answer)["failed"])
                if not quiet:
                    print(
                        f"executed {notebook.name} in {time.perf_counter() - started:.1f} s",
                        flush=True,
                    )
    finally:
        ready.close()
        for worker in workers:  # done, or stopped: a failure ends the others' notebooks too
            worker.kill()
            worker.wait()
            worker.stdin.close()
            worker.stdout.close()
            worker.errors.close()
            shutil.rmtree(worker.sockets, ignore_errors=True)
