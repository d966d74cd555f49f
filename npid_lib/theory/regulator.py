"""A continuous-time simulator of the ideal NPID law for the theory notebooks (Eqns 5-8, 17, 19, 35).

The plant is x' = A x + B u with u = K(x~) x~ (Eqn 19), x~ = x_d - x (Eqn 20) and
K(x~) = K0 + sum_i s_i(x~) k_i(x~) K_i (Eqn 6). With no reference (x_d = 0) this is the regulator
u = -K(x) x of Eqn (5) and V = x~' P x~ = x' P x. No friction, sampling, noise or saturation:
the realistic servo is :mod:`npid_lib.servo`.

Two ways of integrating the switch (documented because the switch makes the right-hand side
discontinuous):

* **smooth** (``q0`` given): the coefficient is tapered as in Eqn (35),
  k_i = kraw_i(x~) q1+ / (q1+ + q0) with q1+ the part of q1 = x~' Q_ki x~ / ||x~|| on the side the
  rule allows (q1 >= 0 for Eqn 17; -q1 >= 0 for the reversed rule). It vanishes on the sector
  boundary, the right-hand side is continuous, and a single ``solve_ivp`` run is used.
* **switched** (``q0=None``): s_i jumps between 0 and 1 on x~' Q_ki x~ = 0. The mode is frozen
  between crossings, each crossing is located with a ``solve_ivp`` event (terminal, one
  direction at a time) and integration restarts in the new mode. Where both modes push the
  state back onto the boundary the motion slides along it (Filippov [18]): the sliding term's
  coefficient is then the equivalent value in [0, k_i] that keeps x~' Q_ki x~ = 0, and the
  slide ends when that value reaches 0 or k_i. One term may slide at a time; two at once, or
  more than ``max_switches`` crossings, raise ``RuntimeError`` (use the smooth form then).
  On the boundary the high-gain term adds nothing to Vdot, so Theorem 1's bound still holds.

Both use DOP853 with tight tolerances (default rtol 1e-10, atol 1e-12).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Optional

import numpy as np
from scipy.integrate import solve_ivp

from .. import _checks
from .design import NPIDDesign

RULES = ("switch", "reversed", "always", "off")

Reference = Callable[[float], tuple]


@dataclass(frozen=True)
class Simulation:
    """Sampled trajectory of the ideal NPID loop.

    Attributes
    ----------
    t : (N,) ndarray
        Sample times [s].
    x : (N, n) ndarray
        Plant state (for the servo [ydot rad/s, y rad, int y rad s]).
    x_d : (N, n) ndarray
        Desired state (zeros for the regulator).
    error : (N, n) ndarray
        x~ = x_d - x (Eqn 20).
    V : (N,) ndarray
        x~' P x~ (Eqns 9 and 22).
    Vdot : (N,) ndarray
        dV/dt = 2 x~' P x~' evaluated from the right-hand side.
    k : (N, m) ndarray
        Applied high-gain coefficients s_i k_i.
    u : (N,) ndarray
        Control input (V for the servo).
    switches : int
        Number of sector crossings located (switched form only; 0 for the smooth form).
    form : str
        "smooth" or "switched".
    """

    t: np.ndarray
    x: np.ndarray
    x_d: np.ndarray
    error: np.ndarray
    V: np.ndarray
    Vdot: np.ndarray
    k: np.ndarray
    u: np.ndarray
    switches: int
    form: str


def sinusoid_reference(amplitude: float, omega: float) -> Reference:
    """x_d(t), xdot_d(t) for y_d = amplitude sin(omega t) in the states [ydot, y, int y] of Eqn (33).

    Parameters
    ----------
    amplitude : float
        [rad], >= 0.
    omega : float
        [rad/s], > 0. int y_d starts at 0.
    """
    Y = _checks.nonnegative("amplitude", amplitude)
    w = _checks.positive("omega", omega)

    def ref(t: float):
        s, c = np.sin(w * t), np.cos(w * t)
        x_d = np.array([Y * w * c, Y * s, Y * (1.0 - c) / w])
        xdot_d = np.array([-Y * w * w * s, Y * w * c, Y * s])
        return x_d, xdot_d

    return ref


def set_point_reference(y_d: float) -> Reference:
    """x_d = [0, y_d, y_d t] for a constant set point: int y_d grows without bound (footnote 1).

    Parameters
    ----------
    y_d : float
        Set point [rad].
    """
    r = _checks.finite_scalar("y_d", y_d)

    def ref(t: float):
        return np.array([0.0, r, r * t]), np.array([0.0, 0.0, r])

    return ref


def ramp_reference(rate: float) -> Reference:
    """x_d = [v, v t, v t^2 / 2] for the ramp y_d = v t: int y_d grows quadratically (footnote 1).

    In the states [ydot, y, int y] of Eqn (33), xi = xdot_d - A x_d = [a0 v, 0, 0] is constant
    (Eqn 24), so Theorem 2 applies with xi-bar = a0 |v|.

    Parameters
    ----------
    rate : float
        Ramp rate v [rad/s].
    """
    v = _checks.finite_scalar("rate", rate)

    def ref(t: float):
        return np.array([v, v * t, v * t * t / 2.0]), np.array([0.0, v, v * t])

    return ref


def simulate(
    design: NPIDDesign,
    x0,
    t_end: float,
    *,
    m1: float = 5.0,
    q0: Optional[float] = None,
    k_fn: Optional[Callable[[np.ndarray], np.ndarray]] = None,
    rule: str = "switch",
    reference: Optional[Reference] = None,
    n_points: int = 2001,
    rtol: float = 1e-10,
    atol: float = 1e-12,
    max_switches: int = 2000,
) -> Simulation:
    """Integrate the ideal NPID loop from x(0) = x0 over [0, t_end].

    Parameters
    ----------
    design : NPIDDesign
        Supplies A, B, K0, K_i, P and the norm-1 Q_ki.
    x0 : (n,) array_like
        Initial plant state (for tracking: x_d(0) - x~(0)).
    t_end : float
        Final time [s], > 0.
    m1 : float
        Constant raw coefficient of every high-gain term when ``k_fn`` is None, >= 0.
    q0 : float, optional
        Transition width of Eqn (35), > 0: selects the smooth form. None: switched form.
    k_fn : callable, optional
        x~ -> (m,) raw coefficients, each bounded and >= 0 (checked at every call).
    rule : {"switch", "reversed", "always", "off"}
        "switch": high gain i only where x~' Q_ki x~ >= 0 (Eqn 17); "reversed": only where it is
        < 0 (breaks Theorem 1); "always": everywhere (linear high gain); "off": K0 only.
    reference : callable, optional
        t -> (x_d, xdot_d); None for the regulator.
    n_points : int
        Number of uniformly spaced samples returned, >= 2.
    rtol, atol : float
        Integrator tolerances.
    max_switches : int
        Cap on located sector crossings (switched form).
    """
    if not isinstance(design, NPIDDesign):
        raise ValueError(f"design: expected an NPIDDesign, got {type(design).__name__}")
    n, m = design.n, len(design.K_high)
    x0 = _checks.finite_array("x0", x0).ravel()
    if x0.shape != (n,):
        raise ValueError(f"x0: expected {n} initial states, got shape {x0.shape}")
    t_end = _checks.positive("t_end", t_end)
    m1 = _checks.nonnegative("m1", m1)
    if q0 is not None:
        q0 = _checks.positive("q0", q0)
    if rule not in RULES:
        raise ValueError(f"rule: expected one of {RULES}, got {rule!r}")
    if isinstance(n_points, bool) or not isinstance(n_points, (int, np.integer)) or n_points < 2:
        raise ValueError(f"n_points: expected an integer >= 2, got {n_points!r}")
    rtol = _checks.positive("rtol", rtol)
    atol = _checks.positive("atol", atol)
    if isinstance(max_switches, bool) or not isinstance(max_switches, (int, np.integer)) or max_switches < 1:
        raise ValueError(f"max_switches: expected an integer >= 1, got {max_switches!r}")
    if reference is not None and not callable(reference):
        raise ValueError(f"reference: expected a callable t -> (x_d, xdot_d), got {reference!r}")
    if k_fn is not None and not callable(k_fn):
        raise ValueError(f"k_fn: expected a callable x~ -> coefficients, got {k_fn!r}")

    A, B, K0 = design.A, design.B[:, 0], design.K0[0]
    K_hi = np.array([k[0] for k in design.K_high])  # (m, n)
    Qs = np.array(design.Q_k)  # norm-1, (m, n, n)
    P = design.P
    zeros = np.zeros(n)

    def ref(t):
        if reference is None:
            return zeros, zeros
        xd, xdd = reference(t)
        return np.asarray(xd, dtype=float), np.asarray(xdd, dtype=float)

    def raw(e):
        if k_fn is None:
            return np.full(m, m1)
        kr = np.asarray(k_fn(e), dtype=float).reshape(-1)
        if kr.shape != (m,) or not np.all(np.isfinite(kr)) or np.any(kr < 0):
            raise ValueError(f"k_fn: expected {m} finite coefficients >= 0, got {kr}")
        return kr

    def sector(e):
        return np.einsum("i,kij,j->k", e, Qs, e)

    def coeffs_smooth(e):
        if rule == "off":
            return np.zeros(m)
        kr = raw(e)
        if rule == "always":
            return kr
        norm = np.sqrt(e @ e)
        q1 = sector(e) / norm if norm > 0 else np.zeros(m)
        side = np.maximum(q1 if rule == "switch" else -q1, 0.0)
        return kr * side / (side + q0)

    def allowed(side_positive: np.ndarray) -> np.ndarray:
        if rule == "switch":
            return side_positive.astype(float)
        if rule == "reversed":
            return (~side_positive).astype(float)
        return np.full(m, 1.0 if rule == "always" else 0.0)

    def field(t, x, s_coeff):
        xd, xdd = ref(t)
        e = xd - x
        kc = s_coeff(e)
        K = K0 + kc @ K_hi
        u = K @ e
        return A @ x + B * u, e, xdd, kc, u

    t_eval = np.linspace(0.0, t_end, n_points)
    smooth = q0 is not None or rule in ("always", "off")
    switches = 0
    samples: list[tuple[np.ndarray, np.ndarray, object]] = []  # (times, states, coefficient rule)

    if smooth:
        s_coeff = coeffs_smooth
        sol = solve_ivp(lambda t, x: field(t, x, s_coeff)[0], (0.0, t_end), x0, method="DOP853",
                        t_eval=t_eval, rtol=rtol, atol=atol)
        if not sol.success:
            raise RuntimeError(f"solve_ivp failed: {sol.message}")
        samples.append((sol.t, sol.y.T, s_coeff))
    else:
        t0, x = 0.0, x0.copy()
        side = sector(ref(0.0)[0] - x) >= 0  # which side of each x' Q_ki x = 0 the state is on
        sliding: Optional[int] = None  # index of the term sliding on its boundary (Filippov)
        while t0 < t_end:
            s_vals = allowed(side)
            s_coeff = _Mode(s_vals, raw, sliding, lambda t, x: ref(t), A, B, K0, K_hi, Qs)
            events = []
            for i in range(m):
                if i == sliding:
                    continue
                def ev(t, x, i=i):
                    return sector(ref(t)[0] - x)[i]
                ev.terminal = True
                ev.direction = -1.0 if side[i] else 1.0
                events.append(("cross", i, ev))
            if sliding is not None:
                for bound in ("low", "high"):
                    def ev(t, x, bound=bound, s_coeff=s_coeff):
                        e = ref(t)[0] - x
                        c = s_coeff.equivalent(t, x)
                        return c if bound == "low" else raw(e)[sliding] - c
                    ev.terminal = True
                    ev.direction = -1.0
                    events.append((bound, sliding, ev))
            sol = solve_ivp(lambda t, x, s_coeff=s_coeff: field(t, x, s_coeff.at(t, x))[0], (t0, t_end), x,
                            method="DOP853", events=[e[2] for e in events] or None, dense_output=True,
                            rtol=rtol, atol=atol)
            if not sol.success and sol.status != 1:
                raise RuntimeError(f"solve_ivp failed: {sol.message}")
            t1 = sol.t[-1]
            last = sol.status == 0
            mask = (t_eval >= t0) & ((t_eval < t1) | (last & (t_eval <= t1)))
            if np.any(mask):
                samples.append((t_eval[mask], sol.sol(t_eval[mask]).T, s_coeff))
            if last:
                break
            x = sol.y[:, -1]
            fired = [events[j] for j in range(len(events)) if sol.t_events[j].size]
            for kind, i, _ in fired:
                if kind == "cross":
                    if sliding is not None:
                        raise RuntimeError(
                            f"two high-gain terms on their sector boundaries at once at t = {t1:.6g} s, "
                            "which the switched form does not follow; use the smooth form (q0 > 0)"
                        )
                    new = _after_crossing(i, t1, x, not side[i], side, allowed, raw, ref, A, B, K0, K_hi, Qs)
                    if new == "slide":
                        sliding = i
                    else:
                        side[i] = new
                else:  # leaving the sliding motion on the side whose coefficient was reached
                    c_pos = allowed(np.ones(m, bool))[i]
                    reached_high = kind == "high"
                    side[i] = bool(c_pos) == reached_high
                    sliding = None
            switches += 1
            if switches > max_switches:
                raise RuntimeError(
                    f"max_switches: more than {max_switches} sector crossings by t = {t1:.6g} s; "
                    "use the smooth form (q0 > 0)"
                )
            t0 = t1
    ts, xs, xds, es, Vs, Vds, ks, us = [], [], [], [], [], [], [], []
    for times, states, s_coeff in samples:
        for t, x in zip(times, states):
            fn = s_coeff.at(t, x) if isinstance(s_coeff, _Mode) else s_coeff
            xdot, e, xdd, kc, u = field(t, x, fn)
            edot = xdd - xdot
            ts.append(t); xs.append(x); xds.append(e + x); es.append(e)
            Vs.append(e @ P @ e); Vds.append(2.0 * e @ P @ edot); ks.append(kc); us.append(u)
    return Simulation(np.array(ts), np.array(xs), np.array(xds), np.array(es), np.array(Vs),
                      np.array(Vds), np.array(ks), np.array(us), switches,
                      "smooth" if smooth else "switched")


class _Mode:
    """Coefficients s_i k_i of one switched segment; the sliding term uses the Filippov value."""

    def __init__(self, s_vals, raw, sliding, ref, A, B, K0, K_hi, Qs):
        self.s_vals, self.raw, self.sliding, self.ref = s_vals, raw, sliding, ref
        self.A, self.B, self.K0, self.K_hi, self.Qs = A, B, K0, K_hi, Qs

    def equivalent(self, t, x) -> float:
        """The coefficient of the sliding term that keeps d/dt (x~' Q_k x~) = 0 (Filippov)."""
        i = self.sliding
        xd, xdd = self.ref(t, x)
        e = xd - x
        base = self.s_vals * self.raw(e)
        base[i] = 0.0
        a, g = _qdot_parts(i, x, e, xdd, base, self.A, self.B, self.K0, self.K_hi, self.Qs)
        return a / g if g != 0 else np.inf

    def at(self, t, x):
        if self.sliding is None:
            return lambda e: self.s_vals * self.raw(e)
        c_eq = self.equivalent(t, x)

        def coeff(e):
            out = self.s_vals * self.raw(e)
            out[self.sliding] = min(max(c_eq, 0.0), self.raw(e)[self.sliding])
            return out

        return coeff


def _qdot_parts(i, x, e, xdd, coeffs, A, B, K0, K_hi, Qs):
    """d/dt (e' Q_i e) = a - c g for coefficient c of term i (the other terms fixed at coeffs)."""
    K = K0 + coeffs @ K_hi
    edot0 = xdd - (A @ x + B * (K @ e))
    Qe = Qs[i] @ e
    a = 2.0 * Qe @ edot0
    g = 2.0 * (Qe @ B) * (K_hi[i] @ e)
    return float(a), float(g)


def _after_crossing(i, t, x, entering_positive, side, allowed, raw, ref, A, B, K0, K_hi, Qs):
    """New side of boundary i after a crossing, or "slide" when both modes push back onto it."""
    xd, xdd = ref(t)
    e = xd - x
    kr = raw(e)
    pos, neg = side.copy(), side.copy()
    pos[i], neg[i] = True, False
    c_pos = (allowed(pos) * kr)
    c_neg = (allowed(neg) * kr)
    base = c_pos.copy()
    base[i] = 0.0
    a, g = _qdot_parts(i, x, e, xdd, base, A, B, K0, K_hi, Qs)
    f_pos, f_neg = a - c_pos[i] * g, a - c_neg[i] * g
    if f_neg > 0 and f_pos < 0:
        return "slide"
    if f_pos > 0 and f_neg >= 0:
        return True
    if f_neg < 0 and f_pos <= 0:
        return False
    return bool(entering_positive)


def max_relative_increase(V: np.ndarray) -> float:
    """Largest step increase of V between samples, relative to max |V| (0 if never increasing)."""
    V = _checks.finite_array("V", V).ravel()
    if V.size < 2:
        raise ValueError(f"V: expected at least 2 samples, got {V.size}")
    scale = max(np.abs(V).max(), np.finfo(float).tiny)
    return float(max(np.diff(V).max(), 0.0) / scale)
