"""Notebook 05's exercises: each expected answer against an independent computation, right for the
solution, not yet for a plausible wrong answer, and never the answer in the message."""
from __future__ import annotations

import pytest
import sympy as sp

from npid_lib.coursework import check, exercise
from npid_lib.coursework import nb05
from npid_lib.paper import srv02b
from npid_lib.symbolic import servo as symbolic_servo

t, v, alpha = sp.symbols("t v alpha", real=True)
a0 = symbolic_servo.a0


def _line(capsys) -> str:
    return capsys.readouterr().out


def test_05_1_int_y_is_the_set_point_times_the_time(capsys):
    """int e -> 0 after the transient (x~ -> 0), so int y(t) = r t."""
    expected = exercise("05.1").expected()
    assert expected == pytest.approx(nb05.SET_POINT_RAD * nb05.READ_AT_S, rel=1e-9)
    assert check("05.1", nb05.SET_POINT_RAD * nb05.READ_AT_S)  # the reasoning, without a simulation
    assert not check("05.1", nb05.SET_POINT_RAD * nb05.READ_AT_S / 2)  # half: the triangle area r t / 2
    assert not check("05.1", 0.0)  # confusing int y with int e
    out = _line(capsys)
    assert "not yet" in out
    for fmt in ("{:.1f}", "{:.2f}", "{:.3f}"):  # as a student would print 3 rad s
        assert fmt.format(expected) not in out


def test_05_2_xi_of_the_ramp_grows_like_t_squared(capsys):
    expected = exercise("05.2").expected()
    by_hand = sp.Matrix([a0 * v - alpha * v * t**2 / 2, 0, 0])  # x_d = [v, v t, v t^2/2]
    assert sp.simplify(expected - by_hand) == sp.zeros(3, 1)
    assert check("05.2", by_hand)
    assert not check("05.2", sp.Matrix([a0 * v, 0, 0]))  # the A_pc = 0 answer of section 3
    assert not check("05.2", sp.Matrix([a0 * v + alpha * v * t**2 / 2, 0, 0]))  # wrong sign
    out = _line(capsys)
    assert out.count("not yet") == 2
    assert "alpha*t**2" not in out and "alpha*v*t" not in out and "a_0*v" not in out


def test_05_3_a_second_controller_state_still_cancels(capsys):
    assert exercise("05.3").expected() == "yes"
    aug_xi = nb05.symbolic_theorems.integral_augmentation(2, n_c=2)
    assert not aug_xi.xi.jacobian(aug_xi.x_cd).is_zero_matrix  # in general it does depend on x_cd
    assert check("05.3", "yes") and not check("05.3", "no")
    out = _line(capsys).splitlines()[-1]
    assert "not yet" in out and "yes" not in out


def test_05_4_doubling_ki_halves_the_steady_error(capsys):
    def steady(ki):
        return -nb05.ALPHA * nb05.R_BAD / (srv02b.B_PRINTED * ki - nb05.ALPHA)

    predicted = "smaller" if steady(nb05.KI_DOUBLED) < steady(srv02b.K0_PRINTED[2]) else "larger"
    assert exercise("05.4").expected() == predicted == "smaller"
    assert check("05.4", "smaller") and not check("05.4", "larger")
    out = _line(capsys).splitlines()[-1]
    assert "not yet" in out and "smaller" not in out and "larger" not in out
