"""npid_lib.plots.augmentation: notebook 05's panels follow the plot conventions and the palette."""
from __future__ import annotations

from types import SimpleNamespace

import matplotlib

matplotlib.use("Agg")
import matplotlib as mpl  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.colors import same_color  # noqa: E402

from npid_lib.plots import augmentation as plots_aug  # noqa: E402
from npid_lib.plots import style  # noqa: E402


@pytest.fixture(autouse=True)
def _close():
    yield
    plt.close("all")


def _run(scale: float = 1.0):
    t = np.linspace(0.0, 4.0, 41)
    x = np.stack([np.zeros_like(t), scale * (1 - np.exp(-t)), scale * t], axis=1)
    return SimpleNamespace(t=t, x=x, error=np.stack([np.zeros_like(t), scale * np.exp(-t), 0.1 * t], axis=1))


def test_one_panel_per_signal_runs_in_the_palette_and_rc_restored():
    before = {k: v for k, v in mpl.rcParams.copy().items() if k != "backend"}
    runs = {"PID": _run(), "NPID": _run(0.5)}
    art = plots_aug.plot_state_panels(runs, ("y", "e_mrad"), t_from=1.0,
                                      levels={"e_mrad": [(2.0, "prediction")]}, titles=["a", "b"])
    assert {k: v for k, v in mpl.rcParams.copy().items() if k != "backend"} == before
    lines = [a for a in art if a.get_label() in runs]
    assert len(lines) == 4 and len({a.axes for a in art}) == 2
    assert same_color(lines[0].get_color(), style.PID_COLOR) and same_color(lines[1].get_color(), style.NPID_COLOR)
    assert lines[0].get_xdata().min() >= 1.0  # t_from
    e_panel = lines[2]
    assert np.allclose(e_panel.get_ydata(), 1e3 * np.exp(-e_panel.get_xdata()))  # in mrad
    level = next(a for a in art if a.get_label() == "prediction")
    assert same_color(level.get_color(), style.BOUND_COLOR)
    assert e_panel.axes.get_ylabel() == "$e$ [mrad]" and e_panel.axes.get_title() == "b"


@pytest.mark.parametrize("kwargs, message", [
    (dict(signals=("speed",)), "signals"),
    (dict(axes=[None]), "axes"),
])
def test_bad_input_names_the_parameter(kwargs, message):
    if "axes" in kwargs:
        kwargs = dict(signals=("y", "int_y"), axes=np.atleast_1d(plt.subplots()[1]))
    with pytest.raises(ValueError, match=message):
        plots_aug.plot_state_panels({"PID": _run()}, **kwargs)
    with pytest.raises(ValueError, match="runs"):
        plots_aug.plot_state_panels({})
