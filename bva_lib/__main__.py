"""Run the command-line tool ``bva`` as ``python -m bva_lib``."""

import sys

from .cli.commands import main

if __name__ == "__main__":
    sys.exit(main())
