"""Recovering Table 1: the Table 2 certificate, the convention search and their inputs."""
import numpy as np
import pytest

from wheelset import Parameters
from wheelset.reproduction import reconstruction, table2_bound

LAM0 = np.array([0.1125, 0.1206, 0.1286, 0.1368, 0.5135, 0.6135, 0.7135, 0.8135])
UNIT = np.full(8, 1e-7)


def speeds(combinations, lam0=LAM0):
    return reconstruction.speed_from_combinations(combinations, lam0) * 3.6


def test_certificate_finds_a_fit_where_one_exists():
    exact = reconstruction.eq8_combinations(Parameters.reconstruction().coefficients, 0.3434)
    result = table2_bound.certify(LAM0, speeds(exact), UNIT, threshold=0.5)
    assert not result.proved and result.best_misfit <= 0.5


def test_certificate_proves_that_contradictory_rows_cannot_be_met():
    """A ninth row repeating one λ(0) with a speed 10 units away: any fit misses one of the two by ≥ 5 units.
    (Units of 0.01 km/h keep the branch and bound short; the real table's 1e-7 needs finer boxes.)"""
    exact = reconstruction.eq8_combinations(Parameters.reconstruction().coefficients, 0.3434)
    lam0, unit = np.append(LAM0, LAM0[4]), np.full(9, 0.01)
    v = speeds(exact, lam0)
    v[-1] += 10 * unit[0]
    assert table2_bound.certify(lam0, v, unit, threshold=3.0).proved
    witness = table2_bound.certify(lam0, v, unit, threshold=5.5)
    assert not witness.proved and 5.0 - 1e-6 <= witness.best_misfit <= 5.5 and 8 in witness.binding


def test_certificate_rejects_bad_input():
    with pytest.raises(ValueError, match="equal-length"):
        table2_bound.certify(LAM0[:3], speeds([1, 1, 0, 0], LAM0[:3]), UNIT[:3])
    with pytest.raises(ValueError, match="threshold"):
        table2_bound.certify(LAM0, speeds([600, 200, -0.1, 0.015]), UNIT, threshold=0)


def test_combinations_invert():
    P = Parameters.reconstruction()
    r0_b = P.r0 * P.b
    a = reconstruction.coefficients_from_combinations(reconstruction.eq8_combinations(P.coefficients, r0_b), r0_b,
                                                      P.a3, P.a7)
    assert np.allclose(a, P.coefficients, rtol=1e-12)


def test_plausibility_and_conventions():
    P = Parameters.reconstruction()
    assert reconstruction.plausible_parameters(P.coefficients, P.m, P.r0 * P.b) is not None
    assert reconstruction.plausible_parameters(P.coefficients, 50.0, P.r0 * P.b) is None  # a 50 kg wheelset
    with pytest.raises(ValueError, match="convention"):
        reconstruction.convention_search("radians")


def test_minimax_fit_is_bracketed_by_its_certificate():
    """The same contradiction: the Chebyshev optimum is exactly 5 units, met by the two repeated rows."""
    exact = reconstruction.eq8_combinations(Parameters.reconstruction().coefficients, 0.3434)
    lam0, unit = np.append(LAM0, LAM0[4]), np.full(9, 0.01)
    v = speeds(exact, lam0)
    v[-1] += 10 * unit[0]
    fit = table2_bound.minimax_fit(lam0, v, unit, start_threshold=5.5, margin=0.05)
    assert fit.certificate.proved and fit.lower_bound < 5.0 <= fit.misfit < 5.01  # the descent: an upper bound
    assert {4, 8} <= set(fit.binding)
    with pytest.raises(ValueError, match="margin"):
        table2_bound.minimax_fit(lam0, v, unit, margin=0.0)


def test_the_family_is_not_pinned_in_r0b():
    """Walked outward from the reconstruction with warm starts (steps halved where a member is not found), the
    family meets Table 2's floor and the three Hopf values over at least r0·b ∈ [0.333, 0.353] m²: the paper's
    numbers leave r0·b free far beyond the probe the sensitivities use."""
    R = Parameters.reconstruction()
    span = reconstruction.FAMILY_SPAN_R0B
    low, high = reconstruction.family_edges(R, step=2.5e-4, resolution=3e-5, limits=span)
    assert low <= span[0] + 1e-9 and high >= span[1] - 1e-9


def test_the_bound_formula_is_eq8():
    """The certificate's v_b(x1, x2, p, q) is eq.(8) itself, for random coefficient sets."""
    from wheelset import linear

    rng = np.random.default_rng(8)
    for _ in range(20):
        a = np.exp(rng.uniform(np.log(10), np.log(3e4), 7))
        r0_b = rng.uniform(0.3, 0.4)
        a[3] = a[6] / r0_b  # a7/a4 = r0·b
        for lam0 in (0.1, 0.5):
            try:
                exact = linear.bifurcation_speed(a, lam0)
            except ValueError:
                continue
            combined = reconstruction.speed_from_combinations(reconstruction.eq8_combinations(a, r0_b), lam0)
            assert combined == pytest.approx(exact, rel=1e-12)
            misfit = table2_bound.misfits(reconstruction.eq8_combinations(a, r0_b), [lam0], [exact * 3.6], [1e-7])
            assert abs(misfit[0]) < 1e-3
