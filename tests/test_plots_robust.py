"""npid_lib.plots.robust: the certified-plants plane and the Monte Carlo spread draw what they are
given, in the palette's colours, on the axes they are handed, and keep rcParams."""
from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib as mpl  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.colors import same_color  # noqa: E402

from npid_lib.experiments import monte_carlo as mc  # noqa: E402
from npid_lib.plots import robust as pr  # noqa: E402
from npid_lib.plots import style  # noqa: E402
from npid_lib.theory import robust  # noqa: E402
from npid_lib.theory.design import paper_design  # noqa: E402


@pytest.fixture(autouse=True)
def _close():
    yield
    plt.close("all")


def _rc():
    return {k: v for k, v in mpl.rcParams.copy().items() if k != "backend"}


def test_certified_plants_splits_the_samples_by_the_vertex_free_test():
    samples = mc.sample_plants(200, seed=0)
    P = paper_design().P
    before = _rc()
    fig, ax = plt.subplots()
    arts = pr.certified_plants(P, samples, ax=ax, title="t")
    assert _rc() == before and all(a.axes is ax for a in arts if hasattr(a, "axes"))
    ok = robust.certified(P, samples.a0, samples.b0)
    certified, rejected = arts[0], arts[1]
    assert len(certified.get_offsets()) == ok.sum() and len(rejected.get_offsets()) == (~ok).sum()
    assert same_color(certified.get_facecolor()[0], style.NPID_COLOR)
    assert same_color(rejected.get_facecolor()[0], style.PID_COLOR)
    box_line = next(a for a in arts if isinstance(a, matplotlib.lines.Line2D))
    assert same_color(box_line.get_color(), style.INK)
    assert np.allclose(sorted(set(box_line.get_xdata())), [2.21, 2.51])
    assert ax.get_title() == "t"


def test_quantile_spread_draws_one_histogram_per_m1_and_skips_the_pid_reduction():
    res = mc.simulate_plants(mc.sample_plants(12, seed=2), m1=(0.0, 5.0))
    fig, axes = plt.subplots(1, 2)
    pr.quantile_spread(res, "residual_rad", ax=axes[0], unit_scale=1e3)
    pr.quantile_spread(res, "reduction_db", ax=axes[1])
    labels0 = [t.get_text() for t in axes[0].get_legend().get_texts()]
    labels1 = [t.get_text() for t in axes[1].get_legend().get_texts()]
    assert labels0 == ["$m_1$ = 0", "$m_1$ = 5"] and labels1 == ["$m_1$ = 5"]
    lo, hi = axes[1].get_xlim()
    assert lo > 0.5  # the PID's 0 dB is not on the axis


def test_certified_plants_legend_names_the_edge_and_sits_outside_the_axes():
    samples = mc.sample_plants(200, seed=0, distribution="uniform")
    fig, ax = plt.subplots()
    arts = pr.certified_plants(paper_design().P, samples, ax=ax)
    legend = ax.get_legend()
    labels = [t.get_text() for t in legend.get_texts()]
    assert r"$\lambda_{\min}(Q_L) = 0$" in labels and "Table 1's 90 % box" in labels
    edge = next(h for h, t in zip(legend.legend_handles, labels) if t.startswith(r"$\lambda"))
    assert same_color(edge.get_color(), pr.CERTIFIED_EDGE_COLOR)
    assert not same_color(pr.CERTIFIED_EDGE_COLOR, style.INK)  # distinguishable from the box
    assert legend.get_bbox_to_anchor().y1 < ax.get_window_extent().y0 + 1  # below the axes: no vertex covered
    box_line = next(a for a in arts if isinstance(a, matplotlib.lines.Line2D))
    assert box_line.get_zorder() > arts[0].get_zorder()  # drawn above the points (the uniform panel)
    assert pr.CERTIFIED_EDGE_COLOR in style.PALETTE.values()


def test_the_box_lies_inside_the_axes_with_a_margin():
    samples = mc.sample_plants(300, seed=0, distribution="uniform")  # points fill the box
    fig, ax = plt.subplots()
    pr.certified_plants(paper_design().P, samples, ax=ax)
    box = samples.box
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    assert x0 < box.a0 - box.da0 - 0.01 and x1 > box.a0 + box.da0 + 0.01
    assert y0 < box.b0 - box.db0 - 0.01 and y1 > box.b0 + box.db0 + 0.01
