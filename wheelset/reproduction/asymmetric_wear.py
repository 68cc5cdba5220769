"""*Asymmetric wear*: what a rolling-radius difference Δr₀ does to eq.(26) with eq.(27)'s conicity (the page shows
and checks these).

* ``offsets``: the offset equilibrium against the closed form of a constant conicity;
* ``hopf_scan``: the Hopf point of the offset equilibrium over Δr₀, and the two generalised Hopf points where
  Re c₁ = 0;
* ``routes``: the §5.1 route at several radius differences (each from its own Hopf point, to 8 mm);
* ``route_curves``: the fold LPC₂ and the flip curve through PD₁ and PD₂ in (v, Δr₀), with their turning points
  located (``Kind.TP``);
* ``flange_side``: which side a run from beside the equilibrium reaches 8 mm on first;
* ``attractors_at``: the attractor map's computation at named points, recomputed (the stored map draws the figure).
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from scipy.optimize import brentq

from .. import linear
from ..codim2 import track
from ..continuation import continue_cycles
from ..numerics import Kind
from ..numerics.dynamics.sweeps import forked_map
from ..units import mm_to_m
from . import attractor_map

__all__ = ["HopfScan", "ROUTE_OFFSETS_MM", "attractors_at", "flange_side", "hopf_scan", "lowest_large", "model",
           "offsets", "route_curves", "routes"]

HOPF_SPEEDS_KMH = (20.0, 400.0)
"""Where the Hopf point of the offset equilibrium is sought."""
ROUTE_OFFSETS_MM = (-0.5, -0.2, 0.0, 0.1, 0.2, 0.5)
CURVE_BOX = dict(speed_kmh=(100.0, 200.0), radius_difference_mm=(-1.0, 1.0))


def model():
    """Eq.(26) with eq.(27)'s conicity (the attractor map's model: one per process)."""
    return attractor_map.model()


def offsets(offsets_mm, speed_kmh: float = 120.0) -> list[dict]:
    """At each Δr₀ (mm): the equilibrium (by Newton, ``model.equilibrium``) and the closed form of a constant
    conicity λ ≡ λ(0) (``linear.offset_equilibrium``)."""
    wheelset = model()
    a, lam0 = wheelset.parameters.coefficients, wheelset.lambda0
    rows = []
    for offset_mm in offsets_mm:
        x = wheelset.equilibrium(speed_kmh=speed_kmh, radius_difference_mm=offset_mm)
        y_linear, _ = linear.offset_equilibrium(a, lam0, mm_to_m(offset_mm))
        rows.append({"offset_mm": offset_mm, "state": x, "y_linear": y_linear, "ratio": -x[0] / mm_to_m(offset_mm),
                     "conicity": wheelset.conicity(x[0])})
    return rows


def small_offset_ratio() -> float:
    """−y/Δr₀ for a vanishing radius difference, from the closed form (the slope at Δr₀ = 0)."""
    wheelset = model()
    return -linear.offset_equilibrium(wheelset.parameters.coefficients, wheelset.lambda0, 1e-9)[0] / 1e-9


@dataclass(frozen=True)
class HopfScan:
    offsets_mm: np.ndarray
    hopfs: list
    generalised: list
    """The Hopf points where Re c₁ = 0 (located by Brent's method in Δr₀ to 1e-7 mm)."""

    @property
    def speeds_kmh(self) -> np.ndarray:
        return np.array([h.speed_kmh for h in self.hopfs])

    @property
    def lyapunov(self) -> np.ndarray:
        return np.array([h.lyapunov for h in self.hopfs])


@lru_cache(maxsize=1)
def hopf_scan(count: int = 41) -> HopfScan:
    """The Hopf point at ``count`` radius differences over ±1 mm, and the generalised Hopf points between."""
    wheelset = model()
    grid = np.linspace(-1.0, 1.0, count)

    def hopf(d):
        return wheelset.hopf(radius_difference_mm=d, speed_kmh=HOPF_SPEEDS_KMH)
    hopfs = [hopf(d) for d in grid]
    values = np.array([h.lyapunov for h in hopfs])
    changes = np.flatnonzero(np.sign(values[:-1]) != np.sign(values[1:]))
    generalised = [hopf(brentq(lambda d: hopf(d).lyapunov, grid[i], grid[i + 1], xtol=1e-7)) for i in changes]
    return HopfScan(grid, hopfs, generalised)


@lru_cache(maxsize=None)
def routes(offsets_mm=ROUTE_OFFSETS_MM) -> dict:
    """Δr₀ (mm) → (its Hopf point, the cycles from it to 8 mm), computed on the machine's cores."""
    wheelset = model()

    def route(offset_mm):
        hopf = wheelset.hopf(radius_difference_mm=offset_mm, speed_kmh=HOPF_SPEEDS_KMH)
        return hopf, continue_cycles(wheelset, hopf, speed_kmh=(100.0, 220.0), max_amplitude=0.008, progress=False)
    return dict(zip(offsets_mm, forked_map(route, offsets_mm, workers=2)))


def lowest_large(branch, large: float = 0.004) -> float:
    """The lowest speed (km/h) at which ``branch`` has a stable cycle larger than ``large`` (m)."""
    return min(p.speed_kmh for p in branch.points if p.stable and p.amplitude > large)


@lru_cache(maxsize=1)
def route_curves() -> tuple:
    """(the fold curve through LPC₂, the flip curve through PD₂) of the symmetric-wear route in (v, Δr₀), side by
    side.  The flip curve is closed and passes PD₁ too; started at PD₂ it meets its top, a turning point in Δr₀ a
    little above 0, before it closes."""
    route = routes()[0.0][1]
    starts = [route.of_kind(Kind.LPC)[1], route.of_kind(Kind.PD)[1]]
    return tuple(forked_map(lambda s: track(model(), s, progress=False, **CURVE_BOX), starts, workers=2))


def turning_points(curve, which: int) -> list:
    """The curve's turning points in its parameter ``which`` (0: the speed, 1: Δr₀)."""
    return [s for s in curve.of_kind(Kind.TP) if s.turning == which]


def flange_side(offset_mm: float, speed_kmh: float = 150.0, kick: float = 1e-4):
    """(the time, the y) at which a run from ``kick`` (m) beside the equilibrium first reaches |y| = 8 mm, and the
    equilibrium."""
    wheelset = model()
    rest = wheelset.equilibrium(speed_kmh=speed_kmh, radius_difference_mm=offset_mm)
    run = wheelset.simulate(rest + np.array([kick, 0.0, 0.0, 0.0]), speed_kmh=speed_kmh,
                            radius_difference_mm=offset_mm, t_end=20.0, max_displacement=attractor_map.BOUND)
    if run.status != 1:
        raise RuntimeError(f"the run at {speed_kmh} km/h, Δr₀ = {offset_mm} mm did not reach 8 mm in 20 s")
    return run.t_events[0][0], run.y_events[0][0][0], rest


def attractors_at(points) -> dict:
    """(speed km/h, Δr₀ mm) → the attractor map's row there, recomputed (``attractor_map.attractor_at``) on the
    machine's cores."""
    points = list(points)
    return dict(zip(points, forked_map(lambda point: attractor_map.attractor_at(*point), points, workers=2)))
