"""How the paper's normal-form coefficients of cycles depend on MATCONT's conventions and mesh (chapters 5, 5.2).

Each function evaluates MATCONT's own formulas (``numerics.periodic.matcont``, on the
collocation of ``numerics.periodic.collocation``) on our cycles, for several meshes,
beside our invariant coefficients and the paper's values, and returns a
``tables.Table`` together with the numbers for the notebook's asserts.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..codim2 import nearest_point
from ..numerics.fields import examples
from ..numerics.periodic import cycles, matcont
from ..numerics.periodic.collocation import Mesh
from ..numerics.fields.flow import Flow
from ..numerics.core.kinds import Kind
from ..numerics.continuation.settings import ContinuationSettings
from ..numerics.periodic.shooting import Shooting
from . import registry
from .numbers import codim2_point, paper_curve, paper_model, special_point
from .tables import Table

MESHES = (10, 20, 40, 80)
"""Numbers of mesh intervals (NTST) compared, each with NCOL = 4 (MATCONT's default)."""


@dataclass
class Comparison:
    table: Table
    values: dict


def fold_by_mesh(parameters="paper") -> Comparison:
    """b of LPC1 and LPC2: ours, MATCONT's ``nf_LPC`` on each mesh, the paper's."""
    model = paper_model("B27", None, parameters)
    numbers = registry.load()
    values = {}
    rows = []
    for k in (1, 2):
        point = special_point(Kind.LPC, k, parameters)
        by_mesh = {ntst: matcont.fold(model.flow, point.orbit, Mesh(ntst, 4)) for ntst in MESHES}
        paper = numbers[f"s51.lpc{k}.coefficient"].value
        values[k] = dict(ours=point.coefficient, paper=paper, matcont=by_mesh)
        rows.append((f"LPC{'₁₂'[k - 1]}", f"{point.coefficient:.7g}", *(f"{by_mesh[n]:.7g}" for n in MESHES),
                     f"{paper:.9g}"))
    headers = ("point", "ours (shooting)", *(f"MATCONT, NTST = {n}" for n in MESHES), "paper")
    return Comparison(Table(headers, rows, numeric=tuple(range(1, len(headers)))), values)


def flip_of_exact_system(c: float = 0.7) -> Comparison:
    """The flip of ``examples.exact_flip``: exact c, ours, and MATCONT's printed and intended ``nf_PD``."""
    flow = Flow(examples.exact_flip(c))
    shooting = Shooting(flow, segments=2)
    first, second = (shooting.correct([1.01, 0, 0], 2 * np.pi, [p]) for p in (-0.05, -0.04))
    problem = cycles.PeriodicOrbitProblem(shooting, first.parameters, 0, cycles.Scales(0.1, 2 * np.pi, 0.1))
    branch = cycles.from_orbits(problem, first, second, ContinuationSettings(bounds=((-0.1, 0.1),), stop_after=1))
    pd = branch.special[0]
    orbit = Shooting(flow).orbit(pd.orbit.points[:1], pd.orbit.period, pd.orbit.parameters)
    results = {ntst: matcont.period_doubling(flow, orbit, Mesh(ntst, 4)) for ntst in MESHES}
    rows = [("exact", f"{c:.8g}", f"{c / (2 * np.pi):.8g}", "", ""),
            ("ours (shooting)", f"{pd.coefficient:.8g}", f"{pd.coefficient_invariant:.8g}", "", "")]
    rows += [(f"MATCONT, NTST = {n}", "", f"{r.intended:.8g}", f"{r.printed:.8g}", f"{r.adjoint_pairing:.4f}")
             for n, r in results.items()]
    table = Table(("", "c, ∫₀¹|v|²dτ = 1", "c, ∫₀ᵀ|v|²dt = 1 (intended)", "c printed by nf_PD", "ŵ·v"), rows,
                  numeric=(1, 2, 3, 4))
    return Comparison(table, dict(exact=c, ours=pd.coefficient, invariant=pd.coefficient_invariant, matcont=results))


def flip_by_mesh(parameters="paper") -> Comparison:
    """PD1 and PD2 of the wheelset: ours, MATCONT's printed and intended ``nf_PD`` on each mesh, the paper's."""
    model = paper_model("B27", None, parameters)
    numbers = registry.load()
    values, rows = {}, []
    for k in (1, 2):
        point = special_point(Kind.PD, k, parameters)
        results = {ntst: matcont.period_doubling(model.flow, point.orbit, Mesh(ntst, 4)) for ntst in MESHES}
        paper = numbers[f"s51.pd{k}.coefficient"].value
        values[k] = dict(ours=point.coefficient, invariant=point.coefficient_invariant, paper=paper,
                         matcont=results)
        rows.append((f"PD{'₁₂'[k - 1]}", f"{point.coefficient:.6g}", f"{point.coefficient_invariant:.6g}",
                     *(f"{results[n].printed:.4g}" for n in MESHES), f"{paper:.9g}"))
    headers = ("point", "ours, ∫₀¹|v|² = 1", "ours, ∫₀ᵀ|v|² = 1", *(f"nf_PD printed, NTST = {n}" for n in MESHES),
               "paper")
    return Comparison(Table(headers, rows, numeric=tuple(range(1, len(headers)))), values)


def cusp_coefficients(parameters="paper", phases: int = 12, ntst: int = 40, meant_meshes=(40, 160)) -> Comparison:
    """CPC1 and CPC2: ours, MATCONT's ``nf_CPC`` as meant (on each of ``meant_meshes``), and as published (stale
    vector, NTST = ``ntst``) over ``phases`` starting phases of the cycle."""
    model = paper_model("B27", None, parameters)
    shooting = Shooting(model.flow)
    numbers = registry.load()
    values, rows = {}, []
    for k in (1, 2):
        point = codim2_point(Kind.CPC, k, parameters)
        meant = {n: matcont.cusp(model.flow, point.orbit, Mesh(n, 4), stale=False) for n in meant_meshes}
        stale = []
        for s in np.arange(phases) / phases:
            x = model.flow.run(point.orbit.state, s * point.period, point.orbit.parameters, rtol=1e-12, atol=1e-15).x
            orbit = shooting.orbit(x[None, :], point.period, point.orbit.parameters)
            stale.append(matcont.cusp(model.flow, orbit, Mesh(ntst, 4), stale=True))
        paper = numbers[f"s52.cpc{k}.coefficient"].value
        values[k] = dict(ours=point.coefficient, meant=meant, stale=np.array(stale), paper=paper)
        rows.append((f"CPC{'₁₂'[k - 1]}", f"{point.coefficient:.10g}", *(f"{meant[n]:.10g}" for n in meant_meshes),
                     f"{min(stale):.4g} … {max(stale):.4g}", f"{paper:.9g}"))
    headers = ("point", "ours (invariant c)", *(f"nf_CPC as meant, NTST = {n}" for n in meant_meshes),
               f"nf_CPC as published, NTST = {ntst}, {phases} phases of the cycle", "paper")
    return Comparison(Table(headers, rows, numeric=tuple(range(1, len(headers)))), values)


def cusp_location_by_mesh(k: int = 2, parameters="paper", meshes=(10, 20)) -> Comparison:
    """Where b = 0 along our fold curve near CPC_k when b is MATCONT's ``nf_LPC`` on a coarse mesh."""
    model = paper_model("B27", None, parameters)
    curve = paper_curve(Kind.LPC, parameters)
    cusp = codim2_point(Kind.CPC, k, parameters)
    index = nearest_point(curve, cusp.speed_kmh, cusp.f11_mn)
    window = curve.points[max(index - 6, 0):index + 7]
    values, rows = {}, []
    for ntst in meshes:
        b = [matcont.fold(model.flow, p.orbit, Mesh(ntst, 4)) for p in window]
        crossing = next(j for j in range(len(b) - 1) if np.sign(b[j]) != np.sign(b[j + 1]))
        t = b[crossing] / (b[crossing] - b[crossing + 1])
        a, c = window[crossing], window[crossing + 1]
        speed, f11 = a.speed_kmh + t * (c.speed_kmh - a.speed_kmh), a.f11_mn + t * (c.f11_mn - a.f11_mn)
        values[ntst] = (speed, f11)
        rows.append((f"nf_LPC, NTST = {ntst}", f"{speed:.4f}", f"{f11:.5f}"))
    rows.insert(0, ("ours", f"{cusp.speed_kmh:.4f}", f"{cusp.f11_mn:.5f}"))
    numbers = registry.load()
    rows.append(("paper", numbers[f"s52.cpc{k}.speed"].printed, numbers[f"s52.cpc{k}.f11"].printed))
    return Comparison(Table((f"CPC{'₁₂'[k - 1]} located with b from", "v (km/h)", "f₁₁ (MN)"), rows,
                            numeric=(1, 2)), values)


EXTERNAL_MATCONT_RUN = {
    "source": "MATCONT 7p2 under Octave 7.3 (NCOL = 4, adaptive mesh), on a parameter set within 2e-7 of "
              "Parameters.paper(); run outside this project and reported in its issue #15, not run by this book",
    40: {"LPC1": (143.04812, 21.43375), "LPC2": (135.36798, -16.24819), "PD1": (143.574057, -0.678077),
         "PD2": (144.156864, -1.272788), "LPC3": (144.45501, None)},
    80: {"LPC1": (None, 21.43375), "LPC2": (None, -16.24825), "PD1": (None, -0.678943), "PD2": (None, -1.273789)},
    30: {"PD1": (None, -0.65774), "PD2": (None, -1.25286)},
    20: {"LPC1": (None, 21.43372)},
    "20, maximum step 0.02": {"PD2": (144.177056, -1.53671)},
    "20, not located": ("LPC2", "PD1", "PD2", "LPC3"),
}
"""An external run of MATCONT itself, cited as such: by mesh (NTST), each point's (speed km/h, coefficient as
MATCONT prints it); None where the run did not report the value.  At 20 intervals LPC2, PD1, PD2 and LPC3 were
detected but not located, and MATCONT dropped them from its output without a message."""


def against_external_matcont(parameters="paper") -> Comparison:
    """Our special points and our evaluation of MATCONT's formulas (``numbers``' meshes) beside the external run."""
    model = paper_model("B27", None, parameters)
    run = EXTERNAL_MATCONT_RUN
    ours = {"LPC1": special_point(Kind.LPC, 1, parameters), "LPC2": special_point(Kind.LPC, 2, parameters),
            "PD1": special_point(Kind.PD, 1, parameters), "PD2": special_point(Kind.PD, 2, parameters),
            "LPC3": special_point(Kind.LPC, 3, parameters)}
    rows, values = [], {}
    for name, point in ours.items():
        flip = name.startswith("PD")
        for ntst in (40, 80):
            speed, theirs = run[ntst].get(name, (None, None))
            if speed is None and theirs is None:
                continue
            if theirs is None:
                mine = None
            elif flip:
                mine = matcont.period_doubling(model.flow, point.orbit, Mesh(ntst, 4)).printed
            else:
                mine = point.coefficient
            values[name, ntst] = dict(speed=(point.speed_kmh, speed), coefficient=(mine, theirs))
            rows.append((name, ntst, f"{point.speed_kmh:.6f}", "" if speed is None else f"{speed:.6f}",
                         "" if mine is None else f"{mine:.6g}", "" if theirs is None else f"{theirs:.6g}"))
    table = Table(("point", "MATCONT's NTST", "ours: v (km/h)", "MATCONT: v (km/h)",
                   "ours: coefficient as MATCONT prints it", "MATCONT: coefficient"), rows, numeric=(1, 2, 3, 4, 5))
    return Comparison(table, values)
