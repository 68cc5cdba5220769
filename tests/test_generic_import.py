"""The generic layer at run time: ``import wheelset.numerics`` imports nothing of the railway and touches no
directory, and a model compiles and runs with the railway's modules blocked (the layer could be its own package)."""
import os
import subprocess
import sys
import textwrap

RAILWAY = ["wheelset.conicity", "wheelset.model", "wheelset.parameters", "wheelset.linear", "wheelset.continuation",
           "wheelset.codim2", "wheelset.reproduction", "wheelset.units"]

SCRIPT = textwrap.dedent(f"""
    import sys
    for name in {RAILWAY!r}:
        sys.modules[name] = None  # blocked: importing it raises ImportError
    import os
    import wheelset.numerics as numerics
    from wheelset.numerics.fields import cache
    assert not os.path.exists(os.environ["WHEELSET_CACHE_DIR"]), "the import made the cache directory"
    import sympy as sp
    x, y, r = sp.symbols("x y r")
    field = numerics.SymbolicVectorField([r * x - y - x * (x**2 + y**2), x + r * y - y * (x**2 + y**2)], (x, y), (r,))
    run = numerics.Flow(field).run([0.5, 0.0], 1.0, [0.2])
    assert os.path.isdir(os.environ["WHEELSET_CACHE_DIR"])
    print(sorted(m for m in sys.modules if m in {RAILWAY!r} and sys.modules[m] is not None))
""")


def test_the_generic_layer_runs_with_the_railway_blocked(tmp_path):
    env = dict(os.environ, WHEELSET_CACHE_DIR=str(tmp_path / "cache"))
    done = subprocess.run([sys.executable, "-c", SCRIPT], env=env, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr[-3000:]
    assert done.stdout.strip().splitlines()[-1] == "[]"


def test_the_package_names_load_when_first_used():
    import wheelset
    assert {"WheelsetModel", "Parameters", "type_b"} <= set(dir(wheelset))
    assert wheelset.WheelsetModel.__module__ == "wheelset.model"
