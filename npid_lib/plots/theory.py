"""Plotting helpers for the theory notebooks (02-06).

Each takes ``ax=None`` (a new figure's axes), returns the list of artists it drew, never calls
``plt.show()`` and leaves global state alone (the suite's style of
:mod:`npid_lib.plots.style` is applied only inside ``style_context``). Curves take the
colours their caller gives (or matplotlib's cycle); zero lines are guides, bounds and marked
points are in ink.
"""
from __future__ import annotations

from typing import Optional, Sequence

import numpy as np

from .style import BOUND_COLOR, GUIDE_COLOR, new_axes, style_context

#: Size [inch] of a new theory figure.
FIGSIZE = (7.0, 3.2)


def plot_phase_response(sim, ax=None, label: Optional[str] = None, shade_stiff: bool = True,
                        k_soft: Optional[float] = None, shade_label: Optional[str] = None, **line_kw) -> list:
    """e(t) of a :class:`~npid_lib.phase_rule.PhaseRuleSimulation`, stiff-spring intervals shaded.

    Parameters
    ----------
    sim : PhaseRuleSimulation
        The run to draw.
    ax : matplotlib Axes, optional
    label : str, optional
        Legend label of the line.
    shade_stiff : bool
        Shade the intervals where k_p > k_soft.
    k_soft : float, optional
        The soft stiffness [N/m]; default the smallest k_p in the run.
    shade_label : str, optional
        Legend label of the shading (none by default, so only the line appears in a legend).
    """
    with style_context():
        ax = new_axes(ax, FIGSIZE)
        artists = ax.plot(sim.t, sim.e, label=label, **line_kw)
        if shade_stiff:
            soft = np.min(sim.k_p) if k_soft is None else k_soft
            stiff = sim.k_p > soft
            artists.append(ax.fill_between(sim.t, 0, 1, where=stiff, transform=ax.get_xaxis_transform(),
                                           color=artists[0].get_color(), alpha=0.12, linewidth=0,
                                           label=shade_label))
        ax.set_xlabel("t [s]")
        ax.set_ylabel("e [m]")
        artists.append(ax.axhline(0.0, color=GUIDE_COLOR, linewidth=0.6))
    return artists


def plot_half_cycle_energy(sim, ax=None, label: Optional[str] = None, **kw) -> list:
    """Energy at each zero crossing of e (one point per half cycle), log scale."""
    with style_context():
        ax = new_axes(ax, FIGSIZE)
        idx = np.arange(len(sim.crossing_energies))
        artists = ax.semilogy(idx, sim.crossing_energies, marker="o", label=label, **kw)
        ax.set_xlabel("half cycle")
        ax.set_ylabel("energy at e = 0 [J]")
    return artists


def plot_lyapunov(t, V, ax=None, label: Optional[str] = None, log: bool = True, **kw) -> list:
    """V(t) [state units^2 P]; log scale by default (V > 0 away from the origin)."""
    with style_context():
        ax = new_axes(ax, FIGSIZE)
        fn = ax.semilogy if log else ax.plot
        artists = fn(t, V, label=label, **kw)
        ax.set_xlabel("t [s]")
        ax.set_ylabel("V = x' P x")
    return artists


def plot_error_norm(t, norm, ax=None, x_bar: Optional[float] = None, ultimate: Optional[float] = None,
                    label: Optional[str] = None,
                    ylabel: str = r"$\|\tilde x\|$ (mixed units: rad/s, rad, rad s)", **kw) -> list:
    """||x~(t)|| (log scale) with the Eqn (27) radius x-bar and (optionally) the ultimate bound as lines.

    Parameters
    ----------
    t : array_like
        Times [s].
    norm : array_like
        Euclidean norm of the error state [edot, e, int e]; its entries are in rad/s, rad and
        rad s, so the norm is in mixed units.
    ax : matplotlib Axes, optional
    x_bar : float, optional
        Radius of Eqn (27), drawn dashed.
    ultimate : float, optional
        Radius of the smallest ball containing the V-level set, drawn dotted.
    label : str, optional
        Legend label of the curve.
    ylabel : str
        Axis label.
    """
    with style_context():
        ax = new_axes(ax, FIGSIZE)
        artists = ax.semilogy(t, norm, label=label, **kw)
        if x_bar is not None:
            artists.append(ax.axhline(x_bar, color=BOUND_COLOR, linestyle="--", linewidth=1.0,
                                      label=r"$\bar x$, Eqn (27)"))
        if ultimate is not None:
            artists.append(ax.axhline(ultimate, color=BOUND_COLOR, linestyle=":", linewidth=1.0,
                                      label="ultimate bound ($V$-level set)"))
        ax.set_xlabel("t [s]")
        ax.set_ylabel(ylabel)
    return artists


def plot_curves(x, ys: Sequence, labels: Sequence[str], ax=None, xlabel: str = "", ylabel: str = "",
                marks: Optional[Sequence[tuple]] = None) -> list:
    """Several y(x) curves on one axes, with optional marked points (x, y, text)."""
    with style_context():
        ax = new_axes(ax, FIGSIZE)
        artists = []
        for y, lab in zip(ys, labels):
            artists += ax.plot(x, y, label=lab)
        for mx, my, text in marks or []:
            artists += ax.plot([mx], [my], ls="none", marker="o", color=BOUND_COLOR)
            artists.append(ax.annotate(text, (mx, my), textcoords="offset points", xytext=(6, 6)))
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
    return artists
