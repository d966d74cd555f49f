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

Fraction of state space. The allowed set is a cone, so its share of state space is the
share of directions, i.e. of the unit sphere, on which x' Q_k x >= 0. Three independent
ways to compute it are given here:

* :func:`fraction_monte_carlo` - uniformly distributed unit vectors (normalised Gaussian
  samples) with a fixed seed; the result carries its binomial standard error
  sqrt(p (1 - p) / N).
* :func:`fraction_quadrature` - a deterministic quadrature in spherical coordinates for
  n = 3: each ring z = cos(theta) is done exactly in phi (the form is a trigonometric
  polynomial there), the rings by the midpoint rule in theta; n = 2 is exact.
* :func:`fraction_exact` - for u = P B and v = K_k' the two signs agree on a share
  1 - angle(u, v) / pi of the unit sphere, in any dimension (the classical identity used
  in hyperplane rounding: a random hyperplane separates u and v with probability
  angle / pi).

The fraction is not invariant under a change of the state's units: measuring int e in
other units (or time in ms) rescales the coordinates and changes the share of directions,
though not the set itself. Every fraction function therefore takes ``scale``: the
directions are drawn uniformly in z with x_i = scale_i z_i.

This module is numerical only (numpy); it draws nothing.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from .. import _checks
from .design import NPIDDesign, SectorLine

#: Default window of the (e, edot) slice: the experiments' 0.2 rad amplitude fits inside [rad].
E_RANGE = (-0.3, 0.3)
#: Default edot window [rad/s].
EDOT_RANGE = (-2.0, 2.0)
#: Default Monte Carlo sample size and seed of :func:`fraction_monte_carlo`.
MC_SAMPLES = 200_000
MC_SEED = 0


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


@dataclass(frozen=True)
class FractionEstimate:
    """A share of directions on the unit sphere where x' Q_k x >= 0, with how it was computed."""

    value: float  #: the fraction, in [0, 1]
    stderr: float  #: standard error (0 for deterministic methods)
    method: str  #: one-line description, including sample size or grid
    n_points: int  #: samples or quadrature nodes used

    def describe(self) -> str:
        """'0.9003 +- 0.0007 (Monte Carlo, ...)' for printing in notebooks and dashboards."""
        if self.stderr > 0:
            return f"{self.value:.4f} +- {self.stderr:.4f} ({self.method})"
        return f"{self.value:.4f} ({self.method})"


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
    if isinstance(value, (int, np.integer)) and not isinstance(value, bool):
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
    q = design._q(k)
    v = design.velocity_index
    return bool(abs(q[v, v]) <= 1e-12 * max(np.abs(q).max(), 1e-300))


def rest_axis_in_sector(design: NPIDDesign, k: int = 0) -> bool:
    """Section 5: are the states {edot = 0, e != 0, others 0} in the high-gain sector?

    x' Q_k x = Q_k[p, p] e^2 there, so the answer is Q_k[p, p] > 0. For K_k along C
    (K_k = kp C, kp > 0) this is Proposition 3's test C P B > 0 (Eqn 31).
    """
    q = design._q(k)
    p = design.position_index
    return bool(q[p, p] > 0)


# ---------------------------------------------------------------------------- fraction of state space
def _scaled_form(design: NPIDDesign, k: int, scale, indices) -> tuple[np.ndarray, np.ndarray]:
    """(Q in z-coordinates restricted to ``indices``, the index array)."""
    q = design._q(k)
    n = design.n
    if indices is None:
        idx = np.arange(n)
    else:
        idx = np.array([_checks.index("indices", i, n) for i in indices], dtype=int)
        if len(idx) < 1 or len(set(idx.tolist())) != len(idx):
            raise ValueError(f"indices: expected distinct state indices, got {indices!r}")
    if scale is None:
        s = np.ones(n)
    else:
        s = _checks.finite_array("scale", scale)
        if s.shape != (n,) or np.any(s <= 0):
            raise ValueError(f"scale: expected {n} positive state units, got {scale!r}")
    S = np.diag(s[idx])
    return S @ q[np.ix_(idx, idx)] @ S, idx


def fraction_monte_carlo(
    design: NPIDDesign,
    k: int = 0,
    n_samples: int = MC_SAMPLES,
    seed: int = MC_SEED,
    scale=None,
    indices: Sequence[int] | None = None,
) -> FractionEstimate:
    """Share of directions with x' Q_k x >= 0 by Monte Carlo over uniform unit vectors.

    Unit vectors z = g / ||g||, g ~ N(0, I), are uniform on the sphere; x_i = scale_i z_i.

    Parameters
    ----------
    design : NPIDDesign
    k : int
        High-gain term index.
    n_samples : int
        Number of unit vectors N; the standard error is sqrt(p (1 - p) / N).
    seed : int
        Seed of ``numpy.random.default_rng``.
    scale : (n,) array_like, optional
        Positive unit of each state coordinate (default 1 in rad/s, rad, rad s).
    indices : sequence of int, optional
        Restrict to the subspace of these states (others 0); e.g. (velocity, position)
        for the directions of the int e = 0 plane.

    Returns
    -------
    FractionEstimate
    """
    if isinstance(n_samples, bool) or not isinstance(n_samples, (int, np.integer)) or n_samples < 100:
        raise ValueError(f"n_samples: expected an integer >= 100, got {n_samples!r}")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
        raise ValueError(f"seed: expected an integer seed, got {seed!r}")
    q, idx = _scaled_form(design, k, scale, indices)
    rng = np.random.default_rng(int(seed))
    g = rng.standard_normal((int(n_samples), len(idx)))
    z = g / np.linalg.norm(g, axis=1, keepdims=True)
    p = float(np.mean(np.einsum("ni,ij,nj->n", z, q, z) >= 0))
    se = math.sqrt(max(p * (1 - p), 0.0) / n_samples)
    return FractionEstimate(
        p, se, f"Monte Carlo, N = {n_samples} uniform unit vectors, seed {seed}", int(n_samples)
    )


def _ring_fraction(a0: float, a1: float, b1: float, a2: float, b2: float) -> float:
    """Share of phi in [0, 2 pi) where a0 + a1 cos phi + b1 sin phi + a2 cos 2phi + b2 sin 2phi >= 0.

    The crossings are the unit-circle roots w = exp(i phi) of the degree-4 polynomial
    w^2 f(phi); the sign is tested between consecutive crossings.
    """
    coeffs = np.array([(a2 - 1j * b2) / 2, (a1 - 1j * b1) / 2, a0, (a1 + 1j * b1) / 2, (a2 + 1j * b2) / 2])
    scale = np.abs(coeffs).max()
    if scale == 0:
        return 1.0  # the form vanishes on the whole ring: x' Q x >= 0 holds
    nz = np.flatnonzero(np.abs(coeffs) > 1e-14 * scale)
    roots = np.roots(coeffs[nz[0]:nz[-1] + 1]) if nz[-1] > nz[0] else np.array([])
    on_circle = roots[np.abs(np.abs(roots) - 1) < 1e-6]
    angles = np.sort(np.mod(np.angle(on_circle), 2 * np.pi))

    def f(phi):
        return a0 + a1 * np.cos(phi) + b1 * np.sin(phi) + a2 * np.cos(2 * phi) + b2 * np.sin(2 * phi)

    if angles.size == 0:
        return 1.0 if f(0.0) >= 0 else 0.0
    edges = np.append(angles, angles[0] + 2 * np.pi)
    widths = np.diff(edges)
    mids = edges[:-1] + widths / 2
    return float(widths[f(mids) >= 0].sum() / (2 * np.pi))


def fraction_quadrature(
    design: NPIDDesign,
    k: int = 0,
    n_z: int = 2000,
    scale=None,
    indices: Sequence[int] | None = None,
) -> FractionEstimate:
    """Share of directions with x' Q_k x >= 0 by a deterministic quadrature in spherical coordinates.

    For three coordinates x = (sin(theta) cos(phi), sin(theta) sin(phi), cos(theta)). On each
    ring of constant z = cos(theta), x' Q x is a trigonometric polynomial of degree 2 in phi,
    so the share of the ring where it is >= 0 is found exactly from its (at most four)
    crossings, the unit-circle roots of a quartic. The rings are integrated over theta by the
    midpoint rule with area weights sin(theta), normalised by their sum; uniform steps in theta
    resolve the poles, where the ring's share can change within a very small cap (for the
    paper's design it drops to 1/2 within |theta| < 0.01 of the int e axis). For two
    coordinates the single circle is done exactly. This uses only the matrix Q_k, not the
    rank-two structure that :func:`fraction_exact` relies on.

    Parameters
    ----------
    design : NPIDDesign
    k : int
        High-gain term index.
    n_z : int
        Number of rings (midpoint nodes in theta).
    scale : (n,) array_like, optional
        State units, as in :func:`fraction_monte_carlo`.
    indices : sequence of int, optional
        Two or three state indices (required when the design has more than three states).

    Returns
    -------
    FractionEstimate
    """
    if isinstance(n_z, bool) or not isinstance(n_z, (int, np.integer)) or n_z < 4:
        raise ValueError(f"n_z: expected an integer >= 4, got {n_z!r}")
    q, idx = _scaled_form(design, k, scale, indices)
    m = len(idx)
    if m == 2:
        # x = (cos phi, sin phi): q00 cos^2 + 2 q01 cos sin + q11 sin^2
        frac = _ring_fraction((q[0, 0] + q[1, 1]) / 2, 0.0, 0.0, (q[0, 0] - q[1, 1]) / 2, q[0, 1])
        return FractionEstimate(frac, 0.0, "exact crossings on the unit circle", 1)
    if m != 3:
        raise ValueError(f"indices: the quadrature covers 2 or 3 coordinates, got {m}; use Monte Carlo")
    theta = (np.arange(n_z) + 0.5) * (np.pi / n_z)
    weights = np.sin(theta)
    total = 0.0
    for th, w in zip(theta, weights):
        st, ct = np.sin(th), np.cos(th)
        s2, c2, sc = st * st, ct * ct, st * ct
        total += w * _ring_fraction(
            s2 * (q[0, 0] + q[1, 1]) / 2 + q[2, 2] * c2,
            2 * q[0, 2] * sc,
            2 * q[1, 2] * sc,
            s2 * (q[0, 0] - q[1, 1]) / 2,
            s2 * q[0, 1],
        )
    return FractionEstimate(
        total / weights.sum(), 0.0,
        f"rings exact in phi, midpoint rule in theta over {n_z} rings (weights sin theta)", int(n_z),
    )


def fraction_exact(design: NPIDDesign, k: int = 0, scale=None, indices: Sequence[int] | None = None) -> FractionEstimate:
    """Share of directions with x' Q_k x >= 0 in closed form: 1 - angle(P B, K_k') / pi.

    x' Q_k x = 2 (K_k x)(B' P x) (Eqn 16), and for a uniform direction z the signs of u.z and
    v.z differ with probability angle(u, v) / pi (a random hyperplane through the origin
    separates u and v). In scaled coordinates u = S P B and v = S K_k'. When either vector
    vanishes on the chosen subspace the form is identically 0 there and the fraction is 1.

    Parameters
    ----------
    design : NPIDDesign
    k : int
        High-gain term index.
    scale : (n,) array_like, optional
        State units, as in :func:`fraction_monte_carlo`.
    indices : sequence of int, optional
        Restrict to these states.

    Returns
    -------
    FractionEstimate
    """
    _, idx = _scaled_form(design, k, scale, indices)  # validates k, scale and indices
    s = np.ones(design.n) if scale is None else np.asarray(scale, dtype=float)
    u = (s * (design.P @ design.B).ravel())[idx]
    v = (s * design.K_high[k].ravel())[idx]
    nu, nv = np.linalg.norm(u), np.linalg.norm(v)
    if nu == 0 or nv == 0:
        return FractionEstimate(1.0, 0.0, "exact: the form vanishes on this subspace", 0)
    cos = float(np.clip(u @ v / (nu * nv), -1.0, 1.0))
    return FractionEstimate(
        1.0 - math.acos(cos) / math.pi, 0.0, "exact, 1 - angle(P B, K1') / pi", 0
    )
