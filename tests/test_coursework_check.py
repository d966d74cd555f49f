"""npid_lib.coursework.feedback: right / not yet with a hint, never the answer; notebook 01's exercises."""
from __future__ import annotations

import importlib

import pytest
import sympy as sp

from npid_lib.coursework import Exercise, ExerciseError, check, exercise
from npid_lib.coursework import nb01
from npid_lib.paper import srv02b
from npid_lib.symbolic import servo as symbolic_servo

check_module = importlib.import_module("npid_lib.coursework.feedback")  # the module, not the function


@pytest.fixture
def registry(monkeypatch):
    """A fake notebook 99 whose exercises the tests define."""
    import types

    module = types.SimpleNamespace(EXERCISES=(
        Exercise("99.1", "number", lambda: 0.123456, rel=1e-3, hint="look at section 2"),
        Exercise("99.2", "expression", lambda: 1 / (2 * sp.Symbol("b") * sp.Symbol("k")), hint="the (1,3) entry"),
        Exercise("99.3", "choice", lambda: "rises", choices=("rises", "falls"), hint="compare the two designs"),
        Exercise("99.4", "number", lambda: 4.0, abs=0.75, tell_direction=False, hint="reason from q0"),
    ))
    monkeypatch.setattr(check_module, "NOTEBOOKS", check_module.NOTEBOOKS + ("99",))
    real = check_module.importlib.import_module
    monkeypatch.setattr(check_module.importlib, "import_module",
                        lambda name: module if name == "npid_lib.coursework.nb99" else real(name))
    return module


def test_right_and_not_yet_for_each_kind(registry, capsys):
    b, k = sp.symbols("b k")
    assert check("99.1", 0.12346) and check("99.2", sp.Rational(1, 2) / (b * k)) and check("99.3", " Rises ")
    assert capsys.readouterr().out.splitlines() == ["Exercise 99.1: right.", "Exercise 99.2: right.",
                                                    "Exercise 99.3: right."]
    assert not check("99.1", 0.2469)
    assert not check("99.2", 1 / (b * k))
    assert not check("99.3", "falls")
    out = capsys.readouterr().out.splitlines()
    assert out[0] == "Exercise 99.1: not yet (too large in magnitude). Hint: look at section 2"
    assert out[1] == "Exercise 99.2: not yet. Hint: the (1,3) entry"
    assert out[2] == "Exercise 99.3: not yet. Hint: compare the two designs"


@pytest.mark.parametrize("answer, words", [
    (-0.123456, "the sign is wrong"), (0.118, "close, but not within the tolerance"),
    (0.01, "too small in magnitude"), (0.3, "too large in magnitude"),
    (float("nan"), "the answer is not a finite number"),
])
def test_not_yet_says_where_not_what(registry, capsys, answer, words):
    assert not check("99.1", answer)
    line = capsys.readouterr().out
    assert words in line and "0.123" not in line


@pytest.mark.parametrize("answer", [2.0, 6.0, -4.0])
def test_a_wide_band_prediction_does_not_say_which_way(registry, capsys, answer):
    # "too large" / "too small" would let a student find a 0.75 dB band by trial
    assert not check("99.4", answer)
    assert capsys.readouterr().out == "Exercise 99.4: not yet. Hint: reason from q0\n"
    assert check("99.4", 4.5)


def test_every_exercise_module_is_registered():
    # the notebooks with exercises are found, not listed: a new nbNN module needs no other edit
    from pathlib import Path

    here = Path(check_module.__file__).parent
    assert check_module.NOTEBOOKS == tuple(sorted(p.stem[2:] for p in here.glob("nb[0-9][0-9].py")))
    assert check_module.NOTEBOOKS[:13] == tuple(f"{i:02d}" for i in range(1, 14))


@pytest.mark.parametrize("exercise_id, answer, message", [
    ("99.9", 1.0, "expected one of"), ("xx", 1.0, "expected 'NN.k'"), ("42.1", 1.0, "no notebook '42'"),
    ("99.1", "a lot", "expected a number"), ("99.1", [1.0, 2.0], "expected an answer of shape ()"),
    ("99.3", "up", "expected one of ['rises', 'falls']"), ("99.3", 1, "as a string"),
    ("99.2", "1/(", "expected a sympy expression"),
])
def test_mistakes_in_the_cell_are_errors_not_wrong_answers(registry, exercise_id, answer, message):
    with pytest.raises(ExerciseError, match=message.replace("(", r"\(").replace(")", r"\)").replace("[", r"\[")):
        check(exercise_id, answer)


def test_an_unknown_kind_is_refused():
    with pytest.raises(ExerciseError, match="kind"):
        Exercise("99.4", "essay", lambda: 0, hint="")


# ----------------------------------------------------------------- notebook 01
def test_nb01_p13_is_the_closed_form():
    assert exercise("01.1").expected() == pytest.approx(1 / (2 * srv02b.B_PRINTED * nb01.KI_NEW), rel=1e-9)
    P12 = exercise("01.3").expected()
    values = {symbolic_servo.a0: srv02b.A0, symbolic_servo.b: srv02b.B_PRINTED,
              symbolic_servo.kd: 2.778, symbolic_servo.kp: 33.33, symbolic_servo.ki: 100.0}
    from npid_lib.theory.design import paper_design

    assert float(P12.subs(values)) == pytest.approx(paper_design().P[0, 1], rel=1e-9)


def test_nb01_zero_gives_the_target_time_and_the_cpb_prediction():
    from npid_lib.theory.design import paper_design
    import numpy as np

    z = exercise("01.2").expected()
    d = paper_design(K0=list(symbolic_servo.pid_from_double_zero(z, 100.0)))
    assert d.time_to_arrive()[0] == pytest.approx(nb01.TTA_TARGET_S, abs=1e-9)
    assert 6.0 < z < 14.0  # faster than the paper's -6
    heavier = paper_design(Q_L=np.diag([1.0, 10.0, 1.0])).cpb
    assert exercise("01.4").expected() == ("rises" if heavier > paper_design().cpb else "falls")


def test_nb01_messages_never_hold_the_answer(capsys):
    value = exercise("01.2").expected()
    assert not check("01.2", 2 * value)
    line = capsys.readouterr().out
    assert f"{value:.3g}" not in line and f"{value:.4f}" not in line and "not yet" in line
