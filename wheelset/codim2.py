"""Codimension-2 bifurcations of the wheelset: curves in two parameters (§5.2, Fig.6, Fig.7); units at this edge.

``track(model, special_point, speed_kmh=(lo, hi), f11_mn=(lo, hi))``
continues the curve of folds (LPC), flips (PD) or tori (NS) of cycles
through a special point of a branch from ``continuation.continue_cycles``,
in both directions, until each end leaves the box, the curve closes, its
cycles shrink to an equilibrium, or a step fails (``numerics.codim2.tracking``).
The two free parameters are the two keywords given, in their order: any
two of ``speed_kmh`` (km/h), ``f11_mn`` (MN), ``radius_difference_mm`` (mm)
and the conicity's shape parameters, by name (dimensionless, e.g.
``epsilon=(0, 1)``).

``hopf_curve(model, f11_mn=(lo, hi))`` samples the Hopf curve of the
trivial equilibrium from the closed form eq.(8) (a4 and a7 are proportional
to f11), each point checked against the eigenvalues, with any
generalised-Hopf point (``Kind.GH``, l1 = 0) located and its second
Lyapunov coefficient.

Every point has ``.speed_kmh``, ``.speed`` (m/s), ``.f11_mn`` and ``.f11`` (N), whatever pair is free.
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from scipy.optimize import brentq

from . import linear
from .continuation import SpecialCycle, progress_bar
from .model import F11, RADIUS_DIFFERENCE, SPEED, SpeedAndCreep, WheelsetModel
from .numerics.equilibria import hopf as generic_hopf
from .numerics.core.checks import interval, whole
from .numerics.codim2.curves import FlipCurveProblem, FoldCurveProblem
from .numerics.core.errors import NumericsError
from .numerics.continuation.events import ParameterValue
from .numerics.core.kinds import Kind
from .numerics.equilibria.normal_form import second_lyapunov_coefficient
from .numerics.periodic.cycle_points import CurvePoint as GenericCurvePoint, SpecialCurvePoint
from .numerics.continuation.results import Branch, Status, recast
from .numerics.continuation.settings import ContinuationSettings
from .numerics.fields.tensors import contract
from .numerics.codim2.torus import TorusCurveProblem
from .numerics.codim2.tracking import DEFAULT_SETTINGS
from .numerics.codim2.tracking import track as track_curve
from .units import (f11_range, keywords_only, kmh_to_ms, m_to_mm, mm_to_m, mn_to_n, ms_to_kmh, n_to_mn,
                    radius_difference_range, speed_range)

__all__ = ["CurvePoint", "GeneralisedHopf", "HopfCurvePoint", "SpecialPoint", "crossings", "hopf_curve",
           "nearest_point", "track"]

CURVES = {Kind.LPC: FoldCurveProblem, Kind.PD: FlipCurveProblem, Kind.NS: TorusCurveProblem}
"""The curve followed through a special point of each kind."""


@dataclass(frozen=True, repr=False)
class CurvePoint(SpeedAndCreep, GenericCurvePoint):
    """A point of a codimension-1 curve in two parameters."""


@dataclass(frozen=True, repr=False)
class SpecialPoint(SpeedAndCreep, SpecialCurvePoint):
    """A codimension-2 point on a curve in two parameters."""

    keywords: tuple = ()
    """The keywords of the curve's two free parameters (e.g. ("speed_kmh", "f11_mn"))."""

    @property
    def turning_in(self) -> str | None:
        """For a TP: the keyword of the parameter in which the curve turns."""
        return None if self.turning is None else self.keywords[self.turning]

    def _bracket(self, keyword: str, convert):
        if keyword not in self.keywords:
            raise ValueError(f"{keyword} is not free on this curve (its free parameters: {self.keywords})")
        k = self.keywords.index(keyword)
        return tuple(convert(float(end[k])) for end in self.bracket)

    @property
    def bracket_kmh(self) -> tuple[float, float]:
        """The speeds (km/h) at the two ends of the location's final bracket."""
        return self._bracket("speed_kmh", ms_to_kmh)

    @property
    def bracket_f11_mn(self) -> tuple[float, float]:
        """The values of f11 (MN) at the two ends of the location's final bracket."""
        return self._bracket("f11_mn", n_to_mn)


def free_parameters(model: WheelsetModel, ranges: dict) -> tuple[tuple[int, int], tuple, tuple]:
    """The two free parameters named by the keywords of ``ranges``: (indices, bounds in SI, keywords)."""
    if len(ranges) != 2:
        raise TypeError(f"a curve has two free parameters: give exactly two ranges among speed_kmh=, f11_mn=, "
                        f"radius_difference_mm= and the conicity's shape parameters {sorted(model.shape_parameters)}; "
                        f"got {sorted(ranges)}")
    known = {"speed_kmh": (SPEED, speed_range), "f11_mn": (F11, f11_range),
             "radius_difference_mm": (RADIUS_DIFFERENCE, radius_difference_range)}
    known |= {name: (index, lambda value, name=name: interval(value, name)) for name, index in
              model.shape_parameters.items()}
    unknown = set(ranges) - set(known)
    if unknown:
        raise TypeError(f"unknown range {sorted(unknown)[0]}=: the free parameters of a curve are speed_kmh=, "
                        f"f11_mn=, radius_difference_mm= or a shape parameter of the conicity ({sorted(model.shape_parameters) or 'none'})")
    indices = tuple(known[keyword][0] for keyword in ranges)
    bounds = tuple(known[keyword][1](value) for keyword, value in ranges.items())
    return indices, bounds, tuple(ranges)


def _label(model, indices, keywords, segments: int):
    names = {SPEED: lambda v: f"v = {ms_to_kmh(v):.4f} km/h", F11: lambda f: f"f11 = {n_to_mn(f):.5f} MN",
             RADIUS_DIFFERENCE: lambda d: f"Δr0 = {m_to_mm(d):.4f} mm"}

    def label(u):
        n = model.field.dim * segments
        values = u[n + 1:n + 3]
        return ", ".join(names[i](v) if i in names else f"{k} = {v:.6g}" for i, k, v in zip(indices, keywords, values))
    return label


CONVERSIONS = {"speed_kmh": kmh_to_ms, "f11_mn": mn_to_n, "radius_difference_mm": mm_to_m}
"""From the unit a keyword says to the field's SI value (a shape parameter is dimensionless)."""


def _user_points(user_points: dict, keywords, indices) -> tuple:
    """``events.ParameterValue`` for each value of ``user_points = {keyword: values}`` (in the keyword's unit)."""
    unknown = set(user_points) - set(keywords)
    if unknown:
        raise TypeError(f"user_points names {sorted(unknown)}, which is not free on this curve (free: {keywords})")
    return tuple(ParameterValue(int(indices[keywords.index(k)]), CONVERSIONS.get(k, float)(v))
                 for k, values in user_points.items() for v in np.atleast_1d(values))


@keywords_only("speed_kmh", "f11_mn", keep=2)
def track(model: WheelsetModel, special_point: SpecialCycle, *, settings: ContinuationSettings | None = None,
          segments: int = 1, progress: bool | None = None, callback=None, user_points: dict | None = None,
          **ranges) -> Branch:
    """The curve of ``special_point``'s kind (LPC, PD or NS of cycles) in the two parameters of ``ranges``.

    ``user_points = {keyword: values}`` marks where the curve passes those values (``Kind.UZ``, as AUTO's
    UZR), e.g. ``user_points={"f11_mn": (1.0, 1.8)}``: points to compare with another code.
    """
    if not isinstance(model, WheelsetModel):
        raise TypeError(f"model must be a WheelsetModel, got {type(model).__name__}")
    if not isinstance(special_point, SpecialCycle) or special_point.kind not in CURVES:
        raise ValueError(f"special_point must be an LPC, PD or NS point of continue_cycles, got {special_point!r:.80}")
    indices, bounds, keywords = free_parameters(model, ranges)
    here = special_point.orbit.parameters[list(indices)]
    if not all(lo <= v <= hi for v, (lo, hi) in zip(here, bounds)):
        raise ValueError(f"the {special_point.kind} point at {special_point.where()} lies outside the box "
                         + ", ".join(f"{k} = {ranges[k]}" for k in keywords))
    settings = settings or DEFAULT_SETTINGS
    label = _label(model, indices, keywords, segments)
    bar = progress_bar(progress, settings.max_points, label, f"{special_point.kind} curve")
    curve = track_curve(CURVES[special_point.kind], model.flow, special_point.orbit, indices, bounds,
                        settings=settings, segments=segments, callback=callback, progress=bar, label=label,
                        events=_user_points(user_points or {}, keywords, indices))
    curve.points = [recast(p, CurvePoint) for p in curve.points]
    curve.special = [replace(recast(s, SpecialPoint), keywords=keywords) for s in curve.special]
    return curve


def nearest_point(curve, speed_kmh: float, f11_mn: float) -> int:
    """The index of the point of ``curve`` nearest (``speed_kmh``, ``f11_mn``), by ``|Δv|`` (km/h) + ``|Δf11|`` (MN)."""
    return int(np.argmin([abs(p.speed_kmh - speed_kmh) + abs(p.f11_mn - f11_mn) for p in curve.points]))


def crossings(curve, *, f11_mn: float | None = None, speed_kmh: float | None = None) -> list[tuple[float, float]]:
    """Where a curve crosses the line f11 = ``f11_mn`` (or v = ``speed_kmh``): [(km/h, MN), ...].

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


@dataclass(frozen=True, repr=False)
class HopfCurvePoint(SpeedAndCreep):
    """A Hopf point of O at one f11: the closed-form speed, checked by the eigenvalues."""

    parameters: np.ndarray
    """The full parameter vector at the point (the speed of eq.(8))."""
    omega: float
    lyapunov: float
    """MATCONT's Re c1 (see ``numerics.equilibria.normal_form``)."""
    numerical_speed: float
    """The speed (m/s) where the eigenvalues of A0 cross the axis, located without the closed form."""
    eigenvalues: np.ndarray
    """The eigenvalues of A0 at the point."""

    @property
    def numerical_speed_kmh(self) -> float:
        return ms_to_kmh(self.numerical_speed)

    @property
    def period(self) -> float:
        """2π/ω (s): the period of the cycles born here."""
        return 2 * np.pi / self.omega

    @property
    def amplitude(self) -> float:
        """0: the cycles are born with zero amplitude."""
        return 0.0

    @property
    def multipliers(self) -> np.ndarray:
        """e^{λT}, T = 2π/ω: the Floquet multipliers the cycles born here start with (the critical pair at 1)."""
        return np.exp(self.eigenvalues * self.period)

    @property
    def stable(self) -> bool:
        """Every eigenvalue but the critical pair ±iω in the left half-plane."""
        others = sorted(self.eigenvalues, key=lambda mu: abs(mu.real))[2:]
        return bool(all(mu.real < 0 for mu in others))

    def __repr__(self) -> str:
        return f"HopfCurvePoint({self.where()}, Re c1 = {self.lyapunov:.6g})"


@dataclass(frozen=True, repr=False)
class GeneralisedHopf(SpeedAndCreep):
    """A generalised Hopf (Bautin) point on the Hopf curve: l1 = 0."""

    parameters: np.ndarray
    coefficient: float
    """MATCONT's second Lyapunov coefficient l2 = Re c2 (no 1/ω)."""
    coefficient_invariant: float
    """Kuznetsov's textbook l2 = Re c2 / ω."""
    converged: bool
    bracket: tuple
    """The (speed m/s, f11 N) of the two Hopf points between which l1 changed sign."""
    message: str = ""
    kind: Kind = Kind.GH

    @property
    def bracket_kmh(self) -> tuple[float, float]:
        return tuple(ms_to_kmh(v) for v, _ in self.bracket)

    @property
    def bracket_f11_mn(self) -> tuple[float, float]:
        return tuple(n_to_mn(f) for _, f in self.bracket)

    def __repr__(self) -> str:
        return f"GeneralisedHopf({self.where()}, l2 = {self.coefficient:.6g})"


@keywords_only("f11_mn", keep=1)
def hopf_curve(model: WheelsetModel, *, f11_mn, samples: int = 121, progress: bool | None = None) -> Branch:
    """The Hopf curve of O in (v, f11), sampled at ``samples`` values over ``f11_mn = (lo, hi)`` MN, with any
    generalised-Hopf point located between two samples."""
    lo, hi = f11_range(f11_mn)
    samples = whole(samples, "samples", minimum=3)
    lam0 = float(model.conicity.derivative(0.0, 0))

    def closed_form(f11):
        return linear.bifurcation_speed(model.parameters.replace(f11=f11).coefficients, lam0)

    bar = progress_bar(progress, samples, lambda f: f"f11 = {n_to_mn(f):.4f} MN", "Hopf curve")
    points, message = [], f"sampled {samples} values of f11 over [{n_to_mn(lo):g}, {n_to_mn(hi):g}] MN"
    for f11 in np.linspace(lo, hi, samples):
        try:
            speed = closed_form(f11)
        except ValueError as err:
            message += f"; no Hopf point at f11 = {n_to_mn(f11):.6g} MN ({err})"
            continue
        p = model.parameter_vector(speed=speed, f11=f11)
        numerical = generic_hopf.locate_hopf(model.field, np.zeros(4), model.parameter_vector(speed=0.9 * speed,
                                             f11=f11), SPEED, (0.9 * speed, 1.1 * speed))
        point = generic_hopf.hopf_point_at(model.field, np.zeros(4), p, SPEED)
        points.append(HopfCurvePoint(p, point.omega, point.lyapunov, numerical.parameter,
                                     np.linalg.eigvals(model.field.jacobian(np.zeros(4), p))))
        if bar:
            bar.update(f11)
    if bar:
        bar.close()
    special = [_generalised_hopf(model, a.f11, b.f11, closed_form) for a, b in zip(points, points[1:])
               if np.sign(a.lyapunov) != np.sign(b.lyapunov)]
    return Branch(points, special, Status.COMPLETED, message, problem="the Hopf curve of O, sampled in f11")


def _generalised_hopf(model, f_a, f_b, closed_form) -> GeneralisedHopf:
    """Locate l1 = 0 between two f11 values (N) by Brent's method and compute l2 there."""
    def at(f11):
        return model.parameter_vector(speed=closed_form(f11), f11=f11)

    def l1(f11):
        return generic_hopf.hopf_point_at(model.field, np.zeros(4), at(f11), SPEED).lyapunov

    bracket = tuple((closed_form(f), f) for f in (f_a, f_b))
    try:
        f = brentq(l1, f_a, f_b, xtol=1e-6)
    except (ValueError, RuntimeError, NumericsError) as err:  # brentq raises RuntimeError
        return GeneralisedHopf(at(0.5 * (f_a + f_b)), np.nan, np.nan, False, bracket, f"not located: {err}")
    p, x0 = at(f), np.zeros(4)
    tensors = {k: model.field.derivative(x0, p, k) for k in (2, 3, 4, 5)}
    forms = [lambda *v, k=k: contract(tensors[k], *v) for k in (2, 3, 4, 5)]
    l2 = second_lyapunov_coefficient(model.field.jacobian(x0, p), *forms)
    omega = generic_hopf.hopf_point_at(model.field, x0, p, SPEED).omega
    return GeneralisedHopf(p, l2, l2 / omega, True, bracket)
