"""The dashboards' common parts: the ipympl figure, the :class:`Dashboard` base class, the controls.

A dashboard is an ipywidgets ``VBox``: a title, a column of controls, an ipympl figure
canvas and a readout. The figure is a live ipympl canvas (the widget that
``%matplotlib widget`` would make), created directly with ``ipympl.backend_nbagg.Canvas``
(:func:`ipympl_figure`) so that the notebook's own backend (inline PNG figures) is left alone
and pyplot never sees the figure. On every control change the dashboard updates its artists
in place (``set_data``, or re-draws one contour collection) and draws; the figure is never
re-created.

To add a dashboard, subclass :class:`Dashboard`, pass the controls (built with
:func:`slider`, :func:`number_box`, :func:`checkbox`), and implement ``render(values)``; raise
``ValueError`` there for an invalid setting and the dashboard shows the message instead of a
traceback. :mod:`~npid_lib.widgets.sector_dashboard` and
:mod:`~npid_lib.widgets.sweep_dashboard` are the two examples.
"""
from __future__ import annotations

import html
import itertools
import math
import sys
import time
import warnings
from typing import Mapping, Sequence

import ipywidgets as widgets
import matplotlib as mpl
import numpy as np
from matplotlib.figure import Figure

from ..plots.style import style_context

#: Colour of the invalid-setting message (text and border).
MESSAGE_COLOR = "#aa0000"
#: Colour of the readouts' small print.
NOTE_COLOR = "#555555"

_FIGURE_NUMBERS = itertools.count(1000)


def _ipympl_backend():
    """Import ``ipympl.backend_nbagg`` without letting it switch the process's backend.

    ``import ipympl`` calls ``matplotlib.use('module://ipympl.backend_nbagg')`` when
    matplotlib is already imported, which would close every pyplot figure and turn the
    notebook's inline PNG figures into widgets. The raw rcParams entries are restored.
    """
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
    with style_context():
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
            f"<div class='npid-message' style='color:{MESSAGE_COLOR};border:1px solid {MESSAGE_COLOR};padding:4px'>"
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


def slider(kind, description: str, value: float, tooltip: str, **kw):
    """A slider of class ``kind`` (FloatSlider, FloatLogSlider, ...) in the dashboards' layout (updates while dragged)."""
    return kind(
        value=value, description=description, tooltip=tooltip, continuous_update=True,
        readout_format=kw.pop("readout_format", ".3g"), style={"description_width": "150px"},
        layout=widgets.Layout(width="390px"), **kw,
    )


def number_box(description: str, value: float, tooltip: str):
    """A float text box styled like the dashboards' sliders (changes apply on Enter or leaving the box)."""
    return widgets.FloatText(value=value, description=description, tooltip=tooltip, continuous_update=False,
                             style={"description_width": "150px"}, layout=widgets.Layout(width="260px"))


def checkbox(description: str, value: bool, tooltip: str):
    """A check box in the dashboards' layout."""
    return widgets.Checkbox(value=value, description=description, tooltip=tooltip, indent=False,
                            layout=widgets.Layout(width="190px"))
