"""The browser harness's own rules, without a browser: the Chromium skip/fail rule."""
from __future__ import annotations

import pytest

import browser_harness


def test_missing_chromium_skips_with_install_hint(monkeypatch):
    monkeypatch.setattr(browser_harness, "find_chromium", lambda: None)
    monkeypatch.delenv("CI", raising=False)
    with pytest.raises(pytest.skip.Exception, match="apt-get install -y chromium"):
        browser_harness.require_chromium()


def test_missing_chromium_fails_under_ci(monkeypatch):
    monkeypatch.setattr(browser_harness, "find_chromium", lambda: None)
    monkeypatch.setenv("CI", "true")
    with pytest.raises(pytest.fail.Exception, match="CI is set and Chromium is missing"):
        browser_harness.require_chromium()


def test_empty_ci_variable_counts_as_unset(monkeypatch):
    monkeypatch.setattr(browser_harness, "find_chromium", lambda: None)
    monkeypatch.setenv("CI", "")
    with pytest.raises(pytest.skip.Exception):
        browser_harness.require_chromium()


def test_found_chromium_is_returned(monkeypatch):
    monkeypatch.setattr(browser_harness, "find_chromium", lambda: "/opt/chromium")
    assert browser_harness.require_chromium() == "/opt/chromium"


def test_server_url_carries_the_token(tmp_path):
    (tmp_path / "src").mkdir()
    (tmp_path / "src" / "a.ipynb").write_text("{}")
    server = browser_harness.JupyterLabServer(tmp_path / "work", source=tmp_path / "src")
    assert (server.root / "a.ipynb").exists()
    url = server.url("lab/tree/a.ipynb")
    assert url.startswith("http://127.0.0.1:") and url.endswith(f"?token={server.token}")
    assert server.url("api/status?x=1").endswith(f"&token={server.token}")
    server.stop()  # never started: a no-op


def test_npid_chromium_overrides_the_search(monkeypatch, tmp_path):
    exe = tmp_path / "chrome"
    exe.write_text("#!/bin/sh\n")
    exe.chmod(0o755)
    monkeypatch.setenv("NPID_CHROMIUM", str(exe))
    assert browser_harness.find_chromium() == str(exe)
    monkeypatch.setenv("NPID_CHROMIUM", str(tmp_path / "missing"))
    assert browser_harness.find_chromium() is None
