"""Notebook 06's exercises: each expected answer against an independent computation, right for the
solution, not yet for a plausible wrong answer, and never the answer in the message."""
from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg
import sympy as sp

from npid_lib.coursework import check, exercise
from npid_lib.coursework import nb06
from npid_lib.paper import srv02b
from npid_lib.symbolic import servo as symbolic_servo
from npid_lib.theory.design import paper_design


def test_06_1_cpb_matches_the_closed_form(capsys):
    K0 = symbolic_servo.pid_from_double_zero(nb06.ZERO_NEW, nb06.KI)
    closed = symbolic_servo.cpb(srv02b.A0, srv02b.B_PRINTED, *K0)
    expected = exercise("06.1").expected()
    assert expected == pytest.approx(closed, rel=1e-9)
    assert expected > paper_design().cpb  # a faster zero raises CPB (section 4)
    assert check("06.1", closed)
    assert not check("06.1", 2 * closed) and not check("06.1", paper_design().cpb)
    out = capsys.readouterr().out
    assert out.count("not yet") == 2
    for fmt in ("{:.4f}", "{:.3g}", "{:.5f}"):
        assert fmt.format(expected) not in out


def test_06_2_rest_boundary_is_two_ki_cpb(capsys):
    expected = exercise("06.2").expected()
    assert sp.simplify(expected + 2 * symbolic_servo.ki * symbolic_servo.cpb_expr()) == 0
    value = expected.subs({symbolic_servo.a0: srv02b.A0, symbolic_servo.b: srv02b.B_PRINTED,
                           symbolic_servo.kd: 2.778, symbolic_servo.kp: 33.33, symbolic_servo.ki: 100})
    assert float(value) == pytest.approx(-113.2, abs=0.05)  # section 5's printed boundary
    assert check("06.2", -2 * symbolic_servo.ki * symbolic_servo.cpb_expr())
    assert not check("06.2", 2 * symbolic_servo.ki * symbolic_servo.cpb_expr())  # sign
    assert not check("06.2", -symbolic_servo.ki * symbolic_servo.cpb_expr())  # factor 2
    out = capsys.readouterr().out
    assert out.count("not yet") == 2 and "113" not in out


def test_06_3_the_plant_with_a_right_half_plane_zero_fails(capsys):
    A, B, C, K0 = (np.array(nb06.PLANT[k], dtype=float) for k in ("A", "B", "C", "K0"))
    A_L = A - np.outer(B, K0)
    P = scipy.linalg.solve_continuous_lyapunov(A_L.T, -np.eye(2))  # A_L' P + P A_L = -I
    assert C @ P @ B < 0
    assert exercise("06.3").expected() == "fails"
    assert check("06.3", "fails") and not check("06.3", "passes")
    out = capsys.readouterr().out.splitlines()[-1]
    assert "not yet" in out and "fails" not in out and "passes" not in out


def test_06_4_dead_band_with_the_smaller_q0(capsys):
    expected = exercise("06.4").expected()
    # independently: at rest q1 = (Q_k1)_22 |e| with the norm-1 Q_k1; solve kp (1 + k1) e = V_break
    T1 = srv02b.TABLE1
    v_break = T1.coulomb_friction.value * T1.resistance.value / T1.torque_constant.value
    q22 = paper_design().Q_k[0][1, 1]
    kp = srv02b.K0_PRINTED[1]
    e = np.linspace(1e-4, 0.05, 500001)
    k1 = nb06.M1 * q22 * e / (q22 * e + nb06.Q0_SMALL)
    band = e[np.argmax(kp * (1 + k1) * e >= v_break)]
    assert expected == pytest.approx(band, abs=2e-7)
    assert check("06.4", band)
    assert not check("06.4", expected * 1e3)  # mrad instead of rad
    out = capsys.readouterr().out
    assert "too large in magnitude" in out
    for text in (f"{expected:.4f}", f"{expected:.3g}", f"{expected * 1e3:.2f}", f"{expected * 1e3:.3g}"):
        assert text not in out
