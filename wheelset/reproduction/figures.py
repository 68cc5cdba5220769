"""Figures of the book: Fig.1 redrawn, conicity curves (Figs.2, 4), spectra, time series, branches of cycles (Fig.5), the (v, f11) diagram (Fig.6), label placement and its check."""
from __future__ import annotations

import numpy as np
from matplotlib.patches import FancyArrowPatch, Rectangle

from ..numerics.core.kinds import Kind
from ..units import MM_PER_M


def wheelset_schematic(ax):
    """Fig.1 redrawn: top view of a wheelset displaced by y and yawed by ψ, on its primary springs."""
    psi = np.deg2rad(8.0)
    y = 0.12
    rot = np.array([[np.cos(psi), -np.sin(psi)], [np.sin(psi), np.cos(psi)]])

    def place(points):
        return (rot @ np.asarray(points, dtype=float).T).T + [0.0, y]

    ax.plot([-1.6, 1.6], [-0.75, -0.75], color="0.4", lw=3)
    ax.plot([-1.6, 1.6], [0.75, 0.75], color="0.4", lw=3)
    ax.text(1.62, 0.75, "rail", va="center", fontsize=8)
    axle = place([[0, -0.9], [0, 0.9]])
    ax.plot(axle[:, 0], axle[:, 1], color="k", lw=4)
    for side in (-1, 1):
        corners = place([[-0.35, side * 0.75 - 0.07], [0.35, side * 0.75 - 0.07],
                         [0.35, side * 0.75 + 0.07], [-0.35, side * 0.75 + 0.07]])
        ax.fill(corners[:, 0], corners[:, 1], color="tab:blue", alpha=0.7)
        for anchor, label in (([-0.9, side * 0.55], "$k_{1x}$"), ([0.9, side * 0.55], "$k_{1x}$")):
            end = place([[np.sign(anchor[0]) * 0.1, side * 0.55]])[0]
            xs = np.linspace(anchor[0], end[0], 40)
            ys = np.linspace(anchor[1], end[1], 40) + 0.03 * np.sin(np.linspace(0, 12 * np.pi, 40))
            ax.plot(xs, ys, color="tab:green", lw=1)
            ax.text(anchor[0], anchor[1] + 0.06, label, fontsize=8, ha="center")
    ax.plot([0, 0], [-1.25, place([[0, -0.9]])[0][1]], color="tab:orange", lw=1)
    ax.text(0.05, -1.15, "$k_{1y}$", fontsize=8)
    ax.plot([0, 0], [-1.3, 1.3], "k:", lw=0.8)
    ax.add_patch(FancyArrowPatch((-1.3, 0), (-1.3, y), arrowstyle="->", mutation_scale=10))
    ax.text(-1.45, y / 2, "$y$", fontsize=10, va="center")
    ax.add_patch(FancyArrowPatch((0, 1.2), (-np.sin(psi) * 1.2, y + np.cos(psi) * 1.1),
                                 connectionstyle="arc3,rad=0.3", arrowstyle="->", mutation_scale=10))
    ax.text(-0.25, 1.25, r"$\psi$", fontsize=10)
    ax.add_patch(FancyArrowPatch((1.1, -1.25), (1.5, -1.25), arrowstyle="->", mutation_scale=12))
    ax.text(1.1, -1.42, "travel, speed $v$", fontsize=8)
    ax.annotate("", xy=(0.45, place([[0, 0.75]])[0][1]), xytext=(0.45, y),
                arrowprops=dict(arrowstyle="<->", lw=0.8))
    ax.text(0.5, 0.45, "$b$", fontsize=9)
    ax.add_patch(Rectangle((-1.0, -1.0), 2.0, 2.0, fill=False, ls="--", color="0.6"))
    ax.text(-0.98, 1.03, "bogie frame (fixed)", fontsize=7, color="0.4")
    ax.set_aspect("equal")
    ax.set_xlim(-1.7, 1.9)
    ax.set_ylim(-1.5, 1.45)
    ax.axis("off")


def conicity_curves(ax, conicities, y_max: float = 0.003, points: int = 400):
    """λ(y) for |y| ≤ y_max (m), y in mm on the axis (Figs.2 and 4)."""
    y = np.linspace(-y_max, y_max, points)
    for conicity in conicities:
        ax.plot(MM_PER_M * y, conicity(y), label=conicity.name)
    ax.set_xlabel("lateral displacement $x_1$ (mm)")
    ax.set_ylabel(r"equivalent conicity $\lambda$")
    ax.legend(fontsize=8)


def leading_eigenvalues(ax, model, speeds_kmh, hopf=None):
    """Real parts of the eigenvalues of A0 against the speed (km/h)."""
    spectra = np.array([model.eigenvalues(speed_kmh=s) for s in speeds_kmh])
    for k in range(spectra.shape[1]):
        ax.plot(speeds_kmh, spectra[:, k].real, lw=1.2)
    ax.axhline(0, color="k", lw=0.6)
    if hopf is not None:
        ax.axvline(hopf.speed_kmh, color="tab:red", ls="--", lw=0.8)
        # In axes coordinates vertically, so that a later set_ylim keeps it inside, below the title.
        ax.text(hopf.speed_kmh, 0.95, " Hopf", color="tab:red", fontsize=8, va="top",
                transform=ax.get_xaxis_transform())
    ax.set_xlabel("speed $v$ (km/h)")
    ax.set_ylabel(r"Re $\mu$ (1/s)")


def lateral_time_series(ax, result, label: str):
    """y(t) in mm of a ``WheelsetModel.simulate`` result."""
    ax.plot(result.t, MM_PER_M * result.y[0], lw=0.8, label=label)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("$y$ (mm)")
    ax.legend(fontsize=8)


def text_overlaps(fig) -> list[tuple[str, str]]:
    """Pairs of visible, non-empty texts of ``fig`` whose drawn bounding boxes overlap (for tests and checks)."""
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    from matplotlib.text import Text

    # Matplotlib keeps tick labels beyond the view limits as visible texts that it never draws.
    undrawn = set()
    for ax in fig.axes:
        for axis in (ax.xaxis, ax.yaxis):
            lo, hi = sorted(axis.get_view_interval())
            slack = 1e-9 * (hi - lo)
            for tick in axis.get_major_ticks() + axis.get_minor_ticks():
                if not lo - slack <= tick.get_loc() <= hi + slack:
                    undrawn.update((id(tick.label1), id(tick.label2)))
    texts = [t for t in fig.findobj(Text) if t.get_visible() and t.get_text().strip() and t.get_alpha() != 0
             and id(t) not in undrawn]
    boxes = [(t, t.get_window_extent(renderer)) for t in texts]
    pairs = []
    for i, (a, box_a) in enumerate(boxes):
        for b, box_b in boxes[i + 1:]:
            if box_a.overlaps(box_b) and box_a.width > 0 and box_b.width > 0:
                pairs.append((a.get_text(), b.get_text()))
    return pairs


OFFSETS = [(6, 6), (6, -14), (-30, 6), (-30, -14), (8, 16), (8, -24), (-34, 16), (-34, -24), (14, 0), (-40, 0),
           (0, 26), (0, -34)]
"""Candidate label positions around a marked point (points, display units), tried in turn."""


def place_labels(ax, items, fontsize: int = 8):
    """Annotate the points ``items = [(x, y, text, colour), ...]`` inside the view so that no two labels overlap
    each other, any other text of the figure or an inset of ``ax``: each tries the offsets of ``OFFSETS`` in turn."""
    from matplotlib.text import Text

    fig = ax.figure
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    taken = [t.get_window_extent(renderer) for t in fig.findobj(Text) if t.get_visible() and t.get_text().strip()]
    taken += [inset.get_tightbbox(renderer) for inset in ax.child_axes]
    frame = ax.get_window_extent(renderer)
    view = (ax.get_xlim(), ax.get_ylim())
    for x, y, text, colour in items:
        if not _inside(x, y, tuple(sorted(limits) for limits in view)):
            continue
        for dx, dy in OFFSETS:
            label = ax.annotate(text, (x, y), textcoords="offset points", xytext=(dx, dy), fontsize=fontsize,
                                color=colour)
            box = label.get_window_extent(renderer)
            inside = frame.contains(box.x0, box.y0) and frame.contains(box.x1, box.y1)
            if inside and not any(box.overlaps(other) for other in taken):
                taken.append(box)
                break
            label.remove()
        else:
            taken.append(ax.annotate(text, (x, y), textcoords="offset points", xytext=OFFSETS[0],
                                     fontsize=fontsize, color=colour).get_window_extent(renderer))


def _inside(x, y, window) -> bool:
    (x0, x1), (y0, y1) = window
    return x0 <= x <= x1 and y0 <= y <= y1


def cycle_branch(ax, branch, hopf=None, labels: bool = False, legend: bool = True, window=None, zoom=None,
                 legend_loc: str = "upper left"):
    """A branch of cycles, amplitude max|y| (mm) against speed (km/h), as in Fig.5a.

    Solid blue where both ends of a segment are stable, dashed red otherwise;
    LPC points red, PD points green, others grey (labelled without overlaps if
    ``labels``, numbered along the branch: LPC₁, LPC₂, ...); the Hopf point as
    a black square; a legend of all of these and of any labelled artist
    already drawn on ``ax``, at ``legend_loc`` (a matplotlib location, or
    "below": under the axes).  ``window = ((v0, v1), (y0, y1))``
    (km/h, mm) sets the view; ``zoom = (window, bounds)`` adds an inset at
    ``bounds`` (axes fraction: left, bottom, width, height) showing that window,
    whose special points are labelled there instead of here.
    """
    from matplotlib.lines import Line2D

    speeds = [p.speed_kmh for p in branch.points]
    amplitudes = [MM_PER_M * p.amplitude for p in branch.points]
    stable = [p.stable for p in branch.points]
    for k in range(len(speeds) - 1):
        ok = stable[k] and stable[k + 1]
        ax.plot(speeds[k:k + 2], amplitudes[k:k + 2], "-" if ok else "--", color="tab:blue" if ok else "tab:red",
                lw=1.5)
    colours = {Kind.LPC: "tab:red", Kind.PD: "tab:green"}
    counts, items = {}, []
    for point in branch.special:
        counts[point.kind] = counts.get(point.kind, 0) + 1
        colour = colours.get(point.kind, "0.4")
        ax.plot(point.speed_kmh, MM_PER_M * point.amplitude, "o", color=colour, ms=5)
        items.append((point.speed_kmh, MM_PER_M * point.amplitude, f"{point.kind}{SUBSCRIPTS[counts[point.kind]]}",
                      colour))
    if hopf is not None:
        ax.plot(hopf.speed_kmh, 0, "ks")
    if window is not None:
        ax.set_xlim(*window[0]); ax.set_ylim(*window[1])
    if zoom is not None:
        zoom_window, bounds = zoom
        inset = ax.inset_axes(bounds)
        cycle_branch(inset, branch, labels=labels, legend=False, window=zoom_window)
        inset.set_xlabel(""); inset.set_ylabel(""); inset.tick_params(labelsize=8); inset.locator_params(nbins=5)
        ax.indicate_inset_zoom(inset, edgecolor="0.4")
        items = [item for item in items if not _inside(item[0], item[1], zoom_window)]
    ax.set_xlabel("speed $v$ (km/h)")
    ax.set_ylabel("amplitude max $|y|$ (mm)")
    if legend:
        handles = [Line2D([], [], color="tab:blue", lw=1.5, label="stable cycles (SLC)"),
                   Line2D([], [], color="tab:red", lw=1.5, ls="--", label="unstable cycles (ULC)"),
                   Line2D([], [], color="tab:red", marker="o", ls="", label="fold (LPC)"),
                   Line2D([], [], color="tab:green", marker="o", ls="", label="flip (PD)")]
        if hopf is not None:
            handles.append(Line2D([], [], color="k", marker="s", ls="", label="Hopf point"))
        everything = handles + ax.get_legend_handles_labels()[0]
        if legend_loc == "below":  # outside the axes, where it can hide nothing
            ax.legend(handles=everything, fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=3)
        else:
            ax.legend(handles=everything, fontsize=8, loc=legend_loc)
    if labels:
        place_labels(ax, items)


SUBSCRIPTS = {k: "₀₁₂₃₄₅₆₇₈₉"[k] if k < 10 else str(k) for k in range(20)}


def codim2_diagram(ax, hopf_curve, fold_parts, flip_curve, special, paper_points=(), labels: bool = True,
                   legend: bool = True, part_labels=None):
    """Fig.6 redrawn: the Hopf curve, the fold curve in its parts (by the sign of b), the flip curve, in (v, f11).

    ``fold_parts`` is a list of (label, points) (e.g. ("T₁⁺", ...)); ``special`` a list of (label, point) of
    codimension-2 points (CPC, LPPD, ... with ``.speed_kmh``, ``.f11_mn``); ``paper_points`` the paper's
    (label, v, f11), drawn hollow; ``part_labels`` the parts to label (default: each that can be labelled
    off the other curves; a full view may leave short parts to a zoom).  Returns the legend's handles (drawn at the upper right if ``legend``; a
    figure with several diagrams can draw them once, with ``fig.legend``).
    """
    from matplotlib.lines import Line2D

    ax.plot([p.speed_kmh for p in hopf_curve.points], [p.f11_mn for p in hopf_curve.points], color="tab:blue", lw=1.5)
    styles = {"⁺": "-", "⁻": "--"}
    for label, points in fold_parts:
        ax.plot([p.speed_kmh for p in points], [p.f11_mn for p in points], color="tab:red", lw=1.6,
                ls=styles.get(label[-1], "-"))
    ax.plot([p.speed_kmh for p in flip_curve.points], [p.f11_mn for p in flip_curve.points], color="tab:green", lw=1.4)
    markers = {Kind.CPC: ("*", "tab:red", 11), Kind.LPPD: ("D", "tab:green", 6)}
    items = []
    for label, s in special:
        marker, colour, size = markers.get(s.kind, ("o", "0.3", 5))
        ax.plot(s.speed_kmh, s.f11_mn, marker, color=colour, ms=size, zorder=5)
        items.append((s.speed_kmh, s.f11_mn, label, colour))
    for label, v, f in paper_points:
        ax.plot(v, f, "o", mfc="none", mec="k", ms=11, mew=0.9, zorder=6)  # wide enough to show our marker inside
    # Each part is labelled at its point farthest from the other curves, in the axes' own scale.
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    def scaled(points):
        return np.array([[(p.speed_kmh - x0) / (x1 - x0), (p.f11_mn - y0) / (y1 - y0)] for p in points])
    for k, (label, points) in enumerate(fold_parts):
        if part_labels is not None and label not in part_labels:
            continue
        here = scaled(points)
        visible = np.all((here > 0.05) & (here < 0.95), axis=1)
        if not visible.any():
            continue
        others = np.vstack([scaled(p) for j, (_, p) in enumerate(fold_parts) if j != k] + [scaled(flip_curve.points)])
        clearance = np.min(np.linalg.norm(here[:, None, :] - others[None, :, :], axis=2), axis=1)
        best = int(np.argmax(np.where(visible, clearance, -1.0)))
        # A part too short to be labelled off the other curves is left to a zoom.
        if clearance[best] >= 0.04:
            items.append((points[best].speed_kmh, points[best].f11_mn, label, "tab:red"))
    ax.set_xlabel("speed $v$ (km/h)")
    ax.set_ylabel("$f_{11}$ (MN)")
    handles = [Line2D([], [], color="tab:blue", label="Hopf curve of O"),
               Line2D([], [], color="tab:red", label="fold of cycles (solid: b > 0, dashed: b < 0)"),
               Line2D([], [], color="tab:green", label="flip of cycles"),
               Line2D([], [], color="tab:red", marker="*", ls="", ms=10, label="cusp of cycles (CPC)"),
               Line2D([], [], color="tab:green", marker="D", ls="", label="fold–flip (LPPD)")]
    if paper_points:
        handles.append(Line2D([], [], color="k", marker="o", mfc="none", ls="", label="the paper's points"))
    if legend:
        ax.legend(handles=handles, fontsize=8, loc="upper right")
    if labels:
        place_labels(ax, items)
    return handles
