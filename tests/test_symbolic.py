"""Exact derivations (Theorems 1-2, Eqns 27-31) and the servo closed forms against the numeric design."""
from fractions import Fraction

import numpy as np
import pytest
import sympy as sp

from npid_lib.theory.design import paper_design
from npid_lib.paper import srv02b
from npid_lib.symbolic import algebra as symbolic
from npid_lib.symbolic import servo as ss
from npid_lib.symbolic import theorems as st
from npid_lib.theory.design import NPIDDesign


# ---------------------------------------------------------------- Theorem 1
@pytest.mark.parametrize("n_high", [1, 2])
def test_theorem1_general_n(n_high):
    T = st.theorem1_general(n_high)
    assert T.identity.holds
    assert isinstance(sp.expand(T.Vdot - T.Vdot_expected), sp.ZeroMatrix)


@pytest.mark.parametrize("n", [2, 3])
def test_theorem1_explicit(n):
    T = st.theorem1_explicit(n)
    assert T.identity.holds
    assert T.P == T.P.T


def test_theorem1_check_is_not_vacuous():
    """Dropping the high-gain term from Eqn (15) must make the identity fail."""
    T = st.theorem1_explicit(2)
    wrong = -T.x.T * T.Q_L * T.x
    assert not symbolic.is_identity(T.Vdot, wrong)
    assert not st.Identity("wrong", T.Vdot, wrong).holds


def test_switch_rule_sign():
    term, q, k = st.switch_rule_contribution()
    assert term.is_nonpositive is True
    rev, q, k = st.switch_rule_contribution(reversed_rule=True)
    assert rev.is_nonnegative is True
    assert rev.subs({q: -2, k: 3}) == 6  # the reversed rule adds +k|q| to Vdot


# ---------------------------------------------------------------- Theorem 2
def test_theorem2_general_n():
    T = st.theorem2_general()
    assert T.error_dynamics.holds
    assert T.identity.holds
    # the two cross terms are a 1x1 matrix and its transpose once P' = P
    cross = (T.xi.T * T.P * T.x_tilde).T
    assert cross.subs(T.P.T, T.P) == T.x_tilde.T * T.P * T.xi


@pytest.mark.parametrize("n", [2, 3])
def test_theorem2_explicit(n):
    T = st.theorem2_explicit(n)
    assert T.error_dynamics.holds
    assert T.identity.holds
    assert not symbolic.is_identity(T.Vdot, -T.x_tilde.T * T.Q * T.x_tilde)


def test_eqn27_bound():
    b = st.eqn27_bound()
    assert len(b.roots) == 1
    assert symbolic.is_identity(b.x_bar, b.x_bar_expected)
    # just outside the radius the upper bound on Vdot is negative
    vals = {b.lam_min_Q: 1, b.lam_max_P: 3, b.xi_bar: 2}
    r_out = b.x_bar.subs(vals) * sp.Rational(101, 100)
    assert b.Vdot_upper.subs(vals).subs(b.r, r_out) < 0


# ---------------------------------------------------------------- Section 4
@pytest.mark.parametrize("m", [1, 2, 3])
def test_integral_augmentation_controller_states_cancel(m):
    a = st.integral_augmentation(m)
    assert a.A_a.shape == (m + 1, m + 1) and a.B_a.shape == (m + 1, 1) and a.C_a.shape == (1, m + 1)
    # in general xi depends on x_cd through A_pc, and carries B_c u_d
    assert a.xi.jacobian(a.x_cd)[:m, :] == -a.A_pc
    assert a.xi[m] == sp.expand((a.B_c * a.u_d)[0])
    # integral control: A_pc = 0, A_cp = C, A_cc = 0, B_c = 0 -> no x_cd in xi, last entry 0
    assert a.xi_integral.jacobian(a.x_cd) == sp.zeros(m + 1, 1)
    assert a.xi_integral[m] == 0
    assert symbolic.is_identity(a.xi_integral[:m, :], a.xdot_pd - a.A_p * a.x_pd)


# ---------------------------------------------------------------- Proposition 3
@pytest.mark.parametrize("n", [2, 3])
def test_proposition3_decomposition(n):
    p = st.proposition3(n)
    assert p.split.holds
    assert p.first_term.holds
    assert p.first_term_cpb.holds
    assert symbolic.is_zero(p.C * p.x_perp)  # x_perp lies in the (n-1) directions with C x = 0


# ---------------------------------------------------------------- exact Lyapunov solve
def test_lyapunov_exact_matches_scipy_on_servo():
    d = paper_design()
    P = symbolic.lyapunov_exact(d.A_L, np.eye(3))
    A_L = symbolic.to_rational(d.A_L)
    assert A_L.T * P + P * A_L + sp.eye(3) == sp.zeros(3, 3)  # exact residual
    np.testing.assert_allclose(symbolic.to_numpy(P), d.P, rtol=1e-9)


@pytest.mark.parametrize("seed", range(5))
def test_lyapunov_exact_other_plants(seed):
    rng = np.random.default_rng(seed)
    n = 2 + seed % 3
    A = np.round(rng.normal(size=(n, n)), 2) - (n + 1) * np.eye(n)
    B = np.round(rng.normal(size=(n, 1)), 2)
    d = NPIDDesign(A, B, np.eye(1, n), np.zeros(n), [np.ones(n)])
    P = symbolic.lyapunov_exact(d.A_L, np.eye(n))
    np.testing.assert_allclose(symbolic.to_numpy(P), d.P, rtol=1e-8, atol=1e-12)
    assert all(m > 0 for m in symbolic.leading_minors(P))


def test_lyapunov_exact_rejects_unsolvable():
    with pytest.raises(ValueError, match="A_L"):
        symbolic.lyapunov_exact(sp.Matrix([[0, 1], [0, 0]]), sp.eye(2))
    with pytest.raises(ValueError, match="Q_L"):
        symbolic.lyapunov_exact(-sp.eye(2), sp.Matrix([[1, 2], [0, 1]]))


def test_to_rational_is_the_printed_decimal():
    assert symbolic.to_rational(2.778) == sp.Rational(1389, 500)
    assert symbolic.to_rational(Fraction(25, 9)) == sp.Rational(25, 9)
    with pytest.raises(ValueError, match="values"):
        symbolic.to_rational(float("nan"))


def test_det_berkowitz():
    x = sp.Symbol("x")
    M = sp.Matrix([[1 / (x + 1), 2], [3, x / (x + 2)]])
    assert symbolic.is_identity(symbolic.det_berkowitz(M), M.det())


# ---------------------------------------------------------------- servo closed forms
def test_servo_P_entries():
    P = ss.servo_P()
    assert P[0, 2] == 1 / (2 * ss.b * ss.ki)  # independent of kd, kp
    # every other entry has the Routh factor (a0 + b kd) kp - ki of the closed loop as denominator
    routh = sp.Poly(ss.routh_factor(), ss.a0, ss.b, ss.kd, ss.kp, ss.ki)
    for i, j in [(0, 0), (0, 1), (1, 1), (1, 2), (2, 2)]:
        den = sp.Poly(sp.denom(sp.together(P[i, j])), ss.a0, ss.b, ss.kd, ss.kp, ss.ki)
        assert den.rem(routh).is_zero


def test_servo_closed_form_cpb_formula():
    a, b, kd, kp, ki = ss.a0, ss.b, ss.kd, ss.kp, ss.ki
    g = a + b * kd
    expected = (g**2 + b * ki * g + b**2 * ki**2) / (2 * b * ki * (g * kp - ki))
    assert symbolic.is_identity(ss.cpb_expr(), expected)


def test_servo_paper_numbers():
    # printed K0 and printed B = 13.90
    assert ss.cpb(srv02b.A0, srv02b.B_PRINTED, *srv02b.K0_PRINTED) == pytest.approx(0.56578, abs=1e-5)
    assert ss.time_to_arrive(srv02b.A0, srv02b.B_PRINTED, *srv02b.K0_PRINTED) == pytest.approx(0.32420, abs=1e-5)
    # exact K0 (25/9, 100/3, 100)
    assert ss.cpb(srv02b.A0, srv02b.B_PRINTED, *srv02b.K0_EXACT) == pytest.approx(0.56576, abs=1e-5)
    assert ss.time_to_arrive(srv02b.A0, srv02b.B_PRINTED, *srv02b.K0_EXACT) == pytest.approx(0.32424, abs=1e-5)
    # the paper prints CPB = 0.5658 and 0.324 s; b = a0 b0 = 13.9004 instead of 13.90 changes neither
    assert ss.cpb(srv02b.A0, srv02b.A0 * srv02b.B0, *srv02b.K0_PRINTED) == pytest.approx(0.5658, abs=5e-5)
    assert float(ss.cpb_expr(in_b0=True).subs(
        {ss.a0: srv02b.A0, ss.b0: srv02b.B0, ss.kd: 2.778, ss.kp: 33.33, ss.ki: 100})) == pytest.approx(0.5658, abs=5e-5)
    assert ss.pid_from_double_zero(6.0, 100.0) == pytest.approx(tuple(srv02b.K0_EXACT))


def test_time_to_arrive_is_ratio_of_Qk1_entries():
    Q = ss.q_k1_expr()
    assert Q[0, 0] == 0 and Q[2, 2] == 0
    assert symbolic.is_identity(2 * Q[0, 1] / Q[1, 1], ss.time_to_arrive_expr())


@pytest.mark.parametrize(
    "a0,b,gains",
    [
        (2.36, 13.90, (2.778, 33.33, 100.0)),
        (1.0, 5.0, (0.5, 4.0, 2.0)),
        (10.0, 50.0, (0.1, 3.0, 20.0)),
        (2.36, 13.90, (1.0, 12.0, 36.0)),  # double zero at -6 with ki = 36
        (0.3, 2.0, (4.0, 1.0, 0.5)),
    ],
)
def test_closed_forms_agree_with_numeric_design(a0, b, gains):
    A, B, C = srv02b.state_matrices(a0, b)
    d = NPIDDesign(A, B, C, gains, [C])
    assert ss.cpb(a0, b, *gains) == pytest.approx(d.cpb, rel=1e-9)
    assert [ss.time_to_arrive(a0, b, *gains)] == pytest.approx(d.time_to_arrive(), rel=1e-9)
    P = symbolic.to_numpy(ss.servo_P(), {ss.a0: a0, ss.b: b, ss.kd: gains[0], ss.kp: gains[1], ss.ki: gains[2]})
    np.testing.assert_allclose(P, d.P, rtol=1e-8)
    poly = sp.Poly(ss.characteristic_polynomial(sp.Symbol("s")).subs(
        {ss.a0: a0, ss.b: b, ss.kd: gains[0], ss.kp: gains[1], ss.ki: gains[2]}), sp.Symbol("s"))
    roots = np.sort_complex(np.roots([float(c) for c in poly.all_coeffs()]))
    np.testing.assert_allclose(roots, np.sort_complex(d.closed_loop_poles), rtol=1e-8)


def test_cpb_positive_wherever_the_pid_loop_is_stable():
    rng = np.random.default_rng(3)
    for _ in range(200):
        a0, b, kd, kp = np.exp(rng.uniform(-2, 3, size=4))
        ki = rng.uniform(0.01, 0.99) * (a0 + b * kd) * kp
        assert ss.cpb(a0, b, kd, kp, ki) > 0


def test_servo_bad_input():
    with pytest.raises(ValueError, match="ki"):
        ss.cpb(1.0, 1.0, 1.0, 1.0, 5.0)  # Routh violated: (1 + 1) 1 < 5
    with pytest.raises(ValueError, match="kd"):
        ss.time_to_arrive(1.0, 1.0, -1.0, 1.0, 0.1)
    with pytest.raises(ValueError, match="zero"):
        ss.pid_from_double_zero(0.0, 1.0)
    with pytest.raises(ValueError, match="omega"):
        ss.sinusoid_xi_bar(0.2, -1.0, 2.36)


def test_sinusoid_xi():
    r = ss.sinusoid_reference()
    assert r.xi[1] == 0 and r.xi[2] == 0  # int y_d cancels (footnote 1)
    assert symbolic.is_identity(r.xi_bar, r.amplitude * r.omega * sp.sqrt(r.omega**2 + ss.a0**2))
    # the numeric peak over a fine grid matches
    vals = {r.amplitude: 0.2, r.omega: 5.0, ss.a0: srv02b.A0}
    f = sp.lambdify(r.t, r.xi[0].subs(vals), "numpy")
    t = np.linspace(0, 2 * np.pi / 5.0, 20001)
    assert np.abs(f(t)).max() == pytest.approx(ss.sinusoid_xi_bar(0.2, 5.0, srv02b.A0), rel=1e-6)


def test_exact_sinusoid_is_the_numerical_reference():
    """The sympy x_d, xdot_d and xi are what theory.references.Sinusoid returns for numbers."""
    r = ss.sinusoid_reference()
    ref = r.numeric(0.2, 5.0)
    vals = {r.amplitude: 0.2, r.omega: 5.0, ss.a0: srv02b.A0}
    t = np.linspace(0.0, 3.0, 301)
    x_d, xdot_d = ref.desired(t)
    A, _, _ = srv02b.state_matrices()
    for exact, numeric in [(r.x_d, x_d), (r.xdot_d, xdot_d), (r.xi, ref.xi(t, A))]:
        for i in range(3):
            f = sp.lambdify(r.t, exact[i].subs(vals), "numpy")
            assert np.broadcast_to(f(t), t.shape) == pytest.approx(numeric[:, i], abs=1e-12)


def test_symbol_helpers_validate():
    with pytest.raises(ValueError, match="rows"):
        symbolic.matrix("a", 0, 2)
    with pytest.raises(ValueError, match="n"):
        symbolic.symmetric_matrix("p", 1.5)
    with pytest.raises(ValueError, match="subs"):
        symbolic.to_numpy(sp.Matrix([[sp.Symbol("z")]]))


def test_sinusoid_bounds_for_the_paper_design():
    d = paper_design()
    xi_bar, x_bar, ultimate = ss.sinusoid_bounds(d, 0.2, 1.0)
    assert xi_bar == pytest.approx(0.2 * np.hypot(1.0, srv02b.A0), rel=1e-12)
    lam_P = np.linalg.eigvalsh(d.P)
    assert x_bar == pytest.approx(2 * lam_P.max() * xi_bar, rel=1e-12)  # lambda_min(Q_L = I) = 1
    assert ultimate == pytest.approx(x_bar * np.sqrt(lam_P.max() / lam_P.min()), rel=1e-12)
    with pytest.raises(ValueError, match="design"):
        ss.sinusoid_bounds(NPIDDesign(-np.eye(2), [1, 0], [0, 1], [0, 0], [[0, 1]]), 0.2, 1.0)
