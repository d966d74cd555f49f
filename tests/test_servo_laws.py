"""The control laws of servo.laws run by the compiled loop: each law against an independent
per-sample re-computation from the recorded signals, the remedies, the validation, and the
default path unchanged."""
from __future__ import annotations

import math

import numpy as np
import pytest

from npid_lib.paper.srv02b import K0_PRINTED, K1
from npid_lib.servo.controller import ControllerParams
from npid_lib.servo.laws import LAWS
from npid_lib.servo.loop import simulate, simulate_batch
from npid_lib.servo.metrics import METRIC_KEYS, steady_state_metrics
from npid_lib.theory.design import high_gain_coefficient, paper_design


def _xe(run):
    return np.column_stack([run.ydot_d - run.ydot_meas, run.e_meas, run.int_e])


def _u(xe, k1, K1=K1, K0=K0_PRINTED):
    return np.clip(xe @ K0 + k1 * (xe @ K1), -10, 10)


def test_default_law_is_eqn35_and_named_law_gives_the_same_run():
    a = simulate(freq=2.0, m1=5.0, duration=2.0, noise=True, seed=1)
    b = simulate(freq=2.0, m1=5.0, duration=2.0, noise=True, seed=1, law="smoothed_eqn35")
    assert ControllerParams().law == "smoothed_eqn35" == LAWS[0]
    assert np.array_equal(a.u, b.u) and np.array_equal(a.y, b.y)


def test_switched_eqn17_has_k1_m1_inside_the_sector():
    run = simulate(freq=3.0, m1=5.0, duration=2.0, law="switched_eqn17")
    assert np.array_equal(run.k1, np.where(run.q1_filtered > 0, 5.0, 0.0))
    assert run.u == pytest.approx(_u(_xe(run), run.k1), abs=1e-12)
    q = np.einsum("ij,jk,ik->i", _xe(run), paper_design().Q_k[0], _xe(run))
    assert np.all(q[run.high_gain & (run.q1 > 0)] > 0)  # raw q1 and x~'Q x~ have one sign


def test_phase_rule_eqn3_switches_on_the_sign_of_e_edot():
    run = simulate(freq=3.0, m1=5.0, duration=2.0, law="phase_eqn3")
    xe = _xe(run)
    away = np.sign(xe[:, 1]) == np.sign(xe[:, 0])
    away &= xe[:, 1] != 0
    assert np.array_equal(run.high_gain, away)
    assert run.u == pytest.approx(_u(xe, np.where(away, 5.0, 0.0)), abs=1e-12)


def test_shahruz_schwartz_eqn2_law_and_soft_integral():
    mu, gp, lam = 20.0, 5.0, 10.0
    run = simulate(freq=3.0, duration=2.0, law="shahruz_schwartz_eqn2", ss_mu=mu, ss_g_p=gp, ss_lambda=lam)
    e = run.e_meas
    xi = np.concatenate([[0.0], np.cumsum(run.ts * e / (1 + mu ** 2 * e ** 2))[:-1]])
    assert run.int_e == pytest.approx(xi, abs=1e-12)
    kd, kp, ki = K0_PRINTED
    ed = run.ydot_d - run.ydot_meas
    u = np.clip(kd * ed + (kp + gp * np.exp(lam * np.abs(e))) * e + ki * xi, -10, 10)
    assert run.u == pytest.approx(u, abs=1e-10)
    assert run.k1 == pytest.approx(gp * np.exp(lam * np.abs(e)) / kp, rel=1e-12)


def test_shahruz_schwartz_with_zero_parameters_is_the_linear_pid():
    a = simulate(freq=2.0, duration=2.0, law="shahruz_schwartz_eqn2")
    b = simulate(freq=2.0, duration=2.0)
    assert np.array_equal(a.u, b.u)


def test_linear_high_gain_is_a_K0_choice_with_m1_zero():
    K = (2.778, 6 * 33.33, 100.0)
    run = simulate(freq=3.0, duration=2.0, K0=K, m1=0.0)
    assert not run.high_gain.any()
    assert run.u == pytest.approx(np.clip(_xe(run) @ np.array(K), -10, 10), abs=1e-12)


def test_dead_zone_e_turns_high_gain_off_near_zero_error():
    dz = 0.004
    run = simulate(freq=1.0, m1=5.0, duration=3.0, noise=True, dead_zone_e=dz)
    assert not run.high_gain[np.abs(run.e_meas) < dz].any()
    ref = high_gain_coefficient(run.q1_filtered, 5.0, 0.006)
    outside = np.abs(run.e_meas) >= dz
    assert run.k1[outside] == pytest.approx(ref[outside], abs=1e-12)
    assert run.high_gain[outside].any()


def test_dead_zone_q1_shifts_eqn35():
    dz = 0.006
    run = simulate(freq=2.0, m1=5.0, duration=2.0, dead_zone_q1=dz)
    qe = run.q1_filtered - dz
    assert run.k1 == pytest.approx(np.where(qe > 0, 5.0 * qe / (np.maximum(qe, 0) + 0.006), 0.0), abs=1e-12)


def test_hysteresis_switch_on_above_h_off_at_zero():
    h = 0.006
    run = simulate(freq=1.0, m1=5.0, duration=3.0, noise=True, hysteresis_q1=h)
    on, state = np.empty(run.t.size, bool), False
    for i, q in enumerate(run.q1_filtered):
        state = q > 0 if state else q > h
        on[i] = state
    assert np.array_equal(run.high_gain, on)
    assert not run.high_gain[run.q1_filtered <= 0].any()  # Eqn (17) still holds
    assert (run.high_gain & (run.q1_filtered < h)).any()  # the band is used
    k = high_gain_coefficient(run.q1_filtered, 5.0, 0.006)
    assert run.k1 == pytest.approx(np.where(on, k, 0.0), abs=1e-12)


def test_q0_growth_makes_k1_vanish_at_zero_error():
    g = 0.003
    run = simulate(freq=1.0, m1=5.0, duration=3.0, noise=True, q0_growth_error=g)
    e, q = np.abs(run.e_meas), run.q1_filtered
    q0e = np.where(e < g, 0.006 * g / np.maximum(e, 1e-300), 0.006)
    want = np.where(q > 0, 5.0 * q / (q + q0e), 0.0)
    assert run.k1 == pytest.approx(want, abs=1e-9)
    assert np.all(run.k1[e == 0] == 0)


@pytest.mark.parametrize("law", LAWS)
def test_batch_runs_every_law_like_simulate(law):
    kw = dict(ss_mu=10.0, ss_g_p=2.0, ss_lambda=10.0) if law == "shahruz_schwartz_eqn2" else {}
    b = simulate_batch(m1=[5.0], freq=[1.0, 6.0], duration=5.0, law=law, **kw)
    for k, w in enumerate(b.freq):
        m = steady_state_metrics(simulate(freq=w, m1=5.0, duration=5.0, law=law, **kw))
        for key in METRIC_KEYS:
            assert getattr(b, key)[0, 0, k] == pytest.approx(m[key], rel=1e-9, abs=1e-12)


@pytest.mark.parametrize("kw, name", [
    (dict(law="pid"), "law"), (dict(law=3), "law"), (dict(ss_mu=1.0), "ss_mu"),
    (dict(law="shahruz_schwartz_eqn2", ss_g_p=-1.0), "ss_g_p"),
    (dict(law="phase_eqn3", hysteresis_q1=0.01), "hysteresis_q1"),
    (dict(law="switched_eqn17", q0_growth_error=0.01), "q0_growth_error"),
    (dict(dead_zone_e=-0.1), "dead_zone_e"), (dict(dead_zone_q1=math.nan), "dead_zone_q1"),
    (dict(law="shahruz_schwartz_eqn2", K0=(1.0, 0.0, 1.0)), "K0"),
])
def test_bad_law_settings_name_the_field(kw, name):
    with pytest.raises(ValueError, match=name):
        ControllerParams(**kw)
    with pytest.raises(ValueError, match=name):
        simulate(duration=1.0, **kw)
