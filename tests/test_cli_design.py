"""`python -m npid_lib design`: the SRV-02B values, plant files, and one-line errors with exit 2."""
import json
import subprocess
import sys

import pytest

from npid_lib.paper import published as paper


def run(*args, **kw):
    return subprocess.run([sys.executable, "-m", "npid_lib", *args], capture_output=True, text=True, timeout=120, **kw)


def test_design_json_prints_paper_values():
    r = run("design", "--json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert set(out) == {"closed_loop_poles", "P", "Q_k", "Q_k_raw", "cpb", "friction_compensation", "time_to_arrive_s"}
    poles = sorted(re for re, im in out["closed_loop_poles"])
    assert poles == pytest.approx(sorted(paper.CLOSED_LOOP_POLES.value), abs=0.05)
    assert all(abs(im) < 1e-9 for _, im in out["closed_loop_poles"])
    assert out["cpb"] == pytest.approx(paper.CPB.value, abs=5e-5)
    assert out["friction_compensation"] is True
    assert out["time_to_arrive_s"] == [[pytest.approx(paper.TIME_TO_ARRIVE_S.value, abs=5e-4)]]
    q = out["Q_k"][0]
    assert q[1][1] == pytest.approx(0.9750, abs=5e-5)
    assert len(out["P"]) == 3 and len(out["Q_k_raw"]) == 1


def test_design_report_is_readable():
    r = run("design")
    assert r.returncode == 0, r.stderr
    for text in ("closed-loop poles", "-24.21", "0.3242 s", "C P B (Eqn 31): 0.5658", "friction compensation"):
        assert text in r.stdout


def test_design_with_plant_file(tmp_path):
    plant = {
        "A": [[-0.2, -4.0], [1.0, 0.0]],
        "B": [[1.0], [0.0]],
        "C": [0.0, 1.0],
        "K0": [1.0, 2.0],
        "K_high": [[0.0, 3.0], [2.0, 0.0]],
        "Q_L": [[1.0, 0.0], [0.0, 2.0]],
    }
    f = tmp_path / "plant.json"
    f.write_text(json.dumps(plant))
    r = run("design", "--plant", str(f), "--json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert len(out["Q_k"]) == 2 and len(out["time_to_arrive_s"]) == 2
    assert len(out["P"]) == 2


@pytest.mark.parametrize(
    "content, message",
    [
        ("{not json", "is not valid JSON"),
        ("[1, 2]", "expected a JSON object"),
        ('{"A": [[0]]}', "missing key 'B', 'C', 'K0', 'K_high'"),
        ('{"A": [[-1, 0], [1, 0]], "B": [1, 0], "C": [0, 1], "K0": [1, -2], "K_high": [[0, 1]]}', "K0: expected a gain that stabilises"),
        ('{"A": [[-1, 0], [1, 0]], "B": [1, 0], "C": [0, 1], "K0": [1, 2], "K_high": [[0, 1]], "Q_L": [[1, 0], [0, -1]]}', "Q_L: expected a positive definite"),
        ('{"A": [[-1, 0]], "B": [1], "C": [1], "K0": [1], "K_high": [[1]]}', "A: expected a square n x n matrix"),
        ('{"A": [[-1, 0], [1, 0]], "B": [1, 0], "C": [0, 1], "K0": [1, 2], "K_high": [[0, 1]], "bogus": 1}', "unknown key 'bogus'"),
        ('{"A": [[-1, 0], [1, 0]], "B": [1, 0], "C": [0, 1], "K0": [1, 2], "K_high": [1, 2]}', "K_high[0]: expected a single-output row"),
        ('{"A": [[-1, 0], [1, 0]], "B": [1, 0], "C": [0, 1], "K0": [1, 2], "K_high": "stiff"}', "K_high: expected a list"),
        ('{"A": [[-1, 0], [1, 0]], "B": [1, 0], "C": [0, 1], "K0": [1, NaN], "K_high": [[0, 1]]}', "K0: expected finite numbers"),
        ('{"A": [[-1, 0], [1, 0]], "B": [1, 0], "C": [0, 1], "K0": [1, 2], "K_high": [[0, 1]], "position_index": 5}', "position_index: expected an integer state index"),
    ],
)
def test_bad_plant_file_gives_one_line_and_exit_2(tmp_path, content, message):
    f = tmp_path / "plant.json"
    f.write_text(content)
    r = run("design", "--plant", str(f))
    assert r.returncode == 2
    assert r.stdout == ""
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    assert lines[0].startswith("npid design: error: ")
    assert message in lines[0]
    assert "Traceback" not in r.stderr


def test_missing_file_and_bad_flags(tmp_path):
    r = run("design", "--plant", str(tmp_path / "nope.json"))
    assert r.returncode == 2 and "cannot read" in r.stderr and len(r.stderr.strip().splitlines()) == 1
    r = run("design", "--bogus")
    assert r.returncode == 2 and "unrecognized arguments: --bogus" in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1
    r = run()
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1
