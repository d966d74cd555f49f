"""Notebook 07's exercises: each expected answer against an independent computation, right for the
solution, not yet for a plausible wrong answer, and never the answer in the message."""
from __future__ import annotations

import numpy as np
import pytest

from npid_lib.coursework import check, exercise
from npid_lib.coursework import nb07
from npid_lib.paper import srv02b
from npid_lib.servo.loop import simulate
from npid_lib.servo.plant import ServoParams


def test_07_1_friction_voltage_is_tau_r_over_kt(capsys):
    T1 = srv02b.TABLE1
    by_hand = nb07.TORQUE_NEW * T1.resistance.value / T1.torque_constant.value
    expected = exercise("07.1").expected()
    assert expected == pytest.approx(by_hand, rel=1e-12)
    assert expected == pytest.approx(ServoParams().coulomb_V * nb07.TORQUE_NEW / T1.coulomb_friction.value)
    assert check("07.1", by_hand)
    inertia_route = nb07.TORQUE_NEW / (T1.inertia.value * srv02b.B_PRINTED)  # the other conversion
    assert not check("07.1", inertia_route) and not check("07.1", ServoParams().coulomb_V)
    out = capsys.readouterr().out
    assert out.count("not yet") == 2
    for fmt in ("{:.3f}", "{:.2f}", "{:.4g}"):
        assert fmt.format(expected) not in out


def test_07_2_below_the_static_level_it_stays_stuck(capsys):
    servo = ServoParams(static_ratio=nb07.STATIC_RATIO_BREAK)
    assert servo.coulomb_V < nb07.U_CONST < servo.static_V  # above F_c, below F_s: the trap
    assert exercise("07.2").expected() == "stuck"
    assert check("07.2", "stuck") and not check("07.2", "moves")
    out = capsys.readouterr().out.splitlines()[-1]
    assert "not yet" in out and "stuck" not in out.split("Hint", 1)[0] and "moves" not in out


def test_07_3_stuck_fraction_rises_with_the_static_level(capsys):
    from npid_lib.theory.references import Step

    run = simulate(Step(amplitude=0.1, t0=0.1), duration=3.0,
                   servo=ServoParams().replace(static_ratio=nb07.STATIC_RATIO_STEP))
    at_rest = run.ydot == 0.0  # the stuck flag is "at rest and held by static friction"
    expected = exercise("07.3").expected()
    assert expected == pytest.approx(run.stuck.mean(), abs=1e-12)
    assert abs(expected - at_rest.mean()) < 2e-3
    default = simulate(Step(amplitude=0.1, t0=0.1), duration=3.0).stuck.mean()
    assert expected > default
    assert check("07.3", run.stuck.mean())
    assert not check("07.3", default) and not check("07.3", 100 * expected)  # a percentage
    out = capsys.readouterr().out
    assert out.count("not yet") == 2
    for fmt in ("{:.3f}", "{:.1%}", "{:.0%}", "{:.2f}"):
        assert fmt.format(expected) not in out


def test_07_4_chatter_rises_without_the_filter(capsys):
    def p99(run):  # notebook 07's chatter_V: deviation from the 25 ms moving average
        u = run.u[run.t >= 3.0]
        return np.percentile(np.abs(u - np.convolve(u, np.ones(25) / 25, mode="same"))[25:-25], 99)

    filtered = simulate(freq=2.0, amplitude=0.2, duration=10.0, m1=5.0)
    raw = simulate(freq=2.0, amplitude=0.2, duration=10.0, m1=5.0, q1_filter_tau=0.0)
    assert exercise("07.4").expected() == ("rises" if p99(raw) > p99(filtered) else "falls") == "rises"
    assert check("07.4", "rises") and not check("07.4", "falls")
    out = capsys.readouterr().out.splitlines()[-1]
    assert "not yet" in out and "rises" not in out and "falls" not in out
