"""`make dashboards`: the dashboards as Voila apps, driven in headless Chromium.

`make dashboards PORT=... DASHBOARD_ROOT=... APPS_DIR=...` is started on a copy of the dashboard
notebooks (found as book/build.py finds them) plus one dashboard that fails on purpose. The test
reads the URLs it prints (one per dashboard, with the token), checks that the token is required,
that the apps' folder holds the apps only, without an exercise or an nbgrader cell, and that
no other notebook can be opened (404). In a browser context that may reach only that server:
each app is ready (figure painted, sliders shown) within 30 s with the dashboard in the first
screen, shows no code cell and none of its code, no exercise, no check's "right." and no
"Run All Cells" instruction, loads nothing from the web (FontAwesome included) and none of
the lab extensions the apps leave out (nbgrader's, Notebook 7's), and its first slider, stepped with the keyboard and then
dragged with the mouse, repaints the ipympl figure and changes the readout. The time from each
slider step to the repaint is reported (stdout, record_property and ``voila-timing.txt``),
never asserted. The failing dashboard shows its error in the page.
"""
from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import time
import urllib.error
import urllib.request

import pytest

from book_helpers import book_script

from browser_harness import (NOTEBOOKS, READOUT_SELECTOR, REPO, NotebookPage, browser, changed_pixels,  # noqa: F401
                             drag_handle, free_port, median_ms, printed_matches)

APP_READY_S = 30.0
#: Served by Voila from the "npid" template (book/voila-template/), not from a CDN.
FONTAWESOME_CSS = ("voila/templates/npid/static/fontawesome/css/all.min.css",
                   "voila/templates/npid/static/fontawesome/css/v4-shims.min.css")
N_KEY_STEPS = 4
BROKEN = "99-broken-dashboard.ipynb"
BROKEN_MESSAGE = "this dashboard fails on purpose (test_browser_voila)"
#: A notebook that is not a dashboard: copied beside them, it must not be served.
OTHER = "11-table2-friction-residual.ipynb"
#: What only the coursework prints or says (an app holds none of it).
COURSEWORK_TEXT = ("Exercise", "right.", "not yet", "Model answer", "Run All Cells", "BEGIN SOLUTION")


def _broken_notebook() -> dict:
    """A dashboard (its cell stores a widget view, so it becomes an app) whose build fails."""
    view = {"output_type": "display_data", "metadata": {},
            "data": {"application/vnd.jupyter.widget-view+json": {"model_id": "0", "version_major": 2,
                                                                  "version_minor": 0}}}
    cells = [
        {"cell_type": "markdown", "id": "title", "metadata": {}, "source": "# A dashboard whose build fails"},
        {"cell_type": "code", "id": "setup", "metadata": {}, "execution_count": None, "outputs": [],
         "source": "import sys"},
        {"cell_type": "markdown", "id": "shows", "metadata": {}, "source": "## The dashboard\n\nIt fails."},
        {"cell_type": "code", "id": "fails", "metadata": {}, "execution_count": None, "outputs": [view],
         "source": f"raise ValueError({BROKEN_MESSAGE!r})"},
    ]
    return {"cells": cells, "metadata": {"kernelspec": {"name": "python3", "display_name": "Python 3", "language": "python"}},
            "nbformat": 4, "nbformat_minor": 5}


@pytest.fixture(scope="module")
def voila(tmp_path_factory):
    """(base URL, token, {notebook name: URL}, apps folder): `make dashboards` on a copy, stopped at the end."""
    apps = book_script("build").dashboards(NOTEBOOKS)
    assert {"12", "13"} <= {p.name[:2] for p in apps}, f"dashboards found: {apps}"
    root = tmp_path_factory.mktemp("dashboards")
    for nb in apps:
        shutil.copy2(nb, root / nb.name)
    (root / BROKEN).write_text(json.dumps(_broken_notebook()))
    (root / OTHER).write_text((NOTEBOOKS / OTHER).read_text())  # not a dashboard: never served
    apps_dir = tmp_path_factory.mktemp("apps")
    port = free_port()
    runtime = tmp_path_factory.mktemp("jupyter-runtime")
    env = dict(os.environ, JUPYTER_RUNTIME_DIR=str(runtime), JUPYTER_TOKEN="")
    env.pop("MPLBACKEND", None)  # the apps' kernels use ipympl
    proc = subprocess.Popen(["make", "--no-print-directory", "dashboards", f"PORT={port}", f"DASHBOARD_ROOT={root}",
                             f"APPS_DIR={apps_dir}"],
                            cwd=REPO, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            start_new_session=True)
    log: list[str] = []
    try:
        deadline = time.monotonic() + 60
        pattern = rf"(http://127\.0\.0\.1:{port}/voila/render/([\w.-]+\.ipynb)\?token=([0-9a-f]+))"
        urls = {m[2]: m[1] for m in printed_matches(proc, pattern, len(apps) + 1, deadline, log)}
        assert sorted(urls) == sorted([p.name for p in apps] + [BROKEN]), \
            "make dashboards did not print the apps' URLs:\n" + "".join(log)
        token = next(iter(urls.values())).split("token=")[1]
        base = f"http://127.0.0.1:{port}/"
        status = None
        while status is None and time.monotonic() < deadline:  # the URLs are printed just before it listens
            try:
                with urllib.request.urlopen(f"{base}api/status?token={token}", timeout=5) as r:
                    status = r.status
            except urllib.error.HTTPError as e:
                status = e.code
            except OSError:
                time.sleep(0.2)
        assert status is not None, "Voila did not answer:\n" + "".join(log)
        yield base, token, urls, apps_dir
    finally:
        try:
            os.killpg(os.getpgid(proc.pid), signal.SIGTERM)
            proc.wait(timeout=15)
        except (ProcessLookupError, subprocess.TimeoutExpired):
            try:
                os.killpg(os.getpgid(proc.pid), signal.SIGKILL)
            except ProcessLookupError:
                pass


@pytest.fixture(scope="module")
def local_only(browser, voila):
    """A browser context that may reach only the Voila server; ``blocked`` lists the rest."""
    base = voila[0]
    context = browser.new_context(viewport={"width": 1500, "height": 1100})
    blocked: list[str] = []

    def guard(route):
        url = route.request.url
        if url.startswith((base, "ws://127.0.0.1", "data:", "blob:", "about:")):
            route.continue_()
        else:
            blocked.append(url)
            route.abort("blockedbyclient")

    loaded: list[str] = []
    context.route("**/*", guard)
    context.on("response", lambda r: loaded.append(r.url) if r.ok else None)
    context.blocked, context.loaded = blocked, loaded
    yield context
    context.close()


def test_the_token_is_required(voila):
    base, token, urls, _ = voila
    name = next(iter(urls))
    req = urllib.request.Request(f"{base}voila/render/{name}")
    opener = urllib.request.build_opener(_NoRedirect)
    with pytest.raises(urllib.error.HTTPError) as refused:
        opener.open(req, timeout=10)
    assert refused.value.code in (302, 403), refused.value.code
    assert len(token) >= 32


def test_the_apps_folder_holds_the_apps_only(voila):
    _, _, urls, apps_dir = voila
    assert sorted(p.name for p in apps_dir.iterdir()) == sorted(urls)
    for name in urls:
        cells = json.loads((apps_dir / name).read_text())["cells"]
        assert not [c for c in cells if "nbgrader" in c.get("metadata", {})], f"{name}: an nbgrader cell"
        text = "".join("".join(c["source"]) for c in cells)
        assert not [t for t in COURSEWORK_TEXT if t in text], f"{name}: coursework in the app"
        assert not any(c.get("outputs") for c in cells if c["cell_type"] == "code"), f"{name}: stored outputs"


@pytest.mark.parametrize("path", [f"voila/render/{OTHER}", f"voila/files/{OTHER}", "voila/render/notebooks/" + OTHER])
def test_no_other_notebook_is_served(voila, path):
    base, token, _, _ = voila
    with pytest.raises(urllib.error.HTTPError) as refused:
        urllib.request.urlopen(f"{base}{path}?token={token}", timeout=30)
    # Voila's files handler refuses every .ipynb (403, the apps' own too); render says 404
    assert refused.value.code in ((403, 404) if path.startswith("voila/files/") else (404,)), (path, refused.value.code)


class _NoRedirect(urllib.request.HTTPRedirectHandler):
    def redirect_request(self, *args, **kwargs):
        return None


def _first_code_lines(name: str) -> list[str]:
    """A distinctive line of each code cell of the notebook (none may show in the app)."""
    cells = json.loads((NOTEBOOKS / name).read_text())["cells"]
    prose = "".join("".join(c["source"]) for c in cells if c["cell_type"] == "markdown")  # may quote code
    out = []
    for c in cells:
        if c["cell_type"] == "code":
            lines = [ln.strip() for ln in "".join(c["source"]).splitlines()
                     if len(ln.strip()) > 25 and not ln.strip().startswith("#") and ln.strip() not in prose]
            out += lines[:1]
    return out


@pytest.mark.parametrize("name", [p.name for p in book_script("build").dashboards(NOTEBOOKS)])
def test_dashboard_app_in_browser(voila, local_only, name, record_property):
    base, token, urls, apps_dir = voila
    prefix = name[:2]
    page = local_only.new_page()
    page.set_default_timeout(APP_READY_S * 1000)
    try:
        t0 = time.monotonic()
        page.goto(urls[name], wait_until="domcontentloaded")
        nb = NotebookPage(page, name)
        page.wait_for_selector(".widget-slider .noUi-handle", state="visible")
        nb.wait_for_figure(timeout_ms=APP_READY_S * 1000, min_pixels=2000)
        page.wait_for_selector(READOUT_SELECTOR)
        ready_s = time.monotonic() - t0
        assert ready_s <= APP_READY_S, f"{name} was ready after {ready_s:.1f} s"
        page.wait_for_timeout(500)  # the first frame has landed

        # no code: no code editor or prompt, and no line of the notebook's code in the text
        assert page.locator(".jp-CodeCell .jp-InputArea-editor, .cm-editor, .jp-InputPrompt:visible").count() == 0
        text = page.locator("body").inner_text()
        shown = [ln for ln in _first_code_lines(name) if ln in text]
        assert not shown, f"{name} shows code: {shown}"
        assert "Traceback" not in text and "Error" not in page.locator(".jp-OutputArea").first.inner_text()
        coursework = [t for t in COURSEWORK_TEXT if t in text]
        assert not coursework, f"{name} shows coursework: {coursework}"
        top = page.locator(".widget-slider").first.bounding_box()["y"] + page.evaluate("window.scrollY")
        assert top < page.viewport_size["height"], f"{name}: the dashboard starts {top:.0f} px down the page"
        labs = sorted({u.split("/labextensions/")[1].split("/static/")[0] for u in local_only.loaded
                       if "/labextensions/" in u and "/static/" in u})
        assert not set(labs) & set(book_script("dashboards").APP_WITHOUT), f"{name} loaded lab extensions {labs}"

        canvas = nb.figure_canvas()
        before = canvas.screenshot()
        readout0 = page.locator(READOUT_SELECTOR).first.inner_text()
        slider = page.locator(".widget-slider").first
        label = slider.locator(".widget-label").inner_text()
        value = slider.locator(".widget-readout")
        handle = slider.locator(".noUi-handle").first
        handle.click()
        page.wait_for_timeout(300)
        times, text_times = [], []
        for _ in range(N_KEY_STEPS):
            v0 = value.inner_text()
            times.append(nb.wait_for_canvas_change(lambda: page.keyboard.press("ArrowRight"), text_selector=READOUT_SELECTOR))
            text_times.append(nb.last_text_ms)
            assert value.inner_text() != v0, f"{name}: ArrowRight did not move {label!r}"
        page.wait_for_timeout(500)
        v_keys = value.inner_text()
        drag_ms = nb.wait_for_canvas_change(lambda: drag_handle(page, slider, handle, 1 / 4), timeout_ms=10000)
        page.wait_for_timeout(1000)  # the last frame of the drag has landed
        v_drag = value.inner_text()
        assert v_drag != v_keys, f"{name}: dragging {label!r} did not move it (still {v_drag})"
        after = canvas.screenshot()
        changed = changed_pixels(before, after)
        assert changed > 500, f"{name}: the figure hardly changed ({changed} pixels)"
        page.wait_for_function("([sel, t]) => document.querySelector(sel).innerText !== t", arg=[READOUT_SELECTOR, readout0])
        assert local_only.blocked == [], f"{name} asked for something outside the server: {local_only.blocked}"
        for css in FONTAWESOME_CSS:  # the toolbar icons' stylesheets came from the server itself
            assert any(u.startswith(base + css) for u in local_only.loaded), f"{css} was not loaded"
        box = canvas.bounding_box()  # hover: ipympl's toolbar fades in, its icons FontAwesome glyphs
        page.mouse.move(box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)
        page.wait_for_function("() => [...document.fonts].some(f => f.family.includes('Font Awesome')"
                               " && f.status === 'loaded')", timeout=10000)
        shots = apps_dir.parent / f"voila-{prefix}.png"
        page.screenshot(path=str(shots))

        median = median_ms(times)
        record_property("app_ready_s", round(ready_s, 1))
        record_property("slider_to_redraw_ms_all", [round(t, 1) for t in times])
        report = (f"Voila {name}: ready in {ready_s:.1f} s, dashboard {top:.0f} px down; lab extensions {labs}; first slider {label!r} step to repainted figure: "
                  f"median {median:.0f} ms over {len(times)} key steps ({', '.join(f'{t:.0f}' for t in times)} ms; "
                  f"readout changed after {', '.join(f'{t:.0f}' for t in text_times)} ms); mouse drag to {v_drag}: "
                  f"first repaint {drag_ms:.0f} ms after pointerdown; {changed} canvas pixels changed; screenshot {shots}")
        (apps_dir.parent / f"voila-timing-{prefix}.txt").write_text(report + "\n")
        print(report)
    finally:
        page.close()


def test_failing_dashboard_shows_its_error(voila, local_only):
    base, token, _, _ = voila
    page = local_only.new_page()
    try:
        page.goto(f"{base}voila/render/{BROKEN}?token={token}", wait_until="domcontentloaded", timeout=APP_READY_S * 1000)
        page.wait_for_function("(m) => document.body.innerText.includes(m)", arg=BROKEN_MESSAGE, timeout=APP_READY_S * 1000)
        text = page.locator("body").inner_text()
        assert "ValueError" in text and BROKEN_MESSAGE in text
        assert "Please run Voil" not in text  # the real error, not the hint to rerun with tracebacks
    finally:
        page.close()
