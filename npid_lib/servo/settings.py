"""One settings object for a closed-loop run of the simulated SRV-02B: :class:`RunSettings`.

Everything a run depends on is one frozen dataclass, with every default written once and every
rule checked once, in :meth:`RunSettings.__post_init__`:

* the reference trajectory (default the Figure 5 sinusoid, 0.2 rad at 1 rad/s);
* the run: duration, sample period ts, the transient ``settle`` the metrics discard, the
  initial plant state x0;
* the plant's non-idealities: friction, ADC quantization, seeded sensor noise;
* the controller (:class:`~npid_lib.servo.controller.ControllerParams`: m1, q0 of Eqn 35, the
  q1 filter, the computation delay, K0, K1, Q_k1) and the servo
  (:class:`~npid_lib.servo.plant.ServoParams`: Table 1, friction, sensors, u_max), each with
  the defaults its own dataclass writes.

:meth:`RunSettings.make` accepts the flat keywords a user types (``m1=5, freq=2, u_max=8``)
and routes each to its part; :func:`~npid_lib.servo.loop.simulate`,
:func:`~npid_lib.servo.loop.simulate_batch`, the live sweep and the ``simulate`` command all
build their settings through it.

This module is numerical only; it draws nothing.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field, fields, replace

import numpy as np

from .. import _checks
from . import metrics
from ..theory.references import Reference, Sinusoid
from .controller import ControllerParams
from .plant import ServoParams

#: Longest run accepted, in samples (2000 s at 1 kHz, about 0.4 GB of time series): beyond it a
#: run would exhaust a laptop's memory rather than teach anything.
MAX_SAMPLES = 2_000_000
#: Default run length [s] (Figure 5's runs: 3 s of transient and 7 s of steady state).
DEFAULT_DURATION_S = 10.0
#: Default transient discarded by the metrics [s] (14 time constants of the PID's slowest pole, -4.8 1/s).
DEFAULT_SETTLE_S = 3.0
#: Default sample period of the controller and the zero-order hold [s] (1 kHz).
DEFAULT_TS_S = 1e-3
#: Longest sample period accepted [s]: the closed-loop poles reach 24 rad/s (Section 6).
MAX_TS_S = 0.1

#: Flat keywords routed to the controller and to the servo by :meth:`RunSettings.make`.
CONTROLLER_FIELDS = tuple(f.name for f in fields(ControllerParams))
SERVO_FIELDS = ("u_max",)
#: Flat keywords that describe the default sinusoid reference.
SINUSOID_FIELDS = ("freq", "amplitude")


@functools.lru_cache(maxsize=1)
def _defaults() -> "RunSettings":
    """The default settings, built once (frozen, so one instance serves every run)."""
    return RunSettings()


def _ms(ts: float) -> str:
    return f"{1e3 * ts:g} ms"


@dataclass(frozen=True)
class RunSettings:
    """Everything one closed-loop run of the simulated SRV-02B depends on.

    Parameters
    ----------
    reference : Reference
        Desired trajectory x_d (default ``Sinusoid(amplitude=0.2, freq=1.0)``, Figure 5's).
    duration : float
        Run length [s]; a whole number (at least 2, at most :data:`MAX_SAMPLES`) of samples.
    ts : float
        Sample period of the controller and the zero-order hold [s] (1 ms), at most
        :data:`MAX_TS_S`.
    settle : float
        Transient discarded by the steady-state metrics [s] (3 s: 14 time constants of the PID's
        slowest pole, -4.8 1/s); the metrics need it shorter than the run.
    friction : bool
        Coulomb friction with stiction (the servo's ``friction_model``), or none.
    quantization : bool
        ADC quantization and range clipping of both sensors.
    noise : bool
        Seeded Gaussian sensor noise (std ``servo.noise_pot`` / ``noise_tach`` [V]).
    seed : int
        Seed of the noise (numpy ``default_rng``), >= 0.
    x0 : (3,) tuple
        Initial plant state [ydot, y, int y] [rad/s, rad, rad s] (at rest at 0).
    controller : ControllerParams
        m1, q0, q1 filter, delay, K0, K1 and Q_k1 (defaults: Section 6).
    servo : ServoParams
        Plant, friction, sensors and saturation u_max (defaults: Table 1).

    Raises
    ------
    ValueError
        Naming the parameter: a setting of the wrong type or range, a sample period that does
        not divide the run, a reference frequency at or above the Nyquist limit pi/ts, a delay
        as long as the run.
    """

    reference: Reference = field(default_factory=Sinusoid)
    duration: float = DEFAULT_DURATION_S
    ts: float = DEFAULT_TS_S
    settle: float = DEFAULT_SETTLE_S
    friction: bool = True
    quantization: bool = True
    noise: bool = False
    seed: int = 0
    x0: tuple = (0.0, 0.0, 0.0)
    controller: ControllerParams = field(default_factory=ControllerParams)
    servo: ServoParams = field(default_factory=ServoParams)

    def __post_init__(self) -> None:
        if not isinstance(self.reference, Reference):
            raise ValueError(f"reference: expected a Reference (Sinusoid, Step, ArrayReference), "
                             f"got {type(self.reference).__name__}")
        if not isinstance(self.controller, ControllerParams):
            raise ValueError(f"controller: expected a ControllerParams, got {type(self.controller).__name__}")
        if not isinstance(self.servo, ServoParams):
            raise ValueError(f"servo: expected a ServoParams, got {type(self.servo).__name__}")
        for name in ("friction", "quantization", "noise"):
            object.__setattr__(self, name, _checks.boolean(name, getattr(self, name)))
        object.__setattr__(self, "seed", _checks.integer("seed", self.seed, 0))
        x0 = _checks.finite_array("x0", self.x0).ravel()
        if x0.shape != (3,):
            raise ValueError(f"x0: expected [ydot, y, int y] (3 numbers), got shape {x0.shape}")
        object.__setattr__(self, "x0", tuple(float(v) for v in x0))
        duration = _checks.positive("duration", self.duration)
        ts = _checks.positive("ts", self.ts)
        object.__setattr__(self, "duration", duration)
        object.__setattr__(self, "ts", ts)
        if ts > MAX_TS_S:
            raise ValueError(f"ts: expected a sample period of at most {_ms(MAX_TS_S)} (the closed-loop poles "
                             f"reach 24 rad/s), got ts = {_ms(ts)}")
        ratio = duration / ts
        if not math.isfinite(ratio):  # ts = 1e-320: refused before int() overflows
            raise ValueError(f"duration, ts: expected at most {MAX_SAMPLES} samples, got duration = {duration:g} s "
                             f"and ts = {ts:g} s (duration / ts = {ratio:g})")
        n = int(round(ratio))
        if n < 2:
            raise ValueError(f"duration, ts: expected a run of at least 2 samples, got duration = {duration:g} s "
                             f"and ts = {ts:g} s")
        if abs(ratio - n) > 1e-6 * max(1.0, ratio):
            raise ValueError(f"ts: expected a sample period that divides duration = {duration:g} s into whole "
                             f"samples, got ts = {_ms(ts)} (duration / ts = {ratio:g})")
        if n > MAX_SAMPLES:
            raise ValueError(f"duration: expected at most {MAX_SAMPLES} samples ({MAX_SAMPLES * ts:g} s at "
                             f"ts = {ts:g} s), got duration = {duration:g} s ({n} samples)")
        object.__setattr__(self, "settle", _checks.nonnegative("settle", self.settle))
        if self.freq:
            self.check_frequency("freq", self.freq)
        d = self.controller.delay_samples
        if d >= n:
            raise ValueError(f"delay_samples: expected fewer delay samples than the run has ({n}), got {d}")

    # ------------------------------------------------------------------ construction
    @classmethod
    def make(cls, base: "RunSettings | None" = None, **changes) -> "RunSettings":
        """Settings from flat keywords, each routed to its part, on top of ``base`` (or the defaults).

        Keywords: the fields of this class; ``freq`` [rad/s] and ``amplitude`` [rad] of a
        sinusoid reference (replacing the reference by ``Sinusoid(amplitude, freq)``, keeping
        the other of the two from a sinusoid ``base``); the controller's ``m1``, ``q0``,
        ``q1_filter_tau``, ``delay_samples``, ``K0``, ``K1``, ``Q_k1``, ``law`` and the law's
        and remedies' settings (:mod:`npid_lib.servo.laws`); the servo's ``u_max``
        [V]. ``None`` for ``reference``, ``u_max``, ``K0``, ``K1`` means "the default".

        Raises
        ------
        ValueError
            Naming an unknown keyword, or a setting its part refuses.
        """
        base = _defaults() if base is None else base
        if not isinstance(base, RunSettings):
            raise ValueError(f"settings: expected a RunSettings, got {type(base).__name__}")
        own = {f.name for f in fields(cls)}
        known = own | set(CONTROLLER_FIELDS) | set(SERVO_FIELDS) | set(SINUSOID_FIELDS)
        unknown = sorted(set(changes) - known)
        if unknown:
            raise ValueError(f"{unknown[0]}: not a run setting; expected one of {sorted(known)}")
        changes = {k: v for k, v in changes.items() if not (v is None and k in ("reference", "u_max", "K0", "K1"))}
        sinusoid = {k: changes.pop(k) for k in SINUSOID_FIELDS if k in changes}
        ctrl = {k: changes.pop(k) for k in CONTROLLER_FIELDS if k in changes}
        servo = {k: changes.pop(k) for k in SERVO_FIELDS if k in changes}
        if sinusoid:
            if "reference" in changes:
                raise ValueError(f"{next(iter(sinusoid))}: give either a reference or freq/amplitude, not both")
            ref = base.reference if isinstance(base.reference, Sinusoid) else Sinusoid()
            a = _checks.nonnegative("amplitude", sinusoid.get("amplitude", ref.amplitude))
            w = _checks.positive("freq", sinusoid.get("freq", ref.freq))
            changes["reference"] = Sinusoid(amplitude=a, freq=w)
        if ctrl:
            changes["controller"] = replace(changes.get("controller", base.controller), **ctrl)
        if servo:
            s = changes.get("servo", base.servo)
            if not isinstance(s, ServoParams):
                raise ValueError(f"servo: expected a ServoParams, got {type(s).__name__}")
            changes["servo"] = s.replace(**{k: _checks.positive(k, v) for k, v in servo.items()})
        return replace(base, **changes)

    def replace(self, **changes) -> "RunSettings":
        """A copy with some settings changed (flat keywords as for :meth:`make`), checked again."""
        return RunSettings.make(self, **changes)

    # ------------------------------------------------------------------ derived
    @property
    def n_samples(self) -> int:
        """Samples in the run, duration / ts."""
        return int(round(self.duration / self.ts))

    @property
    def freq(self) -> float | None:
        """Frequency of a periodic reference [rad/s] (Table 2's residual needs it), else None."""
        f = getattr(self.reference, "freq", None)
        return float(f) if f else None

    @property
    def amplitude(self) -> float | None:
        """Amplitude of a sinusoid reference [rad], else None."""
        return float(self.reference.amplitude) if isinstance(self.reference, Sinusoid) else None

    @property
    def m1(self) -> float:
        """The controller's maximum high-gain coefficient of Eqn (35) [1]."""
        return self.controller.m1

    @property
    def q0(self) -> float:
        """The controller's transition width of Eqn (35) [state units]."""
        return self.controller.q0

    def check_frequency(self, name: str, freq: float) -> None:
        """A sinusoid at or above pi/ts cannot be represented by the sampled controller."""
        if freq >= math.pi / self.ts:
            raise ValueError(f"{name}: expected a reference frequency below the Nyquist limit pi/ts = "
                             f"{math.pi / self.ts:.4g} rad/s (ts = {self.ts:g} s), got {freq:g} rad/s")

    def window_start(self, whole_periods: bool = False) -> int:
        """First sample of the steady-state window of the metrics (:func:`~npid_lib.servo.metrics.window_start`).

        With ``whole_periods``, a periodic reference must fit at least one whole period after
        ``settle`` (the ``simulate`` command asks this of its metrics).
        """
        return metrics.window_start(self.n_samples, self.ts, self.settle, self.freq, whole_periods)

    def noise_sequences(self) -> tuple[np.ndarray, np.ndarray]:
        """Potentiometer [rad] and tachometer [rad/s] noise for every sample (zeros without noise)."""
        n = self.n_samples
        if not self.noise:
            z = np.zeros(n)
            return z, z
        rng = np.random.default_rng(self.seed)
        s = self.servo
        return (rng.standard_normal(n) * s.noise_pot * s.pot_gain,
                rng.standard_normal(n) * s.noise_tach * s.tach_gain)

    def summary(self) -> dict:
        """The settings as a plain dict (the reference by its frequency and amplitude when a sinusoid)."""
        return dict(amplitude=self.amplitude, freq=self.freq, duration=self.duration, settle=self.settle,
                    ts=self.ts, friction=self.friction, quantization=self.quantization, noise=self.noise,
                    seed=self.seed, servo=self.servo, controller=self.controller, x0=self.x0)
