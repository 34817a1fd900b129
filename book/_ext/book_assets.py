"""Small Sphinx extension of the book: each page's scripts, once.

In this build, the inline scripts of sphinx-thebe (loaded by Jupyter Book even with
thebe off) and sphinx-togglebutton reach each page twice; thebe's declares
``const THEBE_JS_URL``, so the second copy raises a console error on every page.
Identical scripts (same file, same attributes) are kept once, whoever added them.
"""


def _script_key(script):
    attributes = getattr(script, "attributes", {})
    filename = getattr(script, "filename", str(script)) or ""  # None and "" both mean inline
    return (str(filename), tuple(sorted(attributes.items())))


def keep_scripts_once(app, pagename, templatename, context, doctree):
    scripts = context.get("script_files")
    if not scripts:
        return
    seen, unique = set(), []
    for script in scripts:
        key = _script_key(script)
        if key not in seen:
            seen.add(key)
            unique.append(script)
    context["script_files"] = unique


def setup(app):
    app.connect("html-page-context", keep_scripts_once, priority=900)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
