"""The numbers behind the live sweep (notebook 12): one setting, its PID baseline, its m1 curve.

A *setting* (:class:`SweepSetting`) is everything the live sweep lets a user change: the
maximum high-gain coefficient m1 and transition width q0 of Eqn (35), the sinusoid reference
(frequency, amplitude), friction and sensor quantization on or off, the sample period and the
time constant of the low-pass filter on q1 (Section 6.1). :class:`LiveSweep` turns a setting
into

* the NPID run at that setting and the PID run (m1 = 0) with the same other settings, both by
  :func:`npid_lib.servo.loop.simulate`, with their steady-state metrics and chatter index
  (:func:`npid_lib.servo.metrics.run_summary`) -- :meth:`LiveSweep.run`;
* the curve of the steady-state metrics against m1 over :data:`M1_GRID` for the same other
  settings, in one compiled call of :func:`npid_lib.servo.loop.simulate_batch` --
  :meth:`LiveSweep.curve`.

A setting is a view of :class:`~npid_lib.servo.settings.RunSettings` (:meth:`SweepSetting.run_settings`):
its defaults and its rules (a sample period of at most 100 ms that divides the run) are those
of the library's run settings.

Run length and window. Every run lasts :data:`DURATION_S` = 10 s and the metrics discard the
first :data:`SETTLE_S` = 3 s (the run settings' defaults, as in the Section 6 experiments):
the slowest closed-loop pole of the PID design is at -4.80 1/s, so 3 s is 14 time constants,
and the 7 s left hold at least one whole period of every reference from 1 rad/s up (the window
is trimmed to whole periods). A 10 s run at 1 kHz takes about a millisecond.

Caching. Moving m1 alone is the common gesture, so the PID run is cached per setting without
m1 and q0 (with m1 = 0 the gain k1 of Eqn 35 is 0 whatever q0, so q0 cannot change the PID run)
and the m1 curve per setting without m1; both caches keep the last :data:`CACHE_SIZE` entries.

This module is numerical only; it draws nothing.
"""
from __future__ import annotations

import math
from collections import OrderedDict
from dataclasses import dataclass, fields, replace

import numpy as np

from .. import _checks
from ..paper import published
from ..servo.controller import DEFAULT_Q1_FILTER_TAU_S
from ..servo.loop import SimResult, simulate, simulate_batch
from ..servo.metrics import run_summary
from ..servo.settings import DEFAULT_TS_S, RunSettings
from .choices import DURATION_S, FIGURE4_AMPLITUDE_RAD, FIGURE4_FREQ_RAD_S, FIGURE4_M1, SETTLE_S

#: m1 values of the RMS-error-versus-m1 curve (the m1 slider's range, 0 to 10) [1].
M1_GRID = tuple(float(m) for m in np.linspace(0.0, 10.0, 21))
#: Ranges of the live sweep's sliders: m1 [1], freq [rad/s], amplitude [rad].
M1_RANGE = (0.0, 10.0)
#: The q0 slider: log10 q0 in steps of 0.05 from about -4 to -1, on a grid through the
#: paper's q0 (a browser snaps a slider's value to its grid).
Q0_LOG10_STEP = 0.05
Q0_LOG10_RANGE = (math.log10(published.Q0.value) - 36 * Q0_LOG10_STEP,
                  math.log10(published.Q0.value) + 24 * Q0_LOG10_STEP)
FREQ_RANGE = (1.0, 15.0)
AMPLITUDE_RANGE = (0.01, 1.0)
#: Entries kept in each cache (PID runs, m1 curves).
CACHE_SIZE = 16


@dataclass(frozen=True)
class SweepSetting:
    """One setting of the live sweep (defaults: Figure 4's run without noise).

    Parameters
    ----------
    m1 : float
        Maximum high-gain coefficient of Eqn (35), >= 0 [1] (Figure 4: 5).
    q0 : float
        Transition width of Eqn (35), > 0 (default the paper's).
    freq : float
        Reference frequency [rad/s], > 0 (Figure 5: 1 to 15).
    amplitude : float
        Reference amplitude [rad], >= 0 (Figure 5: 0.2).
    friction : bool
        Coulomb friction with stiction in the plant, or none.
    quantization : bool
        12-bit ADC quantization of both sensors, or ideal sensors.
    ts : float
        Sample period [s] (1 ms), at most 0.1 s; must divide the 10 s run into whole samples.
    q1_filter_tau : float
        Time constant of the low-pass filter on q1 [s], >= 0 (10 ms; 0: no filter).
    """

    m1: float = FIGURE4_M1
    q0: float = published.Q0.value
    freq: float = FIGURE4_FREQ_RAD_S
    amplitude: float = FIGURE4_AMPLITUDE_RAD
    friction: bool = True
    quantization: bool = True
    ts: float = DEFAULT_TS_S
    q1_filter_tau: float = DEFAULT_Q1_FILTER_TAU_S

    def __post_init__(self) -> None:
        run = self.run_settings()  # every rule is the run settings' own
        for name, value in (("m1", run.m1), ("q0", run.q0), ("freq", run.freq), ("amplitude", run.amplitude),
                            ("friction", run.friction), ("quantization", run.quantization), ("ts", run.ts),
                            ("q1_filter_tau", run.controller.q1_filter_tau)):
            object.__setattr__(self, name, value)

    def run_settings(self) -> RunSettings:
        """The :class:`~npid_lib.servo.settings.RunSettings` of this setting (a :data:`DURATION_S` run)."""
        return RunSettings.make(m1=self.m1, q0=self.q0, freq=self.freq, amplitude=self.amplitude,
                                friction=self.friction, quantization=self.quantization, ts=self.ts,
                                q1_filter_tau=self.q1_filter_tau, duration=DURATION_S, settle=SETTLE_S)

    def with_m1(self, m1: float) -> "SweepSetting":
        """The same setting with another m1."""
        return replace(self, m1=m1)

    def pid_key(self) -> tuple:
        """Cache key of the PID run: every field but m1 and q0 (neither acts when m1 = 0)."""
        return tuple(getattr(self, f.name) for f in fields(self) if f.name not in ("m1", "q0"))

    def curve_key(self) -> tuple:
        """Cache key of the m1 curve: every field but m1."""
        return tuple(getattr(self, f.name) for f in fields(self) if f.name != "m1")


@dataclass
class SweepRun:
    """The NPID run of a setting and its PID baseline, with metrics.

    Attributes
    ----------
    setting : SweepSetting
    npid, pid : SimResult
        The run at ``setting`` and the run at m1 = 0 with the same other settings (the same
        object when m1 = 0).
    metrics, pid_metrics : dict
        :func:`~npid_lib.servo.metrics.run_summary` of each (steady-state metrics, ``chatter_V``, ``mean_k1``).
    window_start_s : float
        Start of the steady-state window of the metrics [s].
    """

    setting: SweepSetting
    npid: SimResult
    pid: SimResult
    metrics: dict
    pid_metrics: dict
    window_start_s: float

    def ratio(self, key: str) -> float:
        """NPID over PID for one metric (nan when the PID value is 0)."""
        base = self.pid_metrics[key]
        return self.metrics[key] / base if base else math.nan

    #: (label, metric key, scale, format) of the rows of :meth:`metric_rows`.
    ROWS = (
        ("RMS error [mrad]", "rms_error_rad", 1e3, ".3f"),
        ("RMS command [V]", "rms_command_V", 1.0, ".3f"),
        ("peak command [V]", "max_command_V", 1.0, ".3f"),
        ("chatter [V]", "chatter_V", 1.0, ".4f"),
        ("high gain on [%]", "high_gain_fraction", 100.0, ".1f"),
    )

    def metric_rows(self) -> list[tuple[str, str, str, str]]:
        """(label, PID, NPID, NPID/PID) as formatted strings, one row per metric of :attr:`ROWS`."""
        rows = []
        for label, key, scale, fmt in self.ROWS:
            r = self.ratio(key)
            rows.append((label, f"{scale * self.pid_metrics[key]:{fmt}}", f"{scale * self.metrics[key]:{fmt}}",
                         f"{r:.3f}" if math.isfinite(r) else "-"))
        return rows

    def setting_line(self) -> str:
        """The setting and the metrics' window in one line of text."""
        s = self.setting
        return (f"m1 = {s.m1:.2f}, q0 = {s.q0:.3g}, reference {s.amplitude:.3g} rad at {s.freq:.3g} rad/s, "
                f"friction {'on' if s.friction else 'off'}, quantization {'on' if s.quantization else 'off'}, "
                f"Ts = {1e3 * s.ts:.3g} ms, q1 filter {1e3 * s.q1_filter_tau:.3g} ms; "
                f"window {self.window_start_s:.2f} to {DURATION_S:.0f} s")

    def summary_lines(self) -> list[str]:
        """The setting and a fixed-width metrics table (what the notebook prints)."""
        lines = [self.setting_line(), f"{'':18s} {'PID':>9s} {'NPID':>9s} {'NPID/PID':>9s}"]
        lines += [f"{label:18s} {pid:>9s} {npid:>9s} {ratio:>9s}" for label, pid, npid, ratio in self.metric_rows()]
        return lines


@dataclass
class M1Curve:
    """Steady-state metrics against m1 for one setting's other values (the sweep's curve).

    Attributes
    ----------
    m1 : (M,) array [1]
    rms_error_rad : (M,) [rad]
    rms_command_V, max_command_V : (M,) [V]
    high_gain_fraction : (M,) [1]
    key : tuple, the :meth:`SweepSetting.curve_key` it was computed for
    """

    m1: np.ndarray
    rms_error_rad: np.ndarray
    rms_command_V: np.ndarray
    max_command_V: np.ndarray
    high_gain_fraction: np.ndarray
    key: tuple


class LiveSweep:
    """Runs of the live sweep with the PID baseline and the m1 curve cached.

    Parameters
    ----------
    m1_grid : sequence of float
        m1 values of the curve [1] (default :data:`M1_GRID`, 0 to 10 in steps of 0.5).

    Attributes
    ----------
    pid_runs, npid_runs, curves_computed : int
        How many PID runs, NPID runs and m1 curves were actually simulated (cache misses).
    """

    def __init__(self, m1_grid=M1_GRID):
        grid = np.atleast_1d(_checks.finite_array("m1_grid", m1_grid)).ravel()
        if grid.size < 2 or np.any(grid < 0) or np.any(np.diff(grid) <= 0):
            raise ValueError(f"m1_grid: expected at least two increasing values >= 0, got {grid.tolist()}")
        self.m1_grid = grid
        self._pid: OrderedDict = OrderedDict()
        self._curves: OrderedDict = OrderedDict()
        self.pid_runs = 0
        self.npid_runs = 0
        self.curves_computed = 0

    @staticmethod
    def _remember(cache: OrderedDict, key, value) -> None:
        cache[key] = value
        cache.move_to_end(key)
        while len(cache) > CACHE_SIZE:
            cache.popitem(last=False)

    def pid(self, setting: SweepSetting) -> tuple[SimResult, dict]:
        """The PID (m1 = 0) run for the setting's other values and its metrics (cached)."""
        key = setting.pid_key()
        hit = self._pid.get(key)
        if hit is None:
            result = simulate(settings=setting.with_m1(0.0).run_settings())
            hit = (result, run_summary(result))
            self.pid_runs += 1
            self._remember(self._pid, key, hit)
        else:
            self._pid.move_to_end(key)
        return hit

    def run(self, setting: SweepSetting) -> SweepRun:
        """The NPID run at ``setting`` and its cached PID baseline, with metrics."""
        if not isinstance(setting, SweepSetting):
            raise ValueError(f"setting: expected a SweepSetting, got {type(setting).__name__}")
        pid, pid_metrics = self.pid(setting)
        if setting.m1 == 0.0:
            npid, metrics = pid, dict(pid_metrics)
        else:
            npid = simulate(settings=setting.run_settings())
            metrics = run_summary(npid)
            self.npid_runs += 1
        i0 = npid.settings.window_start()
        return SweepRun(setting, npid, pid, metrics, pid_metrics, float(npid.t[i0]))

    def curve(self, setting: SweepSetting) -> M1Curve:
        """Metrics against m1 over ``m1_grid`` for the setting's other values (cached per setting)."""
        key = setting.curve_key()
        hit = self._curves.get(key)
        if hit is not None:
            self._curves.move_to_end(key)
            return hit
        b = simulate_batch(m1=self.m1_grid, q0=(setting.q0,), freq=(setting.freq,), settings=setting.run_settings())
        hit = M1Curve(m1=self.m1_grid.copy(), rms_error_rad=b.rms_error_rad[:, 0, 0],
                      rms_command_V=b.rms_command_V[:, 0, 0], max_command_V=b.max_command_V[:, 0, 0],
                      high_gain_fraction=b.high_gain_fraction[:, 0, 0], key=key)
        self.curves_computed += 1
        self._remember(self._curves, key, hit)
        return hit
