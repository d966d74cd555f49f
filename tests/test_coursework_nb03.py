"""Notebook 03's exercises: the expected answers against Eqns (10) and (14)-(16), the frozen loop's
characteristic polynomial and the simulator; right for the solutions, not yet for plausible
mistakes, and no message that holds the answer."""
from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from coursework_helpers import assert_not_yet_without
from npid_lib.coursework import check, exercise
from npid_lib.coursework import nb03
from npid_lib.paper import srv02b
from npid_lib.symbolic import algebra as symbolic
from npid_lib.theory import regulator
from npid_lib.theory.design import paper_design


def test_03_1_is_2_x_P_A_hat_x_with_the_high_gain_on(capsys):
    expected = exercise("03.1").expected()
    d = paper_design()
    x = np.array(nb03.X_VDOT)
    assert x @ d.Q_k_raw[0] @ x > 0  # the state is in the sector, so s = 1
    K = d.K0[0] + nb03.K1_VDOT * d.K_high[0][0]
    A_hat = d.A - d.B @ K[None, :]
    assert expected == pytest.approx(2 * x @ d.P @ A_hat @ x, rel=1e-10)  # Eqn (10)
    solution = -x @ (d.Q_L + nb03.K1_VDOT * d.Q_k_raw[0]) @ x  # Eqns (14)-(15)
    assert check("03.1", solution)
    low_gain_only = -x @ d.Q_L @ x
    scaled_Q_k = -x @ (d.Q_L + nb03.K1_VDOT * d.Q_k[0]) @ x
    for wrong in (low_gain_only, scaled_Q_k, -solution):
        assert_not_yet_without("03.1", wrong, f"{expected:.2f}", f"{expected:.3g}", capsys=capsys)


def test_03_2_is_twice_the_product_of_the_two_linear_forms(capsys):
    expected = exercise("03.2").expected()
    B2, K1_2 = symbolic.matrix("b", 2, 1, real=True), symbolic.matrix("kappa1", 1, 2, real=True)
    P2, x2 = symbolic.symmetric_matrix("p", 2, real=True), symbolic.matrix("x", 2, 1, real=True)
    Q_k1 = K1_2.T * B2.T * P2 + P2 * B2 * K1_2  # the notebook's section 3
    product = 2 * (K1_2 * x2)[0, 0] * (B2.T * P2 * x2)[0, 0]
    assert sp.expand(expected - (x2.T * Q_k1 * x2)[0, 0]) == 0
    assert check("03.2", product)
    assert check("03.2", (x2.T * Q_k1 * x2)[0, 0])
    for wrong in (product / 2, (K1_2 * x2)[0, 0] * (x2.T * P2 * x2)[0, 0]):
        assert_not_yet_without("03.2", wrong, str(expected), capsys=capsys)


def test_03_3_v_never_rises_with_the_heavier_position_weight(capsys):
    assert exercise("03.3").expected() == "never rises"
    heavy = nb03.heavy_position_weight_design()
    assert not np.allclose(heavy.P, paper_design().P)  # a different V and sector
    sim = regulator.simulate(heavy, np.array(nb03.X0_RUN), nb03.T_RUN, m1=nb03.M1_RUN)
    assert sim.switches > 0 and np.max(np.diff(sim.V)) <= 0.0
    reversed_run = regulator.simulate(heavy, np.array(nb03.X0_RUN), nb03.T_RUN, m1=nb03.M1_RUN,
                                      rule="reversed")
    assert np.max(np.diff(reversed_run.V)) > nb03.RISE_TOL * reversed_run.V[0]  # the test can fail
    assert check("03.3", "never rises")
    assert_not_yet_without("03.3", "rises", "never rises", capsys=capsys)


def test_03_4_is_twice_the_slow_pole_near_minus_ki_over_kp(capsys):
    expected = exercise("03.4").expected()
    K = srv02b.K0_PRINTED + nb03.K1_SLOW * srv02b.K1
    A, B, _ = srv02b.state_matrices()
    roots = np.roots(np.poly(A - B @ K[None, :]))
    assert expected == pytest.approx(2 * roots.real.max(), rel=1e-9)
    assert expected == pytest.approx(-2 * K[2] / K[1], rel=1e-2)  # the hint's -ki/kp
    assert check("03.4", expected * (1 + 5e-3))  # a fitted rate within 1 %
    for wrong in (expected / 2, -expected, 2 * (-0.504)):  # no factor 2, sign, the k1 = 5 rate
        assert_not_yet_without("03.4", wrong, f"{expected:.3f}", f"{expected:.3g}", capsys=capsys)
