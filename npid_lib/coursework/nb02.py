"""Exercises of notebook 02 (the phase rule of Eqn 3, Section 1): answers from theory.phase_rule.

The mass-spring of the notebook: m = 1 kg, soft spring k0 = 1 N/m; each exercise changes the
added stiffness k1 [N/m] or the damping c [N s/m] and is measured with the simulator.
"""
from __future__ import annotations

from ..theory import phase_rule
from .feedback import Exercise

#: The notebook's mass [kg] and soft spring [N/m].
M, K0 = 1.0, 1.0
#: The notebook's added stiffness [N/m] (sections 2 to 5).
K1 = 1.0
#: Exercise 02.1: k1 ten times larger [N/m], undamped.
K1_TEN = 10.0
#: Exercise 02.2: added stiffness [N/m] and damping [N s/m] of the damped prediction.
K1_DAMPED, C_DAMPED = 3.0, 0.1
#: Exercise 02.4: damping [N s/m] under the reversed rule, k1 = K1 (section 2 has 0.05).
C_REVERSED = 0.3
#: Length of the runs whose half cycles are measured [s], from e(0) = 0, edot(0) = 1 m/s.
T_RUN = 30.0


def measured_ratio(c: float, k1: float, reversed_rule: bool = False) -> float:
    """Geometric-mean energy ratio per half cycle of a simulated run (as section 4 measures it).

    Parameters
    ----------
    c : float
        Damping [N s/m].
    k1 : float
        Added stiffness [N/m].
    reversed_rule : bool
        Soft spring out, stiff spring back.
    """
    sim = phase_rule.simulate_phase_rule(M, c, K0, k1, 0.0, 1.0, T_RUN, reversed_rule=reversed_rule)
    E = sim.crossing_energies
    return float((E[-1] / E[0]) ** (1 / (E.size - 1)))


def undamped_ratio_stiff() -> float:
    """Exercise 02.1: energy kept per half cycle, undamped, k1 = 10 N/m: k0/(k0 + k1)."""
    return phase_rule.half_cycle_ratio(K0, K1_TEN)


def damped_ratio() -> float:
    """Exercise 02.2: the simulated energy ratio per half cycle with k1 = 3 N/m, c = 0.1 N s/m."""
    return measured_ratio(C_DAMPED, K1_DAMPED)


def reversed_balance_damping():
    """Exercise 02.3: the damping c* at which the reversed rule neither gains nor loses energy.

    Model of the exercise: per half cycle the reversed rule multiplies the energy by (k0 + k1)/k0
    (section 3, derived here the same way) and the damper by exp(-c t_h / m), with t_h a quarter
    of the undamped period on each spring. c* makes the product 1; an expression in the
    positive symbols k_0, k_1 and m.
    """
    import sympy as sp

    k0, k1 = sp.symbols("k_0 k_1", positive=True)
    m, E0, X = sp.symbols("m E_0 X", positive=True)
    X_turn = sp.solve(sp.Eq(k0 * X**2 / 2, E0), X)[0]  # soft spring out to the turning point
    gain = sp.simplify((k0 + k1) * X_turn**2 / 2 / E0)  # stiff spring back: (k0 + k1)/k0
    t_h = sp.pi / 2 * (sp.sqrt(m / k0) + sp.sqrt(m / (k0 + k1)))
    # gain exp(-c t_h/m) = 1 is linear in c after the logarithm: c* = m log(gain) / t_h
    return m * sp.log(gain) / t_h


def reversed_rule_with_damping() -> str:
    """Exercise 02.4: "grows" or "decays", the reversed rule with c = 0.3 N s/m, k1 = 1 N/m."""
    return "grows" if measured_ratio(C_REVERSED, K1, reversed_rule=True) > 1 else "decays"


EXERCISES = (
    Exercise("02.1", "number", undamped_ratio_stiff, rel=1e-6,
             hint="substitute the gains into the derived ratio of section 3 (ratio.subs({K0_: ..., "
                  "K1_: ...})); a larger k1 keeps less energy, not more."),
    Exercise("02.2", "number", damped_ratio, rel=1e-2,
             hint="multiply two factors: k0/(k0 + k1) from section 3, and exp(-c t_h/m) from "
                  "section 4 with t_h = a quarter period on each spring, "
                  "pi/2 (sqrt(m/k0) + sqrt(m/(k0 + k1))); the check accepts 1 % from what the "
                  "simulator measures."),
    Exercise("02.3", "expression", reversed_balance_damping,
             hint="set ((k0 + k1)/k0) exp(-c t_h/m) = 1 and solve for c (sp.solve), with t_h as in "
                  "02.2; use the symbols K0_, K1_ of section 3 and m_, c_ declared positive."),
    Exercise("02.4", "choice", reversed_rule_with_damping, choices=("grows", "decays"),
             hint="put m = k0 = k1 = 1 into your c* of 02.3 and compare it with c = 0.3; then "
                  "simulate with reversed_rule=True and compare crossing_energies[-1] with [0]."),
)
