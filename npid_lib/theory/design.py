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

import math
import warnings
from dataclasses import dataclass
from typing import Sequence

import numpy as np
import scipy.linalg

from .. import _checks
from ..paper import srv02b

#: Largest relative Lyapunov residual accepted: ||A_L' P + P A_L + Q_L||_F <= 1e-8 ||Q_L||_F.
#: A backward-stable solver leaves about n u ||A_L|| ||P|| / ||Q_L|| (u = 1.1e-16), under 1e-10
#: for the SRV-02B (1e-11); 1e-8 leaves two orders of margin and still catches a solver that
#: failed (a residual of order 1).
LYAPUNOV_RESIDUAL_TOL = 1e-8
#: Largest estimated relative error of P accepted (first-order bound u (2 ||A_L|| ||P|| + ||Q_L||)
#: / (sep(A_L) ||P||), Frobenius norms): the report prints P to 6 significant figures. The
#: SRV-02B design is at 2e-11.
P_ERROR_TOL = 1e-6
#: Unit roundoff of float64.
_U = float(np.finfo(float).eps) / 2
#: Largest n for which sep(A_L) is computed exactly (smallest singular value of the n^2 x n^2
#: Lyapunov operator); above it the lower bound ||P|| / ||Q_L|| of 1/sep is used.
_EXACT_SEP_MAX_N = 12
_RESCALE = "rescale the plant (its time or state units) so that the entries of A, B, K0 and Q_L are near 1"


class NumericalDesignError(ValueError):
    """The design's numbers cannot be trusted in floating point (overflow, bad scaling, an
    ill-conditioned Lyapunov equation); the message names the quantity and says what to do."""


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
        Naming the parameter: wrong shapes, entries that are not real finite numbers
        (strings, booleans, None, integers beyond the float range are refused), B or C all
        zeros, K0 that does not stabilise (the closed-loop poles are listed), Q_L not
        symmetric positive definite, no high-gain term, coinciding state indices.
    NumericalDesignError
        (a ``ValueError``) when the computed design cannot be trusted: A - B K0, P, Q_k or
        C P B overflow; P fails its verification. Every P is verified before it is kept:
        finite, the relative residual ||A_L' P + P A_L + Q_L||_F / ||Q_L||_F at most
        :data:`LYAPUNOV_RESIDUAL_TOL` (1e-8), the estimated relative error (a first-order
        bound from sep(A_L), the conditioning of the Lyapunov equation) at most
        :data:`P_ERROR_TOL` (1e-6), and positive definite beyond that error. A badly scaled
        plant or closed-loop poles nearly on the imaginary axis fail these; the message says
        so and what to change.

    Notes
    -----
    The Lyapunov equation is solved for Q_L scaled by a power of 2 to unit size (exact in
    floating point; the result is bit for bit the unscaled one in the normal range) and P
    scaled back, so that a Q_L of 1e300 neither overflows inside the solver nor loses P.
    :attr:`P_relative_error` holds the error estimate; :attr:`cpb_tolerance` the resulting
    uncertainty of C P B.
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
        # Overflow and the solvers' warnings become the checks below, never warnings on stderr.
        with np.errstate(all="ignore"), warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            self._build(A, B, C, K0, K_high, Q_L, velocity_index, position_index)

    def _build(self, A, B, C, K0, K_high, Q_L, velocity_index, position_index) -> None:
        """Check the arguments, then compute and verify the design (see the class docstring)."""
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
        if not np.allclose(Q_L, Q_L.T, rtol=1e-12, atol=1e-12 * np.abs(Q_L).max()):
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
        if not np.any(C):
            raise ValueError("C: expected a nonzero output row, got all zeros")
        if not np.any(B):
            raise ValueError("B: expected a nonzero input column, got all zeros (no input: "
                             "Q_k = K' B' P + P B K would vanish)")

        self.A, self.B, self.C, self.K0, self.K_high, self.Q_L = A, B, C, K0, K_high, Q_L
        self.n = n
        #: A_L = A - B K0, Eqn (12).
        self.A_L = A - B @ K0
        if not np.all(np.isfinite(self.A_L)):
            raise NumericalDesignError(f"A - B K0: overflows the floating-point range "
                                       f"(entries beyond {_checks.FLOAT_MAX:.3g}); {_RESCALE}")
        try:
            poles = np.linalg.eigvals(self.A_L)
        except np.linalg.LinAlgError:
            raise NumericalDesignError(f"A - B K0: its eigenvalues could not be computed; {_RESCALE}") from None
        if not np.all(np.isfinite(poles)):
            raise NumericalDesignError(f"A - B K0: its eigenvalues (the closed-loop poles) overflow the "
                                       f"floating-point range; {_RESCALE}")
        self.closed_loop_poles = poles[np.lexsort((poles.imag, poles.real))]
        norm_AL = _norm(self.A_L)
        if np.any(self.closed_loop_poles.real >= 0):
            message = ("K0: expected a gain that stabilises A - B K0, got closed-loop poles "
                       f"{_fmt_poles(self.closed_loop_poles)}")
            rounding = 1e-12 * norm_AL
            near = [p for p in self.closed_loop_poles if p.real >= 0 and abs(p.real) <= rounding]
            if near:
                message += (f"; {len(near)} of them within rounding error (1e-12 ||A_L|| = {rounding:.3g}) of the "
                            "imaginary axis, where their sign cannot be resolved: if A - B K0 should be stable, "
                            + _RESCALE)
            raise ValueError(message)
        #: P solving A_L' P + P A_L = -Q_L, Eqn (13), verified (see the class docstring).
        self.P, self.P_relative_error = _lyapunov(self.A_L, Q_L, self.closed_loop_poles)
        #: Q_ki = K_i' B' P + P B K_i, Eqn (16), unscaled.
        self.Q_k_raw = [k.T @ B.T @ self.P + self.P @ B @ k for k in K_high]
        for i, q in enumerate(self.Q_k_raw):
            if not np.all(np.isfinite(q)):
                raise NumericalDesignError(f"Q_k[{i}]: K_{i + 1}' B' P + P B K_{i + 1} overflows the floating-point "
                                           f"range; {_RESCALE}")
            if not np.any(q):
                raise NumericalDesignError(f"Q_k[{i}]: K_{i + 1}' B' P + P B K_{i + 1} underflows to zero; {_RESCALE}")
        #: Q_ki scaled to spectral norm 1, as printed in Eqn (34).
        self.Q_k = [_unit_norm(q) for q in self.Q_k_raw]
        cpb = float((C @ self.P @ B).item())
        if not math.isfinite(cpb):
            raise NumericalDesignError(f"C P B: overflows the floating-point range; {_RESCALE}")
        #: Uncertainty of C P B from the error of P and the rounding of the product: |C P B| below
        #: it cannot be told from 0, and Proposition 3 is then not claimed.
        self.cpb_tolerance = float(max(self.P_relative_error, 4 * n * _U) * np.linalg.norm(C, 2)
                                   * np.linalg.norm(self.P, 2) * np.linalg.norm(B, 2))

    # ------------------------------------------------------------------ constructors
    @classmethod
    def from_statespace(cls, sys, K0, K_high, Q_L=None, velocity_index: int = 0, position_index: int = 1):
        """Build from a python-control ``StateSpace``; it must be SISO and strictly proper (D = 0)."""
        if not all(hasattr(sys, a) for a in ("A", "B", "C", "D", "ninputs", "noutputs", "isdtime")):
            raise ValueError(f"sys: expected a python-control StateSpace (control.ss(A, B, C, D)), "
                             f"got {type(sys).__name__}")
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
        """Proposition 3: True when C P B > 0, beyond its rounding uncertainty :attr:`cpb_tolerance`."""
        return self.cpb > self.cpb_tolerance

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
        if x.ndim == 0 or x.shape[-1] != self.n:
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
        with np.errstate(over="ignore", divide="ignore"):  # a slope of -1e-320: the e axis, not listed
            lines = [SectorLine(float(r), float(-1.0 / r)) for r in roots if r < 0 and np.isfinite(-1.0 / r)]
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


def _norm(m: np.ndarray) -> float:
    """Frobenius norm without overflow or underflow in the squares (inf only when the norm itself is)."""
    big = float(np.abs(m).max())
    if big == 0 or not math.isfinite(big):
        return big
    return big * float(np.linalg.norm(m / big, "fro"))


def _unit_norm(q: np.ndarray) -> np.ndarray:
    """q scaled to spectral norm 1 (through its largest entry first when the norm would overflow)."""
    norm = np.linalg.norm(q, 2)
    if np.isfinite(norm) and norm > 0:
        return q / norm
    q = q / np.abs(q).max()
    return q / np.linalg.norm(q, 2)


def _lyapunov(A_L: np.ndarray, Q_L: np.ndarray, poles: np.ndarray) -> tuple[np.ndarray, float]:
    """P solving A_L' P + P A_L = -Q_L, verified, and the estimate of its relative error.

    Solved for Q_L scaled by a power of 2 (exact) to unit size, then scaled back. Raises
    NumericalDesignError naming P when the solution is not finite, does not solve the equation
    to :data:`LYAPUNOV_RESIDUAL_TOL`, cannot be trusted to :data:`P_ERROR_TOL`, or is not
    positive definite beyond that error.
    """
    n = A_L.shape[0]
    exponent = 1 - math.frexp(float(np.abs(Q_L).max()))[1]
    scale = math.ldexp(1.0, min(max(exponent, -1000), 1000))  # 2^k, itself a finite float
    Q = Q_L * scale
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            P = scipy.linalg.solve_continuous_lyapunov(A_L.T, -Q)
        except (ValueError, np.linalg.LinAlgError, scipy.linalg.LinAlgError):
            P = np.full_like(Q, np.nan)
    solver_warned = any(issubclass(w.category, RuntimeWarning) for w in caught)
    poles_txt = _fmt_poles(poles)
    if not np.all(np.isfinite(P)):
        raise NumericalDesignError(f"P: the Lyapunov solver returned non-finite entries (overflow) for closed-loop "
                                   f"poles {poles_txt}; {_RESCALE}")
    norm_P, norm_Q, norm_A = _norm(P), _norm(Q), _norm(A_L)
    residual = _norm(A_L.T @ P + P @ A_L + Q) / norm_Q
    asymmetry = _norm(P - P.T) / norm_P if norm_P > 0 else math.inf
    if not residual <= LYAPUNOV_RESIDUAL_TOL or not asymmetry <= LYAPUNOV_RESIDUAL_TOL:
        raise NumericalDesignError(
            f"P: the computed P does not solve A_L' P + P A_L = -Q_L (relative residual {residual:.2g}, "
            f"asymmetry {asymmetry:.2g}, tolerance {LYAPUNOV_RESIDUAL_TOL:g}); {_RESCALE}")
    P = 0.5 * (P + P.T)
    if n <= _EXACT_SEP_MAX_N:
        eye = np.eye(n)
        sep = float(scipy.linalg.svdvals(np.kron(eye, A_L.T) + np.kron(A_L.T, eye))[-1])
    else:
        sep = norm_Q / norm_P
    error = _U * (2.0 * norm_A * norm_P + norm_Q) / (sep * norm_P) if sep > 0 else math.inf
    if not error <= P_ERROR_TOL or solver_warned:
        raise NumericalDesignError(
            f"P: the Lyapunov equation A_L' P + P A_L = -Q_L is too ill-conditioned to trust P (estimated "
            f"relative error {error:.2g}, tolerance {P_ERROR_TOL:g}): the closed-loop poles {poles_txt} are too "
            f"close to the imaginary axis (or to each other's mirror image) for the size of A_L "
            f"(||A_L|| = {norm_A:.3g}); move them further left with K0, or {_RESCALE}")
    eig = np.linalg.eigvalsh(P)
    if not eig.min() > max(error, 4 * n * _U) * eig.max():
        raise NumericalDesignError(
            f"P: expected a positive definite solution, got eigenvalues {_fmt_list(eig / scale)}, not positive "
            f"beyond its estimated error {error:.2g}; {_RESCALE}")
    P = P / scale
    if not np.all(np.isfinite(P)):
        raise NumericalDesignError(f"P: overflows the floating-point range (entries beyond "
                                   f"{_checks.FLOAT_MAX:.3g}) for closed-loop poles {poles_txt}; {_RESCALE}")
    return P, error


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
