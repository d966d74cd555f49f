"""notebooks/12-live-sweep.ipynb in real JupyterLab + headless Chromium.

Runs every cell, checks that no cell shows an error, moves the m1 slider with real keyboard
events (each step timed) and then a mouse drag, and checks that the ipympl figure repaints,
the slider readout follows, and the dashboard's RMS figures change and equal those of the same
setting simulated in this process. The slider-to-repaint time is measured and reported
(record_property, stdout and ``browser-timing-live-sweep.txt`` in the temporary folder); the
target is <= 200 ms, but wall-clock time is not asserted.
"""
from __future__ import annotations

import re

import pytest

from browser_harness import READOUT_SELECTOR, browser, changed_pixels, drag_handle, jupyterlab, open_notebook, readout_text, report_timing, screenshots_after  # noqa: F401 (fixtures)

NOTEBOOK = "12-live-sweep.ipynb"
N_KEY_STEPS = 6
RMS_ROW = re.compile(r"RMS error \[mrad\]\s+([0-9.]+)\s+([0-9.]+)")
RMS_U_ROW = re.compile(r"RMS command \[V\]\s+([0-9.]+)\s+([0-9.]+)")


def _rms(text: str) -> tuple[float, float, float, float]:
    """(PID, NPID) RMS error [mrad] and (PID, NPID) RMS command [V] from the readout text."""
    e, u = RMS_ROW.search(text), RMS_U_ROW.search(text)
    assert e and u, f"no RMS rows in the readout: {text!r}"
    return float(e[1]), float(e[2]), float(u[1]), float(u[2])


def _expected(m1: float) -> tuple[float, float, float, float]:
    """The same numbers for the notebook's default setting at ``m1``, simulated here."""
    from npid_lib.experiments.live_sweep import LiveSweep, SweepSetting

    run = LiveSweep().run(SweepSetting(m1=m1))
    return (1e3 * run.pid_metrics["rms_error_rad"], 1e3 * run.metrics["rms_error_rad"],
            run.pid_metrics["rms_command_V"], run.metrics["rms_command_V"])


def _wait_for_m1_in_readout(nb, m1: float) -> None:
    nb.page.wait_for_function(
        "(s) => { const r = document.querySelector('%s'); return r && r.innerText.includes(s); }" % READOUT_SELECTOR,
        arg=f"m1 = {m1:.2f},",
    )


def _check_consistent(text: str, m1: float) -> None:
    got, want = _rms(text), _expected(m1)
    # printed with 3 decimals
    assert got == pytest.approx(want, abs=6e-4), f"readout {got} for m1 = {m1} but simulation gives {want}"


def test_live_sweep_in_browser(open_notebook, jupyterlab, record_property):
    nb = open_notebook(NOTEBOOK)
    assert nb.errors == [], f"error outputs in {NOTEBOOK}: {nb.errors}"
    page = nb.page

    canvas = nb.figure_canvas()
    nb.wait_for_figure(min_pixels=20000)  # the first ipympl frame has been painted
    page.wait_for_timeout(500)
    readout0 = readout_text(nb)
    assert "m1 = 5.00," in readout0 and "NPID / PID" in readout0
    _check_consistent(readout0, 5.0)
    assert page.locator(".npid-message").count() == 0 or not page.locator(".npid-message").first.is_visible()

    shots = jupyterlab.workdir / "screenshots-live-sweep"
    shots.mkdir(exist_ok=True)
    page.locator(".npid-dashboard").first.screenshot(path=str(shots / "dashboard-before.png"))
    before = canvas.screenshot(path=str(shots / "canvas-before.png"))

    # keyboard: focus the m1 handle with a real click, then press ArrowRight (0.1 per step)
    slider = nb.slider("m1")
    readout_value = slider.locator(".widget-readout")
    assert float(readout_value.inner_text()) == pytest.approx(5.0)
    handle = slider.locator(".noUi-handle").first
    handle.click()
    page.wait_for_timeout(300)  # any repaint caused by the click lands before the baseline
    times, text_times, m1 = [], [], 5.0
    for _ in range(N_KEY_STEPS):
        times.append(nb.wait_for_canvas_change(lambda: page.keyboard.press("ArrowRight"), text_selector=READOUT_SELECTOR))
        text_times.append(nb.last_text_ms)
        m1 = round(m1 + 0.1, 1)
        _wait_for_m1_in_readout(nb, m1)
        assert float(readout_value.inner_text()) == pytest.approx(m1)
    readout_keys = readout_text(nb)
    assert readout_keys != readout0
    _check_consistent(readout_keys, m1)
    assert _rms(readout_keys)[1] < _rms(readout0)[1], "more m1 should lower the RMS error here"

    # mouse: drag the handle a quarter of the track to the right (m1 up by about 2.5)
    drag_handle(page, slider, handle, 1 / 4)
    m1_drag = float(readout_value.inner_text())
    assert m1_drag > m1 + 1.5, f"dragging moved m1 only to {m1_drag}"
    _wait_for_m1_in_readout(nb, m1_drag)
    after = screenshots_after(page, canvas, shots, settle_ms=800)  # once the last repaint has landed

    changed = changed_pixels(before, after)
    assert changed > 2000, f"the figure hardly changed after moving m1 ({changed} pixels)"
    readout1 = readout_text(nb)
    _check_consistent(readout1, m1_drag)
    assert nb.errors == [] and page.locator(".jp-OutputArea-output[data-mime-type='application/vnd.jupyter.stderr']").count() == 0

    report_timing(
        record_property, jupyterlab.workdir, "browser-timing-live-sweep.txt", "live sweep, m1 slider", times, text_times,
        f"RMS error {_rms(readout0)[1]:.3f} mrad at m1 = 5.0, {_rms(readout_keys)[1]:.3f} at m1 = {m1:.1f}, "
        f"{_rms(readout1)[1]:.3f} at m1 = {m1_drag:.1f} (mouse drag); "
        f"notebook opened and run in {nb.run_s:.1f} s; {changed} canvas pixels changed; screenshots in {shots}",
    )
