"""Exercises of notebook 01 (the SRV-02B design, Section 6): answers computed from the design library."""
from __future__ import annotations

from functools import lru_cache

import scipy.optimize

from ..paper import srv02b
from ..symbolic import servo as symbolic_servo
from ..theory.design import paper_design
from .feedback import Exercise

#: Exercise 01.1: the integral gain of the new design [V/(rad s)].
KI_NEW = 50.0
#: Exercise 01.2: the time to arrive asked for [s], with k_i kept at the paper's 100.
TTA_TARGET_S = 0.2


def p13_for_new_ki() -> float:
    """P13 of the Section 6 design with k_i = 50 and the printed k_d, k_p."""
    kd, kp, _ = srv02b.K0_PRINTED
    return float(paper_design(K0=[kd, kp, KI_NEW]).P[0, 2])


@lru_cache(maxsize=1)
def zero_for_target_time() -> float:
    """The double PID zero (k_i = 100) whose sector line has a 0.2 s time to arrive [1/s]."""
    def tta(z: float) -> float:
        return paper_design(K0=list(symbolic_servo.pid_from_double_zero(z, 100.0))).time_to_arrive()[0] - TTA_TARGET_S

    return float(scipy.optimize.brentq(tta, 6.0, 14.0, xtol=1e-10))


def p12_symbolic():
    """P12 of Eqn (13) (Q_L = I) for the servo of Eqn (33), in the symbols a0, b, kd, kp, ki."""
    import sympy as sp

    P = symbolic_servo.servo_P()
    return sp.simplify(P[0, 1])


def cpb_rises_with_heavier_position_weight() -> str:
    """Whether CPB rises or falls when Q_L = diag(1, 10, 1) replaces the identity."""
    import numpy as np

    return "rises" if paper_design(Q_L=np.diag([1.0, 10.0, 1.0])).cpb > paper_design().cpb else "falls"


EXERCISES = (
    Exercise("01.1", "number", p13_for_new_ki, rel=1e-6,
             hint="build the design with paper_design(K0=[kd, kp, ki]) and read P[0, 2]; is it 1/(2 b ki)?"),
    Exercise("01.2", "number", zero_for_target_time, rel=1e-4,
             hint="pid_from_double_zero(z, 100) gives K0 for a double zero at -z; tabulate the time to "
                  "arrive for z from 6 to 14 to bracket 0.2 s, then solve with scipy.optimize.brentq."),
    Exercise("01.3", "expression", p12_symbolic,
             hint="solve Eqn (13) as section 5 did, but on the symbolic A_L = A - B K0 built from "
                  "symbolic_servo.servo_matrices() and the symbols kd, kp, ki; CPB = b P12 follows."),
    Exercise("01.4", "choice", cpb_rises_with_heavier_position_weight, choices=("rises", "falls"),
             hint="CPB = C P B picks P12 times b; a heavier weight on e in Q_L makes V penalise position "
                  "error more; compute paper_design(Q_L=np.diag([1, 10, 1])).cpb and compare."),
)
