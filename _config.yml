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
  config:
    html_context:
      default_mode: light
    html_show_copyright: false
    numfig: true
    numfig_format:
      figure: "Figure %s"
      table: "Table %s"
    bibtex_reference_style: author_year
    nb_merge_streams: true
    nb_render_markdown_format: myst
    suppress_warnings: ["mystnb.unknown_mime_type"]
