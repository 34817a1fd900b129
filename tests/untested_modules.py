"""The library's modules without a test file named after them, one a line.

``bva_lib/<package>/<module>.py`` is tested in ``tests/test_<module>.py``; the command line's
modules, in ``tests/test_cli_<module>.py``. Run ``.venv/bin/python tests/untested_modules.py``;
the last line gives the share of modules that have their file.
"""

from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def test_file(module):
    """The test file named after ``module`` (a path under ``bva_lib``)."""
    prefix = "cli_" if module.parent.name == "cli" else ""
    return ROOT / "tests" / f"test_{prefix}{module.stem}.py"


def modules():
    """Every module of the library but the packages' ``__init__`` and ``__main__``."""
    return sorted(
        path.relative_to(ROOT)
        for path in (ROOT / "bva_lib").rglob("*.py")
        if path.name not in ("__init__.py", "__main__.py")
    )


def main():
    every = modules()
    missing = [module for module in every if not test_file(ROOT / module).is_file()]
    for module in missing:
        print(f"{module}  ->  {test_file(ROOT / module).relative_to(ROOT)}")
    have = len(every) - len(missing)
    print(f"{have} of {len(every)} modules have a test file ({100 * have / len(every):.0f} %)")


if __name__ == "__main__":
    main()
