"""The sympy re-derivation of §3 against the printed formulas (chapter 3 shows the same)."""
import numpy as np
import pytest
import sympy as sp

from wheelset import linear, printed, symbolic


def test_eq4_and_eq5():
    derived = symbolic.characteristic_coefficients()
    assert all(sp.simplify(d - p) == 0 for d, p in zip(derived, printed.CHARACTERISTIC_COEFFICIENTS))


def test_eq7_and_eq8():
    assert sp.simplify(symbolic.hurwitz_delta3() - printed.DELTA3) == 0
    assert sp.simplify(symbolic.bifurcation_speed_squared() - printed.BIFURCATION_SPEED_SQUARED) == 0
    assert sp.simplify(symbolic.omega0_squared() - printed.OMEGA0_SQUARED) == 0


def test_eq13_matches_and_eq14_is_misprinted():
    (xi, eta, zeta), B, C = symbolic.forms()
    assert sp.simplify(B - printed.quadratic_form(xi, eta)) == sp.zeros(4, 1)
    misprinted = printed.cubic_form(xi, eta, zeta)
    assert misprinted.shape == (5, 1) and C.shape == (4, 1)
    assert C[3] != 0 and C[2] == 0


def test_eigenvectors_vanish_only_through_the_characteristic_polynomial():
    q0, p0, residual_q, residual_p, P_plus, P_minus = symbolic.eigenvector_residuals()
    assert list(residual_q[:3]) == [0, 0, 0] and sp.cancel(sp.expand(residual_q[3] * symbolic.a3) / P_plus) == -1
    assert list(residual_p[1:]) == [0, 0, 0] and sp.cancel(sp.expand(residual_p[0] * symbolic.a3) / P_minus) == -1
    assert sp.simplify(p0[0] - printed.P0_FIRST) == 0 and sp.simplify(p0[2] - printed.P0_THIRD) == 0
    assert q0[0] != printed.Q0[0] and sp.simplify(q0[3] - printed.Q0[3]) == 0


def test_symbolic_and_numeric_bifurcation_speed_agree(model_a):
    a = model_a.parameters.coefficients
    subs = dict(zip(symbolic.A, a)) | {symbolic.l0: model_a.lambda0}
    assert float(sp.sqrt(symbolic.bifurcation_speed_squared().subs(subs))) == pytest.approx(
        model_a.hopf().speed, rel=1e-12)


def test_eq20_as_printed_differs_only_when_B_is_nonzero(model_a, model_extended):
    for model, differs in ((model_a, False), (model_extended, True)):
        hopf = model.hopf()
        f, x0, p = model.field, np.zeros(4), hopf.parameters
        value = printed.c1_eq20_as_printed(f.jacobian(x0, p), lambda u, v: f.B(x0, p, u, v),
                                           lambda u, v, w: f.C(x0, p, u, v, w)).real
        assert (abs(value - hopf.lyapunov) > 1e-6 * abs(hopf.lyapunov)) == differs


def test_eq25_as_printed_uses_unnormalised_q_and_conjugate_k(model_a):
    hopf = model_a.hopf()
    a = model_a.parameters.coefficients
    q0, p0 = linear.hopf_eigenvectors(a, model_a.lambda0, hopf.speed, hopf.omega)
    as_printed = printed.first_lyapunov_eq25(q0, p0, model_a.conicity.derivative(0.0, 2), a, hopf.omega)
    forms = linear.first_lyapunov_closed_form(a, model_a.lambda0, model_a.conicity.derivative(0.0, 2),
                                              hopf.speed, hopf.omega)
    assert as_printed == pytest.approx(forms["eq25_as_printed"], rel=1e-12)


def test_eq25_bracket_is_derived_from_the_four_row_cubic_form():
    derived, (q3, p2) = symbolic.eq25_bracket()
    assert sp.simplify(derived - sp.expand(printed.eq25_bracket(q3, p2))) == 0


def test_long_results_are_typeset_in_lines_that_fit():
    """eq.(8)'s v_b² and eq.(14)'s fourth row are broken at top-level signs, and the lines say the same thing."""
    from wheelset.reproduction.typeset import WIDTH, long_equation, top_level_terms, visible_length

    def lines_of(math):
        body = math.data.removeprefix(r"\begin{aligned}").removesuffix(r"\end{aligned}")
        return body.split(r"\\ ")

    def rejoined(lines):
        """The right-hand sides, as one string without spaces."""
        return "".join(line.split("&", 1)[1].removeprefix("=").removeprefix(r"\quad") for line in lines).replace(" ", "")

    vb2 = sp.factor(symbolic.bifurcation_speed_squared())
    numerator, denominator = sp.fraction(vb2)
    lines = lines_of(long_equation("v_b^2", vb2))
    assert len(lines) >= 3 and all(visible_length(line) <= WIDTH + 12 for line in lines)
    assert lines[0].replace(" ", "") == rf"v_b^2&=\frac{{{sp.latex(numerator)}}}{{D}},".replace(" ", "")
    assert rejoined(lines[1:]) == sp.latex(denominator).replace(" ", "")

    c4 = symbolic.forms()[2][3]
    lines = lines_of(long_equation("C_4", c4, width=30))
    assert len(lines) >= 2 and rejoined(lines) == sp.latex(c4).replace(" ", "")
    assert top_level_terms(r"a - \left(b + c\right) + d_{1 + 2}") == ["a", r"- \left(b + c\right)", "+ d_{1 + 2}"]
    assert top_level_terms(r"a \leftarrow b + c") == [r"a \leftarrow b", "+ c"]
