"""Exercises of notebook 14: each expected answer against an independent computation, the solution
is "right", plausible wrong answers are "not yet" without the answer in the message."""
from __future__ import annotations

import math

import pytest
from scipy.optimize import brentq

from coursework_helpers import not_yet_without_answer
from npid_lib.coursework import check, nb14
from npid_lib.experiments import calibration as cal
from npid_lib.experiments.choices import TABLE2_AMPLITUDE_RAD, TABLE2_FREQ_RAD_S
from npid_lib.paper import published
from npid_lib.servo.loop import simulate
from npid_lib.servo.metrics import steady_state_metrics
from npid_lib.servo.plant import ServoParams


def _pid_residual_direct(scale: float) -> float:
    servo = ServoParams()
    run = simulate(freq=TABLE2_FREQ_RAD_S, amplitude=TABLE2_AMPLITUDE_RAD, m1=0.0,
                   servo=servo.replace(coulomb_torque=scale * servo.coulomb_torque))
    return steady_state_metrics(run)["residual_rad"]


def test_14_1_si_equivalent_q0(capsys):
    want = 0.006 * math.pi / 180
    assert nb14.si_equivalent_q0() == pytest.approx(want, rel=1e-12)
    assert check("14.1", want)
    not_yet_without_answer(capsys, "14.1", 0.006 * 180 / math.pi, want)


def test_14_2_fitted_scale_against_a_direct_root(capsys):
    direct = brentq(lambda s: _pid_residual_direct(s) - published.TABLE2_RESIDUAL_RAD.value[0], 1.0, 5.0, xtol=1e-4)
    assert nb14.fitted_scale() == pytest.approx(direct, rel=1.5e-2)
    assert check("14.2", direct)
    not_yet_without_answer(capsys, "14.2", 1.98, nb14.fitted_scale())


def test_14_3_fit_alone_does_not_close_figure5(capsys):
    assert nb14.claim_met_after_fit() == "no"
    assert check("14.3", "no")
    not_yet_without_answer(capsys, "14.3", "yes")


def test_14_4_calibrated_error(capsys):
    o = cal.outcome(cal.Model(cal.CALIBRATED_READINGS))
    want = (o.values["table2_m1_5"] - 0.0069) / 0.0069
    assert nb14.calibrated_error() == pytest.approx(want, rel=1e-12)
    assert check("14.4", want)
    not_yet_without_answer(capsys, "14.4", -want, want)


def test_14_5_held_out_figure5(capsys):
    want = nb14.held_out_survives()
    assert want in ("yes", "no")
    assert check("14.5", want)
    not_yet_without_answer(capsys, "14.5", "yes" if want == "no" else "no")
