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
    fake = 'python() { echo "ran $*" >> calls; [ "${*: -1}" = tests/test_browser.py ]; }'
    script = "\n".join(shell_options + [fake, group])
    with tempfile.TemporaryDirectory() as tmp:
        done = subprocess.run(["bash", "-c", script], cwd=tmp)
        calls = (Path(tmp) / "calls").read_text().splitlines()
    assert done.returncode != 0, "a failing unit-test part must fail the command"
    assert len(calls) == 2 and calls[1].endswith("tests/test_browser.py")
