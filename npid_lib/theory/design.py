"""NPID design in state space (Sections 2, 3 and 5; Eqns 6-17, 26, 27, 29-31, 35).

Design proceeds as in Section 2.2:

1. a stabilising low-gain feedback K0 gives A_L = A - B K0 (Eqn 12);
2. a positive definite Q_L gives P from the Lyapunov equation A_L' P + P A_L = -Q_L (Eqn 13);
3. each high-gain direction K_i gives Q_ki = K_i' B' P + P B K_i (Eqn 16);
4. the high-gain coefficient k_i(x) >= 0 is chosen, here the smooth one of Eqn (35).

High gain i may be applied only where x' Q_ki x >= 0 (switch rule, Eqns 17 and 26); then
Vdot = -x' (Q_L + sum s_i k_i Q_ki) x <= -x' Q_L x (Eqn 18), whatever bounded k_i >= 0.

This module is numerical only (numpy and scipy); it draws nothing.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np
import scipy.linalg

from .. import _checks
from ..paper import srv02b


@dataclass(frozen=True)
class SectorLine:
    """A boundary line edot = slope * e of the sector x' Q_k x >= 0 in the (e, edot) slice."""

    slope: float  #: d(edot)/d(e) along the line [1/s]
    time_to_arrive_s: float  #: -e/edot on the line [s]; positive in quadrants II and IV


class NPIDDesign:
    """An NPID state-feedback design for a SISO strictly proper plant (Eqns 4-17).

    Parameters
    ----------
    A : (n, n) array_like
        Plant matrix of Eqn (4).
    B : (n, 1) or (n,) array_like
        Input vector [state units per unit input].
    C : (1, n) or (n,) array_like
        Output row; y = C x.
    K0 : (n,) or (1, n) array_like
        Low-gain state feedback of Eqn (6); must make A - B K0 Hurwitz.
    K_high : sequence of (n,) array_like
        High-gain directions K_1, K_2, ... of Eqn (6); at least one.
    Q_L : (n, n) array_like, optional
        Symmetric positive definite matrix of Eqn (13); identity by default.
    velocity_index, position_index : int
        Entries of the state vector holding edot and e, for the (e, edot) slice of Figure 8
        (defaults 0 and 1, the paper's x = [ydot, y, int y]).

    Raises
    ------
    ValueError
        Naming the parameter: wrong shapes, NaN or infinite entries, K0 that does not
        stabilise (the closed-loop poles are listed), Q_L not symmetric positive definite,
        no high-gain term, coinciding state indices.
    """

    def __init__(
        self,
        A,
        B,
        C,
        K0,
        K_high: Sequence,
        Q_L=None,
        velocity_index: int = 0,
        position_index: int = 1,
    ) -> None:
        A = _checks.square_matrix("A", A)
        n = A.shape[0]
        B = _checks.column("B", B, n)
        C = _checks.row("C", C, n)
        K0 = _checks.row("K0", K0, n)
        if isinstance(K_high, (str, bytes)) or not hasattr(K_high, "__len__"):
            raise ValueError(f"K_high: expected a list of length-{n} gain vectors, got {K_high!r}")
        if len(K_high) == 0:
            raise ValueError("K_high: expected at least one high-gain vector K_1, got an empty list")
        K_high = [_checks.row(f"K_high[{i}]", k, n) for i, k in enumerate(K_high)]
        for i, k in enumerate(K_high):
            if not np.any(k):
                raise ValueError(f"K_high[{i}]: expected a nonzero high-gain direction, got all zeros")
        Q_L = np.eye(n) if Q_L is None else _checks.square_matrix("Q_L", Q_L, n)
        if not np.allclose(Q_L, Q_L.T, rtol=1e-12, atol=1e-12 * max(1.0, np.abs(Q_L).max())):
            raise ValueError("Q_L: expected a symmetric matrix, got one with Q_L != Q_L^T")
        eig_QL = np.linalg.eigvalsh(Q_L)
        if eig_QL.min() <= 0:
            raise ValueError(
                f"Q_L: expected a positive definite matrix, got eigenvalues {_fmt_list(eig_QL)}"
            )
        self.velocity_index = _checks.index("velocity_index", velocity_index, n)
        self.position_index = _checks.index("position_index", position_index, n)
        if self.velocity_index == self.position_index:
            raise ValueError(
                f"velocity_index, position_index: expected two different state entries, got {velocity_index} for both"
            )
        if np.allclose(C, 0):
            raise ValueError("C: expected a nonzero output row, got all zeros")

        self.A, self.B, self.C, self.K0, self.K_high, self.Q_L = A, B, C, K0, K_high, Q_L
        self.n = n
        #: A_L = A - B K0, Eqn (12).
        self.A_L = A - B @ K0
        poles = np.linalg.eigvals(self.A_L)
        self.closed_loop_poles = poles[np.lexsort((poles.imag, poles.real))]
        if np.any(self.closed_loop_poles.real >= 0):
            raise ValueError(
                "K0: expected a gain that stabilises A - B K0, got closed-loop poles "
                f"{_fmt_poles(self.closed_loop_poles)}"
            )
        #: P solving A_L' P + P A_L = -Q_L, Eqn (13).
        P = scipy.linalg.solve_continuous_lyapunov(self.A_L.T, -Q_L)
        self.P = 0.5 * (P + P.T)
        #: Q_ki = K_i' B' P + P B K_i, Eqn (16), unscaled.
        self.Q_k_raw = [k.T @ B.T @ self.P + self.P @ B @ k for k in K_high]
        #: Q_ki scaled to spectral norm 1, as printed in Eqn (34).
        self.Q_k = [q / np.linalg.norm(q, 2) if np.any(q) else q.copy() for q in self.Q_k_raw]

    # ------------------------------------------------------------------ constructors
    @classmethod
    def from_statespace(cls, sys, K0, K_high, Q_L=None, velocity_index: int = 0, position_index: int = 1):
        """Build from a python-control ``StateSpace``; it must be SISO and strictly proper (D = 0)."""
        if sys.ninputs != 1 or sys.noutputs != 1:
            raise ValueError(
                f"sys: expected a single-input single-output plant, got {sys.ninputs} inputs and {sys.noutputs} outputs"
            )
        if np.any(np.asarray(sys.D) != 0):
            raise ValueError(f"sys: expected a strictly proper plant (D = 0), got D = {np.asarray(sys.D).ravel()[0]:g}")
        if sys.isdtime(strict=True):
            raise ValueError("sys: expected a continuous-time plant, got a discrete-time one")
        return cls(sys.A, sys.B, sys.C, K0, K_high, Q_L, velocity_index, position_index)

    # ------------------------------------------------------------------ Proposition 3
    @property
    def cpb(self) -> float:
        """C P B of Eqn (31): high gain along K_i = C is allowed at rest with e != 0 iff > 0."""
        return float((self.C @ self.P @ self.B).item())

    @property
    def friction_compensation(self) -> bool:
        """Proposition 3: True when C P B > 0."""
        return self.cpb > 0

    # ------------------------------------------------------------------ switch function
    def switching_matrix(self, k: int = 0, scaled: bool = True) -> np.ndarray:
        """Q_k = K_k' B' P + P B K_k of Eqn (16), the matrix of the switch test x' Q_k x >= 0 (Eqn 17).

        Parameters
        ----------
        k : int
            High-gain term index, 0 for K_1.
        scaled : bool
            True: scaled to spectral norm 1, as printed in Eqn (34) (``Q_k[k]``); False: unscaled
            (``Q_k_raw[k]``). The sign of x' Q_k x, hence the sector, is the same.

        Returns
        -------
        (n, n) ndarray
            The stored matrix itself (not a copy).
        """
        if not _checks.is_integer(k) or not 0 <= k < len(self.Q_k):
            raise ValueError(f"k: expected a high-gain term index in 0..{len(self.Q_k) - 1}, got {k!r}")
        return self.Q_k[k] if scaled else self.Q_k_raw[k]

    def _states(self, x) -> np.ndarray:
        x = _checks.finite_array("x", x)
        if x.shape[-1] != self.n:
            raise ValueError(f"x: expected states with last dimension {self.n}, got shape {x.shape}")
        return x

    def sector_value(self, x, k: int = 0, scaled: bool = True) -> np.ndarray:
        """x' Q_k x for one state (n,) or many (..., n); the sector test of Eqns (17) and (26)."""
        x = self._states(x)
        return np.einsum("...i,ij,...j->...", x, self.switching_matrix(k, scaled), x)

    def in_sector(self, x, k: int = 0) -> np.ndarray:
        """True where high gain k may be applied: x' Q_k x >= 0."""
        return self.sector_value(x, k) >= 0

    def switch(self, x, k: int = 0) -> np.ndarray:
        """The switch function s_k(x) in {0, 1} of Eqns (17)/(26), taking 1 wherever allowed."""
        return self.in_sector(x, k).astype(float)

    def q1(self, x, k: int = 0) -> np.ndarray:
        """q_1(x) = x' Q_k x / sqrt(x' x) of Eqn (35), with the norm-1 Q_k; 0 at x = 0."""
        x = self._states(x)
        num = self.sector_value(x, k)
        norm = np.sqrt(np.einsum("...i,...i->...", x, x))
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(norm > 0, num / np.where(norm > 0, norm, 1.0), 0.0)

    def gain(self, x, k_coeffs) -> np.ndarray:
        """K(x) = K0 + sum_i s_i(x) k_i K_i of Eqn (6) at one state, for given k_i >= 0."""
        x = self._states(x)
        k_coeffs = np.atleast_1d(_checks.finite_array("k_coeffs", k_coeffs))
        if k_coeffs.shape != (len(self.K_high),):
            raise ValueError(f"k_coeffs: expected {len(self.K_high)} coefficients, got shape {k_coeffs.shape}")
        if np.any(k_coeffs < 0):
            raise ValueError(f"k_coeffs: expected high-gain coefficients >= 0, got {_fmt_list(k_coeffs)}")
        K = self.K0.copy()
        for i, (kc, Ki) in enumerate(zip(k_coeffs, self.K_high)):
            K = K + float(self.switch(x, i)) * kc * Ki
        return K.ravel()

    def lyapunov_derivative(self, x, k_coeffs) -> float:
        """Vdot = -x' Q(x) x of Eqns (14)-(15) at one state, switch rule applied."""
        x = self._states(x)
        K = self.gain(x, k_coeffs)
        A_hat = self.A - self.B @ K.reshape(1, -1)
        return float(x @ (A_hat.T @ self.P + self.P @ A_hat) @ x)

    # ------------------------------------------------------------------ Figure 8
    def sector_lines(self, k: int = 0) -> list[SectorLine]:
        """Boundary lines of x' Q_k x >= 0 in the (e, edot) slice (other states 0), quadrants II and IV.

        On a line edot = r e the form is e^2 (q_vv r^2 + 2 q_vp r + q_pp); its real roots r < 0
        lie in quadrants II and IV, where the error is shrinking, and the time to arrive at
        e = 0 at the present rate is -e/edot = -1/r. The line e = 0 (root at infinity when
        q_vv = 0) separates quadrants and is not listed. A slice on which the form vanishes
        identically has no boundary lines, and an empty list is returned.
        """
        q = self.switching_matrix(k)
        v, p = self.velocity_index, self.position_index
        a, b, c = q[v, v], q[v, p], q[p, p]  # form a edot^2 + 2 b e edot + c e^2
        scale = max(abs(a), abs(b), abs(c))
        tol = 1e-12 * max(scale, 1e-300)
        if scale == 0:
            return []
        roots: list[float] = []
        if abs(a) <= tol:
            if abs(b) > tol:
                roots = [-c / (2 * b)]
        else:
            disc = b * b - a * c
            if disc > tol * scale:
                s = np.sqrt(disc)
                roots = [(-b - s) / a, (-b + s) / a]
            elif abs(disc) <= tol * scale:
                roots = [-b / a]
        lines = [SectorLine(float(r), float(-1.0 / r)) for r in roots if r < 0]
        return sorted(lines, key=lambda ln: ln.time_to_arrive_s)

    def time_to_arrive(self, k: int = 0) -> list[float]:
        """Ascending times-to-arrive -e/edot [s] of the sector boundary lines (Figure 8: 0.324 s)."""
        return [ln.time_to_arrive_s for ln in self.sector_lines(k)]

    # ------------------------------------------------------------------ Theorem 2
    def bibo_bound(self, xi_bar: float) -> float:
        """Sufficient radius x-bar of Eqn (27): x-bar = 2 lambda_max(P) / lambda_min(Q_L) xi-bar.

        Outside the ball ||x~|| > x-bar the tracking Lyapunov derivative (25) is negative.
        Q(x) >= Q_L under the switch rule, so lambda_min(Q_L) gives a bound valid for all x.

        Parameters
        ----------
        xi_bar : float
            Bound on ||xi(t)|| = ||xdot_d - A x_d|| of Eqn (24) [state units per second].
        """
        xi_bar = _checks.nonnegative("xi_bar", xi_bar)
        lam_P = np.linalg.eigvalsh(self.P).max()
        lam_Q = np.linalg.eigvalsh(self.Q_L).min()
        return float(2.0 * lam_P / lam_Q * xi_bar)

    def ultimate_bound(self, xi_bar: float) -> float:
        """Radius of the smallest ball that contains the V-level set enclosing the Eqn (27) ball.

        Trajectories starting inside it stay inside: x-bar sqrt(lambda_max(P)/lambda_min(P)).
        """
        eig = np.linalg.eigvalsh(self.P)
        return float(self.bibo_bound(xi_bar) * np.sqrt(eig.max() / eig.min()))

    def __repr__(self) -> str:
        return (
            f"NPIDDesign(n={self.n}, poles={_fmt_poles(self.closed_loop_poles)}, "
            f"high-gain terms={len(self.K_high)}, CPB={self.cpb:.4g})"
        )


def paper_design(K0=srv02b.K0_PRINTED, K_high=(srv02b.K1,), Q_L=None) -> NPIDDesign:
    """The NPID design of Section 6 for the SRV-02B of Eqn (33).

    Parameters
    ----------
    K0 : array_like, optional
        Low-gain PID [kd, kp, ki] [V s/rad, V/rad, V/(rad s)]; default the printed [2.778, 33.33, 100].
    K_high : sequence of array_like, optional
        High-gain directions; default (K1,) = ([0, 33.33, 0],).
    Q_L : (3, 3) array_like, optional
        Eqn (13)'s Q_L; default the identity, as in Section 6.
    """
    A, B, C = srv02b.state_matrices()
    return NPIDDesign(A, B, C, K0, list(K_high), srv02b.Q_L if Q_L is None else Q_L)


def high_gain_coefficient(q1, m1: float, q0: float) -> np.ndarray:
    """The smooth high-gain coefficient of Eqn (35): k1 = m1 q1 / (q1 + q0) where q1 >= 0, else 0.

    Parameters
    ----------
    q1 : float or array_like
        q_1(x) = x' Q_k1 x / ||x|| (Eqn 35), with Q_k1 scaled to norm 1 [state units].
    m1 : float
        Maximum high-gain coefficient, >= 0 (m1 = 0 is the linear PID).
    q0 : float
        Width of the transition, > 0 (the paper's tuned value is ``published.Q0``).

    Returns
    -------
    ndarray
        k1 in [0, m1); zero outside the sector (the switch rule of Eqn 17).
    """
    m1 = _checks.nonnegative("m1", m1)
    q0 = _checks.positive("q0", q0)
    q1 = np.asarray(q1, dtype=float)
    pos = np.maximum(q1, 0.0)
    return m1 * pos / (pos + q0)


def _fmt_list(values) -> str:
    return "[" + ", ".join(f"{v:.4g}" for v in np.ravel(values)) + "]"


def _fmt_poles(poles) -> str:
    out = []
    for p in poles:
        if abs(p.imag) < 1e-12 * max(1.0, abs(p)):
            out.append(f"{p.real:.4g}")
        else:
            out.append(f"{p.real:.4g}{p.imag:+.4g}j")
    return "[" + ", ".join(out) + "]"
