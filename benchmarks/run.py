"""Time the main computations beside AUTO-07p's, like with like, and beside MATCONT's reported times.

Not a test: run ``python benchmarks/run.py`` (``--quick`` skips AUTO-07p's two-parameter loci; ``--build`` also
times ``jupyter-book build`` with empty and with filled caches; ``--readme`` also runs the README's two commands
on a fresh clone: each takes many minutes, and without the flag its last record is carried over).  It writes
``benchmarks/results.json``, which the book's *Performance* page shows with the machine it ran on.

Our three times, defined once:

* **first run**: a fresh process on a machine that has compiled nothing (empty ``WHEELSET_CACHE_DIR``,
  ``NUMBA_CACHE_DIR``, ``XDG_CACHE_HOME``): the import, the symbolic model, numba compiling the integrator
  (once per machine), sympy deriving the parts of the field's code that are asked for and LLVM compiling them,
  and the computation, each apart (``codegen.TIMINGS``, by part); then a second model in the same process;
* **cold**: a fresh process with the caches of a previous run;
* **warm**: the same computation a second time in one process.

AUTO-07p's, apart: its **whole call** (``bifpy``'s tracing of the equations, gfortran compiling them, the
continuation, parsing), its **start-up** (the same call with NMX = 2: everything but the continuation), and
their difference, its **continuation**.  Like is compared with like: AUTO's continuation with our warm time,
AUTO's whole call with our cold time (both pay for starting), and our first run is shown beside both.

The computations:

* **the first run** proper: import → Hopf point → the §5.1 branch with its five special points;
* **the same span**: the cycles from the Hopf point over 100–170 km/h without the 8 mm stop, the problem
  both codes solve the same way (ours without normal-form coefficients, which AUTO does not compute); the
  special points of both are compared with each other and with a fine reference (AUTO-07p at NTST = 240);
* **the §5.1 branch** as the book computes it (100–160 km/h, 8 mm stop, coefficients), with the legs the
  paper times (Hopf → LPC1 → LPC2 → PD1 → PD2: 14.8, 7.7, 11.7 and 2 s in MATCONT);
* **the §5.2 curves** (fold from LPC1, flip from PD1, in the box 80–220 km/h × 0.2–2 MN), with the legs
  between their codimension-2 points measured from the timestamps of the accepted points (MATCONT: CPC1 →
  CPC2 102.4 s, LPPD1 → LPPD2 314 s), and their accuracy: the speeds where each code's curve crosses a few
  values of f11 (UZ points), against AUTO-07p at NTST = 240.

MATCONT's times come from the paper (2022, hardware and settings unknown): ratios to them are indicative,
across machines.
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
sys.path.insert(0, str(HERE))

MATCONT_SECONDS = {"Hopf → LPC1": 14.8, "LPC1 → LPC2": 7.7, "LPC2 → PD1": 11.7, "PD1 → PD2": 2.0,
                   "CPC1 → CPC2 (fold curve)": 102.4, "LPPD1 → LPPD2 (flip curve)": 314.0}
"""MATCONT's elapsed times as the paper reports them (§5.1, §5.2)."""
SPAN_KMH = (100.0, 170.0)
"""The span both codes continue the cycles over, without an amplitude stop."""
USER_F11_MN = {"fold curve": (1.4, 1.6), "flip curve": (0.5, 1.0, 1.4)}
"""Values of f11 (MN) where each curve's crossings are compared between the codes (UZ points)."""
FINE_NTST = 240
"""AUTO-07p's mesh for the fine reference (80 is its working mesh)."""


def machine() -> str:
    import numpy

    cpu = platform.processor() or platform.machine()
    try:
        cpu = next(line.split(":", 1)[1].strip() for line in open("/proc/cpuinfo") if line.startswith("model name"))
    except (OSError, StopIteration):
        pass
    return f"{cpu}, {os.cpu_count()} cores, Python {platform.python_version()}, numpy {numpy.__version__}"


# --- ours, in a fresh process ---------------------------------------------------------------------------------

def span_branch(model, hopf, **options):
    """The cycles over ``SPAN_KMH`` without the amplitude stop and (unless asked) without coefficients."""
    from wheelset.continuation import continue_cycles

    return continue_cycles(model, hopf, speed_kmh=SPAN_KMH, coefficients=options.pop("coefficients", False),
                           progress=False, **options)


def special_of(branch) -> list:
    return [(s.kind.label, s.speed_kmh, s.period) for s in branch.special]


def _stamps():
    """A list of (phase, time) and a function that appends the next phase's end to it."""
    stamps = [("start", time.perf_counter())]
    return stamps, lambda name: stamps.append((name, time.perf_counter()))


def _phases(stamps) -> dict:
    return {name: stamps[k + 1][1] - stamps[k][1] for k, (name, _) in enumerate(stamps[1:])}


def by_kind(timings: dict) -> dict:
    """``codegen.TIMINGS`` summed by kind of work: numba compiling (or loading) the integrator, sympy deriving a
    field's parts, LLVM compiling them."""
    kinds = {"numba: the integrator (once per machine)": "numba:", "sympy: the field's derivatives": "sympy:",
             "LLVM: compiling the field's code": "llvm:"}
    return {name: sum(v for k, v in timings.items() if k.startswith(prefix)) for name, prefix in kinds.items()}


def branch_task() -> dict:
    """Import → the model → its Hopf point → the §5.1 branch with its five special points, phase by phase, with
    the compile work by part; then a second model (type B 0.35 with F_T) in the same process."""
    stamps, stamp = _stamps()
    from wheelset.continuation import continue_cycles
    from wheelset.numerics.fields import codegen
    from wheelset.reproduction import SECTION51_MAX_AMPLITUDE, SECTION51_SPEEDS_KMH, paper_model
    from wheelset.reproduction.beyond import EVEN_SPAN_KMH, even_model

    stamp("import")
    model = paper_model("B27")
    model.field
    stamp("model: equations of motion (sympy)")
    hopf = model.hopf()
    stamp("Hopf point")
    branch = continue_cycles(model, hopf, speed_kmh=SECTION51_SPEEDS_KMH, max_amplitude=SECTION51_MAX_AMPLITUDE,
                             progress=False)
    stamp("§5.1 branch")
    first = dict(codegen.TIMINGS)
    codegen.TIMINGS.clear()
    clock = time.perf_counter()
    second = even_model()
    continue_cycles(second, second.hopf(), speed_kmh=EVEN_SPAN_KMH, progress=False)
    phases = _phases(stamps)
    work = by_kind(first)
    computed = phases["Hopf point"] + phases["§5.1 branch"] - sum(work.values())
    return {"seconds": stamps[-1][1] - stamps[0][1], "phases": phases,
            "breakdown": {"import": phases["import"], "model: equations of motion (sympy)":
                          phases["model: equations of motion (sympy)"], **work,
                          "the computation (Hopf point, branch, special points)": computed},
            "by part": first, "special": special_of(branch),
            "second model": {"seconds": time.perf_counter() - clock, "by part": dict(codegen.TIMINGS)}}


def span_task() -> dict:
    """Import → the model → its Hopf point → the span (``SPAN_KMH``, no stop, no coefficients): what AUTO-07p's
    whole call does, for the comparison of whole calls."""
    start = time.perf_counter()
    from wheelset.reproduction import paper_model

    model = paper_model("B27")
    span = span_branch(model, model.hopf())
    return {"seconds": time.perf_counter() - start, "special": special_of(span)}


def curves_task() -> dict:
    """The §5.2 fold and flip curves (from the §5.1 branch, which is timed apart), timed from the import."""
    start = time.perf_counter()
    from wheelset.numerics import Kind
    from wheelset.reproduction import paper_branch, paper_curve

    paper_branch()
    middle = time.perf_counter()
    paper_curve(Kind.LPC), paper_curve(Kind.PD)
    return {"seconds": time.perf_counter() - start, "curves": time.perf_counter() - middle}


TASKS = {"branch": branch_task, "span": span_task, "curves": curves_task}


def empty_caches(directory: str) -> dict:
    """The environment of a process on a machine that has compiled nothing: every cache in ``directory``."""
    return dict(os.environ, WHEELSET_CACHE_DIR=os.path.join(directory, "wheelset"),
                NUMBA_CACHE_DIR=os.path.join(directory, "numba"), XDG_CACHE_HOME=directory, WHEELSET_PROGRESS="0")


def in_fresh_process(task: str, cache: str) -> dict:
    clock = time.perf_counter()
    out = subprocess.run([sys.executable, __file__, "--child", task], env=empty_caches(cache), capture_output=True,
                         text=True, check=True)
    result = json.loads(out.stdout.strip().splitlines()[-1])
    result["process"] = time.perf_counter() - clock  # including the interpreter's start and imports
    return result


# --- ours, warm -------------------------------------------------------------------------------------------------

def timed(function):
    clock = time.perf_counter()
    result = function()
    return time.perf_counter() - clock, result


def legs(model, hopf) -> dict:
    """The warm time from the Hopf point to each special point of §5.1, as differences: the legs MATCONT reports.

    One run, timed at each accepted point: a special point lies between ``points[index − 1]`` and
    ``points[index]``, and is located in the step that accepts ``points[index]``, so its time is that point's.
    Two points located in the same step (PD1 and PD2 can be) have a leg of 0 between them.
    """
    from wheelset.continuation import continue_cycles
    from wheelset.numerics import ContinuationSettings
    from wheelset.reproduction import SECTION51_MAX_AMPLITUDE, SECTION51_SPEEDS_KMH

    accepted = []
    start = time.perf_counter()
    branch = continue_cycles(model, hopf, speed_kmh=SECTION51_SPEEDS_KMH, max_amplitude=SECTION51_MAX_AMPLITUDE,
                             progress=False, settings=ContinuationSettings(stop_after=4),
                             callback=lambda point: accepted.append(time.perf_counter() - start))
    at = [0.0] + [accepted[s.index] for s in branch.special[:4]]
    names = ("Hopf → LPC1", "LPC1 → LPC2", "LPC2 → PD1", "PD1 → PD2")
    return {name: at[k + 1] - at[k] for k, name in enumerate(names)}


def leg_between(curve, stamps: dict, kind) -> float:
    """The time spent on the curve between its first two points of ``kind``, from the acceptance timestamps.

    Each edge between neighbouring points costs the interval before the later-accepted of the two was accepted
    (its step, and any location in it); the curve was traced outwards from its start in both directions.
    """
    ends = sorted(s.index for s in curve.of_kind(kind))[:2]
    cost = [stamps[tuple(p.free)] for p in curve.points]
    order = [c[0] for c in cost]
    # Edge k joins points k − 1 and k; the two end edges hold the points themselves (and their locations).
    return sum(cost[k][1] if order[k] > order[k - 1] else cost[k - 1][1] for k in range(ends[0], ends[1] + 1))


def curve_record(model, start, kind, name) -> dict:
    """A whole §5.2 curve (warm), its leg between its two points of ``kind``, and its UZ points."""
    from wheelset.codim2 import track
    from wheelset.reproduction import SECTION52_BOX

    stamps, last = {}, [time.perf_counter(), None]

    def stamp(point):
        now = time.perf_counter()
        stamps[tuple(point.free)] = (len(stamps), now - last[0])
        last[0] = now

    clock = time.perf_counter()
    last[0] = clock
    curve = track(model, start, progress=False, callback=stamp, user_points={"f11_mn": USER_F11_MN[name]},
                  **SECTION52_BOX)
    total = time.perf_counter() - clock
    from wheelset.numerics import Kind

    return {"whole curve": total, "points": len(curve.points), "leg": leg_between(curve, stamps, kind),
            "user points": [(p.f11_mn, p.speed_kmh) for p in curve.of_kind(Kind.UZ)]}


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


STEPS = (("start: the first two cycles from the Hopf normal form", "cycles.py", "start_at_hopf", ()),
         ("continuation steps: predictor and shooting Newton", "palc.py", "_step", ()),
         ("event test functions at each point", "events.py", "value", ("_trial",)),
         ("locating the special points", "locate.py", "locate", ()),
         ("normal-form coefficients at them", "events.py", "coefficients_reported", ()))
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


def warm_record(model, hopf) -> dict:
    from wheelset.continuation import continue_cycles
    from wheelset.numerics import Kind
    from wheelset.reproduction import SECTION51_MAX_AMPLITUDE, SECTION51_SPEEDS_KMH, numbers

    span_branch(model, hopf)
    seconds, span = timed(lambda: span_branch(model, hopf))
    record = {"span": {"seconds": seconds, "special": special_of(span), "points": len(span.points),
                       "end": span.message}}
    window = dict(speed_kmh=SECTION51_SPEEDS_KMH, max_amplitude=SECTION51_MAX_AMPLITUDE, progress=False)
    record["branch"] = timed(lambda: continue_cycles(model, hopf, **window))[0]
    record["legs"] = legs(model, hopf)
    numbers.paper_curve(Kind.LPC), numbers.paper_curve(Kind.PD)  # compiled and cached: the next runs are warm
    P = numbers.parameter_set("paper")
    record["fold curve"] = curve_record(model, numbers._start_of(P, Kind.LPC), Kind.CPC, "fold curve")
    record["flip curve"] = curve_record(model, numbers._start_of(P, Kind.PD), Kind.LPPD, "flip curve")
    stats = profiled(lambda: continue_cycles(model, hopf, **window))
    return record, span, by_function(stats), by_step(stats)


# --- AUTO-07p -------------------------------------------------------------------------------------------------

def auto07p_record(model, span, quick: bool) -> dict | None:
    import auto07p

    if not auto07p.available():
        return None
    start = span.points[3]
    theirs = auto07p.continue_cycles(model, start, speed_kmh=SPAN_KMH)
    startup = auto07p.continue_cycles(model, start, speed_kmh=SPAN_KMH, nmx=2)
    fine = auto07p.continue_cycles(model, start, speed_kmh=SPAN_KMH, ntst=FINE_NTST, tolerance=1e-11)
    out = {"span": {"whole call": theirs.seconds, "start-up": startup.seconds,
                    "continuation": theirs.seconds - startup.seconds, "points": theirs.points,
                    "special": theirs.special},
           "fine reference": {"ntst": FINE_NTST, "special": fine.special}}
    if quick:
        return out
    for kind, name in (("LPC", "fold curve"), ("PD", "flip curve")):
        user = {2: list(USER_F11_MN[name])}
        curve = auto07p.wheelset_locus(theirs, kind, uzr=user)
        restart_startup = auto07p.wheelset_locus(theirs, kind, nmx=2).seconds / 4
        reference = auto07p.wheelset_locus(fine, kind, uzr=user)
        out[name] = {"whole call": curve.seconds, "start-up per restart": restart_startup,
                     "continuation": curve.seconds - 4 * restart_startup, "points": curve.points,
                     "user points": user_points(curve), "reference user points": user_points(reference)}
    return out


def user_points(locus) -> list:
    """(f11 MN, speed km/h) of AUTO's UZ points on a locus."""
    return sorted((f, v) for name, (v, f) in locus.special if name == "USER_SPECIFIED_VALUE")


# --- where users feel it: the book's build and the README's commands ------------------------------------------

REPO = HERE.parent


def readme_commands() -> dict:
    """The README's two set-up commands, by the bold label that introduces each (its next code block)."""
    text = (REPO / "README.md").read_text(encoding="utf-8")
    commands = {}
    for label in ("Build the book", "Run all tests"):
        after = text[text.index(f"**{label}**"):]
        commands[label] = after.split("```", 2)[1].strip()
    return commands


def build_record() -> dict:
    """The README's ``jupyter-book build`` alone, into a temporary folder, first with empty caches and then with the
    caches that build filled, one after the other on this machine."""
    build = readme_commands()["Build the book"].split("&& ")[-1].split()
    record = {"command": " ".join(build)}
    with tempfile.TemporaryDirectory() as cache:
        for label in ("empty cache", "filled cache"):
            with tempfile.TemporaryDirectory() as out:
                clock = time.perf_counter()
                subprocess.run(build[:-1] + ["--path-output", out, build[-1]], cwd=REPO, env=empty_caches(cache),
                               check=True, capture_output=True)
                record[label] = time.perf_counter() - clock
    return record


def readme_record() -> dict:
    """The README's two commands, exactly as written, one after the other in a fresh clone (its own ``.venv``), on
    a machine whose caches of compiled code are empty (pip's download cache is kept)."""
    import shutil

    record = {}
    with tempfile.TemporaryDirectory() as directory:
        clone = Path(directory) / "repo"
        subprocess.run(["git", "clone", "-q", str(REPO), str(clone)], check=True)
        env = {k: v for k, v in os.environ.items() if k not in ("VIRTUAL_ENV", "WHEELSET_CACHE_DIR", "NUMBA_CACHE_DIR")}
        venv_bin = str(Path(sys.prefix) / "bin")
        env["PATH"] = os.pathsep.join(p for p in env["PATH"].split(os.pathsep) if p != venv_bin)
        env["PIP_CACHE_DIR"] = subprocess.run([sys.executable, "-m", "pip", "cache", "dir"], capture_output=True,
                                              text=True).stdout.strip() or str(Path.home() / ".cache" / "pip")
        env["XDG_CACHE_HOME"] = str(Path(directory) / "cache")
        for label, command in readme_commands().items():
            clock = time.perf_counter()
            done = subprocess.run(["bash", "-c", command], cwd=clone, env=env, capture_output=True, text=True)
            record[label] = {"seconds": time.perf_counter() - clock, "passed": done.returncode == 0,
                             "last lines": done.stdout.strip().splitlines()[-3:]}
        shutil.rmtree(clone, ignore_errors=True)
    return record


# --- the record ---------------------------------------------------------------------------------------------------

def measure(quick: bool = False, build: bool = False, readme: bool = False) -> dict:
    from wheelset.reproduction import paper_model

    previous = json.loads(RESULTS.read_text()) if RESULTS.exists() else {}
    results = {"machine": machine(), "date": time.strftime("%Y-%m-%d"), "matcont": MATCONT_SECONDS,
               "span_kmh": SPAN_KMH, "user_f11_mn": USER_F11_MN}
    results["first run"], results["cold"] = {}, {}
    for task in TASKS:
        with tempfile.TemporaryDirectory() as cache:
            results["first run"][task] = in_fresh_process(task, cache)
            results["cold"][task] = in_fresh_process(task, cache)
    model = paper_model("B27")
    results["warm"], span, results["profile"], results["steps"] = warm_record(model, model.hopf())
    results["auto07p"] = auto07p_record(model, span, quick)
    # The book's build and the README's commands take many minutes: measured when asked, else carried over with
    # the date they were measured on.
    for name, asked, record in (("build", build, build_record), ("readme", readme, readme_record)):
        results[name] = dict(record(), date=results["date"]) if asked else previous.get(name)
    return results


def report(results: dict) -> None:
    print(f"machine: {results['machine']} ({results['date']})")
    first, cold, warm = results["first run"], results["cold"], results["warm"]
    auto = results.get("auto07p") or {}
    branch = first["branch"]
    print(f"first run (import → Hopf → §5.1 branch): {branch['seconds']:.2f} s, cold {cold['branch']['seconds']:.2f} s "
          f"({branch['seconds'] / cold['branch']['seconds']:.2f} ×); a second model in that process "
          f"{branch['second model']['seconds']:.2f} s")
    for name, seconds in branch["breakdown"].items():
        print(f"  {name}: {seconds:.2f} s")
    print(f"span {SPAN_KMH} km/h: first run {first['span']['seconds']:.2f} s, cold {cold['span']['seconds']:.2f} s, "
          f"warm {warm['span']['seconds']:.2f} s")
    if auto:
        a = auto["span"]
        print(f"  AUTO-07p: whole call {a['whole call']:.2f} s (start-up {a['start-up']:.2f} s, continuation "
              f"{a['continuation']:.2f} s); warm/continuation {warm['span']['seconds'] / a['continuation']:.2f}, "
              f"cold/whole {cold['span']['seconds'] / a['whole call']:.2f}")
    print(f"§5.1 branch: warm {warm['branch']:.2f} s; legs {warm['legs']}")
    for name in ("fold curve", "flip curve"):
        ours, theirs = warm[name], auto.get(name)
        print(f"{name}: ours {ours['whole curve']:.2f} s ({ours['points']} points), leg {ours['leg']:.2f} s"
              + (f"; AUTO-07p whole {theirs['whole call']:.2f} s, continuation {theirs['continuation']:.2f} s "
                 f"({theirs['points']} points)" if theirs else ""))
    if results.get("build"):
        b = results["build"]
        print(f"jupyter-book build ({b['date']}): empty cache {b['empty cache']:.0f} s, filled {b['filled cache']:.0f} s "
              f"({b['empty cache'] / b['filled cache']:.2f} ×)")
    for label, run in (results.get("readme") or {}).items():
        if isinstance(run, dict):
            print(f"README, {label}: {run['seconds'] / 60:.1f} min, {'passed' if run['passed'] else 'FAILED'}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="skip AUTO-07p's two-parameter loci")
    parser.add_argument("--build", action="store_true", help="also time jupyter-book build, empty and filled caches")
    parser.add_argument("--readme", action="store_true", help="also run the README's two commands on a fresh clone")
    parser.add_argument("--child", choices=sorted(TASKS), help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        print(json.dumps(TASKS[args.child]()))
        return
    results = measure(args.quick, args.build, args.readme)
    report(results)
    RESULTS.write_text(json.dumps(results, indent=1, ensure_ascii=False) + "\n")
    print(f"written to {RESULTS.relative_to(HERE.parent)}")


if __name__ == "__main__":
    main()
