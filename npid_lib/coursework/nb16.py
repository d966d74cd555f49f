"""Exercises of notebook 16 (robust NPID over Table 1's uncertainty): answers computed by the theory layer.

None of the expected values is printed in the notebook: 16.1 asks about a plant inside the box
with the max-share P, 16.3 about a sensor error, 16.4 for the max-share P's certified scale and
16.5 for the closest design at another margin.
"""
from __future__ import annotations

import numpy as np
import sympy as sp

from ..theory import robust
from ..theory.design import paper_design
from .feedback import Exercise

#: Exercise 16.1: the plant asked for, inside Table 1's box (a0, b0) [1/s, rad/(V s)].
PLANT_16_1 = (2.30, 6.10)
#: Exercise 16.1's tolerance (relative): the solver's P is reproducible to far better than this.
REL_16_1 = 1e-4
#: Exercise 16.3: the tachometer reads y' times this factor (5 % high); position is exact.
TACHOMETER_FACTOR_16_3 = 1.05
#: Exercise 16.5: the LMI margin mu asked for, with the target P_paper held (not scaled with mu).
MARGIN_16_5 = 0.5


def interior_margin() -> float:
    """lambda_min(Q_L) at :data:`PLANT_16_1` with the max-share robust P and the paper's K0."""
    return float(robust.lyapunov_margin(robust.robust_max_share().P, *PLANT_16_1))


def rank_two_lambda_min():
    """lambda_min of I + r p' + p r' (r, p in R^3, not parallel) in rp = r.p, r_norm = |r|, p_norm = |p|."""
    rp = sp.Symbol("rp", real=True)
    r_norm, p_norm = sp.symbols("r_norm p_norm", positive=True)
    return 1 + rp - r_norm * p_norm


def sector_changes_with_tachometer() -> str:
    """"yes" if a tachometer :data:`TACHOMETER_FACTOR_16_3` high moves the paper's high-gain set, else "no".

    The controller tests x_hat' Q_k1 x_hat >= 0 with x_hat = D x, D = diag(factor, 1, 1): in the
    true state that is x' (D Q_k1 D) x >= 0; the set is the same iff D Q_k1 D is a positive
    multiple of Q_k1.
    """
    Q = paper_design().Q_k[0]
    D = np.diag([TACHOMETER_FACTOR_16_3, 1.0, 1.0])
    DQD = D @ Q @ D
    same = np.allclose(DQD / np.linalg.norm(DQD, 2), Q, rtol=0, atol=1e-12)
    return "no" if same else "yes"


def max_share_certified_scale() -> float:
    """Largest rho for which the max-share robust P certifies Table 1's box scaled by rho."""
    return robust.certified_scale(robust.robust_max_share().P)


def closest_share_at_margin() -> float:
    """High-gain share of the P closest to P_paper (target not scaled) with Q_L(v) >= :data:`MARGIN_16_5` I."""
    lmi = robust.robust_lmi(margin=MARGIN_16_5, target_scale=1.0)
    return robust.design_cost(lmi.design).high_gain_fraction


EXERCISES = (
    Exercise("16.1", "number", interior_margin, rel=REL_16_1,
             hint="take P = robust.robust_max_share().P and K0 = d.K0; build A_L = A - B K0 at that plant "
                  "(srv02b.state_matrices(a0, a0 * b0): b is a0 b0), form Q_L = -(A_L' P + P A_L) and take "
                  "its smallest eigenvalue (np.linalg.eigvalsh). Section 4 says what it cannot be below."),
    Exercise("16.2", "expression", rank_two_lambda_min,
             hint="r p' + p r' has rank two; on the plane of r and p try the vectors r/|r| + p/|p| and "
                  "r/|r| - p/|p|, and write r.p = |r||p| cos(angle); the identity adds 1 to every "
                  "eigenvalue. Use the symbols as the question declares them."),
    Exercise("16.3", "choice", sector_changes_with_tachometer, choices=("yes", "no"),
             hint="the controller tests (D x)' Q_k1 (D x) with D = diag(1.05, 1, 1), i.e. x' (D Q_k1 D) x; "
                  "Q_k1 = K1' B' P + P B K1 is a product of two linear forms, K1 x and B' P x: does D move "
                  "either plane? Compare norm-1 matrices as in section 2."),
    Exercise("16.4", "number", max_share_certified_scale, rel=5e-3,  # three figures
             hint="boxes about the same centre are nested: bisect on rho with the vertex check of "
                  "robust.TABLE1_BOX.scaled(rho) for the max-share P (section 6b), starting from an "
                  "interval where the check passes at one end and fails at the other; three figures."),
    Exercise("16.5", "number", closest_share_at_margin, rel=2e-3,
             hint="the LMI of section 6 with the right-hand side 0.5 * np.eye(3), the objective "
                  "cp.norm(P - P_paper, 'fro') and problem.solve(solver=cp.CLARABEL) (SCS stops "
                  "inaccurate here); then 1 - angle(P B, K1') / pi (section 7)."),
)
