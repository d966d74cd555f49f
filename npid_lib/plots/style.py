"""The suite's one plot style: rcParams, the palette, the figure/axes helper and ``style_context``.

Every plots module takes its colours and its rcParams from here, and the dashboards of
:mod:`npid_lib.widgets` take the colours of their HTML readouts from here too, so a colour
means the same thing in every figure and readout.

Palette (role: colour)
----------------------
=====================  ===========  =====================================================
role                   colour       where
=====================  ===========  =====================================================
PID                    ``#7f7f7f``  PID runs (m1 = 0): Figure 4, the live sweep, m1 = 0 of
                                    the per-m1 series
NPID                   ``#1f77b4``  NPID runs and k1(t): Figure 4, the live sweep, the
                                    simulated bars of Table 2, single servo runs
reference / ink        ``#000000``  the reference y_d, the sector boundary, the paper's
                                    values and limits, theoretical bounds: what a
                                    result is measured against
high-gain region       ``#9ecae1``  where high gain is allowed (Figure 8) or on (servo
                                    runs, shaded at ``SHADE_ALPHA``)
time-to-arrive line    ``#d62728``  Figure 8's time-to-arrive line(s)
stuck (stiction)       ``#fdd0a2``  intervals where the servo is at rest, shaded
no friction            ``#17becf``  runs without friction (Table 2's bars; in line plots
                                    no friction is the dotted ``NO_FRICTION_LINESTYLE``)
current setting        ``#ff7f0e``  the setting now shown on a curve (the live sweep's
                                    "this m1")
per-m1 series          PID, ``#9467bd``, ``#2ca02c``, NPID
                                    m1 = 0, 1, 2, 5 (Figures 5-7, the residual map): PID
                                    first, Figure 4's m1 = 5 in the NPID colour
guides                 ``0.35``     zero lines, axes of the state plane, where a metrics
                                    window starts, the m1 level of k1
bands                  ``0.9``      frequency bands the paper's statements name
low gain / background  ``#ffffff``  the low-gain part of Figure 8, label backgrounds
controllers compared   PID, browns, the controller comparison (notebook 15): linear PID grey,
                       pink, olive, linear high gain m1 = 1, 2, 5 in ``#c49c94``,
                       indigo, NPID ``#8c564b``, ``#5a3825``; Eqn (3) ``#e377c2``; Eqn (2)
                                    ``#bcbd22``; Eqn (17) ``#393b79``; Eqn (35) NPID blue
=====================  ===========  =====================================================

Every literal colour of a role is written once, below; other modules import the names.
"""
from __future__ import annotations

import contextlib
from typing import Iterator, Sequence

import matplotlib as mpl

#: rcParams of the suite's figures (applied only inside :func:`style_context`).
STYLE = {
    "figure.figsize": (7.6, 4.6),
    "figure.dpi": 100,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "axes.titlesize": 11,
    "axes.labelsize": 10,
    "legend.fontsize": 8.5,
    "xtick.labelsize": 9,
    "ytick.labelsize": 9,
    "savefig.format": "png",
}

# ------------------------------------------------------------------ the palette
#: PID runs (m1 = 0).
PID_COLOR = "#7f7f7f"
#: NPID runs, and the high-gain coefficient k1(t).
NPID_COLOR = "#1f77b4"
#: Black: what a result is measured against.
INK = "#000000"
#: The reference y_d.
REFERENCE_COLOR = INK
#: The sector boundary x' Q_k x = 0 (Figure 8).
BOUNDARY_COLOR = INK
#: The paper's published values and limits (Figure 5's 15 dB, the 10 V saturation, Table 2's bars).
PAPER_COLOR = INK
#: Theoretical bounds and marked points over curves (Eqn 27's radius, the ultimate bound).
BOUND_COLOR = INK
#: Where high gain is allowed (Figure 8) or on (servo runs).
HIGH_GAIN_COLOR = "#9ecae1"
#: Where only low gain is allowed (Figure 8), and the background of labels.
LOW_GAIN_COLOR = BACKGROUND_COLOR = "#ffffff"
#: The time-to-arrive lines of Figure 8.
TIME_TO_ARRIVE_COLOR = "#d62728"
#: Intervals where the servo is stuck (stiction).
STUCK_COLOR = "#fdd0a2"
#: Runs without friction (bars; line plots draw them with :data:`NO_FRICTION_LINESTYLE`).
NO_FRICTION_COLOR = "#17becf"
NO_FRICTION_LINESTYLE = ":"
#: The setting now shown on a curve (the live sweep's "this m1").
CURRENT_COLOR = "#ff7f0e"
#: One colour per m1 of the Section 6 sweeps (0, 1, 2, 5): PID first, Figure 4's m1 = 5 as NPID.
M1_COLORS = (PID_COLOR, "#9467bd", "#2ca02c", NPID_COLOR)
#: Zero lines, the state plane's axes, window starts, the m1 level of k1.
GUIDE_COLOR = "0.35"
#: Frequency bands the paper's statements name (shaded).
BAND_COLOR = "0.9"
#: Text of the quadrant labels I-IV and legend patch edges.
LABEL_COLOR = "0.25"
EDGE_COLOR = "0.5"
#: Opacity of shaded time intervals (stuck, high gain on) [1].
SHADE_ALPHA = 0.6

#: One colour per controller of the comparison (``experiments.controllers.CONTROLLER_NAMES``).
CONTROLLER_COLORS = {
    "linear_pid": PID_COLOR,
    "linear_high_gain_m1_1": "#c49c94",
    "linear_high_gain_m1_2": "#8c564b",
    "linear_high_gain_m1_5": "#5a3825",
    "phase_rule_eqn3": "#e377c2",
    "shahruz_schwartz_eqn2": "#bcbd22",
    "switched_eqn17": "#393b79",
    "smoothed_eqn35": NPID_COLOR,
}

#: Every role by name (for legends, readouts and tests).
PALETTE = {
    "pid": PID_COLOR,
    "npid": NPID_COLOR,
    "reference": REFERENCE_COLOR,
    "sector_boundary": BOUNDARY_COLOR,
    "paper": PAPER_COLOR,
    "bound": BOUND_COLOR,
    "high_gain": HIGH_GAIN_COLOR,
    "low_gain": LOW_GAIN_COLOR,
    "time_to_arrive": TIME_TO_ARRIVE_COLOR,
    "stuck": STUCK_COLOR,
    "no_friction": NO_FRICTION_COLOR,
    "current": CURRENT_COLOR,
    "guide": GUIDE_COLOR,
    "band": BAND_COLOR,
    "label": LABEL_COLOR,
    "edge": EDGE_COLOR,
}


def m1_color(i: int) -> str:
    """Colour of the i-th m1 of a sweep (:data:`M1_COLORS`, repeated past its end)."""
    return M1_COLORS[i % len(M1_COLORS)]


@contextlib.contextmanager
def style_context(**overrides) -> Iterator[None]:
    """Apply :data:`STYLE` (and ``overrides``, ``axes__grid=False`` for ``axes.grid``) to rcParams.

    The previous rcParams are restored on exit, also after an exception.
    """
    params = dict(STYLE)
    params.update({k.replace("__", "."): v for k, v in overrides.items()})
    with mpl.rc_context(params):  # restores the previous rcParams in its own finally
        yield


def new_figure(fig=None, figsize: Sequence[float] | None = None, layout: str | None = None):
    """Return ``fig`` or, when it is None, a new pyplot figure (size ``figsize``, else the suite's)."""
    if fig is not None:
        return fig
    import matplotlib.pyplot as plt  # only when a pyplot figure is asked for

    return plt.figure(figsize=tuple(figsize or STYLE["figure.figsize"]), layout=layout)


def new_axes(ax=None, figsize: Sequence[float] | None = None, *, fig=None, nrows: int = 1, ncols: int = 1,
             layout: str | None = None, **subplots_kw):
    """The axes a helper draws on: ``ax`` when given, else new axes.

    Parameters
    ----------
    ax : Axes or sequence of Axes, optional
        Returned unchanged when not None.
    figsize : (float, float), optional
        Size [inch] of a new figure; the suite's when None.
    fig : Figure, optional
        Figure to add the axes to; a new pyplot figure (:func:`new_figure`) when None.
    nrows, ncols : int
        Grid of axes (``Figure.subplots``); one Axes for 1 x 1, else an array.
    layout : str, optional
        Layout engine of a new figure (e.g. ``"constrained"``).
    **subplots_kw
        Passed to ``Figure.subplots`` (``sharex``, ``gridspec_kw``, ...).
    """
    if ax is not None:
        return ax
    return new_figure(fig, figsize, layout).subplots(nrows, ncols, **subplots_kw)
