"""The simple phase-based rule of Eqn (3) on a mass-spring-damper, with energy per half cycle (Section 1).

    m e'' + c e' + k_p(t) e = 0,   k_p = k0        when sgn(e) != sgn(e')  (moving toward the goal)
                                   k_p = k0 + k1   when sgn(e) == sgn(e')  (moving away),

i.e. a stiff spring while moving away and a soft one while moving toward. The reversed rule
swaps the two. The right-hand side jumps on e = 0 and e' = 0, so each quarter cycle is integrated
with the stiffness frozen and the next crossing located by a ``solve_ivp`` event.

The energy E = m e'^2/2 + k_p e^2/2 is continuous where the switch happens at e = 0 and jumps by
-k1 e^2/2 (normal rule) or +k1 e^2/2 (reversed) at the turning points e' = 0. At the zero
crossings E = m e'^2/2 whatever the spring, so the energies there, one per half cycle, measure
what each half cycle removed or added. Undamped (c = 0) the ratio per half cycle is exactly
k0/(k0 + k1) (normal) or (k0 + k1)/k0 (reversed).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _checks
from .segments import integrate_segment


@dataclass(frozen=True)
class PhaseRuleSimulation:
    """Sampled response of the Eqn (3) mass-spring loop.

    Attributes
    ----------
    t : (N,) ndarray
        Times [s].
    e, edot : (N,) ndarray
        Position error [m] and its rate [m/s].
    k_p : (N,) ndarray
        Stiffness in force at each sample [N/m].
    energy : (N,) ndarray
        m edot^2/2 + k_p e^2/2 [J].
    crossing_times : (M,) ndarray
        Times of e = 0 [s] (the first entry is t = 0 when the run starts at e = 0).
    crossing_energies : (M,) ndarray
        m edot^2/2 at those times [J]: one value per half cycle.
    """

    t: np.ndarray
    e: np.ndarray
    edot: np.ndarray
    k_p: np.ndarray
    energy: np.ndarray
    crossing_times: np.ndarray
    crossing_energies: np.ndarray


def half_cycle_ratio(k0: float, k1: float, reversed_rule: bool = False) -> float:
    """Undamped energy ratio per half cycle: k0/(k0 + k1), or its inverse for the reversed rule."""
    k0 = _checks.positive("k0", k0)
    k1 = _checks.nonnegative("k1", k1)
    r = k0 / (k0 + k1)
    return 1.0 / r if reversed_rule else r


def simulate_phase_rule(
    m: float,
    c: float,
    k0: float,
    k1: float,
    e0: float,
    edot0: float,
    t_end: float,
    *,
    reversed_rule: bool = False,
    n_points: int = 4001,
    rtol: float = 1e-10,
    atol: float = 1e-12,
) -> PhaseRuleSimulation:
    """Simulate m e'' + c e' + k_p(t) e = 0 with the phase rule of Eqn (3).

    Parameters
    ----------
    m : float
        Mass [kg], > 0.
    c : float
        Damping [N s/m], >= 0.
    k0 : float
        Low (soft) stiffness [N/m], > 0.
    k1 : float
        Added stiffness while moving away [N/m], >= 0.
    e0, edot0 : float
        Initial error [m] and rate [m/s], not both zero.
    t_end : float
        Duration [s], > 0.
    reversed_rule : bool
        Stiff while moving toward and soft while moving away (pumps energy in).
    n_points : int
        Uniform samples returned, >= 2.
    rtol, atol : float
        Integrator tolerances.
    """
    m = _checks.positive("m", m)
    c = _checks.nonnegative("c", c)
    k0 = _checks.positive("k0", k0)
    k1 = _checks.nonnegative("k1", k1)
    e0 = _checks.finite_scalar("e0", e0)
    edot0 = _checks.finite_scalar("edot0", edot0)
    if e0 == 0 and edot0 == 0:
        raise ValueError("e0, edot0: expected a nonzero initial condition, got the rest state 0, 0")
    t_end = _checks.positive("t_end", t_end)
    n_points = _checks.integer("n_points", n_points, minimum=2)

    def stiffness(away: bool) -> float:
        stiff = away != reversed_rule
        return k0 + k1 if stiff else k0

    def moving_away(e: float, v: float) -> bool:
        if e == 0:
            return True  # leaving the goal
        if v == 0:
            return False  # at a turning point, the spring pulls back toward the goal
        return np.sign(e) == np.sign(v)

    t_eval = np.linspace(0.0, t_end, n_points)
    t0, y = 0.0, np.array([e0, edot0])
    crossings_t, crossings_E = ([0.0], [0.5 * m * edot0**2]) if e0 == 0 else ([], [])
    ts, es, vs, ks = [], [], [], []
    while t0 < t_end:
        away = moving_away(y[0], y[1])
        kp = stiffness(away)

        def rhs(t, z, kp=kp):
            return [z[1], -(c * z[1] + kp * z[0]) / m]

        def ev_e(t, z):
            return z[0]

        def ev_v(t, z):
            return z[1]

        ev_e.terminal = ev_v.terminal = True
        ev_e.direction = -np.sign(y[0]) if y[0] != 0 else -np.sign(y[1])
        ev_v.direction = -np.sign(y[1]) if y[1] != 0 else np.sign(y[0])
        sol, mask, last = integrate_segment(rhs, t0, t_end, y, [ev_e, ev_v], t_eval, rtol, atol)
        t1 = sol.t[-1]
        if np.any(mask):
            z = sol.sol(t_eval[mask])
            ts.append(t_eval[mask]); es.append(z[0]); vs.append(z[1]); ks.append(np.full(mask.sum(), kp))
        if last:
            break
        y = sol.y[:, -1].copy()
        if sol.t_events[0].size:
            y[0] = 0.0
            crossings_t.append(t1)
            crossings_E.append(0.5 * m * y[1] ** 2)
        if sol.t_events[1].size:
            y[1] = 0.0
        t0 = t1
    t = np.concatenate(ts); e = np.concatenate(es); v = np.concatenate(vs); k = np.concatenate(ks)
    energy = 0.5 * m * v**2 + 0.5 * k * e**2
    return PhaseRuleSimulation(t, e, v, k, energy, np.array(crossings_t), np.array(crossings_E))
