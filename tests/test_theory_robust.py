"""Theorem 1 over Table 1's box: A_L's structure, the vertex theorem, the robust LMI's P checked
without the solver, the switch rule's invariance, and bad input.

The independent computations here build A_L from ``srv02b.state_matrices`` (not
``robust.closed_loop_matrix``) and take eigenvalues with numpy.
"""
from __future__ import annotations

import itertools

import numpy as np
import pytest
import sympy as sp

from npid_lib.paper import published, srv02b
from npid_lib.theory import robust
from npid_lib.theory.design import NPIDDesign, paper_design

#: The robust P as the note and the notebook print it (6 significant figures), so that a reader's
#: copy is checked too: it must certify every vertex with numpy alone.
ROBUST_P_PRINTED = np.array([[0.0157969, 0.063264, 0.05821],
                             [0.063264, 8.18748, 19.6578],
                             [0.05821, 19.6578, 61.1018]])
#: The max-share robust P as the command and the notebook print it (6 significant figures).
MAX_SHARE_P_PRINTED = np.array([[0.191099, 5.66054, 0.106194],
                                [5.66054, 225.277, 260.664],
                                [0.106194, 260.664, 7780.97]])


def _share(P) -> float:
    """1 - angle(P B, K1') / pi from srv02b's B and K1 (not robust.high_gain_share)."""
    u, v = (P @ srv02b.state_matrices()[1]).ravel(), srv02b.K1
    return float(1 - np.arccos(u @ v / np.linalg.norm(u) / np.linalg.norm(v)) / np.pi)


def _table1_vertices() -> list[tuple[float, float]]:
    a, b = srv02b.TABLE1.a0, srv02b.TABLE1.b0
    return [(a.value + sa * a.uncertainty, b.value + sb * b.uncertainty) for sa in (-1, 1) for sb in (-1, 1)]


def _Q_L(P, a0, b0) -> np.ndarray:
    A, B, _ = srv02b.state_matrices(a0, a0 * b0)
    A_L = A - B @ srv02b.K0_PRINTED.reshape(1, -1)
    return -(A_L.T @ P + P @ A_L)


def _certifies_every_vertex(P) -> list[float]:
    """lambda_min(Q_L) at each Table 1 vertex, by numpy alone (no solver, no robust module)."""
    assert np.allclose(P, P.T) and np.linalg.eigvalsh(P).min() > 0
    return [float(np.linalg.eigvalsh(_Q_L(P, a0, b0)).min()) for a0, b0 in _table1_vertices()]


# ----------------------------------------------------------------------------- A_L(theta)
@pytest.mark.parametrize("a0, b0", [(2.36, 5.89), (2.21, 6.19), (1.0, 10.0)])
def test_closed_loop_matrix_is_A_minus_B_K0(a0, b0):
    A, B, _ = srv02b.state_matrices(a0, a0 * b0)
    assert robust.closed_loop_matrix(a0, b0) == pytest.approx(A - B @ srv02b.K0_PRINTED.reshape(1, -1), abs=1e-13)


def test_closed_loop_matrix_is_multi_affine_in_a0_b0_and_affine_in_a0_b():
    a0, b0, b = sp.symbols("a0 b0 b", positive=True)
    kd, kp, ki = sp.symbols("k_d k_p k_i")
    A = sp.Matrix([[-a0, 0, 0], [1, 0, 0], [0, 1, 0]])
    K0 = sp.Matrix([[kd, kp, ki]])
    A_L = A - sp.Matrix([a0 * b0, 0, 0]) * K0
    assert A_L.diff(a0, 2) == sp.zeros(3, 3) and A_L.diff(b0, 2) == sp.zeros(3, 3)
    assert A_L.diff(a0, b0) != sp.zeros(3, 3)  # bilinear, not affine, in (a0, b0)
    A_Lb = A - sp.Matrix([b, 0, 0]) * K0
    assert sp.hessian(A_Lb[0, 0], (a0, b)) == sp.zeros(2, 2)  # affine in (a0, b)
    assert all(sp.hessian(e, (a0, b)) == sp.zeros(2, 2) for e in A_Lb)


def test_Q_L_inside_the_box_is_the_bilinear_interpolation_of_the_vertices():
    # the identity behind the vertex theorem: a multi-affine Q_L is the bilinear blend of its corners
    P = paper_design().P
    box = robust.TABLE1_BOX
    corners = {(sa, sb): _Q_L(P, box.a0 + sa * box.da0, box.b0 + sb * box.db0) for sa in (-1, 1) for sb in (-1, 1)}
    for s, t in [(0.3, 0.8), (0.5, 0.5), (0.0, 1.0), (0.91, 0.12)]:
        a0, b0 = box.a0 + (2 * s - 1) * box.da0, box.b0 + (2 * t - 1) * box.db0
        blend = ((1 - s) * (1 - t) * corners[-1, -1] + (1 - s) * t * corners[-1, 1] + s * (1 - t) * corners[1, -1]
                 + s * t * corners[1, 1])
        assert _Q_L(P, a0, b0) == pytest.approx(blend, rel=1e-10, abs=1e-10)


@pytest.mark.parametrize("which", ["paper", "robust"])
def test_min_over_a_grid_of_the_box_is_not_below_the_min_over_its_vertices(which):
    P = paper_design().P if which == "paper" else ROBUST_P_PRINTED
    box = robust.TABLE1_BOX
    a, b = np.meshgrid(np.linspace(box.a0 - box.da0, box.a0 + box.da0, 41),
                       np.linspace(box.b0 - box.db0, box.b0 + box.db0, 41))
    grid = robust.lyapunov_margin(P, a.ravel(), b.ravel())
    vertices = robust.vertex_check(P).min_eigenvalues
    assert grid.min() >= vertices.min() - 1e-9
    assert grid.min() == pytest.approx(vertices.min(), rel=1e-9)  # the grid holds the vertices


def test_lyapunov_margin_is_lambda_min_of_each_plant():
    P = paper_design().P
    rng = np.random.default_rng(3)
    a0, b0 = rng.uniform(2.0, 2.7, 20), rng.uniform(5.4, 6.4, 20)
    want = [np.linalg.eigvalsh(_Q_L(P, x, y)).min() for x, y in zip(a0, b0)]
    assert robust.lyapunov_margin(P, a0, b0) == pytest.approx(want, rel=1e-9, abs=1e-12)
    assert np.array_equal(robust.certified(P, a0, b0), np.array(want) > 0)


# ----------------------------------------------------------------------------- the paper's P
def test_paper_P_proves_theorem_1_at_its_plant_with_Q_L_identity():
    P = paper_design().P
    assert robust.lyapunov_margin(P, srv02b.A0, srv02b.B_PRINTED / srv02b.A0) == pytest.approx(1.0, rel=1e-9)


def test_paper_P_fails_at_three_of_the_four_vertices():
    check = robust.vertex_check(paper_design().P)
    assert check.vertices.tolist() == [list(v) for v in _table1_vertices()]
    assert check.min_eigenvalues == pytest.approx(_certifies_every_vertex_values(paper_design().P), rel=1e-10)
    assert check.certified_count == 1 and not check.certifies_box
    assert check.min_eigenvalues[2] > 0  # (a0 high, b0 low): the corner where the loop gain is closest


def _certifies_every_vertex_values(P) -> list[float]:
    return [float(np.linalg.eigvalsh(_Q_L(P, a0, b0)).min()) for a0, b0 in _table1_vertices()]


def test_certified_scale_is_the_edge_of_the_vertex_check():
    P = paper_design().P
    rho = robust.certified_scale(P)
    assert 0.0 < rho < 1.0
    assert robust.vertex_check(P, robust.TABLE1_BOX.scaled(rho)).certifies_box
    assert not robust.vertex_check(P, robust.TABLE1_BOX.scaled(rho * 1.001)).certifies_box


def test_switch_rule_sector_is_the_same_for_every_plant_of_the_box():
    # Q_k1(theta) = (b / b_nominal) Q_k1(nominal): B(theta) = b e_1, b > 0
    d = paper_design()
    K1 = srv02b.K1.reshape(1, -1)
    for a0, b0 in _table1_vertices():
        _, B, _ = srv02b.state_matrices(a0, a0 * b0)
        Q = K1.T @ B.T @ d.P + d.P @ B @ K1
        ratio = a0 * b0 / srv02b.B_PRINTED
        assert Q == pytest.approx(ratio * d.Q_k_raw[0], rel=1e-12, abs=1e-15)
        assert Q / np.linalg.norm(Q, 2) == pytest.approx(d.Q_k[0], abs=1e-13)


# ----------------------------------------------------------------------------- the robust P
@pytest.fixture(scope="module")
def lmi():
    return robust.robust_lmi()


def test_printed_robust_P_certifies_every_vertex_without_the_solver():
    margins = _certifies_every_vertex(ROBUST_P_PRINTED)
    assert min(margins) > 0.9  # the LMI asked for >= 1; six printed figures keep it


def test_solver_P_certifies_every_vertex_checked_by_numpy(lmi):
    margins = _certifies_every_vertex(lmi.P)
    assert min(margins) >= 1.0 - 1e-6  # Q_L(v) >= 1 I, to the solver's tolerance
    assert lmi.certifies_box and lmi.check.min_eigenvalues == pytest.approx(margins, rel=1e-10)
    assert lmi.P == pytest.approx(ROBUST_P_PRINTED, rel=1e-5)


def test_robust_design_is_a_nominal_design_with_the_same_P(lmi):
    assert isinstance(lmi.design, NPIDDesign)
    assert lmi.design.P == pytest.approx(lmi.P, rel=1e-9, abs=1e-12)
    assert np.linalg.eigvalsh(lmi.design.Q_L).min() > 0


def test_closest_and_smallest_robust_P_nearly_agree_and_SCS_agrees(lmi):
    trace = robust.robust_lmi(objective="trace")
    assert trace.P == pytest.approx(lmi.P, rel=2e-3)
    # SCS (first order) stops "optimal_inaccurate" on this badly scaled LMI (A_L entries near 1400,
    # P's from 0.016 to 61): its P still certifies the box, near Clarabel's; Clarabel is the default
    for objective, ref in (("trace", trace), ("nominal", lmi)):
        scs = robust.robust_lmi(solver="SCS", objective=objective)
        assert scs.certifies_box and min(_certifies_every_vertex(scs.P)) > 0.8
        assert scs.P == pytest.approx(ref.P, rel=0.3)
    assert robust.robust_lmi(solver="SCS", objective="trace").P == pytest.approx(trace.P, rel=2e-2)


def test_margin_only_scales_P_when_the_target_scales_with_it(lmi):
    twice = robust.robust_lmi(margin=2.0)
    assert twice.P == pytest.approx(2.0 * lmi.P, rel=1e-4)  # to the interior-point tolerance


def test_closest_design_depends_on_margin_against_a_fixed_target(lmi):
    half = robust.robust_lmi(margin=0.5, target_scale=1.0)  # ||P - P_paper|| with Q_L(v) >= 0.5 I
    assert half.certifies_box
    assert _share(half.P) > _share(lmi.P) + 0.03  # 0.81 against 0.76: the "cost" moves with mu


# ----------------------------------------------------------------------------- max-share design
@pytest.fixture(scope="module")
def max_share():
    return robust.robust_max_share()


def test_max_share_P_certifies_every_vertex_without_the_solver(max_share):
    assert min(_certifies_every_vertex(max_share.P)) >= 1.0 - 1e-6
    assert min(_certifies_every_vertex(MAX_SHARE_P_PRINTED)) > 0.99
    assert max_share.P == pytest.approx(MAX_SHARE_P_PRINTED, rel=1e-5)
    assert max_share.objective == "max_share" and max_share.certifies_box


def test_max_share_share_recomputed_and_above_the_closest_and_the_paper(max_share, lmi):
    share = _share(max_share.P)
    assert robust.design_cost(max_share.design).high_gain_fraction == pytest.approx(share, rel=1e-12)
    assert robust.high_gain_share(max_share.P) == pytest.approx(share, rel=1e-12)
    assert share >= _share(lmi.P) and share > _share(paper_design().P)
    # the design backs off MAX_SHARE_BACKOFF from the bisection's supremum
    assert max_share.share_bound - share == pytest.approx(robust.MAX_SHARE_BACKOFF, abs=1e-6)


def test_max_share_is_homogeneous_in_the_margin(max_share):
    twice = robust.robust_max_share(margin=2.0)
    assert twice.P == pytest.approx(2.0 * max_share.P, rel=1e-2)
    assert _share(twice.P) == pytest.approx(_share(max_share.P), abs=1e-5)  # the bisection tolerance


def test_no_P_beyond_the_share_bound_on_a_random_search(max_share):
    """A weak independent check of the supremum: perturbations of the design never beat it while
    still certifying the box (the bisection's own infeasibility certificates are the solver's)."""
    rng = np.random.default_rng(0)
    P0 = max_share.P
    for _ in range(2000):
        E = rng.normal(size=(3, 3)) * 0.02
        P = P0 * (1 + 0.5 * (E + E.T))
        if np.linalg.eigvalsh(P).min() > 0 and min(_certifies_every_vertex(P)) > 0:
            assert _share(P) <= max_share.share_bound + 1e-6


def test_scale_free_cpb_is_the_cosine_of_PB_and_C(max_share, lmi):
    A, B, C = srv02b.state_matrices()
    for design in (paper_design(), lmi.design, max_share.design):
        u = (design.P @ B).ravel()
        cos = (C @ design.P @ B).item() / (np.linalg.norm(u) * np.linalg.norm(C))
        assert robust.design_cost(design).cpb_cosine == pytest.approx(cos, rel=1e-12)
    # K1 is along C here, so the cosine is cos(pi (1 - share))
    for design in (paper_design(), max_share.design):
        c = robust.design_cost(design)
        assert c.cpb_cosine == pytest.approx(np.cos(np.pi * (1 - c.high_gain_fraction)), rel=1e-9)


def test_lmi_feasibility_ends_between_9_and_10_with_hurwitz_corners():
    rho = robust.lmi_feasible_scale()
    assert 9.0 < rho < 10.0
    robust.robust_lmi(robust.TABLE1_BOX.scaled(9.0))
    with pytest.raises(robust.InfeasibleLMIError):
        robust.robust_lmi(robust.TABLE1_BOX.scaled(10.0))
    for a0, b0 in robust.TABLE1_BOX.scaled(10.0).vertices():  # each corner alone is stable
        A, B, _ = srv02b.state_matrices(a0, a0 * b0)
        assert np.linalg.eigvals(A - B @ srv02b.K0_PRINTED.reshape(1, -1)).real.max() < 0


@pytest.mark.parametrize("kw, name", [
    (dict(backoff=0.0), "backoff"), (dict(backoff=0.6), "backoff"), (dict(solver="MOSEK"), "solver"),
    (dict(margin=-1.0), "margin"), (dict(box="table 1"), "box"), (dict(angle_tol=0.0), "angle_tol"),
])
def test_bad_max_share_arguments_are_named(kw, name):
    with pytest.raises(ValueError, match=f"^{name}:"):
        robust.robust_max_share(**kw)


def test_robust_P_costs_high_gain_share_and_moves_cpb_and_the_line(lmi):
    paper = robust.design_cost(paper_design())
    assert paper.cpb == pytest.approx(published.CPB.value, abs=1e-4)
    assert paper.time_to_arrive_s == pytest.approx(published.TIME_TO_ARRIVE_S.value, abs=5e-4)
    assert paper.box_margin < 0
    cost = robust.design_cost(lmi.design)
    assert cost.box_margin > 0
    assert cost.high_gain_fraction < paper.high_gain_fraction
    # independent: 1 - angle(P B, K1') / pi
    u, v = (lmi.P @ srv02b.state_matrices()[1]).ravel(), srv02b.K1
    angle = np.arccos(u @ v / np.linalg.norm(u) / np.linalg.norm(v))
    assert cost.high_gain_fraction == pytest.approx(1 - angle / np.pi, rel=1e-12)
    assert cost.cpb == pytest.approx((srv02b.state_matrices()[2] @ lmi.P @ srv02b.state_matrices()[1]).item(),
                                     rel=1e-12)


def test_robust_P_covers_a_larger_box_than_table_1(lmi):
    rho = robust.certified_scale(lmi.P)
    assert rho > 1.0
    assert not robust.vertex_check(lmi.P, robust.TABLE1_BOX.scaled(1.001 * rho)).certifies_box


def test_a_box_too_wide_for_one_P_is_refused():
    with pytest.raises(robust.InfeasibleLMIError, match="box: no P"):
        robust.robust_lmi(robust.TABLE1_BOX.scaled(15.0))


@pytest.mark.parametrize("kw, name", [
    (dict(objective="volume"), "objective"), (dict(solver="MOSEK"), "solver"), (dict(margin=0.0), "margin"),
    (dict(box=(2.36, 0.15)), "box"), (dict(target_scale=0.0), "target_scale"),
])
def test_bad_lmi_arguments_are_named(kw, name):
    with pytest.raises(ValueError, match=f"^{name}:"):
        robust.robust_lmi(**kw)


@pytest.mark.parametrize("kw, name", [
    (dict(a0=-1.0), "a0"), (dict(da0=-0.1), "da0"), (dict(da0=3.0), "da0"), (dict(b0=float("nan")), "b0"),
])
def test_bad_boxes_are_named(kw, name):
    with pytest.raises(ValueError, match=f"^{name}"):
        robust.UncertaintyBox(**kw)


def test_bad_P_is_named():
    with pytest.raises(ValueError, match="^P:"):
        robust.lyapunov_margin(np.array([[1.0, 2.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]), 2.36, 5.89)
    with pytest.raises(ValueError, match="^P:"):
        robust.lyapunov_margin(np.eye(2), 2.36, 5.89)


def test_vertices_are_the_corners_in_order():
    box = robust.UncertaintyBox(1.0, 0.5, 2.0, 0.25)
    assert box.vertices().tolist() == [list(v) for v in itertools.product((0.5, 1.5), (1.75, 2.25))]
    assert box.contains(1.5, 1.75) and not box.contains(1.51, 2.0)
