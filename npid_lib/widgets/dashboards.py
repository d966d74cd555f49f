"""Interactive dashboards for the notebooks (the only module that imports ipywidgets).

A dashboard is an ipywidgets ``VBox``: a title, a column of controls, an ipympl figure
canvas and a readout. The figure is a live ipympl canvas (the widget that
``%matplotlib widget`` would make), created directly with ``ipympl.backend_nbagg.Canvas``
so that the notebook's own backend (inline PNG figures) is left alone and pyplot never sees
the figure. On every control change the dashboard updates its artists in place
(``set_data``, or re-draws one contour collection) and calls ``canvas.draw_idle()``; the
figure is never re-created.

To add a dashboard, subclass :class:`Dashboard`, pass the controls, and implement
``render(values)``; raise ``ValueError`` there for an invalid setting and the dashboard shows
the message instead of a traceback. :func:`sector_explorer` is the first example.
"""
from __future__ import annotations

import html
import itertools
import math
import time
import warnings
from typing import Mapping, Sequence

import ipywidgets as widgets
import matplotlib as mpl
import numpy as np
from matplotlib.figure import Figure

from ..plots import sectors as plots
from ..theory import sector_fraction, sectors
from ..theory.design import NPIDDesign

_FIGURE_NUMBERS = itertools.count(1000)


def _ipympl_backend():
    """Import ``ipympl.backend_nbagg`` without letting it switch the process's backend.

    ``import ipympl`` calls ``matplotlib.use('module://ipympl.backend_nbagg')`` when
    matplotlib is already imported, which would close every pyplot figure and turn the
    notebook's inline PNG figures into widgets. The raw rcParams entries are restored.
    """
    import sys

    if "ipympl.backend_nbagg" in sys.modules:
        return sys.modules["ipympl.backend_nbagg"]
    rc = mpl.rcParams
    saved = {key: dict.__getitem__(rc, key) for key in ("backend", "backend_fallback")}
    try:
        # make ipympl's matplotlib.use() a no-op: it only acts when the backend differs
        dict.__setitem__(rc, "backend", "module://ipympl.backend_nbagg")
        import ipympl.backend_nbagg as nbagg
    finally:
        for key, value in saved.items():
            dict.__setitem__(rc, key, value)
    return nbagg


def ipympl_figure(figsize: Sequence[float] = (7.6, 4.6), dpi: float = 100.0):
    """A matplotlib ``Figure`` drawn on an ipympl canvas widget (not registered with pyplot).

    Parameters
    ----------
    figsize : (float, float)
        Size [inch].
    dpi : float
        Resolution [dots per inch].

    Returns
    -------
    figure : matplotlib.figure.Figure
    canvas : ipympl.backend_nbagg.Canvas
        The widget to place in a box; ``canvas.draw_idle()`` repaints it in the browser.
    """
    nbagg = _ipympl_backend()
    with plots.style_context():
        fig = Figure(figsize=tuple(figsize), dpi=dpi)
    canvas = nbagg.Canvas(fig)
    with warnings.catch_warnings():
        # ipympl 0.10's Toolbar passes the canvas on to traitlets, which warns; harmless
        warnings.filterwarnings("ignore", message=r"Passing unrecognized arguments to super\(Toolbar\)",
                                category=DeprecationWarning)
        nbagg.FigureManager(canvas, next(_FIGURE_NUMBERS))
    canvas.header_visible = False
    canvas.footer_visible = False
    canvas.resizable = False
    canvas.toolbar_visible = "fade-in-fade-out"
    return fig, canvas


class Dashboard(widgets.VBox):
    """Controls, a live ipympl figure and a readout in one ``VBox``; subclass and define ``render``.

    Parameters
    ----------
    controls : mapping of str to ipywidgets.ValueWidget
        Named controls, shown in order in a column left of the figure; any change of a
        ``value`` calls :meth:`refresh`.
    title : str
        Heading (plain text, escaped).
    figsize : (float, float)
        Figure size [inch].

    Attributes
    ----------
    figure, canvas : the ipympl figure and its canvas widget
    controls : dict of the control widgets
    readout : ipywidgets.HTML, the text the subclass writes (``set_readout``)
    message : ipywidgets.HTML, shown only while the setting is invalid
    n_updates : int, successful renders so far
    last_update_s : float, kernel-side time of the last render incl. Agg draw [s]
    """

    def __init__(self, controls: Mapping[str, widgets.Widget], title: str, figsize=(7.6, 4.6)):
        self.controls = dict(controls)
        self.figure, self.canvas = ipympl_figure(figsize)
        self.readout = widgets.HTML(layout=widgets.Layout(min_width="320px"))
        self.message = widgets.HTML(layout=widgets.Layout(display="none"))
        self.n_updates = 0
        self.last_update_s = math.nan
        self.error: str | None = None
        heading = widgets.HTML(f"<b>{html.escape(title)}</b>")
        column = widgets.VBox(list(self.controls.values()), layout=widgets.Layout(min_width="400px"))
        super().__init__([heading, widgets.HBox([column, self.canvas]), self.message, self.readout])
        self.add_class("npid-dashboard")
        for w in self.controls.values():
            w.observe(self._on_change, names="value")

    # -- to be defined by a subclass
    def render(self, values: dict) -> None:  # pragma: no cover - abstract
        """Update the figure's artists and the readout for ``values`` (no ``draw`` needed)."""
        raise NotImplementedError

    # -- plumbing
    def values(self) -> dict:
        """Current control values by name."""
        return {name: w.value for name, w in self.controls.items()}

    def set_readout(self, lines: Sequence[str]) -> None:
        """Show ``lines`` (HTML fragments) in the readout, one per line."""
        self.readout.value = "<div class='npid-readout'>" + "<br>".join(lines) + "</div>"

    def show_message(self, text: str) -> None:
        """Show a red message box (invalid setting) above the readout."""
        self.error = text
        self.message.value = (
            "<div class='npid-message' style='color:#a00;border:1px solid #a00;padding:4px'>"
            f"Invalid setting: {html.escape(text)}</div>"
        )
        self.message.layout.display = "block"

    def clear_message(self) -> None:
        """Hide the message box."""
        self.error = None
        self.message.value = ""
        self.message.layout.display = "none"

    def refresh(self) -> None:
        """Render the current values; an invalid setting shows its message instead of raising."""
        t0 = time.perf_counter()
        try:
            self.render(self.values())
        except (ValueError, np.linalg.LinAlgError) as exc:
            self.show_message(str(exc))
            return
        self.clear_message()
        self.draw()
        self.n_updates += 1
        self.last_update_s = time.perf_counter() - t0

    def draw(self) -> None:
        """Show the rendered figure; by default ask the browser to repaint (``draw_idle``)."""
        self.canvas.draw_idle()

    def _on_change(self, change) -> None:
        self.refresh()


def _slider(kind, description: str, value: float, tooltip: str, **kw):
    return kind(
        value=value, description=description, tooltip=tooltip, continuous_update=True,
        readout_format=kw.pop("readout_format", ".3g"), style={"description_width": "150px"},
        layout=widgets.Layout(width="390px"), **kw,
    )


class SectorExplorer(Dashboard):
    """Figure 8 live: the high-gain sector in the (e, edot) plane for chosen Q_L, K1 and int e.

    Built by :func:`sector_explorer`. The plant A, B, C and the low-gain K0 come from the
    base design; Q_L = diag(q_edot, q_e, q_int e) and K1 come from the controls.
    """

    def __init__(self, design: NPIDDesign, e_range, edot_range, num: int, n_samples: int, seed: int):
        if design.n != 3:
            raise ValueError(f"design: the sector explorer needs three states (edot, e, int e), got n = {design.n}")
        self.base = design
        self.e_range, self.edot_range, self.num = e_range, edot_range, num
        self.n_samples, self.seed = n_samples, seed
        v, p = design.velocity_index, design.position_index
        i = sectors.other_index(design)
        self.order = (v, p, i)
        ql = np.diag(design.Q_L)
        k1 = design.K_high[0].ravel()
        log = dict(base=10, min=-3, max=3, step=0.05, readout_format=".3g")
        controls = {
            "q_edot": _slider(widgets.FloatLogSlider, "Q_L edot", ql[v], "Q_L weight on edot", **log),
            "q_e": _slider(widgets.FloatLogSlider, "Q_L e", ql[p], "Q_L weight on e", **log),
            "q_int": _slider(widgets.FloatLogSlider, "Q_L int e", ql[i], "Q_L weight on int e", **log),
            "k1_edot": _slider(widgets.FloatSlider, "K1 edot [V s/rad]", k1[v], "K1 velocity component",
                               min=-10.0, max=10.0, step=0.05),
            "k1_e": _slider(widgets.FloatSlider, "K1 e [V/rad]", k1[p], "K1 position component",
                            min=-100.0, max=100.0, step=0.01),
            "k1_int": _slider(widgets.FloatSlider, "K1 int e [V/(rad s)]", k1[i], "K1 integral component",
                              min=-300.0, max=300.0, step=1.0),
            "int_e": _slider(widgets.FloatSlider, "slice int e [rad s]", 0.0, "int e of the slice",
                             min=-20.0, max=20.0, step=0.5),
        }
        super().__init__(controls, "Sectors on which high gain is enabled (Figure 8, Section 6.1)", figsize=(6.4, 4.4))
        self._design_key = None
        self._design: NPIDDesign | None = None
        self._fractions: tuple = ()
        self.ax = self.figure.add_subplot(1, 1, 1)
        with plots.style_context():
            sl = sectors.sector_slice(design, 0.0, e_range, edot_range, num)
            # no matplotlib legend here (it costs a third of each redraw): the key is HTML
            self.panel = plots.SectorArtists(self.ax, sl, design.sector_lines(0), legend=False)
            self.figure.subplots_adjust(left=0.13, right=0.97, bottom=0.12, top=0.92)
        self.refresh()

    def design_for(self, values: dict) -> NPIDDesign:
        """The NPIDDesign for the controls' Q_L and K1 (raises ValueError when invalid)."""
        v, p, i = self.order
        ql = np.zeros(3)
        ql[[v, p, i]] = [values["q_edot"], values["q_e"], values["q_int"]]
        k1 = np.zeros(3)
        k1[[v, p, i]] = [values["k1_edot"], values["k1_e"], values["k1_int"]]
        if not np.any(k1):
            raise ValueError("K1: expected a nonzero high-gain direction, got K1 = [0, 0, 0] (no high-gain term)")
        key = (tuple(ql), tuple(k1))
        if key != self._design_key:
            b = self.base
            d = NPIDDesign(b.A, b.B, b.C, b.K0, [k1], np.diag(ql), b.velocity_index, b.position_index)
            self._design, self._design_key = d, key
            self._fractions = (
                sector_fraction.fraction_exact(d),
                sector_fraction.fraction_monte_carlo(d, n_samples=self.n_samples, seed=self.seed),
            )
        return self._design

    def render(self, values: dict) -> None:
        d = self.design_for(values)
        sl = sectors.sector_slice(d, values["int_e"], self.e_range, self.edot_range, self.num)
        lines = d.sector_lines(0)
        with plots.style_context():
            self.panel.update(sl, lines)
        self.set_readout(self.readout_lines(d, sl, lines))

    def readout_lines(self, d: NPIDDesign, sl: sectors.SectorSlice, lines) -> list[str]:
        """The readout's HTML lines: K1, time to arrive, CPB test, rest axis, fractions."""
        v, p, i = self.order
        k1 = d.K_high[0].ravel()
        exact, mc = self._fractions
        tta = ", ".join(f"{ln.time_to_arrive_s:.4f} s" for ln in lines) or "none (no boundary line in II/IV)"
        cpb = d.cpb
        holds = "holds" if cpb > 0 else "does NOT hold"
        rest = sectors.rest_axis_in_sector(d)
        return [
            f"Q_L = diag({d.Q_L[v, v]:.3g}, {d.Q_L[p, p]:.3g}, {d.Q_L[i, i]:.3g}); "
            f"K1 = [{k1[v]:.4g}, {k1[p]:.4g}, {k1[i]:.4g}] (edot, e, int e)",
            f"slice int e = {sl.int_e:.3g} rad s; time to arrive (int e = 0): {tta}",
            f"CPB = {cpb:.4f}: Proposition 3 (Eqn 31) {holds} (friction compensation for K1 along C)",
            f"rest axis edot = 0, e != 0 in the sector for this K1: {'yes' if rest else 'no'} "
            f"(Q_k1[e,e] = {d.Q_k[0][p, p]:.4f})",
            f"fraction of state space with high gain allowed: {exact.value:.4f} exact (1 - angle(PB, K1')/pi); "
            f"Monte Carlo {mc.value:.4f} +- {mc.stderr:.4f} (N = {mc.n_points}, seed {self.seed}); "
            "directions uniform in (edot [rad/s], e [rad], int e [rad s])",
            f"share of this window allowed: {100 * sl.window_fraction:.1f} %",
            f"<span style='background:{plots.HIGH_GAIN_COLOR}'>&nbsp;shaded&nbsp;</span>: high gain allowed "
            "(x' Q_k1 x >= 0); black: sector boundary in this slice; "
            f"<span style='color:{plots.TIME_TO_ARRIVE_COLOR}'>red dashed</span>: time-to-arrive line of the slice int e = 0",
        ]


def sector_explorer(
    design: NPIDDesign | None = None,
    e_range: Sequence[float] = sectors.E_RANGE,
    edot_range: Sequence[float] = sectors.EDOT_RANGE,
    num: int = 201,
    n_samples: int = 20_000,
    seed: int = sector_fraction.MC_SEED,
) -> SectorExplorer:
    """The sector explorer dashboard: Q_L, K1 and the int e slice against Figure 8.

    Parameters
    ----------
    design : NPIDDesign, optional
        Base design (plant, K0, default Q_L and K1); the paper's Section 6 design by default.
    e_range : (float, float)
        Window of e [rad].
    edot_range : (float, float)
        Window of edot [rad/s].
    num : int
        Grid points per axis of the slice.
    n_samples : int
        Monte Carlo unit vectors for the fraction of state space.
    seed : int
        Monte Carlo seed.

    Returns
    -------
    SectorExplorer
        An ipywidgets VBox; display it (last expression of a cell).
    """
    if design is None:
        from ..theory.design import paper_design

        design = paper_design()
    return SectorExplorer(design, tuple(e_range), tuple(edot_range), num, n_samples, seed)


# ============================================================================ live sweep (notebook 12)
from dataclasses import fields as _fields  # noqa: E402

from ..experiments import live_sweep as live_sweep_maths  # noqa: E402

def _number_box(description: str, value: float, tooltip: str):
    """A float text box styled like the dashboards' sliders (changes apply on Enter or leaving the box)."""
    return widgets.FloatText(value=value, description=description, tooltip=tooltip, continuous_update=False,
                             style={"description_width": "150px"}, layout=widgets.Layout(width="260px"))


def _checkbox(description: str, value: bool, tooltip: str):
    return widgets.Checkbox(value=value, description=description, tooltip=tooltip, indent=False,
                            layout=widgets.Layout(width="190px"))


class LiveSweepDashboard(Dashboard):
    """The live sweep: one NPID setting against its PID baseline, and the RMS error against m1.

    Built by :func:`live_sweep`. Controls: m1 (0 to 10), q0 (log scale, 1e-4 to 1e-1), the
    reference frequency [rad/s] and amplitude [rad], friction and quantization on/off, the sample
    period and the q1 filter time constant (text boxes in ms). The numbers come from
    :class:`npid_lib.live_sweep.LiveSweep` (PID baseline and m1 curve cached per setting), the
    figure from :class:`npid_lib.plots_live_sweep.LiveSweepArtists` on the ipympl canvas.

    When only m1 changes, only the m1-dependent artists are repainted over a saved background
    (:class:`npid_lib.plots_live_sweep.BlitRedraw`) and the changed pixels are sent at once;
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

    def __init__(self, setting: "live_sweep_maths.SweepSetting", model: "live_sweep_maths.LiveSweep"):
        from ..plots import live_sweep as plots_live_sweep

        s = setting
        q0_lo, q0_hi = live_sweep_maths.Q0_LOG10_RANGE
        controls = {
            "m1": _slider(widgets.FloatSlider, "m1", s.m1, "maximum high-gain coefficient (Eqn 35); 0 is PID",
                          min=live_sweep_maths.M1_RANGE[0], max=live_sweep_maths.M1_RANGE[1], step=0.1,
                          readout_format=".1f"),
            "q0": _slider(widgets.FloatLogSlider, "q0 (log scale)", s.q0, "transition width of Eqn (35)",
                          base=10, min=q0_lo, max=q0_hi, step=live_sweep_maths.Q0_LOG10_STEP, readout_format=".2g"),
            "freq": _slider(widgets.FloatSlider, "reference freq [rad/s]", s.freq, "sinusoid frequency",
                            min=live_sweep_maths.FREQ_RANGE[0], max=live_sweep_maths.FREQ_RANGE[1], step=0.5,
                            readout_format=".1f"),
            "amplitude": _slider(widgets.FloatSlider, "amplitude [rad]", s.amplitude, "sinusoid amplitude",
                                 min=live_sweep_maths.AMPLITUDE_RANGE[0], max=live_sweep_maths.AMPLITUDE_RANGE[1],
                                 step=0.01, readout_format=".2f"),
            "friction": _checkbox("Coulomb friction", s.friction, "friction with stiction in the plant"),
            "quantization": _checkbox("sensor quantization", s.quantization, "12-bit ADC on both sensors"),
            "ts_ms": _number_box("sample period [ms]", 1e3 * s.ts, "must divide the 10 s run"),
            "tau_ms": _number_box("q1 filter tau [ms]", 1e3 * s.q1_filter_tau, "low-pass on q1; 0 = none"),
        }
        super().__init__(controls, "Live sweep: NPID against PID on the simulated SRV-02B (Section 6)",
                         figsize=plots_live_sweep.FIGSIZE)
        self.model = model
        self.sweep_run = None
        self.m1_curve = None
        self.n_full_draws = 0
        self.n_fast_draws = 0
        self.n_deferred_draws = 0
        self.n_browser_draws = 0
        self._needs_full = True
        self._own_draw = False
        self.artists = plots_live_sweep.LiveSweepArtists(self.figure)
        self.redraw = plots_live_sweep.BlitRedraw(self.figure, self.artists.dynamic_artists())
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
    def setting_for(values: dict) -> "live_sweep_maths.SweepSetting":
        """The SweepSetting of the control values (ms boxes converted to s; raises ValueError)."""
        return live_sweep_maths.SweepSetting(
            m1=values["m1"], q0=values["q0"], freq=values["freq"], amplitude=values["amplitude"],
            friction=bool(values["friction"]), quantization=bool(values["quantization"]),
            ts=1e-3 * values["ts_ms"], q1_filter_tau=1e-3 * values["tau_ms"])

    def render(self, values: dict) -> None:
        setting = self.setting_for(values)
        run = self.model.run(setting)
        curve = self.model.curve(setting)
        with plots.style_context():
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
            "<div style='font-size:11px;line-height:1.3;color:#555'>steady state: metrics over the window after 3 s "
            "(whole reference periods); chatter: RMS change of u per sample; high gain on: share of samples with "
            "k1 &gt; 0</div>",
        ]


def live_sweep(m1: float = live_sweep_maths.FIGURE4_M1, **settings) -> LiveSweepDashboard:
    """The live sweep dashboard: drag m1 (and the rest) and see tracking, command, chatter and k1.

    Parameters
    ----------
    m1 : float
        Starting m1 [1] (Figure 4's 5).
    **settings
        Other starting values, fields of :class:`npid_lib.live_sweep.SweepSetting`: ``q0``,
        ``freq`` [rad/s], ``amplitude`` [rad], ``friction``, ``quantization``, ``ts`` [s],
        ``q1_filter_tau`` [s].

    Returns
    -------
    LiveSweepDashboard
        An ipywidgets VBox; display it (last expression of a cell).
    """
    known = {f.name for f in _fields(live_sweep_maths.SweepSetting)} - {"m1"}
    unknown = sorted(set(settings) - known)
    if unknown:
        raise ValueError(f"{unknown[0]}: not a live sweep setting; expected one of {sorted(known)}")
    setting = live_sweep_maths.SweepSetting(m1=m1, **settings)
    return LiveSweepDashboard(setting, live_sweep_maths.LiveSweep())
