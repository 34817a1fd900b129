# Jupyter Book 1 configuration. Notebooks are executed by papermill
# (scripts/build_book.py), never by the book build itself.
title: "The ball vibration absorber, reproduced and extended"
author: "The BVA book authors"
copyright: "2026"
only_build_toc_files: true
exclude_patterns: ["_build", "**.ipynb_checkpoints"]

execute:
  execute_notebooks: "off"

parse:
  myst_enable_extensions:
    - amsmath
    - dollarmath
    - colon_fence
    - deflist
    - html_admonition

bibtex_bibfiles:
  - references.bib

html:
  use_download_button: true
  use_repository_button: false
  home_page_in_navbar: true

launch_buttons:
  notebook_interface: classic
  binderhub_url: ""
  thebe: false

sphinx:
  local_extensions:
    book_assets: book/_ext
    api_stubs: book/_ext
  # The library reference (book/reference.md) is generated from the docstrings.
  extra_extensions:
    - sphinx.ext.autodoc
    - sphinx.ext.autosummary
    - sphinx.ext.napoleon
  config:
    # Library reference: one page per module, written by autosummary into the generated
    # (git-ignored) folder book/_api at each build; NumPy-style docstrings.
    autosummary_generate: true
    autosummary_ignore_module_all: false
    autodoc_default_options:
      members: true
    autodoc_member_order: bysource
    napoleon_google_docstring: false
    napoleon_numpy_docstring: true
    # Types in Parameters, Returns and Attributes are shown as written, not looked up:
    # they name NumPy arrays, shapes and SciPy objects that this offline build cannot link.
    napoleon_use_param: false
    napoleon_use_rtype: false
    napoleon_custom_sections: [["Attributes", "params_style"]]
    # Names outside the book, left unlinked (intersphinx needs a network). Regular
    # expressions, because YAML gives lists and nitpick_ignore compares tuples.
    nitpick_ignore_regex:
      - [py:class, 'numpy\.ndarray']
      - [py:func, 'scipy\.integrate\.solve_ivp']
      - [py:func, 'scipy\.linalg\.expm']
      - [py:func, 'dataclasses\.field']
      - [py:mod, 'concurrent\.futures']
    html_context:
      default_mode: light
    # The sidebar lists the chapters and the reference, not the reference's module pages
    # (the reference links each): 7 kB less on every page of the site. These theme options
    # replace the ones Jupyter Book derives from html: and launch_buttons: above, so they
    # repeat them.
    html_theme_options:
      home_page_in_toc: true
      use_download_button: true
      use_repository_button: false
      launch_buttons: {notebook_interface: classic, binderhub_url: "", thebe: false}
      max_navbar_depth: 1
    html_show_copyright: false
    numfig: true
    numfig_format:
      figure: "Figure %s"
      table: "Table %s"
    bibtex_reference_style: author_year
    nb_merge_streams: true
    nb_render_markdown_format: myst
    # etoc.toctree: the autosummary tables of the library reference are toctrees (of the
    # generated module pages), which sphinx-external-toc warns about in any page.
    suppress_warnings: ["mystnb.unknown_mime_type", "etoc.toctree"]
    # Offline: MathJax, RequireJS and the widget manager are served from the site
    # itself, vendored from npm by scripts/vendor_assets.py into book/_assets. The book's
    # own style sheet is book/_css/book.css (wide tables and equations scroll in their box).
    html_static_path: ["_assets", "_js", "_css"]
    html_css_files: ["book.css"]
    mathjax_path: "vendor/mathjax/tex-mml-chtml.js"
    nb_ipywidgets_js:
      "vendor/requirejs/require.js": {}
      "widgets-config.js": {}
      "vendor/npm/@jupyter-widgets/html-manager/dist/embed-amd.js": {}
    # An undefined TeX macro is an error (shown, and caught by the browser tests),
    # not silently printed in red.
    mathjax3_config:
      tex:
        packages: {"[-]": ["noundefined"]}
