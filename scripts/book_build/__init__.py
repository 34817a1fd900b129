"""The steps of the book's build (``scripts/build_book.py``), one module each.

``layout``
    Where the book's files are, and the settings every step shares.
``execute``
    Execute the notebooks into a folder, all or nothing, reusing those that are current.
``execute_one``
    Execute one notebook with papermill in this process; its fingerprint.
``workers``
    Execute notebooks at the same time on persistent worker processes.
``figures``
    Store a notebook's figures with a palette, in fewer bytes.
``glue``
    Read the values and the Markdown glued in an executed notebook.
``site``
    Build the HTML with jupyter-book, then prune and compact the site.
``pages``
    The results page and the introduction of a book for another system.
``variants``
    Build the whole book for another system (``PARAMS``) or tower (``TOWER``).

The build script imports the steps and re-exports the names other code uses.
"""
