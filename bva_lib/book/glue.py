"""myst-nb's ``glue``, without the two seconds its module takes to import.

``myst_nb.glue`` lives in a module that imports ``nbformat`` for a type name, and
``nbformat`` imports ``jsonschema``, which compiles some forty grammars when it starts:
about two seconds in every notebook that glues a value. This function writes the same
display output (the value's MIME bundle, keys prefixed ``application/papermill.record/``
when it is not shown, and the ``scrapbook`` metadata myst-nb reads back); a test checks
that it is the output of ``myst_nb.glue`` for the same values.
"""

__all__ = ["glue", "GLUE_PREFIX"]

GLUE_PREFIX = "application/papermill.record/"
"""The MIME-type prefix of a value glued but not shown (myst-nb's ``GLUE_PREFIX``)."""


def glue(name, variable, display=True):
    """Glue a value into the notebook's output, for ``{glue}`` roles and directives.

    Parameters
    ----------
    name : str
        The key the book's pages paste it by.
    variable : object
        The value; what is stored is its display form (text, Markdown, an image).
    display : bool
        Show it in the notebook too.
    """
    from IPython.core.formatters import format_display_data
    from IPython.display import display as show

    bundle, metadata = format_display_data(variable)
    prefix = "" if display else GLUE_PREFIX
    metadata["scrapbook"] = dict(name=name, mime_prefix=prefix)
    show({prefix + k: v for k, v in bundle.items()}, raw=True, metadata=metadata)
