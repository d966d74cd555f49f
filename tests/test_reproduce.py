"""``python -m npid_lib reproduce --out DIR``: the files, their keys and shapes, and bad --out."""
import csv
import io
import json
import subprocess
import sys
import xml.etree.ElementTree as ET

import pytest

from npid_lib.reproduce import STEPS

FIGURES = ("figure4", "figure5", "figure6", "figure7", "figure8", "table2", "table2_frequency")
TABLES = ("figure4", "figure5", "figure5_comparison", "table2", "table2_frequency", "table2_amplitude", "sensitivity")


def _run(*args):
    return subprocess.run([sys.executable, "-m", "npid_lib", "reproduce", *args], capture_output=True, text=True,
                          timeout=300)


@pytest.fixture(scope="module")
def out(tmp_path_factory):
    d = tmp_path_factory.mktemp("repro") / "new" / "folder"  # created by the command, parents too
    proc = _run("--out", str(d))
    assert proc.returncode == 0, proc.stderr
    return d, proc


def test_all_files_exist(out):
    d, _ = out
    for stem in FIGURES:
        assert (d / f"{stem}.png").stat().st_size > 1000
        assert (d / f"{stem}.svg").stat().st_size > 1000
    for stem in TABLES:
        assert (d / f"{stem}.csv").stat().st_size > 0
        assert (d / f"{stem}.json").stat().st_size > 0


def test_table2_json_keys_and_lengths(out):
    data = json.loads((out[0] / "table2.json").read_text())
    for key in ("m1", "residual_rad", "paper_residual_rad"):
        assert isinstance(data[key], list) and len(data[key]) == 4
    assert data["m1"] == [0.0, 1.0, 2.0, 5.0]
    assert data["paper_residual_rad"] == [0.0154, 0.0116, 0.0081, 0.0069]
    assert all(isinstance(v, float) and v > 0 for v in data["residual_rad"])
    assert data["residual_rad"] == sorted(data["residual_rad"], reverse=True)


def test_figure5_json_keys_and_shapes(out):
    data = json.loads((out[0] / "figure5.json").read_text())
    assert data["frequency_rad_s"] == [float(w) for w in range(1, 16)]
    assert data["m1"] == [0.0, 1.0, 2.0, 5.0]
    for key in ("rms_error_rad", "rms_command_V", "max_command_V"):
        assert len(data[key]) == 4
        assert all(len(row) == 15 and all(isinstance(v, float) for v in row) for row in data[key])
    assert max(max(row) for row in data["max_command_V"]) <= 10.0


def test_png_and_svg_are_valid(out):
    d, _ = out
    for stem in FIGURES:
        assert (d / f"{stem}.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        root = ET.parse(d / f"{stem}.svg").getroot()
        assert root.tag.endswith("svg")
        assert "<dc:date>" not in (d / f"{stem}.svg").read_text()  # no date: reproducible files


def test_csv_readable(out):
    d, _ = out
    with (d / "table2.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    assert [float(r["m1"]) for r in rows] == [0.0, 1.0, 2.0, 5.0]
    assert [float(r["paper_residual_rad"]) for r in rows] == [0.0154, 0.0116, 0.0081, 0.0069]
    with (d / "figure5.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 60 and float(rows[-1]["frequency_rad_s"]) == 15.0
    for stem in TABLES:
        with (d / f"{stem}.csv").open() as fh:
            table = list(csv.reader(fh))
        assert len(table) >= 2 and all(len(r) == len(table[0]) for r in table)


def test_progress_bar_counts_every_step_on_stderr(out):
    _, proc = out
    final = proc.stderr.replace("\r", "\n").strip().splitlines()[-1]
    assert final.startswith("reproduce: 100%") and f"{len(STEPS)}/{len(STEPS)}" in final
    assert final.rstrip().endswith(STEPS[-1][0] + "]")  # the step just finished follows the count
    for label, _ in STEPS:
        assert label in proc.stderr
    assert proc.stdout.startswith("wrote ")


def test_progress_goes_to_the_stream_and_quiet_prints_nothing(tmp_path, monkeypatch):
    from npid_lib import reproduce as rp

    def step(out, store):
        (out / "x.txt").write_text("x")
        return [out / "x.txt"]

    monkeypatch.setattr(rp, "STEPS", (("first", step), ("second", step)))
    loud, quiet = io.StringIO(), io.StringIO()
    assert rp.reproduce(tmp_path / "a", progress=True, stream=loud) == [tmp_path / "a" / "x.txt"] * 2
    rp.reproduce(tmp_path / "b", progress=False, stream=quiet)
    assert quiet.getvalue() == ""
    final = loud.getvalue().replace("\r", "\n").strip().splitlines()[-1]
    assert "2/2" in final and final.rstrip().endswith("second]")


def test_out_is_a_file(tmp_path):
    f = tmp_path / "taken.txt"
    f.write_text("x")
    proc = _run("--out", str(f))
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1 and "--out" in proc.stderr and "Traceback" not in proc.stderr


def test_out_cannot_be_created(tmp_path):
    f = tmp_path / "taken.txt"
    f.write_text("x")
    proc = _run("--out", str(f / "sub"))
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1 and "--out" in proc.stderr


def test_out_is_required():
    proc = _run()
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1 and "--out" in proc.stderr
