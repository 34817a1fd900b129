"""The command-line tool ``bva``: tune, simulate, sweep and size a ball absorber.

- :mod:`~bva_lib.cli.options`: the parser, the structure the options describe, their limits;
- :mod:`~bva_lib.cli.output`: tables with units, quantities and JSON;
- :mod:`~bva_lib.cli.commands`: the subcommands and :func:`~bva_lib.cli.commands.main`.
"""

from .commands import main as main
from .options import build_parser as build_parser
from .output import format_table as format_table
