"""The compiled integrator of a field's flow and its variational equations: Dormand–Prince 8(5,3) (``dop853``),
compiled once per machine, generic over the field.

``codegen`` writes the code of this module from the marker below into the disk cache as an entry of its own,
where numba compiles it once, with the explicit signatures below, into its own cache: every field of every
later process uses that one compilation.  A field enters by the addresses of its compiled functions
(``native``: ``f``, ``f`` with ``f_x``, ``D²f[u, w]`` and the columns of ``f_p`` asked for, each
``void(double* x, double* p, …, double* out)``), so a new field compiles only its own functions.

``integrate`` advances the augmented system

    x'  = f(x, p)                           the orbit
    M'  = f_x M,           M(0) = I         the monodromy (first variation)
    s_k' = f_x s_k + f_pk, s_k(0) = 0       sensitivities to the chosen parameters p_k
    z1' = f_x z1,          z1(0) = v        a directional first variation
    z2' = f_x z2 + D²f[z1, z1], z2(0) = 0   its second variation, D²φ[v, v]
    e'  = ``|z1|``²,           e(0) = 0         for L²-normalising eigenfunctions

each block switched on at run time, with Hairer's step-size control (the
5th- and 3rd-order error estimators combined, factor limits 0.2 and 10,
safety 0.9).  It also tracks the largest ``|x_c|`` of one component along the
way, by cubic Hermite interpolation on each step, so that the amplitude of a
cycle costs no extra integration.  A step whose error estimate is NaN (a
stage overflowed) counts as rejected and shrinks the step.

``evaluate`` and ``evaluate_form`` call one of a field's functions from Python (``compiled_field.CompiledField``).
"""
import numba
import numpy as np
from numba import types

from wheelset.numerics.fields.dop853 import A as _A
from wheelset.numerics.fields.dop853 import B as _B
from wheelset.numerics.fields.dop853 import E3 as _E3
from wheelset.numerics.fields.dop853 import E5 as _E5
from wheelset.numerics.fields.dop853 import STAGES as _STAGES
from wheelset.numerics.fields.native import call_native

_WEIGHTS = np.vstack([_A, _B[None, :]])
"""Row s < 12: the stage coefficients a_sj; row 12: the weights b_j of the new point."""
_vector, _addresses, _matrix, _real = types.float64[::1], types.int64[::1], types.float64[:, ::1], types.float64
SLOT_F, SLOT_FJ, SLOT_D2 = 0, 1, 2
"""Positions in a field's address vector: ``f``, ``f`` with ``f_x``, ``D²f[u, w]``; the columns of ``f_p`` for the
sensitivities follow, one address each."""
RESULT = types.Tuple((_vector, types.int64, types.boolean, _real, _real))
"""What ``integrate`` returns: (y(T), accepted steps, ok, max ``|x_track|``, its time)."""
_HERMITE = types.UniTuple(_real, 2)(_real, _real, _real, _real, _real)
_ERROR_NORM = _real(_vector, _vector, _matrix, _real, _real, _real)
_AUGMENTED = types.void(_addresses, types.int64, _vector, _vector, types.boolean, types.boolean, _vector, _vector,
                        _vector, _vector)
_INTEGRATE = RESULT(_addresses, types.int64, _vector, _real, _vector, types.boolean, types.boolean, types.int64,
                    _real, _real, types.int64)


# --- the integrator: codegen copies this module from here on ---

@numba.njit(_HERMITE, cache=True)
def hermite_extremum(y0, y1, f0, f1, h):
    """Largest ``|p(s)|`` of the cubic Hermite interpolant on one step, and where (fraction of h)."""
    best = abs(y1)
    where = 1.0
    if f0 * f1 > 0.0:
        return best, where
    a = 6.0 * y0 + 3.0 * h * f0 - 6.0 * y1 + 3.0 * h * f1
    b = -6.0 * y0 - 4.0 * h * f0 + 6.0 * y1 - 2.0 * h * f1
    c = h * f0
    roots = np.empty(2)
    count = 0
    if abs(a) < 1e-300:
        if abs(b) > 1e-300:
            roots[0] = -c / b
            count = 1
    else:
        disc = b * b - 4.0 * a * c
        if disc >= 0.0:
            sq = np.sqrt(disc)
            roots[0] = (-b + sq) / (2.0 * a)
            roots[1] = (-b - sq) / (2.0 * a)
            count = 2
    for r in range(count):
        s = roots[r]
        if 0.0 < s < 1.0:
            value = ((2 * s ** 3 - 3 * s ** 2 + 1) * y0 + (s ** 3 - 2 * s ** 2 + s) * h * f0
                     + (-2 * s ** 3 + 3 * s ** 2) * y1 + (s ** 3 - s ** 2) * h * f1)
            if abs(value) > best:
                best = abs(value)
                where = s
    return best, where


@numba.njit(_ERROR_NORM, cache=True)
def error_norm(y, ynew, K, h, rtol, atol):
    """Hairer's error measure of a step: the 5th-order estimate, damped by the 3rd-order one (≤ 1: accept)."""
    size = y.shape[0]
    err5 = 0.0
    err3 = 0.0
    for i in range(size):
        scale = atol + rtol * max(abs(y[i]), abs(ynew[i]))
        a5 = 0.0
        a3 = 0.0
        for j in range(_STAGES + 1):
            a5 += _E5[j] * K[j, i]
            a3 += _E3[j] * K[j, i]
        err5 += (a5 / scale) ** 2
        err3 += (a3 / scale) ** 2
    if err5 == 0.0 and err3 == 0.0:
        return 0.0
    return h * err5 / np.sqrt((err5 + 0.01 * err3) * size)


@numba.njit(_AUGMENTED, cache=True)
def augmented(fields, n, y, p, mono, direc, out, FJ, Fp, d2v):
    """The right-hand side of the augmented system at ``y`` (blocks as switched on), written into ``out``, with
    work arrays for f and f_x (``FJ``, n + n²), a column of f_p (``Fp``, n) and D²f[z1, z1] (``d2v``, n)."""
    nk = fields.shape[0] - 3
    if not (mono or nk > 0 or direc):
        call_native(fields[SLOT_F], y, p, out)
        return
    call_native(fields[SLOT_FJ], y, p, FJ)
    for i in range(n):
        out[i] = FJ[i]
    o = n
    if mono:
        for i in range(n):
            for j in range(n):
                acc = 0.0
                for m in range(n):
                    acc += FJ[n + i * n + m] * y[o + m * n + j]
                out[o + i * n + j] = acc
        o += n * n
    for c in range(nk):
        call_native(fields[3 + c], y, p, Fp)
        for i in range(n):
            acc = Fp[i]
            for m in range(n):
                acc += FJ[n + i * n + m] * y[o + m]
            out[o + i] = acc
        o += n
    if direc:
        z1 = o
        z2 = o + n
        call_native(fields[SLOT_D2], y, p, y[z1:z1 + n], y[z1:z1 + n], d2v)
        energy = 0.0
        for i in range(n):
            a1 = 0.0
            a2 = d2v[i]
            for m in range(n):
                a1 += FJ[n + i * n + m] * y[z1 + m]
                a2 += FJ[n + i * n + m] * y[z2 + m]
            out[z1 + i] = a1
            out[z2 + i] = a2
            energy += y[z1 + i] * y[z1 + i]
        out[z2 + n] = energy


@numba.njit(_INTEGRATE, cache=True)
def integrate(fields, n, y0, T, p, mono, direc, track, rtol, atol, max_steps):
    """DOP853 over [0, T] (T ≥ 0) of the augmented system of a field of dimension ``n`` whose functions are at
    the addresses ``fields`` (``SLOT_F``, ``SLOT_FJ``, ``SLOT_D2``, then one column of f_p per sensitivity).  Returns (y(T),
    accepted steps, ok, max ``|x_track|``, its time)."""
    size = y0.shape[0]
    y = y0.copy()
    K = np.zeros((_STAGES + 1, size))
    ynew = np.empty(size)
    FJ = np.empty(n + n * n)
    Fp = np.empty(n)
    d2v = np.empty(n)
    amplitude = abs(y[track]) if track >= 0 else -1.0
    t_amplitude = 0.0
    if T == 0.0:
        return y, 0, True, amplitude, t_amplitude
    augmented(fields, n, y, p, mono, direc, K[0], FJ, Fp, d2v)
    t = 0.0
    h = T / 50.0
    steps = 0
    rejected = 0
    just_rejected = False
    while t < T:
        last = t + h >= T
        if last:
            h = T - t
        # The stages of one step of size h from y (K[0] = f(y)); the last "stage" is the new point, ynew, with its
        # derivative K[12] (one call site of ``augmented`` in the loop, which keeps the compiled loop small).
        for s in range(1, _STAGES + 1):
            for i in range(size):
                acc = 0.0
                for j in range(s):
                    acc += _WEIGHTS[s, j] * K[j, i]
                ynew[i] = y[i] + h * acc
            augmented(fields, n, ynew, p, mono, direc, K[s], FJ, Fp, d2v)
        err = error_norm(y, ynew, K, h, rtol, atol)
        if err <= 1.0:
            if track >= 0:
                value, where = hermite_extremum(y[track], ynew[track], K[0, track], K[_STAGES, track], h)
                if value > amplitude:
                    amplitude = value
                    t_amplitude = t + where * h
            t = T if last else t + h
            for i in range(size):
                y[i] = ynew[i]
                K[0, i] = K[_STAGES, i]
            steps += 1
            factor = 10.0 if err == 0.0 else min(10.0, max(0.2, 0.9 * err ** -0.125))
            if just_rejected:
                factor = min(1.0, factor)
            just_rejected = False
        else:
            # Also NaN: a trial stage that overflowed must count as a rejection and shrink h, or the loop
            # would never end.
            rejected += 1
            just_rejected = True
            factor = max(0.2, 0.9 * err ** -0.125) if err == err else 0.2
        h *= factor
        if h < 1e-14 * T or steps + rejected > max_steps:
            return y, steps, False, amplitude, t_amplitude
    return y, steps, True, amplitude, t_amplitude


@numba.njit(types.void(types.int64, _vector, _vector, _vector), cache=True)
def evaluate(address, x, p, out):
    """Call the field's function ``void(x, p, out)`` at ``address``."""
    call_native(address, x, p, out)


@numba.njit(types.void(types.int64, _vector, _vector, _vector, _vector, _vector), cache=True)
def evaluate_form(address, x, p, u, w, out):
    """Call the field's function ``void(x, p, u, w, out)`` at ``address`` (a form such as D²f[u, w])."""
    call_native(address, x, p, u, w, out)
