"""Sectors on which high gain is enabled (Section 6.1, Figure 8; Section 5, Eqns 17, 29-31).

High gain k may be applied where x' Q_k x >= 0 (switch rule, Eqn 17). Because the form is
quadratic, this set is a double cone through the origin: if x is in it, so is c x for every
real c. Figure 8 shows its 2-D slice at int e = 0 in the (e, edot) plane; slices at
int e != 0 show the 3-D shape.

Since Q_k = K_k' B' P + P B K_k (Eqn 16) is the symmetric part of a rank-one matrix,

    x' Q_k x = 2 (K_k x) (B' P x),

so high gain is allowed exactly where the two scalars K_k x and B' P x have the same sign:
the sector is bounded by the two hyperplanes K_k x = 0 and B' P x = 0. In the slice at
int e = 0 of the paper's design these are the line e = 0 and the line edot = -e / 0.3242 s,
the "time to arrive" of Section 6.1.

The share of state space where high gain is allowed (Monte Carlo, quadrature and closed
form) is in :mod:`npid_lib.theory.sector_fraction`.

This module is numerical only (numpy); it draws nothing.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np

from .. import _checks
from .design import NPIDDesign, SectorLine

#: Default window of the (e, edot) slice: the experiments' 0.2 rad amplitude fits inside [rad].
E_RANGE = (-0.3, 0.3)
#: Default edot window [rad/s].
EDOT_RANGE = (-2.0, 2.0)


@dataclass(frozen=True)
class SectorSlice:
    """x' Q_k x on a grid of the (e, edot) plane at a fixed value of the other state.

    Attributes
    ----------
    e : (n_e,) ndarray
        Position error grid [rad].
    edot : (n_edot,) ndarray
        Velocity error grid [rad/s].
    value : (n_edot, n_e) ndarray
        x' Q_k x with the norm-1 Q_k (Eqn 34); rows follow ``edot``, columns ``e``.
    mask : (n_edot, n_e) ndarray of bool
        True where high gain is allowed, x' Q_k x >= 0 (Eqn 17).
    int_e : float
        Value of the sliced state [rad s for int e].
    slice_index : int or None
        State entry held at ``int_e`` (None for a two-state design).
    k : int
        High-gain term index.
    """

    e: np.ndarray
    edot: np.ndarray
    value: np.ndarray
    mask: np.ndarray
    int_e: float
    slice_index: int | None
    k: int

    @property
    def window_fraction(self) -> float:
        """Share of the plotted window's grid points where high gain is allowed (window-dependent)."""
        return float(self.mask.mean())


# ---------------------------------------------------------------------------- helpers
def other_index(design: NPIDDesign, slice_index: int | None = None) -> int | None:
    """The state entry that is neither edot nor e (int e for the paper), or ``slice_index``.

    Parameters
    ----------
    design : NPIDDesign
        Provides ``velocity_index``, ``position_index`` and ``n``.
    slice_index : int, optional
        Explicit choice; required when the design has more than three states.

    Returns
    -------
    int or None
        None for a two-state design (there is no third state to slice).
    """
    v, p = design.velocity_index, design.position_index
    if slice_index is not None:
        idx = _checks.index("slice_index", slice_index, design.n)
        if idx in (v, p):
            raise ValueError(
                f"slice_index: expected a state other than edot ({v}) and e ({p}), got {slice_index}"
            )
        return idx
    rest = [i for i in range(design.n) if i not in (v, p)]
    if not rest:
        return None
    if len(rest) > 1:
        raise ValueError(
            f"slice_index: the design has {design.n} states; say which of {rest} is sliced "
            "(the others are held at 0)"
        )
    return rest[0]


def slice_states(design: NPIDDesign, e, edot, int_e: float = 0.0, slice_index: int | None = None) -> np.ndarray:
    """Error states x~ with the given e and edot, the sliced state at ``int_e``, others 0.

    Parameters
    ----------
    design : NPIDDesign
        Gives the state layout (velocity_index, position_index).
    e : array_like
        Position error [rad].
    edot : array_like
        Velocity error [rad/s]; broadcast against ``e``.
    int_e : float
        Value of the sliced state (int e [rad s] for the paper's x~ = [edot, e, int e]).
    slice_index : int, optional
        See :func:`other_index`.

    Returns
    -------
    ndarray, shape broadcast(e, edot).shape + (n,)
    """
    e = _checks.finite_array("e", e)
    edot = _checks.finite_array("edot", edot)
    int_e = _checks.finite_scalar("int_e", int_e)
    idx = other_index(design, slice_index)
    if idx is None and int_e != 0.0:
        raise ValueError(f"int_e: a two-state design has no third state to slice; expected 0, got {int_e:g}")
    e, edot = np.broadcast_arrays(e, edot)
    x = np.zeros(e.shape + (design.n,))
    x[..., design.position_index] = e
    x[..., design.velocity_index] = edot
    if idx is not None:
        x[..., idx] = int_e
    return x


def _range(name: str, value) -> tuple[float, float]:
    arr = _checks.finite_array(name, value)
    if arr.shape != (2,) or not arr[0] < arr[1]:
        raise ValueError(f"{name}: expected (low, high) with low < high, got {value!r}")
    return float(arr[0]), float(arr[1])


def _num(value) -> tuple[int, int]:
    if _checks.is_integer(value):
        value = (value, value)
    try:
        n_e, n_d = (int(v) for v in value)
    except (TypeError, ValueError):
        raise ValueError(f"num: expected an integer or a pair (n_e, n_edot) of integers >= 2, got {value!r}") from None
    if n_e < 2 or n_d < 2:
        raise ValueError(f"num: expected grid sizes >= 2, got {value!r}")
    return n_e, n_d


# ---------------------------------------------------------------------------- Figure 8 slice
def sector_slice(
    design: NPIDDesign,
    int_e: float = 0.0,
    e_range: Sequence[float] = E_RANGE,
    edot_range: Sequence[float] = EDOT_RANGE,
    num=(301, 301),
    k: int = 0,
    slice_index: int | None = None,
) -> SectorSlice:
    """x' Q_k x and the high-gain mask on an (e, edot) grid at fixed int e (Figure 8).

    Parameters
    ----------
    design : NPIDDesign
        The NPID design; its norm-1 Q_k (Eqn 34) is used.
    int_e : float
        Value of the sliced state, int e [rad s]; Figure 8 is the slice int e = 0.
    e_range : (float, float)
        Window of e [rad].
    edot_range : (float, float)
        Window of edot [rad/s].
    num : int or (int, int)
        Grid points along e and edot.
    k : int
        High-gain term index (0 for K_1).
    slice_index : int, optional
        State held at ``int_e``; see :func:`other_index`.

    Returns
    -------
    SectorSlice
    """
    lo_e, hi_e = _range("e_range", e_range)
    lo_d, hi_d = _range("edot_range", edot_range)
    n_e, n_d = _num(num)
    e = np.linspace(lo_e, hi_e, n_e)
    edot = np.linspace(lo_d, hi_d, n_d)
    x = slice_states(design, e[None, :], edot[:, None], int_e, slice_index)
    value = design.sector_value(x, k)
    return SectorSlice(e, edot, value, value >= 0, float(int_e), other_index(design, slice_index), k)


def line_in_window(slope: float, e_range=E_RANGE, edot_range=EDOT_RANGE) -> tuple[np.ndarray, np.ndarray]:
    """End points of the line edot = slope * e clipped to the window.

    Parameters
    ----------
    slope : float
        d(edot)/d(e) [1/s].
    e_range, edot_range : (float, float)
        Window [rad], [rad/s]; it must contain the origin for the segment to be non-empty.

    Returns
    -------
    e, edot : (2,) ndarrays
        The segment's end points [rad], [rad/s] (NaN when the line misses the window).
    """
    slope = _checks.finite_scalar("slope", slope)
    lo_e, hi_e = _range("e_range", e_range)
    lo_d, hi_d = _range("edot_range", edot_range)
    # parametrise by e; clip the e-interval so that edot stays in its window
    lo, hi = lo_e, hi_e
    if slope != 0:
        a, b = sorted((lo_d / slope, hi_d / slope))
        lo, hi = max(lo, a), min(hi, b)
    elif not lo_d <= 0 <= hi_d:
        lo, hi = 1.0, 0.0
    if lo > hi:
        return np.full(2, np.nan), np.full(2, np.nan)
    e = np.array([lo, hi])
    return e, slope * e


def time_to_arrive_lines(design: NPIDDesign, k: int = 0) -> list[SectorLine]:
    """The sector's boundary lines in quadrants II and IV at int e = 0 (``NPIDDesign.sector_lines``)."""
    return design.sector_lines(k)


def e_axis_is_boundary(design: NPIDDesign, k: int = 0) -> bool:
    """True when the line e = 0 bounds the slice int e = 0: the edot^2 coefficient of Q_k is zero.

    With K_k = [0, kp, 0] (stiffness only) Q_k[v, v] = 2 (P B)_v K_k[v] = 0, and the
    sector's other boundary is the edot axis e = 0 (the plane K_k x = 0).
    """
    q = design.switching_matrix(k)
    v = design.velocity_index
    return bool(abs(q[v, v]) <= 1e-12 * max(np.abs(q).max(), 1e-300))


def rest_axis_in_sector(design: NPIDDesign, k: int = 0) -> bool:
    """Section 5: are the states {edot = 0, e != 0, others 0} in the high-gain sector?

    x' Q_k x = Q_k[p, p] e^2 there, so the answer is Q_k[p, p] > 0. For K_k along C
    (K_k = kp C, kp > 0) this is Proposition 3's test C P B > 0 (Eqn 31).
    """
    q = design.switching_matrix(k)
    p = design.position_index
    return bool(q[p, p] > 0)
