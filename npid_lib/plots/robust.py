"""Notebook 16's figures: which plants a P certifies (Theorem 1 over Table 1's box), and the
Monte Carlo spread of a metric per m1.

Colours from :mod:`npid_lib.plots.style`: certified plants in the NPID colour, the others in the
PID grey, the box, its vertices and the lambda_min(Q_L) = 0 boundary in ink (what a result is
measured against), the per-m1 series in the m1 colours.
"""
from __future__ import annotations

import numpy as np

from ..theory import robust
from .style import BOUNDARY_COLOR, INK, NPID_COLOR, PID_COLOR, m1_color, new_axes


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
    arts = [ax.scatter(samples.a0[ok], samples.b0[ok], s=6, color=NPID_COLOR, label="certified"),
            ax.scatter(samples.a0[~ok], samples.b0[~ok], s=6, color=PID_COLOR, label="not certified")]
    lo_a, hi_a = min(samples.a0.min(), box.a0 - box.da0), max(samples.a0.max(), box.a0 + box.da0)
    lo_b, hi_b = min(samples.b0.min(), box.b0 - box.db0), max(samples.b0.max(), box.b0 + box.db0)
    a, b = np.meshgrid(np.linspace(lo_a, hi_a, grid), np.linspace(lo_b, hi_b, grid))
    margin = robust.lyapunov_margin(P, a, b)
    if margin.min() < 0 < margin.max():
        arts.append(ax.contour(a, b, margin, levels=[0.0], colors=BOUNDARY_COLOR, linewidths=1.2))
    v = box.vertices()
    corners = v[[0, 1, 3, 2, 0]]
    arts += ax.plot(corners[:, 0], corners[:, 1], color=INK, linewidth=1.0, label="Table 1's 90 % box")
    arts.append(ax.scatter(v[:, 0], v[:, 1], s=40, marker="s", color=INK, label="vertices", zorder=3))
    ax.set_xlabel("$a_0$ [1/s]")
    ax.set_ylabel("$b_0$ [rad/(V s)]")
    if title:
        ax.set_title(title)
    ax.legend(loc="upper right")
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
