"""The right-hand side of the ideal NPID loop and its switch rules (Eqns 5-8, 17, 19-21, 35).

The plant is x' = A x + B u with u = K(x~) x~ (Eqn 19), x~ = x_d - x (Eqn 20) and
K(x~) = K0 + sum_i c_i K_i (Eqn 6), c_i = s_i k_i the applied high-gain coefficient of term i.
:class:`IdealLoop` holds one design, rule and reference and evaluates that right-hand side for a
given coefficient function x~ -> c. Which coefficients apply is decided by the caller:
the smooth form of Eqn (35) is :meth:`IdealLoop.smooth_coefficients`; the switched form freezes
s_i between sector crossings (:mod:`npid_lib.theory.switching`). The public simulator is
:func:`npid_lib.theory.regulator.simulate`.

Units are those of the design's states (for the servo [ydot rad/s, y rad, int y rad s], u in V).
This module is numerical only; it draws nothing.
"""
from __future__ import annotations

from typing import Callable, Optional

import numpy as np

from .design import NPIDDesign
from .references import Reference

#: Switch rules: "switch" is Eqn (17) (high gain i only where x~' Q_ki x~ >= 0); "reversed" only
#: where it is < 0 (breaks Theorem 1); "always" everywhere (linear high gain); "off" K0 only.
RULES = ("switch", "reversed", "always", "off")


class IdealLoop:
    """The closed loop x' = A x + B K(x~) x~ of Eqns (19)-(21) for one design, rule and reference.

    The arguments are taken as checked by :func:`npid_lib.theory.regulator.simulate`.

    Parameters
    ----------
    design : NPIDDesign
        Supplies A, B, K0, the K_i, P and the norm-1 Q_ki (Eqn 34).
    m1 : float
        Constant raw coefficient of every high-gain term when ``k_fn`` is None, >= 0.
    q0 : float or None
        Transition width of Eqn (35) for :meth:`smooth_coefficients`; None in the switched form.
    k_fn : callable or None
        x~ -> (m,) raw coefficients, each checked finite and >= 0 at every call.
    rule : str
        One of :data:`RULES`.
    reference : Reference or None
        Desired trajectory; None for the regulator (x_d = 0, Eqn 5).
    """

    def __init__(self, design: NPIDDesign, m1: float, q0: Optional[float],
                 k_fn: Optional[Callable[[np.ndarray], np.ndarray]], rule: str,
                 reference: Optional[Reference]) -> None:
        self.A, self.B, self.K0 = design.A, design.B[:, 0], design.K0[0]
        self.K_hi = np.array([k[0] for k in design.K_high])  # (m, n)
        self.Qs = np.array(design.Q_k)  # norm-1, (m, n, n)
        self.P = design.P
        self.m = len(design.K_high)
        self.m1, self.q0, self.k_fn, self.rule, self.reference = m1, q0, k_fn, rule, reference
        self._zeros = np.zeros(design.n)

    def ref(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """(x_d(t), xdot_d(t)); both zero for the regulator."""
        if self.reference is None:
            return self._zeros, self._zeros
        xd, xdd = self.reference.desired(t)
        return np.asarray(xd, dtype=float), np.asarray(xdd, dtype=float)

    def raw(self, e: np.ndarray) -> np.ndarray:
        """The raw coefficients k_i(x~) >= 0 before the switch: m1 each, or ``k_fn(x~)`` checked."""
        if self.k_fn is None:
            return np.full(self.m, self.m1)
        kr = np.asarray(self.k_fn(e), dtype=float).reshape(-1)
        if kr.shape != (self.m,) or not np.all(np.isfinite(kr)) or np.any(kr < 0):
            raise ValueError(f"k_fn: expected {self.m} finite coefficients >= 0, got {kr}")
        return kr

    def sector(self, e: np.ndarray) -> np.ndarray:
        """x~' Q_ki x~ of every term i (norm-1 Q_ki): the switch test of Eqn (17)."""
        return np.einsum("i,kij,j->k", e, self.Qs, e)

    def smooth_coefficients(self, e: np.ndarray) -> np.ndarray:
        """c_i = k_i q1+ / (q1+ + q0) of Eqn (35), q1+ the part of q1 = x~' Q_ki x~ / ||x~|| the rule allows.

        "off" gives 0 and "always" the raw k_i (neither needs q0).
        """
        if self.rule == "off":
            return np.zeros(self.m)
        kr = self.raw(e)
        if self.rule == "always":
            return kr
        norm = np.sqrt(e @ e)
        q1 = self.sector(e) / norm if norm > 0 else np.zeros(self.m)
        side = np.maximum(q1 if self.rule == "switch" else -q1, 0.0)
        return kr * side / (side + self.q0)

    def allowed(self, side_positive: np.ndarray) -> np.ndarray:
        """s_i in {0, 1} of each term given the side of its boundary (True: x~' Q_ki x~ >= 0)."""
        if self.rule == "switch":
            return side_positive.astype(float)
        if self.rule == "reversed":
            return (~side_positive).astype(float)
        return np.full(self.m, 1.0 if self.rule == "always" else 0.0)

    def field(self, t: float, x: np.ndarray, coefficients: Callable[[np.ndarray], np.ndarray]):
        """The right-hand side at (t, x) with c = coefficients(x~).

        Returns
        -------
        xdot : (n,) ndarray
            A x + B u (Eqn 21).
        e : (n,) ndarray
            x~ = x_d - x (Eqn 20).
        xdot_d : (n,) ndarray
            Rate of the desired state.
        c : (m,) ndarray
            Applied coefficients s_i k_i.
        u : float
            K(x~) x~ (Eqn 19).
        """
        xd, xdd = self.ref(t)
        e = xd - x
        kc = coefficients(e)
        K = self.K0 + kc @ self.K_hi
        u = K @ e
        return self.A @ x + self.B * u, e, xdd, kc, u
