"""Plot helpers for the simulated SRV-02B servo (notebook 07 and the experiment notebooks).

Each helper takes ``ax=None`` (or ``axes=None``; new axes are made when None), returns the
list of artists it drew, never calls ``plt.show()``, and changes no global state (the suite's
style of :mod:`npid_lib.plots.style` is applied only inside ``style_context``).

A single run is drawn in the NPID colour whatever its m1 (its reference in the reference
colour); stuck and high-gain intervals are shaded in the palette's stuck and high-gain colours.
"""
from __future__ import annotations

import numpy as np

from .style import (HIGH_GAIN_COLOR, NPID_COLOR, PAPER_COLOR, REFERENCE_COLOR, SHADE_ALPHA, STUCK_COLOR, new_axes,
                    style_context)

#: Colour of a single run's motion, error and command.
RUN_COLOR = NPID_COLOR
#: Colour of the voltage applied to an open-loop run, and of the breakaway level of Table 1.
APPLIED_COLOR = PAPER_COLOR


def shade(ax, t, mask, color: str, label: str | None = None):
    """Shade the time intervals where ``mask`` is True; returns the patches."""
    t = np.asarray(t)
    mask = np.asarray(mask, dtype=bool)
    patches = []
    if not mask.any():
        return patches
    edges = np.flatnonzero(np.diff(np.concatenate([[0], mask.astype(np.int8), [0]])))
    dt = t[1] - t[0] if t.size > 1 else 0.0
    for i, (a, b) in enumerate(zip(edges[::2], edges[1::2])):
        patches.append(ax.axvspan(t[a], t[b - 1] + dt, color=color, alpha=SHADE_ALPHA, lw=0,
                                  label=label if i == 0 else None))
    return patches


def plot_signals(t, signals: dict, ax=None, ylabel: str = "", title: str | None = None, styles: dict | None = None):
    """Lines of several signals against time t [s]; ``signals`` maps a label to an array."""
    with style_context():
        ax = new_axes(ax, (7.6, 3.6), layout="constrained")
        styles = styles or {}
        lines = [ax.plot(t, v, label=k, **styles.get(k, {}))[0] for k, v in signals.items()]
        ax.set_xlabel("t [s]")
        ax.set_ylabel(ylabel)
        if title:
            ax.set_title(title)
        ax.legend(loc="best")
        ax.grid(True, alpha=0.3)
    return lines


def plot_stick_slip(response, ax=None, static_V: float | None = None, title: str | None = None,
                    legend_kw: dict | None = None):
    """Applied voltage and velocity of an open-loop run, with the stuck intervals shaded.

    ``response`` is an :class:`~npid_lib.servo.plant.OpenLoopResponse`. ``legend_kw`` is
    passed to the legend (default ``{"loc": "upper right"}``).
    """
    legend_kw = dict(legend_kw) if legend_kw is not None else {"loc": "upper right"}
    with style_context():
        ax = new_axes(ax, (7.6, 3.6), layout="constrained")
        t, u = response.t[:-1], response.u
        v = response.ydot[:-1]
        stuck = (v == 0.0) & (response.ydot[1:] == 0.0)
        art = shade(ax, t, stuck, STUCK_COLOR, r"stuck ($\dot y = 0$)")
        art += ax.plot(t, v, color=RUN_COLOR, label=r"$\dot y$ [rad/s]")
        ax.set_xlabel("t [s]")
        ax.set_ylabel(r"$\dot y$ [rad/s]")
        ax2 = ax.twinx()
        art += ax2.plot(t, u, color=APPLIED_COLOR, lw=1, label=r"$u$ [V]")
        if static_V is not None:
            for s in (-1, 1):
                art.append(ax2.axhline(s * static_V, color=APPLIED_COLOR, ls=":", lw=1,
                                       label=r"breakaway $\pm F_s$" if s > 0 else None))
        ax2.set_ylabel(r"$u$ [V]", color=APPLIED_COLOR)
        h1, l1 = ax.get_legend_handles_labels()
        h2, l2 = ax2.get_legend_handles_labels()
        ax.legend(h1 + h2, l1 + l2, **legend_kw)
        if title:
            ax.set_title(title)
    return art


def plot_tracking(result, axes=None, title: str | None = None, show_high_gain: bool = True,
                  legend_kw: dict | None = None):
    """Three panels of a closed-loop run: y_d and y [rad]; error e [rad]; command u [V].

    High-gain samples (k1 > 0) are shaded in the error panel, stuck samples in the first.
    ``result`` is a :class:`npid_lib.simulate.SimResult`. ``legend_kw`` is passed to both
    legends (default ``{"loc": "upper right"}``; e.g. ``{"loc": "upper left",
    "bbox_to_anchor": (1.01, 1.0)}`` puts them outside the axes). Returns the list of artists.
    """
    legend_kw = dict(legend_kw) if legend_kw is not None else {"loc": "upper right"}
    with style_context():
        a0, a1, a2 = new_axes(axes, (7.6, 6.4), nrows=3, sharex=True, layout="constrained")
        t = result.t
        art = shade(a0, t, result.stuck, STUCK_COLOR, "stuck")
        art += a0.plot(t, result.y_d, color=REFERENCE_COLOR, ls="--", lw=1, label="$y_d$")
        art += a0.plot(t, result.y, color=RUN_COLOR, label="$y$")
        a0.set_ylabel("position [rad]")
        a0.legend(**legend_kw)
        if show_high_gain and result.high_gain.any():
            art += shade(a1, t, result.high_gain, HIGH_GAIN_COLOR, "high gain on ($k_1 > 0$)")
        art += a1.plot(t, result.e, color=RUN_COLOR, lw=1, label="$e = y_d - y$")
        a1.set_ylabel("error [rad]")
        a1.legend(**legend_kw)
        art += a2.plot(t, result.u, color=RUN_COLOR, lw=0.8, label="$u$")
        a2.set_ylabel("command [V]")
        a2.set_xlabel("t [s]")
        if title:
            a0.set_title(title)
    return art
