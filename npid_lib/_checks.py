"""Input checks shared by the library: each raises ``ValueError`` naming the parameter.

Nothing is clamped or reshaped silently beyond the documented conveniences (a length-n
vector is accepted where a 1 x n row or n x 1 column is meant).
"""
from __future__ import annotations

import math
from typing import Any

import numpy as np


def finite_array(name: str, value: Any) -> np.ndarray:
    """Return ``value`` as a float array, or raise if it is not numeric or not finite."""
    try:
        arr = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected numbers, got {value!r}") from None
    if arr.dtype == object:
        raise ValueError(f"{name}: expected a rectangular array of numbers, got {value!r}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name}: expected finite numbers, got NaN or infinite entries in {value!r}")
    return arr


def square_matrix(name: str, value: Any, n: int | None = None) -> np.ndarray:
    """An n x n finite matrix (n inferred when ``None``)."""
    arr = finite_array(name, value)
    if arr.ndim != 2 or arr.shape[0] != arr.shape[1] or arr.shape[0] == 0:
        raise ValueError(f"{name}: expected a square n x n matrix, got shape {arr.shape}")
    if n is not None and arr.shape[0] != n:
        raise ValueError(f"{name}: expected shape ({n}, {n}), got {arr.shape}")
    return arr


def column(name: str, value: Any, n: int) -> np.ndarray:
    """An n x 1 column; a length-n vector is accepted."""
    arr = finite_array(name, value)
    if arr.ndim == 1 and arr.shape[0] == n:
        return arr.reshape(n, 1)
    if arr.ndim == 2 and arr.shape == (n, 1):
        return arr
    raise ValueError(
        f"{name}: expected a single-input column of shape ({n}, 1) or length {n}, got shape {arr.shape}"
    )


def row(name: str, value: Any, n: int) -> np.ndarray:
    """A 1 x n row; a length-n vector is accepted."""
    arr = finite_array(name, value)
    if arr.ndim == 1 and arr.shape[0] == n:
        return arr.reshape(1, n)
    if arr.ndim == 2 and arr.shape == (1, n):
        return arr
    raise ValueError(
        f"{name}: expected a single-output row of shape (1, {n}) or length {n}, got shape {arr.shape}"
    )


def finite_scalar(name: str, value: Any) -> float:
    """A finite real number (bool is refused: it is never a gain)."""
    if isinstance(value, bool):
        raise ValueError(f"{name}: expected a number, got {value!r}")
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected a number, got {value!r}") from None
    if not math.isfinite(x):
        raise ValueError(f"{name}: expected a finite number, got {value!r}")
    return x


def nonnegative(name: str, value: Any) -> float:
    """A finite number >= 0."""
    x = finite_scalar(name, value)
    if x < 0:
        raise ValueError(f"{name}: expected a value >= 0, got {x:g}")
    return x


def positive(name: str, value: Any) -> float:
    """A finite number > 0."""
    x = finite_scalar(name, value)
    if x <= 0:
        raise ValueError(f"{name}: expected a value > 0, got {x:g}")
    return x


def is_integer(value: Any) -> bool:
    """True for a Python or NumPy integer; False for bool (True is not a count) and for floats."""
    return not isinstance(value, (bool, np.bool_)) and isinstance(value, (int, np.integer))


def boolean(name: str, value: Any) -> bool:
    """True or False (a NumPy bool too); strings, numbers and None are refused, never read as truth values."""
    if not isinstance(value, (bool, np.bool_)):
        raise ValueError(f"{name}: expected True or False, got {value!r}")
    return bool(value)


def integer(name: str, value: Any, minimum: int | None = None, expected: str | None = None) -> int:
    """An integer (not a bool, not a float), at least ``minimum`` when given.

    ``expected`` replaces the default wording of the message ("an integer >= minimum").
    """
    if not is_integer(value) or (minimum is not None and value < minimum):
        what = expected or ("an integer" + ("" if minimum is None else f" >= {minimum}"))
        raise ValueError(f"{name}: expected {what}, got {value!r}")
    return int(value)


def index(name: str, value: Any, n: int) -> int:
    """A state index 0 <= i < n."""
    if not is_integer(value) or not 0 <= int(value) < n:
        raise ValueError(f"{name}: expected an integer state index in 0..{n - 1}, got {value!r}")
    return int(value)
