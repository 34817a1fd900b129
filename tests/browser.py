"""Headless Chromium for the tests: a local HTTP server, a browser, and page checks.

The browser is Debian's Chromium (``/usr/bin/chromium``, installed by
``scripts/install_chromium.sh`` from ``make test``), driven by Playwright for
Python with ``executable_path`` set, so Playwright downloads no browser. Every
request to a host other than the local server is blocked and recorded.
"""

import contextlib
import functools
import http.server
import os
import re
import threading
from dataclasses import dataclass, field
from pathlib import Path

from conftest import load_script

CHROMIUM = os.environ.get("CHROMIUM", "/usr/bin/chromium")
CHROMIUM_ARGS = load_script("build_pdf").CHROMIUM_ARGS
"""The flags ``make pdf`` starts Chromium with (``scripts/build_pdf.py``): the same browser."""


class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, format, *args):  # noqa: A002 - the base class's name
        pass


@contextlib.contextmanager
def serve(folder):
    """Serve ``folder`` on 127.0.0.1 (a free port); yields the base URL."""
    handler = functools.partial(_QuietHandler, directory=str(folder))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        yield f"http://127.0.0.1:{server.server_address[1]}/"
    finally:
        server.shutdown()
        server.server_close()


@contextlib.contextmanager
def chromium():
    """A headless Debian Chromium under Playwright (a fresh profile each time)."""
    from playwright.sync_api import sync_playwright

    if not Path(CHROMIUM).exists():
        raise RuntimeError(
            f"{CHROMIUM} is missing: run scripts/install_chromium.sh (make test does)"
        )
    with sync_playwright() as playwright:
        browser = playwright.chromium.launch(
            executable_path=CHROMIUM, headless=True, args=CHROMIUM_ARGS
        )
        try:
            yield browser
        finally:
            browser.close()


@dataclass
class PageLog:
    """What the browser saw while a page loaded."""

    blocked: list = field(default_factory=list)  # requests outside the local server
    failed: list = field(default_factory=list)  # failed requests and HTTP errors
    console_errors: list = field(default_factory=list)


def open_page(browser, base_url, viewport=(1280, 900)):
    """A new page that only reaches ``base_url``; returns (page, log)."""
    context = browser.new_context(viewport={"width": viewport[0], "height": viewport[1]})
    log = PageLog()

    def route(route_):
        url = route_.request.url
        if url.startswith(base_url) or url.startswith(("data:", "blob:")):
            route_.continue_()
        else:
            log.blocked.append(url)
            route_.abort("blockedbyclient")

    context.route("**/*", route)
    page = context.new_page()
    page.on(
        "requestfailed",
        lambda request: (
            None
            if not request.url.startswith(base_url)
            else log.failed.append(f"{request.url}: {request.failure}")
        ),
    )
    page.on(
        "response",
        lambda response: (
            log.failed.append(f"{response.url}: HTTP {response.status}")
            if response.status >= 400
            else None
        ),
    )
    page.on(
        "console",
        lambda message: (
            log.console_errors.append(message.text) if message.type == "error" else None
        ),
    )
    page.on("pageerror", lambda error: log.console_errors.append(f"uncaught: {error}"))
    return page, log


# Evaluated in the page: the state of its math, images and widgets.
_INSPECT = """
async () => {
  if (window.MathJax && MathJax.startup && MathJax.startup.promise) {
    await MathJax.startup.promise;
  }
  const math = Array.from(document.querySelectorAll('span.math, div.math'));
  const unrendered = math.filter(m => !m.querySelector('mjx-container'))
                         .map(m => m.textContent.slice(0, 80));
  const mathErrors = Array.from(document.querySelectorAll('mjx-merror'))
                          .map(e => e.getAttribute('data-mjx-error') || e.textContent);
  const text = document.body.cloneNode(true);
  text.querySelectorAll('pre, code, script, style, mjx-container, textarea')
      .forEach(e => e.remove());
  const images = Array.from(document.images);
  const broken = images.filter(i => !(i.complete && i.naturalWidth > 0))
                       .map(i => i.getAttribute('src').slice(0, 120));
  const widgetState = document.querySelector(
      'script[type="application/vnd.jupyter.widget-state+json"]') !== null;
  return {
    mathjax: !!(window.MathJax && window.MathJax.version),
    math: math.length,
    unrendered: unrendered,
    mathErrors: mathErrors,
    text: text.textContent,
    images: images.length,
    broken: broken,
    widgetState: widgetState,
    widgets: document.querySelectorAll('.jupyter-widgets.widget-slider, .widget-slider').length,
    widgetErrors: (document.body.innerText.match(/Error (displaying|rendering) widget[^\\n]*/g)
                   || []),
    // what a reader must never see: raw stderr, tracebacks, progress bars
    rawOutputs: Array.from(document.querySelectorAll(
        '.output.stderr, .output.traceback, .output.error, .widget-progress, progress'))
        .map(e => e.className || e.tagName),
    allText: document.body.innerText,
    // figures: every plotted image (not a widget's) in a figure with a numbered caption
    unnumberedFigures: Array.from(document.querySelectorAll(
        '.cell_output img, figure img'))
        .filter(i => !i.closest('.jupyter-widgets, mjx-container'))
        .filter(i => {
          const figure = i.closest('figure');
          return !(figure && figure.querySelector('figcaption .caption-number'));
        })
        .map(i => (i.getAttribute('src') || i.tagName).slice(0, 80)),
    collapsedInputs: document.querySelectorAll('details.above-input:not([open])').length,
  };
}
"""

# Every saved widget view has been drawn next to its script tag by the widget manager.
_ALL_VIEWS_DRAWN = """
Array.from(document.querySelectorAll('script[type="application/vnd.jupyter.widget-view+json"]'))
     .every(s => s.parentElement.querySelector('.widget-subarea > .jupyter-widgets'))
"""

# A progress bar (tqdm's text form) or a traceback, anywhere in the page's text.
PROGRESS_BAR = re.compile(r"\d+%\|[^|\n]{0,80}\|\s*\d+/\d+")
TRACEBACK = re.compile(r"Traceback \(most recent call last\)|\b\w*Warning: ")

# Raw TeX left in the text a reader sees (code and rendered math removed first).
RAW_TEX = re.compile(r"\\\(|\\\)|\\\[|\\\]|\$\$|\\[A-Za-z]{2,}")


def inspect_page(page, log, url, screenshot=None, timeout_ms=60_000):
    """Load ``url`` and return the problems found (an empty list when all is well).

    Checks: no request outside the server, no failed request, no console error,
    every image loaded, every math element typeset by MathJax with no error and no
    raw TeX left in the text, saved widget states rendered, no stderr, traceback,
    warning or progress bar shown, and every plotted figure in a numbered caption.
    Takes a full-page screenshot to ``screenshot`` when given.
    """
    page.goto(url, wait_until="networkidle", timeout=timeout_ms)
    page.wait_for_function(
        "Array.from(document.images).every(i => i.complete)", timeout=timeout_ms
    )
    state = page.evaluate(_INSPECT)
    if state["widgetState"]:
        # the widget manager renders after load: wait until every saved view is drawn
        try:
            page.wait_for_function(_ALL_VIEWS_DRAWN, timeout=timeout_ms)
            page.wait_for_load_state("networkidle", timeout=timeout_ms)
            page.wait_for_function(
                "Array.from(document.images).every(i => i.complete)", timeout=timeout_ms
            )
        except Exception as error:  # a Playwright timeout
            log.console_errors.append(f"widgets did not render: {error}")
        state = page.evaluate(_INSPECT)
    if screenshot:
        Path(screenshot).parent.mkdir(parents=True, exist_ok=True)
        page.screenshot(path=str(screenshot), full_page=True)
    problems = [f"request outside the site: {u}" for u in log.blocked]
    problems += [f"failed request: {f}" for f in log.failed]
    problems += [f"console error: {e}" for e in log.console_errors]
    problems += [f"image not loaded: {src}" for src in state["broken"]]
    if state["math"] and not state["mathjax"]:
        problems.append(f"{state['math']} math elements but MathJax is not loaded")
    problems += [f"math not typeset: {t!r}" for t in state["unrendered"]]
    problems += [f"MathJax error: {e}" for e in state["mathErrors"]]
    problems += [f"raw TeX in the text: {m!r}" for m in set(RAW_TEX.findall(state["text"]))]
    if state["widgetState"] and not page.query_selector(".jupyter-widgets"):
        problems.append("saved widget state but no widget rendered")
    problems += [f"widget error: {e}" for e in state["widgetErrors"]]
    problems += [f"raw output shown ({kind})" for kind in state["rawOutputs"]]
    bars = PROGRESS_BAR.findall(state["allText"])
    problems += [f"progress bar in the text: {m!r}" for m in bars]
    problems += [
        f"traceback or warning in the text: {m!r}"
        for m in set(TRACEBACK.findall(state["allText"]))
    ]
    problems += [f"figure without a numbered caption: {f}" for f in state["unnumberedFigures"]]
    return problems, state
