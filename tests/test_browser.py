"""The rendered book, opened offline in headless Chromium (Debian's /usr/bin/chromium), as a reader meets it.

The book is built as the README builds it, into a temporary folder, unless
``_build/html`` is newer than every source it was built from (then that build
is checked; ``conftest.built_book``).  The README runs this module on its own, after the parallel
suite, so that the build's notebook kernels do not compete with nbval's.
Every request that is not to a local file is aborted and recorded; a page
fails if it asks the network for anything, logs a console error, shows raw
Markdown (pipe tables, ``$…$``), has a table or output wider than its column
at 1300 px, or an image that does not decode.
"""
import re
import shutil
from pathlib import Path

import pytest
import yaml
from playwright.sync_api import sync_playwright

ROOT = Path(__file__).resolve().parents[1]
CHROMIUM = "/usr/bin/chromium"
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync"]
VIEWPORT = {"width": 1300, "height": 900}
TOC = yaml.safe_load((ROOT / "_toc.yml").read_text())
PAGES = [TOC["root"]] + [entry["file"] for part in TOC["parts"] for entry in part["chapters"]]
SLIDERS = ["book/02_model", "book/03_hopf", "book/04_conicity", "book/05_cycles", "book/05b_codim2"]
EXERCISES = ["book/toy_model", "book/02_model", "book/03_hopf", "book/04_conicity", "book/05_cycles", "book/05b_codim2",
             "book/your_own_model", "book/beyond_the_paper"]
@pytest.fixture(scope="module")
def html(built_book):
    return built_book / "html"


@pytest.fixture(scope="module")
def browser():
    assert shutil.which(CHROMIUM) or Path(CHROMIUM).exists(), "install Debian's chromium (see README)"
    with sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=CHROMIUM, args=FLAGS)
        yield browser
        browser.close()


class Offline:
    """A page opened from disk with the network cut off, recording what it asked for and what it logged."""

    def __init__(self, browser, page_file: Path):
        self.context = browser.new_context(offline=True, viewport=VIEWPORT)
        self.page = self.context.new_page()
        self.external, self.errors = [], []
        self.page.on("console", lambda message: message.type == "error" and self.errors.append(message.text))
        self.page.on("pageerror", lambda error: self.errors.append(str(error)))
        self.page.route("**/*", self._route)
        self.page.goto(page_file.as_uri())
        self.page.wait_for_load_state("load")

    def _route(self, route):
        if route.request.url.startswith("file://"):
            route.continue_()
        else:
            self.external.append(route.request.url)
            route.abort()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.context.close()


WIDER_THAN_COLUMN = """() => {
  const column = document.querySelector("article.bd-article") || document.querySelector("main");
  const limit = column.getBoundingClientRect().right + 1;
  const wide = [];
  for (const el of document.querySelectorAll("article table, article div.cell_output, article img, article pre")) {
    const box = el.getBoundingClientRect();
    const scrolls = el.scrollWidth > el.clientWidth + 1 && getComputedStyle(el).overflowX !== "visible";
    if (box.right > limit || scrolls) wide.push(el.tagName + "." + el.className + " " + Math.round(box.width) + " px");
  }
  // A display equation overflows its container without a scroll bar: measure what MathJax drew.
  for (const el of document.querySelectorAll('article mjx-container[display="true"]')) {
    const drawn = el.firstElementChild.getBoundingClientRect();
    if (drawn.right > Math.min(limit, el.getBoundingClientRect().right + 1))
      wide.push("display equation " + Math.round(drawn.width) + " px: " + el.textContent.slice(0, 40));
  }
  return wide;
}"""

RAW_MARKDOWN = """() => {
  const text = [];
  const walker = document.createTreeWalker(document.querySelector("article"), NodeFilter.SHOW_TEXT);
  while (walker.nextNode()) {
    const node = walker.currentNode, parent = node.parentElement;
    if (parent.closest("pre, code, mjx-container, script, style, .math")) continue;
    text.push(node.textContent);
  }
  return text.join("\\n");
}"""


@pytest.mark.parametrize("page_name", PAGES)
def test_page_reads_well_offline(browser, html, page_name):
    with Offline(browser, html / f"{page_name}.html") as view:
        page = view.page
        if page.locator("div.math, span.math").count():
            page.wait_for_selector("mjx-container", state="attached", timeout=20000)
            page.wait_for_timeout(500)
            assert page.locator("mjx-container").count() >= page.locator("div.math").count()
            assert page.locator("mjx-merror").count() == 0
        images = page.locator("article img")
        for k in range(images.count()):
            decoded = images.nth(k).evaluate("img => img.complete && img.naturalWidth > 0")
            assert decoded, f"{page_name}: image {images.nth(k).get_attribute('src')[:80]} did not decode"
        text = page.evaluate(RAW_MARKDOWN)
        assert "|---" not in text and "| ---" not in text, f"{page_name}: a Markdown table shows as raw text"
        raw_maths = [line for line in text.splitlines() if line.count("$") >= 2]
        assert raw_maths == [], f"{page_name}: raw $…$ in the text: {raw_maths[:3]}"
        assert page.evaluate(WIDER_THAN_COLUMN) == [], f"{page_name}: wider than its column at 1300 px"
        assert view.external == [], f"{page_name} asked the network for {view.external}"
        assert view.errors == [], f"{page_name} logged console errors: {view.errors}"


@pytest.mark.parametrize("page_name", SLIDERS)
def test_slider_changes_the_figure(browser, html, page_name):
    """The first frame shows without a click; the arrow keys, the slider and the next button move it."""
    with Offline(browser, html / f"{page_name}.html") as view:
        player = view.page.locator("div.frame-player").first
        slider = player.locator("input[type=range]").first
        frame = player.locator("img").first
        assert frame.evaluate("img => img.complete && img.naturalWidth > 0"), f"{page_name}: no first frame"
        before = frame.get_attribute("src")
        slider.focus()
        view.page.keyboard.press("ArrowRight")
        assert frame.get_attribute("src") != before, f"the arrow key on {page_name}'s slider did not move it"
        player.locator("button[title=next]").click()
        assert player.locator("output").text_content().startswith("3 /"), f"{page_name}: next did not advance"
        slider.evaluate("s => { s.value = s.max; s.dispatchEvent(new Event('input')); }")
        assert frame.get_attribute("src") != before, f"moving the slider in {page_name} did not change the figure"


@pytest.mark.parametrize("page_name", EXERCISES)
def test_exercises_render_with_their_solutions_hidden_until_opened(browser, html, page_name):
    with Offline(browser, html / f"{page_name}.html") as view:
        exercises, solutions = view.page.locator("div.exercise"), view.page.locator("div.solution")
        assert exercises.count() >= 3 and solutions.count() >= 3, f"{page_name}: fewer than three exercises"
        for k in range(solutions.count()):
            body = solutions.nth(k).locator(":scope > section").first
            assert not body.is_visible(), f"{page_name}: solution {k + 1} is shown before it is opened"
        first = solutions.first
        first.locator("button.toggle-button").first.click()
        first.locator(":scope > section").first.wait_for(state="visible", timeout=3000)


def test_every_glossary_and_citation_link_resolves(html):
    """Each link into the glossary or the bibliography names an anchor that page has."""
    anchors = {name: set(re.findall(r'id="([^"]+)"', (html / "book" / f"{name}.html").read_text()))
               for name in ("glossary", "bibliography")}
    seen = {"glossary": 0, "bibliography": 0}
    for page in (html / "book").glob("*.html"):
        for name, anchor in re.findall(r'href="(glossary|bibliography)\.html#([^"]+)"', page.read_text()):
            assert anchor in anchors[name], f"{page.name} links to {name}#{anchor}, which does not exist"
            seen[name] += 1
    assert seen["glossary"] > 100 and seen["bibliography"] >= 5, seen


def test_reproduction_report_lists_every_number(browser, html):
    from wheelset.reproduction import registry

    with Offline(browser, html / "book" / "reproduction_report.html") as view:
        rows = view.page.locator("table.report tbody tr")
        assert rows.count() == len(registry.load())
        links = view.page.locator("table.report a")
        for k in range(links.count()):
            target = links.nth(k).get_attribute("href")
            page_file, _, label = target.partition("#")
            assert (html / "book" / page_file).exists(), target
            assert label and f'id="{label}"' in (html / "book" / page_file).read_text(), target

