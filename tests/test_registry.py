import json
import re
from pathlib import Path

import pytest

from conftest import on_ci
from wheelset import reproduction
from wheelset.reproduction import regression, registry
from wheelset.reproduction.registry import PaperNumber, RegistryMismatch

BOOK = Path(__file__).resolve().parents[1] / "book"


def test_registry_loads_and_ids_are_unique():
    entries = registry.load()
    assert len(entries) == 64
    assert all(entry.chapter for entry in entries.values())


def test_tolerance_is_half_the_last_printed_digit():
    make = lambda printed: PaperNumber("x", "q", "l", "s", printed, "u", "check", "reproduced", "c")
    assert make("257.1674614").tolerance == pytest.approx(5e-8)
    assert make("-3217.91052").tolerance == pytest.approx(5e-6)
    assert make("314").tolerance == pytest.approx(0.5)
    assert make("1.6e15").tolerance == pytest.approx(0.05e15)


def test_every_checked_number_has_a_computation_and_vice_versa():
    checked = {i for i, n in registry.load().items() if n.status in registry.CHECKED}
    assert checked == set(reproduction.COMPUTATIONS)


def test_comparison_with_the_paper_fails_on_contradiction():
    with pytest.raises(RegistryMismatch, match="exceeds the printed-digit tolerance"):
        registry.compare_with_paper("s5.hopf_speed", 115.6210)
    with pytest.raises(RegistryMismatch, match="now within tolerance"):
        registry.compare_with_paper("table2.vb.A3", 238.9269914)
    with pytest.raises(RegistryMismatch, match="accounts for"):
        registry.compare_with_paper("table2.vb.A3", 239.0)
    with pytest.raises(RegistryMismatch, match="benchmark"):
        registry.compare_with_paper("s52.cpc.elapsed", 102.4)
    # A refuted claim (at most 6 mm) must stay refuted: a largest cycle within the bound contradicts the registry.
    with pytest.raises(RegistryMismatch, match="no longer refuted"):
        registry.compare_with_paper("s52.fig7a.max_amplitude", 5.9)
    assert not registry.compare_with_paper("s52.fig7a.max_amplitude", 7.3).within_tolerance


def test_check_also_fails_on_a_change_the_paper_cannot_see():
    """s52.cpc1.coefficient (ours −93.1, the paper's −39.9) has a paper bound of 1.7, which alone lets anything
    from −107.8 to +27.9 through, a change of sign included; the regression value does not."""
    recorded = regression.load()["s52.cpc1.coefficient"].value
    assert registry.check("s52.cpc1.coefficient", recorded).ours == recorded
    registry.compare_with_paper("s52.cpc1.coefficient", 20.0)      # the paper's bound alone lets this pass
    with pytest.raises(RegistryMismatch, match="recorded"):
        registry.check("s52.cpc1.coefficient", 20.0)


def test_every_number_is_in_exactly_one_report_category():
    for number in registry.load().values():
        assert sum(category.members(number) for category in registry.CATEGORIES) == 1, number.id


def test_every_chapter_named_in_the_registry_exists():
    chapters = {p.stem.split("_", 1)[-1] for p in BOOK.glob("*.ipynb")}
    assert {n.chapter for n in registry.load().values()} <= chapters | {"codim2", "performance"}


def test_every_chapter_with_checked_numbers_verifies_them():
    chapters = {n.chapter for n in registry.load().values() if n.status in registry.CHECKED}
    for chapter in chapters:
        (notebook,) = BOOK.glob(f"*_{chapter}.ipynb")
        sources = "".join("".join(c["source"]) for c in json.loads(notebook.read_text())["cells"])
        assert f'verify_chapter("{chapter}")' in sources, notebook.name


PAPER = Path(__file__).resolve().parents[2] / "shared" / "paper" / "li-huang-zeng-cao-2022-wheelset-bifurcations.txt"

INPUTS = {
    # Gaussian coefficients of eqs.(23), (24), (27) and Table 2's formula column
    "0.3378", "0.003387", "0.00253", "0.00258", "0.00263", "0.00268", "0.0009375", "0.3153", "0.009965",
    "0.4982", "0.3982", "0.2982", "0.1982", "0.01299", "0.001849", "10.92", "0.01006", "0.00141", "0.138",
    "0.0001089", "0.0009091", "0.08916", "0.0001739", "0.001229", "0.01263", "0.0006772", "0.0004752",
    "0.3839", "14.08", "16.76", "0.107", "0.005892", "0.07366", "0.004705", "0.003604",
    # section numbers
    "3.1", "3.2", "4.1", "4.2", "5.1", "5.2",
    # δ1 = −1.6e11, δ2 = 1.6e15; the 8 mm limit; MATCONT step sizes
    "-1.6", "1.6", "0.008", "0.01", "0.1",
    # the points where Fig.7 is drawn: (140, 1.5) and the speed 143.574 of (143.574, 1.5232)
    "1.5", "143.574",
}


def test_registry_lists_exactly_the_numbers_the_paper_prints():
    """Every decimal number in the paper's text is an input or a registry entry, and vice versa.

    The text is the project's copy of the paper, kept beside the repository (``../shared/paper``), not in
    it: a clone elsewhere does not have it and skips this test; on CI (``CI=true``) it is always there.
    """
    if not PAPER.is_file():
        if on_ci():
            pytest.fail(f"the paper's text is expected at {PAPER} on CI")
        pytest.skip(f"the paper's text is not beside this clone ({PAPER}); see the README")
    text = PAPER.read_text(encoding="utf-8").replace("−", "-")
    printed = set(re.findall(r"(?<![\w.])-?\d+\.\d+(?![\w.])", text))
    registered = {n.printed for n in registry.load().values() if "." in n.printed}
    assert printed - INPUTS == registered
