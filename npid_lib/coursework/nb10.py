"""Exercises of notebook 10 (Figures 5-7 and what NPID buys without friction): answers from the
continuous-time loop, the design and the servo simulator."""
from __future__ import annotations

from functools import lru_cache

from ..experiments.choices import GROUPED_UP_TO_RAD_S
from ..servo.loop import simulate_batch
from .feedback import Exercise

#: Exercise 10.1: the m1 of notebook 04's continuous-time pair, Eqn (35) with q0 = 0.006 [1].
PAIR_M1 = 5.0
#: Exercise 10.3: "tightly grouped" means max / min of the RMS commands at most this [1].
GROUPED_RATIO = 1.03
#: Exercise 10.4: m1 [1], frequency [rad/s] and amplitude [rad] of the predicted reduction.
PREDICT_M1 = 2.0
PREDICT_FREQ_RAD_S = 6.0
PREDICT_AMPLITUDE_RAD = 0.4
#: Exercise 10.4: how far a prediction may be from the simulated reduction [dB].
PREDICT_BAND_DB = 0.75


@lru_cache(maxsize=1)
def continuous_eqn35_reduction_db() -> float:
    """20 log10(e_PID / e_NPID) [dB] of notebook 04's loop at 5 rad/s, Eqn (35), m1 = 5."""
    import numpy as np

    from ..experiments.no_friction import continuous_ideal_loop

    loop = continuous_ideal_loop(m1=(0.0, PAIR_M1))
    return float(20.0 * np.log10(loop.rms_error_eqn35_rad[0] / loop.rms_error_eqn35_rad[1]))


def q1_on_slice():
    """q1 = x~' Q_k1 x~ / ||x~|| for x~ = [r e, e, 0] (e > 0), with (Q_k1)_11 = 0."""
    import sympy as sp

    e = sp.Symbol("e", positive=True)
    r = sp.Symbol("r", real=True)
    q12, q22 = sp.symbols("q_12 q_22", positive=True)
    return e * (q22 + 2 * q12 * r) / sp.sqrt(1 + r ** 2)


@lru_cache(maxsize=1)
def grouped_without_friction() -> str:
    """"yes" if the RMS commands stay within GROUPED_RATIO up to 10 rad/s with friction off."""
    from ..experiments.figures5_7 import figure5_sweep

    spread = figure5_sweep(friction=False).command_spread(GROUPED_UP_TO_RAD_S)
    return "yes" if spread.max() <= GROUPED_RATIO else "no"


@lru_cache(maxsize=1)
def reduction_at_double_amplitude() -> float:
    """The m1 = 2 reduction [dB] at 6 rad/s of a 0.4 rad sinusoid (friction on, Figure 5's runs)."""
    import numpy as np

    b = simulate_batch(m1=(0.0, PREDICT_M1), freq=(PREDICT_FREQ_RAD_S,),
                       amplitude=PREDICT_AMPLITUDE_RAD)
    e = b.rms_error_rad[:, 0, 0]
    return float(20.0 * np.log10(e[0] / e[1]))


EXERCISES = (
    Exercise("10.1", "number", continuous_eqn35_reduction_db, rel=1e-3,
             hint="the reduction is 20 log10 of PID's RMS error over NPID's, from the Eqn (35) "
                  "column of the continuous-loop table (its printed mrad are precise enough)."),
    Exercise("10.2", "expression", q1_on_slice,
             hint="x~' Q x~ on this slice is e (2 q12 edot + q22 e) and ||x~|| is "
                  "sqrt(edot^2 + e^2); put edot = r e and use the symbols the question defines "
                  "(e positive, r real)."),
    Exercise("10.3", "choice", grouped_without_friction, choices=("yes", "no"),
             hint="with friction the low-frequency command is mostly the Coulomb level, the same "
                  "for every m1; without it? Run ex.figure5_sweep(friction=False) and look at "
                  "command_spread()."),
    Exercise("10.4", "number", reduction_at_double_amplitude, abs=PREDICT_BAND_DB, tell_direction=False,
             hint="larger errors push q1 past q0, so k1 comes closer to m1 (the section without "
                  "friction); a prediction within 0.75 dB counts. Check it with "
                  "simulate_batch(m1=(0, 2), freq=(6,), amplitude=0.4)."),
)
