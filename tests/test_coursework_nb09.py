"""Notebook 09's exercises: each expected answer recomputed another way, right for the solution,
not yet for a plausible mistake, and never printed."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

from coursework_helpers import not_yet_without_answer as _not_yet_without_answer
from npid_lib.coursework import check, exercise
from npid_lib.coursework import nb09

NOTEBOOK = Path(__file__).resolve().parents[1] / "notebooks" / "09-figure4-tracking.ipynb"


def test_09_1_the_notebook_uses_the_registered_sequence(capsys):
    cells = json.loads(NOTEBOOK.read_text())["cells"]
    text = "".join("".join(c["source"]) for c in cells)
    assert "np.array([" + ", ".join(f"{v:g}" for v in nb09.COMMAND_SEQUENCE_V) + "])" in text
    u = np.array(nb09.COMMAND_SEQUENCE_V)
    steps = np.diff(u)
    by_hand = np.sqrt(np.sum(steps ** 2) / steps.size)
    value = exercise("09.1").expected()
    assert value == pytest.approx(by_hand, rel=1e-12)
    assert check("09.1", by_hand)
    _not_yet_without_answer(capsys, "09.1", np.std(u), value)  # the spread of u, not its steps
    _not_yet_without_answer(capsys, "09.1", np.mean(np.abs(steps)), value)  # mean |step|


def test_09_2_breakaway_time(capsys):
    A, w, kp, Fs = sp.symbols("A omega k_p F_s", positive=True)
    dt = exercise("09.2").expected()
    assert sp.simplify(kp * A * w ** 2 / 2 * dt ** 2 - Fs) == 0
    r = sp.Symbol("r", positive=True)
    # r times the gain: sqrt(r) times sooner
    assert sp.simplify(dt / dt.subs(kp, r * kp) - sp.sqrt(r)) == 0
    assert check("09.2", sp.sqrt(2 * Fs / (kp * A)) / w)
    _not_yet_without_answer(capsys, "09.2", sp.sqrt(Fs / (kp * A)) / w)  # lost the factor 2
    _not_yet_without_answer(capsys, "09.2", 2 * Fs / (kp * A * w ** 2))  # no square root


def test_09_3_filter_removal_without_noise(capsys):
    from npid_lib.experiments import figure4_runs
    from npid_lib.servo.loop import simulate
    from npid_lib.servo.metrics import chatter_index

    runs = figure4_runs()
    i0 = int(np.searchsorted(runs.pid.t, runs.window_start_s))
    assert runs.chatter_sources["quantization"][1] == pytest.approx(
        chatter_index(simulate(freq=1.0, amplitude=0.2, m1=5.0, noise=False).u, i0), rel=1e-12)
    without = chatter_index(simulate(freq=1.0, amplitude=0.2, m1=5.0, noise=False,
                                     q1_filter_tau=0.0).u, i0)
    ratio = without / runs.chatter_sources["quantization"][1]
    want = "lower" if ratio < 1 else "up to double" if ratio <= 2 else "more than double"
    assert exercise("09.3").expected() == want
    assert check("09.3", want)
    for other in set(nb09.FILTER_CHOICES) - {want}:
        _not_yet_without_answer(capsys, "09.3", other)


def test_09_4_high_gain_share_at_5_rad_s(capsys):
    from npid_lib.servo.loop import simulate
    from npid_lib.servo.metrics import window_start

    r = simulate(freq=nb09.FAST_FREQ_RAD_S, amplitude=0.2, m1=5.0, duration=10.0, noise=True,
                 seed=0)
    i0 = window_start(r.t.size, r.ts, 3.0, r.freq)
    by_hand = float(np.mean(r.k1[i0:] > 0))
    value = exercise("09.4").expected()
    assert value == pytest.approx(by_hand, rel=1e-12)
    assert check("09.4", by_hand)
    _not_yet_without_answer(capsys, "09.4", 100 * by_hand, value)  # a percentage
