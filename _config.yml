title: "wheelset: bifurcations of a rolling wheelset"
author: the wheelset developers
copyright: "2026"
only_build_toc_files: true
# Environments made inside the clone (.venv, venv, env; any site-packages) hold Markdown and notebooks of their own:
# only_build_toc_files skips hidden folders when it excludes, so they are excluded here by name.
exclude_patterns: [_build, "**.ipynb_checkpoints", README.md, tests, benchmarks, ".*", "**/.*", venv, env,
                   "**/site-packages", "book/vendor", "book/_ext", "book/_static"]

execute:
  execute_notebooks: force
  timeout: 900
  allow_errors: false
  stderr_output: show

parse:
  myst_enable_extensions: [dollarmath, amsmath]

bibtex_bibfiles: [book/references.bib]

sphinx:
  extra_extensions: [sphinx.ext.autodoc, sphinx_exercise]
  local_extensions:
    offline_assets: book/_ext
  config:
    # Relative to _static/: resolves to <html>/vendor/mathjax (see book/_ext/offline_assets.py).
    mathjax_path: ../vendor/mathjax/tex-chtml.js
    # Widgets are live only in Jupyter; the HTML uses precomputed frames, so load no widget manager.
    nb_ipywidgets_js: {}
    nb_execution_raise_on_error: true
    nb_execution_show_tb: true
    html_show_copyright: false
    html_static_path: [book/_static]
    html_css_files: [wheelset.css]
    suppress_warnings: ["mystnb.unknown_mime_type"]
    # The API reference (book/api.md): members in the order of the source, signatures without type hints
    # (the docstrings say the types and units).
    autodoc_member_order: bysource
    autodoc_typehints: none

html:
  use_repository_button: false
  home_page_in_navbar: true
