"""Share of state space where high gain is allowed, x' Q_k x >= 0 (Section 6.1, Figure 8; Eqns 16-17).

The allowed set is a double cone through the origin (:mod:`npid_lib.theory.sectors`), so its
share of state space is the share of directions, i.e. of the unit sphere, on which
x' Q_k x = 2 (K_k x)(B' P x) >= 0 (Eqn 16). Three independent ways to compute it are given
here:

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
from .design import NPIDDesign

#: Default Monte Carlo sample size and seed of :func:`fraction_monte_carlo`.
MC_SAMPLES = 200_000
MC_SEED = 0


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


def _scaled_form(design: NPIDDesign, k: int, scale, indices) -> tuple[np.ndarray, np.ndarray]:
    """(Q in z-coordinates restricted to ``indices``, the index array)."""
    q = design.switching_matrix(k)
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
    _checks.integer("n_samples", n_samples, minimum=100)
    _checks.integer("seed", seed, expected="an integer seed")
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
    _checks.integer("n_z", n_z, minimum=4)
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
