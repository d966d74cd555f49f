"""``reproduce`` writes each file whole or not at all, and says which files an interrupted or failed run missed.

* A real ``python -m npid_lib reproduce`` is interrupted with SIGINT once its first file is out:
  exit 130, one stderr line listing the files not written, and every file left parses.
* In-process, a write that fails midway (a full disk, Ctrl-C inside ``savefig``) leaves no
  temporary file and no truncated file; a complete file from an earlier run stays as it was.
"""
from __future__ import annotations

import csv
import errno
import json
import os
import signal
import subprocess
import sys
import time
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from npid_lib import reproduce as rp
from npid_lib.cli.main import main

ALL_FILES = [name for label, _ in rp.STEPS for name in rp.STEP_FILES[label]]
PNG_END = b"IEND\xaeB`\x82"


def assert_complete(path: Path) -> None:
    """The file parses as what its suffix says (a truncated PNG lacks its IEND chunk)."""
    data = path.read_bytes()
    if path.suffix == ".png":
        assert data.startswith(b"\x89PNG\r\n\x1a\n") and data.endswith(PNG_END), path
    elif path.suffix == ".svg":
        assert ET.fromstring(data).tag.endswith("svg"), path
    elif path.suffix == ".json":
        json.loads(data)
    elif path.suffix == ".csv":
        rows = list(csv.reader(data.decode().splitlines()))
        assert len(rows) >= 2 and all(len(r) == len(rows[0]) for r in rows), path
    else:
        raise AssertionError(f"unexpected file {path}")


def missing_from(line: str) -> list[str]:
    """The file names after '... files not written by this run: '."""
    return line.split("files not written by this run: ", 1)[1].split(", ")


def test_step_files_name_every_output():
    from test_reproduce import FIGURES, TABLES

    assert list(rp.STEP_FILES) == [label for label, _ in rp.STEPS]
    expected = {f"{s}.{ext}" for s in FIGURES for ext in ("png", "svg")} | {f"{s}.{ext}" for s in TABLES
                                                                           for ext in ("csv", "json")}
    assert sorted(ALL_FILES) == sorted(expected) and len(ALL_FILES) == 28


def test_sigint_leaves_only_complete_files_and_reports_the_missing(tmp_path):
    out = tmp_path / "out"
    proc = subprocess.Popen([sys.executable, "-m", "npid_lib", "reproduce", "--out", str(out), "--quiet"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=dict(os.environ, MPLBACKEND="Agg"))
    try:
        deadline = time.monotonic() + 120
        while not (out / "figure4.png").exists() and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.02)
        time.sleep(0.2)  # into the next writes
        proc.send_signal(signal.SIGINT)
        stdout, stderr = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 130, stderr
    assert stdout == ""
    lines = stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("npid reproduce: interrupted; "), stderr
    left = sorted(p.name for p in out.iterdir())
    assert not [n for n in left if n.startswith(".")], left  # no temporary file
    for name in left:
        assert_complete(out / name)
    missing = missing_from(lines[0])
    assert sorted(missing + left) == sorted(ALL_FILES)
    assert f"{len(missing)} of 28 files not written" in lines[0]


def _fake_steps(fail_in: str, exc: BaseException):
    """Three steps: a JSON and a CSV, a figure whose SVG write fails midway, a last JSON."""
    from matplotlib.figure import Figure

    def first(out, store):
        return [rp.write_json(out / "a.json", {"x": [1.0, 2.0]}), rp.write_csv(out / "a.csv", ["x"], [[1.0]])]

    def figure(out, store):
        fig = Figure(figsize=(2, 2))
        fig.add_subplot().plot([0, 1], [0, 1])
        original = fig.savefig

        def savefig(fname, **kw):
            if kw.get("format") == fail_in:
                Path(fname).write_bytes(b"<svg trunc")  # half a file, then the failure
                raise exc
            return original(fname, **kw)

        fig.savefig = savefig
        return rp.save_figure(fig, out / "b")

    def last(out, store):
        return [rp.write_json(out / "c.json", {"y": 1})]

    steps = (("first", first), ("figure", figure), ("last", last))
    files = {"first": ("a.json", "a.csv"), "figure": ("b.png", "b.svg"), "last": ("c.json",)}
    return steps, files


@pytest.mark.parametrize("exc", [OSError(errno.ENOSPC, "No space left on device"), KeyboardInterrupt()],
                         ids=["full disk", "Ctrl-C"])
def test_a_failed_write_leaves_no_partial_file(tmp_path, monkeypatch, exc):
    steps, files = _fake_steps("svg", exc)
    monkeypatch.setattr(rp, "STEPS", steps)
    monkeypatch.setattr(rp, "STEP_FILES", files)
    (tmp_path / "b.svg").write_text("<svg>an earlier, complete run</svg>")
    with pytest.raises(type(exc)) as info:
        rp.reproduce(tmp_path, progress=False)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.csv", "a.json", "b.png", "b.svg"]
    assert (tmp_path / "b.svg").read_text() == "<svg>an earlier, complete run</svg>"  # not truncated
    assert info.value.__notes__ == ["2 of 5 files not written by this run: b.svg, c.json"]
    if isinstance(exc, OSError):
        assert info.value.filename == str(tmp_path / "b.svg")  # the file itself, not its temporary name


def test_full_disk_through_the_command_line_is_one_line(tmp_path, monkeypatch, capsys):
    steps, files = _fake_steps("svg", OSError(errno.ENOSPC, "No space left on device"))
    monkeypatch.setattr(rp, "STEPS", steps)
    monkeypatch.setattr(rp, "STEP_FILES", files)
    assert main(["reproduce", "--out", str(tmp_path), "--quiet"]) == 2
    out, err = capsys.readouterr()
    assert out == "" and len(err.splitlines()) == 1
    assert err.startswith(f"npid reproduce: error: --out: cannot write '{tmp_path / 'b.svg'}': No space left on "
                          "device; 2 of 5 files not written by this run: b.svg, c.json")
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]
