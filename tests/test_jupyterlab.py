"""The chapters as a student runs them: JupyterLab (pinned in the README's test command) in headless Chromium.

A copy of ``book/`` is served by JupyterLab with the repository's ``.jupyter`` configuration.  The explorer
and chapter 2 (a chapter with a frame player) are opened, run with Run ▸ Run All Cells, and used: the
explorer's speed slider moved with the keyboard, the player advanced with its button and the arrow keys.
No cell may raise, the picture must change, no slider label may be cut off, and saving (as autosave does)
must leave the notebooks as the repository has them.
"""
import filecmp
import os
import shutil
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import pytest

from conftest import import_or_skip
from test_browser import CHROMIUM, FLAGS, VIEWPORT

playwright_api = import_or_skip("playwright.sync_api", "pip install -r environment.txt")
import_or_skip("jupyterlab", "pip install jupyterlab==4.4.10")

ROOT = Path(__file__).resolve().parents[1]
TOKEN = "wheelset-test"
RUN_TIMEOUT_S = 240


@pytest.fixture(scope="module")
def lab(tmp_path_factory):
    root = tmp_path_factory.mktemp("lab")
    shutil.copytree(ROOT / "book", root / "book", ignore=shutil.ignore_patterns("vendor", "_build", ".ipynb_checkpoints"))
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    env = dict(os.environ, WHEELSET_PROGRESS="1")
    server = subprocess.Popen(
        [sys.executable, "-m", "jupyterlab", "--no-browser", f"--port={port}", "--ip=127.0.0.1",
         f"--IdentityProvider.token={TOKEN}", f"--ServerApp.root_dir={root}", "--LabApp.expose_app_in_browser=True", "--allow-root",
         f"--config={ROOT / '.jupyter' / 'jupyter_server_config.py'}"],
        cwd=root, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    url = f"http://127.0.0.1:{port}"
    for _ in range(120):
        try:
            urllib.request.urlopen(f"{url}/api/status?token={TOKEN}", timeout=2)
            break
        except OSError:
            time.sleep(0.5)
    else:
        server.kill()
        pytest.fail("JupyterLab did not start")
    yield url, root
    server.terminate()
    server.wait(timeout=30)


@pytest.fixture(scope="module")
def browser():
    with playwright_api.sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=CHROMIUM, args=FLAGS)
        yield browser
        browser.close()


OUTPUT_TYPES = """() => {
  const cells = window.jupyterapp.shell.currentWidget.content.model.cells;
  const out = [];
  for (let i = 0; i < cells.length; i++) {
    const cell = cells.get(i);
    if (cell.type !== "code") continue;
    const outputs = cell.outputs;
    for (let k = 0; k < outputs.length; k++) {
      const o = outputs.get(k).toJSON();
      if (o.output_type === "error") out.push(o.ename + ": " + o.evalue);
    }
  }
  return out;
}"""


FINISHED = """() => {
  const panel = window.jupyterapp.shell.currentWidget;
  const kernel = panel.sessionContext.session && panel.sessionContext.session.kernel;
  const cells = panel.content.model.cells;
  for (let i = 0; i < cells.length; i++) {
    const cell = cells.get(i);
    if (cell.type === "code" && cell.executionCount === null) return false;
  }
  return kernel !== null && kernel.status === "idle";
}"""


def run_all(lab, browser, name):
    url, root = lab
    page = browser.new_page(viewport=VIEWPORT)
    # a workspace of its own, reset: otherwise JupyterLab restores the tabs of the previous test
    page.goto(f"{url}/lab/workspaces/{name}/tree/book/{name}.ipynb?token={TOKEN}&reset")
    page.wait_for_selector(".jp-Notebook .jp-Cell", timeout=60000)
    page.wait_for_function("() => { const p = window.jupyterapp && window.jupyterapp.shell.currentWidget;"
                           " return p && p.sessionContext && p.sessionContext.session &&"
                           " p.sessionContext.session.kernel && p.sessionContext.session.kernel.status === 'idle'; }",
                           timeout=60000)
    page.locator(".lm-MenuBar-itemLabel", has_text="Run").first.click()
    page.locator(".lm-Menu-itemLabel", has_text="Run All Cells").first.click()
    page.wait_for_function(FINISHED, timeout=RUN_TIMEOUT_S * 1000, polling=500)
    assert page.evaluate(OUTPUT_TYPES) == [], f"{name}: a cell raised"
    return page


def saved_unchanged(page, lab, name):
    url, root = lab
    page.evaluate("window.jupyterapp.commands.execute('docmanager:save')")
    page.wait_for_timeout(1500)
    return filecmp.cmp(root / "book" / f"{name}.ipynb", ROOT / "book" / f"{name}.ipynb", shallow=False)


def test_explorer_runs_and_its_controls_respond(lab, browser):
    page = run_all(lab, browser, "explorer")
    summary = page.locator(".widget-html-content").first
    summary.wait_for(timeout=30000)
    before = summary.text_content()
    labels = page.locator(".widget-label")
    assert labels.count() >= 3
    cut = labels.evaluate_all("els => els.filter(e => e.scrollWidth > e.clientWidth + 1).map(e => e.textContent)")
    assert cut == [], f"slider labels cut off: {cut}"
    speed = page.locator(".widget-slider", has=page.locator(".widget-label", has_text="speed")).locator(".noUi-handle")
    speed.focus()
    for _ in range(3):
        page.keyboard.press("ArrowRight")
    # three steps of 1 km/h from 120: the summary is recomputed at 123 km/h
    page.wait_for_function("() => document.querySelector('.widget-html-content').textContent.includes('at 123 km/h')",
                           timeout=30000)
    assert summary.text_content() != before
    assert saved_unchanged(page, lab, "explorer"), "saving wrote outputs into book/explorer.ipynb"
    page.close()


def test_chapter_player_shows_and_advances(lab, browser):
    page = run_all(lab, browser, "02_model")
    # JupyterLab renders only the cells in view: bring the player's cell there, as a student scrolls to it
    index = page.evaluate("""async () => {
      const notebook = window.jupyterapp.shell.currentWidget.content, cells = notebook.model.cells;
      for (let i = 0; i < cells.length; i++) {
        const cell = cells.get(i);
        if (cell.type === "code" && JSON.stringify(cell.outputs.toJSON()).includes("frame-player")) {
          notebook.activeCellIndex = i;
          await notebook.scrollToItem(i, "center");
          return i;
        }
      }
      return -1;
    }""")
    assert index >= 0, "no frame player in the outputs"
    player = page.locator(".frame-player").first
    player.wait_for(state="visible", timeout=10000)
    frame = player.locator("img").first
    assert frame.evaluate("img => img.complete && img.naturalWidth > 0"), "the player is empty after Run All"
    before = frame.get_attribute("src")
    player.locator("button[title=next]").click()
    assert frame.get_attribute("src") != before, "the first click on next did not advance the player"
    player.locator("input[type=range]").focus()
    page.keyboard.press("ArrowRight")
    assert player.locator("output").text_content().startswith("3 /"), "the arrow key did not move the player"
    assert saved_unchanged(page, lab, "02_model"), "saving wrote outputs into book/02_model.ipynb"
    page.close()
