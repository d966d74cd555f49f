"""The controller comparison and the chatter remedies: each number against direct simulate runs."""
from __future__ import annotations

import numpy as np
import pytest

from npid_lib.experiments import chatter, controllers
from npid_lib.experiments.choices import SETTLE_S
from npid_lib.paper import published
from npid_lib.servo.controller import ControllerParams
from npid_lib.servo.loop import simulate
from npid_lib.servo.metrics import chatter_index, run_summary, steady_state_metrics, window_start
from npid_lib.theory.linear_high_gain import high_gain_K0
from npid_lib.theory.references import Step

FREQS = (1.0, 7.0, 15.0)


@pytest.fixture(scope="module")
def comparison():
    return controllers.compare_controllers(freq=FREQS)


@pytest.fixture(scope="module")
def study():
    return chatter.chatter_study()


def test_every_controller_is_run(comparison):
    assert [r.name for r in comparison.results] == list(controllers.CONTROLLER_NAMES)
    for name in ("linear_pid", "linear_high_gain_m1_5", "phase_rule_eqn3", "shahruz_schwartz_eqn2",
                 "switched_eqn17", "smoothed_eqn35"):
        assert name in controllers.CONTROLLER_NAMES


@pytest.mark.parametrize("name, kw", [
    ("linear_pid", dict(m1=0.0)),
    ("smoothed_eqn35", dict(m1=5.0)),
    ("linear_high_gain_m1_5", dict(m1=0.0, K0=tuple(high_gain_K0(5.0)))),
])
def test_linear_pid_and_smoothed_eqn35_agree_with_simulate(comparison, name, kw):
    r = comparison.by_name(name)
    for k, w in enumerate(FREQS):
        m = steady_state_metrics(simulate(freq=w, amplitude=0.2, **kw))
        assert r.rms_error_rad[k] == pytest.approx(m["rms_error_rad"], rel=1e-9)
        assert r.rms_command_V[k] == pytest.approx(m["rms_command_V"], rel=1e-9)
        assert r.max_command_V[k] == pytest.approx(m["max_command_V"], rel=1e-9)
    table2 = steady_state_metrics(simulate(freq=1.0, amplitude=0.2, **kw))
    assert r.residual_rad == pytest.approx(table2["residual_rad"], rel=1e-9)
    step = simulate(Step(0.2), duration=3.0, **kw)
    assert r.step_overshoot == pytest.approx(max(0.0, step.y.max() / 0.2 - 1.0), rel=1e-12, abs=1e-15)
    f4 = simulate(freq=1.0, amplitude=0.2, noise=True, seed=0, **kw)
    assert r.chatter_V == pytest.approx(chatter_index(f4.u, window_start(f4.t.size, f4.ts, SETTLE_S, 1.0)), rel=1e-12)


def test_smoothed_eqn35_law_with_m1_zero_is_the_linear_pid(comparison):
    a = simulate(freq=3.0, controller=ControllerParams(m1=0.0, law="smoothed_eqn35"))
    b = simulate(freq=3.0, controller=controllers.controller("linear_pid"))
    assert np.array_equal(a.u, b.u)


def test_the_paper_law_is_the_figure4_npid(comparison):
    from npid_lib.experiments.figure4 import figure4_runs

    f4 = figure4_runs()
    assert comparison.by_name("smoothed_eqn35").chatter_V == pytest.approx(f4.summary["npid"]["chatter_V"], rel=1e-12)
    assert comparison.by_name("linear_pid").chatter_V == pytest.approx(f4.summary["pid"]["chatter_V"], rel=1e-12)


def test_high_gain_trades_error_for_chatter(comparison):
    err = [comparison.by_name(n).rms_error_rad[0] for n in ("linear_pid", "linear_high_gain_m1_1",
                                                             "linear_high_gain_m1_2", "linear_high_gain_m1_5")]
    chat = [comparison.by_name(n).chatter_V for n in ("linear_pid", "linear_high_gain_m1_1",
                                                        "linear_high_gain_m1_2", "linear_high_gain_m1_5")]
    assert np.all(np.diff(err) < 0) and np.all(np.diff(chat) > 0)
    # the smoothed law chatters less than linear high gain of the same peak stiffness
    assert comparison.by_name("smoothed_eqn35").chatter_V < 0.5 * comparison.by_name("linear_high_gain_m1_5").chatter_V


def test_shahruz_schwartz_tuning_meets_its_constraints():
    t = controllers.tune_shahruz_schwartz()
    ctrl = controllers.controller("shahruz_schwartz_eqn2")
    assert {k: getattr(ctrl, k) for k in t.params} == t.params
    run = simulate(Step(0.2), duration=3.0, controller=ctrl)
    assert run.y.max() / 0.2 - 1.0 <= t.overshoot_limit
    assert np.max(np.abs(run.u)) < published.U_SATURATION_V.value
    assert t.itae <= t.pid_itae and 0 < t.feasible <= t.candidates
    # no feasible grid point has a smaller ITAE (checked on the neighbours of the choice)
    for key, values in controllers.SS_GRID.items():
        for v in values:
            p = dict(t.params, **{key: v})
            m = controllers._step_metrics(ControllerParams(law="shahruz_schwartz_eqn2", **p))
            if m["overshoot"] <= t.overshoot_limit and m["max_command_V"] < 10.0:
                assert m["itae"] >= t.itae


def test_unknown_controller_is_named():
    with pytest.raises(ValueError, match="name"):
        controllers.controller("pid")


# ----------------------------------------------------------------- chatter remedies
def test_baseline_is_the_figure4_npid(study):
    f4 = simulate(freq=1.0, amplitude=0.2, m1=5.0, noise=True, seed=0)
    assert study.baseline.chatter_V == pytest.approx(run_summary(f4, SETTLE_S)["chatter_V"], rel=1e-12)
    assert study.baseline.chatter_reduction == 0.0
    assert study.paper_reduction == 0.75


def test_each_remedy_alone_is_its_setting(study):
    rows = {r.name: r for r in study.alone}
    assert set(rows) == set(chatter.REMEDIES + chatter.COMPARISONS)
    run = simulate(freq=1.0, amplitude=0.2, m1=5.0, noise=True, seed=0, hysteresis_q1=0.006)
    c = chatter_index(run.u, run.settings.window_start())
    assert rows["hysteresis_q1"].chatter_V == pytest.approx(c, rel=1e-12)
    assert rows["hysteresis_q1"].chatter_reduction == pytest.approx(1 - c / study.baseline.chatter_V, rel=1e-12)
    # the tachometer beats the differenced potentiometer by far
    assert rows["differenced_velocity"].chatter_V > 10 * study.baseline.chatter_V


def test_chatter_on_a_faster_grid_is_the_1ms_average():
    run = chatter.remedied_run(("sample_rate_4_khz",))
    assert run.ts == pytest.approx(0.25e-3)
    i0 = run.settings.window_start()
    i0 += (-i0) % 4
    u = run.u[i0:]
    u = u[: u.size // 4 * 4].reshape(-1, 4).mean(axis=1)
    assert chatter.chatter_on_grid(run) == pytest.approx(np.sqrt(np.mean(np.diff(u) ** 2)), rel=1e-12)
    with pytest.raises(ValueError, match="grid_s"):
        chatter.chatter_on_grid(run, 0.3e-3)


def test_best_combination_obeys_the_price_limit(study):
    assert len(study.combinations) == 2 ** len(chatter.REMEDIES)
    assert study.best.error_price <= chatter.MAX_ERROR_PRICE
    assert all(r.chatter_reduction <= study.best.chatter_reduction for r in study.combinations
               if r.error_price <= chatter.MAX_ERROR_PRICE)
    assert study.best.chatter_reduction > max(r.chatter_reduction for r in study.alone)


def test_linear_controllers_are_labelled_linear():
    assert controllers.law_label(controllers.controller("linear_pid")) == "linear (K0)"
    assert controllers.law_label(controllers.controller("linear_high_gain_m1_5")) == "linear (K0)"
    assert controllers.law_label(controllers.controller("smoothed_eqn35")) == "smoothed_eqn35"
    assert controllers.law_label(controllers.controller("shahruz_schwartz_eqn2")) == "shahruz_schwartz_eqn2"


def test_matched_error_gain_has_eqn35_figure4_error():
    m = controllers.matched_error_gain()
    assert controllers.MATCH_BRACKET_M1[0] < m.m1 < controllers.MATCH_BRACKET_M1[1]
    run = controllers.figure4_run(ControllerParams(K0=tuple(high_gain_K0(m.m1))))
    e = run_summary(run, SETTLE_S)["rms_error_rad"]
    npid = run_summary(controllers.figure4_run(ControllerParams(m1=5.0)), SETTLE_S)
    assert m.target_rms_error_rad == pytest.approx(npid["rms_error_rad"], rel=1e-12)
    assert e == pytest.approx(m.target_rms_error_rad, rel=2e-3)  # the root find's tolerance on m1
    assert m.linear.figure4_rms_error_rad == pytest.approx(e, rel=1e-12)
    assert m.linear.chatter_V == pytest.approx(run_summary(run, SETTLE_S)["chatter_V"], rel=1e-12)
    assert m.npid.chatter_V < m.linear.chatter_V  # at equal error NPID still chatters less ...
    assert m.linear.chatter_V < 1.5 * m.npid.chatter_V  # ... but by far less than the 4.3x at equal m1


def test_matched_error_bracket_is_checked():
    with pytest.raises(ValueError, match="bracket"):
        controllers.matched_error_gain(bracket=(2.0, 1.0))
    with pytest.raises(ValueError, match="bracket"):
        controllers.matched_error_gain(bracket=(3.0, 5.0))


def test_per_sample_chatter_is_the_runs_own_index(study):
    fast = next(r for r in study.alone if r.name == "sample_rate_4_khz")
    run = chatter.remedied_run(("sample_rate_4_khz",))
    assert fast.chatter_per_sample_V == pytest.approx(chatter_index(run.u, run.settings.window_start()), rel=1e-12)
    assert fast.chatter_per_sample_V > 1.5 * fast.chatter_V  # the 1 ms index averages four samples
    assert study.baseline.chatter_per_sample_V == study.baseline.chatter_V
