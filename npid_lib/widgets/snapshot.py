"""A dashboard displayed with its current figure stored: live with a kernel, a picture without one.

A dashboard's figure is a live ipympl canvas that asks the kernel for every frame. A notebook
saved after a headless run (``jupyter nbconvert --execute``) therefore stores the dashboard's
widget state with an empty canvas, and a reader without a kernel or without the widget
(GitHub, an untrusted notebook in JupyterLab) sees only its repr,
``LiveSweepDashboard(children=...``. :func:`with_snapshot` displays the dashboard with its
figure as it is now, twice over:

* in the canvas's widget state (``_data_url``, a PNG data URL, and ``_size``), which ipympl
  paints where stored widget state is rendered without a kernel;
* as an ``image/png`` beside the widget view in the output, which a front end shows in its
  place when it cannot show the widget.

With a kernel the live dashboard is shown as before, and ipympl replaces the stored picture by
the kernel's first frame. No frame is sent through the web canvas here (the dashboards send
none before the browser view connects, see :mod:`npid_lib.widgets.sweep_dashboard`): the
picture is read from the canvas's Agg buffer, which is rendered first if the dashboard has
never been drawn.
"""
from __future__ import annotations

import base64
import io

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from PIL import Image

from ..plots.style import style_context
from .base import Dashboard

__all__ = ["SnapshotView", "figure_png", "with_snapshot"]


def figure_png(dashboard: Dashboard) -> bytes:
    """The dashboard's figure as last rendered, as PNG bytes (rendered now if it never was).

    Parameters
    ----------
    dashboard : Dashboard
        Any dashboard of :mod:`npid_lib.widgets`.

    Returns
    -------
    bytes
        A PNG of the canvas at its physical pixel size (256 colours when the figure is opaque).
    """
    if not isinstance(dashboard, Dashboard):
        raise ValueError(f"dashboard: expected a npid_lib.widgets Dashboard, got {type(dashboard).__name__}")
    canvas = dashboard.canvas
    if getattr(canvas, "renderer", None) is None:
        # render into the Agg buffer only: FigureCanvasAgg.draw sends nothing to the browser
        with style_context():
            FigureCanvasAgg.draw(canvas)
    rgba = np.asarray(canvas.buffer_rgba())
    image = Image.fromarray(rgba)
    if np.all(rgba[..., 3] == 255):
        # an opaque figure: 256 colours keep its look at a third of the size (it is stored twice)
        image = image.convert("RGB").quantize(256)
    with io.BytesIO() as buf:
        image.save(buf, format="png", optimize=True)
        return buf.getvalue()


class SnapshotView:
    """Displays a dashboard: the live widget, with its current figure stored (see the module docstring).

    Parameters
    ----------
    dashboard : Dashboard
        The dashboard to show; it is left unchanged apart from its canvas's stored picture.
    """

    def __init__(self, dashboard: Dashboard):
        if not isinstance(dashboard, Dashboard):
            raise ValueError(f"dashboard: expected a npid_lib.widgets Dashboard, "
                             f"got {type(dashboard).__name__}")
        self.dashboard = dashboard

    def _repr_mimebundle_(self, include=None, exclude=None, **kwargs) -> dict:
        png = figure_png(self.dashboard)
        encoded = base64.b64encode(png).decode("ascii")
        canvas = self.dashboard.canvas
        width, height = canvas.get_width_height(physical=True)
        ratio = float(getattr(canvas, "device_pixel_ratio", 1.0) or 1.0)
        # the picture ipympl shows from stored widget state (it keeps _data_url to itself once a
        # browser view has connected, so a live view is not affected)
        canvas._size = (width / ratio, height / ratio)
        canvas._data_url = f"data:image/png;base64,{encoded}"
        bundle = dict(self.dashboard._repr_mimebundle_(**kwargs))
        bundle["image/png"] = encoded
        bundle["text/plain"] = (f"{type(self.dashboard).__name__}: a live dashboard; open the notebook in "
                                "JupyterLab and run its cells to use it")
        return bundle

    def __repr__(self) -> str:
        return f"SnapshotView({type(self.dashboard).__name__})"


def with_snapshot(dashboard: Dashboard) -> SnapshotView:
    """The dashboard, to display as the last expression of a cell, with its current figure stored.

    Parameters
    ----------
    dashboard : Dashboard
        Built by :func:`npid_lib.widgets.live_sweep` or :func:`npid_lib.widgets.sector_explorer`.

    Returns
    -------
    SnapshotView
        Shows the live dashboard where a kernel runs it, and its figure as a picture in the
        saved notebook (widget state and ``image/png``).
    """
    return SnapshotView(dashboard)
