"""npid_lib.servo.settings: one RunSettings for a run, its defaults, routing of flat keywords, its rules."""
from __future__ import annotations

import math

import numpy as np
import pytest

from npid_lib.paper import published
from npid_lib.servo.controller import ControllerParams
from npid_lib.servo.loop import simulate, simulate_batch
from npid_lib.servo.metrics import steady_state_metrics
from npid_lib.servo.plant import ServoParams
from npid_lib.servo.settings import MAX_SAMPLES, RunSettings
from npid_lib.theory.references import Sinusoid, Step


def test_defaults_are_the_papers_and_figure5s():
    s = RunSettings()
    assert s.q0 == published.Q0.value and s.m1 == 0.0
    assert s.reference == Sinusoid(amplitude=published.FIGURE5_AMPLITUDE_RAD.value, freq=1.0)
    assert (s.duration, s.ts, s.settle, s.n_samples) == (10.0, 1e-3, 3.0, 10_000)
    assert s.friction and s.quantization and not s.noise and s.seed == 0
    assert s.servo == ServoParams() and s.servo.u_max == published.U_SATURATION_V.value
    assert s.controller == ControllerParams()


def test_flat_keywords_are_routed_to_their_part():
    s = RunSettings.make(m1=5.0, q0=0.01, q1_filter_tau=0.0, delay_samples=1, u_max=8.0, freq=3.0, ts=5e-4)
    assert (s.controller.m1, s.controller.q0, s.controller.q1_filter_tau, s.controller.delay_samples) == \
        (5.0, 0.01, 0.0, 1)
    assert s.servo.u_max == 8.0 and s.reference == Sinusoid(0.2, 3.0) and s.ts == 5e-4
    # a change keeps the rest, and the other of freq/amplitude
    t = s.replace(amplitude=0.1)
    assert t.reference == Sinusoid(0.1, 3.0) and t.controller == s.controller and t.ts == s.ts
    # None means the default for the optional parts
    assert RunSettings.make(reference=None, u_max=None, K0=None) == RunSettings()


def test_one_object_gives_the_same_run_as_its_keywords():
    s = RunSettings.make(m1=2.0, freq=4.0, noise=True, seed=3, duration=5.0)
    a = simulate(settings=s)
    b = simulate(m1=2.0, freq=4.0, noise=True, seed=3, duration=5.0)
    assert np.array_equal(a.u, b.u) and a.settings == b.settings == s
    batch = simulate_batch(m1=(2.0,), freq=(4.0,), settings=s)
    assert batch.rms_error_rad[0, 0, 0] == pytest.approx(steady_state_metrics(a)["rms_error_rad"], rel=1e-9)


def test_a_reference_replaces_the_sinusoid():
    s = RunSettings.make(reference=Step(0.1, 1.0), duration=4.0)
    assert s.freq is None and s.amplitude is None
    with pytest.raises(ValueError, match="^freq: give either a reference or freq/amplitude"):
        RunSettings.make(reference=Step(0.1), freq=2.0)
    with pytest.raises(ValueError, match="^reference: simulate_batch runs sinusoids"):
        simulate_batch(m1=(0.0,), freq=(1.0,), reference=Step(0.1))


@pytest.mark.parametrize("kw, message", [
    (dict(colour="red"), "^colour: not a run setting"),
    (dict(friction="no"), "^friction: expected True or False, got 'no'"),
    (dict(noise="False"), "^noise: expected True or False, got 'False'"),
    (dict(quantization=1), "^quantization: expected True or False, got 1"),
    (dict(seed=1.5), "^seed: expected an integer >= 0, got 1.5"),
    (dict(seed=True), "^seed: expected an integer >= 0, got True"),
    (dict(delay_samples=-1), "^delay_samples: expected an integer >= 0"),
    (dict(ts=0.2), r"^ts: expected a sample period of at most 100 ms .*got ts = 200 ms"),
    (dict(ts=3e-3), r"^ts: expected a sample period that divides duration = 10 s .*got ts = 3 ms"),
    (dict(duration=1e-3), "^duration, ts: expected a run of at least 2 samples"),
    (dict(duration=(MAX_SAMPLES + 1) * 1e-3), r"^duration: expected at most \d+ samples"),
    (dict(freq=4000.0), "^freq: expected a reference frequency below the Nyquist limit"),
    (dict(duration=1.0, delay_samples=1000), r"^delay_samples: expected fewer delay samples than the run has \(1000\)"),
    (dict(x0=(0.0, 1.0)), r"^x0: expected \[ydot, y, int y\]"),
    (dict(servo="SRV-02B"), "^servo: expected a ServoParams"),
    (dict(reference=1.0), "^reference: expected a Reference"),
    (dict(amplitude=-0.1), "^amplitude: expected a value >= 0"),
    (dict(u_max=0.0), "^u_max: expected a value > 0"),
])
def test_each_rule_names_its_parameter(kw, message):
    with pytest.raises(ValueError, match=message):
        RunSettings.make(**kw)


def test_metrics_window_rules():
    s = RunSettings.make(freq=0.5)  # period 12.6 s: no whole period in the 7 s window
    assert s.window_start() == 3000  # the metrics fall back to the window after settle
    with pytest.raises(ValueError, match="^freq: expected at least one whole reference period"):
        s.window_start(whole_periods=True)
    with pytest.raises(ValueError, match="^settle: expected a settling time shorter than the run"):
        RunSettings.make(settle=10.0).window_start()
    w = RunSettings.make(freq=2.0)
    period = 2 * math.pi / 2.0
    assert (w.n_samples - w.window_start()) * w.ts == pytest.approx(math.floor(7.0 / period) * period, abs=1e-3)


def test_noise_is_seeded_and_off_by_default():
    off = RunSettings().noise_sequences()
    assert not np.any(off[0]) and not np.any(off[1])
    a = RunSettings.make(noise=True, seed=4).noise_sequences()
    b = RunSettings.make(noise=True, seed=4).noise_sequences()
    c = RunSettings.make(noise=True, seed=5).noise_sequences()
    assert np.array_equal(a[0], b[0]) and not np.array_equal(a[0], c[0])
    lsb = ServoParams().adc_lsb
    assert np.std(a[0]) == pytest.approx(lsb * ServoParams().pot_gain, rel=0.05)
