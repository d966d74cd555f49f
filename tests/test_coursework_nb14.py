"""Exercises of notebook 14: each expected answer against an independent computation, the solution
is "right", an answer from printed precision is "right", plausible wrong answers are "not yet"
without the answer in the message."""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from coursework_helpers import not_yet_without_answer
from npid_lib.coursework import check, nb14
from npid_lib.experiments import calibration as cal
from npid_lib.experiments import hypotheses as hy
from npid_lib.experiments.choices import FREQUENCIES_RAD_S, MIDDLE_BAND_RAD_S
from npid_lib.paper import published
from npid_lib.servo.loop import simulate_batch


def test_14_1_si_equivalent_q0_in_arc_minutes(capsys):
    want = 0.006 * math.pi / (180 * 60)
    assert nb14.si_equivalent_q0() == pytest.approx(want, rel=1e-12)
    assert check("14.1", want)
    assert check("14.1", 0.006 / 3438)  # from the printed precision of one radian in arc-minutes
    not_yet_without_answer(capsys, "14.1", 0.006 * 180 * 60 / math.pi, want)
    not_yet_without_answer(capsys, "14.1", 0.006 * math.pi / 180, want)  # degrees, printed in section 3


def test_14_2_friction_fitted_on_the_m1_1_row_against_a_direct_root(capsys):
    base = cal.calibrated_settings()

    def residual(s):
        servo = base.servo.replace(coulomb_torque=0.015 * s)
        b = simulate_batch(m1=(1.0,), freq=(cal.TABLE2_FREQ_RAD_S,), settings=base.replace(servo=servo))
        return float(b.residual_rad[0, 0, 0]) - published.TABLE2_RESIDUAL_RAD.value[1]

    direct = brentq(residual, 1.0, 5.0, xtol=1e-4)
    assert nb14.scale_fitted_on_m1_1() == pytest.approx(direct, rel=1.5e-2)
    assert check("14.2", direct)
    # the PID-row fit of section 4 is not the answer: the m1 = 1 row asks for more friction
    pid_fit = cal.calibrated_model().coulomb_scale
    assert nb14.scale_fitted_on_m1_1() > 1.2 * pid_fit
    not_yet_without_answer(capsys, "14.2", pid_fit, nb14.scale_fitted_on_m1_1())


def test_14_3_middle_band_of_degrees_with_the_friction_fitted(capsys):
    m = cal.fit_friction(cal.Model(nb14.MODEL_3))
    b = simulate_batch(m1=(0.0, 2.0), freq=FREQUENCIES_RAD_S, settings=cal.model_settings(m))
    w = np.asarray(FREQUENCIES_RAD_S)
    mid = (w >= MIDDLE_BAND_RAD_S[0] - 1e-9) & (w <= MIDDLE_BAND_RAD_S[1] + 1e-9)
    want = float(np.mean(20 * np.log10(b.rms_error_rad[0, 0, mid] / b.rms_error_rad[1, 0, mid])))
    assert nb14.value_3() == pytest.approx(want, rel=1e-9)
    assert check("14.3", round(want, 2))
    winner = cal.outcome(cal.Model(cal.CALIBRATED_READINGS)).values[nb14.CLAIM_3]  # printed in section 5
    not_yet_without_answer(capsys, "14.3", winner, want)


def test_14_4_runner_up_error(capsys):
    o = cal.outcome(cal.Model(nb14.RUNNER_UP))
    want = (o.values["table2_m1_5"] - 0.0069) / 0.0069
    assert nb14.runner_up_error() == pytest.approx(want, rel=1e-12)
    assert check("14.4", want)
    assert check("14.4", round(want, 3))
    winner = (cal.outcome(cal.Model(cal.CALIBRATED_READINGS)).values["table2_m1_5"] - 0.0069) / 0.0069
    not_yet_without_answer(capsys, "14.4", winner, want)  # the winner's, printed in section 5
    not_yet_without_answer(capsys, "14.4", -want, want)


def test_14_4_runner_up_is_the_second_row_of_the_tie():
    table = hy.hypothesis_table()
    assert hy.tie(table)[1]["name"] == cal.Model(nb14.RUNNER_UP).name


def test_14_5_friction_reading_selected_without_table2_and_figure7(capsys):
    table = hy.hypothesis_table()
    left = {k for g in nb14.LEFT_OUT_5 for k in hy.CLAIM_GROUPS[g]}
    best = max(table.outcomes, key=lambda o: (sum(o.met(k) for k in o.tested if k not in left),
                                              -o.model.fitted_parameters, -len(o.model.changed),
                                              -hy.miss(o, [k for k in o.tested if k not in left])))
    want = best.model["friction"]
    assert nb14.friction_when_left_out() == want
    assert check("14.5", want)
    for wrong in {r.name for r in cal.READINGS["friction"]} - {want}:
        not_yet_without_answer(capsys, "14.5", wrong)
