"""The live sweep's figure (notebook 12): time series of one setting against PID, and the m1 curve.

Left column, against time t [s]: reference and position [rad], error e = y_d - y [mrad],
command u [V] and the high-gain coefficient k1 of Eqn (35) [1], each with the PID run (m1 = 0,
grey) under the NPID run (blue) and a dotted line where the metrics' steady-state window
starts. Right column, against m1: the steady-state RMS error [mrad] and the RMS and peak
command [V] of the m1 curve, with the current setting marked (colours: the palette of
:mod:`npid_lib.plots.style`).

:class:`LiveSweepArtists` builds the artists once and :meth:`LiveSweepArtists.update` moves
them (``set_data``, axis limits, a few texts), so the same code draws the notebook's static
figure and the dashboard's live canvas, and the live figure is never re-created.

Fast redraw. Most of a full draw of this six-panel figure is its axes (ticks, grid, labels,
legends), not its data. When only m1 changes, the PID traces, the m1 curve and (thanks to
limits that only grow past, or shrink below half of, what the data needs) every axis stay
as they are; :meth:`LiveSweepArtists.update` says whether anything but the m1-dependent
artists (:meth:`LiveSweepArtists.dynamic_artists`) changed, and :class:`BlitRedraw` then
repaints just those artists over a saved background (matplotlib's blitting recipe).

Nothing here calls ``plt.show()``; rcParams are changed only inside
:func:`npid_lib.plots.style.style_context`.
"""
from __future__ import annotations

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from ..experiments.live_sweep import M1_RANGE, M1Curve, SweepRun
from .style import CURRENT_COLOR, GUIDE_COLOR, NPID_COLOR, PID_COLOR, REFERENCE_COLOR, new_figure, style_context

#: Figure size [inch] of the live sweep (the dashboard canvas is this at 100 dpi).
FIGSIZE = (9.0, 6.0)


#: Head room given to an axis limit when it is (re)set [1].
HEADROOM = 1.2


def _needed(*arrays, floor: float) -> float:
    """Largest |value| of the arrays, at least ``floor``."""
    return max([floor] + [float(np.max(np.abs(a))) for a in arrays if np.size(a)])


def _sticky(ax, need: float, keep: bool, symmetric: bool = True) -> bool:
    """Set ax's y-limits to +-HEADROOM*need (or from about 0) unless ``keep`` and the current ones fit.

    With ``keep`` the current limits stay while ``need`` lies between half of them and all of
    them, so that small changes (an m1 step) leave the axis, its ticks and its labels
    untouched. Returns True when the limits changed.
    """
    hi = ax.get_ylim()[1]
    if keep and 0.5 * hi <= need <= hi:
        return False
    top = HEADROOM * need
    ax.set_ylim(-top if symmetric else -0.04 * top, top)
    return True


class LiveSweepArtists:
    """The live sweep's axes and artists on a figure; :meth:`update` redraws a setting in place.

    Parameters
    ----------
    fig : matplotlib.figure.Figure, optional
        Empty figure to draw on; a new pyplot figure of size :data:`FIGSIZE` when None.

    Attributes
    ----------
    fig : Figure
    axes : dict of str to Axes
        ``"y"``, ``"e"``, ``"u"``, ``"k1"`` (time panels), ``"curve_e"``, ``"curve_u"`` (m1 curve).
    lines : dict of str to Line2D
        Every updatable line by name (``"y_pid"``, ``"y_npid"``, ``"e_pid"``, ...).
    artists : list of Artist
        Every artist :meth:`update` changes.
    """

    def __init__(self, fig: Figure | None = None):
        with style_context():
            fig = new_figure(fig, FIGSIZE)
            self.fig = fig
            gs = fig.add_gridspec(4, 2, width_ratios=(2.35, 1.0), left=0.08, right=0.985, bottom=0.08,
                                  top=0.955, wspace=0.32, hspace=0.12)
            ay = fig.add_subplot(gs[0, 0])
            ae = fig.add_subplot(gs[1, 0], sharex=ay)
            au = fig.add_subplot(gs[2, 0], sharex=ay)
            ak = fig.add_subplot(gs[3, 0], sharex=ay)
            ce = fig.add_subplot(gs[0:2, 1])
            cu = fig.add_subplot(gs[2:4, 1], sharex=ce)
            self.axes = {"y": ay, "e": ae, "u": au, "k1": ak, "curve_e": ce, "curve_u": cu}
            L = {}
            e0 = np.zeros(2)
            L["y_ref"], = ay.plot(e0, e0, color=REFERENCE_COLOR, ls="--", lw=1.0, label="reference y_d")
            L["y_pid"], = ay.plot(e0, e0, color=PID_COLOR, lw=1.2, label="PID (m1 = 0)")
            L["y_npid"], = ay.plot(e0, e0, color=NPID_COLOR, lw=1.0, label="NPID (m1 as set)")
            L["e_pid"], = ae.plot(e0, e0, color=PID_COLOR, lw=1.0)
            L["e_npid"], = ae.plot(e0, e0, color=NPID_COLOR, lw=0.9)
            L["u_pid"], = au.plot(e0, e0, color=PID_COLOR, lw=1.0)
            L["u_npid"], = au.plot(e0, e0, color=NPID_COLOR, lw=0.7)
            L["k1_npid"], = ak.plot(e0, e0, color=NPID_COLOR, lw=0.8)
            L["k1_m1"], = ak.plot(e0, e0, color=GUIDE_COLOR, ls=":", lw=1.0)
            self.m1_text = ay.text(0.01, 0.95, "", transform=ay.transAxes, ha="left", va="top", fontsize=9,
                                   color=NPID_COLOR, fontweight="bold")
            self.window_lines = [ax.axvline(0.0, color=GUIDE_COLOR, ls=":", lw=1.0) for ax in (ay, ae, au, ak)]
            L["curve_e"], = ce.plot(e0, e0, color=NPID_COLOR, marker=".", ms=4, lw=1.2, label="RMS error")
            L["curve_e_pid"], = ce.plot([0.0], [0.0], ls="none", marker="s", ms=6, color=PID_COLOR, label="PID")
            L["curve_e_now"], = ce.plot([0.0], [0.0], ls="none", marker="o", ms=9, mfc="none", mew=2.0,
                                         color=CURRENT_COLOR, label="this m1")
            L["curve_u_rms"], = cu.plot(e0, e0, color=NPID_COLOR, marker=".", ms=4, lw=1.2, label="RMS")
            L["curve_u_max"], = cu.plot(e0, e0, color=NPID_COLOR, ls="--", lw=1.0, label="peak")
            L["curve_u_now"], = cu.plot([0.0, 0.0], [0.0, 0.0], ls="none", marker="o", ms=8, mfc="none",
                                         mew=2.0, color=CURRENT_COLOR, label="this m1")
            self.m1_marker_lines = [ax.axvline(0.0, color=CURRENT_COLOR, lw=0.8, alpha=0.6) for ax in (ce, cu)]
            self.lines = L
            self._base = None  # the non-m1 setting now shown
            ay.set_ylabel("position [rad]")
            ae.set_ylabel("error e [mrad]")
            au.set_ylabel("command u [V]")
            ak.set_ylabel("k1 (Eqn 35)")
            ak.set_xlabel("t [s]")
            for ax in (ay, ae, au):
                ax.tick_params(labelbottom=False)
            ce.set_ylabel("RMS error [mrad]")
            ce.tick_params(labelbottom=False)
            cu.set_ylabel("command [V]")
            cu.set_xlabel("m1 (max. high-gain coefficient)")
            ce.set_xlim(M1_RANGE[0] - 0.3, M1_RANGE[1] + 0.3)
            self.legend = ay.legend(loc="upper right", ncol=3, fontsize=8, handlelength=1.6, borderaxespad=0.3,
                                    columnspacing=1.0, framealpha=0.85)
            ce.legend(loc="upper right", fontsize=8, handlelength=1.4, framealpha=0.85)
            cu.legend(loc="upper left", fontsize=8, handlelength=1.4, framealpha=0.85)
            self.title = ce.set_title("steady state against m1", fontsize=10)
            self.time_title = ay.set_title("", fontsize=10, loc="left")

    #: Names of the lines that depend on m1 (redrawn on their own by :class:`BlitRedraw`).
    DYNAMIC = ("y_npid", "e_npid", "u_npid", "k1_npid", "k1_m1", "curve_e_now", "curve_u_now")

    @property
    def artists(self) -> list:
        """Every artist :meth:`update` changes."""
        return list(self.lines.values()) + self.window_lines + self.m1_marker_lines + [self.m1_text, self.time_title]

    def dynamic_artists(self) -> list:
        """The artists an m1 change moves (NPID traces, k1, current-m1 markers and text)."""
        return [self.lines[k] for k in self.DYNAMIC] + self.m1_marker_lines + [self.m1_text]

    def update(self, run: SweepRun, curve: M1Curve | None) -> bool:
        """Show ``run`` (NPID and its PID baseline) and, if given, the m1 ``curve``.

        Parameters
        ----------
        run : SweepRun
            From :meth:`npid_lib.experiments.live_sweep.LiveSweep.run`.
        curve : M1Curve, optional
            From :meth:`npid_lib.experiments.live_sweep.LiveSweep.curve` for the same other settings.

        Returns
        -------
        bool
            True when anything besides :meth:`dynamic_artists` changed (PID traces, curve,
            window, an axis limit, the title): the figure then needs a full draw.
        """
        L, A = self.lines, self.axes
        s, npid, pid = run.setting, run.npid, run.pid
        t = npid.t
        base = (s.pid_key(), s.q0, None if curve is None else curve.key)
        full = base != self._base
        if full:
            self._base = base
            L["y_ref"].set_data(t, npid.y_d)
            L["y_pid"].set_data(t, pid.y)
            L["e_pid"].set_data(t, 1e3 * pid.e)
            L["u_pid"].set_data(t, pid.u)
            for ln in self.window_lines:
                ln.set_xdata([run.window_start_s, run.window_start_s])
            A["y"].set_xlim(t[0], t[-1] + npid.ts)
            self.time_title.set_text(
                f"{s.amplitude:.3g} rad at {s.freq:.3g} rad/s; q0 = {s.q0:.3g}; friction "
                f"{'on' if s.friction else 'off'}, quantization {'on' if s.quantization else 'off'}; "
                f"Ts = {1e3 * s.ts:.3g} ms; q1 filter {1e3 * s.q1_filter_tau:.3g} ms")
        L["y_npid"].set_data(t, npid.y)
        L["e_npid"].set_data(t, 1e3 * npid.e)
        L["u_npid"].set_data(t, npid.u)
        L["k1_npid"].set_data(t, npid.k1)
        L["k1_m1"].set_data([t[0], t[-1]], [s.m1, s.m1])
        self.m1_text.set_text(f"NPID m1 = {s.m1:.2f}")
        keep = not full  # a new base setting: fit every axis afresh
        full |= _sticky(A["y"], 1.2 * _needed(npid.y_d, npid.y, pid.y, floor=1e-3), keep)
        full |= _sticky(A["e"], _needed(1e3 * npid.e, 1e3 * pid.e, floor=1.0), keep)
        full |= _sticky(A["u"], _needed(npid.u, pid.u, floor=0.1), keep)
        full |= _sticky(A["k1"], max(s.m1, 0.5), keep, symmetric=False)
        m = run.metrics
        if curve is not None:
            if full:
                L["curve_e"].set_data(curve.m1, 1e3 * curve.rms_error_rad)
                L["curve_e_pid"].set_data([curve.m1[0]], [1e3 * curve.rms_error_rad[0]])
                L["curve_u_rms"].set_data(curve.m1, curve.rms_command_V)
                L["curve_u_max"].set_data(curve.m1, curve.max_command_V)
            top_e = 1e3 * max(float(np.max(curve.rms_error_rad)), m["rms_error_rad"])
            top_u = max(float(np.max(curve.max_command_V)), m["max_command_V"])
        else:
            top_e, top_u = 1e3 * max(m["rms_error_rad"], run.pid_metrics["rms_error_rad"]), m["max_command_V"]
        full |= _sticky(A["curve_e"], max(top_e, 1e-3), keep, symmetric=False)
        full |= _sticky(A["curve_u"], max(top_u, 1e-3), keep, symmetric=False)
        L["curve_e_now"].set_data([s.m1], [1e3 * m["rms_error_rad"]])
        L["curve_u_now"].set_data([s.m1, s.m1], [m["rms_command_V"], m["max_command_V"]])
        for ln in self.m1_marker_lines:
            ln.set_xdata([s.m1, s.m1])
        return full


class BlitRedraw:
    """Repaint only some artists of a figure over a saved background (matplotlib blitting).

    The artists are marked animated, so a full ``canvas.draw()`` leaves them out; a
    ``draw_event`` callback then saves the background and paints them on top, so every full
    draw (also one the browser asks for) still shows them. :meth:`fast` restores the saved
    background, paints the artists and calls ``canvas.blit``, which on a web canvas sends the
    changed pixels to the browser.

    Parameters
    ----------
    figure : Figure
        A figure on an Agg-based canvas (Agg, ipympl).
    artists : list of Artist
        The artists to repaint on their own.
    """

    def __init__(self, figure: Figure, artists):
        self.figure = figure
        self.artists = list(artists)
        self.background = None
        self._size = None
        for a in self.artists:
            a.set_animated(True)
        self.cid = figure.canvas.mpl_connect("draw_event", self._on_draw)

    def _paint(self) -> None:
        for a in self.artists:
            self.figure.draw_artist(a)

    def _on_draw(self, event) -> None:
        canvas = self.figure.canvas
        self.background = canvas.copy_from_bbox(self.figure.bbox)
        self._size = canvas.get_width_height(physical=True)
        self._paint()

    def full(self, send: bool = True) -> None:
        """A full draw of the figure (which saves a new background).

        Parameters
        ----------
        send : bool
            True: ``canvas.draw()``, which on a web canvas also sends the frame; False: render
            into the Agg buffer only.
        """
        if send:
            self.figure.canvas.draw()
        else:
            FigureCanvasAgg.draw(self.figure.canvas)

    def fast(self, send: bool = True) -> bool:
        """Repaint the artists over the background (and blit); a full draw when there is none yet.

        Parameters
        ----------
        send : bool
            Call ``canvas.blit`` (on a web canvas: send the changed pixels) after painting.

        Returns
        -------
        bool
            True for the fast path, False when a full draw was needed.
        """
        canvas = self.figure.canvas
        if self.background is None or self._size != canvas.get_width_height(physical=True):
            self.full(send)
            return False
        canvas.restore_region(self.background)
        self._paint()
        if send:
            canvas.blit(self.figure.bbox)
        return True


def plot_live_sweep(run: SweepRun, curve: M1Curve | None = None, fig: Figure | None = None) -> LiveSweepArtists:
    """The live sweep's figure for one setting, drawn once (the notebook's static render).

    Parameters
    ----------
    run : SweepRun
        The setting's NPID and PID runs.
    curve : M1Curve, optional
        The m1 curve for the same other settings.
    fig : Figure, optional
        Empty figure; a new pyplot figure of size :data:`FIGSIZE` when None.

    Returns
    -------
    LiveSweepArtists
    """
    art = LiveSweepArtists(fig)
    with style_context():
        art.update(run, curve)
    return art
