"""Run the command-line tool ``bva`` as ``python -m bva_lib``."""

import sys

from .faces.cli import main

if __name__ == "__main__":
    sys.exit(main())
