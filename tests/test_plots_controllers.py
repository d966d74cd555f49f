"""plots.controllers: each helper draws the data it is given, in the palette's controller colours."""
from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.colors as mcolors  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from npid_lib.experiments import chatter  # noqa: E402
from npid_lib.experiments.controllers import CONTROLLER_NAMES, compare_controllers, controller  # noqa: E402
from npid_lib.plots import controllers as pc  # noqa: E402
from npid_lib.plots.style import CONTROLLER_COLORS  # noqa: E402
from npid_lib.servo.loop import simulate  # noqa: E402
from npid_lib.theory.references import Step  # noqa: E402


@pytest.fixture(scope="module")
def comparison():
    return compare_controllers(freq=(1.0, 8.0))


@pytest.fixture(autouse=True)
def _close():
    yield
    plt.close("all")


def test_every_controller_has_its_own_colour():
    assert set(CONTROLLER_COLORS) == set(CONTROLLER_NAMES)
    assert len({mcolors.to_hex(c) for c in CONTROLLER_COLORS.values()}) == len(CONTROLLER_NAMES)


def test_sweep_draws_one_line_per_controller(comparison):
    lines = pc.sweep(comparison, "max_command_V")
    assert [ln.get_label() for ln in lines] == list(CONTROLLER_NAMES)
    for ln, r in zip(lines, comparison.results):
        assert np.array_equal(ln.get_ydata(), r.max_command_V)
        assert mcolors.to_hex(ln.get_color()) == mcolors.to_hex(CONTROLLER_COLORS[r.name])
    with pytest.raises(ValueError, match="metric"):
        pc.sweep(comparison, "chatter")


def test_tradeoff_and_steps(comparison):
    arts = pc.tradeoff(comparison)
    assert len(arts) == len(comparison.results)
    r0 = comparison.results[0]
    assert np.asarray(arts[0].get_offsets())[0].tolist() == pytest.approx([r0.chatter_V,
                                                                           1e3 * r0.figure4_rms_error_rad])
    runs = {n: simulate(Step(0.2), duration=1.0, controller=controller(n)) for n in ("linear_pid", "smoothed_eqn35")}
    lines = pc.steps(runs)
    assert len(lines) == 3 and np.array_equal(lines[2].get_ydata(), runs["smoothed_eqn35"].y)


def test_remedies_bars_are_the_reductions():
    study = chatter.chatter_study()
    arts = pc.remedies(study)
    bars = arts[0]
    rows = [r for r in study.table() if r.name not in ("figure4_baseline", "differenced_velocity")]
    assert [b.get_width() for b in bars] == pytest.approx([100 * r.chatter_reduction for r in rows])
    assert arts[1].get_xdata()[0] == pytest.approx(75.0)


def test_disturbance_draws_the_analysed_response():
    from npid_lib.servo.plant import ServoParams
    from npid_lib.theory.linear_high_gain import linear_high_gain

    s = ServoParams()
    analyses = linear_high_gain(s.pot_lsb, s.tach_lsb, m1=(0.0, 5.0))
    lines = pc.disturbance(analyses)
    assert [ln.get_label() for ln in lines] == ["linear_pid", "linear_high_gain_m1_5"]
    for ln, a in zip(lines, analyses):
        t, y = ln.get_data()
        assert np.interp(a.disturbance_times_s, t, y) == pytest.approx(1e3 * a.disturbance_y_rad, rel=1e-6)
        assert mcolors.same_color(ln.get_color(), CONTROLLER_COLORS[ln.get_label()])
