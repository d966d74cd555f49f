"""The paper's derivations as exact sympy objects: Theorem 1 (Eqns 7-18), Theorem 2 (Eqns 19-25),
the bound of Eqn (27), integral augmentation (Eqn 28 and footnote 1) and the decomposition behind
Proposition 3 (Eqns 29-31).

Each function returns the expressions of the derivation (so a notebook can display them) and
the identity it claims, as an :class:`Identity` whose ``holds`` is an exact check. Two forms are
given where it matters: *general n* with sympy ``MatrixSymbol`` (any size; only the algebra of
non-commuting matrices is used), and *explicit* n x n matrices of independent symbols with a
symmetric P (where the scalar identity (xi' P x)' = xi' P x is automatic).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import sympy as sp

from .algebra import dimension, is_identity, matrix, symmetric_matrix


@dataclass(frozen=True)
class Identity:
    """A claimed identity lhs == rhs, with the paper's equation number."""

    equation: str
    lhs: Any
    rhs: Any

    @property
    def holds(self) -> bool:
        """Exact check that lhs - rhs is identically zero."""
        return is_identity(self.lhs, self.rhs)


@dataclass(frozen=True)
class Theorem1:
    """Theorem 1's Lyapunov derivative for x' = A_hat(x) x (Eqns 7-16)."""

    A: Any
    B: Any
    K0: Any
    K: list
    P: Any
    x: Any
    s: list  #: switch functions s_ki in {0, 1}
    k: list  #: high-gain coefficients k_i >= 0
    A_hat: Any  #: Eqn (8)
    Vdot: Any  #: Eqn (10): xdot' P x + x' P xdot
    Q_L: Any  #: Eqn (13): -(A_L' P + P A_L)
    Q_k: list  #: Eqn (16): K_i' B' P + P B K_i
    Vdot_expected: Any  #: Eqns (14)-(15): -x' (Q_L + sum s_i k_i Q_ki) x
    identity: Identity = field(repr=False, default=None)


def theorem1_general(n_high: int = 1) -> Theorem1:
    """Theorem 1 with n x n ``MatrixSymbol``s (n symbolic): Vdot = -x'(Q_L + sum s_k k_k Q_k)x.

    Parameters
    ----------
    n_high : int
        Number of high-gain terms K_1, K_2, ... in Eqn (6).
    """
    n_high = dimension("n_high", n_high)
    n = sp.Symbol("n", integer=True, positive=True)
    A, P = sp.MatrixSymbol("A", n, n), sp.MatrixSymbol("P", n, n)
    B, x = sp.MatrixSymbol("B", n, 1), sp.MatrixSymbol("x", n, 1)
    K0 = sp.MatrixSymbol("K_0", 1, n)
    K = [sp.MatrixSymbol(f"K_{i + 1}", 1, n) for i in range(n_high)]
    return _theorem1(A, B, K0, K, P, x, n_high)


def theorem1_explicit(n: int, n_high: int = 1) -> Theorem1:
    """Theorem 1 with explicit n x n symbol matrices and a symmetric P (e.g. n = 2 or 3)."""
    n = dimension("n", n)
    n_high = dimension("n_high", n_high)
    A = matrix("a", n, n, real=True)
    B = matrix("b", n, 1, real=True)
    K0 = matrix("kappa0", 1, n, real=True)
    K = [matrix(f"kappa{i + 1}", 1, n, real=True) for i in range(n_high)]
    P = symmetric_matrix("p", n, real=True)
    x = matrix("x", n, 1, real=True)
    return _theorem1(A, B, K0, K, P, x, n_high)


def _theorem1(A, B, K0, K, P, x, n_high: int) -> Theorem1:
    s = list(sp.symbols(f"s_1:{n_high + 1}", nonnegative=True))
    k = list(sp.symbols(f"k_1:{n_high + 1}", nonnegative=True))
    A_hat = A - B * K0
    for si, ki, Ki in zip(s, k, K):
        A_hat = A_hat - si * ki * B * Ki  # Eqn (8)
    xdot = A_hat * x  # Eqn (7), u_r = 0
    Vdot = xdot.T * P * x + x.T * P * xdot  # derivative of V = x' P x, Eqn (9)
    A_L = A - B * K0  # Eqn (12)
    Q_L = -(A_L.T * P + P * A_L)  # Eqn (13)
    Q_k = [Ki.T * B.T * P + P * B * Ki for Ki in K]  # Eqn (16)
    Q = Q_L
    for si, ki, Qi in zip(s, k, Q_k):
        Q = Q + si * ki * Qi  # Eqn (15)
    expected = -x.T * Q * x  # Eqn (14)
    ident = Identity("(10) = (14)-(16)", Vdot, expected)
    return Theorem1(A, B, K0, K, P, x, s, k, A_hat, Vdot, Q_L, Q_k, expected, ident)


def switch_rule_contribution(reversed_rule: bool = False) -> tuple[sp.Expr, sp.Symbol, sp.Symbol]:
    """The term -s(q) k q that high gain adds to Vdot, with q = x' Q_k x and k >= 0.

    With the switch rule (17), s = 1 only where q >= 0, so s(q) q = Max(q, 0) and the term is
    -k Max(q, 0) <= 0 for every real q. Reversing the rule (s = 1 only where q < 0) gives
    -k Min(q, 0) >= 0: high gain then adds to Vdot. Returned as (term, q, k); sympy's
    assumptions decide the sign (``term.is_nonpositive``).
    """
    q = sp.Symbol("q", real=True)
    k = sp.Symbol("k", nonnegative=True)
    sq = sp.Min(q, 0) if reversed_rule else sp.Max(q, 0)
    return -k * sq, q, k


@dataclass(frozen=True)
class Theorem2:
    """Theorem 2's Lyapunov derivative in error coordinates (Eqns 19-25)."""

    A: Any
    B: Any
    K: Any  #: the (time-varying) feedback K(x) of Eqn (6), frozen at an instant
    P: Any
    x: Any  #: plant state
    x_d: Any  #: desired state
    xdot_d: Any  #: its derivative
    x_tilde: Any  #: Eqn (20)
    xdot: Any  #: Eqn (21)
    xdot_tilde: Any  #: xdot_d - xdot
    xi: Any  #: Eqn (24)
    Q: Any  #: -(A_hat' P + P A_hat), equal to Q(x) of Eqn (15) by Theorem 1
    Vdot: Any  #: Eqn (23), first line
    Vdot_expected: Any  #: Eqn (25)
    error_dynamics: Identity = field(repr=False, default=None)  #: x~dot = A_hat x~ + xi
    identity: Identity = field(repr=False, default=None)


def theorem2_general() -> Theorem2:
    """Theorem 2 with ``MatrixSymbol``s.

    Without knowing P = P', sympy keeps x~' P xi and xi' P x~ apart, so the general form is
    Vdot = -x~' Q x~ + xi' P x~ + x~' P xi; the second two are a 1 x 1 matrix and its transpose
    (with P' = P), i.e. 2 xi' P x~, which :func:`theorem2_explicit` checks with a symmetric P.
    """
    n = sp.Symbol("n", integer=True, positive=True)
    A, P = sp.MatrixSymbol("A", n, n), sp.MatrixSymbol("P", n, n)
    B = sp.MatrixSymbol("B", n, 1)
    K = sp.MatrixSymbol("K", 1, n)
    x, x_d, xdot_d = (sp.MatrixSymbol(nm, n, 1) for nm in ("x", "x_d", "xdot_d"))
    return _theorem2(A, B, K, P, x, x_d, xdot_d, general=True)


def theorem2_explicit(n: int) -> Theorem2:
    """Theorem 2 with explicit n x n symbol matrices and a symmetric P; Eqn (25) exactly."""
    n = dimension("n", n)
    A = matrix("a", n, n, real=True)
    B = matrix("b", n, 1, real=True)
    K = matrix("kappa", 1, n, real=True)
    P = symmetric_matrix("p", n, real=True)
    x, x_d, xdot_d = (matrix(nm, n, 1, real=True) for nm in ("x", "xd", "xddot"))
    return _theorem2(A, B, K, P, x, x_d, xdot_d, general=False)


def _theorem2(A, B, K, P, x, x_d, xdot_d, general: bool) -> Theorem2:
    x_tilde = x_d - x  # Eqn (20)
    u = K * x_tilde  # Eqn (19)
    xdot = A * x + B * u  # Eqn (21), first line
    xdot_tilde = xdot_d - xdot
    xi = xdot_d - A * x_d  # Eqn (24)
    A_hat = A - B * K  # Eqn (8)
    err = Identity("x~dot = A_hat x~ + xi (from Eqn 21)", xdot_tilde, A_hat * x_tilde + xi)
    Vdot = xdot_tilde.T * P * x_tilde + x_tilde.T * P * xdot_tilde  # Eqn (23)
    Q = -(A_hat.T * P + P * A_hat)
    if general:
        expected = -x_tilde.T * Q * x_tilde + xi.T * P * x_tilde + x_tilde.T * P * xi
    else:
        expected = -x_tilde.T * Q * x_tilde + 2 * xi.T * P * x_tilde  # Eqn (25)
    ident = Identity("(23) = (25)", Vdot, expected)
    return Theorem2(A, B, K, P, x, x_d, xdot_d, x_tilde, xdot, xdot_tilde, xi, Q, Vdot, expected, err, ident)


@dataclass(frozen=True)
class Eqn27Bound:
    """The sufficient radius of Eqn (27) from the scalar upper bound on Vdot."""

    r: sp.Symbol  #: ||x~||
    lam_min_Q: sp.Symbol
    lam_max_P: sp.Symbol
    xi_bar: sp.Symbol
    Vdot_upper: sp.Expr  #: -lambda_min(Q) r^2 + 2 lambda_max(P) xi_bar r
    roots: list  #: where the upper bound vanishes
    x_bar: sp.Expr  #: the positive root
    x_bar_expected: sp.Expr  #: 2 lambda_max(P) xi_bar / lambda_min(Q), Eqn (27)


def eqn27_bound() -> Eqn27Bound:
    """Derive x-bar of Eqn (27).

    From Eqn (25), x~' Q x~ >= lambda_min(Q) r^2 and |2 xi' P x~| <= 2 ||xi|| ||P x~||
    <= 2 xi_bar lambda_max(P) r (Cauchy-Schwarz, P symmetric positive definite), so
    Vdot <= -lambda_min(Q) r^2 + 2 lambda_max(P) xi_bar r, negative for r > x-bar.
    """
    r, lq, lp, xb = sp.symbols("r lambda_min_Q lambda_max_P xibar", positive=True)
    upper = -lq * r**2 + 2 * lp * xb * r
    roots = sp.solve(sp.Eq(upper, 0), r)  # r > 0 assumed: the root r = 0 is excluded
    x_bar = roots[0] if len(roots) == 1 else None
    return Eqn27Bound(r, lq, lp, xb, upper, roots, x_bar, 2 * lp * xb / lq)


@dataclass(frozen=True)
class Augmentation:
    """The augmented system of Eqn (28) and its xi of Eqn (24)."""

    A_p: sp.Matrix
    B_p: sp.Matrix
    C_p: sp.Matrix
    A_pc: sp.Matrix
    A_cp: sp.Matrix
    A_cc: sp.Matrix
    B_c: sp.Matrix
    A_a: sp.Matrix  #: [[A, A_pc], [A_cp, A_cc]]
    B_a: sp.Matrix  #: [B; B_c]
    C_a: sp.Matrix  #: [C, 0]
    x_pd: sp.Matrix  #: desired plant state
    xdot_pd: sp.Matrix
    x_cd: sp.Matrix  #: desired controller state (e.g. int y_d, may grow without bound)
    u_d: sp.Symbol  #: input along the desired trajectory
    xdot_cd: sp.Matrix  #: controller dynamics driven by the desired trajectory
    xi: sp.Matrix  #: Eqn (24) for the augmented state
    xi_integral: sp.Matrix  #: xi with A_pc = 0, A_cp = C, A_cc = 0, B_c = 0


def integral_augmentation(m: int, n_c: int = 1) -> Augmentation:
    """Eqn (28) for an m-state plant with n_c controller states, all blocks symbolic.

    The desired controller state is produced by the controller's own dynamics driven by the
    desired plant trajectory, x_cd' = A_cp x_pd + A_cc x_cd + B_c u_d. Then
    xi = [x_pd' - A x_pd - A_pc x_cd ; B_c u_d]: x_cd leaves xi exactly when A_pc = 0 and
    B_c = 0 (footnote 1), whatever x_cd does. With A_cp = C, A_cc = 0 it is x_cd = int y_d.
    """
    m, n_c = dimension("m", m), dimension("n_c", n_c)
    A_p = matrix("a", m, m, real=True)
    B_p = matrix("b", m, 1, real=True)
    C_p = matrix("c", 1, m, real=True)
    A_pc = matrix("apc", m, n_c, real=True)
    A_cp = matrix("acp", n_c, m, real=True)
    A_cc = matrix("acc", n_c, n_c, real=True)
    B_c = matrix("bc", n_c, 1, real=True)
    A_a = sp.BlockMatrix([[A_p, A_pc], [A_cp, A_cc]]).as_explicit()
    B_a = sp.Matrix.vstack(B_p, B_c)
    C_a = sp.Matrix.hstack(C_p, sp.zeros(1, n_c))
    x_pd = matrix("xpd", m, 1, real=True)
    xdot_pd = matrix("xpddot", m, 1, real=True)
    x_cd = matrix("xcd", n_c, 1, real=True)
    u_d = sp.Symbol("u_d", real=True)
    xdot_cd = A_cp * x_pd + A_cc * x_cd + B_c * u_d
    x_ad = sp.Matrix.vstack(x_pd, x_cd)
    xdot_ad = sp.Matrix.vstack(xdot_pd, xdot_cd)
    xi = (xdot_ad - A_a * x_ad).applyfunc(sp.expand)
    integral = {v: 0 for v in list(A_pc) + list(A_cc) + list(B_c)}
    if n_c == 1:
        integral.update(dict(zip(list(A_cp), list(C_p))))
    xi_integral = xi.subs(integral).applyfunc(sp.expand)
    return Augmentation(A_p, B_p, C_p, A_pc, A_cp, A_cc, B_c, A_a, B_a, C_a,
                        x_pd, xdot_pd, x_cd, u_d, xdot_cd, xi, xi_integral)


@dataclass(frozen=True)
class Prop3:
    """The decomposition of Eqns (29)-(30) for K_i = C."""

    B: sp.Matrix
    C: sp.Matrix
    P: sp.Matrix
    x: sp.Matrix  #: x~
    Q_k: sp.Matrix  #: C' B' P + P B C (Eqn 16 with K_i = C)
    x_e: sp.Matrix  #: Eqn (29)
    x_perp: sp.Matrix  #: Eqn (29)
    split: Identity  #: Eqn (30), first line
    first_term: Identity  #: Eqn (30), second line: x_e' Q_k x_e = (Cx/CC')^2 (CC') (B'PC' + CPB)
    first_term_cpb: Identity  #: the same, = 2 (C x)^2 C P B / (C C')


def proposition3(n: int) -> Prop3:
    """Eqns (29)-(30) with explicit n-state symbols, symmetric P and K_i = C."""
    n = dimension("n", n)
    B = matrix("b", n, 1, real=True)
    C = matrix("c", 1, n, real=True)
    P = symmetric_matrix("p", n, real=True)
    x = matrix("x", n, 1, real=True)
    Q_k = C.T * B.T * P + P * B * C
    CCt = (C * C.T)[0, 0]
    Cx = (C * x)[0, 0]
    x_e = C.T * (Cx / CCt)  # Eqn (29)
    x_perp = x - x_e
    quad = (x.T * Q_k * x)[0, 0]
    split = Identity(
        "(30) line 1",
        quad,
        (x_e.T * Q_k * x_e)[0, 0] + (x_perp.T * Q_k * x_perp)[0, 0] + 2 * (x_e.T * Q_k * x_perp)[0, 0],
    )
    first = (x_e.T * Q_k * x_e)[0, 0]
    BtPCt = (B.T * P * C.T)[0, 0]
    CPB = (C * P * B)[0, 0]
    first_term = Identity("(30) line 2", first, (Cx / CCt) ** 2 * CCt * (BtPCt + CPB))
    first_cpb = Identity("(30) with B'PC' = CPB", first, 2 * Cx**2 * CPB / CCt)
    return Prop3(B, C, P, x, Q_k, x_e, x_perp, split, first_term, first_cpb)
