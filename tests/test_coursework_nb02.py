"""Notebook 02's exercises: the expected answers against the phase-rule closed forms and the
simulator; right for the solutions, not yet for plausible mistakes, and no message that holds the
answer."""
from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from coursework_helpers import assert_not_yet_without
from npid_lib.coursework import check, exercise
from npid_lib.coursework import nb02
from npid_lib.theory import phase_rule

k0_s, k1_s = sp.symbols("k_0 k_1", positive=True)  # the notebook's K0_, K1_
m_s, c_s = sp.symbols("m c", positive=True)  # the exercise's m_, c_


def quarter_periods(m, k0, k1):
    """t_h of the exercise: a quarter of the undamped period on each spring [s]."""
    return np.pi / 2 * (np.sqrt(m / k0) + np.sqrt(m / (k0 + k1)))


def test_02_1_is_k0_over_k0_plus_k1_and_what_the_simulator_keeps(capsys):
    expected = exercise("02.1").expected()
    assert expected == pytest.approx(nb02.K0 / (nb02.K0 + nb02.K1_TEN), rel=1e-12)
    assert nb02.measured_ratio(0.0, nb02.K1_TEN) == pytest.approx(expected, rel=1e-4)
    assert check("02.1", float(sp.Rational(1, 11)))
    for wrong in (10 / 11, 11.0, 1 / 10):  # energy lost, the reversed rule, k0/k1
        assert_not_yet_without("02.1", wrong, f"{expected:.4f}", f"{expected:.3g}", capsys=capsys)


def test_02_2_the_two_factor_prediction_is_within_the_tolerance_and_not_exact(capsys):
    expected = exercise("02.2").expected()
    k1, c, m, k0 = nb02.K1_DAMPED, nb02.C_DAMPED, nb02.M, nb02.K0
    prediction = k0 / (k0 + k1) * np.exp(-c * quarter_periods(m, k0, k1) / m)
    sim = phase_rule.simulate_phase_rule(m, c, k0, k1, 0.0, 1.0, 20.0)
    E = sim.crossing_energies
    assert expected == pytest.approx(float(np.mean(E[1:] / E[:-1])), rel=1e-6)  # ratio is constant
    assert 1e-3 < abs(prediction / expected - 1) < 1e-2  # close, but (02.5) not exact
    assert check("02.2", prediction)
    undamped_only = k0 / (k0 + k1)
    soft_half_cycle = k0 / (k0 + k1) * np.exp(-c * np.pi * np.sqrt(m / k0) / m)
    for wrong in (undamped_only, soft_half_cycle):
        assert_not_yet_without("02.2", wrong, f"{expected:.4f}", f"{expected:.3g}", capsys=capsys)


def test_02_3_balances_the_product_and_accepts_equivalent_forms(capsys):
    expected = exercise("02.3").expected()
    t_h = sp.pi / 2 * (sp.sqrt(m_s / k0_s) + sp.sqrt(m_s / (k0_s + k1_s)))
    product = (k0_s + k1_s) / k0_s * sp.exp(-expected * t_h / m_s)
    assert sp.simplify(product - 1) == 0
    value = float(expected.subs({m_s: 1, k0_s: 1, k1_s: 1}))
    assert value == pytest.approx(np.log(2) / quarter_periods(1.0, 1.0, 1.0), rel=1e-12)
    assert check("02.3", m_s * sp.log((k0_s + k1_s) / k0_s) / t_h)
    assert check("02.3", 2 * sp.sqrt(m_s) * (sp.log(k0_s + k1_s) - sp.log(k0_s))
                 / (sp.pi * (1 / sp.sqrt(k0_s) + 1 / sp.sqrt(k0_s + k1_s))))
    one_spring = m_s * sp.log((k0_s + k1_s) / k0_s) / (sp.pi * sp.sqrt(m_s / k0_s))
    for wrong in (expected / 2, one_spring, -expected):
        assert_not_yet_without("02.3", wrong, str(expected), capsys=capsys)


def test_02_4_decays_at_six_times_the_damping_and_grows_at_section_2s(capsys):
    assert exercise("02.4").expected() == "decays"
    sim = phase_rule.simulate_phase_rule(nb02.M, nb02.C_REVERSED, nb02.K0, nb02.K1, 0.0, 1.0, 30.0,
                                         reversed_rule=True)
    assert sim.crossing_energies[-1] < 0.5 * sim.crossing_energies[0]
    assert nb02.measured_ratio(0.05, nb02.K1, reversed_rule=True) > 1  # section 2 grows
    c_star = float(exercise("02.3").expected().subs({m_s: 1, k0_s: 1, k1_s: 1}))
    assert c_star < nb02.C_REVERSED  # the prediction 02.3 points to
    assert check("02.4", "decays")
    assert_not_yet_without("02.4", "grows", "decays", capsys=capsys)
