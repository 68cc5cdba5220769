"""Codimension-2 bifurcations of the wheelset in (v, f11): §5.2, Fig.6 and Fig.7; km/h and MN at this edge.

``track(model, special_point, f11_mn=(lo, hi), speed_kmh=(lo, hi))``
continues the curve of folds (LPC), flips (PD) or tori (NS) of cycles
through a special point of a branch from ``continuation.continue_cycles``,
in both directions, until each end leaves the box, the curve closes, or a
step fails (``numerics.minaug`` over ``numerics.palc``).
``hopf_curve(model, f11_mn=(lo, hi))`` gives the Hopf curve of the trivial
equilibrium from the closed form eq.(8) (a4 and a7 are proportional to f11),
each point checked against the eigenvalues, with any generalised-Hopf point
(``"GH"``, l1 = 0) located and its second Lyapunov coefficient.

A curve has ``.points`` (``.speed_kmh``, ``.f11_mn``, ``.period``,
``.amplitude``, ``.multipliers``, ``.orbit``), ``.special`` (``.kind`` in
``KINDS``, ``.speed_kmh``, ``.f11_mn``, ``.coefficient``, ``.converged``,
``.bracket``), ``.status`` and ``.message``.  f11 is in MN here, the unit of
the paper's Fig.6.  The Hopf curve is one of equilibria, sampled on a grid
of f11: its points have ``.speed_kmh``, ``.f11_mn``, ``.parameter``,
``.period`` (2π/ω) and ``.amplitude`` (0) but no multipliers or orbit, and
a GH point's ``.bracket`` is the pair of samples between which l1 changed
sign (the point itself is located by Brent's method to 1e-12 MN).
"""
from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np
from scipy.optimize import brentq

from . import linear
from .continuation import SpecialCycle
from .model import F11, SPEED, WheelsetModel, check_speed_range
from .numerics import hopf as generic_hopf
from .numerics import minaug, results
from .numerics.field import contract
from .numerics.normal_form import second_lyapunov_coefficient
from .numerics.palc import ContinuationSettings, ProgressBar
from .numerics.results import STATUS_LEFT_DOMAIN
from .units import check_range, kmh_to_ms, ms_to_kmh

KINDS = ("CPC", "LPPD", "GPD", "R1", "R2", "LPNS", "PDNS", "TP", "GH")
"""The codimension-2 points reported on curves (TP: a turning point of a curve in f11 or in the speed)."""


class SpeedF11Mixin:
    @property
    def speed_kmh(self) -> float:
        return ms_to_kmh(float(self.free[0]))

    @property
    def f11_mn(self) -> float:
        return float(self.free[1]) / 1e6


@dataclass(frozen=True)
class CurvePoint(SpeedF11Mixin, results.CurvePoint):
    """A point of a codimension-1 curve in (v, f11)."""


@dataclass(frozen=True)
class SpecialPoint(SpeedF11Mixin, results.SpecialCurvePoint):
    """A codimension-2 point on a curve in (v, f11)."""

    @property
    def turning_in(self) -> str | None:
        """For a TP: the parameter in which the curve turns ("speed" or "f11")."""
        return None if self.turning is None else ("speed", "f11")[self.turning]

    @property
    def bracket_kmh_mn(self):
        """The two ends of the location's bracket as (km/h, MN) pairs."""
        return tuple((ms_to_kmh(float(b[0])), float(b[1]) / 1e6) for b in self.bracket)


def _as(kind, point):
    return kind(**{f.name: getattr(point, f.name) for f in fields(point)})


def _check_box(f11_mn, name="f11_mn"):
    return check_range(f11_mn, name, "MN", "(0.2, 2.0)")


def describe(u_free) -> str:
    return f"v = {ms_to_kmh(u_free[0]):.4f} km/h, f11 = {u_free[1] / 1e6:.5f} MN"


def track(model: WheelsetModel, special_point: SpecialCycle, f11_mn, speed_kmh, *, step: float = 0.01,
          min_step: float = 1e-5, max_step: float = 0.1, max_points: int = 600, segments: int = 1,
          callback=None, progress: bool = True):
    """The curve of ``special_point``'s kind (LPC, PD or NS of cycles) in (v, f11), within the box."""
    if not isinstance(model, WheelsetModel):
        raise TypeError(f"model must be a WheelsetModel, got {type(model).__name__}")
    if not isinstance(special_point, SpecialCycle) or special_point.kind not in minaug.KINDS:
        raise ValueError(f"special_point must be an LPC, PD or NS point of continue_cycles, got {special_point!r:.80}")
    f_lo, f_hi = _check_box(f11_mn)
    v_lo, v_hi = check_speed_range(speed_kmh)
    here_f11 = float(special_point.orbit.parameters[F11]) / 1e6
    if not (f_lo <= here_f11 <= f_hi and v_lo <= special_point.speed_kmh <= v_hi):
        raise ValueError(f"the {special_point.kind} point at ({special_point.speed_kmh:.6g} km/h, {here_f11:.6g} MN) "
                         f"lies outside the box speed_kmh = [{v_lo:g}, {v_hi:g}], f11_mn = [{f_lo:g}, {f_hi:g}]")
    settings = ContinuationSettings(step=step, min_step=min_step, max_step=max_step, max_points=max_points)
    box = ((kmh_to_ms(v_lo), kmh_to_ms(v_hi)), (f_lo * 1e6, f_hi * 1e6))
    n = model.field.dim

    def label(u):
        return describe(u[n * segments + 1:n * segments + 3])

    bar = (lambda problem: ProgressBar(max_points, label, f"{special_point.kind} curve")) if progress else None
    curve = minaug.track(model.flow, special_point.kind, special_point.orbit, (SPEED, F11), box, segments=segments,
                         settings=settings, callback=callback, progress=bar, label=label)
    return results.Branch([_as(CurvePoint, p) for p in curve.points], [_as(SpecialPoint, s) for s in curve.special],
                          curve.status, curve.message)


def nearest_point(curve, speed_kmh: float, f11_mn: float) -> int:
    """The index of the point of ``curve`` nearest (``speed_kmh``, ``f11_mn``), by |Δv| (km/h) + |Δf11| (MN)."""
    return int(np.argmin([abs(p.speed_kmh - speed_kmh) + abs(p.f11_mn - f11_mn) for p in curve.points]))


def crossings(curve, *, f11_mn: float | None = None, speed_kmh: float | None = None) -> list[tuple[float, float]]:
    """Where a curve of ``track`` crosses the line f11 = ``f11_mn`` (or v = ``speed_kmh``): [(km/h, MN), ...].

    Each crossing is interpolated by cubics in the point index through the four points around it (the
    curve's steps are long where it is straight, so a chord can miss by a fraction of a km/h).
    """
    if (f11_mn is None) == (speed_kmh is None):
        raise ValueError("give exactly one of f11_mn and speed_kmh")
    xy = np.array([[p.speed_kmh, p.f11_mn] for p in curve.points])
    along, value = (1, f11_mn) if f11_mn is not None else (0, speed_kmh)
    out = [(float(x), float(y)) for x, y in xy[xy[:, along] == value]]  # points exactly on the line
    for i in np.flatnonzero((xy[:-1, along] - value) * (xy[1:, along] - value) < 0):
        window = np.arange(max(i - 1, 0), min(i + 3, len(xy)))
        fits = [np.polynomial.Polynomial.fit(window, xy[window, k], len(window) - 1) for k in (0, 1)]
        s = brentq(lambda t: fits[along](t) - value, i, i + 1)
        out.append((float(fits[0](s)), float(fits[1](s))))
    return out


@dataclass(frozen=True)
class HopfCurvePoint:
    """A Hopf point of O at one f11: the closed-form speed and the eigenvalue check."""

    speed_kmh: float
    f11_mn: float
    omega: float
    lyapunov: float
    """MATCONT's Re c1 (see ``numerics.normal_form``)."""
    numerical_speed_kmh: float
    """The speed where the eigenvalues of A0 cross the axis, located without the closed form."""

    @property
    def parameter(self) -> tuple[float, float]:
        """(speed in m/s, f11 in N), as on the curves of cycles."""
        return kmh_to_ms(self.speed_kmh), self.f11_mn * 1e6

    @property
    def period(self) -> float:
        """2π/ω (s): the period of the cycles born here."""
        return 2 * np.pi / self.omega

    @property
    def amplitude(self) -> float:
        """0: the cycles are born with zero amplitude."""
        return 0.0


@dataclass(frozen=True)
class GeneralisedHopf:
    kind: str
    speed_kmh: float
    f11_mn: float
    coefficient: float
    """MATCONT's second Lyapunov coefficient l2 = Re c2 (no 1/ω)."""
    coefficient_invariant: float
    """Kuznetsov's textbook l2 = Re c2 / ω."""
    converged: bool
    bracket: tuple
    """The two Hopf points (speed m/s, f11 N) between which l1 changed sign."""
    message: str = ""


def hopf_curve(model: WheelsetModel, f11_mn, samples: int = 121, progress: bool = True):
    """The Hopf curve of O in (v, f11) over ``f11_mn = (lo, hi)`` MN, with any generalised-Hopf point."""
    lo, hi = _check_box(f11_mn)
    if int(samples) != samples or samples < 3:
        raise ValueError(f"samples must be a whole number ≥ 3, got {samples!r}")
    base = model.parameters
    lam0, lam1, lam2 = (float(model.conicity.derivative(0.0, k)) for k in range(3))

    def closed_form(f11_n):
        return linear.bifurcation_speed(base.replace(f11=f11_n).coefficients, lam0)

    def hopf_at(f11_n, speed):
        p = model.parameter_vector(speed, f11_n)
        return generic_hopf.hopf_point_at(model.field, np.zeros(4), p, SPEED)

    bar = ProgressBar(samples, lambda f: f"f11 = {f:.4f} MN", "Hopf curve") if progress else None
    points, message = [], f"sampled f11 over [{lo:g}, {hi:g}] MN"
    for f in np.linspace(lo, hi, int(samples)):
        try:
            speed = closed_form(f * 1e6)
        except ValueError as err:
            message += f"; no Hopf point at f11 = {f:.6g} MN ({err})"
            continue
        bracket = (kmh_to_ms(ms_to_kmh(speed) * 0.9), kmh_to_ms(ms_to_kmh(speed) * 1.1))
        numerical = generic_hopf.locate_hopf(model.field, np.zeros(4), model.parameter_vector(bracket[0], f * 1e6),
                                             SPEED, bracket)
        point = hopf_at(f * 1e6, speed)
        points.append(HopfCurvePoint(ms_to_kmh(speed), float(f), point.omega, point.lyapunov,
                                     ms_to_kmh(numerical.parameter)))
        if bar:
            bar.update(f)
    if bar:
        bar.close()
    special = []
    for a, b in zip(points, points[1:]):
        if np.sign(a.lyapunov) != np.sign(b.lyapunov):
            special.append(_generalised_hopf(model, a.f11_mn, b.f11_mn, closed_form, hopf_at))
    return results.Branch(points, special, STATUS_LEFT_DOMAIN, message)


def _generalised_hopf(model, f_a, f_b, closed_form, hopf_at) -> GeneralisedHopf:
    """Locate l1 = 0 between two f11 values (MN) by Brent's method and compute l2 there."""
    def l1(f):
        return hopf_at(f * 1e6, closed_form(f * 1e6)).lyapunov

    bracket = tuple((closed_form(f * 1e6), f * 1e6) for f in (f_a, f_b))
    try:
        f = brentq(l1, f_a, f_b, xtol=1e-12)
    except (ValueError, RuntimeError) as err:
        return GeneralisedHopf("GH", np.nan, 0.5 * (f_a + f_b), np.nan, np.nan, False, bracket, f"not located: {err}")
    speed = closed_form(f * 1e6)
    p = model.parameter_vector(speed, f * 1e6)
    x0 = np.zeros(4)
    tensors = {k: model.field.derivative(x0, p, k) for k in (2, 3, 4, 5)}
    forms = [lambda *v, k=k: contract(tensors[k], *v) for k in (2, 3, 4, 5)]
    l2 = second_lyapunov_coefficient(model.field.jacobian(x0, p), *forms)
    omega = hopf_at(f * 1e6, speed).omega
    return GeneralisedHopf("GH", ms_to_kmh(speed), float(f), l2, l2 / omega, True, bracket)
