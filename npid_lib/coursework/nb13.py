"""Exercises of notebook 13 (the sector explorer, Section 6.1, Figure 8): answers computed from the design."""
from __future__ import annotations

import numpy as np

from ..theory import sector_fraction, sectors
from ..theory.design import paper_design
from .feedback import Exercise

#: Exercise 13.1: the diagonal of Q_L (weights on edot, e, int e).
Q_L_DIAGONAL = (100.0, 1.0, 1.0)
#: Exercise 13.2: K1 along the velocity error only [V s/rad, V/rad, V/(rad s)].
K1_VELOCITY = (1.0, 0.0, 0.0)
#: Exercise 13.3: K1 with a velocity component added to the paper's [V s/rad, V/rad, V/(rad s)].
K1_TILTED = (2.0, 33.33, 0.0)


def cpb_for_q_l() -> float:
    """CPB (Eqn 31) of the Section 6 design with Q_L = diag(100, 1, 1), in the units of P times B."""
    return float(paper_design(Q_L=np.diag(Q_L_DIAGONAL)).cpb)


def rest_axis_in_sector_for_velocity_k1() -> str:
    """"yes" when the rest axis (edot = 0, e != 0, int e = 0) is in the sector for K1 = [1, 0, 0]."""
    return "yes" if sectors.rest_axis_in_sector(paper_design(K_high=[list(K1_VELOCITY)])) else "no"


def fraction_for_tilted_k1() -> float:
    """The exact fraction of state space where high gain is allowed, K1 = [2, 33.33, 0] [1]."""
    return float(sector_fraction.fraction_exact(paper_design(K_high=[list(K1_TILTED)])).value)


def time_to_arrive_of_k1_line():
    """-e/edot on the line K1 x~ = 0 of the slice int e = 0, for K1 = [k_v, k_p, 0]: k_v / k_p [s]."""
    import sympy as sp

    kv, kp = sp.symbols("k_v k_p", positive=True)
    e, edot = sp.symbols("e edot", real=True)
    (edot_line,) = sp.solve(sp.Eq(kv * edot + kp * e, 0), edot)
    return sp.simplify(-e / edot_line)


EXERCISES = (
    Exercise("13.1", "number", cpb_for_q_l, rel=1e-6,
             hint="paper_design(Q_L=np.diag([...])) builds the design with another Q_L; CPB is its .cpb "
                  "(the dashboard's readout prints it too)."),
    Exercise("13.2", "choice", rest_axis_in_sector_for_velocity_k1, choices=("yes", "no"),
             hint="on the rest axis x~ = [0, e, 0], so x~' Q_k1 x~ = 2 (K1 x~)(B' P x~); what is K1 x~ "
                  "there for this K1? sectors.rest_axis_in_sector(design) checks it."),
    Exercise("13.3", "number", fraction_for_tilted_k1, rel=1e-6,
             hint="sector_fraction.fraction_exact(paper_design(K_high=[[...]])).value, "
                  "1 - angle(PB, K1')/pi; the Monte Carlo estimate is not close enough."),
    Exercise("13.4", "expression", time_to_arrive_of_k1_line,
             hint="in the slice int e = 0, K1 x~ = k_v edot + k_p e; set it to 0, solve for edot and "
                  "form -e / edot, with k_v, k_p = sympy.symbols('k_v k_p', positive=True)."),
)
