"""Explorations for readers: precomputed slider frames (static HTML) and a live ipywidgets explorer.

The frames are PNG images in a self-contained HTML player with a slider
(``PLAYER``), so the rendered book needs no kernel and no network.  ``explorer()`` is the live version for Jupyter.
"""
from __future__ import annotations

import base64
import html
import io
import json
import textwrap

import matplotlib.pyplot as plt
import numpy as np

from .. import linear
from ..conicity import TYPE_A_WIDTHS, TYPE_B_AMPLITUDES, type_a, type_b
from ..numerics.equilibria.normal_form import first_lyapunov_coefficient
from ..parameters import Parameters
from ..units import MM_PER_M, ms_to_kmh, n_to_mn
from . import figures

FRAME_DPI = 72

PLAYER = """<div class="animation frame-player" data-frames='{frames}'>
<img src="{first}" alt="{alt}" style="max-width:100%">
<div class="frame-controls">
<button type="button" title="previous" onclick="var s=this.parentNode.querySelector('input');s.stepDown();s.dispatchEvent(new Event('input'))">‹</button>
<button type="button" title="play or pause" onclick="{play}">▶</button>
<button type="button" title="next" onclick="var s=this.parentNode.querySelector('input');s.stepUp();s.dispatchEvent(new Event('input'))">›</button>
<input type="range" min="0" max="{last}" value="0" step="1" aria-label="frame" style="width:60%" oninput="{show}"
 onkeydown="if(/^(Arrow|Page|Home|End)/.test(event.key))event.stopPropagation()">
<output>1 / {count}</output>
</div>
</div>"""
"""A frame player that keeps no state outside its own elements: each control's handler finds the player
from itself, so it works wherever the HTML is shown (the static book; JupyterLab, which attaches cells
lazily, so that a script run when the output is created may find no element), the first frame shows
without any script, and the slider takes the arrow keys as any range input does (it keeps them from
JupyterLab's notebook, which would otherwise move to the next cell)."""

SHOW = ("var p=this.closest('.frame-player');p.querySelector('img').src=JSON.parse(p.dataset.frames)[this.value];"
        "p.querySelector('output').textContent=(+this.value+1)+' / '+(+this.max+1)")
PLAY = ("var p=this.closest('.frame-player'),s=p.querySelector('input');if(p.timer){clearInterval(p.timer);"
        "p.timer=null;this.textContent='▶'}else{this.textContent='❚❚';p.timer=setInterval(function(){"
        "s.value=(+s.value+1)%(+s.max+1);s.dispatchEvent(new Event('input'))},{interval})}")


def _player(fig, update, frames: int, interval_ms: int = 600, alt: str = "frames of a figure") -> str:
    """The figure drawn by ``update(k)`` for each of ``frames`` frames, as a self-contained HTML player."""
    images = []
    for k in range(frames):
        update(k)
        buffer = io.BytesIO()
        fig.savefig(buffer, format="png", dpi=FRAME_DPI)
        images.append("data:image/png;base64," + base64.b64encode(buffer.getvalue()).decode())
    plt.close(fig)
    return PLAYER.format(frames=json.dumps(images), first=images[0], alt=html.escape(alt), last=frames - 1,
                         count=frames, show=SHOW, play=PLAY.replace("{interval}", str(interval_ms)))


def equilibrium_analysis(parameters: Parameters, conicity) -> dict:
    """v_b (km/h), ω0 and MATCONT's Re c1 from the closed forms of §3 (fast enough for sliders)."""
    a = parameters.coefficients
    lam0, lam1, lam2 = (conicity.derivative(0.0, k) for k in range(3))
    speed = linear.bifurcation_speed(a, lam0)
    normal_form = first_lyapunov_coefficient(linear.jacobian_at_origin(a, lam0, speed),
                                             linear.quadratic_form(a, lam1), linear.cubic_form(a, lam2))
    return {"lambda0": lam0, "lambda2": lam2, "speed_kmh": ms_to_kmh(speed), "omega": normal_form.omega,
            "lyapunov": normal_form.lyapunov}


def conicity_frames(parameters: Parameters | None = None, frames: int = 13) -> str:
    """Slider over the conicity shape: λ(y), v_b against λ(0), and the sign of l1 (Type A → Type B)."""
    parameters = Parameters.paper() if parameters is None else parameters
    widths = np.linspace(TYPE_A_WIDTHS[0] - 0.0002, TYPE_A_WIDTHS[-1] + 0.0002, (frames + 1) // 2)
    amplitudes = np.linspace(TYPE_B_AMPLITUDES[-1] - 0.05, TYPE_B_AMPLITUDES[0] + 0.05, frames // 2 + 1)
    curves = [type_a(w) for w in widths] + [type_b(A) for A in amplitudes]
    analyses = [equilibrium_analysis(parameters, c) for c in curves]
    grid = np.linspace(0.08, 0.9, 200)
    speeds = [ms_to_kmh(linear.bifurcation_speed(parameters.coefficients, l)) for l in grid]
    y = np.linspace(-0.003, 0.003, 300)
    fig, (left, right) = plt.subplots(1, 2, figsize=(9, 3.3), dpi=FRAME_DPI)

    def update(k):
        left.clear(), right.clear()
        conicity, result = curves[k], analyses[k]
        left.plot(MM_PER_M * y, conicity(y), color="tab:red" if result["lyapunov"] > 0 else "tab:blue")
        left.set_ylim(0, 0.95)
        left.set_xlabel("$x_1$ (mm)"), left.set_ylabel(r"$\lambda$")
        kind = "subcritical" if result["lyapunov"] > 0 else "supercritical"
        left.set_title(f"{conicity.name}: λ''(0) = {result['lambda2']:+.3g}", fontsize=9)
        right.plot(grid, speeds, color="0.6")
        right.plot(result["lambda0"], result["speed_kmh"], "o", color="tab:red" if result["lyapunov"] > 0 else "tab:blue")
        right.set_xlabel(r"$\lambda(0)$"), right.set_ylabel("$v_b$ (km/h)")
        right.set_title(f"v_b = {result['speed_kmh']:.1f} km/h, Re c1 = {result['lyapunov']:+.0f}: {kind}", fontsize=9)
        fig.tight_layout()

    return _player(fig, update, len(curves))


def eigenvalue_frames(model, speeds_kmh) -> str:
    """Slider over the speed: the eigenvalues of A0 in the complex plane crossing the imaginary axis."""
    spectra = [model.eigenvalues(speed_kmh=s) for s in speeds_kmh]
    every = np.concatenate(spectra)
    fig, ax = plt.subplots(figsize=(5.5, 3.6), dpi=FRAME_DPI)

    def update(k):
        ax.clear()
        ax.axvline(0, color="k", lw=0.8)
        for previous in spectra[:k]:
            ax.plot(previous.real, previous.imag, ".", color="0.8", ms=3)
        ax.plot(spectra[k].real, spectra[k].imag, "o", color="tab:red" if spectra[k].real.max() > 0 else "tab:blue")
        ax.set_xlim(every.real.min() * 1.05, max(every.real.max(), 1.0) * 1.5)
        ax.set_ylim(every.imag.min() * 1.1, every.imag.max() * 1.1)
        ax.set_xlabel(r"Re $\mu$ (1/s)"), ax.set_ylabel(r"Im $\mu$ (rad/s)")
        ax.set_title(f"v = {speeds_kmh[k]:.0f} km/h: leading Re μ = {spectra[k].real.max():+.3f}", fontsize=9)
        fig.tight_layout()

    return _player(fig, update, len(speeds_kmh))


def cycle_frames(model, speeds_kmh, settle: float = 200.0, window: float = 1.0) -> str:
    """Slider over the speed: the attractor reached by time integration (phase portrait and waveform)."""
    runs = []
    for s in speeds_kmh:
        run = model.simulate([1e-3, 0, 0, 0], speed_kmh=s, t_end=settle + window, samples=int(200 * (settle + window)))
        keep = run.t >= settle
        runs.append((run.t[keep] - settle, run.y[:, keep], run.y[:, ::2]))
    top = max(MM_PER_M * np.abs(y[0]).max() for _, y, _ in runs) * 1.1 or 1.0
    yaw = max(MM_PER_M * np.abs(y[2]).max() for _, y, _ in runs) * 1.1 or 1.0
    reach = max(top, MM_PER_M * max(np.abs(t[0]).max() for _, _, t in runs) * 1.05)
    turn = max(yaw, MM_PER_M * max(np.abs(t[2]).max() for _, _, t in runs) * 1.05)
    fig, (phase, wave) = plt.subplots(1, 2, figsize=(9, 3.3), dpi=FRAME_DPI)

    def update(k):
        phase.clear(), wave.clear()
        t, y, transient = runs[k]
        # Below v_b the last second is a point: the way there (from y = 1 mm) shows what attracts it.
        phase.plot(MM_PER_M * transient[0], MM_PER_M * transient[2], color="0.8", lw=0.5)
        phase.plot(MM_PER_M * y[0], MM_PER_M * y[2], color="tab:blue")
        if MM_PER_M * np.abs(y[0]).max() < 0.01 * top:
            phase.plot(0, 0, "o", color="tab:blue", ms=5)
        phase.set_xlim(-reach, reach), phase.set_ylim(-turn, turn)
        phase.set_xlabel("$y$ (mm)"), phase.set_ylabel(r"$\psi$ (mrad)")
        phase.set_title(f"v = {speeds_kmh[k]:.1f} km/h, after {settle:.0f} s", fontsize=9)
        wave.plot(t, MM_PER_M * y[0], color="tab:blue")
        wave.set_ylim(-top, top), wave.set_xlabel("time (s)"), wave.set_ylabel("$y$ (mm)")
        wave.set_title(f"amplitude {MM_PER_M * np.abs(y[0]).max():.3f} mm", fontsize=9)
        fig.tight_layout()

    return _player(fig, update, len(speeds_kmh))


def explorer(parameters: Parameters | None = None):
    """A live explorer for Jupyter: conicity, f11 and speed → eigenvalues, v_b, l1 and a simulation.

    Returns the widget; make it a cell's last line to show it.
    """
    import ipywidgets as widgets

    from .numbers import paper_model

    parameters = Parameters.paper() if parameters is None else parameters
    family = widgets.ToggleButtons(options=[("Type A (eq.23)", "A"), ("Type B (eq.24)", "B")], value="B")
    # The labels are wider than ipywidgets' default of 80 px, which cuts them off.
    labelled = {"style": {"description_width": "initial"}, "layout": {"width": "360px"}}
    row = widgets.IntSlider(value=1, min=1, max=4, description="Table 2 row", **labelled)
    f11_scale = widgets.FloatSlider(value=1.0, min=0.5, max=1.5, step=0.05, description="f11 × Table 1", **labelled)
    speed = widgets.FloatSlider(value=120.0, min=40.0, max=320.0, step=1.0, description="speed (km/h)", **labelled)
    summary = widgets.HTML()
    output = widgets.Output()

    def refresh(*_):
        argument = (TYPE_A_WIDTHS if family.value == "A" else TYPE_B_AMPLITUDES)[row.value - 1]
        model = paper_model(family.value, argument)
        f11_mn = f11_scale.value * n_to_mn(parameters.f11)
        hopf = model.hopf(f11_mn=f11_mn)
        mu = model.eigenvalues(speed_kmh=speed.value, f11_mn=f11_mn)
        run = model.simulate([1e-3, 0, 0, 0], speed_kmh=speed.value, t_end=5.0, f11_mn=f11_mn)
        kind = "subcritical" if hopf.lyapunov > 0 else "supercritical"
        summary.value = (f"{model.conicity.name}: λ(0) = {model.lambda0:.5f}; Hopf at {hopf.speed_kmh:.3f} km/h, "
                         f"Re c1 = {hopf.lyapunov:+.2f} ({kind}); leading Re μ at {speed.value:.0f} km/h: "
                         f"{mu.real.max():+.3f}")
        with output:
            output.clear_output(wait=True)
            fig, (left, right) = plt.subplots(1, 2, figsize=(10, 3.2))
            left.plot(mu.real, mu.imag, "o"), left.axvline(0, color="k", lw=0.8)
            left.set_xlabel(r"Re $\mu$"), left.set_ylabel(r"Im $\mu$")
            right.plot(run.t, MM_PER_M * run.y[0], lw=0.8)
            right.set_xlabel("time (s)"), right.set_ylabel("$y$ (mm)")
            plt.show()

    for control in (family, row, f11_scale, speed):
        control.observe(refresh, names="value")
    refresh()
    box = widgets.VBox([widgets.HBox([family, row]), widgets.HBox([f11_scale, speed]), summary, output])
    return box


def branch_frames(model, branch, frames: int = 16) -> str:
    """Slider along a branch of cycles: each cycle's phase portrait and waveform, stable or not."""
    chosen = [branch.points[int(k)] for k in np.linspace(1, len(branch.points) - 1, frames)]
    orbits = [model.simulate(p.orbit.state, speed=p.speed, t_end=p.orbit.period, samples=300) for p in chosen]
    top = max(MM_PER_M * np.abs(run.y[0]).max() for run in orbits) * 1.1
    yaw = max(MM_PER_M * np.abs(run.y[2]).max() for run in orbits) * 1.1
    fig, (phase, wave) = plt.subplots(1, 2, figsize=(9, 3.3), dpi=FRAME_DPI)

    def update(k):
        phase.clear(), wave.clear()
        point, run = chosen[k], orbits[k]
        color = "tab:blue" if point.stable else "tab:red"
        phase.plot(MM_PER_M * run.y[0], MM_PER_M * run.y[2], color=color)
        phase.set_xlim(-top, top), phase.set_ylim(-yaw, yaw)
        phase.set_xlabel("$y$ (mm)"), phase.set_ylabel(r"$\psi$ (mrad)")
        phase.set_title(f"v = {point.speed_kmh:.2f} km/h, {'stable' if point.stable else 'unstable'}", fontsize=9)
        wave.plot(run.t, MM_PER_M * run.y[0], color=color)
        wave.set_ylim(-top, top), wave.set_xlabel("time (s)"), wave.set_ylabel("$y$ (mm)")
        wave.set_title(f"period {point.period:.4f} s, max|y| = {MM_PER_M * point.amplitude:.3f} mm", fontsize=9)
        fig.tight_layout()

    return _player(fig, update, len(chosen))


def f11_frames(model, f11_values_mn, diagram=None, speed_kmh=(100.0, 160.0), max_amplitude=0.008) -> str:
    """Slider over f11 (MN): the one-parameter slice of the (v, f11) diagram, its Hopf point and branch of cycles.

    With ``diagram = (hopf_curve, fold_parts, flip_curve, special)`` Fig.6 is drawn beside the slice, with the
    slice's f11 marked.  Each branch stops at ``max_amplitude`` (m), the 8 mm of §5.
    """
    from ..continuation import continue_cycles

    slices = []
    for f11 in f11_values_mn:
        hopf = model.hopf(f11_mn=f11)
        slices.append((f11, hopf, continue_cycles(model, hopf, speed_kmh=speed_kmh, max_amplitude=max_amplitude,
                                                  coefficients=False, progress=False)))
    if diagram is None:
        fig, right = plt.subplots(figsize=(7, 4.2), dpi=FRAME_DPI)
        left = None
    else:
        fig, (left, right) = plt.subplots(1, 2, figsize=(13, 4.8), dpi=FRAME_DPI)

    def update(k):
        right.clear()
        f11, hopf, branch = slices[k]
        figures.cycle_branch(right, branch, hopf, legend=False)
        right.set_xlim(*speed_kmh), right.set_ylim(0, MM_PER_M * max_amplitude + 0.5)
        found = ", ".join(f"{s.kind} {s.speed_kmh:.1f}" for s in branch.special) or "no fold or flip"
        title = textwrap.fill(f"f₁₁ = {f11:.3f} MN: Hopf {hopf.speed_kmh:.1f} km/h; {found}", 70)
        right.set_title(title, fontsize=9)
        if left is not None:
            left.clear()
            figures.codim2_diagram(left, *diagram, labels=False, legend=False)
            left.axhline(f11, color="0.3", lw=0.8, ls=":")
            left.set_xlim(*speed_kmh), left.set_ylim(min(f11_values_mn) - 0.05, max(f11_values_mn) + 0.1)
            left.set_title("Fig. 6 near the slice", fontsize=9)
        fig.tight_layout()

    return _player(fig, update, len(slices))
