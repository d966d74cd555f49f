"""``python -m npid_lib robustness``: the JSON object's keys and numbers against the library, the same
JSON with --workers 1 and 2, the text output, and bad flags (one line, exit 2)."""
from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from npid_lib.experiments import monte_carlo as mc
from npid_lib.theory import robust
from npid_lib.theory.design import paper_design

SAMPLES = "40"


def _run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "npid_lib", "robustness", *args], capture_output=True, text=True,
                          timeout=300)


@pytest.fixture(scope="module")
def one_worker() -> subprocess.CompletedProcess:
    return _run("--samples", SAMPLES, "--seed", "3", "--distribution", "uniform", "--json")


def test_json_has_the_issue_keys_and_the_library_numbers(one_worker):
    assert one_worker.returncode == 0, one_worker.stderr
    r = json.loads(one_worker.stdout)
    for key in ("samples", "distribution", "nominal_certified_fraction", "nominal_vertices_certified", "vertices",
                "robust_design", "robust_design_closest", "nominal_design", "monte_carlo"):
        assert key in r
    assert r["samples"] == 40 and r["distribution"] == "uniform"
    plants = mc.sample_plants(40, 3, "uniform")
    assert r["nominal_certified_fraction"] == mc.certified_fraction(paper_design().P, plants)
    assert r["nominal_vertices_certified"] == 1
    assert r["vertices"] == robust.TABLE1_BOX.vertices().tolist()
    assert r["box"] == {"a0": [2.21, 2.51], "b0": [5.59, 6.19]}  # rounded, not 6.1899999999999995
    for name in ("robust_design", "robust_design_closest", "nominal_design"):
        assert {"P", "certifies_box", "high_gain_fraction", "cpb", "cpb_cosine", "time_to_arrive_s"} <= set(r[name])
    assert r["nominal_design"]["certifies_box"] is False
    # robust_design is the max-share design, robust_design_closest the Frobenius-closest one
    assert r["robust_design"]["objective"] == "max_share" and r["robust_design_closest"]["objective"] == "nominal"
    assert r["robust_design"]["high_gain_fraction"] >= r["robust_design_closest"]["high_gain_fraction"]
    assert r["robust_design"]["high_gain_fraction"] == pytest.approx(robust.high_gain_share(r["robust_design"]["P"]),
                                                                     abs=1e-9)
    for name in ("robust_design", "robust_design_closest"):
        assert r[name]["certifies_box"] is True
        P = np.array(r[name]["P"])
        assert min(np.linalg.eigvalsh(-(A.T @ P + P @ A)).min()
                   for A in robust.closed_loop_matrix(*robust.TABLE1_BOX.vertices().T)) > 0.99
    m = r["monte_carlo"]
    assert m["m1"] == [0.0, 1.0, 2.0, 5.0] and m["quantiles"] == [0.05, 0.5, 0.95]
    assert np.array(m["rms_error_rad"]).shape == (4, 3)
    sim = mc.simulate_plants(plants)
    for key in ("rms_error_rad", "residual_rad", "reduction_db"):
        np.testing.assert_allclose(m[key], sim.quantile_table(key), rtol=1e-12, atol=1e-15)


def test_two_workers_print_the_same_json(one_worker):
    two = _run("--samples", SAMPLES, "--seed", "3", "--distribution", "uniform", "--json", "--workers", "2")
    assert two.returncode == 0, two.stderr
    assert two.stdout == one_worker.stdout


def test_text_output():
    p = _run("--samples", "20")
    assert p.returncode == 0, p.stderr
    out = p.stdout
    assert "Paper's P proves Theorem 1 for" in out and "at 1 of the box's 4 vertices" in out
    assert "certifies the box True" in out
    assert "high-gain share of state space" in out and "C P B" in out and "time-to-arrive line [s]" in out
    assert "max-share" in out and "closest" in out and "scale-free" in out
    assert out.count("\n") > 15 and "{" not in out


@pytest.mark.parametrize("args, flag", [
    (("--samples", "0"), "--samples"), (("--samples", "x"), "--samples"), (("--samples", "2.5"), "--samples"),
    (("--seed", "-1"), "--seed"), (("--workers", "0"), "--workers"), (("--workers", "1000"), "--workers"),
    (("--distribution", "cauchy"), "--distribution"), (("--bogus",), "--bogus"),
])
def test_bad_flags_are_one_line_and_exit_2(args, flag):
    p = _run(*args)
    assert p.returncode == 2
    assert p.stdout == ""
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("npid robustness: error:") and flag in lines[0]
