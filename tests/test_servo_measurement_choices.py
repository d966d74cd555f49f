"""The experiment's unstated measurement choices: units of x~ in Eqn (35) and how velocity is measured."""
import math

import numpy as np
import pytest

from npid_lib.servo.controller import ControllerParams
from npid_lib.servo.loop import simulate
from npid_lib.servo.plant import ServoParams


def test_common_unit_factor_is_the_same_as_dividing_q0():
    # q1 is homogeneous of degree 1 in x~: q1(c x~) = c q1(x~), so k1 with x_scale c and q0
    # equals k1 with unit scale and q0 / c (Eqn 35).
    c = 180.0 / math.pi
    a = simulate(m1=5, freq=3, controller=ControllerParams(m1=5, q0=0.1, x_scale=(c, c, c)))
    b = simulate(m1=5, freq=3, controller=ControllerParams(m1=5, q0=0.1 / c))
    np.testing.assert_allclose(a.k1, b.k1, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(a.y, b.y, rtol=1e-9, atol=1e-12)


def test_unequal_unit_factors_change_the_direction_weighting():
    # Scaling only edot changes which component dominates ||z||, so k1 is not that of any q0.
    base = simulate(freq=3, controller=ControllerParams(m1=5))
    scaled = simulate(freq=3, controller=ControllerParams(m1=5, x_scale=(1.0, 10.0, 1.0)))
    assert np.mean(scaled.k1) > 1.5 * np.mean(base.k1)


def test_differenced_velocity_is_the_backward_difference_of_the_measured_position():
    r = simulate(freq=2, servo=ServoParams(velocity_source="differenced"), noise=True, seed=3)
    expected = np.concatenate(([0.0], np.diff(r.y_meas) / r.ts))
    np.testing.assert_allclose(r.ydot_meas, expected, rtol=0, atol=1e-12)
    # and differs from the tachometer's reading of the same run
    t = simulate(freq=2, noise=True, seed=3)
    assert not np.allclose(t.ydot_meas, r.ydot_meas)


def test_pid_unaffected_by_x_scale():
    # m1 = 0: Eqn (35) has no effect, whatever the units.
    a = simulate(freq=2)
    b = simulate(freq=2, controller=ControllerParams(x_scale=(3.0, 0.5, 7.0)))
    np.testing.assert_array_equal(a.u, b.u)


@pytest.mark.parametrize("bad", [(1.0, 0.0, 1.0), (1.0, -2.0, 1.0), (1.0, 1.0)])
def test_bad_x_scale_is_named(bad):
    with pytest.raises(ValueError, match="x_scale"):
        ControllerParams(x_scale=bad)


def test_bad_velocity_source_is_named():
    with pytest.raises(ValueError, match="velocity_source"):
        ServoParams(velocity_source="encoder")
