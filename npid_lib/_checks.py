"""Input checks shared by the library: each raises ``ValueError`` naming the parameter.

Nothing is clamped or reshaped silently beyond the documented conveniences (a length-n
vector is accepted where a 1 x n row or n x 1 column is meant). Numbers are strict: a
string ("-0.2"), a boolean (True is not 1 here), None, a complex number or a nested
container where a number belongs is refused, and so is an integer too large for a float
(beyond 1.8e308); nothing raises anything but ``ValueError`` for a bad value.
"""
from __future__ import annotations

import math
from typing import Any

import numpy as np

#: Largest finite float, quoted in the overflow messages.
FLOAT_MAX = float(np.finfo(float).max)
#: Longest rendering of a bad value inside a message (the rest is elided).
_SHORT = 72


def short(value: Any) -> str:
    """``repr(value)`` for a message: at most a line, never raising (huge or deeply nested values too)."""
    if isinstance(value, int) and not isinstance(value, bool) and value.bit_length() > 200:
        return f"an integer of {len(str(abs(value))) if value.bit_length() < 14000 else 'over 4000'} digits"
    try:
        text = repr(value)
    except Exception:  # noqa: BLE001 - RecursionError, a failing __repr__: describe the type instead
        return f"a {type(value).__name__}"
    text = " ".join(text.split())
    return text if len(text) <= _SHORT else text[: _SHORT - 12] + f"... ({len(text)} characters)"


def _not_a_number(value: Any) -> str | None:
    """Why ``value`` is not a real number ("a string", ...), or None when it may be one."""
    if isinstance(value, (bool, np.bool_)):
        return "a boolean"
    if isinstance(value, (str, bytes)):
        return "a string"
    if value is None:
        return "None"
    if isinstance(value, (complex, np.complexfloating)):
        return "a complex number"
    if isinstance(value, (list, tuple)):
        return "a list"
    if isinstance(value, np.ndarray):
        return "an array"
    if isinstance(value, (dict, set)):
        return f"a {type(value).__name__}"
    return None


def _as_float_array(name: str, value: Any) -> np.ndarray:
    """A float copy of ``value`` (an array or nested lists of real numbers), or ValueError."""
    if isinstance(value, np.ndarray) and value.dtype.kind in "iuf":
        with np.errstate(over="ignore"):  # float128 beyond the float range becomes inf: refused as infinite
            return np.array(value, dtype=float)
    if isinstance(value, np.ndarray) and value.dtype.kind != "O":
        what = {"b": "booleans", "U": "strings", "S": "strings", "c": "complex numbers"}.get(value.dtype.kind,
                                                                                           f"{value.dtype}")
        raise ValueError(f"{name}: expected numbers, got an array of {what}")
    try:
        objects = np.array(value, dtype=object)
    except Exception:  # noqa: BLE001 - ragged, deeper than numpy's 32 dimensions, recursion
        raise ValueError(f"{name}: expected a rectangular array of numbers, got {short(value)}") from None
    if objects.ndim > 32:
        raise ValueError(f"{name}: expected an array of numbers, got lists nested more than 32 deep")
    for item in objects.flat:
        if type(item) is float or type(item) is int:
            continue
        why = _not_a_number(item)
        if why in ("a list", "an array"):
            raise ValueError(f"{name}: expected a rectangular array of numbers, got {short(value)}")
        if why is not None:
            where = "" if objects.ndim == 0 else f" in {short(value)}"
            what = "" if why == "None" else f" ({why})"
            raise ValueError(f"{name}: expected numbers, got {short(item)}{what}{where}")
    try:
        return objects.astype(float)
    except OverflowError:
        big = next((v for v in objects.flat if isinstance(v, int) and abs(v) > FLOAT_MAX), None)
        raise ValueError(f"{name}: expected numbers within +-{FLOAT_MAX:.3g}, got {short(big)}, too large "
                         f"for a floating-point number") from None
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected numbers, got {short(value)}") from None


def finite_array(name: str, value: Any) -> np.ndarray:
    """Return ``value`` as a float array, or raise if it is not real numbers or not finite."""
    arr = _as_float_array(name, value)
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name}: expected finite numbers, got NaN or infinite entries in {short(value)}")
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
    """A finite real number (bool is refused: it is never a gain; so are strings and None)."""
    if isinstance(value, np.ndarray) and value.ndim == 0:
        value = value[()]
    why = _not_a_number(value)
    if why is not None:
        what = "" if why in ("a boolean", "None") else f" ({why})"
        raise ValueError(f"{name}: expected a number, got {short(value)}{what}")
    try:
        x = float(value)
    except OverflowError:
        raise ValueError(f"{name}: expected a number within +-{FLOAT_MAX:.3g}, got {short(value)}, too large "
                         f"for a floating-point number") from None
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected a number, got {short(value)}") from None
    if not math.isfinite(x):
        raise ValueError(f"{name}: expected a finite number, got {short(value)}")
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
        raise ValueError(f"{name}: expected True or False, got {short(value)}")
    return bool(value)


def integer(name: str, value: Any, minimum: int | None = None, expected: str | None = None) -> int:
    """An integer (not a bool, not a float), at least ``minimum`` when given.

    ``expected`` replaces the default wording of the message ("an integer >= minimum").
    """
    if not is_integer(value) or (minimum is not None and value < minimum):
        what = expected or ("an integer" + ("" if minimum is None else f" >= {minimum}"))
        raise ValueError(f"{name}: expected {what}, got {short(value)}")
    return int(value)


def index(name: str, value: Any, n: int) -> int:
    """A state index 0 <= i < n."""
    if not is_integer(value) or not 0 <= int(value) < n:
        raise ValueError(f"{name}: expected an integer state index in 0..{n - 1}, got {short(value)}")
    return int(value)
