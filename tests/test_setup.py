"""The set-up the README promises: CI runs exactly its test command, and the pins are complete."""
import re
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
