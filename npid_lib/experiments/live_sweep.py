"""The numbers behind the live sweep (notebook 12): one setting, its PID baseline, its m1 curve.

A *setting* (:class:`SweepSetting`) is everything the live sweep lets a user change: the
maximum high-gain coefficient m1 and transition width q0 of Eqn (35), the sinusoid reference
(frequency, amplitude), friction and sensor quantization on or off, the sample period and the
time constant of the low-pass filter on q1 (Section 6.1). :class:`LiveSweep` turns a setting
into

* the NPID run at that setting and the PID run (m1 = 0) with the same other settings, both by
  :func:`npid_lib.simulate.simulate`, with their steady-state metrics
  (:func:`npid_lib.simulate.steady_state_metrics`) and chatter index
  (:func:`npid_lib.experiments.chatter_index`) -- :meth:`LiveSweep.run`;
* the curve of the steady-state metrics against m1 over :data:`M1_GRID` for the same other
  settings, in one compiled call of :func:`npid_lib.simulate.simulate_batch` --
  :meth:`LiveSweep.curve`.

Run length and window. Every run lasts :data:`DURATION_S` = 10 s and the metrics discard the
first :data:`SETTLE_S` = 3 s (the Section 6 experiments' choice, :mod:`npid_lib.experiments`):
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
from dataclasses import asdict, dataclass, fields, replace

import numpy as np

from .. import _checks
from .section6 import DURATION_S, FIGURE4_M1, SETTLE_S, chatter_index
from ..servo.loop import SimResult, simulate, simulate_batch, steady_state_metrics, window_start

#: m1 values of the RMS-error-versus-m1 curve (the m1 slider's range, 0 to 10) [1].
M1_GRID = tuple(float(m) for m in np.linspace(0.0, 10.0, 21))
#: Ranges of the live sweep's sliders: m1 [1], freq [rad/s], amplitude [rad].
M1_RANGE = (0.0, 10.0)
#: The q0 slider: log10 q0 in steps of 0.05 from about -4 to -1, on a grid through the
#: paper's q0 = 0.006 (a browser snaps a slider's value to its grid).
Q0_LOG10_STEP = 0.05
Q0_LOG10_RANGE = (math.log10(0.006) - 36 * Q0_LOG10_STEP, math.log10(0.006) + 24 * Q0_LOG10_STEP)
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
        Transition width of Eqn (35), > 0 (paper 0.006).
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
    q0: float = 0.006
    freq: float = 1.0
    amplitude: float = 0.2
    friction: bool = True
    quantization: bool = True
    ts: float = 1e-3
    q1_filter_tau: float = 0.01

    def __post_init__(self) -> None:
        object.__setattr__(self, "m1", _checks.nonnegative("m1", self.m1))
        object.__setattr__(self, "q0", _checks.positive("q0", self.q0))
        object.__setattr__(self, "freq", _checks.positive("freq", self.freq))
        object.__setattr__(self, "amplitude", _checks.nonnegative("amplitude", self.amplitude))
        object.__setattr__(self, "ts", _checks.positive("ts", self.ts))
        object.__setattr__(self, "q1_filter_tau", _checks.nonnegative("q1_filter_tau", self.q1_filter_tau))
        for name in ("friction", "quantization"):
            v = getattr(self, name)
            if not isinstance(v, (bool, np.bool_)):
                raise ValueError(f"{name}: expected True or False, got {v!r}")
            object.__setattr__(self, name, bool(v))
        if self.ts > 0.1:
            raise ValueError(f"ts: expected a sample period of at most 100 ms, got ts = {1e3 * self.ts:g} ms")
        ratio = DURATION_S / self.ts
        if abs(ratio - round(ratio)) > 1e-6 * ratio:
            raise ValueError(f"ts: expected a sample period that divides the {DURATION_S:g} s run into whole "
                             f"samples (e.g. 0.5, 1, 2 or 5 ms), got ts = {1e3 * self.ts:g} ms")

    def with_m1(self, m1: float) -> "SweepSetting":
        """The same setting with another m1."""
        return replace(self, m1=m1)

    def simulate_kwargs(self) -> dict:
        """Keywords of :func:`npid_lib.simulate.simulate` for this setting (duration 10 s)."""
        kw = asdict(self)
        kw["duration"] = DURATION_S
        return kw

    def pid_key(self) -> tuple:
        """Cache key of the PID run: every field but m1 and q0 (neither acts when m1 = 0)."""
        return tuple(getattr(self, f.name) for f in fields(self) if f.name not in ("m1", "q0"))

    def curve_key(self) -> tuple:
        """Cache key of the m1 curve: every field but m1."""
        return tuple(getattr(self, f.name) for f in fields(self) if f.name != "m1")


def run_metrics(result: SimResult) -> dict:
    """Steady-state metrics of one run plus its chatter index.

    Returns
    -------
    dict
        The keys of :func:`npid_lib.simulate.steady_state_metrics` (``rms_error_rad`` [rad],
        ``rms_command_V`` [V], ``max_command_V`` [V], ``residual_rad`` [rad],
        ``high_gain_fraction`` [1]) over the window after :data:`SETTLE_S`, and ``chatter_V``
        [V], the RMS sample-to-sample change of the command over the same window.
    """
    m = steady_state_metrics(result, settle=SETTLE_S)
    i0 = window_start(result.t.size, result.ts, SETTLE_S, result.freq)
    m["chatter_V"] = chatter_index(result.u, i0)
    return m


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
        :func:`run_metrics` of each.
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
            result = simulate(**setting.with_m1(0.0).simulate_kwargs())
            hit = (result, run_metrics(result))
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
            npid = simulate(**setting.simulate_kwargs())
            metrics = run_metrics(npid)
            self.npid_runs += 1
        i0 = window_start(npid.t.size, npid.ts, SETTLE_S, npid.freq)
        return SweepRun(setting, npid, pid, metrics, pid_metrics, float(npid.t[i0]))

    def curve(self, setting: SweepSetting) -> M1Curve:
        """Metrics against m1 over ``m1_grid`` for the setting's other values (cached per setting)."""
        key = setting.curve_key()
        hit = self._curves.get(key)
        if hit is not None:
            self._curves.move_to_end(key)
            return hit
        kw = setting.simulate_kwargs()
        for name in ("m1", "q0", "freq"):
            kw.pop(name)
        b = simulate_batch(m1=self.m1_grid, q0=(setting.q0,), freq=(setting.freq,), settle=SETTLE_S, **kw)
        hit = M1Curve(m1=self.m1_grid.copy(), rms_error_rad=b.rms_error_rad[:, 0, 0],
                      rms_command_V=b.rms_command_V[:, 0, 0], max_command_V=b.max_command_V[:, 0, 0],
                      high_gain_fraction=b.high_gain_fraction[:, 0, 0], key=key)
        self.curves_computed += 1
        self._remember(self._curves, key, hit)
        return hit
