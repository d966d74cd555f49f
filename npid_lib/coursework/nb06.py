"""Exercises of notebook 06 (Proposition 3, friction compensation): answers computed from the library."""
from __future__ import annotations

import numpy as np
import scipy.optimize

from ..paper import srv02b
from ..symbolic import servo as symbolic_servo
from ..theory.design import NPIDDesign, high_gain_coefficient, paper_design
from .feedback import Exercise

#: Exercise 06.1: the double zero of the new PID [1/s], with k_i kept at the paper's 100 V/(rad s).
ZERO_NEW = 8.0
KI = 100.0
#: Exercise 06.3: a lightly damped mass-spring (notebook 01, section 10) measured through
#: y = x_2 - 0.5 x_1, with K0 = [1, 2] and K1 = C.
PLANT = {"A": [[-0.2, -4.0], [1.0, 0.0]], "B": [1.0, 0.0], "C": [-0.5, 1.0], "K0": [1.0, 2.0]}
#: Exercise 06.4: m1 and the smaller q0 [state units of x~; rad at rest] of the dead band asked for.
M1 = 5.0
Q0_SMALL = 0.0006


def cpb_for_new_zero() -> float:
    """CPB (Eqn 31) of the servo design whose PID has a double zero at s = -8 (k_i = 100)."""
    return float(paper_design(K0=list(symbolic_servo.pid_from_double_zero(ZERO_NEW, KI))).cpb)


def rest_boundary_expr():
    """-Q22 / (2 Q23) of the raw Q_k1 (K1 = [0, kp1, 0]): the rest-state boundary sigma/e [s]."""
    import sympy as sp

    A, B, _ = symbolic_servo.servo_matrices()
    kp1 = sp.Symbol("k_p1", positive=True)
    K1 = sp.Matrix([[0, kp1, 0]])
    P = symbolic_servo.servo_P()
    Q = K1.T * B.T * P + P * B * K1
    return sp.simplify(-Q[1, 1] / (2 * Q[1, 2]))


def plant_passes_proposition3() -> str:
    """"passes" if the plant of :data:`PLANT` with K1 = C has CPB > 0, else "fails"."""
    d = NPIDDesign(A=PLANT["A"], B=PLANT["B"], C=PLANT["C"], K0=PLANT["K0"], K_high=[PLANT["C"]])
    return "passes" if d.cpb > 0 else "fails"


def dead_band_small_q0() -> float:
    """Proportional dead band |e| [rad] at rest for m1 = 5 and q0 = 0.0006 (motor-route breakaway)."""
    T1 = srv02b.TABLE1
    v_break = T1.coulomb_friction.value * T1.resistance.value / T1.torque_constant.value
    design = paper_design()
    kp = srv02b.K0_PRINTED[1]

    def command(e_abs: float) -> float:
        k1 = high_gain_coefficient(design.q1(np.array([0.0, e_abs, 0.0])), M1, Q0_SMALL)
        return float(kp * (1.0 + k1) * e_abs - v_break)

    return float(scipy.optimize.brentq(command, 1e-9, 1.0, xtol=1e-14))


EXERCISES = (
    Exercise("06.1", "number", cpb_for_new_zero, rel=1e-6,
             hint="symbolic_servo.pid_from_double_zero(z, 100.0) gives K0; paper_design(K0=...).cpb, or "
                  "the closed form cpb_fn of section 2 with b = 13.90. Section 4's right panel says "
                  "which way CPB moves with z."),
    Exercise("06.2", "expression", rest_boundary_expr,
             hint="section 3's symbolic Qk1 holds the raw entries; simplify -Qk1[1, 1] / (2 Qk1[1, 2]) "
                  "(0-based indices) and compare with the CPB of section 2: k_p1 cancels."),
    Exercise("06.3", "choice", plant_passes_proposition3, choices=("passes", "fails"),
             hint="Proposition 3 is the sign of CPB (Eqn 31) with K1 = C: build NPIDDesign(A=..., B=..., "
                  "C=..., K0=..., K_high=[C]) and read .cpb; the output mixes velocity into y."),
    Exercise("06.4", "number", dead_band_small_q0, rel=1e-4,
             hint="section 5's command(e_abs) with high_gain_coefficient(..., 5.0, 0.0006) instead of "
                  "q0 = 0.006, solved with scipy.optimize.brentq; the answer is in rad, not mrad."),
)
