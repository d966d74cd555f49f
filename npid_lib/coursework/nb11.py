"""Exercises of notebook 11 (Table 2, Section 6.2): answers computed from the metrics and the simulator."""
from __future__ import annotations

from functools import lru_cache

import numpy as np
import scipy.optimize

from ..experiments.table2 import table2
from ..paper import published
from ..servo import metrics
from ..servo.plant import ServoParams
from .feedback import Exercise

#: Exercise 11.1: the error signal's sample times [s] (two whole periods at 1 rad/s, 1 ms) ...
SIGNAL_TS_S = 1e-3
SIGNAL_DURATION_S = 4.0 * np.pi
#: ... its reference frequency [rad/s] ...
SIGNAL_FREQ_RAD_S = 1.0
#: ... and its parts [rad]: sinusoid (sin, cos), offset, and a friction-like square wave.
SIGNAL_SIN_RAD, SIGNAL_COS_RAD, SIGNAL_OFFSET_RAD, SIGNAL_SQUARE_RAD = 3e-3, 1e-3, 0.5e-3, 0.2e-3
#: Exercise 11.2: the multiple of Table 1's Coulomb friction.
FRICTION_FACTOR = 2.0
#: Exercise 11.4: the smooth friction models whose Table 2 ordering is asked for.
SMOOTH_MODELS = ("tanh", "lugre")


def signal() -> tuple[np.ndarray, np.ndarray]:
    """Exercise 11.1's error signal: (t [s], e [rad])."""
    t = np.arange(0.0, SIGNAL_DURATION_S, SIGNAL_TS_S)
    w = SIGNAL_FREQ_RAD_S
    e = (SIGNAL_SIN_RAD * np.sin(w * t) + SIGNAL_COS_RAD * np.cos(w * t) + SIGNAL_OFFSET_RAD
         + SIGNAL_SQUARE_RAD * np.sign(np.sin(w * t)))
    return t, e


def signal_residual() -> float:
    """The residual of :func:`signal` after removing the sinusoid at 1 rad/s and a constant [rad]."""
    t, e = signal()
    return metrics.residual(t, e, SIGNAL_FREQ_RAD_S)


def pid_residual(friction_scale: float) -> float:
    """Table 2's PID residual with Table 1's Coulomb friction times ``friction_scale`` [rad]."""
    base = ServoParams()
    servo = base.replace(coulomb_torque=friction_scale * base.coulomb_torque)
    return float(table2(m1=(0.0,), servo=servo).residual_rad[0])


def doubled_friction_raises_residual() -> str:
    """Whether doubling the Coulomb friction raises the PID residual by "more" or "less" than 2 times."""
    return "more" if pid_residual(FRICTION_FACTOR) > FRICTION_FACTOR * pid_residual(1.0) else "less"


@lru_cache(maxsize=1)
def friction_scale_for_paper_pid() -> float:
    """The multiple of Table 1's Coulomb friction whose simulated PID residual is the paper's 15.4 mrad."""
    target = published.TABLE2_RESIDUAL_RAD.value[0]
    return float(scipy.optimize.brentq(lambda s: pid_residual(s) - target, 1.0, 5.0, xtol=1e-6))


def ordering_survives_smooth_friction() -> str:
    """"yes" when the residual falls at every step of m1 with each smooth friction model, else "no"."""
    for model in SMOOTH_MODELS:
        r = table2(servo=ServoParams().replace(friction_model=model)).residual_rad
        if not np.all(np.diff(r) < 0):
            return "no"
    return "yes"


EXERCISES = (
    Exercise("11.1", "number", signal_residual, rel=1e-6,
             hint="fit a sin(w t) + b cos(w t) + c by least squares and take the RMS of what is left "
                  "(servo.metrics.residual(t, e, freq), or section 1's lstsq by hand); the residual is "
                  "in rad, like e."),
    Exercise("11.2", "choice", doubled_friction_raises_residual, choices=("more", "less"),
             hint="run ex.table2(m1=(0.0,), servo=ServoParams().replace(coulomb_torque=...)) at 1 and 2 "
                  "times Table 1's 0.015 N m and compare the PID residuals; section 6's friction_scale "
                  "rows show the trend."),
    # the residual is not smooth in the scale at the 0.05 % level (stick-slip events come and go),
    # so roots found another way differ by a few 1e-4; 2e-3 also accepts three significant figures
    Exercise("11.3", "number", friction_scale_for_paper_pid, rel=2e-3,
             hint="the PID residual rises with the friction scale (section 6); solve "
                  "residual(scale) = paper.TABLE2_RESIDUAL_RAD.value[0] with scipy.optimize.brentq "
                  "between 1 and 5 (a scale, not a torque); three significant figures are enough."),
    Exercise("11.4", "choice", ordering_survives_smooth_friction, choices=("yes", "no"),
             hint="run ex.table2(servo=ServoParams().replace(friction_model=...)) for 'tanh' and 'lugre' "
                  "and check that residual_rad falls at every step of m1 (np.diff < 0) for both."),
)
