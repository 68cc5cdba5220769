"""The compiled integrator of a field's flow and its variational equations: Dormand–Prince 8(5,3) (``dop853``).

``codegen`` generates, for each field, numba functions of the field and its
derivatives, and appends the code of this module from the marker below, so
that the integrator calls them directly (compiled together, cached together).
Above the marker stands a field of its own, the rotation ``x' = −p y,
y' = p x``, so that this module runs, and is tested, as it is.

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
"""
import numba
import numpy as np

from wheelset.numerics.dop853 import A as _A
from wheelset.numerics.dop853 import B as _B
from wheelset.numerics.dop853 import E3 as _E3
from wheelset.numerics.dop853 import E5 as _E5
from wheelset.numerics.dop853 import STAGES as _STAGES

N = 2


@numba.njit(cache=True)
def f(x, p, out):
    """The stand-in field (a rotation at rate p[0]) that the generated module replaces."""
    out[0] = -p[0] * x[1]
    out[1] = p[0] * x[0]


@numba.njit(cache=True)
def fj(x, p, out):
    """The stand-in field and its Jacobian (``out[:N]``, then row-major ``out[N:]``)."""
    f(x, p, out)
    out[2], out[3], out[4], out[5] = 0.0, -p[0], p[0], 0.0


@numba.njit(cache=True)
def fp(x, p, ks, out):
    """The stand-in field's derivative with respect to the parameters ``ks``."""
    nk = ks.shape[0]
    for j in range(nk):
        out[0 * nk + j] = -x[1]
        out[1 * nk + j] = x[0]


@numba.njit(cache=True)
def d2(x, p, u, w, out):
    """The stand-in field's second derivative D²f[u, w] (zero: the rotation is linear)."""
    out[0] = 0.0
    out[1] = 0.0


# --- the integrator: codegen copies this module from here on ---

@numba.njit(cache=True)
def augmented(y, p, ks, mono, direc, out, FJ, Fp, d2v):
    """The right-hand side of the augmented system at ``y`` (blocks as switched on), written into ``out``."""
    nk = ks.shape[0]
    if not (mono or nk > 0 or direc):
        f(y, p, FJ)
        for i in range(N):
            out[i] = FJ[i]
        return
    fj(y, p, FJ)
    for i in range(N):
        out[i] = FJ[i]
    o = N
    if mono:
        for i in range(N):
            for j in range(N):
                acc = 0.0
                for m in range(N):
                    acc += FJ[N + i * N + m] * y[o + m * N + j]
                out[o + i * N + j] = acc
        o += N * N
    if nk > 0:
        fp(y, p, ks, Fp)
        for c in range(nk):
            for i in range(N):
                acc = Fp[i * nk + c]
                for m in range(N):
                    acc += FJ[N + i * N + m] * y[o + c * N + m]
                out[o + c * N + i] = acc
        o += nk * N
    if direc:
        z1 = o
        z2 = o + N
        d2(y, p, y[z1:z1 + N], y[z1:z1 + N], d2v)
        energy = 0.0
        for i in range(N):
            a1 = 0.0
            a2 = d2v[i]
            for m in range(N):
                a1 += FJ[N + i * N + m] * y[z1 + m]
                a2 += FJ[N + i * N + m] * y[z2 + m]
            out[z1 + i] = a1
            out[z2 + i] = a2
            energy += y[z1 + i] * y[z1 + i]
        out[z2 + N] = energy


@numba.njit(cache=True)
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


@numba.njit(cache=True)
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


@numba.njit(cache=True)
def trial_step(y, h, p, ks, mono, direc, K, tmp, ynew, FJ, Fp, d2v):
    """The stages of one step of size h from y (K[0] = f(y) on entry), the new point in ``ynew`` and K[12]."""
    size = y.shape[0]
    for s in range(1, _STAGES):
        for i in range(size):
            acc = 0.0
            for j in range(s):
                acc += _A[s, j] * K[j, i]
            tmp[i] = y[i] + h * acc
        augmented(tmp, p, ks, mono, direc, K[s], FJ, Fp, d2v)
    for i in range(size):
        acc = 0.0
        for j in range(_STAGES):
            acc += _B[j] * K[j, i]
        ynew[i] = y[i] + h * acc
    augmented(ynew, p, ks, mono, direc, K[_STAGES], FJ, Fp, d2v)


@numba.njit(cache=True)
def integrate(y0, T, p, ks, mono, direc, track, rtol, atol, max_steps):
    """DOP853 over [0, T] (T ≥ 0). Returns (y(T), accepted steps, ok, max ``|x_track|``, its time)."""
    size = y0.shape[0]
    y = y0.copy()
    K = np.zeros((_STAGES + 1, size))
    tmp = np.empty(size)
    ynew = np.empty(size)
    FJ = np.empty(N + N * N)
    Fp = np.empty(N * max(ks.shape[0], 1))
    d2v = np.empty(N)
    amplitude = abs(y[track]) if track >= 0 else -1.0
    t_amplitude = 0.0
    if T == 0.0:
        return y, 0, True, amplitude, t_amplitude
    augmented(y, p, ks, mono, direc, K[0], FJ, Fp, d2v)
    t = 0.0
    h = T / 50.0
    steps = 0
    rejected = 0
    just_rejected = False
    while t < T:
        last = t + h >= T
        if last:
            h = T - t
        trial_step(y, h, p, ks, mono, direc, K, tmp, ynew, FJ, Fp, d2v)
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
