"""``python -m npid_lib compare``: the JSON keys, agreement with simulate, bad flags (exit 2)."""
from __future__ import annotations

import json
import subprocess
import sys

import pytest

from npid_lib.servo.loop import simulate
from npid_lib.servo.metrics import steady_state_metrics
from npid_lib.theory.linear_high_gain import high_gain_K0

CONTROLLER_KEYS = {"name", "frequency_rad_s", "rms_error_rad", "rms_command_V", "max_command_V", "chatter_V",
                   "step_overshoot", "residual_rad"}
REMEDY_KEYS = {"name", "chatter_V", "chatter_reduction", "rms_error_rad"}


def _run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "npid_lib", "compare", *args], capture_output=True, text=True,
                          timeout=300)


@pytest.fixture(scope="module")
def out():
    p = _run("--json")
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout)


def test_json_has_the_issue_keys(out):
    names = [c["name"] for c in out["controllers"]]
    for n in ("linear_pid", "linear_high_gain_m1_5", "phase_rule_eqn3", "shahruz_schwartz_eqn2", "switched_eqn17",
              "smoothed_eqn35"):
        assert n in names
    for c in out["controllers"]:
        assert CONTROLLER_KEYS <= set(c)
        assert c["frequency_rad_s"] == [float(w) for w in range(1, 16)]
        assert len(c["rms_error_rad"]) == 15
    assert out["chatter_remedies"] and all(REMEDY_KEYS <= set(r) for r in out["chatter_remedies"])
    assert out["chatter_remedies"][0]["name"] == "figure4_baseline"
    assert out["chatter_remedies"][0]["chatter_reduction"] == 0.0


@pytest.mark.parametrize("name, kw", [("linear_pid", dict(m1=0.0)), ("smoothed_eqn35", dict(m1=5.0)),
                                      ("linear_high_gain_m1_5", dict(m1=0.0, K0=tuple(high_gain_K0(5.0))))])
def test_json_agrees_with_simulate(out, name, kw):
    c = next(c for c in out["controllers"] if c["name"] == name)
    for w in (2.0, 9.0):
        m = steady_state_metrics(simulate(freq=w, amplitude=0.2, **kw))
        i = c["frequency_rad_s"].index(w)
        assert c["rms_error_rad"][i] == pytest.approx(m["rms_error_rad"], rel=1e-9)
        assert c["max_command_V"][i] == pytest.approx(m["max_command_V"], rel=1e-9)


def test_text_output_has_the_three_tables():
    p = _run("--controller", "linear_pid", "--controller", "smoothed_eqn35", "--no-remedies")
    assert p.returncode == 0, p.stderr
    lines = p.stdout.splitlines()
    assert any(ln.startswith("linear_pid ") for ln in lines)
    assert any(ln.startswith("smoothed_eqn35 ") for ln in lines)
    assert not any(ln.startswith("phase_rule_eqn3") for ln in lines)
    assert any("linear high gain" in ln for ln in lines)


@pytest.mark.parametrize("args, text", [(("--controller", "pid"), "--controller"), (("--bogus",), "--bogus"),
                                        (("--json", "3"), "unrecognized"),
                                        (("--controller", "linear_pid", "--controller", "linear_pid"),
                                         "--controller")])
def test_bad_flags_one_line_exit_2(args, text):
    p = _run(*args)
    assert p.returncode == 2
    assert p.stdout == ""
    assert len(p.stderr.splitlines()) == 1 and p.stderr.startswith("npid compare: error:") and text in p.stderr
