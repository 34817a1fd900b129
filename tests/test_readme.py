"""Every code block of the README runs as printed.

Python blocks run each in a fresh interpreter; the command lines of the shell blocks run
as they are (``bva`` and ``.venv/bin/papermill``), except ``make``, whose targets are
checked by ``make -n`` (a dry run): ``make book`` and ``make test`` are the suite's own
subject (the notebooks and the books for other structures are run by
``test_notebooks.py``, ``test_params_build.py`` and ``test_family_books.py``). YAML blocks
must be structures the book accepts. The shell blocks of CONTRIBUTING.md run the same way
(they hold ``make`` lines, dry-run).
"""

import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import ROOT

from bva_lib.design.structure import structure_from
from bva_lib.design.tower_file import tower_from
from bva_lib.system.inputs import check_keys

README = ROOT / "README.md"
CONTRIBUTING = ROOT / "CONTRIBUTING.md"
BIN = Path(sys.executable).parent
FENCE = re.compile(r"^```(\w*)\n(.*?)^```", re.MULTILINE | re.DOTALL)


def blocks(language, path=README):
    """The code blocks of ``path`` (the README) in ``language``, with their line numbers."""
    text = path.read_text(encoding="utf-8")
    prefix = "" if path == README else f"{path.stem}-"
    found = []
    for match in FENCE.finditer(text):
        if match.group(1) == language:
            line = text.count("\n", 0, match.start()) + 1
            found.append(pytest.param(match.group(2), id=f"{prefix}line{line}"))
    return found


def command_lines(block):
    """The commands of a shell block: continuation lines joined, comments left out."""
    joined = block.replace("\\\n", " ")
    return [shlex.split(line, comments=True) for line in joined.splitlines() if line.strip()]


def run(argv, timeout=600):
    environment = os.environ | {"PATH": f"{BIN}{os.pathsep}{os.environ['PATH']}"}
    return subprocess.run(
        argv,
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=timeout,
        env=environment,
        check=False,
    )


def test_the_readme_has_blocks_of_each_kind():
    assert len(blocks("python")) >= 4 and len(blocks("bash")) >= 4 and blocks("yaml")
    assert blocks("bash", CONTRIBUTING)


@pytest.mark.slow
@pytest.mark.parametrize("block", blocks("python"))
def test_python_block_runs_as_printed(block):
    result = run([sys.executable, "-c", block])
    assert result.returncode == 0, result.stderr[-3000:]


@pytest.mark.slow
@pytest.mark.parametrize("block", blocks("bash") + blocks("bash", CONTRIBUTING))
def test_shell_block_runs_as_printed(block):
    commands = [argv for argv in command_lines(block) if argv]
    assert commands
    for argv in commands:
        if argv[0] == "make":
            result = run(["make", "-n", *argv[1:]])
        elif argv[0] == "bva" or argv[0].startswith(".venv/bin/"):
            program = BIN / Path(argv[0]).name
            result = run([str(program), *argv[1:]])
        else:
            pytest.fail(f"the README runs {argv[0]!r}, which this test does not know")
        assert result.returncode == 0, f"{shlex.join(argv)}: {result.stderr[-3000:]}"


@pytest.mark.parametrize("block", blocks("yaml"))
def test_yaml_block_is_a_structure_or_a_tower_the_book_accepts(block):
    import yaml

    data = yaml.safe_load(block)
    if "tower" in data:  # a tower file
        assert tower_from(data, "README").mode.frequency_hz > 0
        return
    structure = structure_from(check_keys(data))
    assert structure.origin == "tuned" and structure.params.rbar > 0
