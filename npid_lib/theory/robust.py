"""Theorem 1 over Table 1's uncertainty: the vertex check and a robust P by an LMI (beyond the paper).

Table 1 gives a0 = 2.36 +- 0.15 1/s and b0 = 5.89 +- 0.3 rad/(V s) as 90 % confidence ranges,
but Section 6 proves Theorem 1 with the P of the nominal plant only. For a plant theta = (a0, b0)
of the model of Eqns (32)-(33) the closed loop of the low-gain PID is (Eqn 12)

    A_L(theta) = A(a0) - B(b) K0 = [[-a0 - b kd, -b kp, -b ki], [1, 0, 0], [0, 1, 0]],  b = a0 b0,

affine in (a0, b) and, through b = a0 b0, bilinear (affine in each of a0 and b0 separately:
multi-affine) in (a0, b0). Friction does not enter A_L: it is a nonlinearity at the plant's
input in the simulation (:mod:`npid_lib.servo.plant`), not part of the linear model of
Theorem 1, whose conclusion (global asymptotic stability) is not claimed for the plant with
Coulomb friction; only a Theorem 2-style boundedness carries over. Table 1's ranges of the
position and tachometer sensitivities are ignored here (under 0.3 %). For a fixed P,

    Q_L(theta) = -(A_L(theta)' P + P A_L(theta))                                (Eqn 13)

is then multi-affine in (a0, b0), so for every x the number x' Q_L(theta) x is affine in a0 with
b0 held and in b0 with a0 held: over a box its minimum sits at a vertex. Hence

    min over the box of lambda_min(Q_L(theta)) = min over the 4 vertices of lambda_min(Q_L(v)),

and P proves Theorem 1 for every plant of the box iff Q_L(v) is positive definite at the box's
four vertices (:func:`vertex_check`). (In the coordinates (a0, b) A_L is affine; the box's image
there is a trapezoid, the convex hull of the four vertex images (its edges b = a0 b0_min and
b = a0 b0_max are straight lines), and the same follows from the convexity of the cone of
positive definite matrices.) The vertex result is about the definiteness of a matrix affine in
each parameter; it does not carry over to the eigenvalues, or the Hurwitz stability, of A_L.

The switch rule survives any change of the box's plants: B(theta) = b e_1 with b > 0, so
Q_k1(theta) = K1' B' P + P B K1 = (b / b_nominal) Q_k1(nominal) (Eqn 16), with b = a0 b0
changing with both parameters. The sign of
x' Q_k1 x, hence the sector where Eqn (17) allows high gain, does not depend on (a0, b0), and the
controller's Q_k1 (scaled to norm 1, Eqn 34) is the same matrix for every plant. Only Q_L can
fail, and it does: the paper's P (Q_L = I at the nominal plant) leaves Q_L indefinite at three
of the box's four vertices.

Two robust designs, both solved by cvxpy with Clarabel (or SCS) and both checked again with
numpy eigenvalues at the vertices (not the solver's word):

* :func:`robust_lmi`: a P with Q_L(v) >= margin I at every vertex, the one closest to
  (a multiple of) the paper's P in the Frobenius norm by default. This is one arbitrary choice
  among the feasible P: the Frobenius norm is dominated by P_33 (about 57), and it leaves the
  small first column P e_1, which alone sets Q_k1, C P B and the sector, free to turn.
* :func:`robust_max_share`: of the P with Q_L(v) >= margin I at every vertex, one with the
  largest share of state space where Eqn (17) allows high gain. That share is
  1 - angle(P B, K1') / pi (:func:`~npid_lib.theory.sector_fraction.fraction_exact`), and with
  B = b e_1, b > 0, it depends on P only through the angle between p = P e_1 and k = K1' / |K1|.
  For phi in [0, pi/2], angle(p, k) <= phi iff cos(phi) |p| <= k.p: a second-order cone in
  the entries of P. So each sublevel set {angle <= phi} of the feasible set is convex (the
  problem is quasi-convex) and the smallest feasible phi is found by bisection on phi, one
  convex feasibility problem per step. The smallest angle is approached only as P grows without
  bound (Q_L(v) = margin I becomes negligible beside P), so the design backs off by
  :data:`MAX_SHARE_BACKOFF` of share from that supremum and, at that angle, takes the P of least
  trace; it is then homogeneous in the margin (P(mu) = mu P(1)): the margin only fixes the scale.

The result is returned as an :class:`~npid_lib.theory.design.NPIDDesign` of the nominal plant
whose Q_L is -(A_L' P + P A_L) at the nominal plant (the Lyapunov equation (13) then returns the
same P), so every tool of the nominal design (sectors, C P B, sector fraction, the controller's
Q_k1) applies to it unchanged.

This module is numerical only (numpy, scipy and cvxpy); it draws nothing.
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np

from .. import _checks
from ..paper import srv02b
from .design import NPIDDesign, paper_design
from .sector_fraction import fraction_exact

#: Two-sided 90 % point of the standard normal: Table 1's +- ranges read as +- 1.645 sigma.
Z90 = 1.6448536269514722
#: Objectives of :func:`robust_lmi`.
LMI_OBJECTIVES = ("nominal", "trace")
#: SDP solvers :func:`robust_lmi` may use (both pinned in environment.txt).
LMI_SOLVERS = ("CLARABEL", "SCS")
#: Their tolerances: SCS (first order) is asked for 1e-9 instead of its default 1e-4.
_SOLVER_OPTIONS = {"CLARABEL": {}, "SCS": {"eps_abs": 1e-9, "eps_rel": 1e-9, "max_iters": 200_000}}
#: Default LMI margin: Q_L(v) >= 1 I at every vertex, the paper's Q_L = I at its one plant.
LMI_MARGIN = 1.0
#: Share of state space :func:`robust_max_share` gives up from the supremum, so that P stays finite [1].
MAX_SHARE_BACKOFF = 1e-3
#: Tolerance of :func:`robust_max_share`'s bisection on the angle [rad].
ANGLE_TOL = 1e-7


@dataclass(frozen=True)
class UncertaintyBox:
    """A box of plants a0 in [a0 -+ da0], b0 in [b0 -+ db0] of Eqn (32).

    Parameters
    ----------
    a0, da0 : float
        Centre and half-width of the motor pole [1/s] (Table 1: 2.36, 0.15).
    b0, db0 : float
        Centre and half-width of the velocity gain [rad/(V s)] (Table 1: 5.89, 0.3).
    """

    a0: float = srv02b.TABLE1.a0.value
    da0: float = srv02b.TABLE1.a0.uncertainty
    b0: float = srv02b.TABLE1.b0.value
    db0: float = srv02b.TABLE1.b0.uncertainty

    def __post_init__(self) -> None:
        for name in ("a0", "b0"):
            _checks.positive(name, getattr(self, name))
        for name in ("da0", "db0"):
            _checks.nonnegative(name, getattr(self, name))
        if self.da0 >= self.a0 or self.db0 >= self.b0:
            raise ValueError(f"da0, db0: expected a box of positive a0 and b0, got a0 = {self.a0:g} +- {self.da0:g}, "
                             f"b0 = {self.b0:g} +- {self.db0:g}")

    def scaled(self, rho: float) -> "UncertaintyBox":
        """The box with both half-widths times ``rho`` >= 0 (rho = 1: this box)."""
        rho = _checks.nonnegative("rho", rho)
        return UncertaintyBox(self.a0, rho * self.da0, self.b0, rho * self.db0)

    def vertices(self) -> np.ndarray:
        """The four corners [a0, b0], shape (4, 2), in the order (-,-), (-,+), (+,-), (+,+)."""
        return np.array([[self.a0 + sa * self.da0, self.b0 + sb * self.db0] for sa in (-1, 1) for sb in (-1, 1)])

    def contains(self, a0, b0) -> np.ndarray:
        """True where (a0, b0) lies in the closed box."""
        a0, b0 = np.asarray(a0, dtype=float), np.asarray(b0, dtype=float)
        return (np.abs(a0 - self.a0) <= self.da0 * (1 + 1e-12)) & (np.abs(b0 - self.b0) <= self.db0 * (1 + 1e-12))


#: Table 1's 90 % ranges of a0 and b0.
TABLE1_BOX = UncertaintyBox()


def closed_loop_matrix(a0, b0, K0=srv02b.K0_PRINTED) -> np.ndarray:
    """A_L(theta) = A(a0) - B(a0 b0) K0 of Eqns (12), (33) for one plant or many.

    Parameters
    ----------
    a0 : float or (N,) array_like
        Motor pole [1/s].
    b0 : float or (N,) array_like
        Velocity gain [rad/(V s)]; the input gain is b = a0 b0 [rad/(V s^2)].
    K0 : (3,) array_like
        Low-gain PID [kd, kp, ki] (default the printed [2.778, 33.33, 100]).

    Returns
    -------
    (..., 3, 3) ndarray
    """
    a0 = np.asarray(_checks.finite_array("a0", a0), dtype=float)
    b0 = np.asarray(_checks.finite_array("b0", b0), dtype=float)
    K0 = _checks.row("K0", K0, 3).ravel()
    a0, b0 = np.broadcast_arrays(a0, b0)
    b = a0 * b0
    out = np.zeros(a0.shape + (3, 3))
    out[..., 0, 0] = -a0 - b * K0[0]
    out[..., 0, 1] = -b * K0[1]
    out[..., 0, 2] = -b * K0[2]
    out[..., 1, 0] = 1.0
    out[..., 2, 1] = 1.0
    return out


def lyapunov_margin(P, a0, b0, K0=srv02b.K0_PRINTED) -> np.ndarray:
    """lambda_min of Q_L(theta) = -(A_L' P + P A_L) (Eqn 13) for one plant or many.

    Positive: P proves Theorem 1 for that plant (Vdot <= -x' Q_L x < 0 under the switch rule).

    Parameters
    ----------
    P : (3, 3) array_like
        Symmetric Lyapunov matrix.
    a0, b0, K0
        As for :func:`closed_loop_matrix`.

    Returns
    -------
    ndarray of the broadcast shape of a0 and b0
    """
    P = _checks.square_matrix("P", P, 3)
    if not np.allclose(P, P.T, rtol=1e-10, atol=1e-12 * np.abs(P).max()):
        raise ValueError("P: expected a symmetric matrix, got one with P != P^T")
    A_L = closed_loop_matrix(a0, b0, K0)
    Q = -(np.swapaxes(A_L, -1, -2) @ P + P @ A_L)
    return np.linalg.eigvalsh(Q)[..., 0]


def certified(P, a0, b0, K0=srv02b.K0_PRINTED) -> np.ndarray:
    """True where P proves Theorem 1 for the plant (a0, b0): Q_L(theta) positive definite."""
    return lyapunov_margin(P, a0, b0, K0) > 0


@dataclass(frozen=True)
class VertexCheck:
    """Q_L at the vertices of a box: does one P prove Theorem 1 on the whole box?

    Attributes
    ----------
    vertices : (4, 2) ndarray
        The corners [a0, b0] checked [1/s, rad/(V s)].
    min_eigenvalues : (4,) ndarray
        lambda_min(Q_L(v)) at each.
    """

    vertices: np.ndarray
    min_eigenvalues: np.ndarray

    @property
    def certified_count(self) -> int:
        """Vertices at which Q_L is positive definite."""
        return int(np.sum(self.min_eigenvalues > 0))

    @property
    def certifies_box(self) -> bool:
        """True iff Q_L is positive definite at every vertex, hence (multi-affinity) on the whole box."""
        return bool(np.all(self.min_eigenvalues > 0))

    @property
    def box_margin(self) -> float:
        """min over the box of lambda_min(Q_L(theta)): the smallest vertex value."""
        return float(self.min_eigenvalues.min())


def _check_box(box) -> None:
    if not isinstance(box, UncertaintyBox):
        raise ValueError(f"box: expected an UncertaintyBox, got {type(box).__name__}")


def _check_solver(solver) -> None:
    if solver not in LMI_SOLVERS:
        raise ValueError(f"solver: expected one of {LMI_SOLVERS}, got {solver!r}")


def vertex_check(P, box: UncertaintyBox = TABLE1_BOX, K0=srv02b.K0_PRINTED) -> VertexCheck:
    """The exact box test: lambda_min(Q_L) at the four vertices of ``box`` (see the module docstring)."""
    _check_box(box)
    v = box.vertices()
    return VertexCheck(v, lyapunov_margin(P, v[:, 0], v[:, 1], K0))


def certified_scale(P, box: UncertaintyBox = TABLE1_BOX, K0=srv02b.K0_PRINTED, rho_max: float = 64.0,
                    tol: float = 1e-6) -> float:
    """Largest rho for which P proves Theorem 1 on ``box.scaled(rho)`` (bisection on the vertex check).

    Boxes about one centre are nested, so the set of certified rho is an interval [0, rho*).
    Returns 0 when the centre itself is not certified and ``rho_max`` when the box of that
    scale still is.
    """
    _check_box(box)
    rho_max = _checks.positive("rho_max", rho_max)
    tol = _checks.positive("tol", tol)
    if not vertex_check(P, box.scaled(0.0), K0).certifies_box:
        return 0.0
    lim = min(rho_max, (1 - 1e-9) * min(box.a0 / box.da0 if box.da0 else math.inf,
                                        box.b0 / box.db0 if box.db0 else math.inf))
    if vertex_check(P, box.scaled(lim), K0).certifies_box:
        return float(lim)
    lo, hi = 0.0, lim
    while hi - lo > tol * max(1.0, hi):
        mid = 0.5 * (lo + hi)
        if vertex_check(P, box.scaled(mid), K0).certifies_box:
            lo = mid
        else:
            hi = mid
    return float(lo)


class InfeasibleLMIError(ValueError):
    """No common P makes Q_L positive definite at every vertex of the box (or the solver failed)."""


@dataclass(frozen=True)
class RobustDesign:
    """A P proving Theorem 1 on a whole box of plants, found by the LMI of :func:`robust_lmi`.

    Attributes
    ----------
    P : (3, 3) ndarray
        The robust Lyapunov matrix (symmetric, positive definite).
    box : UncertaintyBox
        The box it was designed for.
    check : VertexCheck
        lambda_min(Q_L(v)) at the vertices, recomputed with numpy (not the solver's word).
    design : NPIDDesign
        The nominal plant's design with Q_L = -(A_L' P + P A_L) there: its P is this P.
    objective, solver, status : str
        What was optimised ("nominal", "trace" or "max_share"), which SDP solver and what it
        reported (for "max_share", on the final least-trace problem).
    margin : float
        The LMI's Q_L(v) >= margin I.
    share_bound : float
        For "max_share": the supremum of the high-gain share over the feasible P, found by
        bisection (the design's own share is :data:`MAX_SHARE_BACKOFF` below it); else nan.
    """

    P: np.ndarray
    box: UncertaintyBox
    check: VertexCheck
    design: NPIDDesign
    objective: str
    solver: str
    status: str
    margin: float
    share_bound: float = math.nan

    @property
    def certifies_box(self) -> bool:
        """The vertex check passes (computed here, independently of the solver)."""
        return self.check.certifies_box


def robust_lmi(box: UncertaintyBox = TABLE1_BOX, K0=srv02b.K0_PRINTED, K1=srv02b.K1, margin: float = LMI_MARGIN,
               objective: str = "nominal", solver: str = "CLARABEL", target_scale: float | None = None) -> RobustDesign:
    """A P with A_L(v)' P + P A_L(v) <= -margin I at every vertex v of ``box`` (an LMI; cvxpy).

    Feasibility of the four vertex LMIs is exactly "one quadratic Lyapunov function proves
    Theorem 1 for every plant of the box" (see the module docstring). Feasibility is homogeneous
    in P, so for it ``margin`` only fixes the scale (margin 1 is the paper's normalisation,
    Q_L = I at its one plant). The design is not: of the feasible P the objective picks

    * ``"nominal"`` (default): the P closest to ``target_scale`` times the paper's,
      minimising ||P - target_scale P_paper||_F. With the default target_scale = margin the
      result is margin times that of margin 1; with a fixed target (say target_scale = 1 and
      margin 0.5) the ratio margin / target_scale changes the design and its cost, so this
      "closest" design, and what it costs, depend on an arbitrary normalisation;
    * ``"trace"``: the smallest, minimising trace(P) (homogeneous in margin).

    For the design that maximises the high-gain share see :func:`robust_max_share`.

    Parameters
    ----------
    box : UncertaintyBox
        Plants to cover (default Table 1's 90 % ranges).
    K0, K1 : (3,) array_like
        Low-gain PID and high-gain direction (the paper's).
    margin : float
        Q_L(v) >= margin I, > 0.
    objective : {"nominal", "trace"}
    solver : {"CLARABEL", "SCS"}
    target_scale : float, optional
        The "nominal" objective's target is target_scale P_paper, > 0 (default: margin).

    Returns
    -------
    RobustDesign

    Raises
    ------
    InfeasibleLMIError
        (a ``ValueError``) when the solver finds the LMI infeasible or fails, or when its P does
        not pass the vertex check recomputed here.
    """
    import cvxpy as cp

    _check_box(box)
    margin = _checks.positive("margin", margin)
    if objective not in LMI_OBJECTIVES:
        raise ValueError(f"objective: expected one of {LMI_OBJECTIVES}, got {objective!r}")
    _check_solver(solver)
    target_scale = margin if target_scale is None else _checks.positive("target_scale", target_scale)
    K0 = _checks.row("K0", K0, 3).ravel()
    nominal = paper_design(K0=K0, K_high=(K1,))
    P, constraints = _vertex_lmi(box, K0, margin)
    goal = cp.norm(P - target_scale * nominal.P, "fro") if objective == "nominal" else cp.trace(P)
    problem = cp.Problem(cp.Minimize(goal), constraints)
    _solve(problem, solver)
    if problem.status not in (cp.OPTIMAL, cp.OPTIMAL_INACCURATE) or P.value is None:
        raise InfeasibleLMIError(
            f"box: no P makes Q_L >= {margin:g} I at every vertex of a0 = {box.a0:g} +- {box.da0:g}, "
            f"b0 = {box.b0:g} +- {box.db0:g} ({solver}: {problem.status}); shrink the box")
    return _checked_design(P.value, box, K0, K1, objective, solver, str(problem.status), margin)


def _vertex_lmi(box: UncertaintyBox, K0: np.ndarray, margin: float):
    """The cvxpy variable P and the constraints P >= 0, -(A_L(v)' P + P A_L(v)) >= margin I at each vertex.

    (P >= 0 with Q_L(v) > 0 forces P > 0: if P x = 0 then x' Q_L(v) x = -2 (P x)' A_L(v) x = 0,
    so x = 0.)
    """
    import cvxpy as cp

    v = box.vertices()
    A_Ls = closed_loop_matrix(v[:, 0], v[:, 1], K0)
    P = cp.Variable((3, 3), symmetric=True)
    return P, [P >> 0] + [-(A.T @ P + P @ A) >> margin * np.eye(3) for A in A_Ls]


def _solve(problem, solver: str) -> None:
    """Solve with ``solver`` and its tolerances; a solver failure is an :class:`InfeasibleLMIError`."""
    import cvxpy as cp

    try:
        with warnings.catch_warnings():  # "solution may be inaccurate": the vertex check decides
            warnings.simplefilter("ignore", UserWarning)
            problem.solve(solver=getattr(cp, solver), **_SOLVER_OPTIONS[solver])
    except cp.error.SolverError as exc:
        raise InfeasibleLMIError(f"solver: {solver} failed on the vertex LMI ({exc})") from None


def _checked_design(P_value, box, K0, K1, objective, solver, status, margin, share_bound=math.nan) -> RobustDesign:
    """The solver's P, symmetrised, after the vertex check recomputed with numpy, as a RobustDesign."""
    Pv = 0.5 * (P_value + P_value.T)
    check = vertex_check(Pv, box, K0)
    if not check.certifies_box or np.linalg.eigvalsh(Pv).min() <= 0:
        raise InfeasibleLMIError(f"box: {solver}'s P ({status}) fails the vertex check recomputed with "
                                 f"numpy (lambda_min(Q_L) {check.box_margin:.3g}); try the other solver")
    A, B, C = srv02b.state_matrices()
    A_L = A - B @ K0.reshape(1, -1)
    Q_L = -(A_L.T @ Pv + Pv @ A_L)
    design = NPIDDesign(A, B, C, K0, [K1], 0.5 * (Q_L + Q_L.T))
    return RobustDesign(Pv, box, check, design, objective, solver, status, margin, share_bound)


def high_gain_share(P, K1=srv02b.K1) -> float:
    """1 - angle(P e_1, K1') / pi: the share of directions where Eqn (17) allows high gain.

    For B = b e_1 with b > 0 (every plant of the family) P B is b P e_1, so the angle, hence the
    share, does not depend on b (:func:`~npid_lib.theory.sector_fraction.fraction_exact`).
    """
    P = _checks.square_matrix("P", P, 3)
    k = _checks.row("K1", K1, 3).ravel()
    p = P[:, 0]
    cos = float(p @ k / (np.linalg.norm(p) * np.linalg.norm(k)))
    return 1.0 - math.acos(min(1.0, max(-1.0, cos))) / math.pi


def robust_max_share(box: UncertaintyBox = TABLE1_BOX, K0=srv02b.K0_PRINTED, K1=srv02b.K1,
                     margin: float = LMI_MARGIN, backoff: float = MAX_SHARE_BACKOFF,
                     solver: str = "CLARABEL", angle_tol: float = ANGLE_TOL) -> RobustDesign:
    """Of the P with Q_L(v) >= margin I at every vertex of ``box``, one with the largest high-gain share.

    The share is 1 - phi / pi with phi = angle(P e_1, K1') (:func:`high_gain_share`). For
    phi <= pi / 2, "angle <= phi" is the second-order cone cos(phi) ||P e_1|| <= k.(P e_1),
    k = K1' / |K1|, so the problem is quasi-convex: bisect on phi, each step a convex
    feasibility problem (the vertex LMI plus that cone). The bisection's smallest feasible phi
    gives :attr:`RobustDesign.share_bound` (the supremum, to ``angle_tol``); it is approached only
    as P grows without bound, so the design takes phi = phi_min + ``backoff`` pi and, at that
    angle, the P of least trace (homogeneous in ``margin``).

    Parameters
    ----------
    box, K0, K1, margin, solver
        As for :func:`robust_lmi`.
    backoff : float
        Share given up from the supremum, in (0, 0.5) [1] (default 1e-3).
    angle_tol : float
        Bisection tolerance on phi [rad], > 0.

    Returns
    -------
    RobustDesign
        With ``objective = "max_share"`` and ``share_bound`` the supremum found.

    Raises
    ------
    InfeasibleLMIError
        When the vertex LMI is infeasible, when no feasible P has a share >= 1/2 (the cone form
        needs phi <= pi / 2), or when the solver's P fails the vertex check recomputed here.
    """
    import cvxpy as cp

    _check_box(box)
    margin = _checks.positive("margin", margin)
    backoff = _checks.positive("backoff", backoff)
    if backoff >= 0.5:
        raise ValueError(f"backoff: expected a share below 0.5, got {backoff:g}")
    angle_tol = _checks.positive("angle_tol", angle_tol)
    _check_solver(solver)
    K0 = _checks.row("K0", K0, 3).ravel()
    k = _checks.row("K1", K1, 3).ravel()
    k = k / np.linalg.norm(k)
    P, lmi = _vertex_lmi(box, K0, margin)
    cos_phi = cp.Parameter(nonneg=True)
    cone = [cos_phi * cp.norm(P[:, 0]) <= k @ P[:, 0]]
    feasibility = cp.Problem(cp.Minimize(0), lmi + cone)

    def feasible(phi: float) -> bool:
        cos_phi.value = max(0.0, math.cos(phi))
        try:
            _solve(feasibility, solver)
        except InfeasibleLMIError:  # near the boundary the solver may fail: not a certificate
            return False
        return feasibility.status == cp.OPTIMAL

    lo, hi = 0.0, 0.5 * math.pi
    if not feasible(hi):
        raise InfeasibleLMIError(
            f"box: no P makes Q_L >= {margin:g} I at every vertex of a0 = {box.a0:g} +- {box.da0:g}, "
            f"b0 = {box.b0:g} +- {box.db0:g} with a high-gain share >= 1/2 ({solver}: {feasibility.status})")
    while hi - lo > angle_tol:
        mid = 0.5 * (lo + hi)
        if feasible(mid):
            hi = mid
        else:
            lo = mid
    share_bound = 1.0 - hi / math.pi
    cos_phi.value = max(0.0, math.cos(min(0.5 * math.pi, hi + backoff * math.pi)))
    problem = cp.Problem(cp.Minimize(cp.trace(P)), lmi + cone)
    _solve(problem, solver)
    if problem.status not in (cp.OPTIMAL, cp.OPTIMAL_INACCURATE) or P.value is None:
        raise InfeasibleLMIError(f"box: {solver} found no least-trace P at the backed-off angle "
                                 f"({problem.status}); try a larger backoff")
    return _checked_design(P.value, box, K0, K1, "max_share", solver, str(problem.status), margin, share_bound)


def lmi_feasible_scale(box: UncertaintyBox = TABLE1_BOX, K0=srv02b.K0_PRINTED, rho_max: float = 64.0,
                       tol: float = 1e-3, solver: str = "CLARABEL") -> float:
    """Largest rho for which some P makes Q_L(v) >= I at every vertex of ``box.scaled(rho)`` (bisection).

    Feasible sets of nested boxes are nested, so the feasible rho form an interval [0, rho*).
    Beyond rho* no common quadratic Lyapunov function exists for the corner plants with this K0
    (whether or not each corner's A_L is Hurwitz). Returns ``rho_max`` (capped below the scale
    at which a0 or b0 reaches 0) when that box is still feasible.
    """
    import cvxpy as cp

    _check_box(box)
    _check_solver(solver)
    rho_max = _checks.positive("rho_max", rho_max)
    tol = _checks.positive("tol", tol)
    K0 = _checks.row("K0", K0, 3).ravel()

    def feasible(rho: float) -> bool:
        P, lmi = _vertex_lmi(box.scaled(rho), K0, 1.0)
        problem = cp.Problem(cp.Minimize(0), lmi)
        try:
            _solve(problem, solver)
        except InfeasibleLMIError:  # near the boundary the solver may fail: not a certificate
            return False
        return problem.status == cp.OPTIMAL

    lim = min(rho_max, (1 - 1e-9) * min(box.a0 / box.da0 if box.da0 else math.inf,
                                        box.b0 / box.db0 if box.db0 else math.inf))
    if not feasible(0.0):
        return 0.0
    if feasible(lim):
        return float(lim)
    lo, hi = 0.0, lim
    while hi - lo > tol * max(1.0, lo):
        mid = 0.5 * (lo + hi)
        if feasible(mid):
            lo = mid
        else:
            hi = mid
    return float(lo)


@dataclass(frozen=True)
class DesignCost:
    """What a design allows high gain to do (Section 6.1, Figure 8; Proposition 3).

    Attributes
    ----------
    high_gain_fraction : float
        Share of state-space directions where x' Q_k1 x >= 0 (1 - angle(P B, K1') / pi) [1].
    cpb : float
        C P B of Eqn (31) (with the design's normalisation of P, so it scales with P) [rad^2 per unit].
    cpb_cosine : float
        C P B / (||P B|| ||C||), the cosine of the angle between P B and C': scale-free, and
        Proposition 3's test (C P B > 0) in a form that compares designs of different scale [1].
    time_to_arrive_s : float
        Time to arrive -e/edot of the sector's boundary line in the int e = 0 slice [s].
    box_margin : float
        min over the box's vertices of lambda_min(Q_L(v)): positive iff the box is certified.
    """

    high_gain_fraction: float
    cpb: float
    cpb_cosine: float
    time_to_arrive_s: float
    box_margin: float


def design_cost(design: NPIDDesign, box: UncertaintyBox = TABLE1_BOX) -> DesignCost:
    """The high-gain share, C P B (as is and scale-free), the time-to-arrive line and the box margin."""
    if not isinstance(design, NPIDDesign):
        raise ValueError(f"design: expected an NPIDDesign, got {type(design).__name__}")
    lines = design.time_to_arrive()
    cosine = design.cpb / (np.linalg.norm(design.P @ design.B) * np.linalg.norm(design.C))
    return DesignCost(high_gain_fraction=fraction_exact(design).value, cpb=design.cpb, cpb_cosine=float(cosine),
                      time_to_arrive_s=float(lines[0]) if lines else math.nan,
                      box_margin=vertex_check(design.P, box, design.K0).box_margin)
