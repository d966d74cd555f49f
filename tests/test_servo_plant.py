"""The simulated SRV-02B plant: friction conversion, exact stick-slip propagation, sensors.

References are independent of the library's closed forms: scipy's solve_ivp (DOP853,
rtol 1e-12) with a terminal event at every velocity zero crossing, and analytic solutions.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from npid_lib.servo.plant import ServoParams, open_loop_response, propagate
from servo_reference import reference_interval

S = ServoParams()
A, B = S.a0, S.b
FC = S.coulomb_V


# ----------------------------------------------------------------- parameters
def test_friction_conversion_motor_and_inertia_routes():
    # tau R / Kt = 0.015 * 7.2 / 0.1537 and tau / (J b) = 0.015 / (0.000775 * 13.90)
    assert S.coulomb_V == pytest.approx(0.015 * 7.2 / 0.1537, rel=1e-12)
    assert S.coulomb_V == pytest.approx(0.7027, abs=5e-5)
    inertia = S.replace(friction_conversion="inertia")
    assert inertia.coulomb_V == pytest.approx(1.3924, abs=5e-5)
    # the two routes differ by the factor that separates Table 1 from Eqn (32)
    assert inertia.coulomb_V / S.coulomb_V == pytest.approx(S.physical_gain_ratio, rel=1e-12)
    assert S.physical_gain_ratio == pytest.approx(1.98, abs=0.01)
    assert S.static_V == S.coulomb_V
    assert S.replace(static_ratio=1.5).static_V == pytest.approx(1.5 * S.coulomb_V)


def test_sensor_resolution_from_table1_gains_and_12_bit_adc():
    assert S.adc_lsb == pytest.approx(20.0 / 4096)
    assert S.pot_lsb == pytest.approx(2.951e-3, abs=1e-6)
    assert S.tach_lsb == pytest.approx(36.52e-3, abs=1e-5)
    assert S.pot_range == pytest.approx(6.044)


@pytest.mark.parametrize("field, value", [
    ("a0", 0.0), ("b", -1.0), ("coulomb_torque", -0.1), ("static_ratio", 0.9), ("friction_conversion", "x"),
    ("friction_model", "dahl"), ("adc_bits", 0), ("u_max", float("nan")), ("substeps", 2.5),
])
def test_bad_servo_params_name_the_field(field, value):
    with pytest.raises(ValueError, match=field):
        S.replace(**{field: value})


# ----------------------------------------------------------------- exact propagation
def test_open_loop_matches_solve_ivp_with_events():
    ts = 1e-3
    k = np.arange(3000)
    u = 1.6 * FC * np.sin(2.0 * k * ts) + 0.2 * FC * np.sin(11.0 * k * ts)
    ours = open_loop_response(u, ts)
    x = (0.0, 0.0, 0.0)
    ys, vs = [0.0], [0.0]
    for uk in u:
        x = reference_interval(x, uk, ts, FC, FC, A, B)
        ys.append(x[1])
        vs.append(x[0])
    assert np.max(np.abs(ours.y - ys)) < 1e-10  # rad
    assert np.max(np.abs(ours.ydot - vs)) < 1e-9  # rad/s
    # the run holds stuck intervals (the servo rests around each reversal of u)
    assert np.sum(ours.ydot == 0.0) > 100


def test_answer_does_not_depend_on_subdividing_the_interval():
    rng = np.random.default_rng(4)
    for _ in range(300):
        v = rng.normal(0, 1.0) * rng.integers(0, 2)
        y, iy = rng.normal(0, 0.3), rng.normal(0, 0.1)
        u = rng.normal(0, 2.0)
        h = rng.uniform(1e-4, 5e-2)
        whole = propagate(v, y, iy, u, h, A, B, FC, 1.2 * FC)
        for m in (2, 7):
            x = (v, y, iy)
            for _ in range(m):
                x = propagate(*x, u, h / m, A, B, FC, 1.2 * FC)
            assert np.max(np.abs(np.subtract(x, whole))) < 1e-12
            assert (x[0] == 0.0) == (whole[0] == 0.0)


def test_frictionless_interval_is_the_linear_zoh_solution():
    import scipy.linalg

    Ac = np.array([[-A, 0, 0], [1, 0, 0], [0, 1, 0]])
    Bc = np.array([B, 0, 0])
    h = 1e-3
    M = scipy.linalg.expm(np.block([[Ac, Bc[:, None]], [np.zeros((1, 4))]]) * h)
    x0 = np.array([0.3, -0.1, 0.02])
    expect = M[:3, :3] @ x0 + M[:3, 3] * 1.7
    got = np.array(propagate(*x0, 1.7, h, A, B, 0.0, 0.0))
    assert np.max(np.abs(got - expect)) < 1e-14


# ----------------------------------------------------------------- sticking
def test_below_breakaway_the_servo_does_not_creep():
    r = open_loop_response(np.full(2000, 0.999 * FC), 1e-3)
    assert np.all(r.y == 0.0) and np.all(r.ydot == 0.0)
    r = open_loop_response(np.full(2000, -0.999 * FC), 1e-3, x0=(0.0, 0.1, 0.0))
    assert np.all(r.y == 0.1)


def test_above_breakaway_it_moves_as_the_closed_form_says():
    u = 1.1 * FC
    r = open_loop_response(np.full(1000, u), 1e-3)
    vinf = B * (u - FC) / A
    t = r.t
    assert r.ydot == pytest.approx(vinf * (1 - np.exp(-A * t)), abs=1e-13)
    assert r.y == pytest.approx(vinf * (t - (1 - np.exp(-A * t)) / A), abs=1e-13)
    assert r.y[-1] > 0.0


def test_stiction_above_coulomb_needs_a_kick_then_keeps_sliding():
    servo = S.replace(static_ratio=1.5)
    u = np.full(1000, 1.2 * FC)  # between Coulomb and static
    assert np.all(open_loop_response(u, 1e-3, servo).y == 0.0)
    moving = open_loop_response(u, 1e-3, servo, x0=(0.5, 0.0, 0.0))
    assert np.all(moving.ydot > 0.0)  # once sliding, only Coulomb friction opposes


def test_reversal_with_small_torque_passes_into_a_stuck_interval():
    v0, u = 1.0, -0.5 * FC  # moving forward; reverse drive below breakaway
    r = open_loop_response(np.full(2000, u), 1e-3, x0=(v0, 0.0, 0.0))
    w = B * (u - FC)  # decelerating: Coulomb opposes +v
    t_stop = math.log1p(-v0 * A / w) / A
    y_stop = w / A * t_stop + (v0 - w / A) * (1 - math.exp(-A * t_stop)) / A
    after = r.t > t_stop
    assert np.all(r.ydot[after] == 0.0)
    assert np.all(r.ydot[~after] > 0.0)
    assert r.y[after] == pytest.approx(np.full(after.sum(), y_stop), abs=1e-13)


def test_reversal_with_large_torque_goes_straight_through_zero():
    v0, u = 1.0, -2.0 * FC
    r = open_loop_response(np.full(2000, u), 1e-3, x0=(v0, 0.0, 0.0))
    assert not np.any(r.ydot == 0.0)  # never rests
    assert r.ydot[-1] < 0.0
    # after the crossing the motion is the backward-sliding closed form from the crossing point
    w1 = B * (u - FC)
    tc = math.log1p(-v0 * A / w1) / A
    w2 = B * (u + FC)
    t = r.t[r.t > tc] - tc
    assert r.ydot[r.t > tc] == pytest.approx(w2 / A * (1 - np.exp(-A * t)), abs=1e-12)


def test_sinusoidal_drive_sticks_only_while_the_voltage_is_below_breakaway():
    ts = 1e-3
    k = np.arange(8000)
    u = 2.0 * FC * np.sin(1.5 * k * ts)
    r = open_loop_response(u, ts)
    rest = r.ydot == 0.0
    stays = rest[:-1] & rest[1:]
    assert stays.sum() > 500  # stuck intervals at the reversals
    assert np.all(np.abs(u[stays]) <= FC)
    breaks = rest[:-1] & (np.abs(u) > FC)
    assert np.all(~rest[1:][breaks])


def test_saturation_at_10_volts():
    r = open_loop_response(np.array([25.0, -30.0, 3.0]), 1e-3)
    assert r.u.tolist() == [10.0, -10.0, 3.0]


# ----------------------------------------------------------------- smooth / bristle models
def test_lugre_and_tanh_models_converge_and_resemble_coulomb():
    ts = 1e-3
    k = np.arange(6000)
    u = 2.0 * FC * np.sin(1.5 * k * ts)
    coul = open_loop_response(u, ts).y
    span = np.ptp(coul)
    for model in ("lugre", "tanh"):
        fine = open_loop_response(u, ts, S.replace(friction_model=model, substeps=200)).y
        default = open_loop_response(u, ts, S.replace(friction_model=model)).y
        assert np.max(np.abs(default - fine)) < 1e-3 * span  # sub-step convergence
        assert np.max(np.abs(fine - coul)) < 0.05 * span  # same physics, smoothed
    # LuGre sticks too: below breakaway it only creeps by the bristle deflection F / sigma0
    creep = open_loop_response(np.full(2000, 0.9 * FC), ts, S.replace(friction_model="lugre")).y
    assert np.max(np.abs(creep)) < 5 * 0.9 * FC / S.lugre_sigma0
