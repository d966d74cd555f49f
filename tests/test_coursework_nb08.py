"""Notebook 08's exercises: each expected answer recomputed another way, right for the solution,
not yet for a plausible mistake, and never printed."""
from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from coursework_helpers import not_yet_without_answer as _not_yet_without_answer
from npid_lib.coursework import check, exercise
from npid_lib.coursework import nb08
from npid_lib.paper import srv02b
from npid_lib.theory.design import NPIDDesign


def _design(q_diag=(1.0, 1.0, 1.0), k1=srv02b.K1) -> NPIDDesign:
    A, B, C = srv02b.state_matrices()
    return NPIDDesign(A, B, C, srv02b.K0_PRINTED, [k1], np.diag(q_diag))


def test_08_1_time_to_arrive_is_p11_over_p12(capsys):
    d = _design(nb08.Q_L_DIAG)
    value = exercise("08.1").expected()
    assert value == pytest.approx(d.P[0, 0] / d.P[0, 1], rel=1e-9)
    assert 0.103 < value < 0.324  # between diag(1, 100, 1) and the identity
    assert check("08.1", d.P[0, 0] / d.P[0, 1])
    _not_yet_without_answer(capsys, "08.1", d.P[0, 1] / d.P[0, 0], value)  # upside down
    _not_yet_without_answer(capsys, "08.1", 0.3242, value)  # the identity's


def test_08_2_rest_axis_follows_the_sign_of_q22(capsys):
    d = _design(k1=nb08.K1_REST)
    q22 = d.Q_k[0][1, 1]
    assert q22 == pytest.approx(2 * nb08.K1_REST[1] * (d.P @ d.B).ravel()[1] / np.linalg.norm(
        d.Q_k_raw[0], 2), rel=1e-9)
    assert exercise("08.2").expected() == ("yes" if q22 > 0 else "no") == "no"
    assert check("08.2", "no")
    _not_yet_without_answer(capsys, "08.2", "yes")


def test_08_3_crossing_of_the_rest_axis(capsys):
    P11, P12, P13, s = sp.symbols("P_11 P_12 P_13 s", real=True)
    e = sp.Symbol("e", real=True)
    solved = sp.solve(P12 * e + P13 * s, e)[0]
    assert sp.simplify(exercise("08.3").expected() - solved) == 0
    d = _design()
    value = float(solved.subs({P12: d.P[0, 1], P13: d.P[0, 2], s: 10.0}))
    assert value == pytest.approx(-0.08837, abs=1e-5)  # the notebook's -0.08837 rad at 10 rad s
    assert check("08.3", -s * P13 / P12)
    _not_yet_without_answer(capsys, "08.3", s * P13 / P12)  # wrong sign
    _not_yet_without_answer(capsys, "08.3", -s * P13 / P11)  # the edot shift, not e


def test_08_4_fraction_is_one_minus_angle_over_pi(capsys):
    d = _design(nb08.Q_L_DIAG)
    u, v = (d.P @ d.B).ravel(), np.asarray(srv02b.K1, dtype=float)
    by_hand = 1 - np.arccos(u @ v / (np.linalg.norm(u) * np.linalg.norm(v))) / np.pi
    value = exercise("08.4").expected()
    assert value == pytest.approx(by_hand, rel=1e-12)
    rng = np.random.default_rng(1)
    g = rng.standard_normal((200_000, 3))
    mc = np.mean(np.einsum("ni,ij,nj->n", g, d.Q_k[0], g) >= 0)
    assert mc == pytest.approx(value, abs=4e-3)  # Monte Carlo agrees
    assert check("08.4", by_hand)
    _not_yet_without_answer(capsys, "08.4", 1 - by_hand, value)  # the complement
