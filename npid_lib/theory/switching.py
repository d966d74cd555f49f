"""The switched form of the ideal NPID loop: event-located sector crossings and Filippov sliding (Eqn 17).

With ``q0=None`` the switch s_i of Eqn (17) jumps between 0 and 1 on x~' Q_ki x~ = 0, so the
right-hand side of :class:`~npid_lib.theory.ideal_loop.IdealLoop` is discontinuous there. It is
integrated in segments:

1. **Mode.** Between crossings every s_i is frozen (:class:`Mode`); the segment is one
   ``solve_ivp`` run (DOP853, dense output).
2. **Crossings.** Each boundary not being slid on is watched by a terminal :class:`CrossingEvent`
   in the direction that leaves the present side.
3. **Outcome.** At a crossing, :func:`crossing_outcome` compares the rate of x~' Q_ki x~ under
   both modes: if both push the state back onto the boundary the motion slides along it
   (Filippov [18]), otherwise the state moves to the side the field points to.
4. **Sliding.** While term i slides its coefficient is the equivalent value in [0, k_i] that
   keeps x~' Q_ki x~ = 0 (:meth:`Mode.equivalent`); two terminal :class:`SlideExitEvent` s end
   the slide when that value reaches 0 or k_i, on the side whose coefficient was reached.

One term may slide at a time; a second boundary reached while sliding, or more than
``max_switches`` crossings, raise ``RuntimeError`` (use the smooth form, q0 > 0). On the
boundary the high-gain term adds nothing to Vdot, so Theorem 1's bound still holds.

This module is numerical only; it draws nothing.
"""
from __future__ import annotations

from typing import Optional

import numpy as np

from .ideal_loop import IdealLoop
from .segments import integrate_segment


def _boundary_rate(loop: IdealLoop, i: int, x, e, xdd, coeffs) -> tuple[float, float]:
    """d/dt (e' Q_i e) = a - c g for coefficient c of term i (the other terms fixed at coeffs)."""
    K = loop.K0 + coeffs @ loop.K_hi
    edot0 = xdd - (loop.A @ x + loop.B * (K @ e))
    Qe = loop.Qs[i] @ e
    a = 2.0 * Qe @ edot0
    g = 2.0 * (Qe @ loop.B) * (loop.K_hi[i] @ e)
    return float(a), float(g)


class Mode:
    """Coefficients s_i k_i of one switched segment; the sliding term uses the Filippov value.

    Parameters
    ----------
    loop : IdealLoop
    s_vals : (m,) ndarray
        Frozen switches s_i in {0, 1}.
    sliding : int or None
        Index of the term sliding on its boundary, if any.
    """

    def __init__(self, loop: IdealLoop, s_vals: np.ndarray, sliding: Optional[int]) -> None:
        self.loop, self.s_vals, self.sliding = loop, s_vals, sliding

    def frozen(self, e: np.ndarray) -> np.ndarray:
        """s_i k_i(x~) with every switch frozen."""
        return self.s_vals * self.loop.raw(e)

    def equivalent(self, t: float, x: np.ndarray) -> float:
        """The coefficient of the sliding term that keeps d/dt (x~' Q_k x~) = 0 (Filippov)."""
        i = self.sliding
        xd, xdd = self.loop.ref(t)
        e = xd - x
        base = self.s_vals * self.loop.raw(e)
        base[i] = 0.0
        a, g = _boundary_rate(self.loop, i, x, e, xdd, base)
        return a / g if g != 0 else np.inf

    def at(self, t: float, x: np.ndarray):
        """The coefficient function x~ -> c at (t, x): the sliding term clipped to [0, k_i]."""
        if self.sliding is None:
            return self.frozen
        c_eq = self.equivalent(t, x)

        def coeff(e):
            out = self.s_vals * self.loop.raw(e)
            out[self.sliding] = min(max(c_eq, 0.0), self.loop.raw(e)[self.sliding])
            return out

        return coeff


class CrossingEvent:
    """x~' Q_ki x~ along the trajectory; terminal, in the direction that leaves the present side."""

    terminal = True
    kind = "cross"

    def __init__(self, loop: IdealLoop, index: int, positive_side: bool) -> None:
        self.loop, self.index = loop, index
        self.direction = -1.0 if positive_side else 1.0

    def __call__(self, t: float, x: np.ndarray) -> float:
        return self.loop.sector(self.loop.ref(t)[0] - x)[self.index]


class SlideExitEvent:
    """The end of a slide: the Filippov coefficient falls to 0 (``"low"``) or rises to k_i (``"high"``)."""

    terminal = True
    direction = -1.0

    def __init__(self, mode: Mode, kind: str) -> None:
        self.mode, self.kind, self.index = mode, kind, mode.sliding

    def __call__(self, t: float, x: np.ndarray) -> float:
        loop = self.mode.loop
        e = loop.ref(t)[0] - x
        c = self.mode.equivalent(t, x)
        return c if self.kind == "low" else loop.raw(e)[self.index] - c


def crossing_outcome(loop: IdealLoop, i: int, t: float, x: np.ndarray, entering_positive: bool, side: np.ndarray):
    """New side of boundary i after a crossing (True: x~' Q_ki x~ >= 0), or "slide" when both modes push back onto it."""
    xd, xdd = loop.ref(t)
    e = xd - x
    kr = loop.raw(e)
    pos, neg = side.copy(), side.copy()
    pos[i], neg[i] = True, False
    c_pos = (loop.allowed(pos) * kr)
    c_neg = (loop.allowed(neg) * kr)
    base = c_pos.copy()
    base[i] = 0.0
    a, g = _boundary_rate(loop, i, x, e, xdd, base)
    f_pos, f_neg = a - c_pos[i] * g, a - c_neg[i] * g
    if f_neg > 0 and f_pos < 0:
        return "slide"
    if f_pos > 0 and f_neg >= 0:
        return True
    if f_neg < 0 and f_pos <= 0:
        return False
    return bool(entering_positive)


def _segment_events(loop: IdealLoop, mode: Mode, side: np.ndarray) -> list:
    """The crossings watched in this segment, then (when a term slides) the two ends of the slide."""
    events: list = [CrossingEvent(loop, i, side[i]) for i in range(loop.m) if i != mode.sliding]
    if mode.sliding is not None:
        events += [SlideExitEvent(mode, "low"), SlideExitEvent(mode, "high")]
    return events


def _after_events(loop: IdealLoop, fired: list, t1: float, x: np.ndarray, side: np.ndarray,
                  sliding: Optional[int]) -> Optional[int]:
    """Update ``side`` in place for the events that ended a segment; return the new sliding term."""
    for ev in fired:
        i = ev.index
        if ev.kind == "cross":
            if sliding is not None:
                raise RuntimeError(
                    f"two high-gain terms on their sector boundaries at once at t = {t1:.6g} s, "
                    "which the switched form does not follow; use the smooth form (q0 > 0)"
                )
            new = crossing_outcome(loop, i, t1, x, not side[i], side)
            if new == "slide":
                sliding = i
            else:
                side[i] = new
        else:  # leaving the sliding motion on the side whose coefficient was reached
            c_pos = loop.allowed(np.ones(loop.m, bool))[i]
            reached_high = ev.kind == "high"
            side[i] = bool(c_pos) == reached_high
            sliding = None
    return sliding


def integrate_switched(loop: IdealLoop, x0: np.ndarray, t_end: float, t_eval: np.ndarray,
                       rtol: float, atol: float, max_switches: int) -> tuple[list, int]:
    """Integrate the switched loop from x(0) = x0 over [0, t_end], one ``solve_ivp`` run per mode.

    Returns
    -------
    samples : list of (times, states, Mode)
        The points of ``t_eval`` in each segment, the states there (dense output) and the mode.
    switches : int
        Number of segment ends located (crossings and slide exits).
    """
    t0, x = 0.0, x0.copy()
    side = loop.sector(loop.ref(0.0)[0] - x) >= 0  # which side of each x' Q_ki x = 0 the state is on
    sliding: Optional[int] = None  # index of the term sliding on its boundary (Filippov)
    switches = 0
    samples: list = []
    while t0 < t_end:
        mode = Mode(loop, loop.allowed(side), sliding)
        events = _segment_events(loop, mode, side)
        sol, mask, last = integrate_segment(lambda t, x, mode=mode: loop.field(t, x, mode.at(t, x))[0], t0, t_end,
                                            x, events or None, t_eval, rtol, atol)
        t1 = sol.t[-1]
        if np.any(mask):
            samples.append((t_eval[mask], sol.sol(t_eval[mask]).T, mode))
        if last:
            break
        x = sol.y[:, -1]
        fired = [ev for ev, times in zip(events, sol.t_events or []) if times.size]
        sliding = _after_events(loop, fired, t1, x, side, sliding)
        switches += 1
        if switches > max_switches:
            raise RuntimeError(
                f"max_switches: more than {max_switches} sector crossings by t = {t1:.6g} s; "
                "use the smooth form (q0 > 0)"
            )
        t0 = t1
    return samples, switches
