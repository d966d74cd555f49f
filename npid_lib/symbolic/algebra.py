"""Exact (sympy) building blocks for the paper's derivations: symbol matrices, identity checks,
exact rational conversion and the exact Lyapunov solve of Eqn (13).

The derivations themselves (Theorems 1 and 2, Eqn 27, Eqn 28, Proposition 3) are in
:mod:`npid_lib.symbolic.theorems`; the closed forms for the SRV-02B servo (P, C P B, the time to
arrive of Figure 8, xi for a sinusoid) are in :mod:`npid_lib.symbolic.servo`.

Notes on speed: solving A_L' P + P A_L = -Q_L for a 3 x 3 system with symbolic entries takes a
fraction of a second with ``linsolve`` on the n(n+1)/2 unknowns of the symmetric P (the
Kronecker form restricted to the upper triangle). Determinants of rational matrices are taken
with ``method='berkowitz'`` after clearing denominators; ``det()`` followed by ``factor`` can
stall for minutes on such matrices.
"""
from __future__ import annotations

from fractions import Fraction
from typing import Any

import numpy as np
import sympy as sp

from .. import _checks


def matrix(name: str, rows: int, cols: int, **assumptions: Any) -> sp.Matrix:
    """A rows x cols matrix of independent symbols ``name_ij`` (1-based indices, as in print).

    Parameters
    ----------
    name : str
        Base name of the entries, e.g. ``"a"`` gives a_11, a_12, ...
    rows, cols : int
        Shape, each >= 1.
    **assumptions
        sympy assumptions for every entry (e.g. ``real=True``).
    """
    rows, cols = dimension("rows", rows), dimension("cols", cols)
    if rows == 1 or cols == 1:
        syms = [sp.Symbol(f"{name}_{i + 1}", **assumptions) for i in range(rows * cols)]
        return sp.Matrix(rows, cols, syms)
    return sp.Matrix(rows, cols, lambda i, j: sp.Symbol(f"{name}_{i + 1}{j + 1}", **assumptions))


def symmetric_matrix(name: str, n: int, **assumptions: Any) -> sp.Matrix:
    """An n x n symmetric matrix of symbols: entry (i, j) and (j, i) are the same ``name_ij``, i <= j."""
    n = dimension("n", n)

    def entry(i: int, j: int) -> sp.Symbol:
        i, j = min(i, j), max(i, j)
        return sp.Symbol(f"{name}_{i + 1}{j + 1}", **assumptions)

    return sp.Matrix(n, n, entry)


def is_zero(expr: Any) -> bool:
    """True when ``expr`` (a scalar, Matrix or matrix expression) is identically zero.

    Expanded first (exact cancellation); rational functions are put over a common denominator
    with ``cancel`` before a last ``simplify``. No floating point is involved.
    """
    if isinstance(expr, sp.MatrixExpr) and not isinstance(expr, sp.MatrixBase):
        e = sp.expand(expr)
        if isinstance(e, sp.ZeroMatrix):
            return True
        try:
            e = e.as_explicit()
        except (ValueError, TypeError, AttributeError):
            return False
        return is_zero(e)
    if isinstance(expr, sp.MatrixBase):
        return all(is_zero(v) for v in expr)
    e = sp.expand(sp.sympify(expr))
    if e == 0:
        return True
    e = sp.cancel(sp.together(e))
    if e == 0:
        return True
    return sp.simplify(e) == 0


def is_identity(lhs: Any, rhs: Any) -> bool:
    """True when ``lhs - rhs`` is identically zero (see :func:`is_zero`)."""
    if isinstance(lhs, sp.MatrixBase) and isinstance(rhs, sp.MatrixBase) and lhs.shape != rhs.shape:
        raise ValueError(f"rhs: expected shape {lhs.shape} to match lhs, got {rhs.shape}")
    return is_zero(lhs - rhs)


def to_rational(values: Any) -> sp.Matrix | sp.Rational:
    """The exact rational of each decimal as printed: 2.778 -> 1389/500 (not the binary double).

    Parameters
    ----------
    values : float, Fraction or array_like
        Finite numbers; a scalar gives a Rational, anything else a Matrix (1-D -> column).
    """
    def one(v: Any) -> sp.Rational:
        if isinstance(v, Fraction):
            return sp.Rational(v.numerator, v.denominator)
        if isinstance(v, (sp.Rational, sp.Integer)):
            return sp.Rational(v)
        if isinstance(v, bool):
            raise ValueError(f"values: expected numbers, got {v!r}")
        f = float(v)
        if not np.isfinite(f):
            raise ValueError(f"values: expected finite numbers, got {v!r}")
        return sp.Rational(repr(f))

    if np.ndim(values) == 0 and not isinstance(values, (list, tuple, sp.MatrixBase)):
        return one(values)
    if isinstance(values, sp.MatrixBase):
        return values.applyfunc(one)
    arr = np.asarray(values, dtype=object)
    if arr.ndim == 1:
        return sp.Matrix([one(v) for v in arr])
    if arr.ndim == 2:
        return sp.Matrix(arr.shape[0], arr.shape[1], lambda i, j: one(arr[i, j]))
    raise ValueError(f"values: expected a scalar, vector or matrix, got an array of shape {arr.shape}")


def lyapunov_exact(A_L: Any, Q_L: Any) -> sp.Matrix:
    """The exact symmetric P solving A_L' P + P A_L = -Q_L (Eqn 13).

    Written as a linear system in the n(n+1)/2 entries of the symmetric P (the Kronecker form
    (I kron A_L' + A_L' kron I) vec P = -vec Q_L restricted to the upper triangle) and solved with
    ``linsolve``; entries may be rationals or symbols.

    Parameters
    ----------
    A_L : (n, n) sympy Matrix or array_like
        Closed-loop matrix A - B K0 of Eqn (12). Floats are converted with :func:`to_rational`.
    Q_L : (n, n) sympy Matrix or array_like
        Symmetric matrix of Eqn (13).

    Returns
    -------
    sympy.Matrix
        P with each entry a cancelled rational function.

    Raises
    ------
    ValueError
        Non-square or mismatched shapes, Q_L not symmetric, or no unique solution (A_L has two
        eigenvalues summing to zero, e.g. it is not Hurwitz).
    """
    A_L = _as_sympy_matrix("A_L", A_L)
    Q_L = _as_sympy_matrix("Q_L", Q_L)
    n = A_L.shape[0]
    if A_L.shape != (n, n):
        raise ValueError(f"A_L: expected a square matrix, got shape {A_L.shape}")
    if Q_L.shape != (n, n):
        raise ValueError(f"Q_L: expected shape ({n}, {n}), got {Q_L.shape}")
    if not is_zero(Q_L - Q_L.T):
        raise ValueError("Q_L: expected a symmetric matrix, got Q_L != Q_L^T")
    unknowns = [sp.Dummy(f"p{i}{j}") for i in range(n) for j in range(i, n)]
    P = sp.zeros(n, n)
    it = iter(unknowns)
    for i in range(n):
        for j in range(i, n):
            P[i, j] = P[j, i] = next(it)
    residual = A_L.T * P + P * A_L + Q_L
    equations = [residual[i, j] for i in range(n) for j in range(i, n)]
    solutions = sp.linsolve(equations, unknowns)
    if not solutions:
        raise ValueError("A_L: the Lyapunov equation has no solution (A_L has eigenvalues summing to 0)")
    (sol,) = tuple(solutions)
    if any(s.free_symbols & set(unknowns) for s in sol):
        raise ValueError("A_L: the Lyapunov equation has no unique solution (A_L has eigenvalues summing to 0)")
    return P.subs(dict(zip(unknowns, sol))).applyfunc(sp.cancel)


def det_berkowitz(M: Any) -> sp.Expr:
    """Determinant of a rational-function matrix without the slow ``det()``/``factor`` path.

    Each row is multiplied by the least common multiple of its denominators, the polynomial
    determinant is taken with the Berkowitz method and divided back.
    """
    M = _as_sympy_matrix("M", M)
    if M.rows != M.cols:
        raise ValueError(f"M: expected a square matrix, got shape {M.shape}")
    scale = sp.Integer(1)
    rows = []
    for i in range(M.rows):
        dens = [sp.fraction(sp.cancel(v))[1] for v in M.row(i)]
        l = sp.lcm_list(dens) if dens else sp.Integer(1)
        rows.append((M.row(i) * l).applyfunc(sp.cancel))
        scale *= l
    poly_det = sp.Matrix.vstack(*rows).det(method="berkowitz")
    return sp.cancel(sp.expand(poly_det) / scale)


def leading_minors(M: Any) -> list[sp.Expr]:
    """The leading principal minors of M (Sylvester's test: P > 0 iff all are > 0)."""
    M = _as_sympy_matrix("M", M)
    return [det_berkowitz(M[:k, :k]) for k in range(1, M.rows + 1)]


def to_numpy(M: Any, subs: dict | None = None) -> np.ndarray:
    """Evaluate a sympy Matrix (after ``subs``) to a float ndarray; raises if symbols remain."""
    M = _as_sympy_matrix("M", M)
    if subs:
        M = M.subs(subs)
    free = M.free_symbols
    if free:
        raise ValueError(f"subs: expected values for every symbol, still free: {sorted(map(str, free))}")
    return np.array(M.evalf(), dtype=float)


def _as_sympy_matrix(name: str, value: Any) -> sp.Matrix:
    if isinstance(value, sp.MatrixBase):
        return sp.Matrix(value)
    arr = np.asarray(value, dtype=object)
    if arr.ndim != 2:
        raise ValueError(f"{name}: expected a matrix, got an array of shape {arr.shape}")
    out = sp.Matrix(arr.shape[0], arr.shape[1], lambda i, j: arr[i, j])
    if any(isinstance(v, sp.Float) or isinstance(v, float) for v in arr.ravel()):
        out = out.applyfunc(lambda v: to_rational(float(v)) if isinstance(v, (float, sp.Float)) else v)
    return out.applyfunc(sp.sympify)


def dimension(name: str, value: Any) -> int:
    """A matrix size or a count of terms: an integer >= 1 (not a bool, not a float).

    Raises ``ValueError`` naming the parameter, e.g. "rows: expected an integer >= 1, got 0".
    """
    return _checks.integer(name, value, minimum=1)

