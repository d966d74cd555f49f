"""Exercises of notebook 03 (Theorem 1, Section 2.1): answers from theory.design, theory.regulator
and symbolic.theorems.

States are the SRV-02B's x = [ydot, y, int y] in [rad/s, rad, rad s] (Eqn 33).
"""
from __future__ import annotations

import numpy as np

from ..paper import srv02b
from ..symbolic import theorems as symbolic_theorems
from ..theory import regulator
from ..theory.design import NPIDDesign, paper_design
from .feedback import Exercise

#: Exercise 03.1: the state [rad/s, rad, rad s] and the high-gain coefficient k1 of the Vdot asked.
X_VDOT = (0.5, 0.2, 0.1)
K1_VDOT = 5.0
#: Exercise 03.3: the heavier position weight of Q_L, the run of section 5 (x0 [rad/s, rad, rad s],
#: duration [s], m1) and the tolerance on a rise of V between samples (relative to V(0)).
Q_L_HEAVY = (1.0, 100.0, 1.0)
X0_RUN, T_RUN, M1_RUN = (0.0, 0.5, 0.0), 4.0, 5.0
RISE_TOL = 1e-9
#: Exercise 03.4: the high-gain coefficient whose frozen loop is asked about.
K1_SLOW = 20.0


def vdot_at_state() -> float:
    """Exercise 03.1: Vdot = -x'(Q_L + s k1 Q_k1)x (Eqns 14-15) at X_VDOT, k1 = 5 (V per second)."""
    return paper_design().lyapunov_derivative(np.array(X_VDOT), [K1_VDOT])


def two_state_sector_form():
    """Exercise 03.2: x' Q_k1 x for the explicit 2-state system of section 3 (its symbols)."""
    import sympy as sp

    T = symbolic_theorems.theorem1_explicit(2, n_high=1)
    return sp.expand((T.x.T * T.Q_k[0] * T.x)[0, 0])


def heavy_position_weight_design() -> NPIDDesign:
    """The Section 6 design with Q_L = diag(1, 100, 1), built as the exercise asks."""
    A, B, C = srv02b.state_matrices()
    return NPIDDesign(A, B, C, srv02b.K0_PRINTED, [srv02b.K1], Q_L=np.diag(Q_L_HEAVY))


def v_with_heavy_position_weight() -> str:
    """Exercise 03.3: "never rises" or "rises": V of the Q_L = diag(1, 100, 1) design, m1 = 5."""
    sim = regulator.simulate(heavy_position_weight_design(), np.array(X0_RUN), T_RUN, m1=M1_RUN)
    return "never rises" if np.all(np.diff(sim.V) <= RISE_TOL * sim.V[0]) else "rises"


def slow_decay_rate() -> float:
    """Exercise 03.4: d(ln V)/dt = 2 x (slowest pole of A - B(K0 + 20 K1)) [1/s]."""
    d = paper_design()
    poles = np.linalg.eigvals(d.A - d.B @ (d.K0 + K1_SLOW * d.K_high[0]))
    return float(2 * poles.real.max())


EXERCISES = (
    Exercise("03.1", "number", vdot_at_state, rel=1e-6,
             hint="is the state in the sector (x' Q_k1 x >= 0, Eqn 17)? Then "
                  "Vdot = -x'(Q_L + k1 Q_k1)x with the unscaled design.Q_k_raw[0] that goes with "
                  "K1 = [0, 33.33, 0]; "
                  "design.lyapunov_derivative(x, [k1]) computes it too."),
    Exercise("03.2", "expression", two_state_sector_form,
             hint="Q_k1 = K1'B'P + PBK1 (Eqn 16), so x'Q_k1 x is twice the product of the two "
                  "scalars K1 x and B'P x; build them from K1_2, B2, P2, x2 of section 3 and take "
                  "the [0, 0] entry of each."),
    Exercise("03.3", "choice", v_with_heavy_position_weight, choices=("never rises", "rises"),
             hint="which assumption of Theorem 1 does the new Q_L keep, or break? Rerun section 5's "
                  "simulation with the new design and look at np.diff(sim.V)."),
    Exercise("03.4", "number", slow_decay_rate, rel=1e-2,
             hint="V ~ x'Px decays at twice the rate of the slowest pole of the frozen loop "
                  "A - B(K0 + k1 K1), as section 5 found for k1 = 5; the pole moves toward -ki/kp. "
                  "A value fitted to a simulation is accepted within 1 %."),
)
