"""Exercises of notebook 09 (Figure 4: tracking and chatter): answers from the servo simulator."""
from __future__ import annotations

from functools import lru_cache

from ..experiments.choices import (DURATION_S, FIGURE4_AMPLITUDE_RAD, FIGURE4_FREQ_RAD_S,
                                   FIGURE4_M1, SETTLE_S)
from ..servo.loop import simulate
from ..servo.metrics import chatter_index, window_start
from .feedback import Exercise

#: Exercise 09.1: a command sequence [V] that flickers by one 0.1 V step from sample to sample.
COMMAND_SEQUENCE_V = (0.7, 0.8, 0.7, 0.7, 0.8, 0.9, 0.8)
#: Exercise 09.4: the reference frequency of the faster Figure 4 run [rad/s].
FAST_FREQ_RAD_S = 5.0
#: Exercise 09.3: the three predictions offered for the chatter without the q1 filter.
FILTER_CHOICES = ("lower", "up to double", "more than double")


def sequence_chatter() -> float:
    """The chatter index [V] of COMMAND_SEQUENCE_V."""
    return chatter_index(COMMAND_SEQUENCE_V)


def breakaway_time():
    """Time after a reversal at which k_p e = F_s, with e = (A w^2 / 2) dt^2 while stuck [s]."""
    import sympy as sp

    A, w, kp, Fs = sp.symbols("A omega k_p F_s", positive=True)
    return sp.sqrt(2 * Fs / (kp * A * w ** 2))


@lru_cache(maxsize=1)
def filter_removal_effect() -> str:
    """How NPID's chatter changes without the q1 filter, quantization only (Figure 4's run)."""
    kw = dict(freq=FIGURE4_FREQ_RAD_S, amplitude=FIGURE4_AMPLITUDE_RAD, m1=FIGURE4_M1,
              duration=DURATION_S, noise=False)
    with_filter = simulate(**kw)
    without = simulate(q1_filter_tau=0.0, **kw)
    i0 = window_start(with_filter.t.size, with_filter.ts, SETTLE_S, with_filter.freq)
    ratio = chatter_index(without.u, i0) / chatter_index(with_filter.u, i0)
    if ratio < 1:
        return FILTER_CHOICES[0]
    return FILTER_CHOICES[1] if ratio <= 2 else FILTER_CHOICES[2]


@lru_cache(maxsize=1)
def fast_high_gain_fraction() -> float:
    """Share of the window's samples in high gain, NPID m1 = 5 at 5 rad/s (noise on) [1]."""
    from ..experiments.figure4 import figure4_runs

    return float(figure4_runs(freq=FAST_FREQ_RAD_S).summary["npid"]["high_gain_fraction"])


EXERCISES = (
    Exercise("09.1", "number", sequence_chatter, rel=1e-6,
             hint="the chatter index is the RMS of the sample-to-sample changes: np.diff, then the "
                  "root of the mean square (not the RMS of u itself, nor the mean |change|)."),
    Exercise("09.2", "expression", breakaway_time,
             hint="set k_p (A omega^2 / 2) dt^2 = F_s and solve for dt > 0 (sp.solve), with the "
                  "positive symbols the question defines."),
    Exercise("09.3", "choice", filter_removal_effect, choices=FILTER_CHOICES,
             hint="without noise the q1 that flickers is driven by the ADC steps alone; run "
                  "simulate(freq=1, amplitude=0.2, m1=5, noise=False) with and without "
                  "q1_filter_tau=0.0 and compare ex.chatter_index over the same window."),
    Exercise("09.4", "number", fast_high_gain_fraction, rel=1e-3,
             hint="ex.figure4_runs(freq=5.0) runs Figure 4's pair at 5 rad/s; its summary['npid'] "
                  "holds the share of samples in high gain (a fraction, not a percentage)."),
)
