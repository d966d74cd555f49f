"""Plot helpers for the simulated SRV-02B servo (notebook 07 and the experiment notebooks).

Each helper takes ``ax=None`` (or ``axes=None``; new axes are made when None), returns the
artists it made, never calls ``plt.show()``, and changes no global state (rcParams are only
set inside a ``plt.rc_context``).
"""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

STUCK_COLOR = "#fdd0a2"
HIGH_GAIN_COLOR = "#c6dbef"
_RC = {"axes.grid": True, "grid.alpha": 0.3, "legend.fontsize": 8.5, "axes.titlesize": 11}


def _ax(ax, figsize=(7.6, 3.6)):
    if ax is None:
        _, ax = plt.subplots(figsize=figsize, layout="constrained")
    return ax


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
        patches.append(ax.axvspan(t[a], t[b - 1] + dt, color=color, alpha=0.6, lw=0,
                                  label=label if i == 0 else None))
    return patches


def plot_signals(t, signals: dict, ax=None, ylabel: str = "", title: str | None = None, styles: dict | None = None):
    """Lines of several signals against time t [s]; ``signals`` maps a label to an array."""
    with plt.rc_context(_RC):
        ax = _ax(ax)
        styles = styles or {}
        lines = [ax.plot(t, v, label=k, **styles.get(k, {}))[0] for k, v in signals.items()]
        ax.set_xlabel("t [s]")
        ax.set_ylabel(ylabel)
        if title:
            ax.set_title(title)
        ax.legend(loc="best")
        ax.grid(True, alpha=0.3)
    return lines


def plot_stick_slip(response: dict, ax=None, static_V: float | None = None, title: str | None = None,
                    legend_kw: dict | None = None):
    """Applied voltage and velocity of an open-loop run, with the stuck intervals shaded.

    ``response`` is the dict of :func:`npid_lib.servo.open_loop_response`. ``legend_kw`` is
    passed to the legend (default ``{"loc": "upper right"}``).
    """
    legend_kw = dict(legend_kw) if legend_kw is not None else {"loc": "upper right"}
    with plt.rc_context(_RC):
        ax = _ax(ax)
        t, u = response["t"][:-1], response["u"]
        v = response["ydot"][:-1]
        stuck = (v == 0.0) & (response["ydot"][1:] == 0.0)
        art = shade(ax, t, stuck, STUCK_COLOR, r"stuck ($\dot y = 0$)")
        art += ax.plot(t, v, color="C0", label=r"$\dot y$ [rad/s]")
        ax.set_xlabel("t [s]")
        ax.set_ylabel(r"$\dot y$ [rad/s]")
        ax2 = ax.twinx()
        art += ax2.plot(t, u, color="C3", lw=1, label=r"$u$ [V]")
        if static_V is not None:
            for s in (-1, 1):
                art.append(ax2.axhline(s * static_V, color="C3", ls=":", lw=1,
                                       label=r"breakaway $\pm F_s$" if s > 0 else None))
        ax2.set_ylabel(r"$u$ [V]", color="C3")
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
    with plt.rc_context(_RC):
        if axes is None:
            _, axes = plt.subplots(3, 1, figsize=(7.6, 6.4), sharex=True, layout="constrained")
        a0, a1, a2 = axes
        t = result.t
        art = shade(a0, t, result.stuck, STUCK_COLOR, "stuck")
        art += a0.plot(t, result.y_d, "k--", lw=1, label="$y_d$")
        art += a0.plot(t, result.y, "C0", label="$y$")
        a0.set_ylabel("position [rad]")
        a0.legend(**legend_kw)
        if show_high_gain and result.high_gain.any():
            art += shade(a1, t, result.high_gain, HIGH_GAIN_COLOR, "high gain on ($k_1 > 0$)")
        art += a1.plot(t, result.e, "C1", lw=1, label="$e = y_d - y$")
        a1.set_ylabel("error [rad]")
        a1.legend(**legend_kw)
        art += a2.plot(t, result.u, "C3", lw=0.8, label="$u$")
        a2.set_ylabel("command [V]")
        a2.set_xlabel("t [s]")
        if title:
            a0.set_title(title)
    return art
