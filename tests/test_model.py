"""The wheelset model: closed forms of §3 against the generic numerics."""
import numpy as np
import pytest

from wheelset import linear
from wheelset.conicity import ExpressionConicity, type_a
from wheelset.model import WheelsetModel
from wheelset.parameters import DELTA1
from wheelset.numerics import poincare_section
from wheelset.numerics.equilibria.normal_form import first_lyapunov_coefficient
from wheelset.units import kmh_to_ms, ms_to_kmh


@pytest.mark.parametrize("speed", [0.0, -3.0, float("nan"), float("inf")])
def test_rejects_bad_speed(model_a, speed):
    with pytest.raises(ValueError, match="positive number of m/s"):
        model_a.linearisation(speed=speed)


def test_rejects_conicity_without_formula():
    with pytest.raises(TypeError, match="needs a formula"):
        WheelsetModel(conicity=lambda y: 0.2)


def test_non_smooth_conicity_is_rejected():
    with pytest.raises(ValueError, match="not smooth"):
        WheelsetModel(conicity=ExpressionConicity("0.1 + 20*Abs(y)"))


def test_jacobian_is_eq4(model_b):
    P, lam0 = model_b.parameters, model_b.lambda0
    for speed in (10.0, 25.0, 60.0):
        assert np.allclose(model_b.linearisation(speed=speed), linear.jacobian_at_origin(P.coefficients, lam0, speed))


def test_the_divergence_is_the_creep_damping_everywhere(rng):
    """tr f_x = −(a3 + a7)/v at any state, with eq.(27), F_T and a rolling-radius difference (a closed form against
    the symbolic Jacobian): what Lyapunov exponents must sum to."""
    from wheelset import conicity
    model = WheelsetModel(conicity=conicity.type_b_extended(), lateral_force=True)
    p = model.parameter_vector(speed_kmh=143.0, radius_difference_mm=-0.25)
    for x in rng.normal(scale=[4e-3, 0.1, 2e-3, 0.05], size=(5, 4)):
        trace = np.trace(model.field.jacobian(x, p))
        assert trace == pytest.approx(linear.divergence(model.parameters.coefficients, kmh_to_ms(143.0)), rel=1e-12)


def test_characteristic_polynomial_is_eq5(model_b):
    speed = 27.0
    c = linear.characteristic_coefficients(model_b.parameters.coefficients, model_b.lambda0, speed)
    assert np.allclose(np.poly(model_b.linearisation(speed=speed)), c, rtol=1e-10)


@pytest.mark.parametrize("fixture", ["model_a", "model_b", "model_extended"])
def test_closed_form_speed_and_frequency_match_eigenvalues(fixture, request):
    model = request.getfixturevalue(fixture)
    hopf = model.hopf()
    a = model.parameters.coefficients
    assert model.bifurcation_speed() == pytest.approx(hopf.speed, rel=1e-11)
    assert linear.hopf_frequency(a, model.lambda0) == pytest.approx(hopf.omega, rel=1e-11)
    assert linear.hurwitz_delta3(a, model.lambda0, hopf.speed) == pytest.approx(0.0, abs=1e-9 * abs(
        linear.hurwitz_delta3(a, model.lambda0, 0.5 * hopf.speed)))
    assert hopf.speed_kmh == pytest.approx(ms_to_kmh(hopf.speed))


def test_stability_changes_at_the_hopf_point(model_b):
    hopf = model_b.hopf()
    assert model_b.eigenvalues(speed=0.99 * hopf.speed).real.max() < 0
    assert model_b.eigenvalues(speed=1.01 * hopf.speed).real.max() > 0
    assert hopf.transversality > 0


def test_transversality_against_finite_differences(model_a):
    hopf = model_a.hopf()
    h = 1e-5 * hopf.speed
    slope = (model_a.eigenvalues(speed=hopf.speed + h).real.max()
             - model_a.eigenvalues(speed=hopf.speed - h).real.max()) / (2 * h)
    assert hopf.transversality == pytest.approx(slope, rel=1e-6)


def test_eigenvectors_of_eqs_15_16(model_a):
    hopf = model_a.hopf()
    a = model_a.parameters.coefficients
    q0, p0 = linear.hopf_eigenvectors(a, model_a.lambda0, hopf.speed, hopf.omega)
    A0 = model_a.linearisation(speed=hopf.speed)
    assert np.allclose(A0 @ q0, 1j * hopf.omega * q0, atol=1e-8 * np.abs(A0).max())
    assert np.allclose(A0.T @ p0, -1j * hopf.omega * p0, atol=1e-8 * np.abs(A0).max())


@pytest.mark.parametrize("fixture", ["model_a", "model_b", "model_extended"])
def test_forms_of_eqs_13_14_match_symbolic(fixture, request, rng):
    model = request.getfixturevalue(fixture)
    p = model.parameter_vector(speed=30.0)
    a, lam = model.parameters.coefficients, model.conicity
    B = linear.quadratic_form(a, lam.derivative(0.0, 1))
    C = linear.cubic_form(a, lam.derivative(0.0, 2), model.delta1 / model.parameters.m)
    u, v, w = (rng.normal(size=4) + 1j * rng.normal(size=4) for _ in range(3))
    zero = np.zeros(4)
    assert np.allclose(model.field.B(zero, p, u, v), B(u, v), rtol=1e-10, atol=0)
    assert np.allclose(model.field.C(zero, p, u, v, w), C(u, v, w), rtol=1e-10, atol=0)


@pytest.mark.parametrize("fixture", ["model_a", "model_b"])
def test_eq25_closed_form_matches_general_formula(fixture, request):
    """With λ'(0) = 0 only ⟨p, C(q,q,q̄)⟩ survives (§4.2)."""
    model = request.getfixturevalue(fixture)
    hopf = model.hopf()
    forms = linear.first_lyapunov_closed_form(model.parameters.coefficients, model.lambda0,
                                             model.conicity.derivative(0.0, 2), hopf.speed, hopf.omega)
    assert forms["matcont"] == pytest.approx(hopf.lyapunov, rel=1e-10)
    assert forms["kuznetsov"] == pytest.approx(hopf.lyapunov_kuznetsov, rel=1e-10)
    # The paper's printed 1/k̄ (instead of 1/k) gives a visibly different number.
    assert abs(forms["eq25_normalised"] - hopf.lyapunov) > 1e-5 * abs(hopf.lyapunov)
    # Re(α) > 0, as §4.2 states, so sign(l1) = sign(λ''(0)): Proposition 3.
    alpha = linear.alpha(model.parameters.coefficients, model.lambda0, hopf.speed, hopf.omega)
    assert alpha.real > 0
    assert np.sign(hopf.lyapunov) == np.sign(model.conicity.derivative(0.0, 2))


def test_lateral_force_enters_the_cubic_term(model_extended):
    hopf = model_extended.hopf()
    a = model_extended.parameters.coefficients
    lam = model_extended.conicity
    A0 = linear.jacobian_at_origin(a, lam(0.0), hopf.speed)
    B = linear.quadratic_form(a, lam.derivative(0.0, 1))
    with_ft = first_lyapunov_coefficient(A0, B, linear.cubic_form(a, lam.derivative(0.0, 2), DELTA1 / model_extended.parameters.m))
    without = first_lyapunov_coefficient(A0, B, linear.cubic_form(a, lam.derivative(0.0, 2)))
    assert with_ft.lyapunov == pytest.approx(hopf.lyapunov, rel=1e-10)
    # F_T is not negligible at the Hopf point: dropping it changes Re c1 by more than 1 %.
    assert abs(with_ft.lyapunov - without.lyapunov) > 0.01 * abs(without.lyapunov)


def test_hopf_bracket_without_crossing(model_a):
    with pytest.raises(ValueError, match=r"crosses the imaginary axis for speed_kmh in \[10, 100\] km/h"):
        model_a.hopf(speed_kmh=(10.0, 100.0))


def test_bifurcation_speed_without_hopf():
    a = type_a()
    model = WheelsetModel(conicity=a)
    with pytest.raises(ValueError, match="no real speed"):
        linear.bifurcation_speed(model.parameters.coefficients, -5.0)


def test_simulation_decays_below_and_grows_above_the_hopf_speed(model_b):
    """Direct time simulation confirms the linear stability change."""
    vb = model_b.hopf().speed
    x0 = [1e-4, 0, 0, 0]
    below = model_b.simulate(x0, speed=0.9 * vb, t_end=4.0)
    above = model_b.simulate(x0, speed=1.1 * vb, t_end=4.0)
    assert np.abs(below.y[0, -200:]).max() < 0.5e-4
    assert np.abs(above.y[0, -200:]).max() > 2e-4


def test_supercritical_cycle_amplitude_matches_normal_form(model_b):
    """Independent check of l1: the attracting cycle just above v_b, reached by simulation (LSODA; its maximum of y
    located on the section ẏ = 0, not read off samples), has the amplitude 2|q_1|·√(−d1 Δv / Re c1) of the normal
    form, to O(Δv): within 1.1e-4 at Δv = 8e-4 v_b and about a third of that at half the distance."""
    hopf = model_b.hopf()
    errors = []
    for fraction, settle in ((8e-4, 600.0), (4e-4, 1200.0)):   # the approach to the cycle slows like 1/Δv
        dv = fraction * hopf.speed
        predicted = 2 * np.abs(hopf.normal_form.q[0]) * np.sqrt(-hopf.transversality * dv / hopf.lyapunov)
        (maximum,) = poincare_section(model_b.field, [predicted, 0, 0, 0], model_b.parameter_vector(speed=hopf.speed + dv),
                                      component=1, crossings=1, transient=settle, upward=False)[:, 0]
        errors.append(maximum / predicted - 1)
    assert abs(errors[0]) < 3e-4 and abs(errors[1]) < 0.5 * abs(errors[0])


def test_kmh_conversion():
    assert kmh_to_ms(36.0) == pytest.approx(10.0)


def test_bad_input_to_the_model_is_named(model_b):
    with pytest.raises(ValueError, match="t_end must be a positive number of seconds"):
        model_b.simulate([1e-3, 0, 0, 0], speed=30.0, t_end=-1.0)
    with pytest.raises(ValueError, match="t_end must be a positive"):
        model_b.simulate([1e-3, 0, 0, 0], speed=30.0, t_end=-1e-9)
    with pytest.raises(ValueError, match="four finite numbers"):
        model_b.simulate([1e-3, 0, 0], speed=30.0, t_end=1.0)
    with pytest.raises(ValueError, match="f11_mn must be a finite number of MN"):
        model_b.hopf(f11_mn="1.5e6")
    # N given where MN is asked for: quoted back in MN, with the slip named.
    with pytest.raises(ValueError, match=r"f11_mn = 1\.5e\+06 MN is outside the physical range 0\.01–100 MN; "
                                         r"1\.5e\+06 N would be 1\.5 MN"):
        model_b.hopf(f11_mn=1.5e6)
    with pytest.raises(ValueError, match=r"f11_mn = 0\.001 MN is outside the physical range 0\.01–100 MN$"):
        model_b.hopf(f11_mn=1e-3)
    with pytest.raises(TypeError, match="Parameters object"):
        WheelsetModel("paper")
    with pytest.raises(TypeError, match="pair"):
        model_b.hopf(speed_kmh=120)


def test_creep_coefficient_in_the_wrong_unit_is_caught():
    from wheelset import Parameters

    with pytest.raises(ValueError, match="outside the physical range.*MN"):
        Parameters.paper().replace(f11=1.5232)
    assert Parameters.paper().replace(f11=1.5232e6).f11 == 1.5232e6


@pytest.mark.parametrize("speed_kmh, options, error, message", [
    (120.0, {}, TypeError, "pair"),
    ((float("nan"), 160.0), {}, ValueError, "each end of speed_kmh must be a positive number of km/h"),
    ((-100.0, 160.0), {}, ValueError, "each end of speed_kmh must be a positive number of km/h"),
    ((160.0, 100.0), {}, ValueError, "increasing"),
    ((130.0, 160.0), {}, ValueError, r"Hopf point at 91.53\d* km/h lies outside speed_kmh = \[130, 160\] km/h"),
    ((80.0, 160.0), dict(max_amplitude=-1.0), ValueError, "max_amplitude must be a positive number of m"),
    ((80.0, 160.0), dict(segments=0), ValueError, "segments"),
])
def test_continue_cycles_rejects_bad_input(model_b, speed_kmh, options, error, message):
    from wheelset.continuation import continue_cycles

    with pytest.raises(error, match=message):
        continue_cycles(model_b, model_b.hopf(), speed_kmh=speed_kmh, progress=False, **options)


def test_symmetric_cycles_need_odd_equations(model_extended):
    from wheelset.continuation import continue_cycles

    assert model_extended.symmetry is None, "eq.(27) is not even"
    with pytest.raises(ValueError, match="symmetric=True needs odd equations"):
        continue_cycles(model_extended, model_extended.hopf(), speed_kmh=(80.0, 160.0), symmetric=True,
                        progress=False)


@pytest.mark.parametrize("settings, message", [
    (dict(step=0.0), "step must be a positive"),
    (dict(step=-0.02), "step must be a positive"),
    (dict(max_points=0), "max_points"),
    (dict(step=0.5, max_step=0.3), "min_step ≤ step ≤ max_step"),
    (dict(stop_after=0), "stop_after"),
])
def test_continuation_settings_reject_bad_values(settings, message):
    from wheelset.numerics import ContinuationSettings

    with pytest.raises(ValueError, match=message):
        ContinuationSettings(**settings)
    with pytest.raises(ValueError, match="unknown continuation settings"):
        ContinuationSettings().replace(stepsize=0.1)


@pytest.mark.parametrize("call, keyword", [
    (lambda m: m.eigenvalues(30.0), "speed_kmh=, speed="),
    (lambda m: m.linearisation(30.0), "speed_kmh=, speed="),
    (lambda m: m.parameter_vector(30.0, 1.5e6), "speed_kmh=, speed=, f11_mn=, f11="),
    (lambda m: m.simulate([1e-3, 0, 0, 0], 30.0, 4.0), "speed_kmh=, speed=, t_end="),
    (lambda m: m.ramp([100.0, 120.0], [1e-3, 0, 0, 0]), "speed_kmh="),
    (lambda m: m.orbit_diagram([100.0, 120.0], [1e-3, 0, 0, 0]), "speed_kmh="),
    (lambda m: m.hopf((50.0, 200.0)), "speed_kmh="),
])
def test_old_positional_calls_name_the_keyword(model_b, call, keyword):
    """Speeds and creep coefficients are keywords that say their unit; the old positional call says which."""
    with pytest.raises(TypeError, match=f"takes these as keywords that say their unit: {keyword}"):
        call(model_b)


@pytest.mark.parametrize("call", [
    lambda m: m.orbit_diagram(speed_kmh=[], x0=[1e-3, 0, 0, 0]),
    lambda m: m.orbit_diagram(speed_kmh=120.0, x0=[1e-3, 0, 0, 0]),
    lambda m: m.ramp(speed_kmh=[], x0=[1e-3, 0, 0, 0]),
    lambda m: m.ramp(speed_kmh=120.0, f11_mn=[], x0=[1e-3, 0, 0, 0]),
])
def test_an_empty_or_scalar_ramp_is_named(model_b, call):
    with pytest.raises(ValueError, match=r"(speed_kmh|f11_mn) must be a non-empty sequence"):
        call(model_b)


def test_both_units_of_one_quantity_are_refused(model_b):
    with pytest.raises(TypeError, match="give the speed once"):
        model_b.eigenvalues(speed=30.0, speed_kmh=108.0)
    with pytest.raises(TypeError, match="give f11 once"):
        model_b.parameter_vector(speed=30.0, f11=1e6, f11_mn=1.0)
    assert np.allclose(model_b.eigenvalues(speed=30.0), model_b.eigenvalues(speed_kmh=108.0), rtol=1e-14)


def test_results_read_at_a_glance(model_b):
    """A result's repr is a one-line summary in km/h and MN, its arrays left to its attributes."""
    from wheelset.continuation import continue_cycles
    from wheelset.numerics import ContinuationSettings, Status

    hopf = model_b.hopf()
    assert repr(hopf).startswith("HopfPoint(v = 91.") and "km/h" in repr(hopf) and len(repr(hopf)) < 200
    branch = continue_cycles(model_b, hopf, speed_kmh=(80.0, 95.0), settings=ContinuationSettings(max_points=30),
                             progress=False)
    assert branch.status in (Status.LEFT_DOMAIN, Status.MAX_POINTS) and branch.settings.max_points == 30
    assert len(repr(branch)) < 400 and "evaluations" in repr(branch)
    assert branch.counts.evaluations >= len(branch.points) and branch.counts.integrations > 0
    assert "km/h" in repr(branch.points[3]) and len(repr(branch.points[3])) < 200


def test_messages_quote_km_per_hour(model_b):
    from wheelset.continuation import continue_cycles

    branch = continue_cycles(model_b, model_b.hopf(), speed_kmh=(80.0, 95.0), progress=False)
    assert branch.message.startswith("reached the domain's edge at v = 95.") and branch.message.endswith("km/h")


def test_simulation_stops_at_a_displacement_bound(model_b):
    """A disturbance growing onto a 1.5 mm cycle stops where it first reaches 1 mm; a bad bound is an error."""
    hopf = model_b.hopf()
    run = model_b.simulate([5e-4, 0, 0, 0], speed=1.5 * hopf.speed, t_end=60.0, max_displacement=1e-3)
    assert run.status == 1 and 0 < run.t_events[0][0] < 60.0
    assert abs(abs(run.y_events[0][0][0]) - 1e-3) < 1e-9 and np.abs(run.y[0]).max() <= 1e-3
    with pytest.raises(ValueError, match="max_displacement must be a positive number of m"):
        model_b.simulate([2e-3, 0, 0, 0], speed=hopf.speed, t_end=1.0, max_displacement=0.0)


def test_hopf_curve_reads_like_the_curves_of_cycles(model_b):
    """Closed form (eq.8 with a4, a7 ∝ f11) against the eigenvalue crossing, in the shared result spec."""
    from wheelset.codim2 import hopf_curve

    curve = hopf_curve(model_b, f11_mn=(0.8, 2.0), samples=4, progress=False)
    assert curve.success and len(curve.points) == 4 and curve.special == []
    for point in curve.points:
        assert point.speed_kmh == pytest.approx(point.numerical_speed_kmh, abs=1e-6)
        # At (v, f11) a pair of eigenvalues of A0 is on the axis, at ±2πi/.period; the rest on the left.
        mu = model_b.eigenvalues(speed=point.speed, f11=point.f11)
        critical = mu[np.argmin(np.abs(mu.real))]
        assert abs(critical.real) < 1e-6 and point.period == pytest.approx(2 * np.pi / abs(critical.imag), rel=1e-8)
        assert point.amplitude == 0.0 and point.stable
        assert np.allclose(np.sort(np.abs(point.multipliers))[-2:], 1.0, atol=1e-6)
