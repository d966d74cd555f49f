"""Exercises of notebook 07 (the simulated SRV-02B): answers computed from the servo layer."""
from __future__ import annotations

from functools import lru_cache

import numpy as np

from ..servo.loop import simulate
from ..servo.metrics import chatter_index
from ..servo.plant import ServoParams, open_loop_response
from ..theory.references import Step
from .feedback import Exercise

#: Exercise 07.1: another Coulomb torque at the output [N m].
TORQUE_NEW = 0.025
#: Exercise 07.2: static over Coulomb level [1], the constant voltage [V] held from rest, for 1 s.
STATIC_RATIO_BREAK = 1.3
U_CONST = 0.85
#: Exercise 07.3: static over Coulomb level [1] of the PID step run.
STATIC_RATIO_STEP = 1.5
#: Sample period of the runs [s].
TS = 1e-3


def friction_voltage_new_torque() -> float:
    """The motor-route friction voltage tau R / Kt [V] of a 0.025 N m Coulomb torque."""
    return float(ServoParams(coulomb_torque=TORQUE_NEW).coulomb_V)


def breaks_away() -> str:
    """"moves" if 0.85 V held from rest for 1 s moves the servo with static_ratio = 1.3, else "stuck"."""
    r = open_loop_response(np.full(1000, U_CONST), TS, ServoParams(static_ratio=STATIC_RATIO_BREAK))
    return "moves" if np.any(r.y != 0.0) else "stuck"


@lru_cache(maxsize=1)
def stuck_fraction_step() -> float:
    """Fraction of the samples stuck in section 5's PID step run (0.1 rad, 3 s) with static_ratio = 1.5."""
    run = simulate(Step(amplitude=0.1, t0=0.1), duration=3.0, servo=ServoParams(static_ratio=STATIC_RATIO_STEP))
    return float(run.stuck.mean())


@lru_cache(maxsize=1)
def chatter_without_filter() -> str:
    """Whether the NPID (m1 = 5, 2 rad/s) command chatter "rises" or "falls" with q1_filter_tau = 0."""
    def chatter(tau: float) -> float:
        run = simulate(freq=2.0, amplitude=0.2, duration=10.0, m1=5.0, q1_filter_tau=tau)
        return chatter_index(run.u, start=int(round(3.0 / run.ts)))

    return "rises" if chatter(0.0) > chatter(0.01) else "falls"


EXERCISES = (
    Exercise("07.1", "number", friction_voltage_new_torque, rel=1e-6,
             hint="section 1's motor route: the voltage whose current makes the torque, tau R / Kt, with "
                  "Table 1's R and Kt (servo.resistance, servo.torque_constant)."),
    Exercise("07.2", "choice", breaks_away, choices=("moves", "stuck"),
             hint="from rest the servo breaks away only when |u| exceeds the static level F_s = "
                  "static_ratio F_c, not F_c; check with open_loop_response(np.full(1000, 0.85), ts, "
                  "servo.replace(static_ratio=1.3)) and look at y."),
    Exercise("07.3", "number", stuck_fraction_step, abs=2e-3,
             hint="rerun section 5's PID step (Step(amplitude=0.1, t0=0.1), duration=3.0) with "
                  "servo=servo.replace(static_ratio=1.5) and take the mean of the run's stuck array."),
    Exercise("07.4", "choice", chatter_without_filter, choices=("rises", "falls"),
             hint="q1_filter_tau=0 takes the low-pass filter off q1 (section 5, the filter and the theory); simulate "
                  "the NPID run of section 5 with it and compare chatter_V (or "
                  "servo.metrics.chatter_index) with the filtered run."),
)
