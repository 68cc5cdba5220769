"""AUTO-07p, an independent continuation code (orthogonal collocation), on our branch of §5.1.

bifpy compiles AUTO-07p from source (needs gfortran; the README's test command
installs both).  Where it is missing the test is skipped with the reason,
except on CI (``CI=true``), where it must run.
"""
import auto07p
import pytest

from conftest import require_auto07p
from wheelset.reproduction import paper_branch, paper_model

require_auto07p()


@pytest.mark.parametrize("parameters", ["reconstruction", "paper"])
def test_auto07p_finds_the_same_special_points(parameters):
    """The same route, LPC1, LPC2, PD1, PD2 and the third fold LPC3 the paper does not report, each to 1e-7
    relative, for the reconstruction and for the calibrated set."""
    ours = paper_branch(parameters)
    theirs = auto07p.continue_cycles(paper_model("B27", parameters=parameters), ours.points[3],
                                     speed_kmh=(100.0, 170.0))
    assert [kind for kind, _, _ in theirs.special] == [s.kind.label for s in ours.special] == ["LPC", "LPC", "PD", "PD", "LPC"]
    for (kind, speed_kmh, period), point in zip(theirs.special, ours.special):
        assert speed_kmh == pytest.approx(point.speed_kmh, rel=1e-7), kind
        assert period == pytest.approx(point.period, rel=1e-7), kind
