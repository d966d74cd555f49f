"""Exercises of notebook 08 (Figure 8's sectors): answers computed from the design library."""
from __future__ import annotations

import numpy as np

from ..paper import srv02b
from ..theory import sector_fraction, sectors
from ..theory.design import NPIDDesign, paper_design
from .feedback import Exercise

#: Exercises 08.1 and 08.4: the diagonal of Q_L of the new design (a heavier weight on e).
Q_L_DIAG = (1.0, 10.0, 1.0)
#: Exercise 08.2: the high-gain direction K1 [V s/rad, V/rad, V/(rad s)] whose rest axis is asked.
K1_REST = (10.0, -1.0, 50.0)


def _heavier_e_design() -> NPIDDesign:
    return paper_design(Q_L=np.diag(Q_L_DIAG))


def time_to_arrive_heavier_e() -> float:
    """The time to arrive [s] of the sector line with Q_L = diag(1, 10, 1)."""
    return float(_heavier_e_design().time_to_arrive()[0])


def rest_axis_for_k1() -> str:
    """"yes" if the rest axis edot = 0, e != 0 lies in the sector for K1 = K1_REST, else "no"."""
    A, B, C = srv02b.state_matrices()
    design = NPIDDesign(A, B, C, srv02b.K0_PRINTED, [K1_REST])
    return "yes" if sectors.rest_axis_in_sector(design) else "no"


def rest_axis_crossing():
    """e where the boundary P11 edot + P12 e + P13 s = 0 of the slice int e = s meets edot = 0."""
    import sympy as sp

    P12, P13, s = sp.symbols("P_12 P_13 s", real=True)
    return -s * P13 / P12


def fraction_heavier_e() -> float:
    """The exact share of directions where high gain is allowed, Q_L = diag(1, 10, 1) [1]."""
    return float(sector_fraction.fraction_exact(_heavier_e_design()).value)


EXERCISES = (
    Exercise("08.1", "number", time_to_arrive_heavier_e, rel=1e-6,
             hint="the time to arrive is P11 / P12 of the new P; build the design with "
                  "paper_design(Q_L=np.diag([1, 10, 1])) and use time_to_arrive()."),
    Exercise("08.2", "choice", rest_axis_for_k1, choices=("yes", "no"),
             hint="at rest x~ = [0, e, 0], so the test is (Q_k1)_22 e^2 >= 0; which entry of K1 "
                  "sets the sign of (Q_k1)_22 = 2 K1_2 (P B)_2? Check with "
                  "sectors.rest_axis_in_sector."),
    Exercise("08.3", "expression", rest_axis_crossing,
             hint="set edot = 0 and int e = s in the plane P11 edot + P12 e + P13 int e = 0 and "
                  "solve for e (sp.solve), with the symbols the question defines."),
    Exercise("08.4", "number", fraction_heavier_e, rel=1e-6,
             hint="the share is 1 - angle(P B, K1') / pi with the new P; "
                  "sector_fraction.fraction_exact(design).value computes it."),
)
