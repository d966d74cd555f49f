"""Real-browser tests of the notebooks: JupyterLab on loopback + headless Chromium (Playwright).

Use from a test module::

    from browser_harness import browser, jupyterlab, open_notebook  # noqa: F401 (fixtures)

    def test_my_dashboard(open_notebook):
        nb = open_notebook("12-live-sweep.ipynb")   # all cells run, no error outputs
        slider = nb.slider("m1")
        ...

* ``jupyterlab`` (session): a JupyterLab server on 127.0.0.1, a free port and a random token,
  serving a COPY of notebooks/ in a temporary folder, with every Jupyter config, runtime,
  settings and workspace folder in that temporary folder and the news toast disabled. It is
  polled on /api/status until ready and always terminated at the end (bounded waits).
* ``browser`` (session): headless Chromium from Debian (/usr/bin/chromium, never downloaded).
  When Chromium is missing the tests are skipped with how to install it, except when the
  environment variable CI is set, where they fail.
* ``open_notebook(name)``: opens the notebook, runs all cells, waits for the kernel to be idle
  and returns a :class:`NotebookPage` listing any error outputs.
"""
from __future__ import annotations

import json
import os
import queue
import re
import shutil
import signal
import socket
import statistics
import subprocess
import sys
import threading
import time
import urllib.error
import urllib.request
import uuid
from dataclasses import dataclass, field
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
NOTEBOOKS = REPO / "notebooks"
CHROMIUM_ARGS = [
    "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
]
SERVER_START_TIMEOUT_S = 60.0
NOTEBOOK_RUN_TIMEOUT_S = 60.0
INSTALL_HINT = "install Debian's Chromium with: apt-get update && apt-get install -y chromium"


# ----------------------------------------------------------------------------- Chromium
def find_chromium() -> str | None:
    """Path of a Chromium executable, or None.

    ``NPID_CHROMIUM`` (an executable path) wins when set, e.g. a preinstalled Google Chrome on
    a hosted CI runner; otherwise Debian's /usr/bin/chromium, else `chromium` on PATH.
    """
    override = os.environ.get("NPID_CHROMIUM")
    if override:
        return override if os.access(override, os.X_OK) else None
    if os.access("/usr/bin/chromium", os.X_OK):
        return "/usr/bin/chromium"
    return shutil.which("chromium")


def require_chromium() -> str:
    """The Chromium path; skip the test when it is missing, or fail when CI is set."""
    path = find_chromium()
    if path is None:
        msg = f"headless browser tests need Chromium (/usr/bin/chromium or `chromium` on PATH): {INSTALL_HINT}"
        if os.environ.get("CI"):
            pytest.fail(f"CI is set and Chromium is missing; {msg}")
        pytest.skip(msg)
    return path


# ----------------------------------------------------------------------------- JupyterLab
def free_port() -> int:
    """A TCP port on 127.0.0.1 that is free now."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class JupyterLabServer:
    """A JupyterLab server on a copy of the notebooks, isolated in ``workdir``.

    Parameters
    ----------
    workdir : Path
        Empty temporary folder; receives ``notebooks/`` (the copy), ``jupyter/`` (config,
        runtime, data, settings, workspaces) and ``server.log``.
    source : Path
        Folder of notebooks to copy.
    """

    def __init__(self, workdir: Path, source: Path = NOTEBOOKS):
        self.workdir = Path(workdir)
        self.root = self.workdir / "notebooks"
        shutil.copytree(source, self.root, ignore=shutil.ignore_patterns(".ipynb_checkpoints", "__pycache__"))
        self.port = free_port()
        self.token = uuid.uuid4().hex
        self.base_url = f"http://127.0.0.1:{self.port}"
        self.log_path = self.workdir / "server.log"
        self.proc: subprocess.Popen | None = None
        self._log = None

    def _env(self) -> dict:
        jd = self.workdir / "jupyter"
        dirs = {
            "JUPYTER_CONFIG_DIR": jd / "config",
            "JUPYTER_RUNTIME_DIR": jd / "runtime",
            "JUPYTER_DATA_DIR": jd / "data",
            "JUPYTERLAB_SETTINGS_DIR": jd / "lab-settings",
            "JUPYTERLAB_WORKSPACES_DIR": jd / "lab-workspaces",
            "IPYTHONDIR": jd / "ipython",
        }
        for d in dirs.values():
            d.mkdir(parents=True, exist_ok=True)
        labconfig = dirs["JUPYTER_CONFIG_DIR"] / "labconfig"
        labconfig.mkdir(parents=True, exist_ok=True)
        (labconfig / "page_config.json").write_text(
            json.dumps({"disabledExtensions": {"@jupyterlab/apputils-extension:announcements": True}})
        )
        env = dict(os.environ)
        env.update({k: str(v) for k, v in dirs.items()})
        env["JUPYTER_PLATFORM_DIRS"] = "1"
        return env

    def start(self, timeout_s: float = SERVER_START_TIMEOUT_S) -> "JupyterLabServer":
        """Start the server and wait until /api/status answers (raises RuntimeError on timeout)."""
        cmd = [
            sys.executable, "-m", "jupyterlab", "--no-browser", "--allow-root",
            f"--port={self.port}", "--ServerApp.ip=127.0.0.1", "--ServerApp.port_retries=0",
            f"--IdentityProvider.token={self.token}", f"--ServerApp.root_dir={self.root}",
            "--LabApp.expose_app_in_browser=True", "--ServerApp.open_browser=False",
        ]
        self._log = open(self.log_path, "wb")
        self.proc = subprocess.Popen(
            cmd, cwd=self.root, env=self._env(), stdout=self._log, stderr=subprocess.STDOUT,
            start_new_session=True,  # its own process group: stop() ends the server and its kernels
        )
        deadline = time.monotonic() + timeout_s
        url = f"{self.base_url}/api/status?token={self.token}"
        while time.monotonic() < deadline:
            if self.proc.poll() is not None:
                raise RuntimeError(f"JupyterLab exited with code {self.proc.returncode}; log:\n{self.log_tail()}")
            try:
                with urllib.request.urlopen(url, timeout=2) as r:
                    if r.status == 200:
                        return self
            except (urllib.error.URLError, ConnectionError, TimeoutError, OSError):
                pass
            time.sleep(0.25)
        self.stop()
        raise RuntimeError(f"JupyterLab did not answer /api/status within {timeout_s:.0f} s; log:\n{self.log_tail()}")

    def url(self, path: str) -> str:
        """Address of ``path`` under the server, with the token."""
        sep = "&" if "?" in path else "?"
        return f"{self.base_url}/{path.lstrip('/')}{sep}token={self.token}"

    def log_tail(self, n: int = 40) -> str:
        """The last lines of the server log."""
        try:
            return "\n".join(self.log_path.read_text(errors="replace").splitlines()[-n:])
        except OSError:
            return "(no log)"

    def stop(self, timeout_s: float = 10.0) -> None:
        """Terminate the server and its kernels: SIGTERM to its process group, then SIGKILL."""
        proc, self.proc = self.proc, None
        if proc is not None and proc.poll() is None:
            pgid = os.getpgid(proc.pid)
            for sig, wait in ((signal.SIGTERM, timeout_s), (signal.SIGKILL, 5.0)):
                try:
                    os.killpg(pgid, sig)
                except ProcessLookupError:
                    break
                try:
                    proc.wait(timeout=wait)
                    break
                except subprocess.TimeoutExpired:
                    continue
            # kernels live in the same group; make sure none outlives the server
            try:
                os.killpg(pgid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        if self._log is not None:
            self._log.close()
            self._log = None


# ----------------------------------------------------------------------------- notebook pages
_RUN_ALL_JS = """async () => {
  const app = window.jupyterapp;
  const panel = app.shell.currentWidget;
  await panel.context.ready;
  await panel.sessionContext.ready;
  await app.commands.execute('notebook:run-all-cells');
  return true;
}"""

_STATE_JS = """() => {
  const panel = window.jupyterapp.shell.currentWidget;
  const cells = panel.content.widgets.filter(c => c.model.type === 'code');
  const errors = [];
  cells.forEach((c, i) => {
    for (const o of c.model.outputs.toJSON()) {
      if (o.output_type === 'error') errors.push(`cell ${i}: ${o.ename}: ${o.evalue}`);
    }
  });
  const kernel = panel.sessionContext.session && panel.sessionContext.session.kernel;
  return {
    status: kernel ? kernel.status : 'none',
    executed: cells.every(c => c.model.executionCount !== null),
    pending: cells.filter(c => c.model.executionCount === null).length,
    errors: errors,
  };
}"""

#: Selector of an error or stderr output area in JupyterLab 4.
ERROR_OUTPUT_SELECTOR = '.jp-OutputArea-output[data-mime-type="application/vnd.jupyter.stderr"]'
#: Selector of the kernel-idle indicator in the notebook toolbar.
IDLE_SELECTOR = '.jp-Notebook-ExecutionIndicator[data-status="idle"]'
#: Selector of an ipympl figure's drawing canvas.
FIGURE_CANVAS_SELECTOR = ".jupyter-matplotlib-figure canvas"


@dataclass
class NotebookPage:
    """A notebook open in the browser with all cells run."""

    page: object  #: playwright.sync_api.Page
    name: str
    errors: list = field(default_factory=list)  #: error outputs found (model and DOM)
    run_s: float = float("nan")  #: time to open and run all cells [s]
    last_text_ms: float = float("nan")  #: see ``wait_for_canvas_change`` [ms]

    def slider(self, description: str):
        """Locator of the ipywidgets slider whose label contains ``description``."""
        return self.page.locator(".widget-slider").filter(
            has=self.page.locator(".widget-label", has_text=description)
        ).first

    def figure_canvas(self, index: int = 0):
        """Locator of the drawing canvas of the ``index``-th ipympl figure."""
        return self.page.locator(FIGURE_CANVAS_SELECTOR).nth(index)

    def wait_for_figure(self, canvas_index: int = 0, timeout_ms: float = 30000.0, min_pixels: int = 2000) -> None:
        """Wait until the ``canvas_index``-th ipympl canvas shows a drawn figure (not blank)."""
        self.figure_canvas(canvas_index).scroll_into_view_if_needed()
        self.page.wait_for_function(
            """([idx, need]) => {
              const c = document.querySelectorAll('%s')[idx];
              if (!c || c.width < 50 || c.height < 50) return false;
              const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
              let n = 0;
              for (let i = 0; i < d.length; i += 4) {
                if (d[i + 3] > 0 && (d[i] < 250 || d[i + 1] < 250 || d[i + 2] < 250)) n++;
              }
              return n >= need;
            }""" % FIGURE_CANVAS_SELECTOR,
            arg=[canvas_index, min_pixels],
            timeout=timeout_ms,
        )

    def wait_for_canvas_change(
        self, action, canvas_index: int = 0, timeout_ms: float = 5000.0, text_selector: str | None = None
    ) -> float:
        """Run ``action()`` (a real input event) and return the time until the canvas repaints [ms].

        The clock starts in the page at the first keydown/pointerdown/pointerup after the
        baseline is taken and stops at the first animation frame whose canvas pixels differ
        from the baseline. With ``text_selector``, the time until that element's text changes
        is kept too (``last_text_ms``): it separates the kernel round trip from the repaint.
        """
        self.page.evaluate(
            """([idx, sel]) => {
              const c = document.querySelectorAll('%s')[idx];
              const ctx = c.getContext('2d');
              const base = new Uint32Array(ctx.getImageData(0, 0, c.width, c.height).data.buffer).slice();
              const st = {t0: null, t1: null, tText: null};
              window.__npidTiming = st;
              const el = sel ? document.querySelector(sel) : null;
              const text0 = el ? el.innerText : null;
              const start = () => { if (st.t0 === null) st.t0 = performance.now(); };
              for (const ev of ['keydown', 'pointerdown', 'pointerup']) {
                document.addEventListener(ev, start, {capture: true, once: true});
              }
              const poll = () => {
                if (st.t0 !== null && el && st.tText === null && el.innerText !== text0) st.tText = performance.now();
                if (st.t0 !== null) {
                  const now = new Uint32Array(ctx.getImageData(0, 0, c.width, c.height).data.buffer);
                  let differs = now.length !== base.length;
                  for (let i = 0; !differs && i < now.length; i++) differs = now[i] !== base[i];
                  if (differs) { st.t1 = performance.now(); return; }
                }
                requestAnimationFrame(poll);
              };
              requestAnimationFrame(poll);
            }""" % FIGURE_CANVAS_SELECTOR,
            [canvas_index, text_selector],
        )
        action()
        self.page.wait_for_function("() => window.__npidTiming && window.__npidTiming.t1 !== null", timeout=timeout_ms)
        st = self.page.evaluate("() => window.__npidTiming")
        self.last_text_ms = float("nan") if st["tText"] is None else float(st["tText"] - st["t0"])
        return float(st["t1"] - st["t0"])


def printed_matches(proc: subprocess.Popen, pattern: str, count: int, deadline: float, log: list) -> list:
    """Regex matches of ``pattern`` in the lines ``proc`` prints, until ``count`` are found, its output
    ends or ``time.monotonic()`` passes ``deadline``; every line read is appended to ``log``.

    A thread reads the output, so a server that never prints its URL fails the test instead of
    hanging it.
    """
    lines: queue.Queue = queue.Queue()

    def reader():
        for ln in proc.stdout:
            lines.put(ln)
        lines.put("")

    threading.Thread(target=reader, daemon=True).start()
    found = []
    while len(found) < count and time.monotonic() < deadline:
        try:
            line = lines.get(timeout=max(0.01, deadline - time.monotonic()))
        except queue.Empty:
            break
        if not line:
            break
        log.append(line)
        found += list(re.finditer(pattern, line))
    return found


def open_and_run(browser, server: JupyterLabServer, name: str, timeout_s: float = NOTEBOOK_RUN_TIMEOUT_S) -> NotebookPage:
    """Open ``name`` (relative to the notebooks copy), run all cells and wait for an idle kernel."""
    if not (server.root / name).exists():
        raise FileNotFoundError(f"name: no notebook {name!r} in {server.root}")
    page = browser.new_page(viewport={"width": 1500, "height": 1100})
    page.set_default_timeout(timeout_s * 1000)
    t0 = time.monotonic()
    page.goto(server.url(f"lab/tree/{name}"), wait_until="domcontentloaded")
    page.wait_for_function(
        "() => window.jupyterapp && window.jupyterapp.shell.currentWidget"
        " && window.jupyterapp.shell.currentWidget.sessionContext !== undefined"
    )
    page.evaluate(_RUN_ALL_JS)
    deadline = time.monotonic() + timeout_s
    state = page.evaluate(_STATE_JS)
    while not (state["executed"] and state["status"] == "idle"):
        if time.monotonic() > deadline:
            raise TimeoutError(f"{name}: cells still running after {timeout_s:.0f} s: {state}")
        time.sleep(0.2)
        state = page.evaluate(_STATE_JS)
    page.wait_for_selector(IDLE_SELECTOR, state="attached")
    errors = list(state["errors"])
    for el in page.locator(ERROR_OUTPUT_SELECTOR).all():
        errors.append("stderr/traceback output: " + el.inner_text()[:300])
    return NotebookPage(page, name, errors, time.monotonic() - t0)


# ----------------------------------------------------------------------------- fixtures
# Each test module imports these fixtures, so pytest holds one "session" instance of each per
# module. One Playwright driver can run per thread (a second sync_playwright() inside the first
# one's event loop fails), so the browser is shared by every module's instance: started by the
# first, closed when the last is torn down.
_SHARED: dict = {"users": 0}


@pytest.fixture(scope="session")
def browser():
    """Headless Debian Chromium driven by Playwright (skipped, or failed under CI, if missing)."""
    path = require_chromium()
    if _SHARED["users"] == 0:
        from playwright.sync_api import sync_playwright

        pw = sync_playwright().start()
        try:
            _SHARED["browser"] = pw.chromium.launch(executable_path=path, headless=True, args=CHROMIUM_ARGS)
        except BaseException:
            pw.stop()
            raise
        _SHARED["playwright"] = pw
    _SHARED["users"] += 1
    try:
        yield _SHARED["browser"]
    finally:
        _SHARED["users"] -= 1
        if _SHARED["users"] == 0:
            try:
                _SHARED.pop("browser").close()
            finally:
                _SHARED.pop("playwright").stop()


@pytest.fixture(scope="session")
def jupyterlab(browser, tmp_path_factory):
    """A JupyterLab server on a copy of notebooks/ (see module docstring); stopped at the end.

    Not shared between test modules: each has its own server, so JupyterLab's restored
    workspace never shows another module's notebooks.
    """
    server = JupyterLabServer(tmp_path_factory.mktemp("jupyterlab"))
    try:
        server.start()
        yield server
    finally:
        server.stop()


@pytest.fixture
def open_notebook(browser, jupyterlab):
    """``open_notebook(name) -> NotebookPage`` with all cells run; pages are closed afterwards."""
    pages = []

    def _open(name: str, timeout_s: float = NOTEBOOK_RUN_TIMEOUT_S) -> NotebookPage:
        nb = open_and_run(browser, jupyterlab, name, timeout_s)
        pages.append(nb)
        return nb

    yield _open
    for nb in pages:
        try:
            nb.page.close()
        except Exception:  # the browser may already be gone at teardown
            pass


READOUT_SELECTOR = ".npid-readout"  #: the dashboards' metrics readout (npid_lib.widgets)


def changed_pixels(a: bytes, b: bytes) -> int:
    """Number of pixels that differ between two PNG screenshots of the same element."""
    import io

    import numpy as np
    from PIL import Image

    ia, ib = (np.asarray(Image.open(io.BytesIO(png)).convert("RGB")) for png in (a, b))
    assert ia.shape == ib.shape, f"canvas size changed from {ia.shape} to {ib.shape}"
    return int((ia != ib).any(axis=-1).sum())


def drag_handle(page, slider, handle, fraction: float) -> None:
    """Drag a slider's handle with the mouse by ``fraction`` of the slider's track, to the right."""
    box = handle.bounding_box()
    track = slider.locator(".noUi-target").first.bounding_box()
    x0, y0 = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
    page.mouse.move(x0, y0)
    page.mouse.down()
    page.mouse.move(x0 + track["width"] * fraction, y0, steps=8)
    page.mouse.up()


def screenshots_after(page, canvas, shots: Path, settle_ms: int) -> bytes:
    """After a slider move: wait ``settle_ms`` for the last repaint, save the canvas, the dashboard and
    the page into ``shots``, and return the canvas screenshot (PNG bytes) for :func:`changed_pixels`."""
    page.wait_for_timeout(settle_ms)
    after = canvas.screenshot(path=str(shots / "canvas-after.png"))
    page.locator(".npid-dashboard").first.screenshot(path=str(shots / "dashboard-after.png"))
    page.screenshot(path=str(shots / "page.png"), full_page=False)
    return after


def readout_text(nb: "NotebookPage") -> str:
    """The text of the first dashboard readout on the page."""
    return nb.page.locator(READOUT_SELECTOR).first.inner_text()


def report_timing(record_property, workdir: Path, filename: str, what: str, times, text_times, details: str) -> str:
    """Record slider-to-repaint times (record_property, a file in ``workdir``, stdout); never asserts time.

    ``what`` names the slider, ``details`` is appended to the one-line report, which is returned.
    """
    median = median_ms(times)
    record_property("slider_to_redraw_ms_median", round(median, 1))
    record_property("slider_to_redraw_ms_all", [round(t, 1) for t in times])
    record_property("slider_to_readout_ms_all", [round(t, 1) for t in text_times])
    report = (
        f"{what} change to repainted figure: median {median:.0f} ms over {len(times)} key steps "
        f"({', '.join(f'{t:.0f}' for t in times)} ms; the readout text had changed after "
        f"{', '.join(f'{t:.0f}' for t in text_times)} ms); target <= 200 ms; {details}"
    )
    (workdir / filename).write_text(report + "\n")
    print(report)
    return report


def median_ms(values) -> float:
    """Median of a list of times [ms]."""
    return float(statistics.median(values))
