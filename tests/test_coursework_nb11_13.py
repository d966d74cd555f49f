"""Exercises of notebooks 11-13: each expected answer against an independent computation, the
check's verdicts on the solution and on plausible wrong answers, and no answer in any message.

The independent computations avoid the code path of ``npid_lib.coursework.nbNN``: direct
``simulate`` runs and ``steady_state_metrics`` instead of ``table2`` or ``LiveSweep``, scipy's
Lyapunov solver instead of ``NPIDDesign.P``, closed forms instead of sympy's ``solve``.
"""
from __future__ import annotations

import re

import numpy as np
import pytest
import scipy.linalg
import sympy as sp

from npid_lib.coursework import check, nb11, nb12, nb13
from npid_lib.coursework.feedback import exercise
from npid_lib.experiments.choices import M1_VALUES, SETTLE_S, TABLE2_AMPLITUDE_RAD, TABLE2_FREQ_RAD_S
from npid_lib.experiments.live_sweep import SweepSetting
from npid_lib.paper import published
from npid_lib.servo.loop import simulate
from npid_lib.servo.metrics import run_summary, steady_state_metrics
from npid_lib.servo.plant import ServoParams
from npid_lib.theory import sectors
from npid_lib.theory.design import high_gain_coefficient, paper_design

ALL = [e.id for m in (nb11, nb12, nb13) for e in m.EXERCISES]


def _verdict(capsys, exercise_id, answer) -> tuple[bool, str]:
    ok = check(exercise_id, answer)
    return ok, capsys.readouterr().out


def _forms(value) -> list[str]:
    """How a student might print ``value``: the forms a message must never contain."""
    if isinstance(value, str):
        return [value]
    if isinstance(value, sp.Basic):
        return [str(value), sp.latex(value)]
    v = float(value)
    forms = [repr(v), f"{v:.4g}", f"{v:.3g}", f"{v:.6f}"]
    if abs(v) >= 0.1:
        forms += [f"{v:.3f}", f"{v:.4f}", f"{v:.2f}"]
    return forms


def _assert_no_answer(out: str, value) -> None:
    for form in _forms(value):
        if isinstance(value, str):
            assert not re.search(rf"\b{re.escape(form)}\b", out), f"{form!r} in {out!r}"
        else:
            assert form not in out, f"{form!r} in {out!r}"


# ----------------------------------------------------------------------------- independent answers
def _pid_residual_direct(coulomb_torque: float, servo: ServoParams | None = None, m1: float = 0.0) -> float:
    servo = (servo or ServoParams()).replace(coulomb_torque=coulomb_torque)
    run = simulate(freq=TABLE2_FREQ_RAD_S, amplitude=TABLE2_AMPLITUDE_RAD, m1=m1, servo=servo)
    return steady_state_metrics(run, settle=SETTLE_S)["residual_rad"]


def _sweep_direct(**setting) -> tuple[dict, dict]:
    """(NPID, PID) run_summary of direct runs at a live-sweep setting."""
    s = SweepSetting(**setting)
    npid = run_summary(simulate(settings=s.run_settings()))
    return npid, run_summary(simulate(settings=s.with_m1(0.0).run_settings()))


def test_11_1_residual_is_the_square_wave_minus_its_fundamental():
    # the sinusoid and offset are removed exactly; of the square wave of height h only its
    # harmonics are left: RMS h sqrt(1 - 8/pi^2) (sampling makes it agree to about 1e-4)
    h = nb11.SIGNAL_SQUARE_RAD
    assert exercise("11.1").expected() == pytest.approx(h * np.sqrt(1 - 8 / np.pi ** 2), rel=1e-3)
    t, e = nb11.signal()
    basis = np.column_stack([np.sin(t), np.cos(t), np.ones_like(t)])
    coef = np.linalg.lstsq(basis, e, rcond=None)[0]
    assert exercise("11.1").expected() == pytest.approx(np.sqrt(np.mean((e - basis @ coef) ** 2)), rel=1e-9)


def test_11_2_doubling_friction_from_direct_runs():
    c = ServoParams().coulomb_torque
    r1, r2 = _pid_residual_direct(c), _pid_residual_direct(2 * c)
    assert r1 < r2
    assert exercise("11.2").expected() == ("more" if r2 > 2 * r1 else "less")


def test_11_3_scale_reproduces_the_paper_pid_residual():
    scale = exercise("11.3").expected()
    target = published.TABLE2_RESIDUAL_RAD.value[0]
    c = ServoParams().coulomb_torque
    # the residual is not smooth in the scale at the 0.05 % level: the root is where it crosses
    assert _pid_residual_direct(scale * c) == pytest.approx(target, rel=1e-3)
    # section 6's row at three times Table 1's friction is 15.38 mrad: the root is near 3
    assert 2.9 < scale < 3.1


def test_11_4_ordering_with_smooth_friction_from_direct_runs():
    for model in nb11.SMOOTH_MODELS:
        servo = ServoParams().replace(friction_model=model)
        r = [_pid_residual_direct(servo.coulomb_torque, servo, m1) for m1 in M1_VALUES]
        assert np.all(np.diff(r) < 0), (model, r)
    assert exercise("11.4").expected() == "yes"


def test_12_1_ratio_from_direct_runs():
    npid, pid = _sweep_direct(m1=nb12.RATIO_M1, freq=nb12.RATIO_FREQ_RAD_S)
    ratio = npid["rms_error_rad"] / pid["rms_error_rad"]
    assert exercise("12.1").expected() == pytest.approx(ratio, rel=1e-12)


def test_12_2_and_12_3_chatter_from_direct_runs():
    default, _ = _sweep_direct()
    wide, _ = _sweep_direct(q0=nb12.RAISED_Q0)
    ideal, _ = _sweep_direct(quantization=False)
    assert exercise("12.2").expected() == ("lowers" if wide["chatter_V"] < default["chatter_V"] else "raises")
    assert exercise("12.3").expected() == pytest.approx(ideal["chatter_V"] / default["chatter_V"], rel=1e-12)


def test_12_4_ratio_without_friction_from_direct_runs():
    npid, pid = _sweep_direct(friction=False)
    ratio = npid["rms_error_rad"] / pid["rms_error_rad"]
    assert exercise("12.4").expected() == pytest.approx(ratio, rel=1e-12)
    assert 0.85 < ratio < 1.0  # notebooks 11 and 12: an 8 % cut at 1 rad/s without friction


def test_12_5_expression_gives_the_fraction_in_eqn_35():
    q0, f = sp.symbols("q0 f", positive=True)
    q1 = exercise("12.5").expected()
    for q0_v, f_v, m1 in ((0.006, 0.5, 5.0), (0.02, 0.3, 2.0), (1e-3, 0.9, 1.0)):
        q1_v = float(q1.subs({q0: q0_v, f: f_v}))
        assert float(high_gain_coefficient(q1_v, m1, q0_v)) == pytest.approx(f_v * m1, rel=1e-12)


def test_13_1_cpb_from_scipy_lyapunov():
    d = paper_design()
    A_L = d.A - d.B @ d.K0
    P = scipy.linalg.solve_continuous_lyapunov(A_L.T, -np.diag(nb13.Q_L_DIAGONAL))
    assert exercise("13.1").expected() == pytest.approx((d.C @ P @ d.B).item(), rel=1e-9)


def test_13_2_rest_axis_on_the_boundary_for_velocity_k1():
    d = paper_design(K_high=[list(nb13.K1_VELOCITY)])
    for e in (0.1, -0.1):
        x = np.array([0.0, e, 0.0])
        assert abs(float(x @ d.Q_k[0] @ x)) < 1e-15  # K1 x = 0 there: q1 = 0, no high gain
    assert exercise("13.2").expected() == "no"
    assert sectors.rest_axis_in_sector(paper_design())  # the paper's K1: yes


def test_13_3_fraction_from_the_angle():
    d = paper_design(K_high=[list(nb13.K1_TILTED)])
    pb, k1 = (d.P @ d.B).ravel(), np.asarray(nb13.K1_TILTED)
    angle = np.arccos(pb @ k1 / np.linalg.norm(pb) / np.linalg.norm(k1))
    assert exercise("13.3").expected() == pytest.approx(1 - angle / np.pi, rel=1e-9)


def test_13_4_time_to_arrive_matches_the_design_lines():
    kv, kp = sp.symbols("k_v k_p", positive=True)
    expr = exercise("13.4").expected()
    value = float(expr.subs({kv: nb13.K1_TILTED[0], kp: nb13.K1_TILTED[1]}))
    lines = paper_design(K_high=[list(nb13.K1_TILTED)]).time_to_arrive()
    assert min(abs(t - value) for t in lines) < 1e-9


# ----------------------------------------------------------------------------- verdicts and messages
def _wrong_answers(ex) -> list:
    value = ex.expected()
    if ex.kind == "choice":
        return [c for c in ex.choices if c != value]
    if ex.kind == "expression":
        return [2 * value, -value, 1 / value]
    v = float(value)
    return [2 * v, v / 2, -v] + ([1 / v] if abs(abs(v) - 1) > 0.05 else [])


@pytest.mark.parametrize("exercise_id", ALL)
def test_check_right_and_not_yet_never_printing_the_answer(exercise_id, capsys):
    ex = exercise(exercise_id)
    value = ex.expected()
    ok, out = _verdict(capsys, exercise_id, value)
    assert ok and out.strip() == f"Exercise {exercise_id}: right."
    for wrong in _wrong_answers(ex):
        ok, out = _verdict(capsys, exercise_id, wrong)
        assert not ok, (exercise_id, wrong)
        assert f"Exercise {exercise_id}: not yet" in out and "Hint:" in out
        _assert_no_answer(out, value)


def test_expression_answers_in_the_symbols_the_notebooks_name(capsys):
    q0, f = sp.symbols("q0 f", positive=True)
    assert _verdict(capsys, "12.5", q0 * f / (1 - f))[0]
    assert not _verdict(capsys, "12.5", q0 * (1 - f) / f)[0]
    kv, kp = sp.symbols("k_v k_p", positive=True)
    assert _verdict(capsys, "13.4", kv / kp)[0]
    assert not _verdict(capsys, "13.4", kp / kv)[0]


def test_number_tolerances_accept_a_coarser_root_for_11_3(capsys):
    # 11.3 asks for three significant figures
    scale = exercise("11.3").expected()
    assert _verdict(capsys, "11.3", float(f"{scale:.3g}"))[0]
    assert not _verdict(capsys, "11.3", float(f"{scale:.3g}") + 0.02)[0]
