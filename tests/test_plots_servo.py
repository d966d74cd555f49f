"""Servo plot helpers: they draw what they are given, return artists and leave rcParams alone."""
from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from npid_lib.plots import servo as plots_servo  # noqa: E402
from npid_lib.servo.plant import ServoParams, open_loop_response  # noqa: E402
from npid_lib.servo.loop import simulate  # noqa: E402


def test_plot_helpers_return_artists_and_restore_rcparams():
    before = dict(plt.rcParams)
    run = simulate(freq=2.0, m1=5.0, duration=4.0)
    art = plots_servo.plot_tracking(run, title="t")
    assert len(art) >= 4
    fig = art[-1].axes.figure
    ax = fig.axes[0]
    assert np.allclose(ax.lines[-1].get_ydata(), run.y)
    u = 2 * ServoParams().coulomb_V * np.sin(1.5 * 1e-3 * np.arange(5000))
    r = open_loop_response(u, 1e-3)
    art2 = plots_servo.plot_stick_slip(r, static_V=ServoParams().static_V)
    assert any(isinstance(a, matplotlib.patches.Polygon) or hasattr(a, "get_xy") for a in art2)
    lines = plots_servo.plot_signals(run.t, {"y": run.y, "y_d": run.y_d}, ylabel="rad")
    assert [ln.get_label() for ln in lines] == ["y", "y_d"]
    assert dict(plt.rcParams) == before
    plt.close("all")


def test_servo_plots_use_the_palette():
    from matplotlib.colors import same_color

    from npid_lib.plots import style

    run = simulate(freq=2.0, m1=5.0, duration=2.0)
    art = plots_servo.plot_tracking(run)
    lines = {a.get_label(): a for a in art if hasattr(a, "get_label")}
    assert same_color(lines["$y_d$"].get_color(), style.REFERENCE_COLOR)
    assert same_color(lines["$y$"].get_color(), style.NPID_COLOR)
    shaded = [a for a in art if a.get_label() == "high gain on ($k_1 > 0$)"]
    assert shaded and same_color(shaded[0].get_facecolor()[:3], style.HIGH_GAIN_COLOR)
    plt.close("all")
