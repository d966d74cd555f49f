"""notebooks/13-sector-explorer.ipynb in real JupyterLab + headless Chromium.

Runs every cell, checks that no cell shows an error, moves the int e slider with real
keyboard events (timed) and a mouse drag, and checks that the ipympl figure repaints and the readout
follows. The slider-to-repaint time is measured and reported (record_property, stdout and
a file in the temporary folder); the target is <= 200 ms, but wall-clock time is not asserted.
"""
from __future__ import annotations

import re

from browser_harness import browser, changed_pixels, drag_handle, jupyterlab, open_notebook, readout_text, report_timing, screenshots_after  # noqa: F401 (fixtures)

NOTEBOOK = "13-sector-explorer.ipynb"
N_KEY_STEPS = 5


def test_sector_explorer_in_browser(open_notebook, jupyterlab, record_property):
    nb = open_notebook(NOTEBOOK)
    assert nb.errors == [], f"error outputs in {NOTEBOOK}: {nb.errors}"
    page = nb.page

    canvas = nb.figure_canvas()
    nb.wait_for_figure()  # the first ipympl frame has been painted
    page.wait_for_timeout(500)
    readout0 = readout_text(nb)
    assert "time to arrive (int e = 0): 0.3242 s" in readout0
    assert "CPB = 0.5658" in readout0 and "holds" in readout0
    assert "slice int e = 0 rad s" in readout0

    shots = jupyterlab.workdir / "screenshots"
    shots.mkdir(exist_ok=True)
    page.locator(".npid-dashboard").first.screenshot(path=str(shots / "dashboard-before.png"))
    before = canvas.screenshot(path=str(shots / "canvas-before.png"))

    # keyboard: focus the int e handle with a real click, then press ArrowRight step by step
    slider = nb.slider("slice int e")
    handle = slider.locator(".noUi-handle").first
    handle.click()
    page.wait_for_timeout(300)  # any repaint caused by the click lands before the baseline
    times, text_times = [], []
    for _ in range(N_KEY_STEPS):
        value_before = slider.locator(".widget-readout").inner_text()
        times.append(nb.wait_for_canvas_change(lambda: page.keyboard.press("ArrowRight"), text_selector=".npid-readout"))
        text_times.append(nb.last_text_ms)
        page.wait_for_function(
            "(v) => { const r = document.querySelector('.npid-readout');"
            " return r && !r.innerText.includes('slice int e = ' + v + ' rad s'); }",
            arg=value_before,
        )
    value_keys = float(slider.locator(".widget-readout").inner_text())
    assert value_keys > 0, "ArrowRight did not move the int e slider"
    page.wait_for_function(
        "(v) => document.querySelector('.npid-readout').innerText.includes('slice int e = ' + v + ' rad s')",
        arg=f"{value_keys:.3g}",
    )

    # mouse: drag the handle a third of the track to the right
    drag_handle(page, slider, handle, 1 / 3)
    value_drag = float(slider.locator(".widget-readout").inner_text())
    assert value_drag > value_keys + 5, f"dragging moved int e only to {value_drag}"
    page.wait_for_function(
        "(v) => document.querySelector('.npid-readout').innerText.includes('slice int e = ' + v + ' rad s')",
        arg=f"{value_drag:.3g}",
    )
    after = screenshots_after(page, canvas, shots, settle_ms=500)  # once the last repaint has landed

    changed = changed_pixels(before, after)
    assert changed > 500, f"the figure hardly changed after moving int e ({changed} pixels)"
    readout1 = readout_text(nb)
    assert readout1 != readout0
    assert re.search(r"slice int e = [0-9.]+ rad s", readout1)

    report_timing(
        record_property, jupyterlab.workdir, "browser-timing.txt", "sector explorer, int e slider", times, text_times,
        f"mouse drag to int e = {value_drag:.3g} rad s; notebook opened and run in {nb.run_s:.1f} s; "
        f"{changed} canvas pixels changed; screenshots in {shots}",
    )
