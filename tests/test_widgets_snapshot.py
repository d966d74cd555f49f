"""widgets.snapshot: a dashboard displayed with its figure stored (widget state and image/png).

Built headless: the stored picture must be the canvas's current figure, prefixed as a PNG data
URL (ipympl 0.10 stores its own frames without the prefix), and taking it must not send a frame
through the web canvas nor count as a browser draw of the live sweep.
"""
from __future__ import annotations

import base64
import io

import matplotlib

matplotlib.use("Agg")
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from PIL import Image  # noqa: E402

from npid_lib import widgets  # noqa: E402
from npid_lib.widgets.snapshot import figure_png, with_snapshot  # noqa: E402

WIDGET_VIEW = "application/vnd.jupyter.widget-view+json"


@pytest.fixture(params=["live_sweep", "sector_explorer"])
def dash(request):
    return getattr(widgets, request.param)()


def test_bundle_holds_the_widget_view_and_the_picture(dash, monkeypatch):
    sent = []
    monkeypatch.setattr(dash.canvas, "send_binary", lambda data: sent.append(data))
    bundle = with_snapshot(dash)._repr_mimebundle_()
    assert bundle[WIDGET_VIEW]["model_id"] == dash.model_id
    png = base64.b64decode(bundle["image/png"])
    w, h = dash.canvas.get_width_height(physical=True)
    img = np.asarray(Image.open(io.BytesIO(png)).convert("RGB"))
    assert img.shape[:2] == (h, w)
    assert (img < 200).any(axis=-1).sum() > 2000  # a drawn figure, not a blank canvas
    assert dash.canvas._data_url == "data:image/png;base64," + bundle["image/png"]
    assert tuple(dash.canvas._size) == (w, h)
    assert "children=" not in bundle["text/plain"] and "JupyterLab" in bundle["text/plain"]
    assert sent == []  # no frame went through the web canvas


def test_live_sweep_picture_is_its_rendered_buffer_and_no_browser_draw():
    dash = widgets.live_sweep()
    before = np.asarray(dash.canvas.buffer_rgba()).copy()
    img = np.asarray(Image.open(io.BytesIO(figure_png(dash))).convert("RGBA")).astype(int)
    assert img.shape == before.shape
    assert np.mean(np.abs(img - before)) < 1.0  # the same picture, in 256 colours
    assert dash.n_browser_draws == 0 and dash.n_full_draws == 1


def test_only_dashboards():
    with pytest.raises(ValueError, match="^dashboard:"):
        with_snapshot(object())
