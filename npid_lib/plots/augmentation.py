"""Plot helpers of integral control by augmentation (notebook 05, Section 4 of the paper).

Panels of the ideal-loop runs of :func:`npid_lib.theory.regulator.simulate` on the servo of
Eqn (33), whose state is [ydot, y, int y]: the position, the integral state, the error and the
integral of the error, one panel per signal, every run in every panel.

Each helper takes ``axes=None`` (new axes are made when None), returns the list of artists it
drew, never calls ``plt.show()`` and changes no global state (the suite's style of
:mod:`npid_lib.plots.style` is applied only inside ``style_context``).
"""
from __future__ import annotations

from typing import Mapping, Sequence

import numpy as np

from .style import BOUND_COLOR, GUIDE_COLOR, M1_COLORS, NPID_COLOR, PID_COLOR, new_axes, style_context

__all__ = ["SIGNALS", "RUN_COLORS", "plot_state_panels"]

#: What a panel can show: name -> (Simulation attribute, column, scale, y label).
SIGNALS = {
    "y": ("x", 1, 1.0, "$y$ [rad]"),
    "int_y": ("x", 2, 1.0, r"$\int y$ [rad s]"),
    "e": ("error", 1, 1.0, "$e$ [rad]"),
    "e_mrad": ("error", 1, 1e3, "$e$ [mrad]"),
    "int_e": ("error", 2, 1.0, r"$\int e$ [rad s]"),
}
#: Colours of the runs, in the order given: the PID first, then NPID, then the other m1 colours.
RUN_COLORS = (PID_COLOR, NPID_COLOR) + tuple(c for c in M1_COLORS if c not in (PID_COLOR, NPID_COLOR))


def plot_state_panels(runs: Mapping, signals: Sequence[str] = ("y", "int_y", "int_e"), axes=None,
                      t_from: float = 0.0, levels: Mapping | None = None,
                      titles: Sequence[str] | None = None) -> list:
    """One panel per signal of several ideal-loop runs, side by side.

    Parameters
    ----------
    runs : mapping of str to Simulation
        Legend label -> run of :func:`npid_lib.theory.regulator.simulate` (servo states
        [ydot rad/s, y rad, int y rad s]); drawn in :data:`RUN_COLORS`, in order.
    signals : sequence of str
        Keys of :data:`SIGNALS`, one panel each: ``"y"`` [rad], ``"int_y"`` [rad s], ``"e"``
        [rad], ``"e_mrad"`` [mrad], ``"int_e"`` [rad s].
    axes : sequence of Axes, optional
        One per signal; new axes in one row when None.
    t_from : float
        Draw only the samples with t >= t_from [s] (e.g. past a transient).
    levels : mapping of str to sequence of (float, str), optional
        Horizontal lines per signal, (value in the panel's unit, legend label): predictions and
        bounds, drawn dashed in the bound colour.
    titles : sequence of str, optional
        One title per panel.

    Returns
    -------
    list
        The lines drawn (runs, then levels and zero lines, panel by panel).
    """
    unknown = [s for s in signals if s not in SIGNALS]
    if unknown:
        raise ValueError(f"signals: expected keys of {sorted(SIGNALS)}, got {unknown[0]!r}")
    if not runs:
        raise ValueError("runs: expected at least one labelled run, got none")
    levels = dict(levels or {})
    with style_context():
        axes = new_axes(axes, (3.8 * len(signals), 3.2), ncols=len(signals), layout="constrained")
        axes = np.atleast_1d(axes)
        if len(axes) != len(signals):
            raise ValueError(f"axes: expected {len(signals)} axes (one per signal), got {len(axes)}")
        artists = []
        for i, (ax, name) in enumerate(zip(axes, signals)):
            attr, col, scale, ylabel = SIGNALS[name]
            for color, (label, sim) in zip(RUN_COLORS * len(runs), runs.items()):
                keep = sim.t >= t_from
                artists += ax.plot(sim.t[keep], scale * getattr(sim, attr)[keep, col], color=color, label=label)
            if attr == "error":
                artists.append(ax.axhline(0.0, color=GUIDE_COLOR, linewidth=0.6))
            for value, label in levels.get(name, ()):
                artists.append(ax.axhline(value, color=BOUND_COLOR, linestyle="--", linewidth=1.0, label=label))
            ax.set_xlabel("t [s]")
            ax.set_ylabel(ylabel)
            if titles is not None:
                ax.set_title(titles[i], fontsize=9)
            if i == 0 or name in levels:
                ax.legend(fontsize=8)
    return artists
