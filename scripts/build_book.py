"""Execute the notebooks with papermill and build the Jupyter Book.

The flow is one direction::

    notebooks/NN_*.ipynb --papermill--> book/executed/NN_*.ipynb --jupyter-book--> _build/html

Every notebook runs with the ``python3`` kernel of the running interpreter's
environment, the ``notebooks/`` folder as working directory and a timeout per
cell. Outputs are written to a staging folder first and only replace the
previous ones when every notebook succeeded; the HTML is likewise built in a
staging folder and moved into place only when the build (warnings as errors)
succeeded. Source notebooks are only read.

Usage::

    python scripts/build_book.py                 # execute all, build _build/html
    python scripts/build_book.py --execute-only  # only book/executed
    python scripts/build_book.py --params my_tower.yaml
        # the whole book for another system: _build/params/my_tower/{executed,html}

A structure file (YAML) gives the structure and its load: omega0, nu, n_x, and
f0 (m/s^2) or f0_g (multiple of g), optionally g; and either the absorber (rbar
and n_eta) or ``tuning``, the method that tunes it for this structure (default
minimax; see ``bva_lib.load_structure``). The paper's values are never a default
for another structure. The file is checked, ranges included, before any notebook
runs. Every notebook with a ``system`` parameter then receives the file's values
as ``system`` (``bva_lib.structure_from(system)``); nothing else is passed. The notebooks
express their frequency windows, forcing frequencies and force levels relative
to the system, so they follow it by themselves.
"""

import argparse
import functools
import hashlib
import importlib.util
import json
import math
import os
import re
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
NOTEBOOKS = ROOT / "notebooks"
BOOK = ROOT / "book"
CONFIG = ROOT / "_config.yml"
CELL_TIMEOUT = 600  # seconds per cell
HEADLESS = "BVA_HEADLESS"  # bva_lib.faces.progress.HEADLESS: no progress bars
CACHE_VARIABLE = "BVA_CACHE"  # bva_lib.cache.ENVIRONMENT: where the build keeps its results
CACHE = ROOT / "_build" / "cache"  # shared by every build of this checkout


@functools.cache
def _vendor_assets():
    """scripts/vendor_assets.py as a module (this script is also loaded by path)."""
    spec = importlib.util.spec_from_file_location(
        "vendor_assets", ROOT / "scripts" / "vendor_assets.py"
    )
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


class NotebookFailed(RuntimeError):
    """A notebook raised while papermill executed it."""


def source_notebooks(folder=NOTEBOOKS):
    """The book's notebooks in reading order: ``NN_name.ipynb`` sorted by name."""
    return sorted(Path(folder).glob("[0-9][0-9]_*.ipynb"))


def _cpu_seconds():
    """Processor time of this process and of its finished children (the kernels), s."""
    own, children = (
        resource.getrusage(resource.RUSAGE_SELF),
        resource.getrusage(resource.RUSAGE_CHILDREN),
    )
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def fingerprint(notebook, parameters=None):
    """What an executed notebook's outputs depend on, as a hash (hex): the source notebook,
    its papermill parameters, the library (:func:`bva_lib.cache.library_hash`, which holds
    the versions of Python, NumPy and SciPy) and the example files a chapter reads."""
    from bva_lib.cache import library_hash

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


def compact_figure(png_base64):
    """A notebook's PNG figure (base64) stored with a palette of 256 colours.

    Matplotlib writes opaque figures as 32-bit RGBA; the book's line drawings hold a
    few thousand colours, mostly the antialiased edges of lines. Median-cut to 256
    colours without dithering, the same figure takes about 60 % fewer bytes in the
    site's pictures and in the notebooks it offers for download. Measured on the
    book's 38 figures: at most 9 % of the pixels change, 99 % of all pixels are within
    5 of 255 levels of the original, and the largest change (68 levels) is on a few
    antialiased edge pixels. A figure with transparent pixels is left as it is.
    The palette image is then recompressed losslessly by oxipng (``pyoxipng``).
    Deterministic: the same figure gives the same bytes.
    """
    import base64
    import io

    import oxipng
    from PIL import Image

    image = Image.open(io.BytesIO(base64.b64decode(png_base64)))
    if image.mode == "P" or (image.mode == "RGBA" and image.getextrema()[3][0] < 255):
        return png_base64
    palette = image.convert("RGB").quantize(
        colors=256, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE
    )
    buffer = io.BytesIO()
    palette.save(buffer, format="PNG", optimize=True)
    # then oxipng's lossless search of filters and compression: the same pixels in about
    # 10 % fewer bytes (measured on the book's 51 figures, 0.09 s each)
    squeezed = oxipng.optimize_from_memory(buffer.getvalue(), level=2)
    return base64.b64encode(squeezed).decode() + "\n"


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


def _start_worker():
    """A process that executes notebooks one after another (``--worker``): it imports
    papermill once, reads one job (JSON) a line from its stdin and answers each with a line
    on its stdout. Its stderr goes to a file (a pipe could fill); its kernels' sockets to a
    folder of its own."""
    errors = tempfile.TemporaryFile("w+")
    sockets = tempfile.mkdtemp(prefix="bva-kernel-")  # removed by the parent, even if killed
    worker = subprocess.Popen(
        [sys.executable, str(Path(__file__).resolve()), "--worker"],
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
            _execute_one(Path(job["notebook"]), Path(job["target"]), job["parameters"],
                         job["timeout"], job["sockets"])  # fmt: skip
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


def execute_notebooks(out_dir, notebooks=None, parameters=None, timeout=CELL_TIMEOUT, quiet=False,
                      jobs=None, cache=CACHE, reuse=None):  # fmt: skip
    """Execute notebooks with papermill into ``out_dir``, all or nothing.

    Parameters
    ----------
    out_dir : path
        Folder for the executed notebooks; replaced only when all succeeded.
    notebooks : list of path, optional
        Default: every ``notebooks/NN_*.ipynb``.
    parameters : dict or callable, optional
        Parameters injected into every notebook (papermill's ``-p``), or a function of
        the notebook's path that returns its own.
    timeout : int
        Seconds allowed per cell.
    quiet : bool
        Do not print each notebook's time.
    jobs : int, optional
        Notebooks executed at the same time (default: the machine's cores), on as many
        worker processes (:func:`_start_worker`), each notebook in a kernel of its own.
        The notebooks are independent, so what each computes does not depend on
        ``jobs``; those that took longest in the build that wrote ``out_dir`` start
        first. With 1, they run one by one in this process.
    cache : path
        Folder of the build's cache (:mod:`bva_lib.cache`), shared by the notebooks so
        that no result is computed twice; its keys hold the library's code, so a result
        of an older library is never read.
    reuse : path, optional
        A folder of executed notebooks (the default book's ``book/executed``): a notebook
        whose :func:`fingerprint` there is the one this run would make (the same source,
        parameters, library and example files) is copied instead of executed.

    Raises
    ------
    NotebookFailed
        Naming the notebook and the failing cell; ``out_dir`` is left untouched, and
        the notebooks still running are stopped.
    """
    notebooks = source_notebooks() if notebooks is None else [Path(p) for p in notebooks]
    jobs = max(1, int(jobs or os.cpu_count() or 1))

    def given(notebook):
        return (parameters(notebook) if callable(parameters) else parameters) or {}

    out_dir = Path(out_dir)
    out_dir.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=f".{out_dir.name}-", dir=out_dir.parent))
    before = {name: os.environ.get(name) for name in (HEADLESS, CACHE_VARIABLE)}
    os.environ[HEADLESS] = "1"  # the kernels inherit it: no progress bar in a built page
    os.environ[CACHE_VARIABLE] = str(cache)
    try:
        notebooks = [nb for nb in notebooks if not _reused(nb, given(nb), reuse, staging, quiet)]
        if jobs == 1 or len(notebooks) == 1:
            for notebook in notebooks:
                started = time.perf_counter()
                _execute_one(notebook, staging / notebook.name, given(notebook), timeout)
                if not quiet:
                    print(f"executed {notebook.name} in {time.perf_counter() - started:.1f} s",
                          flush=True)  # fmt: skip
        else:
            _execute_parallel(notebooks, staging, given, timeout, quiet, jobs, out_dir)
        if out_dir.exists():
            shutil.rmtree(out_dir)
        staging.rename(out_dir)
    finally:
        shutil.rmtree(staging, ignore_errors=True)
        for name, value in before.items():
            if value is None:
                os.environ.pop(name, None)
            else:
                os.environ[name] = value
    return sorted(out_dir.glob("*.ipynb"))


def _reused(notebook, parameters, reuse, staging, quiet):
    """Copy ``notebook`` executed from ``reuse`` into ``staging`` if it was executed there from
    the same source, parameters, library and example files; True if it was."""
    if reuse is None or not (Path(reuse) / notebook.name).exists():
        return False
    if _fingerprint_of(Path(reuse) / notebook.name) != fingerprint(notebook, parameters):
        return False
    shutil.copy(Path(reuse) / notebook.name, staging / notebook.name)
    if not quiet:
        shown = Path(reuse).relative_to(ROOT) if Path(reuse).is_relative_to(ROOT) else reuse
        print(f"reused {notebook.name} from {shown} (the same source, parameters and library)",
              flush=True)  # fmt: skip
    return True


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
                    job = {"notebook": str(notebook), "target": str(staging / notebook.name),
                           "parameters": given(notebook), "timeout": timeout,
                           "sockets": worker.sockets}  # fmt: skip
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
                    raise NotebookFailed(f"notebook {notebook.name} failed: "
                                         f"{worker.errors.read().strip()[-2000:]}")  # fmt: skip
                if json.loads(answer)["failed"]:
                    raise NotebookFailed(json.loads(answer)["failed"])
                if not quiet:
                    print(f"executed {notebook.name} in {time.perf_counter() - started:.1f} s",
                          flush=True)  # fmt: skip
    finally:
        ready.close()
        for worker in workers:  # done, or stopped: a failure ends the others' notebooks too
            worker.kill()
            worker.wait()
            worker.stdin.close()
            worker.stdout.close()
            worker.errors.close()
            shutil.rmtree(worker.sockets, ignore_errors=True)


def build_site(source_dir, html_dir, config=CONFIG):
    """Build the book in ``source_dir`` (with ``_toc.yml``) into ``html_dir``, warnings as errors.

    The HTML is built in a staging folder and replaces ``html_dir`` only on success.
    MathJax, RequireJS and the widget manager are first vendored into
    ``source_dir/_assets`` (scripts/vendor_assets.py), so the site needs no network.
    """
    source_dir, html_dir = Path(source_dir), Path(html_dir)
    _vendor_assets().vendor(source_dir)
    html_dir.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=".html-", dir=html_dir.parent))
    try:
        command = [
            str(Path(sys.executable).parent / "jupyter-book"),
            "build",
            str(source_dir),
            "--config",
            str(config),
            "--toc",
            str(source_dir / "_toc.yml"),
            "--path-output",
            str(staging),
            "-W",
            "-n",
            "--keep-going",
        ]
        result = subprocess.run(command, cwd=ROOT, capture_output=True, text=True)
        if result.returncode != 0:
            sys.stderr.write(result.stdout[-20000:] + result.stderr[-20000:])
            raise RuntimeError(f"jupyter-book build of {source_dir} failed")
        built = staging / "_build" / "html"
        _prune_site(built)
        if html_dir.exists():
            shutil.rmtree(html_dir)
        built.rename(html_dir)
    finally:
        shutil.rmtree(staging, ignore_errors=True)
    return html_dir / "index.html"


FONTAWESOME_SCRIPT = re.compile(
    r'<script defer src="[^"]*_static/scripts/fontawesome\.js[^"]*"></script>\n?'
)


def _prune_site(html_dir):
    """Remove what the theme copies into a site but no page needs.

    Source maps of its scripts and styles (``*.map``, for debugging the theme), its
    message catalogues (``_static/locales``, read when the HTML is written, not by the
    browser), the older font formats of its icon font (ttf; every current browser
    reads the woff2 the style sheet names first), and Font Awesome's script
    (``scripts/fontawesome.js``, 1.5 MB: every icon of Font Awesome as SVG, put in
    place of the ``<i class="fa-...">`` tags). The theme's style sheet already draws
    those icons from the woff2 icon fonts, so each page loses only the script's tag.
    The browser tests check that no page asks for any of them.
    """
    static = Path(html_dir) / "_static"
    for path in list(static.rglob("*.map")) + list(static.rglob("webfonts/*.ttf")):
        path.unlink()
    shutil.rmtree(static / "locales", ignore_errors=True)
    for name in ("fontawesome.js", "fontawesome.js.LICENSE.txt"):
        (static / "scripts" / name).unlink(missing_ok=True)
    for page in Path(html_dir).rglob("*.html"):
        text = page.read_text()
        pruned = compact_html(FONTAWESOME_SCRIPT.sub("", text))
        if pruned != text:
            page.write_text(pruned)


# Where whitespace is the content: preformatted text, scripts, styles, form fields.
_VERBATIM = re.compile(r"(<pre\b.*?</pre>|<textarea\b.*?</textarea>|<script\b.*?</script>"
                       r"|<style\b.*?</style>)", re.S)  # fmt: skip


def compact_html(text):
    """A page without the indentation the theme's templates leave: every run of
    whitespace that holds a line break becomes one line break, outside preformatted
    text, scripts, styles and form fields (where a browser shows the same page: HTML
    collapses such runs anyway). About 3 % of the site's pages."""
    parts = _VERBATIM.split(text)
    return "".join(part if k % 2 else re.sub(r"[ \t]*\n\s*", "\n", part)
                   for k, part in enumerate(parts))  # fmt: skip


def notebook_parameters(notebook, system):
    """The papermill parameters that rerun ``notebook`` for another system.

    Parameters
    ----------
    notebook : path
        A source notebook.
    system : dict
        Overrides of the paper's system, keys as in a parameter file.

    Returns
    -------
    dict
        ``{"system": system}`` if the notebook has a ``system`` parameter, else ``{}``
        (a notebook that does not depend on the system).
    """
    import papermill

    if "system" not in papermill.inspect_notebook(str(notebook)):
        return {}
    return {"system": dict(system)}


# The page that replaces the paper's results page in a book for another system: this
# system's main numbers, each glued from the chapter that computes it (label, chapter,
# glued name, unit). A number a chapter did not find is left out, with its words.
SYSTEM_RESULTS = [
    ("fixed frequency $\\omega_1$", "03_optimum_tuning", "omega1", "rad/s"),
    ("fixed frequency $\\omega_2$", "03_optimum_tuning", "omega2", "rad/s"),
    ("linear AFC maximum without absorber", "02_linear_afc", "peak_bare", "m"),
    ("linear AFC maximum with this absorber", "02_linear_afc", "peak_tuned", "m"),
    ("reduction of the resonant amplitude, linear model", "02_linear_afc", "reduction", ""),
    ("equal-height $\\bar R$ of the paper's first step", "03_optimum_tuning", "rbar_opt",
     "m"),
    ("equal-height $n_\\eta$ of the paper's second step", "03_optimum_tuning", "n_eta_opt",
     "1/s"),
    ("largest friction ratio for rolling in the band, nonlinear model",
     "05_friction_frequency", "mu_band_max", ""),
    ("forcing frequency of that largest ratio", "05_friction_frequency", "omega_at_mu_max",
     "rad/s"),
    ("carrier's peak, nonlinear model at the system's force", "07_nonlinear_afc",
     "nonlinear_peak_tuned", "m"),
    ("reduction of the resonant amplitude, nonlinear model", "07_nonlinear_afc",
     "nonlinear_reduction", ""),
    ("smallest normal reaction $R/(m g)$ in the steady state at $\\omega_2$ (Fig. 8's "
     "quantity)", "06_contact_reaction", "normal_min", ""),
    ("force above which the ball leaves the model's domain from rest at $\\omega_2$",
     "06_contact_reaction", "threshold_g", "g"),
]  # fmt: skip
ROUNDED_TO_THREE = {"threshold_g"}
"""Numbers of that page the chapter computing them writes with 3 significant figures, not
the model's 4: the force threshold holds to about 0.5 % (chapter 06)."""


def _glued_outputs(notebook):
    """``(name, data, mime_prefix)`` of every value glued in an executed notebook."""
    for cell in json.loads(Path(notebook).read_text())["cells"]:
        for output in cell.get("outputs", []):
            scrap = output.get("metadata", {}).get("scrapbook")
            if scrap:
                yield scrap["name"], output["data"], scrap["mime_prefix"]


def glued_values(notebook):
    """The values glued in an executed notebook, by name.

    Numbers and strings are evaluated from their ``text/plain`` form; a glued table or
    figure is kept as its text.
    """
    import ast

    values = {}
    for name, data, prefix in _glued_outputs(notebook):
        text = data.get(prefix + "text/plain")
        if text is not None:
            try:
                values[name] = ast.literal_eval(text)
            except (ValueError, SyntaxError):
                values[name] = text
    return values


SETTING = "absorber_setting_md"  # chapter 02's sentence on how the absorber is set


def glued_markdown(notebook, name):
    """The Markdown form of the value glued as ``name`` in an executed notebook.

    myst-nb pastes Markdown (``{glue:md}``) only within the notebook that glued it, so a
    page written by this script takes the text from the executed notebook of the same
    build. Raises ``KeyError`` when the notebook glued no Markdown under ``name``.
    """
    for glued, data, prefix in _glued_outputs(notebook):
        if glued == name and prefix + "text/markdown" in data:
            return data[prefix + "text/markdown"]
    raise KeyError(f"{notebook}: no Markdown glued as {name!r}")


def system_results_page(executed, path):
    """The results page of a book for the system of the structure file ``path``.

    The paper's results page compares the paper's numbers with the paper's system; for
    another system that comparison means nothing, so this page lists the system's own
    main numbers instead, each pasted (glued) from the executed chapter that computes it.
    A number that is not a finite float in this build (a method without a solution), or
    whose chapter is not in ``executed``, is left out of the table.
    """
    import math

    values = {}
    rows = []
    for label, chapter, name, unit in SYSTEM_RESULTS:
        if chapter not in values:
            notebook = Path(executed) / f"{chapter}.ipynb"
            values[chapter] = glued_values(notebook) if notebook.exists() else {}
        value = values[chapter].get(name)
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            continue
        if not math.isfinite(value):
            continue
        spec = "#.3g" if name in ROUNDED_TO_THREE else "#.4g"  # the precision policy
        number = f"{{glue:text}}`executed/{chapter}.ipynb::{name}:{spec}` {unit}".rstrip()
        rows.append(
            f"| {label} | {number} | {{doc}}`ch. {int(chapter[:2])} <executed/{chapter}>` |"
        )
    setting = glued_markdown(Path(executed) / "02_linear_afc.ipynb", SETTING)
    return "\n".join([
        "# This system's results",
        "",
        f"This book was built for the structure in `{Path(path).name}`. {setting}",
        "",
        "The paper's numbers refer to the paper's own system, so this book does not set them "
        "beside its own; the book built without a parameter file compares them. The main "
        "numbers for this system, each pasted from the chapter that computes it in this "
        "build:",
        "",
        "| quantity | this system | chapter |",
        "|---|---:|---|",
        *rows,
        "",
        "A number a chapter could not find for this system (one of the paper's methods "
        "without a solution, or the ball leaving the model's domain) is not in the table; "
        "the chapter says why.",
        "",
        *_planar_validity(executed),
    ])  # fmt: skip


def _planar_validity(executed):
    """The results page's words on where the planar results hold (chapter 12), if it ran."""
    chapter = "12_spatial_motion"
    if "validity_text" not in glued_values_or_none(Path(executed) / f"{chapter}.ipynb"):
        return []
    return [
        "**Where the planar results hold.** The chapters from the nonlinear AFC on let the "
        "ball move only in the plane of the force. "
        f"{{glue:text}}`executed/{chapter}.ipynb::validity_text:s` "
        f"({{doc}}`ch. 12 <executed/{chapter}>`)",
        "",
    ]


def glued_values_or_none(notebook):
    """:func:`glued_values` of ``notebook``, or an empty dict when it was not executed."""
    return glued_values(notebook) if Path(notebook).exists() else {}


def _mark_intro(source, path):
    """Say at the top of the copied introduction which structure the book was built for."""
    intro = Path(source) / "intro.md"
    title, _, rest = intro.read_text().partition("\n")
    note = (
        "\n\n```{note}\nThis site was built for the structure in "
        f"`{Path(path).name}` (`make book PARAMS=...`), not for the paper's system. "
        f"{glued_markdown(Path(source) / 'executed' / '02_linear_afc.ipynb', SETTING)}\n```\n"
    )
    paper_line = (
        "- {doc}`results`: every number the paper prints beside ours, in one table, with the\n"
        "  paper's claims, its errata and where each of its figures is redrawn."
    )
    if paper_line not in rest:
        raise ValueError(f"{intro}: the line on the results page is not there to replace")
    rest = rest.replace(paper_line, "- {doc}`results`: this system's main numbers in one table.")
    start, end = "<!-- key findings", "<!-- end of key findings -->"
    if start in rest and end in rest:  # the paper's findings; this system's: its results page
        before, _, after = rest.partition(start)
        rest = before + after.partition(end)[2]
    intro.write_text(title + note + rest)


DEFAULT_EXECUTED = BOOK / "executed"
"""The default book's executed notebooks: a book for another system or tower reuses those
that do not depend on it (:func:`execute_notebooks`' ``reuse``)."""


def build_for_parameters(
    path, target=None, chapter_parameters=None, jobs=None, cache=CACHE, reuse=DEFAULT_EXECUTED
):
    """Execute every notebook for the system in the YAML file ``path`` and build its own site.

    The executed notebooks go to ``target/executed`` and the site to ``target/html``
    (default ``_build/params/<file stem>``). Returns the site's index page. The default
    book is not touched. ``chapter_parameters`` (by notebook stem) adds parameters of a
    chapter's own, such as a smaller budget for its searches (the tests use it; ``make
    book PARAMS=...`` passes the system only). ``jobs``, ``cache`` and ``reuse`` are those
    of :func:`execute_notebooks`: a chapter that does not depend on the system (chapter 14,
    whose parameter is a tower file) is copied from the default book when it is current.
    """
    from bva_lib.studies.structure import load_structure

    system, _ = load_structure(path)  # raises ValueError before any notebook runs
    target = Path(target) if target else ROOT / "_build" / "params" / Path(path).stem

    def pages(source):  # this system's results page in place of the paper's comparison
        (source / "results.md").write_text(system_results_page(source / "executed", path))
        _mark_intro(source, path)

    def parameters(notebook):
        chapter = (chapter_parameters or {}).get(notebook.stem, {})
        return notebook_parameters(notebook, system) | chapter

    return _staged_build(target, parameters, jobs, cache, pages, reuse)


def _staged_build(target, parameters, jobs, cache, pages=None, reuse=None):
    """A site of its own in ``target``: the book's source copied to a staging folder, the
    notebooks executed with ``parameters`` (a function of the notebook) into
    ``target/executed``, ``pages(source)`` given the chance to rewrite pages, and the HTML
    built into ``target/html``. Returns the site's index page."""
    target.mkdir(parents=True, exist_ok=True)
    staging_source = Path(tempfile.mkdtemp(prefix=".source-", dir=target))
    try:
        source = staging_source / "book"
        shutil.copytree(BOOK, source, ignore=shutil.ignore_patterns("executed", ".*"))
        _vendor_assets().vendor(source)  # fail early, before the notebooks run
        executed = target / "executed"
        execute_notebooks(executed, parameters=parameters, jobs=jobs, cache=cache, reuse=reuse)
        shutil.copytree(executed, source / "executed")
        if pages is not None:
            pages(source)
        return build_site(source, target / "html")
    finally:
        shutil.rmtree(staging_source, ignore_errors=True)


TOWER_CHAPTER = "14_designing_an_absorber"
"""The chapter a tower file is the parameter of (``make book TOWER=FILE``)."""


def tower_parameters(notebook, tower):
    """The papermill parameters of ``notebook`` in a book for the tower file ``tower``:
    the tower file for chapter 14, nothing for the others (the paper's chapters)."""
    return {"tower_file": str(tower)} if Path(notebook).stem == TOWER_CHAPTER else {}


def build_for_tower(path, target=None, jobs=None, cache=CACHE, reuse=DEFAULT_EXECUTED):
    """The book with the design basis of the tower in the tower file ``path``.

    The tower file is read first (:func:`bva_lib.studies.tower_file.read_tower`), so that
    a bad file stops the build before any notebook runs. Chapter 14 is executed for it;
    the other chapters are the paper's, copied from the default book (``reuse``) when they
    are current there. The site goes to ``_build/towers/<file stem>/html``; the default
    book is not touched. Returns the site's index page.
    """
    from bva_lib.studies.tower_file import read_tower

    read_tower(path)  # raises ValueError before any notebook runs
    tower = str(Path(path).resolve())
    target = Path(target) if target else ROOT / "_build" / "towers" / Path(path).stem
    return _staged_build(
        target, lambda notebook: tower_parameters(notebook, tower), jobs, cache, reuse=reuse
    )


def _build_other(build, path, jobs):
    """``make book PARAMS=`` or ``TOWER=``: ``build(path)``, its errors on one line; the
    exit status (2 for a bad file, before any notebook runs; 1 for a failed build)."""
    try:
        index = build(path, jobs=jobs)
    except (ValueError, OSError) as error:
        print(f"make book: {error}; no notebook was run", file=sys.stderr)
        return 2
    except (NotebookFailed, RuntimeError) as error:  # RuntimeError: build or vendoring
        print(f"make book: {error}; nothing from this run was published", file=sys.stderr)
        return 1
    print(f"book for {path} built: {index.relative_to(ROOT)}")
    return 0


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--executed", default=str(BOOK / "executed"), help="executed notebooks")
    parser.add_argument("--html", default=str(ROOT / "_build" / "html"), help="site folder")
    parser.add_argument("--timeout", type=int, default=CELL_TIMEOUT, help="seconds per cell")
    parser.add_argument("--execute-only", action="store_true", help="do not build the HTML")
    parser.add_argument("--params", help="YAML file: build the whole book for that system")
    parser.add_argument("--tower", help="tower file: chapter 14's design basis for that tower")
    parser.add_argument("--jobs", type=int, help="notebooks executed at once (default: cores)")
    parser.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)  # of --jobs
    args = parser.parse_args(argv)
    if args.worker:
        return _worker_main()
    if args.params and args.tower:
        print("make book: give PARAMS=... or TOWER=..., not both", file=sys.stderr)
        return 2
    for path, build in ((args.tower, build_for_tower), (args.params, build_for_parameters)):
        if path:
            return _build_other(build, path, args.jobs)
    try:
        if not args.execute_only:
            _vendor_assets().vendor(BOOK)  # fail early, before the notebooks run
        execute_notebooks(args.executed, timeout=args.timeout, jobs=args.jobs)
    except RuntimeError as error:  # NotebookFailed, or vendoring
        print(f"make book: {error}; nothing from this run was published", file=sys.stderr)
        return 1
    if args.execute_only:
        return 0
    try:
        index = build_site(BOOK, Path(args.html))
    except RuntimeError as error:
        print(f"make book: {error}; the previous site is unchanged", file=sys.stderr)
        return 1
    print(f"book built: {index.relative_to(ROOT) if index.is_relative_to(ROOT) else index}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
