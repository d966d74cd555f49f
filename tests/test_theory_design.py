"""The Section 6 design against the numbers the paper prints, and NPIDDesign on other plants."""
from fractions import Fraction

import control
import numpy as np
import pytest
import sympy as sp

from npid_lib.theory.design import paper_design
from npid_lib.paper import published as paper
from npid_lib.paper import srv02b
from npid_lib.theory.design import NPIDDesign, high_gain_coefficient


@pytest.fixture(scope="module")
def printed():
    """The design with K0 as printed in Section 6."""
    return paper_design()


@pytest.fixture(scope="module")
def exact():
    """The design with K0 exact: PID with a double zero at s = -6 (kd = 25/9, kp = 100/3, ki = 100)."""
    return paper_design(K0=srv02b.K0_EXACT)


# ------------------------------------------------------------------ K0 and the poles
def test_exact_k0_has_double_zero_at_minus_6():
    kd, kp, ki = srv02b.K0_EXACT_FRACTIONS
    # kd s^2 + kp s + ki = kd (s + 6)^2
    assert (kp / kd, ki / kd) == (Fraction(12), Fraction(36))
    np.testing.assert_allclose(np.roots(srv02b.K0_EXACT), [-6.0, -6.0], atol=1e-6)
    # The printed gains are the exact ones rounded to 4 significant figures.
    np.testing.assert_allclose(srv02b.K0_PRINTED, srv02b.K0_EXACT, rtol=5e-4)


@pytest.mark.parametrize("which", ["printed", "exact"])
def test_closed_loop_poles_match_paper(which, request):
    # Paper prints {-24.2, -12.0, -4.8}: 3 significant figures, so within 0.05.
    d = request.getfixturevalue(which)
    assert np.all(np.abs(d.closed_loop_poles.imag) < 1e-9)
    np.testing.assert_allclose(d.closed_loop_poles.real, sorted(paper.CLOSED_LOOP_POLES.value), atol=0.05)


# ------------------------------------------------------------------ P
def _exact_lyapunov(A_L, Q_L):
    """Independent exact rational solution of A_L' P + P A_L = -Q_L by the Kronecker form."""
    n = A_L.shape[0]
    p = sp.symbols(f"p0:{n * n}")
    P = sp.Matrix(n, n, p)
    eqs = A_L.T * P + P * A_L + Q_L
    sol = sp.solve(list(eqs) + [P[i, j] - P[j, i] for i in range(n) for j in range(i)], p, dict=True)
    assert len(sol) == 1
    return P.subs(sol[0])


@pytest.mark.parametrize("which", ["printed", "exact"])
def test_P_agrees_with_exact_rational_solution(which, request):
    d = request.getfixturevalue(which)
    A = sp.Matrix([[sp.Rational("-2.36"), 0, 0], [1, 0, 0], [0, 1, 0]])
    B = sp.Matrix([sp.Rational("13.90"), 0, 0])
    K0 = (
        sp.Matrix([[sp.Rational("2.778"), sp.Rational("33.33"), 100]])
        if which == "printed"
        else sp.Matrix([[sp.Rational(25, 9), sp.Rational(100, 3), 100]])
    )
    P_exact = _exact_lyapunov(A - B * K0, sp.eye(3))
    np.testing.assert_allclose(d.P, np.array(P_exact.evalf(30), dtype=float), rtol=1e-10, atol=1e-14)
    # P[0, 2] = 1 / (2 b ki) exactly, whatever kd and kp: the source of the third entry of Q_k1.
    assert P_exact[0, 2] == 1 / (2 * sp.Rational("13.90") * 100)


def test_P_agrees_with_python_control_lyap(printed):
    # control.lyap(A, Q) solves A X + X A' + Q = 0; Eqn (13) is A_L' P + P A_L + Q_L = 0.
    P_ctrl = control.lyap(printed.A_L.T, printed.Q_L)
    np.testing.assert_allclose(printed.P, P_ctrl, rtol=1e-10, atol=1e-14)


def test_P_is_symmetric_positive_definite(printed):
    np.testing.assert_array_equal(printed.P, printed.P.T)
    assert np.linalg.eigvalsh(printed.P).min() > 0
    residual = printed.A_L.T @ printed.P + printed.P @ printed.A_L + printed.Q_L
    assert np.abs(residual).max() < 1e-10


# ------------------------------------------------------------------ Q_k1, Eqn (34)
@pytest.mark.parametrize("which", ["printed", "exact"])
def test_Q_k1_matches_eqn_34(which, request):
    d = request.getfixturevalue(which)
    Q = d.Q_k[0]
    P34 = np.array(paper.Q_K1.value)
    assert np.linalg.norm(Q, 2) == pytest.approx(1.0, abs=1e-12)
    # (2, 2) agrees to the 4 figures printed.
    assert Q[1, 1] == pytest.approx(P34[1, 1], abs=5e-5)
    # (1, 2): the Lyapunov solution gives 0.15805, which would print as 0.1580 or 0.1581; the
    # paper prints 0.1582, 0.1 % more. No parameter within Table 1's uncertainty moves it that far
    # (a0 over 2.21..2.51 moves it by 3e-5), so this is compared at 2e-4 and stated, not hidden.
    assert Q[0, 1] == pytest.approx(0.15805, abs=5e-5)
    assert Q[0, 1] == pytest.approx(P34[0, 1], abs=2e-4)
    for i, j in [(0, 0), (0, 2), (2, 0), (2, 2)]:
        assert Q[i, j] == pytest.approx(0.0, abs=1e-15)


def test_Q_k1_12_entry_is_insensitive_to_table1_uncertainty():
    """0.1582 vs our 0.15805: the model's uncertain parameters cannot explain the 4th digit."""
    A0 = srv02b.TABLE1.a0
    for a0 in (A0.value - A0.uncertainty, A0.value + A0.uncertainty):
        A, B, C = srv02b.state_matrices(a0=a0, b=a0 * srv02b.B0)
        d = NPIDDesign(A, B, C, srv02b.K0_PRINTED, [srv02b.K1])
        assert abs(d.Q_k[0][0, 1] - 0.15805) < 5e-5


def test_Q_k1_third_entry_disagrees_with_print_and_why(printed):
    """The paper prints 0.004201; the Lyapunov solution gives 0.004308 (2.5 % more).

    Q_k1[1, 2] = K1[1] b P[0, 2] / ||Q_k1|| with P[0, 2] = 1 / (2 b ki) exactly, so it does not
    depend on kd or kp: no rounding of K0 explains the print. The printed value is the correct
    one multiplied by the (2, 2) entry 0.9750, as if that entry had been normalised twice.
    """
    Q = printed.Q_k[0]
    printed34 = paper.Q_K1.value[1][2]
    assert Q[1, 2] == pytest.approx(0.004308, abs=5e-7)
    assert Q[1, 2] != pytest.approx(printed34, abs=5e-6)
    assert Q[1, 2] * Q[1, 1] == pytest.approx(printed34, abs=2e-6)
    raw_norm = np.linalg.norm(printed.Q_k_raw[0], 2)
    assert Q[1, 2] == pytest.approx(srv02b.K1[1] / (2 * srv02b.K0_PRINTED[2]) / raw_norm, rel=1e-12)


def test_Q_k_raw_is_eqn_16(printed):
    K1 = printed.K_high[0]
    expected = K1.T @ printed.B.T @ printed.P + printed.P @ printed.B @ K1
    np.testing.assert_allclose(printed.Q_k_raw[0], expected, rtol=1e-14)
    np.testing.assert_allclose(printed.Q_k[0] * np.linalg.norm(expected, 2), expected, rtol=1e-12)


# ------------------------------------------------------------------ CPB and Figure 8
@pytest.mark.parametrize("which", ["printed", "exact"])
def test_cpb_matches_section_6_2(which, request):
    d = request.getfixturevalue(which)
    assert d.cpb == pytest.approx(paper.CPB.value, abs=5e-5)
    assert d.friction_compensation


@pytest.mark.parametrize("which", ["printed", "exact"])
def test_time_to_arrive_line_is_0_324_s(which, request):
    d = request.getfixturevalue(which)
    tta = d.time_to_arrive()
    assert len(tta) == 1
    assert tta[0] == pytest.approx(paper.TIME_TO_ARRIVE_S.value, abs=5e-4)
    # On that line, x' Q_k1 x = 0; just slower is in the sector, just faster is not.
    e = 0.1
    on = np.array([-e / tta[0], e, 0.0])
    assert printed_value(d, on) == pytest.approx(0.0, abs=1e-12)
    assert printed_value(d, np.array([-e / (1.2 * tta[0]), e, 0.0])) > 0
    assert printed_value(d, np.array([-e / (0.8 * tta[0]), e, 0.0])) < 0


def printed_value(d, x):
    return float(d.sector_value(x))


def test_sector_contains_error_growing_quadrants_and_the_rest_axis(printed):
    # Quadrants I and III (error growing) and edot = 0, e != 0 (stiction, Section 6.2).
    for x in ([1.0, 1.0, 0.0], [-1.0, -1.0, 0.0], [0.0, 0.3, 0.0], [0.0, -0.3, 0.0]):
        assert printed.in_sector(np.array(x))
    assert not printed.in_sector(np.array([-10.0, 0.1, 0.0]))  # arriving in 10 ms


# ------------------------------------------------------------------ switch, Eqn (35), Eqn (6)
def test_switch_rule_keeps_vdot_below_low_gain_bound(printed):
    rng = np.random.default_rng(1)
    for x in rng.normal(size=(200, 3)):
        for k in (0.0, 1.0, 5.0, 50.0):
            vdot = printed.lyapunov_derivative(x, [k])
            assert vdot <= -x @ printed.Q_L @ x + 1e-9 * (1 + abs(vdot))


def test_gain_is_eqn_6(printed):
    x_in = np.array([0.0, 0.2, 0.0])
    x_out = np.array([-10.0, 0.1, 0.0])
    np.testing.assert_allclose(printed.gain(x_in, [5.0]), srv02b.K0_PRINTED + 5.0 * srv02b.K1)
    np.testing.assert_allclose(printed.gain(x_out, [5.0]), srv02b.K0_PRINTED)


def test_high_gain_coefficient_eqn_35():
    q1 = np.array([-1.0, 0.0, 0.006, 1e6])
    k1 = high_gain_coefficient(q1, m1=5.0, q0=0.006)
    np.testing.assert_allclose(k1, [0.0, 0.0, 2.5, 5.0], rtol=1e-6)
    assert np.all(high_gain_coefficient(np.linspace(-1, 1, 101), 0.0, 0.006) == 0)


def test_q1_of_eqn_35(printed):
    x = np.array([0.1, -0.2, 0.05])
    expected = x @ printed.Q_k[0] @ x / np.linalg.norm(x)
    assert float(printed.q1(x)) == pytest.approx(expected)
    assert float(printed.q1(np.zeros(3))) == 0.0


# ------------------------------------------------------------------ Eqn (27)
def test_bibo_bound_eqn_27(printed):
    lam_P = np.linalg.eigvalsh(printed.P).max()
    assert printed.bibo_bound(0.5) == pytest.approx(2 * lam_P * 0.5)
    assert printed.ultimate_bound(0.5) > printed.bibo_bound(0.5)
    # Outside the ball, the tracking derivative (25) is negative for any xi with ||xi|| <= xi_bar.
    rng = np.random.default_rng(2)
    xbar = printed.bibo_bound(0.5)
    for _ in range(200):
        x = rng.normal(size=3)
        x *= 1.001 * xbar / np.linalg.norm(x)
        xi = rng.normal(size=3)
        xi *= 0.5 / np.linalg.norm(xi)
        vdot = printed.lyapunov_derivative(x, [3.0]) + 2 * xi @ printed.P @ x
        assert vdot < 0


# ------------------------------------------------------------------ other plants
def test_second_order_plant_with_two_high_gain_terms():
    # A lightly damped mass-spring, x = [v, p]; K0 adds damping, K1 stiffness, K2 damping.
    A = [[-0.2, -4.0], [1.0, 0.0]]
    d = NPIDDesign(A, [1.0, 0.0], [0.0, 1.0], [1.0, 2.0], [[0.0, 3.0], [2.0, 0.0]], Q_L=np.diag([1.0, 2.0]))
    assert len(d.Q_k) == 2
    for q in d.Q_k:
        assert np.linalg.norm(q, 2) == pytest.approx(1.0)
    np.testing.assert_allclose(d.A_L.T @ d.P + d.P @ d.A_L, -np.diag([1.0, 2.0]), atol=1e-12)
    rng = np.random.default_rng(3)
    for x in rng.normal(size=(100, 2)):
        assert d.lyapunov_derivative(x, [4.0, 7.0]) <= -x @ d.Q_L @ x + 1e-9


def test_from_statespace_matches_matrices():
    sys = srv02b.state_space()
    d = NPIDDesign.from_statespace(sys, srv02b.K0_PRINTED, [srv02b.K1])
    np.testing.assert_allclose(d.P, paper_design().P)


def test_time_to_arrive_general_quadratic():
    # A form with q_vv != 0 has two candidate lines; those in quadrants II/IV are returned, ascending.
    A = [[-1.0, 0.0], [1.0, 0.0]]
    d = NPIDDesign(A, [1.0, 0.0], [0.0, 1.0], [3.0, 2.0], [[1.0, 1.0]])
    q = d.Q_k[0]
    for t in d.time_to_arrive():
        x = np.array([-1.0 / t, 1.0])
        assert x @ q @ x == pytest.approx(0.0, abs=1e-9)
        assert t > 0
    assert d.time_to_arrive() == sorted(d.time_to_arrive())
