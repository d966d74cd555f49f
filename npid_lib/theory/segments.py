"""One segment of a piecewise-smooth simulation: a ``solve_ivp`` run that stops at its first event.

The switched simulators of this layer (the phase rule of Eqn 3, :mod:`npid_lib.theory.phase_rule`,
and the switched NPID loop of Eqn 17, :mod:`npid_lib.theory.switching`) integrate between
switching instants with the right-hand side frozen, and stop each segment at the first terminal
event. :func:`integrate_segment` is that step, and says which of the output instants the segment
covers.

This module is numerical only; it draws nothing.
"""
from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp


def integrate_segment(rhs, t0: float, t_end: float, y0, events, t_eval: np.ndarray, rtol: float, atol: float):
    """Integrate ``rhs`` from ``t0`` until the first terminal event or ``t_end`` (DOP853, dense output).

    Parameters
    ----------
    rhs : callable
        ``rhs(t, y)`` of the frozen segment.
    t0, t_end : float
        Start and end of the time span [s].
    y0 : array_like
        State at ``t0``.
    events : list of callable or None
        Terminal events of ``solve_ivp``.
    t_eval : (M,) ndarray
        The simulation's output instants [s].
    rtol, atol : float
        Tolerances of ``solve_ivp``.

    Returns
    -------
    sol : scipy OdeResult
        The segment (``sol.sol`` its dense output; ``sol.t[-1]`` where it ended).
    mask : (M,) bool ndarray
        The output instants inside the segment (the end included only for the last segment).
    last : bool
        True when the segment reached ``t_end`` without an event.

    Raises
    ------
    RuntimeError
        When ``solve_ivp`` fails.
    """
    sol = solve_ivp(rhs, (t0, t_end), y0, method="DOP853", events=events, dense_output=True, rtol=rtol, atol=atol)
    if not sol.success and sol.status != 1:
        raise RuntimeError(f"solve_ivp failed: {sol.message}")
    t1 = sol.t[-1]
    last = sol.status == 0
    mask = (t_eval >= t0) & ((t_eval < t1) | (last & (t_eval <= t1)))
    return sol, mask, last
