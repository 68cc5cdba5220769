"""Sphinx extension: pages that load cleanly offline. MathJax is served from the build itself, each script is
loaded once, and the theme starts in a valid colour mode.

MathJax comes from the npm registry (``book/vendor/package.json``, installed
with ``npm ci --prefix book/vendor``) and is copied to ``<html>/vendor/mathjax``,
outside ``_static/``, where Jupyter Book would add every .js file to every page.
"""
from __future__ import annotations

import shutil
from pathlib import Path

from sphinx.errors import ExtensionError

MATHJAX = Path(__file__).resolve().parents[1] / "vendor" / "node_modules" / "mathjax" / "es5"


def copy_mathjax(app, exception):
    if exception is not None or app.builder.format != "html":
        return
    target = Path(app.outdir) / "vendor" / "mathjax"
    shutil.copytree(MATHJAX, target, dirs_exist_ok=True)


def check_mathjax(app):
    if not (MATHJAX / "tex-chtml.js").is_file():
        raise ExtensionError(f"MathJax is not vendored ({MATHJAX} missing): run `npm ci --prefix book/vendor` first")


def unique_scripts(app, pagename, templatename, context, doctree):
    """Drop repeated scripts: sphinx-thebe adds its inline ``const THEBE_JS_URL`` each time the environment is
    read, and a second copy is a console error on every page."""
    seen, unique = set(), []
    for script in context.get("script_files", []):
        # The two copies of an inline script differ in how they spell "no file" (None or ""), so the key does not.
        key = (getattr(script, "filename", script) or "", tuple(sorted(getattr(script, "attributes", {}).items())))
        if key not in seen:
            seen.add(key)
            unique.append(script)
    if "script_files" in context:
        context["script_files"] = unique


LIGHT_MODE_BY_DEFAULT = 'if (!document.documentElement.dataset.mode) { document.documentElement.dataset.mode = "light"; }'
"""The theme reads its colour mode from the browser's storage, empty on a first visit, and logs an error for the
empty value (sphinx-book-theme has no option for a default): this runs before the theme's own script."""


def setup(app):
    app.add_js_file(None, body=LIGHT_MODE_BY_DEFAULT)
    app.connect("builder-inited", check_mathjax)
    app.connect("html-page-context", unique_scripts)
    app.connect("build-finished", copy_mathjax)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
