"""Notebook 04's exercises: the expected answers against xi of the numerical reference, Eqn (27),
the scalar error dynamics and the simulator; right for the solutions, not yet for plausible
mistakes, and no message that holds the answer."""
from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from coursework_helpers import assert_not_yet_without
from npid_lib.coursework import check, exercise
from npid_lib.coursework import nb04
from npid_lib.paper import srv02b
from npid_lib.symbolic import servo as symbolic_servo
from npid_lib.theory import regulator
from npid_lib.theory.design import paper_design
from npid_lib.theory.references import Sinusoid

a, b, k, p, xt, xi = sp.symbols("a b k p xtilde xi", real=True)  # as the exercise declares them


def test_04_1_is_the_peak_of_xi_of_the_numerical_reference(capsys):
    expected = exercise("04.1").expected()
    t = np.linspace(0.0, 2 * np.pi / nb04.OMEGA_EX, 20001)
    peak = np.linalg.norm(Sinusoid(nb04.Y_EX, nb04.OMEGA_EX).xi(t, paper_design().A), axis=1).max()
    assert expected == pytest.approx(peak, rel=1e-6)
    assert check("04.1", peak)
    Y, w, a0 = nb04.Y_EX, nb04.OMEGA_EX, srv02b.A0
    for wrong in (Y * w**2, Y * w * a0, w * np.hypot(w, a0)):  # no a0, no omega^2, no Y
        assert_not_yet_without("04.1", wrong, f"{expected:.2f}", f"{expected:.3g}", capsys=capsys)


def test_04_2_is_eqn_27_for_that_xi_bar(capsys):
    expected = exercise("04.2").expected()
    d = paper_design()
    lam_P, lam_Q = np.linalg.eigvalsh(d.P), np.linalg.eigvalsh(d.Q_L)
    xi_bar = nb04.Y_EX * nb04.OMEGA_EX * np.hypot(nb04.OMEGA_EX, srv02b.A0)
    assert expected == pytest.approx(2 * lam_P.max() / lam_Q.min() * xi_bar, rel=1e-12)
    assert expected == pytest.approx(symbolic_servo.sinusoid_bounds(d, nb04.Y_EX, nb04.OMEGA_EX)[1])
    assert check("04.2", 2 * lam_P.max() / lam_Q.min() * xi_bar)
    for wrong in (lam_P.max() / lam_Q.min() * xi_bar, 2 * lam_P.min() / lam_Q.min() * xi_bar,
                  d.ultimate_bound(xi_bar)):
        assert_not_yet_without("04.2", wrong, f"{expected:.1f}", f"{expected:,.0f}", capsys=capsys)


def test_04_3_is_2_p_xtilde_times_the_error_dynamics(capsys):
    expected = exercise("04.3").expected()
    assert sp.expand(expected - 2 * p * xt * ((a - b * k) * xt + xi)) == 0
    assert check("04.3", -(-2 * p * (a - b * k)) * xt**2 + 2 * xi * p * xt)  # Eqn (25)'s two terms
    for wrong in (p * xt * ((a - b * k) * xt + xi), 2 * p * xt * ((a + b * k) * xt + xi),
                  2 * p * xt * (a - b * k) * xt):  # no factor 2, the sign of b k, no xi
        assert_not_yet_without("04.3", wrong, str(expected), capsys=capsys)


def test_04_4_the_radius_does_not_change_with_ten_times_q_l(capsys):
    assert exercise("04.4").expected() == "unchanged"
    scaled = paper_design(Q_L=nb04.Q_L_SCALE * np.eye(3))
    assert np.allclose(scaled.P, nb04.Q_L_SCALE * paper_design().P, rtol=1e-10)  # linear in Q_L
    assert check("04.4", "unchanged")
    for wrong in ("grows", "shrinks"):
        assert_not_yet_without("04.4", wrong, "unchanged", capsys=capsys)


def test_04_5_the_reversed_rule_leaves_the_ball_where_the_rule_stays(capsys):
    assert exercise("04.5").expected() == "leaves"
    d = paper_design()
    ref = Sinusoid(nb04.Y_RUN, nb04.OMEGA_RUN)
    radius = d.bibo_bound(symbolic_servo.sinusoid_xi_bar(nb04.Y_RUN, nb04.OMEGA_RUN, srv02b.A0))
    kept = regulator.simulate(d, ref(0.0), nb04.T_RUN, m1=nb04.M1_REVERSED, reference=ref,
                              n_points=nb04.N_RUN)
    assert np.linalg.norm(kept.error, axis=1).max() < 1e-3 * radius  # with the rule: far inside
    assert check("04.5", "leaves")
    assert_not_yet_without("04.5", "stays", "leaves", capsys=capsys)
