"""``python -m npid_lib calibrate [--json]``: the keys of --json, the text report, bad flags (one line, exit 2)."""
from __future__ import annotations

import json
import subprocess
import sys

import pytest


def _run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "npid_lib", "calibrate", *args], capture_output=True, text=True,
                          timeout=300)


@pytest.fixture(scope="module")
def printed():
    p = _run("--json")
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout)


def test_json_has_the_keys_of_issue_12(printed):
    assert {"fitted", "fit_targets", "predictions", "hypotheses"} <= set(printed)
    assert all(isinstance(v, float) for v in printed["fitted"].values()) and len(printed["fitted"]) <= 3
    for t in printed["fit_targets"]:
        assert {"claim", "paper"} <= set(t)
    claims = {p["claim"] for p in printed["predictions"]}
    assert {"table2_m1_1", "table2_m1_2", "table2_m1_5", "figure5_max_reduction_db"} <= claims
    for p in printed["predictions"]:
        assert {"claim", "paper", "predicted", "error", "error_unit", "status"} <= set(p)
        assert p["error_unit"] in ("relative", "dB")
        assert p["status"] in ("predicted", "selected_on")
    assert {"fitted", "selected", "selected_count"} <= set(printed["knobs"])
    for h in printed["hypotheses"]:
        assert {"name", "fitted_parameters", "claims_met", "claims_total"} <= set(h)
        assert isinstance(h["claims_met"], int) and isinstance(h["claims_total"], int)


def test_json_is_the_library_report(printed):
    from npid_lib.experiments.calibration_report import calibrate

    assert printed == json.loads(json.dumps(calibrate()))


def test_text_report():
    p = _run()
    assert p.returncode == 0, p.stderr
    assert p.stdout.startswith("winner: ")
    assert "NPID claims: selected on" in p.stdout and "hypothesis table (" in p.stdout


@pytest.mark.parametrize("argv", [["--bogus"], ["--json", "extra"], ["--json=1"]])
def test_bad_flags_are_one_line_and_exit_2(argv):
    p = _run(*argv)
    assert p.returncode == 2
    assert p.stdout == ""
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("npid calibrate: error: ")


def test_reproduce_refuses_an_unknown_model(tmp_path):
    p = subprocess.run([sys.executable, "-m", "npid_lib", "reproduce", "--out", str(tmp_path / "o"), "--model", "x"],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 2 and p.stdout == ""
    want = "npid reproduce: error: --model: expected one of table1, calibrated, got 'x'"
    assert p.stderr.strip().splitlines() == [want]
    assert not (tmp_path / "o").exists()
