"""The whole book as one PDF: ``make pdf`` writes ``_build/pdf/book.pdf``.

The route is the headless browser the tests already use: Jupyter Book builds the book as
one HTML page (Sphinx's ``singlehtml`` builder, with the same configuration, the vendored
MathJax and no network), Debian's Chromium opens it from a local server, waits until
MathJax has typeset every equation, and prints it to A4 with page numbers. The chapters
are the executed notebooks of ``book/executed`` (executed first when missing, as ``make
book`` does). No LaTeX is needed.
"""

import argparse
import functools
import http.server
import re
import shutil
import subprocess
import sys
import tempfile
import threading
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "scripts"))

import build_book  # noqa: E402 (the book's own build script, beside this one)

PDF = ROOT / "_build" / "pdf" / "book.pdf"
CHROMIUM = "/usr/bin/chromium"
CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]
FOOTER = (
    '<div style="font-size:8px;width:100%;text-align:center;color:#555">'
    '<span class="title"></span> — page <span class="pageNumber"></span> of '
    '<span class="totalPages"></span></div>'
)
PRINT_CSS = """
.bd-header, .bd-sidebar-secondary, .header-article, .prev-next-area, .bd-footer,
.bd-footer-article, .toggle-details__summary, .cell_input, details.hide, .headerlink,
.bd-sidebar-primary .sidebar-primary-items__end, .navbar-brand img, .search-button-field
{ display: none !important; }
.bd-sidebar-primary { display: block !important; width: 100% !important; max-width: 100%
!important; position: static !important; height: auto !important; overflow: visible
!important; break-after: page; border: none !important; }
.bd-page-width, .bd-main .bd-content .bd-article-container { max-width: 100% !important; }
.bd-container__inner { display: block !important; }
section > h1 { break-before: page; }
figure, img, tr { break-inside: avoid; }
.pst-scrollable-table-container, .table-wrapper { overflow: visible !important; }
table { font-size: 75% !important; width: 100% !important; }
pre { white-space: pre-wrap !important; word-break: break-word; }
"""


def single_page(source_dir, out_dir):
    """Build the book as one HTML page in ``out_dir``; returns the page."""
    build_book._vendor_assets().vendor(source_dir)
    toc = Path(source_dir).resolve() / "_toc.yml"
    command = [
        str(Path(sys.executable).parent / "jupyter-book"),
        "build",
        str(source_dir),
        "--builder",
        "singlehtml",
        "--config",
        str(build_book.CONFIG),
        "--toc",
        str(toc),
        "--path-output",
        str(out_dir),
    ]
    result = subprocess.run(command, cwd=ROOT, capture_output=True, text=True, check=False)
    if result.returncode != 0:
        sys.stderr.write(result.stdout[-20000:] + result.stderr[-20000:])
        raise RuntimeError("the single-page build of the book failed")
    return Path(out_dir) / "_build" / "singlehtml" / "intro.html"


class _Quiet(http.server.SimpleHTTPRequestHandler):
    def log_message(self, format, *args):  # noqa: A002 - the base class's name
        pass


def _serve(folder):
    handler = functools.partial(_Quiet, directory=str(folder))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    return server


def print_pdf(page, pdf):
    """Print the single HTML ``page`` to ``pdf`` with Chromium, once MathJax is done."""
    from playwright.sync_api import sync_playwright

    if not Path(CHROMIUM).exists():
        raise RuntimeError(f"{CHROMIUM} is missing: run scripts/install_chromium.sh")
    server = _serve(page.parent)
    try:
        url = f"http://127.0.0.1:{server.server_address[1]}/{page.name}"
        with sync_playwright() as playwright:
            browser = playwright.chromium.launch(
                executable_path=CHROMIUM, headless=True, args=CHROMIUM_ARGS
            )
            try:
                view = browser.new_page()
                view.route(re.compile(r"^(?!http://127\.0\.0\.1)"), lambda route: route.abort())
                view.goto(url, wait_until="load", timeout=600_000)
                view.wait_for_function(
                    "window.MathJax && MathJax.startup && MathJax.startup.promise"
                    " && MathJax.startup.promise.then(() => true)",
                    timeout=600_000,
                )
                view.add_style_tag(content=PRINT_CSS)
                view.emulate_media(media="print")
                pdf.parent.mkdir(parents=True, exist_ok=True)
                view.pdf(
                    path=str(pdf),
                    format="A4",
                    print_background=True,
                    display_header_footer=True,
                    header_template="<span></span>",
                    footer_template=FOOTER,
                    margin={"top": "15mm", "bottom": "18mm", "left": "14mm", "right": "14mm"},
                )
            finally:
                browser.close()
    finally:
        server.shutdown()
        server.server_close()
    return pdf


def page_count(pdf):
    """The number of pages of a PDF (its page objects)."""
    return len(re.findall(rb"/Type\s*/Page[^s]", Path(pdf).read_bytes()))


def build_pdf(executed=None, pdf=PDF):
    """The whole book as a PDF from the executed notebooks in ``executed``.

    Parameters
    ----------
    executed : path, optional
        Executed notebooks (default ``book/executed``, executed first when missing).
    pdf : path
        Where the PDF goes.

    Returns
    -------
    Path
    """
    executed = Path(executed) if executed else build_book.BOOK / "executed"
    if not executed.is_dir() or not any(executed.glob("*.ipynb")):
        build_book.execute_notebooks(executed)
    staging = Path(tempfile.mkdtemp(prefix=".pdf-", dir=ROOT / "_build"))
    try:
        source = staging / "book"
        shutil.copytree(build_book.BOOK, source, ignore=shutil.ignore_patterns("executed", ".*"))
        shutil.copytree(executed, source / "executed")
        return print_pdf(single_page(source, staging / "out"), Path(pdf))
    finally:
        shutil.rmtree(staging, ignore_errors=True)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--executed", help="executed notebooks (default book/executed)")
    parser.add_argument("--pdf", default=str(PDF), help="the PDF to write")
    args = parser.parse_args(argv)
    try:
        pdf = build_pdf(args.executed, Path(args.pdf))
    except (RuntimeError, OSError) as error:
        print(f"make pdf: {error}", file=sys.stderr)
        return 1
    print(f"book as a PDF: {pdf} ({page_count(pdf)} pages)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
