"""Build a book's HTML with jupyter-book, then prune and compact the site.

:func:`build_site` vendors the book's JavaScript into its source, runs ``jupyter-book
build`` (warnings as errors) into a staging folder, and moves the site into place only
when the build succeeded. Before that it removes what the theme copies into a site but no
page needs (:func:`_prune_site`) and the indentation the theme's templates leave in every
page (:func:`compact_html`).
"""

import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

from .layout import CONFIG, ROOT, _vendor_assets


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
_VERBATIM = re.compile(
    r"(<pre\b.*?</pre>|<textarea\b.*?</textarea>|<script\b.*?</script>"
    r"|<style\b.*?</style>)",
    re.S,
)


def compact_html(text):
    """A page without the indentation the theme's templates leave: every run of
    whitespace that holds a line break becomes one line break, outside preformatted
    text, scripts, styles and form fields (where a browser shows the same page: HTML
    collapses such runs anyway). About 3 % of the site's pages."""
    parts = _VERBATIM.split(text)
    return "".join(
        part if k % 2 else re.sub(r"[ \t]*\n\s*", "\n", part) for k, part in enumerate(parts)
    )
