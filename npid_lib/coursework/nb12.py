"""Exercises of notebook 12 (the live sweep, Section 6.1): answers computed with the live sweep's model."""
from __future__ import annotations

from functools import lru_cache

from ..experiments.live_sweep import LiveSweep, SweepSetting
from .feedback import Exercise

#: Exercise 12.1: the setting whose NPID/PID RMS error ratio is asked for (others: the defaults).
RATIO_M1, RATIO_FREQ_RAD_S = 2.0, 5.0
#: Exercise 12.2: q0 raised from the paper's 0.006 to this.
RAISED_Q0 = 0.1


@lru_cache(maxsize=1)
def _model() -> LiveSweep:
    return LiveSweep()


def _run(**setting):
    return _model().run(SweepSetting(**setting))


def rms_error_ratio() -> float:
    """NPID over PID RMS error at m1 = 2, 5 rad/s, the other settings at their defaults [1]."""
    return _run(m1=RATIO_M1, freq=RATIO_FREQ_RAD_S).ratio("rms_error_rad")


def raising_q0_changes_chatter() -> str:
    """Whether raising q0 from 0.006 to 0.1 "lowers" or "raises" the NPID chatter (default setting)."""
    lowered = _run(q0=RAISED_Q0).metrics["chatter_V"] < _run().metrics["chatter_V"]
    return "lowers" if lowered else "raises"


def chatter_left_without_quantization() -> float:
    """NPID chatter with ideal sensors over that with the 12-bit ADC, default setting [1]."""
    return _run(quantization=False).metrics["chatter_V"] / _run().metrics["chatter_V"]


def rms_error_ratio_without_friction() -> float:
    """NPID over PID RMS error on the frictionless servo, default setting (m1 = 5, 1 rad/s) [1]."""
    return _run(friction=False).ratio("rms_error_rad")


def q1_for_fraction():
    """The q1 at which Eqn (35) gives k1 = f m1, in the symbols q0 and f (0 < f < 1)."""
    import sympy as sp

    q1, q0, f, m1 = sp.symbols("q1 q0 f m1", positive=True)
    (solution,) = sp.solve(sp.Eq(m1 * q1 / (q1 + q0), f * m1), q1)
    return solution


EXERCISES = (
    Exercise("12.1", "number", rms_error_ratio, rel=1e-4,
             hint="build live_sweep.SweepSetting(m1=..., freq=...), run it with model.run(setting) and "
                  "take .ratio('rms_error_rad'): NPID over PID, not the other way round."),
    Exercise("12.2", "choice", raising_q0_changes_chatter, choices=("lowers", "raises"),
             hint="a larger q0 makes k1 of Eqn (35) rise more gradually as q1 crosses 0; compare "
                  "model.run(live_sweep.SweepSetting(q0=0.1)).metrics['chatter_V'] with the default's."),
    Exercise("12.3", "number", chatter_left_without_quantization, rel=1e-4,
             hint="divide metrics['chatter_V'] of the NPID run with quantization=False by that of the "
                  "default run (NPID, not the PID column): the share left, not the share removed."),
    Exercise("12.4", "number", rms_error_ratio_without_friction, rel=1e-4,
             hint="the default setting with friction=False; .ratio('rms_error_rad') of the run is NPID "
                  "over PID, each on the frictionless servo."),
    Exercise("12.5", "expression", q1_for_fraction,
             hint="set m1 q1 / (q1 + q0) = f m1 (q1 > 0) and solve for q1 with sympy.solve, using "
                  "sympy.symbols('q1 q0 f', positive=True); the answer holds for every m1 > 0."),
)
