"""Execute one notebook with papermill in this process, and finish it for the book.

The kernel runs in the notebook's folder with the ``python3`` kernel of the running
interpreter's environment, over Unix sockets in a folder of its own. A failing cell
becomes :class:`NotebookFailed`, naming the notebook and the cell. The executed notebook
is then finished in place: papermill's parameters cell collapsed, its figures stored
with a palette (:func:`~book_build.figures.compact_figure`), and its processor time and
:func:`fingerprint` (what its outputs depend on) recorded in its metadata, so that a
later build can reuse it.
"""

import hashlib
import json
import resource
import shutil
import tempfile
from pathlib import Path

from .figures import compact_figure
from .layout import ROOT


class NotebookFailed(RuntimeError):
    """A notebook raised while papermill executed it."""


def _cpu_seconds():
    """Processor time of this process and of its finished children (the kernels), s."""
    own, children = (
        resource.getrusage(resource.RUSAGE_SELF),
        resource.getrusage(resource.RUSAGE_CHILDREN),
    )
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def fingerprint(notebook, parameters=None):
    """What an executed notebook's outputs depend on, as a hash (hex): the source notebook,
    its papermill parameters, the library (:func:`bva_lib.system.cache.library_hash`, which holds
    the versions of Python, NumPy and SciPy) and the example files a chapter reads."""
    from bva_lib.system.cache import library_hash

    digest = hashlib.sha256(Path(notebook).read_bytes())
    digest.update(json.dumps(parameters or {}, sort_keys=True).encode())
    digest.update(library_hash().encode())
    for path in sorted((ROOT / "examples").rglob("*")):
        if path.is_file():
            digest.update(str(path.relative_to(ROOT)).encode() + path.read_bytes())
    return digest.hexdigest()


def _fingerprint_of(executed):
    """The :func:`fingerprint` an executed notebook was made with, or None."""
    try:
        return json.loads(Path(executed).read_text())["metadata"]["bva"]["fingerprint"]
    except (OSError, ValueError, KeyError, TypeError):
        return None


def _finish_executed(path, cpu_seconds=None, made_from=None):
    """Finish an executed notebook for the book, in place.

    Collapses papermill's injected-parameters cell (tag ``hide-cell``), stores every
    figure with a palette (:func:`compact_figure`), and records ``cpu_seconds``, the
    processor time of the execution (kernel included), in the notebook's metadata as
    ``bva.cpu_s`` (for ``make bench``), and ``made_from``, the notebook's
    :func:`fingerprint`, as ``bva.fingerprint`` (a later build reuses the notebook only
    when its fingerprint is the same).
    """
    notebook = json.loads(path.read_text())
    if cpu_seconds is not None:
        notebook["metadata"].setdefault("bva", {})["cpu_s"] = round(cpu_seconds, 2)
    if made_from is not None:
        notebook["metadata"].setdefault("bva", {})["fingerprint"] = made_from
    for cell in notebook["cells"]:
        tags = cell.setdefault("metadata", {}).setdefault("tags", [])
        if "injected-parameters" in tags and "hide-cell" not in tags:
            tags.append("hide-cell")
        for output in cell.get("outputs", []):
            data = output.get("data", {})
            for key in data:  # shown figures and glued ones (papermill's record of a glue)
                if key.endswith("image/png"):
                    data[key] = compact_figure(data[key])
    # compact JSON: the site offers this file for download, and indentation is a twentieth
    path.write_text(json.dumps(notebook, ensure_ascii=False, separators=(",", ":")) + "\n")


def _failure_message(notebook, error):
    cell = getattr(error, "cell_index", None)
    count = getattr(error, "exec_count", None)
    where = f"cell {cell}" if cell is not None else "a cell"
    if count is not None:
        where += f" (execution count {count})"
    ename = getattr(error, "ename", type(error).__name__)
    evalue = getattr(error, "evalue", str(error))
    return f"notebook {notebook.name} failed in {where}: {ename}: {evalue}"


def _execute_one(notebook, target, parameters, timeout, sockets=None):
    """Execute ``notebook`` with papermill into ``target`` in this process.

    ``sockets`` is the folder for the kernel's sockets (default: a new temporary one,
    removed at the end).

    Raises
    ------
    NotebookFailed
        Naming the notebook and the failing cell.
    """
    import papermill
    from traitlets.config import Config

    # The kernel talks over Unix sockets in a folder of its own, not over TCP ports: kernels
    # started at the same moment by other processes could otherwise pick the same port.
    own = sockets is None
    sockets = Path(tempfile.mkdtemp(prefix="bva-kernel-")) if own else Path(sockets)
    cpu_before = _cpu_seconds()
    config = Config({"KernelManager": {"transport": "ipc", "ip": str(sockets / "kernel")}})
    try:
        papermill.execute_notebook(
            str(notebook),
            str(target),
            parameters=parameters or {},
            kernel_name="python3",
            cwd=str(Path(notebook).parent),
            execution_timeout=timeout,
            progress_bar=False,
            log_output=False,
            config=config,
        )
    except papermill.PapermillExecutionError as error:
        raise NotebookFailed(_failure_message(Path(notebook), error)) from None
    except Exception as error:  # timeouts, dead kernels
        raise NotebookFailed(f"notebook {Path(notebook).name} failed: {error}") from None
    finally:
        if own:
            shutil.rmtree(sockets, ignore_errors=True)
    _finish_executed(
        Path(target),
        cpu_seconds=_cpu_seconds() - cpu_before,
        made_from=fingerprint(notebook, parameters),
    )
