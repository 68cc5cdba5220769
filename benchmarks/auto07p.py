"""AUTO-07p (through PyPI's ``bifpy``) on the wheelset of eq.(26): the peer a user would pick instead.

Used by ``benchmarks/run.py`` (side-by-side timings) and ``tests/test_auto07p.py``
(an independent cross-check of the §5.1 special points).  Never our engine:
bifpy 0.3.0 cannot yet switch AUTO-07p onto cycles at a Hopf point (AUTO
itself can, with IPS = 2 from an HB label), so its periodic orbit starts
from one of ours, sampled over a period.

AUTO's unknowns are scaled: ``U = 1000·x`` (mm, mm/s, mrad, mrad/s), PAR(1)
the speed in m/s, PAR(2) = f11 in MN and PAR(11) the period.  With the
state in metres AUTO's relative norms are dominated by rounding and it
misses special points; with f11 in N its arclength goes into f11.
"""
from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

STATE_SCALE = 1e3
F11_SCALE = 1e6
KMH_PER_MS = 3.6


def available() -> bool:
    try:
        import bifpy.auto  # noqa: F401
    except ImportError:
        return False
    return True


def equations(model):
    """``func(u, par)`` of AUTO for a ``WheelsetModel`` with a Gaussian-sum conicity, in AUTO's scaling."""
    P = model.parameters
    S = STATE_SCALE
    a1, a2, a3, a5, a6 = P.a1, P.a2, P.a3, P.a5, P.a6
    c4 = 2.0 * F11_SCALE * P.b / (P.r0 * P.J)
    c7 = 2.0 * F11_SCALE * P.b ** 2 / P.J
    d1, d2 = model.delta1 / (P.m * S ** 2), model.delta2 / (P.m * S ** 4)
    terms = [(A, c * S, w * S) for A, c, w in model.conicity.terms]

    def func(u, par):
        u1, u2, u3, u4 = u[0], u[1], u[2], u[3]
        v, f11 = par[0], par[1]
        lam = sum(A * np.exp(-((u1 - c) / w) ** 2) for A, c, w in terms)
        return [u2,
                -a1 * u1 - a2 * lam * u1 - a3 * u2 / v + a3 * u3 - (d1 * u1 ** 3 + d2 * u1 ** 5),
                u4,
                -c4 * f11 * lam * u1 - a5 * u3 + a6 * lam * u3 - c7 * f11 * u4 / v]

    return func


@dataclass
class AutoBranch:
    special: list
    """(kind, speed km/h, period s) of the LP and PD points AUTO labelled, in order."""
    points: int
    seconds: float
    """Wall time of ``auto.run`` (AUTO's whole run: tracing, gfortran, the continuation, parsing)."""
    labelled: dict | None = None
    """AUTO's first LP and PD points by kind, to restart two-parameter loci from."""
    settings: dict | None = None
    func: object = None
    stpnt: object = None


def continue_cycles(model, start, speed_kmh=(100.0, 170.0), ntst: int = 80, ncol: int = 4,
                    tolerance: float = 1e-9) -> AutoBranch:
    """Continue AUTO's periodic orbits in the speed from our cycle ``start`` until ``speed_kmh[0]``."""
    from bifpy import auto

    S = STATE_SCALE
    f11 = model.parameters.f11 / F11_SCALE
    run = model.simulate(start.orbit.state, start.parameter, start.period, samples=801)
    v0, T0 = start.parameter, start.period

    def stpnt(u, par, t):
        par[0], par[1], par[10] = v0, f11, T0

    settings = dict(ips=auto.IPS_PERIODIC_ORBIT, ndim=4, npar=11, ntst=ntst, ncol=ncol, iad=3, ilp=1, isp=2,
                    mxbf=10, iads=1, itmx=9, itnw=7, nwtn=3, jac=1, iid=2, epsl=tolerance, epsu=tolerance,
                    epss=1e-7, a0=-1e300, a1=1e300, nmx=3000, npr=0, ds=0.01, dsmin=1e-6, dsmax=0.5,
                    rl0=(speed_kmh[0] - 1.0) / KMH_PER_MS, rl1=speed_kmh[1] / KMH_PER_MS)
    clock = time.perf_counter()
    result = auto.run(equations(model), stpnt, settings, icu=[1, auto.PERIOD_INDEX], dat=(run.t, (S * run.y).T),
                      transpile=True, jac=auto.AUTO_JACOBIAN, uzstop={1: speed_kmh[0] / KMH_PER_MS})
    seconds = time.perf_counter() - clock
    kinds = {auto.PointType.FOLD: "LPC", auto.PointType.PERIOD_DOUBLING: "PD"}
    points = result.branches[0].points
    special = [(kinds[p.point_type], p.parameters[0] * KMH_PER_MS, p.parameters[1])
               for p in points if p.point_type in kinds]
    labelled = {}
    for p in points:
        if p.point_type in kinds:
            labelled.setdefault(kinds[p.point_type], p)
    return AutoBranch(special, len(points), seconds, labelled, settings, equations(model), stpnt)


@dataclass
class AutoLocus:
    special: list
    """(AUTO's point type, speed km/h, f11 MN) of the labelled points of the locus."""
    points: int
    seconds: float
    """Wall time of the four ``auto.restart`` calls (two directions, each with AUTO's starting-data stage)."""


def locus(branch: AutoBranch, kind: str, speed_kmh=(80.0, 220.0), f11_mn=(0.2, 2.0)) -> AutoLocus:
    """The two-parameter locus (v, f11) of AUTO's first ``kind`` ("LPC" or "PD") point, in both directions, within
    the box; ISW = 2, which in AUTO takes a run that generates starting data and a run on the locus itself."""
    from bifpy import auto

    icu = [1, 2, auto.PERIOD_INDEX]
    settings = dict(branch.settings, nmx=3000, ds=0.01, dsmin=1e-6, dsmax=0.2, rl0=speed_kmh[0] / KMH_PER_MS,
                    rl1=speed_kmh[1] / KMH_PER_MS)
    stop = {2: [f11_mn[0] * 1e6 / F11_SCALE, f11_mn[1] * 1e6 / F11_SCALE]}
    special, count = [], 0
    clock = time.perf_counter()
    for direction in (1.0, -1.0):
        run = dict(settings, ds=direction * settings["ds"])
        start = auto.restart(branch.func, run, branch.labelled[kind], icu=icu, isw=2, stpnt=branch.stpnt,
                             uzstop=stop, transpile=True, jac=auto.AUTO_JACOBIAN)
        first = [p for p in start.branches[0].points if p.is_labeled][-1]
        result = auto.restart(branch.func, run, first, icu=icu, isw=2, stpnt=branch.stpnt, uzstop=stop,
                              transpile=True, jac=auto.AUTO_JACOBIAN)
        points = [p for b in result.branches for p in b.points]
        count += len(points)
        special += [(p.point_type.name, p.parameters[0] * KMH_PER_MS, p.parameters[1] * F11_SCALE / 1e6)
                    for p in points if p.is_labeled]
    return AutoLocus(special, count, time.perf_counter() - clock)
