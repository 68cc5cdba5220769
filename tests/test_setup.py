"""The set-up the README promises: CI runs exactly its test command, and the pins are complete."""
import re
import subprocess
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def readme_commands() -> list[str]:
    return re.findall(r"```\n(.*?)\n```", (ROOT / "README.md").read_text(), flags=re.S)


def test_ci_runs_exactly_the_readme_test_command():
    tests = [c for c in readme_commands() if "pytest" in c]
    assert len(tests) == 1
    ci = [line for line in (ROOT / ".ci" / "run").read_text().splitlines() if line and not line.startswith("#")]
    assert tests[0] in ci


def test_readme_pins_jupyter_book_one():
    pins = (ROOT / "environment.txt").read_text()
    assert "jupyter-book==1.0.4.post1" in pins.splitlines()


def test_ci_runs_the_browser_tests_even_when_the_unit_tests_fail():
    """Under `set -e` the brace group would stop at the first failing pytest."""
    ci = (ROOT / ".ci" / "run").read_text().splitlines()
    shell_options = [line.split("#")[0] for line in ci if line.startswith("set ")]
    (command,) = [c for c in readme_commands() if "pytest" in c]
    group = command[command.index("{"):]
    fake = 'python() { echo "ran $*" >> calls; [ "${*: -1}" = tests/test_jupyterlab.py ]; }'
    script = "\n".join(shell_options + [fake, group])
    with tempfile.TemporaryDirectory() as tmp:
        done = subprocess.run(["bash", "-c", script], cwd=tmp)
        calls = (Path(tmp) / "calls").read_text().splitlines()
    assert done.returncode != 0, "a failing unit-test part must fail the command"
    assert len(calls) == 2 and calls[1].endswith("tests/test_browser.py tests/test_prose.py tests/test_jupyterlab.py")


def test_the_book_does_not_read_an_environment_inside_the_clone(tmp_path):
    """A venv made in the clone (the README makes .venv) holds Markdown and notebooks: Sphinx must not find them.

    The book's sources are copied, fake pages are planted where environments live, and Sphinx's own file
    discovery runs on the copy with the configuration jupyter-book gives it.
    """
    import shutil

    from jupyter_book.config import get_final_config
    from sphinx.application import Sphinx
    from sphinx.util.docutils import docutils_namespace, patch_docutils

    copy = tmp_path / "clone"
    shutil.copytree(ROOT / "book", copy / "book", ignore=shutil.ignore_patterns("node_modules"))
    (copy / "book" / "vendor" / "node_modules").symlink_to(ROOT / "book" / "vendor" / "node_modules")
    for name in ("_config.yml", "_toc.yml"):
        shutil.copy(ROOT / name, copy / name)
    planted = [".venv/lib/python3.11/site-packages/jupyter_book/book_template/intro.md", ".venv/notebook.ipynb",
               "venv/share/page.md", "env/page.md", "tools/site-packages/pkg/README.md"]
    for name in planted:
        path = copy / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text("# planted\n" if name.endswith(".md") else '{"cells": [], "metadata": {}, "nbformat": 4, '
                        '"nbformat_minor": 5}\n')
    config, _ = get_final_config(user_yaml=copy / "_config.yml", cli_config={"latex_individualpages": False}, sourcedir=copy)
    with patch_docutils(copy), docutils_namespace():  # as jupyter-book's build_sphinx sets Sphinx up
        app = Sphinx(str(copy), None, str(tmp_path / "out"), str(tmp_path / "doctrees"), "html",
                     confoverrides=config, status=None, warning=None, freshenv=True)
        app.env.find_files(app.config, app.builder)
        found = set(app.env.found_docs)
    assert not [doc for doc in found if doc.split("/")[0] in (".venv", "venv", "env") or "site-packages" in doc]
    assert "book/05_cycles" in found and "book/index" in found
