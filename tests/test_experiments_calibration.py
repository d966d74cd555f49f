"""Issue 12's calibration: the fit uses PID evidence only, the predictions are the simulator's,
the readings with 0 fitted parameters cannot move the PID, and the defaults stay the Table 1 model."""
from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from npid_lib.experiments import calibration as cal
from npid_lib.experiments import hypotheses as hy
from npid_lib.experiments.calibration_report import calibrate, report_lines
from npid_lib.paper import published
from npid_lib.servo.loop import simulate_batch
from npid_lib.servo.settings import RunSettings


@pytest.fixture(scope="module")
def report():
    return calibrate()


def _pred(report, key):
    return next(p for p in report["predictions"] if p["claim"] == key)


def test_the_table1_model_is_the_simulators_defaults():
    assert cal.model_settings(cal.Model()) == RunSettings()
    assert cal.TABLE1_READINGS == {c: rs[0].name for c, rs in cal.READINGS.items()}


def test_npid_only_choices_cannot_move_the_pid_so_they_are_not_fittable():
    # x_scale and the q1 filter only enter Eqn (35); with m1 = 0 every reading gives the same PID, bit for bit
    for choice in cal.NPID_ONLY_CHOICES:
        pid = set()
        for r in cal.READINGS[choice]:
            b = simulate_batch(m1=(0.0,), settings=cal.model_settings(cal.Model(((choice, r.name),))))
            pid.add((b.residual_rad.tobytes(), b.rms_error_rad.tobytes(), b.max_command_V.tobytes()))
            assert r.fitted_parameters == 0
        assert len(pid) == 1, choice
    m = cal.Model((("units", "adc_counts"), ("q1_filter", "none"), ("friction", "fitted")))
    assert cal.pid_view(m) == cal.Model((("friction", "fitted"),))


def test_the_fit_hits_the_pid_row_and_nothing_else_was_fitted():
    m = cal.calibrated_model()
    assert m.fitted_parameters == 1
    assert cal.pid_residual(m) == pytest.approx(published.TABLE2_RESIDUAL_RAD.value[0], rel=1.5e-2)  # stick-slip jumps
    assert cal.FRICTION_BRACKET[0] < m.coulomb_scale < cal.FRICTION_BRACKET[1]
    assert [c.key for c in cal.FIT_CLAIMS] == ["table2_m1_0"]  # the only fit target is PID-only
    assert all("m1_0" not in c.key for c in cal.NPID_CLAIMS)


def test_a_prediction_recomputed_through_simulate_batch_equals_calibrates(report):
    s = cal.calibrated_settings()
    b = simulate_batch(m1=(0.0, 5.0), freq=(cal.TABLE2_FREQ_RAD_S,), settings=s)
    assert _pred(report, "table2_m1_5")["predicted"] == b.residual_rad[1, 0, 0]
    ratio = b.max_command_V[1, 0, 0] / b.max_command_V[0, 0, 0]
    assert _pred(report, "figure7_peak_ratio_m1_5")["predicted"] == ratio
    g = simulate_batch(m1=(0.0, 5.0), freq=tuple(float(w) for w in range(1, 16)), settings=s)
    red = 20 * np.log10(g.rms_error_rad[0, 0] / g.rms_error_rad[1, 0])
    assert _pred(report, "figure5_max_reduction_db")["predicted"] == pytest.approx(red.max(), abs=1e-12)


def test_calibrated_readings_are_the_winner_and_defaults_are_not_changed(report):
    assert report["calibrated_readings_are_winner"] is True
    assert report["model"] == cal.calibrated_model().name
    assert report["defaults_changed"] is False
    assert RunSettings().controller.x_scale == (1.0, 1.0, 1.0) and RunSettings().noise is False


def test_report_keys_and_errors(report):
    assert set(report["fitted"]) == {"coulomb_torque_Nm"}
    assert report["fitted_parameters"] == len(report["fitted"]) <= 3
    keys = [p["claim"] for p in report["predictions"]]
    assert {"table2_m1_1", "table2_m1_2", "table2_m1_5", "figure5_max_reduction_db"} <= set(keys)
    for p in report["predictions"]:
        c = cal.CLAIMS[p["claim"]]
        assert p["error_unit"] in ("relative", "dB")
        want = p["predicted"] - p["paper"] if p["error_unit"] == "dB" else (p["predicted"] - p["paper"]) / p["paper"]
        assert p["error"] == pytest.approx(want)
        assert p["met"] == c.met(p["predicted"])
        assert p["band_low"] <= p["predicted"] * (1 + 1e-9) and p["band_high"] >= p["predicted"] * (1 - 1e-9)
    assert report["predictions"][0]["paper"] == published.TABLE2_RESIDUAL_RAD.value[1]
    lines = report_lines(report)
    assert lines[0].startswith("winner: ") and any(line.startswith("hypothesis table") for line in lines)


def test_hypothesis_counts_knobs_against_claims(report):
    rows = report["hypotheses"]
    assert rows[0]["name"] == "table1" and rows[0]["fitted_parameters"] == 0
    for r in rows:
        # a fitted PID claim is met by construction: it is not counted as evidence
        assert r["claims_total"] == len(cal.CLAIMS) - r["fitted_parameters"]
        assert 0 <= r["claims_met"] <= r["claims_total"]
        assert len(r["broken"]) == r["claims_total"] - r["claims_met"]
    alone = {r["name"] for r in rows if r["kind"] == "alone"}
    for c, rs in cal.READINGS.items():
        for rd in rs[1:]:
            assert f"{c}={rd.name}" in alone
    best = max(r["claims_met"] for r in rows)
    assert _winner_row(report)["claims_met"] == best


def _winner_row(report):
    return next(r for r in report["hypotheses"] if r["name"] == report["model"])


def test_incompatibilities_and_held_out_check(report):
    inc = report["incompatibilities"]
    assert inc["exclusive"]["units"] == ["rad", "degrees", "sensor_volts", "adc_counts"]
    assert set(inc["never_met"]) <= {c.key for c in cal.NPID_CLAIMS}
    assert {h["held_out"] for h in report["held_out"]} == set(hy.CLAIM_GROUPS)
    assert report["hypotheses_tried"] >= len(report["hypotheses"])


def test_claim_semantics():
    within = cal.Claim("x", 10.0, "relative", 0.25, "s")
    assert within.met(12.5) and not within.met(12.6) and within.error(12.0) == pytest.approx(0.2)
    db = cal.Claim("y", 15.0, "dB", 2.0, "s")
    assert db.met(13.0) and not db.met(12.9) and db.error(14.0) == -1.0
    below = cal.Claim("z", 1.0, "relative", 0.0, "s", sense="below")
    assert below.met(0.99) and not below.met(1.0)


def test_bad_readings_name_the_parameter():
    with pytest.raises(ValueError, match="choice"):
        cal.reading("colour", "red")
    with pytest.raises(ValueError, match="units: expected one of"):
        cal.Model((("units", "furlongs"),))
    with pytest.raises(ValueError, match="readings: unknown choice"):
        cal.Model((("colour", "red"),))


def test_profile_refits_the_friction_at_every_point():
    win = cal.outcome(cal.Model(cal.CALIBRATED_READINGS))
    band = hy.profile(win)
    for p in band.points:
        # the residual jumps with stick-slip events, so the root is good to about 1 %
        assert p.values["table2_m1_0"] == pytest.approx(published.TABLE2_RESIDUAL_RAD.value[0], rel=1.5e-2)
    assert {p.model.static_ratio for p in band.points} >= set(hy.PROFILE_STATIC_RATIOS)
    assert band.coulomb_scale[0] <= win.model.coulomb_scale <= band.coulomb_scale[1]


def test_calibrated_settings_take_flat_changes():
    s = cal.calibrated_settings(m1=5.0, freq=2.0)
    assert s.m1 == 5.0 and s.freq == 2.0 and s.noise is True
    assert s.controller.x_scale == pytest.approx((1 / s.servo.tach_lsb, 1 / s.servo.pot_lsb, 1 / s.servo.pot_lsb))
    assert s.servo.coulomb_torque == pytest.approx(0.015 * cal.calibrated_model().coulomb_scale)
    assert math.isclose(replace(cal.calibrated_model(), coulomb_scale=1.0).coulomb_scale, 1.0)


def test_measured_error_reading_is_the_residual_of_what_the_potentiometer_saw():
    from npid_lib.servo.loop import simulate
    from npid_lib.servo.metrics import residual, steady_state_metrics

    m = cal.Model((("noise", "one_lsb"), ("table2_signal", "measured_error")))
    got = cal.table2_residuals(m, m1=(0.0, 5.0))
    s = cal.model_settings(m)
    for m1, value in zip((0.0, 5.0), got):
        run = simulate(settings=s, m1=m1, freq=cal.TABLE2_FREQ_RAD_S)
        i0 = s.replace(freq=cal.TABLE2_FREQ_RAD_S).window_start()
        assert value == residual(run.t[i0:], run.e_meas[i0:], cal.TABLE2_FREQ_RAD_S)
        assert value != steady_state_metrics(run)["residual_rad"]  # the true error's differs
    true = cal.table2_residuals(cal.Model((("noise", "one_lsb"),)), m1=(0.0, 5.0))
    b = simulate_batch(m1=(0.0, 5.0), freq=(cal.TABLE2_FREQ_RAD_S,), settings=s)
    assert true == [float(v) for v in b.residual_rad[:, 0, 0]]


def test_each_npid_claim_is_labelled_selected_on_or_predicted(report):
    # a claim is predicted only if leaving its group out of the selection picks the same model
    checks = {h["held_out"]: h for h in report["held_out"]}
    for p in report["predictions"]:
        assert p["status"] in ("predicted", "selected_on")
        group = next(g for g, keys in hy.CLAIM_GROUPS.items() if p["claim"] in keys)
        assert (p["status"] == "predicted") == checks[group]["same_as_winner"]
    assert all(t["status"] == "fitted" for t in report["fit_targets"])
    status = {p["claim"]: p["status"] for p in report["predictions"]}
    # what notebook 14 says: the units are chosen on Figure 5, the noise on Figure 7, Table 2 is held out
    assert {status[k] for k in hy.CLAIM_GROUPS["figure5"]} == {"selected_on"}
    assert status["figure7_peak_ratio_m1_5"] == "selected_on"
    assert {status[k] for k in hy.CLAIM_GROUPS["table2"]} == {"predicted"}
    sel = report["knobs"]["selected"]
    assert "figure5" in sel["units=adc_counts"]["on"] and "figure7" in sel["noise=one_lsb"]["on"]
    assert report["knobs"]["selected_count"] == sum(not v["table1_prior"] for v in sel.values())


def test_the_tie_and_its_rule(report):
    tied = report["tie"]["rows"]
    assert tied[0]["name"] == report["model"] and len(tied) >= 2
    for t in tied:
        assert t["claims_met"] == tied[0]["claims_met"]
        assert t["error_over_tolerance"] == pytest.approx(sum(t["by_group"].values()))
    keys = [(t["readings_changed"], t["error_over_tolerance"]) for t in tied]
    assert keys == sorted(keys)
    every = report["hypotheses_every"]
    assert len(every) == report["hypotheses_tried"] and every[:len(report["hypotheses"])] == report["hypotheses"]


def test_units_are_a_grid_over_q0():
    q = cal.units_as_q0()
    assert q["rad"] == (0.006, 0.006)
    assert q["degrees"][0] == pytest.approx(0.006 * math.pi / 180)
    assert q["adc_counts"][0] == pytest.approx(0.006 * cal._SERVO.pot_lsb)


def test_report_lines_are_never_over_the_width(report):
    from npid_lib.experiments.calibration_report import WIDTH

    lines = report_lines(report)
    assert max(len(line) for line in lines) <= WIDTH
    text = "\n".join(lines)
    for h in report["hypotheses"]:  # every broken claim is printed, none cut off
        assert h["name"] in text
    assert "selected on" in text and "predicted" in text and "tie:" in text
