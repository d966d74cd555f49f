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
  direction at a time) and integration restarts in the new mode (:mod:`npid_lib.theory.switching`). Where both modes push the
  state back onto the boundary the motion slides along it (Filippov [18]): the sliding term's
  coefficient is then the equivalent value in [0, k_i] that keeps x~' Q_ki x~ = 0, and the
  slide ends when that value reaches 0 or k_i. One term may slide at a time; two at once, or
  more than ``max_switches`` crossings, raise ``RuntimeError`` (use the smooth form then).
  On the boundary the high-gain term adds nothing to Vdot, so Theorem 1's bound still holds.

Both use DOP853 with tight tolerances (default rtol 1e-10, atol 1e-12). The right-hand side and
the switch rules are :class:`npid_lib.theory.ideal_loop.IdealLoop`; a reference trajectory is a
:class:`npid_lib.theory.references.Reference` (``Sinusoid``, ``Step`` for a set point, ``Ramp``,
``ArrayReference``), read through ``desired(t)`` = (x_d, xdot_d).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Optional

import numpy as np
from scipy.integrate import solve_ivp

from .. import _checks
from .design import NPIDDesign
from .ideal_loop import RULES, IdealLoop
from .references import Reference
from .switching import integrate_switched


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
        Initial plant state (for tracking: x_d(0) - x~(0), e.g. ``reference(0.0) - e0``).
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
    reference : Reference, optional
        Desired trajectory (``Sinusoid``, ``Step``, ``Ramp``, ``ArrayReference`` of
        :mod:`npid_lib.theory.references`) whose ``desired(t)`` gives n states; None for the regulator.
    n_points : int
        Number of uniformly spaced samples returned, >= 2.
    rtol, atol : float
        Integrator tolerances.
    max_switches : int
        Cap on located sector crossings (switched form).
    """
    if not isinstance(design, NPIDDesign):
        raise ValueError(f"design: expected an NPIDDesign, got {type(design).__name__}")
    n = design.n
    x0 = _checks.finite_array("x0", x0).ravel()
    if x0.shape != (n,):
        raise ValueError(f"x0: expected {n} initial states, got shape {x0.shape}")
    t_end = _checks.positive("t_end", t_end)
    m1 = _checks.nonnegative("m1", m1)
    if q0 is not None:
        q0 = _checks.positive("q0", q0)
    if rule not in RULES:
        raise ValueError(f"rule: expected one of {RULES}, got {rule!r}")
    n_points = _checks.integer("n_points", n_points, minimum=2)
    rtol = _checks.positive("rtol", rtol)
    atol = _checks.positive("atol", atol)
    max_switches = _checks.integer("max_switches", max_switches, minimum=1)
    if reference is not None:
        if not isinstance(reference, Reference):
            raise ValueError(
                f"reference: expected a Reference (Sinusoid, Step, Ramp, ArrayReference), got {reference!r}"
            )
        shape = np.shape(reference.desired(0.0)[0])
        if shape != (n,):
            raise ValueError(f"reference: expected desired states of shape ({n},) for this design, got {shape}")
    if k_fn is not None and not callable(k_fn):
        raise ValueError(f"k_fn: expected a callable x~ -> coefficients, got {k_fn!r}")

    loop = IdealLoop(design, m1, q0, k_fn, rule, reference)
    t_eval = np.linspace(0.0, t_end, n_points)
    if q0 is not None or rule in ("always", "off"):
        samples, switches, form = _integrate_smooth(loop, x0, t_end, t_eval, rtol, atol), 0, "smooth"
    else:
        samples, switches = integrate_switched(loop, x0, t_end, t_eval, rtol, atol, max_switches)
        form = "switched"
    return _assemble(loop, samples, switches, form)


class _SmoothMode:
    """The coefficient function of the smooth form: Eqn (35)'s taper, the same at every (t, x)."""

    def __init__(self, loop: IdealLoop) -> None:
        self.loop = loop

    def at(self, t: float, x: np.ndarray):
        return self.loop.smooth_coefficients


def _integrate_smooth(loop: IdealLoop, x0: np.ndarray, t_end: float, t_eval: np.ndarray,
                      rtol: float, atol: float) -> list:
    """One ``solve_ivp`` run of the continuous right-hand side; samples as in ``integrate_switched``."""
    sol = solve_ivp(lambda t, x: loop.field(t, x, loop.smooth_coefficients)[0], (0.0, t_end), x0, method="DOP853",
                    t_eval=t_eval, rtol=rtol, atol=atol)
    if not sol.success:
        raise RuntimeError(f"solve_ivp failed: {sol.message}")
    return [(sol.t, sol.y.T, _SmoothMode(loop))]


def _assemble(loop: IdealLoop, samples: list, switches: int, form: str) -> Simulation:
    """Re-evaluate the right-hand side at every sample: x~, V = x~' P x~ (Eqn 22), Vdot, c and u."""
    P = loop.P
    ts, xs, xds, es, Vs, Vds, ks, us = [], [], [], [], [], [], [], []
    for times, states, mode in samples:
        for t, x in zip(times, states):
            xdot, e, xdd, kc, u = loop.field(t, x, mode.at(t, x))
            edot = xdd - xdot
            ts.append(t); xs.append(x); xds.append(e + x); es.append(e)
            Vs.append(e @ P @ e); Vds.append(2.0 * e @ P @ edot); ks.append(kc); us.append(u)
    return Simulation(np.array(ts), np.array(xs), np.array(xds), np.array(es), np.array(Vs),
                      np.array(Vds), np.array(ks), np.array(us), switches, form)


def max_relative_increase(V: np.ndarray) -> float:
    """Largest step increase of V between samples, relative to max |V| (0 if never increasing)."""
    V = _checks.finite_array("V", V).ravel()
    if V.size < 2:
        raise ValueError(f"V: expected at least 2 samples, got {V.size}")
    scale = max(np.abs(V).max(), np.finfo(float).tiny)
    return float(max(np.diff(V).max(), 0.0) / scale)
