"""Exercises of notebook 04 (Theorem 2, Section 3): answers from symbolic.servo, symbolic.theorems,
theory.design and theory.regulator.

Errors are x~ = x_d - x in the servo's states [rad/s, rad, rad s] (Eqn 33); a norm ||x~|| mixes
those units ("state units").
"""
from __future__ import annotations

import numpy as np

from ..paper import srv02b
from ..symbolic import servo as symbolic_servo
from ..symbolic import theorems as symbolic_theorems
from ..theory import regulator
from ..theory.design import paper_design
from ..theory.references import Sinusoid
from .feedback import Exercise

#: Exercises 04.1-04.2: the reference y_d = Y sin(omega t): Y [rad], omega [rad/s].
Y_EX, OMEGA_EX = 0.1, 10.0
#: Exercise 04.4: Q_L = 10 I instead of I.
Q_L_SCALE = 10.0
#: Exercise 04.5: section 5's reference (Y [rad], omega [rad/s]), the run from the reference
#: (duration [s], samples) and the high-gain coefficient under the reversed rule.
Y_RUN, OMEGA_RUN, T_RUN, N_RUN = 0.2, 1.0, 6.0, 1201
M1_REVERSED = 20.0

def xi_bar() -> float:
    """Exercise 04.1: max_t ||xi(t)|| for y_d = 0.1 sin(10 t) [rad/s^2]."""
    return symbolic_servo.sinusoid_xi_bar(Y_EX, OMEGA_EX, srv02b.A0)


def x_bar() -> float:
    """Exercise 04.2: the Eqn (27) radius for that xi-bar, paper design [state units]."""
    return paper_design().bibo_bound(xi_bar())


def scalar_vdot():
    """Exercise 04.3: Vdot of V = p x~^2 for x' = a x + b u, u = k x~, in a, b, k, p, x~, xi.

    From the library's explicit 1-state Theorem 2 (in x, x_d, xdot_d) with x = x_d - x~ and
    xdot_d = xi + a x_d substituted (Eqns 20, 24); x_d then drops out. Symbols real.
    """
    import sympy as sp

    a, b, k, p, xt, xi = sp.symbols("a b k p xtilde xi", real=True)
    T = symbolic_theorems.theorem2_explicit(1)
    x_d = T.x_d[0]
    subs = {T.A[0, 0]: a, T.B[0, 0]: b, T.K[0, 0]: k, T.P[0, 0]: p,
            T.x[0]: x_d - xt, T.xdot_d[0]: xi + a * x_d}
    vdot = sp.expand(T.Vdot[0, 0].subs(subs, simultaneous=True))
    if x_d in vdot.free_symbols:  # pragma: no cover - the derivation itself is tested
        raise AssertionError("x_d did not cancel from Vdot")
    return vdot


def x_bar_with_larger_q_l() -> str:
    """Exercise 04.4: "grows", "shrinks" or "unchanged": x-bar of Eqn (27) with Q_L = 10 I."""
    base = paper_design().bibo_bound(xi_bar())
    scaled = paper_design(Q_L=Q_L_SCALE * np.eye(3)).bibo_bound(xi_bar())
    if np.isclose(scaled, base, rtol=1e-9):
        return "unchanged"
    return "grows" if scaled > base else "shrinks"


def reversed_rule_tracking() -> str:
    """Exercise 04.5: "stays" or "leaves": ||x~|| under the reversed rule, m1 = 20, vs x-bar."""
    design = paper_design()
    ref = Sinusoid(Y_RUN, OMEGA_RUN)
    radius = design.bibo_bound(symbolic_servo.sinusoid_xi_bar(Y_RUN, OMEGA_RUN, srv02b.A0))
    sim = regulator.simulate(design, ref(0.0), T_RUN, m1=M1_REVERSED, rule="reversed",
                             reference=ref, n_points=N_RUN)
    return "stays" if np.linalg.norm(sim.error, axis=1).max() <= radius else "leaves"


EXERCISES = (
    Exercise("04.1", "number", xi_bar, rel=1e-4,
             hint="xi = xdot_d - A x_d has only a velocity entry (section 4); substitute Y, omega "
                  "and a0 = srv02b.A0 into xi_bar_s, or take the largest |xi| of "
                  "Sinusoid(Y, omega).xi(t, A) on a fine grid of t (accepted within 0.01 %)."),
    Exercise("04.2", "number", x_bar, rel=1e-4,
             hint="Eqn (27) as derived in section 3: 2 lambda_max(P) xi-bar / lambda_min(Q_L), "
                  "with the paper design's P (np.linalg.eigvalsh) and your xi-bar of 04.1."),
    Exercise("04.3", "expression", scalar_vdot,
             hint="follow section 1 with one state: x~dot = xdot_d - xdot with x = x_d - x~, then "
                  "replace xdot_d by xi + a x_d (Eqn 24); V = p x~^2 gives Vdot by the chain rule. "
                  "Declare the symbols exactly as in the question (real=True)."),
    Exercise("04.4", "choice", x_bar_with_larger_q_l, choices=("grows", "shrinks", "unchanged"),
             hint="the Lyapunov equation (13) is linear in Q_L: what does 10 Q_L do to P, and to "
                  "the ratio lambda_max(P) / lambda_min(Q_L)?"),
    Exercise("04.5", "choice", reversed_rule_tracking, choices=("stays", "leaves"),
             hint="Theorem 2 needs the switch rule; notebook 03 section 6 shows what the reversed "
                  "rule does at m1 = 20. Simulate with rule=\"reversed\" from ref(0.0) and compare "
                  "the largest ||x~|| with x-bar."),
)
