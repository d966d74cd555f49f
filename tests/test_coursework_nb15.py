"""Notebook 15's exercises: each expected answer recomputed another way, right for the solution,
not yet for a plausible mistake, and never printed."""
from __future__ import annotations

import control
import numpy as np
import pytest

from coursework_helpers import not_yet_without_answer
from npid_lib.coursework import check, exercise, nb15
from npid_lib.servo.loop import simulate
from npid_lib.servo.metrics import chatter_index
from npid_lib.servo.plant import ServoParams
from npid_lib.theory.references import Sinusoid


def test_15_1_is_the_phase_margin_of_the_stiff_loop(capsys):
    s = control.tf("s")
    kd, kp, ki = 2.778, 33.33 * 6, 100.0
    L = (kd * s + kp + ki / s) * control.tf([13.90], [1.0, 2.36, 0.0])
    w = np.logspace(0, 3, 200001)
    mag = np.abs(L(1j * w))
    wc = w[np.argmin(np.abs(mag - 1.0))]
    pm = 180.0 + np.degrees(np.angle(complex(L(1j * wc))))
    value = exercise("15.1").expected()
    assert value == pytest.approx(pm, rel=1e-3)
    assert check("15.1", pm)
    not_yet_without_answer(capsys, "15.1", 180.0 - pm, value)  # the phase at crossover, not the margin
    # the PID's own margin is a different number
    L0 = (kd * s + 33.33 + ki / s) * control.tf([13.90], [1.0, 2.36, 0.0])
    not_yet_without_answer(capsys, "15.1", float(control.stability_margins(L0)[1]), value)


def test_15_2_is_the_simulated_noise_command(capsys):
    servo = ServoParams(noise_tach=nb15.NOISE_TACH_LEVELS * ServoParams().noise_tach)
    kp = 33.33 * 11
    run = simulate(Sinusoid(0.0, 1.0), K0=(2.778, kp, 100.0), m1=0.0, friction=False, quantization=False,
                   noise=True, seed=5, duration=60.0, servo=servo)
    rms = float(np.sqrt(np.mean(run.u[5000:] ** 2)))
    value = exercise("15.2").expected()
    assert value == pytest.approx(rms, rel=0.012)
    assert check("15.2", rms)  # a simulation answer is accepted
    assert check("15.2", float(f"{value:.3g}"))  # so is the H2 value to three digits
    assert servo.pot_lsb * kp < value  # more than the potentiometer noise through kp alone
    not_yet_without_answer(capsys, "15.2", servo.pot_lsb * kp, value)  # pot noise times kp only
    # section 2's one-level total stretched in proportion to kp is not accepted
    v5 = nb15._analysis(5.0).noise_rms_command_V
    not_yet_without_answer(capsys, "15.2", v5 * 11.0 / 6.0, value)
    # nor is the one-level answer at m1 = 10 (the tachometer's four levels ignored)
    not_yet_without_answer(capsys, "15.2", nb15._analysis(10.0).noise_rms_command_V, value)


def test_15_3_is_the_chatter_ratio_at_m1_2(capsys):
    runs = {law: simulate(freq=1.0, amplitude=0.2, m1=2.0, noise=True, seed=0, law=law)
            for law in ("phase_eqn3", "smoothed_eqn35")}
    c = {law: chatter_index(r.u, r.settings.window_start()) for law, r in runs.items()}
    ratio = c["phase_eqn3"] / c["smoothed_eqn35"]
    value = exercise("15.3").expected()
    assert value == pytest.approx(ratio, rel=1e-9)
    assert check("15.3", float(f"{ratio:.3f}"))  # printed precision passes
    assert value > 1.0
    not_yet_without_answer(capsys, "15.3", c["phase_eqn3"] - c["smoothed_eqn35"], value)  # a difference
    m5 = {law: simulate(freq=1.0, amplitude=0.2, m1=5.0, noise=True, seed=0, law=law)
          for law in ("phase_eqn3", "smoothed_eqn35")}
    r5 = {law: chatter_index(r.u, r.settings.window_start()) for law, r in m5.items()}
    not_yet_without_answer(capsys, "15.3", r5["phase_eqn3"] / r5["smoothed_eqn35"], value)  # section 3's m1


def test_15_4_is_one_minus_the_chatter_ratio(capsys):
    base = simulate(freq=1.0, amplitude=0.2, m1=5.0, noise=True, seed=0)
    c0 = chatter_index(base.u, base.settings.window_start())
    s = ServoParams()
    fast = simulate(freq=1.0, amplitude=0.2, m1=5.0, noise=True, seed=0, ts=0.25e-3,
                    servo=s.replace(noise_pot=s.noise_pot / 4, noise_tach=s.noise_tach / 4))
    i0 = fast.settings.window_start()
    u = fast.u[i0 + (-i0) % 4:]
    u = u[: u.size // 4 * 4].reshape(-1, 4).mean(axis=1)
    want = 1.0 - chatter_index(u) / c0
    value = exercise("15.4").expected()
    assert value == pytest.approx(want, rel=1e-9)
    assert check("15.4", want)
    assert check("15.4", float(f"{want:.3f}"))  # the printed precision is accepted
    not_yet_without_answer(capsys, "15.4", 100 * want, value)  # a per cent
    raw = 1.0 - chatter_index(fast.u, i0) / c0  # the 4 kHz command not averaged to 1 ms
    not_yet_without_answer(capsys, "15.4", raw, value)


def test_every_exercise_is_registered():
    assert [e.id for e in nb15.EXERCISES] == ["15.1", "15.2", "15.3", "15.4"]
