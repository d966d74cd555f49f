"""Exercises of notebook 05 (integral control by augmentation, Section 4): answers computed from the library."""
from __future__ import annotations

from functools import lru_cache

import numpy as np

from ..paper import srv02b
from ..symbolic import servo as symbolic_servo
from ..symbolic import theorems as symbolic_theorems
from ..theory import regulator
from ..theory.design import NPIDDesign, paper_design
from ..theory.references import Step
from .feedback import Exercise

#: Exercise 05.1: the set point [rad] and the time at which int y is read [s].
SET_POINT_RAD = 0.3
READ_AT_S = 10.0
#: Exercises 05.2 and 05.4: section 4's made-up A_pc = [alpha, 0]' [1/s^3] and its set point [rad].
ALPHA = -10.0
R_BAD = 1.0
#: Exercise 05.4: the doubled integral gain [V/(rad s)] and the run length [s].
KI_DOUBLED = 200.0
T_BAD_S = 20.0


def integral_state_for_set_point() -> float:
    """int y at 10 s [rad s] of the PID (K0) from rest following the set point y_d = 0.3 rad."""
    sim = regulator.simulate(paper_design(), np.zeros(3), READ_AT_S, reference=Step(SET_POINT_RAD), rule="off")
    return float(sim.x[-1, 2])


def xi_ramp_with_apc():
    """Eqn (24)'s xi for the ramp y_d = v t on the servo with A_pc = [alpha, 0]' (sympy 3x1 Matrix).

    In the symbols of notebook 05: ``a0`` of :mod:`npid_lib.symbolic.servo` and real ``t``, ``v``,
    ``alpha``.
    """
    import sympy as sp

    t, v, alpha = sp.symbols("t v alpha", real=True)
    A, _, _ = symbolic_servo.servo_matrices()
    A = A.copy()
    A[0, 2] = alpha
    y_d = v * t
    x_d = sp.Matrix([sp.diff(y_d, t), y_d, sp.integrate(y_d, (t, 0, t))])
    return (x_d.diff(t) - A * x_d).applyfunc(sp.simplify)


def xi_free_of_two_controller_states() -> str:
    """"yes" if xi loses both controller states (n_c = 2, A_cc free) once A_pc = 0 and B_c = 0."""
    import sympy as sp

    aug = symbolic_theorems.integral_augmentation(2, n_c=2)
    xi = aug.xi.subs({s: 0 for s in list(aug.A_pc) + list(aug.B_c)})
    return "yes" if xi.jacobian(aug.x_cd) == sp.zeros(*xi.jacobian(aug.x_cd).shape) else "no"


def _bad_design(ki: float) -> NPIDDesign:
    A, B, C = srv02b.state_matrices()
    A[0, 2] = ALPHA  # A_pc in the velocity row
    kd, kp, _ = srv02b.K0_PRINTED
    return NPIDDesign(A, B, C, [[kd, kp, ki]], [srv02b.K1[None, :]])


@lru_cache(maxsize=1)
def steady_error_with_doubled_ki() -> str:
    """Whether |e(20 s)| of the PID on section 4's plant gets "larger" or "smaller" with k_i = 200."""
    errors = []
    for ki in (srv02b.K0_PRINTED[2], KI_DOUBLED):
        sim = regulator.simulate(_bad_design(ki), np.zeros(3), T_BAD_S, reference=Step(R_BAD), rule="off")
        errors.append(abs(sim.error[-1, 1]))
    return "smaller" if errors[1] < errors[0] else "larger"


EXERCISES = (
    Exercise("05.1", "number", integral_state_for_set_point, rel=1e-4,
             hint="int y = int y_d - int e; what does int e do after the transient when xi = 0 "
                  "(section 3)? Then check your prediction with a simulation of section 3's kind."),
    Exercise("05.2", "expression", xi_ramp_with_apc,
             hint="build x_d = [v, v t, v t^2/2] as in section 3 and take x_d' - A x_d with section 4's "
                  "A_bad; use this notebook's real symbols t, v, alpha and symbolic_servo.a0."),
    Exercise("05.3", "choice", xi_free_of_two_controller_states, choices=("yes", "no"),
             hint="in section 3's derivation, where does A_cc enter xi? Redo it with "
                  "symbolic_theorems.integral_augmentation(2, n_c=2), set A_pc and B_c to zero and "
                  "take the Jacobian with respect to x_cd."),
    Exercise("05.4", "choice", steady_error_with_doubled_ki, choices=("larger", "smaller"),
             hint="section 4's steady error is -alpha r / (b k_i - alpha); simulate the PID "
                  "(rule=\"off\") for 20 s on the plant with K0 = [2.778, 33.33, 200] and compare e(20 s)."),
)
