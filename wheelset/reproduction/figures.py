"""Figures of the book: Fig.1 redrawn, conicity curves (Figs.2, 4), spectra, time series, branches of cycles (Fig.5)."""
from __future__ import annotations

import numpy as np
from matplotlib.patches import FancyArrowPatch, Rectangle

from ..units import kmh_to_ms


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
        ax.plot(1e3 * y, conicity(y), label=conicity.name)
    ax.set_xlabel("lateral displacement $x_1$ (mm)")
    ax.set_ylabel(r"equivalent conicity $\lambda$")
    ax.legend(fontsize=8)


def leading_eigenvalues(ax, model, speeds_kmh, hopf=None):
    """Real parts of the eigenvalues of A0 against the speed (km/h)."""
    spectra = np.array([model.eigenvalues(kmh_to_ms(s)) for s in speeds_kmh])
    for k in range(spectra.shape[1]):
        ax.plot(speeds_kmh, spectra[:, k].real, lw=1.2)
    ax.axhline(0, color="k", lw=0.6)
    if hopf is not None:
        ax.axvline(hopf.speed_kmh, color="tab:red", ls="--", lw=0.8)
        ax.text(hopf.speed_kmh, ax.get_ylim()[1] * 0.9, " Hopf", color="tab:red", fontsize=8)
    ax.set_xlabel("speed $v$ (km/h)")
    ax.set_ylabel(r"Re $\mu$ (1/s)")


def lateral_time_series(ax, result, label: str):
    """y(t) in mm of a ``WheelsetModel.simulate`` result."""
    ax.plot(result.t, 1e3 * result.y[0], lw=0.8, label=label)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("$y$ (mm)")
    ax.legend(fontsize=8)


def cycle_branch(ax, branch, hopf=None, labels: bool = False):
    """A branch of cycles, amplitude max|y| (mm) against speed (km/h), as in Fig.5a.

    Solid blue where both ends of a segment are stable, dashed red otherwise;
    LPC points red, PD points green (annotated if ``labels``); the Hopf point
    as a black square.
    """
    speeds = [p.speed_kmh for p in branch.points]
    amplitudes = [1e3 * p.amplitude for p in branch.points]
    stable = [p.stable for p in branch.points]
    for k in range(len(speeds) - 1):
        ok = stable[k] and stable[k + 1]
        ax.plot(speeds[k:k + 2], amplitudes[k:k + 2], "-" if ok else "--", color="tab:blue" if ok else "tab:red",
                lw=1.5)
    for point in branch.special:
        ax.plot(point.speed_kmh, 1e3 * point.amplitude, "o", color="tab:red" if point.kind == "LPC" else "tab:green")
        if labels:
            ax.annotate(point.kind, (point.speed_kmh, 1e3 * point.amplitude), textcoords="offset points",
                        xytext=(5, -12), fontsize=8)
    if hopf is not None:
        ax.plot(hopf.speed_kmh, 0, "ks")
    ax.set_xlabel("speed $v$ (km/h)")
    ax.set_ylabel("amplitude max $|y|$ (mm)")
