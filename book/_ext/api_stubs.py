"""The library reference's stub pages (book/_api) are written afresh at each build.

``autosummary`` (book/reference.md) writes one page per module of ``bva_lib`` into the
generated folder ``_api`` when the builder starts. ``only_build_toc_files`` makes
sphinx-external-toc exclude every source file not in ``_toc.yml``, and it decides that
when the configuration is read, before autosummary runs: pages left by an earlier
build would be excluded, and the reference would fail. So the folder is emptied first;
this also drops the page of a module that no longer exists.
"""

import shutil
from pathlib import Path

STUBS = "_api"  # the :toctree: folder of the autosummary directives in reference.md


def remove_stubs(app, config):
    shutil.rmtree(Path(app.srcdir) / STUBS, ignore_errors=True)


def setup(app):
    app.connect("config-inited", remove_stubs, priority=100)  # sphinx-external-toc: 900
    return {"parallel_read_safe": True, "parallel_write_safe": True}
