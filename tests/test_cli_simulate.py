"""``python -m npid_lib simulate``: output, agreement with the library, bad values (exit 2)."""
from __future__ import annotations

import json
import subprocess
import sys

import pytest

from npid_lib.servo.loop import simulate
from npid_lib.servo.metrics import METRIC_KEYS, steady_state_metrics


def _run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "npid_lib", "simulate", *args], capture_output=True, text=True,
                          timeout=120)


def test_cli_defaults_are_the_library_settings():
    from npid_lib.cli import simulate as cli_simulate
    from npid_lib.servo.settings import RunSettings

    from npid_lib.cli.main import build_parser

    args = build_parser().parse_args(["simulate"])
    s = cli_simulate.settings_from(args)
    assert s == RunSettings.make(freq=cli_simulate.DEFAULT_FREQ)


def test_json_output_is_the_library_metrics():
    p = _run("--freq", "3", "--amplitude", "0.2", "--m1", "2", "--q0", "0.006", "--duration", "6", "--json")
    assert p.returncode == 0, p.stderr
    got = json.loads(p.stdout)
    assert tuple(got) == METRIC_KEYS
    want = steady_state_metrics(simulate(freq=3.0, amplitude=0.2, m1=2.0, q0=0.006, duration=6.0))
    assert got == pytest.approx(want, rel=1e-12)


def test_text_output_and_switches():
    p = _run("--freq", "2", "--duration", "7", "--ts", "0.002", "--no-friction", "--no-quantization")
    assert p.returncode == 0, p.stderr
    lines = p.stdout.splitlines()
    assert [ln.split()[0] for ln in lines] == list(METRIC_KEYS)
    want = steady_state_metrics(simulate(freq=2.0, duration=7.0, ts=0.002, friction=False, quantization=False))
    assert float(lines[0].split()[1]) == pytest.approx(want["rms_error_rad"], rel=1e-5)


def test_seed_adds_seeded_noise():
    p = _run("--freq", "2", "--m1", "1", "--duration", "7", "--seed", "7", "--json")
    assert p.returncode == 0, p.stderr
    want = steady_state_metrics(simulate(freq=2.0, m1=1.0, duration=7.0, noise=True, seed=7))
    assert json.loads(p.stdout) == pytest.approx(want, rel=1e-12)
    quiet = steady_state_metrics(simulate(freq=2.0, m1=1.0, duration=7.0))
    assert json.loads(p.stdout)["rms_command_V"] != pytest.approx(quiet["rms_command_V"], rel=1e-6)


@pytest.mark.parametrize("args, flag", [
    (("--duration", "-1"), "--duration"),
    (("--q0", "0"), "--q0"),
    (("--q0", "-0.1"), "--q0"),
    (("--ts", "0"), "--ts"),
    (("--ts", "0.0007"), "--ts"),
    (("--amplitude", "-0.2"), "--amplitude"),
    (("--freq", "0"), "--freq"),
    (("--freq", "nan"), "--freq"),
    (("--m1", "-1"), "--m1"),
    (("--settle", "20"), "--settle"),
    (("--seed", "-3"), "--seed"),
    (("--freq", "abc"), "--freq"),
    (("--duration", "1e7"), "--duration"),       # more samples than simulate.MAX_SAMPLES
    (("--duration", "1e-6"), "--duration, --ts"),
    (("--freq", "1e6"), "--freq"),               # above the Nyquist limit pi/ts
    (("--freq", "0.1"), "--freq"),               # no whole period in the metrics window
    (("--delay", "100000"), "--delay"),          # longer than the run
])
def test_bad_values_one_line_on_stderr_exit_2(args, flag):
    p = _run(*args)
    assert p.returncode == 2
    assert p.stdout == ""
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("npid simulate: error:") and flag in lines[0]
