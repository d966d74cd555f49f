"""Notebook 10's exercises: each expected answer recomputed another way, right for the solution,
not yet for a plausible mistake, and never printed."""
from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from coursework_helpers import not_yet_without_answer as _not_yet_without_answer
from npid_lib.coursework import check, exercise
from npid_lib.coursework import nb10


def test_10_1_is_notebook_04s_continuous_run(capsys):
    """20 log10 of the PID and Eqn (35) errors of notebook 04's loop, integrated here directly."""
    from npid_lib.theory import regulator
    from npid_lib.theory.design import paper_design
    from npid_lib.theory.references import Sinusoid

    ref, design = Sinusoid(0.2, 5.0), paper_design()
    rms = []
    for kw in (dict(rule="off"), dict(m1=nb10.PAIR_M1, q0=0.006)):
        sim = regulator.simulate(design, ref(0.0), 8.0, reference=ref, n_points=1601, **kw)
        rms.append(np.sqrt(np.mean(sim.error[sim.t > 4.0, 1] ** 2)))
    value = exercise("10.1").expected()
    assert value == pytest.approx(20 * np.log10(rms[0] / rms[1]), rel=1e-9)
    assert 6.0 < value < 10.0  # well below the ideal law's 15 dB
    assert check("10.1", 20 * np.log10(rms[0] / rms[1]))
    assert check("10.1", 20 * np.log10(8.993 / 3.592))  # from the printed milliradians
    _not_yet_without_answer(capsys, "10.1", 10 * np.log10(rms[0] / rms[1]), value)  # 10 log10


def test_10_2_is_the_quadratic_form_over_the_norm(capsys):
    e = sp.Symbol("e", positive=True)
    r = sp.Symbol("r", real=True)
    q12, q22 = sp.symbols("q_12 q_22", positive=True)
    edot = r * e
    by_hand = (2 * q12 * edot * e + q22 * e ** 2) / sp.sqrt(edot ** 2 + e ** 2)
    assert sp.simplify(exercise("10.2").expected() - by_hand) == 0
    assert check("10.2", by_hand)
    _not_yet_without_answer(capsys, "10.2", e * (q22 + 2 * q12 * r))  # forgot the norm
    no_factor_2 = e * (q22 + q12 * r) / sp.sqrt(1 + r ** 2)
    _not_yet_without_answer(capsys, "10.2", no_factor_2)


def test_10_3_commands_spread_without_friction(capsys):
    from npid_lib.experiments import figure5_sweep

    sweep = figure5_sweep(friction=False)
    rc = sweep.rms_command_V[:, sweep.frequency_rad_s <= 10.0]
    grouped = bool(np.all(rc.max(axis=0) / rc.min(axis=0) <= nb10.GROUPED_RATIO))
    assert exercise("10.3").expected() == ("yes" if grouped else "no")
    assert check("10.3", exercise("10.3").expected())
    _not_yet_without_answer(capsys, "10.3", "yes" if not grouped else "no")


def test_10_4_reduction_at_double_amplitude(capsys):
    from npid_lib.servo.loop import simulate
    from npid_lib.servo.metrics import steady_state_metrics

    e = [steady_state_metrics(simulate(freq=nb10.PREDICT_FREQ_RAD_S, m1=m,
                                       amplitude=nb10.PREDICT_AMPLITUDE_RAD))["rms_error_rad"]
         for m in (0.0, nb10.PREDICT_M1)]
    value = exercise("10.4").expected()
    assert value == pytest.approx(20 * np.log10(e[0] / e[1]), rel=1e-9)
    assert check("10.4", value) and check("10.4", value + 0.5)  # a prediction within the band
    _not_yet_without_answer(capsys, "10.4", 20 * np.log10(3.0))  # proportional to k_p
    _not_yet_without_answer(capsys, "10.4", value - 1.0)  # the 0.2 rad value, about
