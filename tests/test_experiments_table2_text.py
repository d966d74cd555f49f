"""experiments.table2_text: notebook 11's fixed-width tables hold the numbers they print."""
from __future__ import annotations

import numpy as np
import pytest

from npid_lib.experiments.sensitivity import Sensitivity
from npid_lib.experiments.table2 import ResidualMap
from npid_lib.experiments.table2_text import residual_map_lines, sensitivity_lines


def _map() -> ResidualMap:
    return ResidualMap("frequency", "rad/s", np.array([1.0, 2.0, 3.0]), np.array([0.0, 5.0]),
                       np.array([[6e-3, 7e-3, 8e-3], [2e-3, 3e-3, 4e-3]]),
                       np.array([[6e-4, 3e-4, 3e-4], [5e-4, 2e-4, 4e-4]]))


def test_residual_map_rows_and_ratio():
    lines = residual_map_lines(_map(), "w [rad/s]", rows=(1, 3), ratio=True)
    assert lines[0].split() == ["w", "[rad/s]", "m1=0", "m1=5", "m1=5/PID"]
    assert len(lines) == 3
    assert lines[1].split() == ["1", "6.00", "(0.60)", "2.00", "(0.50)", "0.33"]
    assert lines[2].split()[0] == "3" and lines[2].split()[-1] == "0.50"


def test_residual_map_all_rows_without_ratio():
    lines = residual_map_lines(_map(), "A [rad]")
    assert len(lines) == 4 and "PID" not in lines[0]
    assert len({len(line) for line in lines[1:]}) == 1  # rows of one fixed width


def _study(name: str, values, default) -> Sensitivity:
    v = np.asarray(values, dtype=float)
    res = np.outer(v, [4e-3, 2e-3])
    nan = np.full(v.size, np.nan)
    return Sensitivity(name, "", v, default, np.array([0.0, 5.0]), res, res, nan, nan, nan, nan)


def test_sensitivity_lines_mark_the_default_and_put_the_paper_first():
    lines = sensitivity_lines([_study("ts", [1e-3, 2e-3], 1e-3), _study("adc_bits", [12, 14], 12)],
                              [15.4e-3, 6.9e-3])
    assert lines[0].split()[:2] == ["assumption", "value"] and lines[0].endswith("[mrad]")
    assert lines[1].split() == ["paper", "15.40", "6.90", "0.45"]
    assert len(lines) == 6
    assert lines[2].split()[:2] == ["ts", "0.001*"] and lines[3].split()[1] == "0.002"
    assert lines[4].split() == ["adc_bits", "12*", "48.00", "24.00", "0.50"]


def test_sensitivity_lines_need_a_study():
    with pytest.raises(ValueError, match="^studies:"):
        sensitivity_lines([], [1.0])
