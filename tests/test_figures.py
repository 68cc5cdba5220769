"""The book's figures keep every label legible: no two texts overlap, whatever the special points crowd."""
from types import SimpleNamespace as Point

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from wheelset.reproduction import figures  # noqa: E402


def crowded_branch():
    """A branch shaped like Fig.5a's with five special points within 1.5 km/h and 0.4 mm of each other."""
    speeds = np.concatenate([np.linspace(115, 143, 30), np.linspace(143, 135, 10), np.linspace(135, 144.5, 20)])
    amplitudes = np.concatenate([np.linspace(0, 2.3, 30), np.linspace(2.3, 5, 10), np.linspace(5, 7, 20)]) * 1e-3
    points = [Point(speed_kmh=v, amplitude=a, stable=k < 30 or k > 40) for k, (v, a) in enumerate(zip(speeds, amplitudes))]
    special = [Point(kind=kind, speed_kmh=v, amplitude=a * 1e-3) for kind, v, a in
               (("LPC", 143.0, 2.3), ("LPC", 135.0, 5.0), ("PD", 143.6, 6.92), ("PD", 144.2, 6.96), ("LPC", 144.5, 7.0))]
    return Point(points=points, special=special)


def test_text_overlaps_sees_an_overlap_and_ignores_undrawn_ticks():
    fig, ax = plt.subplots()
    ax.text(0.5, 0.5, "one"), ax.text(0.5, 0.5, "two")
    assert figures.text_overlaps(fig) == [("one", "two")]
    fig, ax = plt.subplots()
    ax.plot([0, 1], [0, 1])
    ax.set_xlim(0.05, 0.95)  # the ticks at 0 and 1 fall outside the view and are never drawn
    assert figures.text_overlaps(fig) == []
    plt.close("all")


@pytest.mark.parametrize("zoom", [None, (((142.8, 144.8), (6.75, 7.15)), [0.31, 0.25, 0.28, 0.52])])
def test_a_crowded_branch_is_labelled_without_overlaps(zoom):
    fig, ax = plt.subplots(figsize=(11, 6))
    ax.set_title("a title the labels must avoid")
    figures.cycle_branch(ax, crowded_branch(), Point(speed_kmh=115.6), labels=True, window=((110, 150), (0, 8.5)),
                         zoom=zoom)
    fig.tight_layout()
    assert figures.text_overlaps(fig) == []
    labels = [t.get_text() for t in fig.findobj(matplotlib.text.Annotation)]
    assert sorted(labels) == sorted(["LPC₁", "LPC₂", "PD₁", "PD₂", "LPC₃"])  # each once, in the zoom if there is one
    plt.close(fig)


def test_fig6_diagram_labels_do_not_overlap():
    def curve(v, f):
        return [Point(speed_kmh=a, f11_mn=b) for a, b in zip(v, f)]

    t = np.linspace(0, 1, 60)
    hopf = Point(points=curve(130 - 10 * t, 0.2 + 1.8 * t))
    parts = [("T₁⁺", curve(148 - 8 * t, 1.23 + 0.8 * t)), ("T₂⁻", curve(148 - 22 * t, 1.23 + 0.42 * t)),
             ("T₃⁺", curve(126 + 90 * t, 1.65 - 0.4 * t))]
    flip = Point(points=curve(90 + 130 * t, 0.2 + 1.05 * t))
    special = [("CPC₁", Point(kind="CPC", speed_kmh=148, f11_mn=1.23)), ("CPC₂", Point(kind="CPC", speed_kmh=126, f11_mn=1.65))]
    fig, ax = plt.subplots(figsize=(7, 5))
    ax.set_xlim(80, 220), ax.set_ylim(0.2, 2.0)
    handles = figures.codim2_diagram(ax, hopf, parts, flip, special, [("CPC₂", 123.6, 1.675)], legend=False)
    fig.legend(handles=handles, loc="lower center", ncol=3, fontsize=8)
    fig.tight_layout(rect=(0, 0.15, 1, 1))
    assert figures.text_overlaps(fig) == []
    assert {t.get_text() for t in fig.findobj(matplotlib.text.Annotation)} == {"T₁⁺", "T₂⁻", "T₃⁺", "CPC₁", "CPC₂"}
    plt.close(fig)


def test_explorer_controls_drive_the_computation():
    """Moving a control of the live explorer recomputes: switching to Type A changes the summary it prints."""
    from wheelset.reproduction.explore import explorer

    box = explorer()
    family, row = box.children[0].children
    before = box.children[2].value
    family.value = "A"
    after = box.children[2].value
    assert before != after and "λ_A1" in after
    assert all(s.style.description_width == "initial" for s in (*box.children[1].children, row))
