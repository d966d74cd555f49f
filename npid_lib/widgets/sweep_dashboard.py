"""The live sweep (notebook 12): one NPID setting against its PID baseline, and the RMS error against m1.

:func:`live_sweep` builds a :class:`LiveSweepDashboard`: sliders for m1, q0, the reference
frequency and amplitude, switches for friction and quantization, text boxes for the sample
period and the q1 filter; the numbers come from
:class:`~npid_lib.experiments.live_sweep.LiveSweep`, the figure from
:class:`~npid_lib.plots.live_sweep.LiveSweepArtists` on the ipympl canvas, the readout is a
PID / NPID table of the steady-state metrics.
"""
from __future__ import annotations

import html
from dataclasses import fields

import ipywidgets as widgets

from ..experiments.live_sweep import (AMPLITUDE_RANGE, FREQ_RANGE, M1_RANGE, Q0_LOG10_RANGE, Q0_LOG10_STEP,
                                      LiveSweep, SweepSetting)
from ..plots.live_sweep import FIGSIZE, BlitRedraw, LiveSweepArtists
from ..plots.style import style_context
from .base import NOTE_COLOR, Dashboard, checkbox, number_box, slider


class LiveSweepDashboard(Dashboard):
    """The live sweep: one NPID setting against its PID baseline, and the RMS error against m1.

    Built by :func:`live_sweep`. Controls: m1 (0 to 10), q0 (log scale, 1e-4 to 1e-1), the
    reference frequency [rad/s] and amplitude [rad], friction and quantization on/off, the sample
    period and the q1 filter time constant (text boxes in ms). The numbers come from
    :class:`npid_lib.experiments.live_sweep.LiveSweep` (PID baseline and m1 curve cached per setting), the
    figure from :class:`npid_lib.plots.live_sweep.LiveSweepArtists` on the ipympl canvas.

    When only m1 changes, only the m1-dependent artists are repainted over a saved background
    (:class:`npid_lib.plots.live_sweep.BlitRedraw`) and the changed pixels are sent at once;
    any other change, or an axis that must rescale, draws the whole figure.

    Attributes
    ----------
    model : LiveSweep
    sweep_run : SweepRun, the current setting's runs and metrics
    m1_curve : M1Curve, the current curve
    n_full_draws, n_fast_draws, n_deferred_draws : int, how each successful update was drawn
        (deferred: left to the browser view's own draw request, before its first frame)
    n_browser_draws : int, full draws a browser view asked for
    """

    def __init__(self, setting: SweepSetting, model: LiveSweep):
        s = setting
        q0_lo, q0_hi = Q0_LOG10_RANGE
        controls = {
            "m1": slider(widgets.FloatSlider, "m1", s.m1, "maximum high-gain coefficient (Eqn 35); 0 is PID",
                         min=M1_RANGE[0], max=M1_RANGE[1], step=0.1, readout_format=".1f"),
            "q0": slider(widgets.FloatLogSlider, "q0 (log scale)", s.q0, "transition width of Eqn (35)",
                         base=10, min=q0_lo, max=q0_hi, step=Q0_LOG10_STEP, readout_format=".2g"),
            "freq": slider(widgets.FloatSlider, "reference freq [rad/s]", s.freq, "sinusoid frequency",
                           min=FREQ_RANGE[0], max=FREQ_RANGE[1], step=0.5, readout_format=".1f"),
            "amplitude": slider(widgets.FloatSlider, "amplitude [rad]", s.amplitude, "sinusoid amplitude",
                                min=AMPLITUDE_RANGE[0], max=AMPLITUDE_RANGE[1], step=0.01, readout_format=".2f"),
            "friction": checkbox("Coulomb friction", s.friction, "friction with stiction in the plant"),
            "quantization": checkbox("sensor quantization", s.quantization, "12-bit ADC on both sensors"),
            "ts_ms": number_box("sample period [ms]", 1e3 * s.ts, "must divide the 10 s run"),
            "tau_ms": number_box("q1 filter tau [ms]", 1e3 * s.q1_filter_tau, "low-pass on q1; 0 = none"),
        }
        super().__init__(controls, "Live sweep: NPID against PID on the simulated SRV-02B (Section 6)",
                         figsize=FIGSIZE)
        self.model = model
        self.sweep_run = None
        self.m1_curve = None
        self.n_full_draws = 0
        self.n_fast_draws = 0
        self.n_deferred_draws = 0
        self.n_browser_draws = 0
        self._needs_full = True
        self._own_draw = False
        self.artists = LiveSweepArtists(self.figure)
        self.redraw = BlitRedraw(self.figure, self.artists.dynamic_artists())
        self.canvas.mpl_connect("draw_event", self._count_browser_draw)
        # layout: sliders beside the metrics, switches and text boxes below, then the figure
        c = self.controls
        sliders = widgets.VBox([c["m1"], c["q0"], c["freq"], c["amplitude"]], layout=widgets.Layout(min_width="400px"))
        switches = widgets.HBox([c["friction"], c["quantization"], c["ts_ms"], c["tau_ms"]])
        self.readout.layout = widgets.Layout(min_width="430px", max_width="520px")
        self.children = (self.children[0], widgets.HBox([sliders, self.readout]), switches, self.message, self.canvas)
        self.refresh()

    def _count_browser_draw(self, event) -> None:
        """Count the full draws this dashboard did not start (a browser view asked for them)."""
        if not self._own_draw:
            self.n_browser_draws += 1
            self._needs_full = False  # that draw showed the current artists

    @staticmethod
    def setting_for(values: dict) -> SweepSetting:
        """The SweepSetting of the control values (ms boxes converted to s; raises ValueError)."""
        return SweepSetting(
            m1=values["m1"], q0=values["q0"], freq=values["freq"], amplitude=values["amplitude"],
            friction=bool(values["friction"]), quantization=bool(values["quantization"]),
            ts=1e-3 * values["ts_ms"], q1_filter_tau=1e-3 * values["tau_ms"])

    def render(self, values: dict) -> None:
        setting = self.setting_for(values)
        run = self.model.run(setting)
        curve = self.model.curve(setting)
        with style_context():
            self._needs_full = self.artists.update(run, curve) or self._needs_full
        self.sweep_run, self.m1_curve = run, curve
        self.set_readout(self.readout_lines(run))

    def draw(self) -> None:
        """Draw now, fast when only m1-dependent artists moved (see :meth:`Dashboard.refresh`).

        The figure is drawn here rather than left to ``draw_idle`` so the repaint need not wait
        for the browser to ask for it.
        """
        # Frames are sent eagerly only once a browser view has connected (ipympl's
        # ``syncing_data_url`` is False) and has drawn a first frame it asked for itself.
        # Before a view connects, render into the Agg buffer only: ipympl 0.10 would store each
        # sent frame as a data URL without its "data:image/png;base64," prefix, which the
        # browser then fails to show. While the view is still setting up its canvas, leave the
        # frame to the view's own draw request (``draw_idle``): frames sent earlier can be lost
        # to its resize, and later frames are only differences.
        connected = not getattr(self.canvas, "syncing_data_url", False)
        self._own_draw = True
        try:
            if connected and self.n_browser_draws == 0:
                self.canvas.draw_idle()
                self.n_deferred_draws += 1
                self._needs_full = True
                return
            if self._needs_full:
                self.redraw.full(connected)
                self.n_full_draws += 1
            elif self.redraw.fast(connected):
                self.n_fast_draws += 1
            else:
                self.n_full_draws += 1
        finally:
            self._own_draw = False
        self._needs_full = False

    @staticmethod
    def readout_lines(run) -> list[str]:
        """The readout: the setting, then a PID / NPID / ratio table of the steady-state metrics."""
        cell = "style='padding:1px 8px;text-align:right;font-family:monospace'"
        head = "".join(f"<th {cell}>{h}</th>" for h in ("", "PID (m1 = 0)", f"NPID (m1 = {run.setting.m1:.1f})",
                                                        "NPID / PID"))
        body = "".join(
            f"<tr><td style='padding:1px 8px'>{html.escape(label)}</td><td {cell}>{pid}</td>"
            f"<td {cell}><b>{npid}</b></td><td {cell}>{ratio}</td></tr>"
            for label, pid, npid, ratio in run.metric_rows()
        )
        return [
            f"<div style='line-height:1.35'>{html.escape(run.setting_line())}</div>"
            f"<table class='npid-live-metrics' style='border-collapse:collapse;line-height:1.3'><tr>{head}</tr>{body}"
            "</table>"
            f"<div style='font-size:11px;line-height:1.3;color:{NOTE_COLOR}'>steady state: metrics over the window after 3 s "
            "(whole reference periods); chatter: RMS change of u per sample; high gain on: share of samples with "
            "k1 &gt; 0</div>",
        ]


def live_sweep(m1: float = SweepSetting.m1, **settings) -> LiveSweepDashboard:
    """The live sweep dashboard: drag m1 (and the rest) and see tracking, command, chatter and k1.

    Parameters
    ----------
    m1 : float
        Starting m1 [1] (Figure 4's 5).
    **settings
        Other starting values, fields of :class:`npid_lib.experiments.live_sweep.SweepSetting`: ``q0``,
        ``freq`` [rad/s], ``amplitude`` [rad], ``friction``, ``quantization``, ``ts`` [s],
        ``q1_filter_tau`` [s].

    Returns
    -------
    LiveSweepDashboard
        An ipywidgets VBox; display it (last expression of a cell).
    """
    known = {f.name for f in fields(SweepSetting)} - {"m1"}
    unknown = sorted(set(settings) - known)
    if unknown:
        raise ValueError(f"{unknown[0]}: not a live sweep setting; expected one of {sorted(known)}")
    setting = SweepSetting(m1=m1, **settings)
    return LiveSweepDashboard(setting, LiveSweep())
