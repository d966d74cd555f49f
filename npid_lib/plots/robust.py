"""Notebook 16's figures: which plants a P certifies (Theorem 1 over Table 1's box), and the
Monte Carlo spread of a metric per m1.

Colours from :mod:`npid_lib.plots.style`: certified plants in the NPID colour, the others in the
PID grey, the box and its vertices in ink (what a result is measured against) drawn above the
points, the lambda_min(Q_L) = 0 boundary dashed in the time-to-arrive red (the palette's colour
for a boundary line derived from P), the per-m1 series in the m1 colours. The legend sits below
the axes, where it covers no vertex.
"""
from __future__ import annotations

import numpy as np

from ..theory import robust
from matplotlib.lines import Line2D

from .style import INK, NPID_COLOR, PID_COLOR, TIME_TO_ARRIVE_COLOR, m1_color, new_axes

#: Colour of the lambda_min(Q_L) = 0 curve (a boundary derived from P, like the time-to-arrive line).
CERTIFIED_EDGE_COLOR = TIME_TO_ARRIVE_COLOR
#: Margin around the plotted points and box, as a fraction of their span [1].
AXIS_PAD = 0.06


def certified_plants(P, samples, ax=None, title: str | None = None, grid: int = 161) -> list:
    """The (a0, b0) plane: sampled plants certified by P or not, the box, its vertices, lambda_min = 0.

    Parameters
    ----------
    P : (3, 3) array_like
        The Lyapunov matrix tested (Eqn 13).
    samples : PlantSamples
        Plants of :func:`npid_lib.experiments.monte_carlo.sample_plants` (their ``box`` is drawn).
    ax : Axes, optional
    title : str, optional
    grid : int
        Points per axis of the lambda_min(Q_L) map whose zero contour is drawn.

    Returns
    -------
    list of artists
    """
    ax = new_axes(ax)
    box = samples.box
    ok = robust.certified(P, samples.a0, samples.b0)
    arts = [ax.scatter(samples.a0[ok], samples.b0[ok], s=6, color=NPID_COLOR, label="certified", zorder=2),
            ax.scatter(samples.a0[~ok], samples.b0[~ok], s=6, color=PID_COLOR, label="not certified", zorder=2)]
    lo_a, hi_a = min(samples.a0.min(), box.a0 - box.da0), max(samples.a0.max(), box.a0 + box.da0)
    lo_b, hi_b = min(samples.b0.min(), box.b0 - box.db0), max(samples.b0.max(), box.b0 + box.db0)
    # a margin of AXIS_PAD around points and box, so that a box filling the samples' range stays visible
    pad_a, pad_b = AXIS_PAD * (hi_a - lo_a), AXIS_PAD * (hi_b - lo_b)
    lo_a, hi_a, lo_b, hi_b = lo_a - pad_a, hi_a + pad_a, lo_b - pad_b, hi_b + pad_b
    a, b = np.meshgrid(np.linspace(lo_a, hi_a, grid), np.linspace(lo_b, hi_b, grid))
    margin = robust.lyapunov_margin(P, a, b)
    edge = margin.min() < 0 < margin.max()
    if edge:
        arts.append(ax.contour(a, b, margin, levels=[0.0], colors=CERTIFIED_EDGE_COLOR, linewidths=1.6,
                               linestyles="--", zorder=3))
    v = box.vertices()
    corners = v[[0, 1, 3, 2, 0]]
    arts += ax.plot(corners[:, 0], corners[:, 1], color=INK, linewidth=1.6, label="Table 1's 90 % box", zorder=4)
    arts.append(ax.scatter(v[:, 0], v[:, 1], s=40, marker="s", color=INK, label="vertices", zorder=5))
    handles = [arts[0], arts[1], arts[-2], arts[-1]]
    if edge:  # a contour set has no legend handle of its own: a proxy line in its style
        handles.append(Line2D([], [], color=CERTIFIED_EDGE_COLOR, linewidth=1.6, linestyle="--",
                              label=r"$\lambda_{\min}(Q_L) = 0$"))
    ax.set_xlim(lo_a, hi_a)
    ax.set_ylim(lo_b, hi_b)
    ax.set_xlabel("$a_0$ [1/s]")
    ax.set_ylabel("$b_0$ [rad/(V s)]")
    if title:
        ax.set_title(title)
    ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=3, fontsize="small")
    return arts


def quantile_spread(result, key: str = "reduction_db", ax=None, bins: int = 40, unit_scale: float = 1.0,
                    xlabel: str | None = None) -> list:
    """Histograms over the plants of one Monte Carlo metric, one per m1, with its 5-95 % range marked.

    Parameters
    ----------
    result : MonteCarloResult
    key : str
        A metric of ``result.metrics`` or ``"reduction_db"``.
    ax : Axes, optional
    bins : int
    unit_scale : float
        Multiplies the values (1e3: rad to mrad).
    xlabel : str, optional

    Returns
    -------
    list of artists
    """
    ax = new_axes(ax)
    values = (result.reduction_db() if key == "reduction_db" else result.metrics[key]) * unit_scale
    q = result.quantile_table(key) * unit_scale
    arts = []
    # the PID's reduction against itself is 0 dB for every plant: not drawn
    shown = [i for i, m in enumerate(result.m1) if not (key == "reduction_db" and m == 0)]
    edges = np.histogram_bin_edges(values[:, shown], bins=bins)
    for i in shown:
        m = result.m1[i]
        _, _, patches = ax.hist(values[:, i], bins=edges, histtype="step", color=m1_color(i), label=f"$m_1$ = {m:g}")
        arts += list(patches)
        arts.append(ax.axvspan(q[i, 0], q[i, -1], color=m1_color(i), alpha=0.12))
    ax.set_xlabel(xlabel or key)
    ax.set_ylabel("plants")
    ax.legend()
    return arts
