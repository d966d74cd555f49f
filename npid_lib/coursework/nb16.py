"""Exercises of notebook 16 (robust NPID over Table 1's uncertainty): answers computed by the theory layer."""
from __future__ import annotations

import numpy as np
import sympy as sp

from ..paper import srv02b
from ..theory import robust
from ..theory.design import paper_design
from .feedback import Exercise

#: Exercise 16.1: the vertex asked for, (a0 low, b0 low) [1/s, rad/(V s)].
VERTEX_16_1 = (srv02b.TABLE1.a0.value - srv02b.TABLE1.a0.uncertainty,
               srv02b.TABLE1.b0.value - srv02b.TABLE1.b0.uncertainty)
#: Exercise 16.3: the change of the input gain b asked about (all plants 10 % stronger).
GAIN_FACTOR_16_3 = 1.1
#: Exercise 16.5: the box asked for, Table 1's ranges times this factor.
BOX_SCALE_16_5 = 2.0


def vertex_margin() -> float:
    """lambda_min(Q_L) at :data:`VERTEX_16_1` with the paper's P."""
    return float(robust.lyapunov_margin(paper_design().P, *VERTEX_16_1))


def rank_two_lambda_min():
    """lambda_min of I + r p' + p r' (r, p in R^3, not parallel) in rp = r.p, r_norm = |r|, p_norm = |p|."""
    rp = sp.Symbol("rp", real=True)
    r_norm, p_norm = sp.symbols("r_norm p_norm", positive=True)
    return 1 + rp - r_norm * p_norm


def sector_changes_with_gain() -> str:
    """"yes" if a factor :data:`GAIN_FACTOR_16_3` on b moves the norm-1 Q_k1 of the paper's P, else "no"."""
    d = paper_design()
    _, B, _ = srv02b.state_matrices(b=GAIN_FACTOR_16_3 * srv02b.B_PRINTED)
    K1 = srv02b.K1.reshape(1, -1)
    Q = K1.T @ B.T @ d.P + d.P @ B @ K1
    return "no" if np.allclose(Q / np.linalg.norm(Q, 2), d.Q_k[0], rtol=0, atol=1e-12) else "yes"


def paper_certified_scale() -> float:
    """Largest rho for which the paper's P certifies Table 1's box scaled by rho."""
    return robust.certified_scale(paper_design().P)


def wide_box_high_gain_fraction() -> float:
    """High-gain share of the robust design (default LMI) for Table 1's box times :data:`BOX_SCALE_16_5`."""
    lmi = robust.robust_lmi(robust.TABLE1_BOX.scaled(BOX_SCALE_16_5))
    return robust.design_cost(lmi.design, lmi.box).high_gain_fraction


EXERCISES = (
    Exercise("16.1", "number", vertex_margin, rel=1e-6,
             hint="build A_L = A - B K0 at that plant (srv02b.state_matrices(a0, a0 * b0); b is a0 b0), form "
                  "Q_L = -(A_L' P + P A_L) with the paper's P (paper_design().P) and take the smallest "
                  "eigenvalue (np.linalg.eigvalsh); a negative number means the proof fails there."),
    Exercise("16.2", "expression", rank_two_lambda_min,
             hint="r p' + p r' has rank two; on the plane of r and p try the vectors r/|r| + p/|p| and "
                  "r/|r| - p/|p|, and write r.p = |r||p| cos(angle); the identity adds 1 to every "
                  "eigenvalue. Use the symbols as the question declares them."),
    Exercise("16.3", "choice", sector_changes_with_gain, choices=("yes", "no"),
             hint="B = b e_1, so Q_k1 = K1' B' P + P B K1 is b times a matrix that does not depend on b; "
                  "compare the norm-1 matrices (section 2)."),
    Exercise("16.4", "number", paper_certified_scale, rel=5e-3,  # three figures: 0.106
             hint="boxes about the same centre are nested: bisect on rho with the vertex check of "
                  "robust.TABLE1_BOX.scaled(rho) (section 3), between 0 and 1; three figures are enough."),
    Exercise("16.5", "number", wide_box_high_gain_fraction, rel=2e-3,
             hint="solve the LMI of section 6 on robust.TABLE1_BOX.scaled(2.0) (Q_L(v) >= I at each vertex, "
                  "closest to the paper's P), then 1 - angle(P B, K1') / pi (section 7)."),
)
