"""``bva`` as a process: the first run speaks at once, and Ctrl-C ends a run with one line."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from conftest import ROOT

BVA = Path(sys.executable).parent / "bva"


@pytest.mark.slow
def test_a_first_run_says_at_once_that_it_compiles_and_ctrl_c_ends_it(tmp_path):
    # an empty compiled cache, as after `pip install` without the Makefile
    environment = os.environ | {"NUMBA_CACHE_DIR": str(tmp_path / "numba")}
    started = time.monotonic()
    process = subprocess.Popen(
        [str(BVA), "simulate", "--omega", "1.3", "--steady"],
        cwd=ROOT,
        env=environment,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        first = process.stderr.readline()
        spoke_after = time.monotonic() - started
        compiled = sorted(path.name for path in (tmp_path / "numba").rglob("*.nbi"))
        process.send_signal(signal.SIGINT)
        out, rest = process.communicate(timeout=60)
    finally:
        process.kill()
    assert "compiling" in first and "once" in first and "minute" in first, (first, rest)
    # at once: before the first kernel was compiled into the cache (a limit of a few
    # seconds would measure the machine's load, with the books executing beside it)
    assert not compiled, (first, spoke_after, compiled)
    assert spoke_after < 60.0, (first, spoke_after)
    assert process.returncode == 130 and out == "", (process.returncode, out, rest)
    assert rest.strip().splitlines() == ["bva: error: interrupted"], rest


@pytest.mark.slow
def test_a_warm_cache_says_nothing_on_stderr():
    result = subprocess.run(
        [str(BVA), "simulate", "--omega", "1.3", "--steady", "--json"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert result.returncode == 0 and result.stderr == ""
