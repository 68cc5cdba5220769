"""Pseudo-arclength continuation of periodic orbits in one parameter, from a Hopf point (generic).

The unknowns are ``u = (X, T, p)`` of ``shooting``; each step predicts along
the tangent and corrects with Newton's method on the shooting equations plus
``tᵀ W (u − u_pred) = 0`` (``W`` a diagonal scaling, so that states, period and
parameter weigh alike).  The start uses the Hopf normal form: cycles of
amplitude ``|z|`` exist at ``p − p_H ≈ −Re c1 |z|² / d1``, on either side.

Test functions along the branch, with location by the secant method on the
arclength:

* LPC (fold of cycles): the parameter component of the tangent changes sign;
* PD (flip): ``det(M + I)`` changes sign (a multiplier crosses −1);
* NS (torus): a complex pair of multipliers crosses the unit circle (reported).

A sign test sees an odd number of crossings only, so a step is also halved
when a multiplier near the unit circle moves by more than
``MAX_MULTIPLIER_JUMP``: a multiplier that dips below −1 and comes back
within one long step would otherwise hide two flips.

At LPC and PD points the normal-form coefficients of
``periodic_normal_form`` are computed.  ``continue_cycles`` is the entry
point for models with a ``field`` and a speed parameter (km/h at the edges);
``continue_orbits`` is the general one.
"""
from __future__ import annotations

from dataclasses import dataclass, field
import numpy as np

from .compiled import CompiledFlow, IntegrationError
from .hopf import HopfPoint
from .periodic_normal_form import flip_coefficients, fold_coefficient
from .shooting import PeriodicOrbit, Shooting, ShootingError
from .units import kmh_to_ms, ms_to_kmh


class ContinuationError(RuntimeError):
    """The continuation could not proceed: says where, the residual, and what was tried."""


@dataclass(frozen=True)
class BranchPoint:
    parameter: float
    period: float
    amplitude: float
    """max |x_k| along the orbit, for the component ``amplitude_component``."""
    multipliers: np.ndarray
    stable: bool
    orbit: PeriodicOrbit = field(repr=False)

    @property
    def speed_kmh(self) -> float:
        return ms_to_kmh(self.parameter)


@dataclass(frozen=True)
class SpecialPoint:
    kind: str
    parameter: float
    period: float
    amplitude: float
    multipliers: np.ndarray
    coefficient: float | None
    """The normal-form coefficient in MATCONT's convention (LPC: b; PD: c with ∫₀¹|v|² = 1)."""
    coefficient_invariant: float | None
    """LPC: b again (it is invariant); PD: the Poincaré-map coefficient c_map (unit section coordinate)."""
    orbit: PeriodicOrbit = field(repr=False)

    @property
    def speed_kmh(self) -> float:
        return ms_to_kmh(self.parameter)


@dataclass
class Branch:
    points: list[BranchPoint]
    special: list[SpecialPoint]
    stop_reason: str


class _Continuer:
    def __init__(self, flow, shooting, index, weights, amplitude_component):
        self.flow, self.shooting, self.index = flow, shooting, index
        self.weights, self.amplitude_component = weights, amplitude_component

    def pack(self, orbit):
        return np.concatenate([orbit.points.ravel(), [orbit.period, orbit.parameters[self.index]]])

    def unpack(self, u, parameters):
        n, m = self.flow.dim, self.shooting.segments
        p = np.array(parameters, dtype=float)
        p[self.index] = u[-1]
        return u[:n * m].reshape(m, n), u[n * m], p

    def correct(self, u_pred, tangent, reference, parameters, max_iterations=8, tol=1e-9):
        u = u_pred.copy()
        W = self.weights
        for iteration in range(1, max_iterations + 1):
            points, period, p = self.unpack(u, parameters)
            residual, jacobian, runs = self.shooting.system(points, period, p, self.index, reference)
            full = np.vstack([jacobian, tangent * W])
            rhs = -np.concatenate([residual, [tangent @ (W * (u - u_pred))]])
            step = np.linalg.solve(full, rhs)
            u = u + step
            if np.linalg.norm(step * np.sqrt(W)) < tol:
                points, period, p = self.unpack(u, parameters)
                residual, jacobian, runs = self.shooting.system(points, period, p, self.index, points[0])
                return u, self.shooting.orbit(points, period, p, runs), jacobian, iteration
        raise ShootingError(f"corrector did not converge in {max_iterations} iterations "
                            f"(last residual {np.linalg.norm(residual):.2e})")

    def tangent(self, jacobian, previous):
        W = self.weights
        full = np.vstack([jacobian, previous * W])
        t = np.linalg.solve(full, np.concatenate([np.zeros(jacobian.shape[0]), [1.0]]))
        return t / np.sqrt(t @ (W * t))

    def point(self, orbit):
        return _branch_point(self.flow, orbit, self.index, self.amplitude_component)

    def amplitude(self, orbit):
        return cycle_amplitude(self.flow, orbit, self.amplitude_component)


def cycle_amplitude(flow: CompiledFlow, orbit: PeriodicOrbit, component: int = 0, samples: int = 128) -> float:
    """max |x_k| along the orbit: sampled, then refined by a parabola through the largest sample."""
    x = orbit.state.copy()
    values = [abs(x[component])]
    dt = orbit.period / samples
    for _ in range(samples):
        x = flow.flow(x, dt, orbit.parameters, rtol=1e-10, atol=1e-14)["x"]
        values.append(abs(x[component]))
    values = np.array(values[:-1])
    k = int(np.argmax(values))
    left, mid, right = values[k - 1], values[k], values[(k + 1) % samples]
    curvature = left - 2 * mid + right
    return float(mid - 0.125 * (right - left) ** 2 / curvature) if curvature < 0 else float(mid)


def _branch_point(flow, orbit, parameter_index, amplitude_component) -> BranchPoint:
    return BranchPoint(float(orbit.parameters[parameter_index]), orbit.period,
                       cycle_amplitude(flow, orbit, amplitude_component), orbit.multipliers, orbit.stable, orbit)


def cycle_at(flow: CompiledFlow, near: BranchPoint, parameter: float, parameter_index: int = 0,
             amplitude_component: int = 0) -> BranchPoint:
    """The cycle at exactly ``parameter``, corrected by shooting from the nearby branch point ``near``.

    For comparisons at a given parameter (e.g. with time integration) without
    interpolating along the branch.  Raises ``ShootingError`` if Newton fails.
    """
    p = np.array(near.orbit.parameters, dtype=float)
    p[parameter_index] = parameter
    orbit = Shooting(flow, len(near.orbit.points)).correct(near.orbit.state, near.period, p)
    return _branch_point(flow, orbit, parameter_index, amplitude_component)


def _test_functions(t, orbit, index_of_parameter):
    M = orbit.monodromy
    pd = float(np.linalg.det(M + np.eye(M.shape[0])))
    nontrivial = orbit.nontrivial_multipliers
    complex_outside = int(np.sum((np.abs(nontrivial.imag) > 1e-8) & (np.abs(nontrivial) > 1.0)))
    return {"LPC": float(t[index_of_parameter]), "PD": pd, "NS": complex_outside}


MAX_MULTIPLIER_JUMP = 0.1
"""Largest accepted change of a Floquet multiplier of modulus ≤ 2 between consecutive points."""


def _multiplier_jump(old: np.ndarray, new: np.ndarray) -> float:
    """How far the multipliers near the unit circle moved: each new one to the nearest old one."""
    near = new[np.abs(new) <= 2.0]
    if near.size == 0:
        return 0.0
    return float(max(np.min(np.abs(old - m)) for m in near))


def _arclength_weights(n, segments, state_scale, period_scale, parameter_scale) -> np.ndarray:
    """Diagonal weights of ``(X, T, p)`` in the arclength, from their typical scales."""
    state_scale = np.broadcast_to(np.asarray(state_scale, dtype=float), (n,))
    return np.concatenate([np.tile(1 / state_scale ** 2, segments), [1 / period_scale ** 2, 1 / parameter_scale ** 2]])


def continue_orbits(flow: CompiledFlow, hopf: HopfPoint, parameter_range, *, segments: int = 1,
                    initial_amplitude: float = 1e-5, amplitude_component: int = 0, state_scale=None,
                    parameter_scale: float | None = None, **options) -> Branch:
    """Continue the cycles born at ``hopf`` while the parameter stays in ``parameter_range``.

    ``initial_amplitude`` is the first cycle's amplitude in component
    ``amplitude_component``; ``state_scale`` (per component, default from the
    Hopf eigenvector) and ``parameter_scale`` (default |p_H|) set the weights of
    the states and the parameter in the arclength; the period is scaled by 2π/ω.
    Further ``options`` (step sizes, ``max_points``, ``callback`` for progress,
    ...) are those of ``continue_from``.
    """
    index = hopf.parameter_index
    lo, hi = sorted(float(b) for b in parameter_range)
    if not lo <= hopf.parameter <= hi:
        raise ValueError(f"the Hopf point ({hopf.parameter:g}) lies outside the range [{lo:g}, {hi:g}]")
    shooting = Shooting(flow, segments)
    q = hopf.normal_form.q
    if state_scale is None:
        state_scale = 2 * np.abs(q) / abs(q[amplitude_component]) * max(initial_amplitude, 1e-300) * 100
    if parameter_scale is None:
        parameter_scale = abs(hopf.parameter) or 1.0

    def start(amplitude):
        z = amplitude / (2 * abs(q[amplitude_component]))
        offset = -hopf.lyapunov * z ** 2 / hopf.transversality
        p = np.array(hopf.parameters, dtype=float)
        p[index] = hopf.parameter + offset
        period = 2 * np.pi / (hopf.omega + hopf.c1.imag * z ** 2)
        try:
            return shooting.correct(hopf.state + 2 * np.real(z * q), period, p)
        except (ShootingError, IntegrationError) as err:
            raise ContinuationError(f"could not start from the Hopf point at {hopf.parameter:.8g} with amplitude "
                                    f"{amplitude:g}: {err}") from err

    return continue_from(flow, start(initial_amplitude), start(2 * initial_amplitude), index, (lo, hi),
                         state_scale=state_scale, period_scale=2 * np.pi / hopf.omega,
                         parameter_scale=parameter_scale, segments=segments,
                         amplitude_component=amplitude_component, **options)


def continue_from(flow: CompiledFlow, first: PeriodicOrbit, second: PeriodicOrbit, parameter_index: int,
                  parameter_range, *, state_scale, period_scale: float, parameter_scale: float, segments: int = 1,
                  amplitude_component: int = 0, step: float = 0.02, min_step: float = 1e-5, max_step: float = 0.3,
                  max_points: int = 400, locate_tol: float = 1e-9, coefficients: bool = True,
                  max_amplitude: float | None = None, stop_after: int | None = None, callback=None) -> Branch:
    """Continue a branch through two nearby orbits ``first`` → ``second`` (same number of segments).

    The branch ends when the parameter leaves its range, after ``max_points``
    points, once the amplitude exceeds ``max_amplitude`` (e.g. the range in
    which a fitted model is valid), or once ``stop_after`` special points have
    been located (as MATCONT stops at a bifurcation).
    """
    weights = _arclength_weights(flow.dim, segments, state_scale, period_scale, parameter_scale)
    continuer = _Continuer(flow, Shooting(flow, segments), parameter_index, weights, amplitude_component)
    lo, hi = sorted(float(b) for b in parameter_range)
    return _continue(continuer, first, second, (lo, hi), step, min_step, max_step, max_points, locate_tol,
                     coefficients, max_amplitude, stop_after, callback)


def _continue(continuer, first, second, parameter_range, step, min_step, max_step, max_points, locate_tol,
              coefficients, max_amplitude, stop_after, callback) -> Branch:
    lo, hi = parameter_range
    shooting, index, weights = continuer.shooting, continuer.index, continuer.weights
    u = continuer.pack(second)
    tangent = u - continuer.pack(first)
    tangent /= np.sqrt(tangent @ (weights * tangent))
    points = [continuer.point(first), continuer.point(second)]
    for point in points:
        if callback:
            callback(point)
    orbit = second
    _, jacobian, _ = shooting.system(orbit.points, orbit.period, orbit.parameters, index, orbit.state)
    tangent = continuer.tangent(jacobian, tangent)
    tests = _test_functions(tangent, orbit, -1)
    special: list[SpecialPoint] = []
    h = step
    stop = f"reached {max_points} points"
    while len(points) < max_points:
        try:
            u_new, orbit_new, jacobian_new, iterations = continuer.correct(u + h * tangent, tangent, orbit.state,
                                                                           orbit.parameters)
        except (ShootingError, np.linalg.LinAlgError, RuntimeError) as err:
            h /= 2
            if h < min_step:
                raise ContinuationError(
                    f"continuation stopped at parameter {u[-1]:.10g}, period {u[-2]:.6g}: the corrector failed "
                    f"with every step down to {min_step:g} ({err})") from err
            continue
        if _multiplier_jump(orbit.multipliers, orbit_new.multipliers) > MAX_MULTIPLIER_JUMP and h / 2 >= min_step:
            # A test function can change sign twice within one long step (a multiplier
            # dipping below −1 and back) and the pair of flips would go unseen.
            h /= 2
            continue
        tangent_new = continuer.tangent(jacobian_new, tangent)
        tests_new = _test_functions(tangent_new, orbit_new, -1)
        for kind in ("LPC", "PD"):
            if np.sign(tests[kind]) != np.sign(tests_new[kind]) and tests[kind] != 0:
                special.append(_locate(kind, continuer, u, tangent, orbit, h, tests[kind], tests_new[kind],
                                       locate_tol, coefficients))
        if tests["NS"] != tests_new["NS"]:
            special.append(SpecialPoint("NS", float(u_new[-1]), orbit_new.period, continuer.amplitude(orbit_new),
                                        orbit_new.multipliers, None, None, orbit_new))
        u, tangent, orbit, tests = u_new, tangent_new, orbit_new, tests_new
        point = continuer.point(orbit)
        points.append(point)
        if callback:
            callback(point)
        if not lo <= u[-1] <= hi:
            stop = f"left the parameter range at {u[-1]:.8g}"
            break
        if max_amplitude is not None and point.amplitude > max_amplitude:
            stop = f"amplitude {point.amplitude:.4g} exceeded {max_amplitude:g} at parameter {u[-1]:.8g}"
            break
        if stop_after is not None and len(special) >= stop_after:
            stop = f"stopped after {len(special)} special points, at parameter {u[-1]:.8g}"
            break
        h = min(h * 1.5, max_step) if iterations <= 3 else (h * 0.7 if iterations >= 6 else h)
    return Branch(points, special, stop)


def switch_at_period_doubling(flow: CompiledFlow, pd: SpecialPoint, parameter_index: int, parameter_range, *,
                              state_scale, parameter_scale: float, amplitude: float, segments: int = 1,
                              **options) -> Branch:
    """The period-2 branch born at ``pd``: start from the doubled orbit along the flip eigenfunction."""
    orbit = pd.orbit
    values, vectors = np.linalg.eig(orbit.monodromy)
    v0 = np.real(vectors[:, int(np.argmin(np.abs(values + 1)))])
    v0 /= np.abs(v0).max()
    doubled_period = 2 * orbit.period
    times = np.arange(segments) * doubled_period / segments
    base, direction = [], []
    for t in times:
        run = flow.flow(orbit.state, t, orbit.parameters, direction=v0) if t > 0 else \
            {"x": orbit.state.copy(), "z1": v0.copy()}
        base.append(run["x"])
        direction.append(run["z1"])
    shooting = Shooting(flow, segments)
    doubled = shooting.orbit(np.array(base), doubled_period, orbit.parameters)
    n = flow.dim
    weights = _arclength_weights(n, segments, state_scale, doubled_period, parameter_scale)
    continuer = _Continuer(flow, shooting, parameter_index, weights, options.get("amplitude_component", 0))
    tangent = np.concatenate([np.array(direction).ravel(), [0.0, 0.0]])
    tangent /= np.sqrt(tangent @ (weights * tangent))
    u0 = continuer.pack(doubled)
    h = amplitude / np.abs(v0).max() * np.sqrt(weights[:n].max())
    _, second, _, _ = continuer.correct(u0 + h * tangent, tangent, doubled.state, doubled.parameters, max_iterations=20)
    return continue_from(flow, doubled, second, parameter_index, parameter_range, state_scale=state_scale,
                         period_scale=doubled_period, parameter_scale=parameter_scale, segments=segments, **options)


def _locate(kind, continuer, u0, tangent0, orbit0, h, g0, g1, tol, coefficients) -> SpecialPoint:
    """Secant (Illinois) on the arclength s ∈ (0, h) from u0 for the zero of the test function."""
    def evaluate(s):
        u, orbit, jacobian, _ = continuer.correct(u0 + s * tangent0, tangent0, orbit0.state, orbit0.parameters,
                                                  max_iterations=12, tol=1e-11)
        t = continuer.tangent(jacobian, tangent0)
        return u, orbit, _test_functions(t, orbit, -1)[kind]

    # Stop on the arclength, not the parameter: at a fold p is flat in s, so a
    # converged p can still leave the orbit (and its coefficient) off the fold.
    a, b, ga, gb = 0.0, h, g0, g1
    u, orbit = u0, orbit0
    for _ in range(60):
        s = b - gb * (b - a) / (gb - ga)
        u, orbit, g = evaluate(s)
        if np.sign(g) == np.sign(gb):
            ga *= 0.5
        else:
            a, ga = b, gb
        step, b, gb = abs(s - b), s, g
        if step <= tol * h or g == 0:
            break
    coefficient = invariant = None
    if coefficients:
        if kind == "LPC":
            coefficient = invariant = _fold_coefficient_at(continuer, evaluate, s, h)
        else:
            flip = flip_coefficients(continuer.flow, orbit)
            coefficient, invariant = flip.coefficient_invariant, flip.map_coefficient
    return SpecialPoint(kind, float(u[-1]), orbit.period, continuer.amplitude(orbit), orbit.multipliers,
                        coefficient, invariant, orbit)


def _fold_coefficient_at(continuer, evaluate, s_fold, h):
    """b at the fold: averages of b on both sides of it (error O(δ²)), Richardson-extrapolated to O(δ⁴)."""
    def symmetric(delta):
        return 0.5 * sum(fold_coefficient(continuer.flow, evaluate(s_fold + sign * delta)[1]) for sign in (-1, 1))

    delta = 1e-3 * h
    return (4 * symmetric(delta / 2) - symmetric(delta)) / 3


def continue_cycles(model, hopf_point, speed_kmh, **options) -> Branch:
    """Continue the cycles of a model's Hopf point over a speed range given in km/h.

    ``model`` needs a ``field`` (``SymbolicVectorField``) whose first parameter is
    the speed in m/s, e.g. ``WheelsetModel``.  Options go to ``continue_orbits``.
    """
    flow = getattr(model, "compiled_flow", None) or CompiledFlow(model.field)
    lo, hi = (kmh_to_ms(s) for s in speed_kmh)
    return continue_orbits(flow, hopf_point, (lo, hi), **options)
