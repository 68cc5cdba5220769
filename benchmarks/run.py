"""Time the main computations and print ratios (not a test: run `python benchmarks/run.py`).

MATCONT's elapsed times in the paper (§5.1) are for cycle continuation:
Hopf → LPC1 14.8 s, → LPC2 7.7 s, → PD1 11.7 s, → PD2 2 s.  We time the
same four legs on our branch, each ending with the point located and its
normal-form coefficient computed, and the whole branch to 8 mm.  The one-off
numba compilation of the variational equations is reported separately.
"""
from __future__ import annotations

import platform
import time

from wheelset import Parameters, WheelsetModel, type_a, type_b, type_b_extended
from wheelset.continuation import continue_cycles
from wheelset.conicity import TYPE_A_WIDTHS, TYPE_B_AMPLITUDES


def timed(function, repeat: int = 3) -> float:
    best = float("inf")
    for _ in range(repeat):
        start = time.perf_counter()
        function()
        best = min(best, time.perf_counter() - start)
    return best


MATCONT_SECONDS = {"cycles: Hopf → LPC1 located": 14.8, "cycles: LPC1 → LPC2 located": 7.7,
                   "cycles: LPC2 → PD1 located": 11.7, "cycles: PD1 → PD2 located": 2.0}
"""The paper's elapsed MATCONT times (§5.1) for the routes we also compute."""


def machine() -> str:
    import os

    import numpy

    return (f"{platform.machine()} {platform.processor() or ''}, {os.cpu_count()} cores, "
            f"Python {platform.python_version()}, numpy {numpy.__version__}").replace("  ", " ")


def measure() -> list[tuple[str, float]]:
    """(name, seconds) of the main computations, best of a few runs."""
    parameters = Parameters.paper()
    build = timed(lambda: WheelsetModel(parameters, type_b_extended(), lateral_force=True), repeat=1)
    model = WheelsetModel(parameters, type_b_extended(), lateral_force=True)
    model.hopf()  # compile the lambdified derivative tensors once
    hopf = timed(model.hopf)
    table2 = timed(lambda: [WheelsetModel(parameters, c).hopf() for c in
                            [type_a(w) for w in TYPE_A_WIDTHS] + [type_b(A) for A in TYPE_B_AMPLITUDES]], repeat=1)
    start = time.perf_counter()
    model.flow.run([0.0, 0, 0, 0], 0.1, model.parameter_vector(30.0), monodromy=True, sensitivities=[0])
    compile_time = time.perf_counter() - start
    hopf_point = model.hopf()
    window = dict(speed_kmh=(100.0, 160.0), max_amplitude=0.008)
    # Times up to the k-th special point (LPC1, LPC2, PD1, PD2); the legs are their differences.
    to = [0.0] + [timed(lambda k=k: continue_cycles(model, hopf_point, stop_after=k, progress=False, **window)) for k in (1, 2, 3, 4)]
    route = timed(lambda: continue_cycles(model, hopf_point, progress=False, **window))
    return [("build eq.(26)+(27) symbolically", build),
            ("Hopf point + l1 of eq.(26)", hopf),
            ("all of Table 2 with l1 (8 models)", table2),
            ("numba compilation of the flow (once)", compile_time),
            *[(f"cycles: {a} → {b} located", to[k + 1] - to[k])
              for k, (a, b) in enumerate((("Hopf", "LPC1"), ("LPC1", "LPC2"), ("LPC2", "PD1"), ("PD1", "PD2")))],
            ("cycles: the whole branch to 8 mm", route)]


def main() -> None:
    print(f"machine: {machine()}")
    for name, seconds in measure():
        reference = MATCONT_SECONDS.get(name)
        ratio = f"   MATCONT {reference:5.1f} s, ratio {reference / seconds:6.1f} ×" if reference else ""
        print(f"{name:40s} {seconds:8.3f} s{ratio}")


if __name__ == "__main__":
    main()
