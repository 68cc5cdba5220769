"""AUTO-07p (through PyPI's ``bifpy``): the peer a user would pick instead, for cross-checks and timings.

Used by ``benchmarks/run.py`` (side-by-side timings), ``tests/test_auto07p.py`` (the §5.1 special points)
and ``tests/test_user_model.py`` (a Rössler system driven through the generic API).  Never our engine:
bifpy 0.3.0 cannot yet switch AUTO-07p onto cycles at a Hopf point (AUTO itself can, with IPS = 2 from an
HB label), so its periodic orbits start from one of ours, sampled over a period (``periodic_orbits``), and
its loci of folds and flips restart from its own labelled points with ISW = 2 (``locus``).

The generic part takes any right-hand side ``func(u, par)`` in AUTO's numbering (``par[0]`` is PAR(1),
``par[10]`` = PAR(11) the period).  The wheelset's is scaled: ``U = 1000·x`` (mm, mm/s, mrad, mrad/s),
PAR(1) the speed in m/s and PAR(2) = f11 in MN.  With the state in metres AUTO's relative norms are
dominated by rounding and it misses special points; with f11 in N its arclength goes into f11.
"""
from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from wheelset.units import MM_PER_M, N_PER_MN, kmh_to_ms, ms_to_kmh, n_to_mn

STATE_SCALE = MM_PER_M
"""AUTO's wheelset state is in mm (and mrad)."""
PERIOD = 11
"""AUTO's PAR index of the period."""
KINDS = {"FOLD": "LPC", "PERIOD_DOUBLING": "PD"}
"""AUTO's point types by our labels of special points of cycles."""
EQUILIBRIUM_KINDS = {"FOLD": "LP", "HOPF_BIFURCATION": "H", "BRANCH_POINT": "BP"}
"""AUTO's point types by our labels of special points of equilibria."""


def available() -> bool:
    try:
        import bifpy.auto  # noqa: F401
    except ImportError:
        return False
    return True


@dataclass
class AutoBranch:
    special: list
    """(our label, PAR value of the continued parameter, period) of the folds and flips AUTO labelled, in order."""
    points: int
    seconds: float
    """Wall time of ``auto.run`` (AUTO's whole run: tracing, gfortran, the continuation, parsing)."""
    labelled: dict
    """AUTO's first fold and flip by our label, to restart loci from."""
    settings: dict
    func: object
    stpnt: object


@dataclass
class AutoLocus:
    special: list
    """(AUTO's point type, the values of the two continued PARs) of the labelled points of the locus."""
    points: int
    seconds: float
    """Wall time of the four ``auto.restart`` calls (two directions, each with AUTO's starting-data stage)."""


def periodic_orbits(func, parameters, free: int, times, states, bounds, *, ntst: int = 80, ncol: int = 4,
                    tolerance: float = 1e-9, stop=None, uzr=None, nmx: int = 3000, kinds=None,
                    ds: float = 0.01) -> AutoBranch:
    """AUTO's branch of cycles of ``func`` in PAR(``free``) (1-based) from one orbit sampled at ``times`` over a
    period (``states``: one row per time), at the PARs ``parameters`` (PAR(1), PAR(2), ...; the period is the
    last time), within ``bounds`` of PAR(``free``); ``stop``: AUTO's UZSTOP, ``uzr``: its UZR (points labelled
    where a PAR, the period PAR(11) included, takes given values); ``kinds``: the point types reported, by our
    labels (default ``KINDS``; ``{"TORUS": "NS", "USER_SPECIFIED_VALUE": "UZ"}`` add tori and user points);
    ``ds``: AUTO's first step, its sign the direction."""
    from bifpy import auto

    values, period = [float(v) for v in parameters], float(times[-1])

    def stpnt(u, par, t):
        for k, value in enumerate(values):
            par[k] = value
        par[PERIOD - 1] = period

    settings = dict(ips=auto.IPS_PERIODIC_ORBIT, ndim=np.shape(states)[1], npar=PERIOD, ntst=ntst, ncol=ncol,
                    iad=3, ilp=1, isp=2, mxbf=10, iads=1, itmx=9, itnw=7, nwtn=3, jac=1, iid=2, epsl=tolerance,
                    epsu=tolerance, epss=1e-7, a0=-1e300, a1=1e300, nmx=nmx, npr=0, ds=ds, dsmin=1e-6,
                    dsmax=0.5, rl0=bounds[0], rl1=bounds[1])
    clock = time.perf_counter()
    result = auto.run(func, stpnt, settings, icu=[free, auto.PERIOD_INDEX], dat=(np.asarray(times),
                      np.asarray(states)), transpile=True, jac=auto.AUTO_JACOBIAN, uzstop=stop, uzr=uzr)
    seconds = time.perf_counter() - clock
    points = result.branches[0].points
    kinds = KINDS if kinds is None else kinds
    special = [(kinds[p.point_type.name], p.parameters[0], p.all_parameters[PERIOD - 1])
               for p in points if p.point_type.name in kinds]
    labelled = {}
    for p in points:
        if p.point_type.name in kinds:
            labelled.setdefault(kinds[p.point_type.name], p)
    return AutoBranch(special, len(points), seconds, labelled, settings, func, stpnt)


def locus(branch: AutoBranch, kind: str, free: tuple[int, int], bounds, uzr=None, nmx: int = 3000) -> AutoLocus:
    """The locus in PAR(``free[0]``), PAR(``free[1]``) of AUTO's first ``kind`` ("LPC" or "PD") point, in both
    directions, within ``bounds`` (one pair per PAR); ISW = 2, which in AUTO takes a run that generates starting
    data and a run on the locus itself.  ``uzr``: AUTO's UZR (user points labelled on the way)."""
    from bifpy import auto

    icu = [free[0], free[1], auto.PERIOD_INDEX]
    settings = dict(branch.settings, nmx=nmx, ds=0.01, dsmin=1e-6, dsmax=0.2, rl0=bounds[0][0], rl1=bounds[0][1])
    stop = {free[1]: list(bounds[1])}
    special, count = [], 0
    clock = time.perf_counter()
    for direction in (1.0, -1.0):
        run = dict(settings, ds=direction * settings["ds"])
        options = dict(icu=icu, isw=2, stpnt=branch.stpnt, uzstop=stop, uzr=uzr, transpile=True,
                       jac=auto.AUTO_JACOBIAN)
        start = auto.restart(branch.func, run, branch.labelled[kind], **options)
        first = [p for p in start.branches[0].points if p.is_labeled][-1]
        result = auto.restart(branch.func, run, first, **options)
        points = [p for b in result.branches for p in b.points]
        count += len(points)
        special += [(p.point_type.name, tuple(p.parameters[:2])) for p in points if p.is_labeled]
    return AutoLocus(special, count, time.perf_counter() - clock)


# --- the wheelset ------------------------------------------------------------------------------------------------

def equations(model):
    """``func(u, par)`` of AUTO for a ``WheelsetModel`` with a Gaussian-sum conicity, in AUTO's scaling."""
    P = model.parameters
    S = STATE_SCALE
    a1, a2, a3, a5, a6 = P.a1, P.a2, P.a3, P.a5, P.a6
    c4 = 2.0 * N_PER_MN * P.b / (P.r0 * P.J)  # par[1] is f11 in MN
    c7 = 2.0 * N_PER_MN * P.b ** 2 / P.J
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


def continue_cycles(model, start, speed_kmh=(100.0, 170.0), ntst: int = 80, ncol: int = 4,
                    tolerance: float = 1e-9, nmx: int = 3000) -> AutoBranch:
    """Continue AUTO's periodic orbits of the wheelset in the speed from our cycle ``start`` until ``speed_kmh[0]``;
    the special points' speeds in km/h."""
    run = model.simulate(start.orbit.state, speed=start.speed, t_end=start.period, samples=801)
    low, high = (kmh_to_ms(v) for v in speed_kmh)
    branch = periodic_orbits(equations(model), [start.speed, n_to_mn(model.parameters.f11)], 1, run.t,
                             (STATE_SCALE * run.y).T, (low - kmh_to_ms(1.0), high), ntst=ntst, ncol=ncol,
                             tolerance=tolerance, stop={1: low}, nmx=nmx)
    branch.special = [(kind, ms_to_kmh(v), period) for kind, v, period in branch.special]
    return branch


def wheelset_locus(branch: AutoBranch, kind: str, speed_kmh=(80.0, 220.0), f11_mn=(0.2, 2.0), uzr=None,
                   nmx: int = 3000) -> AutoLocus:
    """The locus (v, f11) of AUTO's first ``kind`` point of the wheelset's branch, in km/h and MN (``uzr``: AUTO's
    user points, ``{2: [f11 in MN, ...]}``)."""
    curve = locus(branch, kind, (1, 2), (tuple(kmh_to_ms(v) for v in speed_kmh), tuple(f11_mn)), uzr=uzr, nmx=nmx)
    curve.special = [(name, (ms_to_kmh(v), f)) for name, (v, f) in curve.special]
    return curve


def equilibria(func, parameters, free: int, state, bounds, *, tolerance: float = 1e-10, nmx: int = 2000,
               ds: float = 0.01, dsmax: float = 0.05) -> AutoBranch:
    """AUTO's branch of equilibria of ``func`` in PAR(``free``) (1-based) from the equilibrium ``state`` at the PARs
    ``parameters``, within ``bounds`` of PAR(``free``); its labelled folds, Hopf and branch points as
    (our label, PAR value)."""
    from bifpy import auto

    values, start = [float(v) for v in parameters], [float(v) for v in state]

    def stpnt(u, par, t):
        for k, value in enumerate(start):
            u[k] = value
        for k, value in enumerate(values):
            par[k] = value

    settings = dict(ips=auto.IPS_EQUILIBRIUM, ndim=len(start), npar=max(len(values), 1), ilp=1, isp=1, isw=1,
                    mxbf=10, itmx=9, itnw=7, nwtn=3, jac=1, epsl=tolerance, epsu=tolerance, epss=1e-9, a0=-1e300,
                    a1=1e300, nmx=nmx, npr=0, ds=ds, dsmin=1e-7, dsmax=dsmax, rl0=bounds[0], rl1=bounds[1])
    clock = time.perf_counter()
    result = auto.run(func, stpnt, settings, icu=[free], transpile=True, jac=auto.AUTO_JACOBIAN)
    seconds = time.perf_counter() - clock
    points = [p for b in result.branches for p in b.points]
    special = [(EQUILIBRIUM_KINDS[p.point_type.name], p.parameters[0]) for p in points
               if p.point_type.name in EQUILIBRIUM_KINDS]
    labelled = {}
    for p in points:
        if p.point_type.name in EQUILIBRIUM_KINDS:
            labelled.setdefault(EQUILIBRIUM_KINDS[p.point_type.name], p)
    return AutoBranch(special, len(points), seconds, labelled, settings, func, stpnt)


def equilibrium_locus(branch: AutoBranch, kind: str, free: tuple[int, int], bounds, nmx: int = 2000) -> AutoLocus:
    """The locus in PAR(``free[0]``), PAR(``free[1]``) of AUTO's first ``kind`` ("LP" or "H") point of a branch of
    equilibria (``equilibria``), in both directions, within ``bounds`` (one pair per PAR); ISW = 2.  Its labelled
    points as (AUTO's point type, the two PARs)."""
    from bifpy import auto

    stop = {free[1]: list(bounds[1])}
    special, count = [], 0
    clock = time.perf_counter()
    for direction in (1.0, -1.0):
        run = dict(branch.settings, nmx=nmx, ds=direction * 0.01, dsmax=0.05, rl0=bounds[0][0], rl1=bounds[0][1])
        result = auto.restart(branch.func, run, branch.labelled[kind], icu=list(free), isw=2, stpnt=branch.stpnt,
                              uzstop=stop, transpile=True, jac=auto.AUTO_JACOBIAN)
        points = [p for b in result.branches for p in b.points]
        count += len(points)
        special += [(p.point_type.name, tuple(p.all_parameters[k - 1] for k in free)) for p in points
                    if p.is_labeled and p.point_type.name not in ("REGULAR", "END_POINT", "USER_SPECIFIED_VALUE")]
    return AutoLocus(special, count, time.perf_counter() - clock)
