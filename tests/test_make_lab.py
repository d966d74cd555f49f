"""`make lab`, the README's first command: JupyterLab on notebooks/, loopback only, URL printed.

The token stays on whatever the environment or a user config says: the test starts `make lab`
with JUPYTER_TOKEN='' and a user config that sets both token traits to '' (each of which alone
turns a plain `jupyter lab` token off), and checks that a request without the token is refused.
"""
from __future__ import annotations

import json
import os
import signal
import subprocess
import time
import urllib.error
import urllib.request
from pathlib import Path

import pytest

from browser_harness import free_port, printed_matches

REPO = Path(__file__).resolve().parents[1]


@pytest.mark.skipif(not (REPO / ".venv" / ".installed").exists(), reason="needs the project's .venv (run `make test`)")
def test_make_lab_serves_the_notebooks_on_loopback(tmp_path):
    port = free_port()
    config = tmp_path / "config"
    config.mkdir()
    (config / "jupyter_server_config.py").write_text("c.IdentityProvider.token = ''\nc.ServerApp.token = ''\n")
    env = dict(os.environ, JUPYTER_RUNTIME_DIR=str(tmp_path / "runtime"), JUPYTER_CONFIG_DIR=str(config),
               JUPYTER_TOKEN="")
    proc = subprocess.Popen(
        ["make", "--no-print-directory", "lab", f"PORT={port}"], cwd=REPO, env=env,
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, start_new_session=True,
    )
    log = []
    try:
        deadline = time.monotonic() + 60
        found = printed_matches(proc, rf"(http://127\.0\.0\.1:{port}/lab\?token=[0-9a-f]+)", 1, deadline, log)
        url = found[0][1] if found else None
        assert url, "no URL printed by make lab:\n" + "".join(log[-30:])
        token = url.split("token=")[1]
        status = None
        while status is None and time.monotonic() < deadline:  # the URL is printed just before it listens
            try:
                with urllib.request.urlopen(f"http://127.0.0.1:{port}/api/status?token={token}", timeout=5) as r:
                    status = json.load(r)
            except OSError:
                time.sleep(0.2)
        assert status is not None and status["kernels"] == 0
        assert len(token) >= 32
        with pytest.raises(urllib.error.HTTPError) as refused:  # no token, no access
            urllib.request.urlopen(f"http://127.0.0.1:{port}/api/contents", timeout=10)
        assert refused.value.code == 403
        with urllib.request.urlopen(f"http://127.0.0.1:{port}/api/contents?token={token}", timeout=10) as r:
            names = {item["name"] for item in json.load(r)["content"]}
        assert "01-srv02b-design.ipynb" in names and "13-sector-explorer.ipynb" in names
    finally:
        os.killpg(proc.pid, signal.SIGTERM)
        try:
            proc.wait(timeout=15)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait(timeout=5)
