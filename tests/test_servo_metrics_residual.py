"""servo.metrics.residual: Table 2's residual of any error signal (the residual of steady_state_metrics)."""
from __future__ import annotations

import numpy as np
import pytest

from npid_lib.servo import metrics
from npid_lib.servo.loop import simulate


def test_sinusoid_and_offset_leave_nothing():
    t = np.arange(0.0, 4 * np.pi, 1e-3)
    e = 3e-3 * np.sin(2 * t) - 1e-3 * np.cos(2 * t) + 5e-4
    assert metrics.residual(t, e, 2.0) < 1e-15


def test_square_wave_leaves_its_harmonics():
    t = np.arange(0.0, 20 * np.pi, 1e-4)  # ten whole periods
    e = np.sign(np.sin(t))
    assert metrics.residual(t, e, 1.0) == pytest.approx(np.sqrt(1 - 8 / np.pi ** 2), rel=1e-4)


def test_without_a_frequency_only_the_mean_goes():
    e = np.array([1.0, 2.0, 3.0, 4.0])
    assert metrics.residual(np.arange(4.0), e, None) == pytest.approx(np.std(e), rel=1e-12)


def test_equals_the_residual_of_steady_state_metrics():
    run = simulate(m1=2.0)
    i0 = run.settings.window_start()
    assert metrics.residual(run.t[i0:], run.e[i0:], run.freq) == pytest.approx(
        metrics.steady_state_metrics(run)["residual_rad"], rel=1e-12)


@pytest.mark.parametrize("t, e, freq, name", [
    (np.arange(5.0), np.zeros(4), 1.0, "e"),
    (np.arange(3.0), np.zeros(3), 1.0, "e"),
    (np.arange(5.0), np.zeros(5), 0.0, "freq"),
    (np.arange(5.0), [0, 1, np.nan, 0, 1], 1.0, "e"),
])
def test_bad_input_names_the_parameter(t, e, freq, name):
    with pytest.raises(ValueError, match=rf"^{name}:"):
        metrics.residual(t, e, freq)
