"""Time the main computations beside MATCONT's reported times and AUTO-07p's, and print the ratios.

Not a test: run ``python benchmarks/run.py`` (add ``--quick`` to skip AUTO-07p's two-parameter loci).  It
writes ``benchmarks/results.json``, which the book's *Performance* page shows with the machine it ran on.

Three times, defined once (the core issue):

* **first run**: a fresh process with an empty disk cache: the symbolic model, code generation, numba
  compilation and the computation;
* **cold**: a fresh process with the disk cache of a previous run;
* **warm**: the same computation a second time in one process.

The computations: the §5.1 branch from the Hopf point with its five special points (the route the paper
times leg by leg: Hopf → LPC1 14.8 s, → LPC2 7.7 s, → PD1 11.7 s, → PD2 2 s in MATCONT), the fold curve of
§5.2 (MATCONT: CPC1 → CPC2 102.4 s) and the flip curve (LPPD1 → LPPD2 314 s).  AUTO-07p runs the same
branch (NTST = 80, agreeing with ours to 1e-9) and, with ISW = 2, the same two curves in the same box.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
RESULTS = HERE / "results.json"

MATCONT_SECONDS = {"Hopf → LPC1": 14.8, "LPC1 → LPC2": 7.7, "LPC2 → PD1": 11.7, "PD1 → PD2": 2.0,
                   "CPC1 → CPC2 (fold curve)": 102.4, "LPPD1 → LPPD2 (flip curve)": 314.0}
"""MATCONT's elapsed times as the paper reports them (§5.1, §5.2)."""


def machine() -> str:
    import numpy

    cpu = platform.processor() or platform.machine()
    try:
        cpu = next(line.split(":", 1)[1].strip() for line in open("/proc/cpuinfo") if line.startswith("model name"))
    except (OSError, StopIteration):
        pass
    return f"{cpu}, {os.cpu_count()} cores, Python {platform.python_version()}, numpy {numpy.__version__}"


def branch_task() -> dict:
    """The §5.1 branch (Hopf point included), timed from the import of the library, phase by phase."""
    import numpy as np

    stamps = [("start", time.perf_counter())]
    from wheelset.reproduction import paper_branch, paper_model

    stamps.append(("import", time.perf_counter()))
    model = paper_model("B27")
    model.field
    stamps.append(("model: equations of motion (sympy)", time.perf_counter()))
    compiled = model.field.compiled
    stamps.append(("derivatives and generated code (sympy), or the cache entry read", time.perf_counter()))
    # Numba compiles (or loads from its cache) each function at its first call: make every first call here.
    x, p = np.full(4, 1e-4), model.parameter_vector(30.0)
    compiled.rhs(x, p), compiled.jacobian(x, p), compiled.parameter_jacobian(x, p)
    compiled.jacobian_parameter_derivative(x, p), compiled.second_form(x, p, x, x)
    [compiled.derivative(x, p, order) for order in (2, 3)]
    model.flow.run(x, 0.05, p, monodromy=True)
    stamps.append(("numba: compiled, or loaded from its cache", time.perf_counter()))
    branch = paper_branch()
    stamps.append(("Hopf point and branch", time.perf_counter()))
    phases = {name: stamps[k + 1][1] - stamps[k][1] for k, (name, _) in enumerate(stamps[1:])}
    return {"seconds": stamps[-1][1] - stamps[0][1], "phases": phases,
            "special": [(s.kind, s.speed_kmh) for s in branch.special]}


def curves_task() -> dict:
    """The §5.2 fold and flip curves (from the §5.1 branch, which is timed apart), timed from the import."""
    start = time.perf_counter()
    from wheelset.reproduction import paper_branch, paper_curve

    paper_branch()
    middle = time.perf_counter()
    paper_curve("LPC"), paper_curve("PD")
    return {"seconds": time.perf_counter() - start, "curves": time.perf_counter() - middle}


TASKS = {"branch": branch_task, "curves": curves_task}


def in_fresh_process(task: str, cache: str) -> dict:
    env = dict(os.environ, WHEELSET_CACHE_DIR=cache, WHEELSET_PROGRESS="0")
    clock = time.perf_counter()
    out = subprocess.run([sys.executable, __file__, "--child", task], env=env, capture_output=True, text=True,
                         check=True)
    result = json.loads(out.stdout.strip().splitlines()[-1])
    result["process"] = time.perf_counter() - clock  # including the interpreter's start and imports
    return result


def legs(model, hopf, window) -> dict:
    """Warm times up to each special point of §5.1, as differences: the legs MATCONT reports."""
    from wheelset.continuation import continue_cycles

    to = [0.0]
    for k in (1, 2, 3, 4):
        clock = time.perf_counter()
        continue_cycles(model, hopf, stop_after=k, progress=False, **window)
        to.append(time.perf_counter() - clock)
    names = ("Hopf → LPC1", "LPC1 → LPC2", "LPC2 → PD1", "PD1 → PD2")
    return {name: to[k + 1] - to[k] for k, name in enumerate(names)}


def curve_legs(model, start, kinds) -> dict:
    """A whole curve in the §5.2 box, and the time between the two points of ``kinds`` along it (warm)."""
    from wheelset.codim2 import nearest_point, track
    from wheelset.reproduction import SECTION52_BOX

    stamps = []
    clock = time.perf_counter()
    curve = track(model, start, progress=False, callback=lambda point: stamps.append(time.perf_counter()),
                  **SECTION52_BOX)
    total = time.perf_counter() - clock
    ends = [s for s in curve.special if s.kind == kinds]
    # The leg between the two points: the time spent on the curve points between them (the curve is traced
    # from the start outwards in two directions, so the leg is a sum over the points it contains).
    index = [nearest_point(curve, s.speed_kmh, s.f11_mn) for s in ends[:2]]
    share = (abs(index[1] - index[0]) / max(len(curve.points) - 1, 1)) if len(index) == 2 else float("nan")
    return {"whole curve": total, "points": len(curve.points), "leg share": share, "leg": share * total,
            "callbacks": len(stamps)}


def profiled(function) -> dict:
    """``pstats`` statistics of one call of ``function``: {(file, line, name): (cc, nc, own, cumulative, callers)}."""
    import cProfile
    import pstats

    profiler = cProfile.Profile()
    profiler.runcall(function)
    return pstats.Stats(profiler).stats


def by_function(stats: dict, top: int = 8) -> list:
    """[(function, own seconds, share)] of the ``top`` functions by their own time."""
    total = sum(entry[2] for entry in stats.values())
    rows = sorted(((f"{Path(file).name}:{line} {name}", entry[2]) for (file, line, name), entry in stats.items()),
                  key=lambda row: -row[1])[:top]
    return [(name, seconds, seconds / total) for name, seconds in rows]


STEPS = (("start: the first two cycles from the Hopf normal form", "cycles.py", "first_cycles", ()),
         ("continuation steps: predictor and shooting Newton", "palc.py", "correct", ("trial",)),
         ("event test functions at each point", "events.py", "value", ("trial",)),
         ("locating the special points", "palc.py", "locate", ()),
         ("normal-form coefficients at them", "events.py", "describe", ()))
"""The steps of a continuation, as (step, file, function, callers not counted: those inside a location)."""


def by_step(stats: dict) -> list:
    """[(step, seconds, share)] of ``STEPS`` (cumulative times), the rest last."""
    total = sum(entry[2] for entry in stats.values())
    rows = []
    for step, file, name, excluded in STEPS:
        seconds = 0.0
        for (path, _, function_name), (_, _, _, cumulative, callers) in stats.items():
            if Path(path).name == file and function_name == name:
                seconds += cumulative - sum(c[3] for (_, _, caller), c in callers.items() if caller in excluded)
        rows.append((step, seconds, seconds / total))
    rest = total - sum(seconds for _, seconds, _ in rows)
    return rows + [("the rest (branch bookkeeping, tangents, point records)", rest, rest / total)]


def measure(quick: bool = False) -> dict:
    from wheelset.continuation import continue_cycles
    from wheelset.reproduction import SECTION51_MAX_AMPLITUDE, SECTION51_SPEEDS_KMH, numbers, paper_model
    from wheelset.reproduction import special_point

    results = {"machine": machine(), "date": time.strftime("%Y-%m-%d"), "matcont": MATCONT_SECONDS}
    results["first run"], results["cold"] = {}, {}
    for task in TASKS:
        with tempfile.TemporaryDirectory() as cache:
            results["first run"][task] = in_fresh_process(task, cache)
            results["cold"][task] = in_fresh_process(task, cache)
    model = paper_model("B27")
    hopf = model.hopf()
    window = dict(speed_kmh=SECTION51_SPEEDS_KMH, max_amplitude=SECTION51_MAX_AMPLITUDE)
    continue_cycles(model, hopf, progress=False, **window)
    clock = time.perf_counter()
    branch = continue_cycles(model, hopf, progress=False, **window)
    results["warm"] = {"branch": time.perf_counter() - clock, "legs": legs(model, hopf, window)}
    stats = profiled(lambda: continue_cycles(model, hopf, progress=False, **window))
    results["profile"], results["steps"] = by_function(stats), by_step(stats)
    numbers.paper_curve("LPC"), numbers.paper_curve("PD")  # compiled and cached: the next runs are warm
    results["warm"]["fold curve"] = curve_legs(model, special_point("LPC", 1), "CPC")
    results["warm"]["flip curve"] = curve_legs(model, numbers._start_of(numbers.parameter_set("paper"), "PD"),
                                               "LPPD")
    results["auto07p"] = auto07p_times(model, branch, quick)
    return results


def auto07p_times(model, branch, quick: bool) -> dict | None:
    sys.path.insert(0, str(HERE))
    import auto07p

    if not auto07p.available():
        return None
    theirs = auto07p.continue_cycles(model, branch.points[3], speed_kmh=(100.0, 170.0))
    out = {"branch": theirs.seconds, "special": theirs.special}
    if not quick:
        for kind, name in (("LPC", "fold curve"), ("PD", "flip curve")):
            curve = auto07p.wheelset_locus(theirs, kind)
            out[name] = {"seconds": curve.seconds, "points": curve.points, "special": curve.special}
    return out


def report(results: dict) -> None:
    print(f"machine: {results['machine']} ({results['date']})")
    first, cold, warm = results["first run"]["branch"], results["cold"]["branch"], results["warm"]
    auto = results.get("auto07p") or {}
    print(f"§5.1 branch (Hopf point, five special points): first run {first['seconds']:.2f} s, cold "
          f"{cold['seconds']:.2f} s, warm {warm['branch']:.2f} s" +
          (f"; AUTO-07p {auto['branch']:.2f} s (warm/AUTO {warm['branch'] / auto['branch']:.2f}, "
           f"cold/AUTO {cold['seconds'] / auto['branch']:.2f})" if auto else ""))
    for name in first["phases"]:
        print(f"  {name:50s} first run {first['phases'][name]:6.2f} s   cold {cold['phases'][name]:6.2f} s")
    matcont = sum(MATCONT_SECONDS[name] for name in warm["legs"])
    print(f"  the whole route against MATCONT's {matcont:.1f} s: first run {matcont / first['seconds']:.1f} ×, "
          f"cold {matcont / cold['seconds']:.0f} ×, warm {matcont / warm['branch']:.0f} × faster")
    for step, seconds, share in results["steps"]:
        print(f"  {step:56s} {seconds:6.3f} s {share:5.0%}")
    for name, seconds in warm["legs"].items():
        print(f"  {name:28s} warm {seconds:7.3f} s   MATCONT {MATCONT_SECONDS[name]:6.1f} s   "
              f"ratio {MATCONT_SECONDS[name] / seconds:6.0f} ×")
    for curve, leg in (("fold curve", "CPC1 → CPC2 (fold curve)"), ("flip curve", "LPPD1 → LPPD2 (flip curve)")):
        ours = warm[curve]
        theirs = auto.get(curve)
        print(f"{curve}: whole curve in the box {ours['whole curve']:.2f} s ({ours['points']} points)" +
              (f"; AUTO-07p {theirs['seconds']:.2f} s ({theirs['points']} points), ratio "
               f"{theirs['seconds'] / ours['whole curve']:.1f} ×" if theirs else ""))
        print(f"  {leg:28s} warm {ours['leg']:7.3f} s   MATCONT {MATCONT_SECONDS[leg]:6.1f} s   "
              f"ratio {MATCONT_SECONDS[leg] / ours['leg']:6.0f} ×")
    print(f"fold and flip curves with the branch: first run {results['first run']['curves']['seconds']:.2f} s, "
          f"cold {results['cold']['curves']['seconds']:.2f} s")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="skip AUTO-07p's two-parameter loci")
    parser.add_argument("--child", choices=sorted(TASKS), help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        print(json.dumps(TASKS[args.child]()))
        return
    results = measure(args.quick)
    report(results)
    RESULTS.write_text(json.dumps(results, indent=1, ensure_ascii=False) + "\n")
    print(f"written to {RESULTS.relative_to(HERE.parent)}")


if __name__ == "__main__":
    main()
