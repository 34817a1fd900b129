"""Serve the parameter explorer (notebooks/10_explorer.ipynb) with Voila on localhost.

Usage::

    python scripts/explore.py [--port 8866]     # what `make explore` runs

The page uses the project's Voila template ``offline`` (notebooks/voila/templates),
which requests nothing outside the local server. Ctrl-C stops the server.
"""

import argparse
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
NOTEBOOK = ROOT / "notebooks" / "10_explorer.ipynb"
DEFAULT_PORT = 8866


def voila_command(port=DEFAULT_PORT):
    """The Voila command line and environment that serve the explorer on ``port``."""
    voila = Path(sys.executable).parent / "voila"
    command = [
        str(voila),
        str(NOTEBOOK),
        "--no-browser",
        f"--port={port}",
        "--Voila.ip=127.0.0.1",
        "--Voila.port_retries=0",
        "--template=offline",
    ]
    env = dict(os.environ)
    env["JUPYTER_PATH"] = os.pathsep.join(
        p for p in (str(ROOT / "notebooks"), os.environ.get("JUPYTER_PATH")) if p
    )
    return command, env


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--port", type=int, default=DEFAULT_PORT, help="local port")
    args = parser.parse_args(argv)
    if not 1 <= args.port <= 65535:
        parser.error(f"--port must be in 1..65535, got {args.port}")
    command, env = voila_command(args.port)
    print(f"The parameter explorer: open http://localhost:{args.port}/ (Ctrl-C stops it)")
    sys.stdout.flush()
    try:
        return subprocess.call(command, env=env, cwd=ROOT / "notebooks")
    except KeyboardInterrupt:
        return 0


if __name__ == "__main__":
    sys.exit(main())
