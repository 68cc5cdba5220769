"""How long each page of the book takes to execute, as a student (or the build) runs it.

Not a test: run ``python benchmarks/notebooks.py``.  Each notebook runs in a fresh kernel, one after another
(nothing else should run meanwhile), with the compiled-code cache already filled (one untimed pass over the
book fills it first unless ``--cache-filled`` is given) and no cache of results.  The times are written to
``benchmarks/notebooks.json`` beside the targets of the book's time budget: 60 s for each teaching chapter,
120 s for each page around the paper, 8 minutes for the whole book (2 cores).
"""
from __future__ import annotations

import json
import platform
import sys
import time
from pathlib import Path

import nbformat
import yaml
from nbclient import NotebookClient

ROOT = Path(__file__).resolve().parents[1]
TEACHING_S, APPENDIX_S, BOOK_S = 60.0, 120.0, 480.0
"""The budgets (issue #17): a teaching chapter, a page around the paper, the whole book."""


def pages() -> list[tuple[str, str]]:
    """(notebook, part caption) for every executed page of the table of contents, in its order."""
    toc = yaml.safe_load((ROOT / "_toc.yml").read_text())
    found = []
    for part in toc["parts"]:
        for entry in part["chapters"]:
            path = ROOT / f"{entry['file']}.ipynb"
            if path.exists():
                found.append((entry["file"], part["caption"]))
    return found


def run(notebook: str) -> float:
    nb = nbformat.read(ROOT / f"{notebook}.ipynb", as_version=4)
    client = NotebookClient(nb, timeout=1800, kernel_name="python3", resources={"metadata": {"path": str(ROOT / "book")}},
                            skip_cells_with_tag="skip-execution")
    start = time.perf_counter()
    client.execute()
    return time.perf_counter() - start


def main() -> None:
    listed = pages()
    if "--cache-filled" not in sys.argv:
        for notebook, _ in listed:
            run(notebook)
    rows = []
    for notebook, part in listed:
        seconds = run(notebook)
        budget = TEACHING_S if part.startswith("The paper") else APPENDIX_S
        rows.append({"page": notebook, "part": part, "seconds": round(seconds, 1), "budget_s": budget})
        print(f"{notebook:40s} {seconds:7.1f} s  (budget {budget:.0f} s)", flush=True)
    total = sum(r["seconds"] for r in rows)
    print(f"{'whole book':40s} {total:7.1f} s  (budget {BOOK_S:.0f} s)")
    out = {"machine": f"{platform.processor() or platform.machine()}, {platform.system()}",
           "date": time.strftime("%Y-%m-%d"), "pages": rows, "total_s": round(total, 1), "book_budget_s": BOOK_S}
    (ROOT / "benchmarks" / "notebooks.json").write_text(json.dumps(out, indent=1, ensure_ascii=False) + "\n")


if __name__ == "__main__":
    main()
