"""The explorer served by Voila (what `make explore` runs), driven in headless Chromium.

A slider is dragged with the mouse; the figures and the printed numbers must
change, and the numbers must be those of the new system. Requests outside the
local server are blocked and must not happen.
"""

import dataclasses
import re
import socket
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest
from browser import chromium, open_page

import bva_lib

ROOT = Path(__file__).resolve().parent.parent
READY_TIMEOUT_MS = 180_000


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def explorer_url(tmp_path_factory, explore_script):
    port = _free_port()
    command, env = explore_script.voila_command(port)
    log = tmp_path_factory.mktemp("voila") / "voila.log"
    with open(log, "w") as out:
        server = subprocess.Popen(
            command, env=env, cwd=ROOT / "notebooks", stdout=out, stderr=subprocess.STDOUT
        )
    url = f"http://127.0.0.1:{port}/"
    try:
        # wait for the port to listen (a GET of the page would start a kernel of its own)
        deadline = time.monotonic() + 60
        while True:
            try:
                socket.create_connection(("127.0.0.1", port), timeout=2).close()
                break
            except OSError:
                if server.poll() is not None or time.monotonic() > deadline:
                    raise RuntimeError(f"Voila did not start:\n{log.read_text()}") from None
                time.sleep(0.5)
        yield url
    finally:
        server.terminate()
        try:
            server.wait(timeout=20)
        except subprocess.TimeoutExpired:
            server.kill()


def _numbers(page):
    """The explorer's table of numbers: {quantity: first number in its value}."""
    rows = page.eval_on_selector_all(
        ".bva-explorer-numbers tr",
        "rows => rows.map(r => Array.from(r.cells).map(c => c.innerText))",
    )
    numbers = {name: re.search(r"[-+]?\d+\.\d+", value) for name, value in rows}
    return {name: float(found.group()) for name, found in numbers.items() if found}


def _images(page):
    return page.eval_on_selector_all("img.widget-image", "els => els.map(e => e.src)")


def test_dragging_a_slider_updates_plots_and_numbers(explorer_url):
    with chromium() as browser:
        page, log = open_page(browser, explorer_url)
        page.goto(explorer_url, wait_until="domcontentloaded", timeout=READY_TIMEOUT_MS)
        page.wait_for_function(
            "document.querySelectorAll('.widget-slider').length >= 6"
            " && document.body.innerText.includes('computed in')",
            timeout=READY_TIMEOUT_MS,
        )
        before, images_before = _numbers(page), _images(page)
        assert before["largest linear amplitude"] == pytest.approx(1.0299, abs=5e-4)
        assert len(images_before) == 2

        # drag the handle of the rbar slider (the fifth) to the right
        slider = page.query_selector_all(".widget-slider")[4]
        assert "R − r" in slider.inner_text()
        handle = slider.query_selector(".noUi-handle").bounding_box()
        x, y = handle["x"] + handle["width"] / 2, handle["y"] + handle["height"] / 2
        page.mouse.move(x, y)
        page.mouse.down()
        page.mouse.move(x + 30, y, steps=5)
        page.mouse.up()

        table = "document.querySelector('.bva-explorer-numbers').innerText"
        page.wait_for_function(
            f"!{table}.includes('{before['largest linear amplitude']:#.4g} m')"
            f" && !{table}.includes('{before['largest nonlinear amplitude']:#.4g} m')",
            timeout=READY_TIMEOUT_MS,
        )
        page.wait_for_function(
            "Array.from(document.querySelectorAll('img.widget-image')).map(e => e.src).join()"
            f" !== {','.join(images_before)!r}",
            timeout=READY_TIMEOUT_MS,
        )
        after = _numbers(page)
        rbar = float(slider.query_selector(".widget-readout").inner_text())
        page.screenshot(path=str(ROOT / "_build" / "screenshots" / "explorer-voila.png"))
        page.context.close()

    assert rbar > bva_lib.PAPER.rbar
    # the new system's values by a second route: the largest value on a dense grid, and
    # the ball's frequency from its formula (the readout rounds rbar to 3 decimals)
    moved = dataclasses.replace(bva_lib.PAPER, rbar=rbar)
    omega = np.linspace(0.5, 2.5, 200_001)
    expected = float(np.max(bva_lib.linear_amplitude(moved, omega)))
    assert after["largest linear amplitude"] == pytest.approx(expected, rel=2e-3)
    assert after["ball frequency √(g/(1.4 R̄))"] == pytest.approx(
        np.sqrt(9.81 / (1.4 * rbar)), rel=1e-3
    )
    assert after["largest nonlinear amplitude"] != before["largest nonlinear amplitude"]
    assert after["without absorber"] == before["without absorber"]
    assert not log.blocked, log.blocked
    assert not log.failed, log.failed
    assert not log.console_errors, log.console_errors
