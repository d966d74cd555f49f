"""The closed loop on the simulated servo: validation against python-control, the continuous
design's sensitivity, an independent friction reference, the metrics and the Figure 5 trends."""
from __future__ import annotations

import math

import control
import numpy as np
import pytest

from npid_lib.servo.controller import ControllerParams
from npid_lib.theory.design import high_gain_coefficient
from npid_lib.theory.references import ArrayReference, Sinusoid, Step
from npid_lib.servo.plant import ServoParams
from npid_lib.servo.loop import simulate, simulate_batch
from npid_lib.servo.metrics import METRIC_KEYS, steady_state_metrics
from npid_lib.paper.srv02b import K0_PRINTED, K1, state_space
from npid_lib.theory.design import paper_design
from servo_reference import reference_interval

KD, KP, KI = K0_PRINTED
IDEAL = dict(friction=False, quantization=False)


def sampled_pid_loop(ts: float, delay: int = 0) -> control.StateSpace:
    """The sampled PID loop as a python-control system: inputs [ydot_d, y_d], outputs [y, u].

    ZOH plant from control.c2d; controller u_k = kd (ydot_d - ydot) + kp (y_d - y) + ki z_k with
    z_{k+1} = z_k + ts e_k; with delay = 1 the plant receives u_{k-1} (one more state).
    """
    pd = control.c2d(state_space(), ts, method="zoh")
    Ad, Bd = np.asarray(pd.A), np.asarray(pd.B)
    Kx = np.array([[KD, KP, 0.0]])
    Kr = np.array([[KD, KP]])
    Cy = np.array([[0.0, 1.0, 0.0]])
    if delay == 0:
        A = np.block([[Ad - Bd @ Kx, Bd * KI], [-ts * Cy, np.ones((1, 1))]])
        B = np.vstack([Bd @ Kr, [[0.0, ts]]])
        C = np.vstack([np.hstack([Cy, [[0.0]]]), np.hstack([-Kx, [[KI]]])])
        D = np.vstack([[0.0, 0.0], Kr])
    else:  # state [x, z, u_prev]
        A = np.block([[Ad, np.zeros((3, 1)), Bd], [-ts * Cy, np.ones((1, 1)), np.zeros((1, 1))],
                      [-Kx, np.full((1, 1), KI), np.zeros((1, 1))]])
        B = np.vstack([np.zeros((3, 2)), [[0.0, ts]], Kr])
        C = np.vstack([np.hstack([Cy, [[0.0, 0.0]]]), np.hstack([-Kx, [[KI, 0.0]]])])
        D = np.vstack([[0.0, 0.0], Kr])
    return control.ss(A, B, C, D, dt=ts)


@pytest.mark.parametrize("delay", [0, 1])
@pytest.mark.parametrize("ref", [Sinusoid(0.2, 3.0), Step(0.1, 0.05)])
def test_linear_run_matches_python_control_to_1e9(ref, delay):
    ts = 1e-3
    run = simulate(ref, duration=4.0, ts=ts, m1=0.0, delay_samples=delay, **IDEAL)
    assert np.max(np.abs(run.u)) < 10.0  # unsaturated: the loop is linear
    resp = control.forced_response(sampled_pid_loop(ts, delay), T=run.t, U=np.vstack([run.ydot_d, run.y_d]))
    y_pc, u_pc = resp.outputs
    assert np.max(np.abs(run.y - y_pc)) < 1e-9  # rad
    assert np.max(np.abs(run.u - u_pc)) < 1e-9  # V


def test_steady_state_error_matches_continuous_sensitivity():
    s = control.tf("s")
    G = control.tf(state_space())
    C = KD * s + KP + KI / s
    S = control.feedback(1, C * G)
    for w in (1.0, 2.0, 3.0):
        run = simulate(freq=w, amplitude=0.2, duration=20.0, m1=0.0, **IDEAL)
        keep = run.t >= 10.0
        t, e = run.t[keep], run.e[keep]
        basis = np.column_stack([np.sin(w * t), np.cos(w * t)])
        a, b = np.linalg.lstsq(basis, e, rcond=None)[0]
        gain = math.hypot(a, b) / 0.2
        expect = abs(complex(S(1j * w)))
        # 1 kHz sampling: the half-sample hold delay and the rectangle integrator shift |S| by
        # 0.02 % (1 rad/s) to 0.1 % (3 rad/s); the stated tolerance is 0.5 %
        assert gain == pytest.approx(expect, rel=0.005)


# ----------------------------------------------------------------- friction reference
def _reference_closed_loop(w, m1, duration, ts):
    """Independent closed loop: design.q1 / high_gain_coefficient + solve_ivp plant with events."""
    d = paper_design()
    fc = ServoParams().coulomb_V
    a, b = ServoParams().a0, ServoParams().b
    alpha = -math.expm1(-ts / 0.01)
    n = int(round(duration / ts))
    t = ts * np.arange(n)
    ref = Sinusoid(0.2, w)
    ydd, yd, _ = ref.states(t)
    x = [0.0, 0.0, 0.0]
    z, q1f = 0.0, 0.0
    ys, us = np.empty(n), np.empty(n)
    for k in range(n):
        v, y, iy = x
        ys[k] = y
        xe = np.array([ydd[k] - v, yd[k] - y, z])
        q1f += alpha * (float(d.q1(xe)) - q1f)
        k1 = float(high_gain_coefficient(q1f, m1, 0.006))
        u = float(np.clip((K0_PRINTED + k1 * K1) @ xe, -10, 10))
        us[k] = u
        z += ts * xe[1]
        x = list(reference_interval((v, y, iy), u, ts, fc, fc, a, b))
    return ys, us


@pytest.mark.parametrize("m1", [0.0, 5.0])
def test_friction_run_matches_event_driven_solve_ivp(m1):
    run = simulate(freq=2.0, duration=1.5, m1=m1, friction=True, quantization=False)
    ys, us = _reference_closed_loop(2.0, m1, 1.5, 1e-3)
    assert run.stuck.sum() > 20  # the run does stick
    assert np.max(np.abs(run.y - ys)) < 1e-9  # rad
    assert np.max(np.abs(run.u - us)) < 1e-7  # V


# ----------------------------------------------------------------- sensors, delay, controller
def test_quantized_readings_are_adc_levels_within_half_a_level():
    run = simulate(freq=5.0, m1=2.0, duration=2.0)
    servo = run.servo
    lev = run.y_meas / servo.pot_lsb
    assert np.max(np.abs(lev - np.round(lev))) < 1e-9
    assert np.max(np.abs(run.y_meas - run.y)) <= servo.pot_lsb / 2 + 1e-15
    assert np.max(np.abs(run.ydot_meas - run.ydot)) <= servo.tach_lsb / 2 + 1e-15


def test_noise_is_seeded():
    a = simulate(freq=2.0, m1=1.0, duration=1.0, noise=True, seed=3)
    b = simulate(freq=2.0, m1=1.0, duration=1.0, noise=True, seed=3)
    c = simulate(freq=2.0, m1=1.0, duration=1.0, noise=True, seed=4)
    assert np.array_equal(a.y, b.y) and not np.array_equal(a.y, c.y)


def test_one_sample_delay_applies_each_command_one_sample_later():
    run = simulate(freq=2.0, m1=5.0, duration=1.0, delay_samples=1)
    assert run.u_applied[0] == 0.0
    assert np.array_equal(run.u_applied[1:], run.u[:-1])


def test_controller_signals_follow_eqn_35():
    run = simulate(freq=3.0, m1=5.0, duration=2.0)
    d = paper_design()
    xe = np.column_stack([run.ydot_d - run.ydot_meas, run.e_meas, run.int_e])
    assert run.q1 == pytest.approx(d.q1(xe), abs=1e-12)
    assert run.k1 == pytest.approx(high_gain_coefficient(run.q1_filtered, 5.0, 0.006), abs=1e-12)
    assert np.array_equal(run.high_gain, run.k1 > 0)
    assert np.all(np.abs(run.u) <= 10.0)


def test_m1_zero_is_the_linear_pid():
    run = simulate(freq=3.0, m1=0.0, duration=2.0)
    assert not run.high_gain.any() and run.in_sector.any()
    xe = np.column_stack([run.ydot_d - run.ydot_meas, run.e_meas, run.int_e])
    assert run.u == pytest.approx(np.clip(xe @ K0_PRINTED, -10, 10), abs=1e-12)


def test_saturation_holds_commands_at_10_volts():
    run = simulate(Step(2.0), m1=5.0, duration=1.0)
    assert np.max(np.abs(run.u)) == 10.0


# ----------------------------------------------------------------- references
def test_references_give_exact_desired_states():
    t = np.linspace(0, 3, 3001)
    ydd, yd, Yd = Sinusoid(0.2, 4.0, phase=0.3, offset=0.05).states(t)
    assert yd == pytest.approx(0.05 + 0.2 * np.sin(4 * t + 0.3))
    assert ydd == pytest.approx(0.8 * np.cos(4 * t + 0.3))
    assert Yd[0] == 0.0 and np.gradient(Yd, t)[1:-1] == pytest.approx(yd[1:-1], abs=1e-5)
    ydd, yd, Yd = Step(0.1, 1.0).states(t)
    assert np.all(ydd == 0) and yd[t < 1].max() == 0 and yd[t >= 1].min() == 0.1
    assert Yd[-1] == pytest.approx(0.2)
    r = ArrayReference([0, 1, 2], [0, 1, 0])
    ydd, yd, Yd = r.states(np.array([0.5, 1.5, 2.0, 3.0]))
    assert yd.tolist() == [0.5, 0.5, 0.0, 0.0]
    assert ydd.tolist() == [1.0, -1.0, -1.0, 0.0]
    assert Yd == pytest.approx([0.125, 0.875, 1.0, 1.0])


@pytest.mark.parametrize("kw, name", [
    (dict(duration=-1.0), "duration"), (dict(ts=0.0), "ts"), (dict(ts=7e-4), "ts"), (dict(q0=0.0), "q0"),
    (dict(m1=-1.0), "m1"), (dict(freq=0.0), "freq"), (dict(amplitude=-0.1), "amplitude"),
    (dict(delay_samples=-1), "delay_samples"), (dict(u_max=0.0), "u_max"), (dict(noise=True, seed=-2), "seed"),
])
def test_bad_settings_name_the_parameter(kw, name):
    with pytest.raises(ValueError, match=name):
        simulate(**kw)


# ----------------------------------------------------------------- metrics and grid
def test_metrics_of_a_pure_sinusoid_error():
    run = simulate(freq=2.0, m1=1.0, duration=10.0)
    m = steady_state_metrics(run)
    assert tuple(m) == METRIC_KEYS
    assert 0 < m["residual_rad"] < m["rms_error_rad"]
    assert m["max_command_V"] <= 10.0
    # replace the error by an exact sinusoid plus offset: residual vanishes
    run.e = 0.01 * np.sin(2.0 * run.t + 0.4) + 0.002
    assert steady_state_metrics(run)["residual_rad"] < 1e-12
    assert steady_state_metrics(run)["rms_error_rad"] == pytest.approx(math.sqrt(0.01 ** 2 / 2 + 0.002 ** 2), rel=1e-3)


def test_batch_equals_single_runs():
    b = simulate_batch(m1=[0.0, 2.0], q0=[0.006, 0.02], freq=[1.0, 7.0], duration=8.0, noise=True, seed=2)
    assert b.rms_error_rad.shape == (2, 2, 2)
    for i, m1 in enumerate(b.m1):
        for j, q0 in enumerate(b.q0):
            for k, w in enumerate(b.freq):
                m = steady_state_metrics(simulate(freq=w, m1=m1, q0=q0, duration=8.0, noise=True, seed=2))
                for key in METRIC_KEYS:
                    assert getattr(b, key)[i, j, k] == pytest.approx(m[key], rel=1e-9, abs=1e-12)


def test_figure5_trends_with_the_default_servo():
    b = simulate_batch()  # Figure 5: amplitude 0.2 rad, 1..15 rad/s, m1 in {0, 1, 2, 5}, q0 = 0.006
    err = b.rms_error_rad[:, 0, :]
    assert np.all(np.diff(err, axis=0) < 0)  # RMS error falls with m1 at every frequency
    assert np.all(b.max_command_V <= 10.0)
    res = b.residual_rad[:, 0, :]
    # the friction residual (Table 2) falls with every step of m1 at 1-3 rad/s; at 4-5 rad/s
    # m1 = 1 and 2 are level (within 3 %), and m1 = 5 stays below PID up to 5 rad/s
    low = b.freq <= 3.0
    assert np.all(np.diff(res[:, low], axis=0) < 0)
    mid = b.freq <= 5.0
    assert np.all(res[3, mid] < 0.7 * res[0, mid])
    # without friction the low-frequency residual is an order of magnitude smaller: it is friction's
    nf = simulate_batch(m1=[0.0], freq=[1.0, 2.0], friction=False)
    assert np.all(nf.residual_rad[0, 0] < 0.2 * res[0, :2])


def test_lugre_servo_in_the_loop_gives_the_same_picture():
    lugre = ServoParams(friction_model="lugre")
    pid = steady_state_metrics(simulate(freq=2.0, m1=0.0, servo=lugre))
    npid = steady_state_metrics(simulate(freq=2.0, m1=5.0, servo=lugre))
    coulomb = steady_state_metrics(simulate(freq=2.0, m1=0.0))
    assert npid["rms_error_rad"] < 0.7 * pid["rms_error_rad"]
    assert npid["residual_rad"] < 0.7 * pid["residual_rad"]
    assert pid["rms_error_rad"] == pytest.approx(coulomb["rms_error_rad"], rel=0.15)


def test_runs_that_cannot_mean_anything_are_refused():
    from npid_lib.servo.settings import MAX_SAMPLES

    with pytest.raises(ValueError, match=r"duration: expected at most \d+ samples"):
        simulate(duration=(MAX_SAMPLES + 1) * 1e-3)
    with pytest.raises(ValueError, match=r"freq: expected a reference frequency below the Nyquist limit pi/ts"):
        simulate(freq=4000.0, duration=1.0)
    with pytest.raises(ValueError, match=r"freq: expected a reference frequency below the Nyquist limit"):
        simulate_batch(m1=(0.0,), freq=(1.0, 4000.0), duration=4.0)
    with pytest.raises(ValueError, match=r"delay_samples: expected fewer delay samples than the run has \(1000\)"):
        simulate(duration=1.0, delay_samples=1000)
