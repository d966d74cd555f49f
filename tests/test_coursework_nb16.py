"""Exercises of notebook 16: each expected answer against an independent computation (numpy
eigenvalues from ``srv02b.state_matrices``, closed forms, random rank-two matrices), the check's
verdicts on the solution and on plausible wrong answers, and no answer in any message."""
from __future__ import annotations

import re

import numpy as np
import pytest
import sympy as sp

from coursework_helpers import not_yet_without_answer
from npid_lib.coursework import check, nb16
from npid_lib.coursework.feedback import exercise
from npid_lib.paper import srv02b
from npid_lib.theory import robust
from npid_lib.theory.design import paper_design


def _lambda_min(P, a0, b0) -> float:
    A, B, _ = srv02b.state_matrices(a0, a0 * b0)
    A_L = A - B @ srv02b.K0_PRINTED.reshape(1, -1)
    return float(np.linalg.eigvalsh(-(A_L.T @ P + P @ A_L)).min())


def _box_certified(P, rho) -> bool:
    t = srv02b.TABLE1
    return all(_lambda_min(P, t.a0.value + sa * rho * t.a0.uncertainty, t.b0.value + sb * rho * t.b0.uncertainty) > 0
               for sa in (-1, 1) for sb in (-1, 1))


def _max_share_P():
    return robust.robust_max_share().P


def test_16_1_from_numpy_eigenvalues(capsys):
    P = _max_share_P()
    a0, b0 = nb16.PLANT_16_1
    assert robust.TABLE1_BOX.contains(a0, b0)
    want = _lambda_min(P, a0, b0)
    assert exercise("16.1").expected() == pytest.approx(want, rel=1e-12)
    # inside the box the vertex theorem gives >= 1: the sign is not the lesson, the value is
    assert want >= 1.0 - 1e-6
    assert check("16.1", want)
    assert check("16.1", want * (1 + 0.5 * nb16.REL_16_1))  # the tolerance the question states
    # b taken as b0 instead of a0 b0, the largest eigenvalue, the paper's P, and "1" from section 4
    A, B, _ = srv02b.state_matrices(a0, a0 * b0)
    A_L = A - B @ srv02b.K0_PRINTED.reshape(1, -1)
    for wrong in (_lambda_min(P, a0, b0 / a0), np.linalg.eigvalsh(-(A_L.T @ P + P @ A_L)).max(),
                  _lambda_min(paper_design().P, a0, b0), 1.0):
        not_yet_without_answer(capsys, "16.1", wrong, want)


def test_16_2_smallest_eigenvalue_of_a_rank_two_update(capsys):
    expr = exercise("16.2").expected()
    syms = {s.name: s for s in expr.free_symbols}
    assert set(syms) == {"rp", "r_norm", "p_norm"}
    rng = np.random.default_rng(16)
    for _ in range(20):
        r, p = rng.normal(size=3) * rng.uniform(0.1, 50), rng.normal(size=3) * rng.uniform(0.01, 2)
        lam = np.linalg.eigvalsh(np.eye(3) + np.outer(r, p) + np.outer(p, r)).min()
        value = float(expr.subs({syms["rp"]: r @ p, syms["r_norm"]: np.linalg.norm(r),
                                 syms["p_norm"]: np.linalg.norm(p)}))
        assert value == pytest.approx(lam, rel=1e-9, abs=1e-9)
    x = sp.Symbol("rp", real=True)
    rn, pn = sp.symbols("r_norm p_norm", positive=True)
    assert check("16.2", 1 + x - rn * pn)
    capsys.readouterr()
    for wrong in (1 + x + rn * pn, x - rn * pn, 1 - rn * pn):
        assert not check("16.2", wrong)
        line = capsys.readouterr().out
        assert line.startswith("Exercise 16.2: not yet") and "r_norm*p_norm" not in line


def test_16_3_a_tachometer_error_moves_the_sector(capsys):
    d = paper_design()
    D = np.diag([nb16.TACHOMETER_FACTOR_16_3, 1.0, 1.0])
    # independent: the high-gain set {x: (K1 D x)(B' P D x) >= 0}; K1 D = K1 (K1 has no y' entry) but
    # B' P D is not parallel to B' P, so the plane B' P x = 0 turns
    _, B, _ = srv02b.state_matrices()
    u, v = (B.T @ d.P).ravel(), (B.T @ d.P @ D).ravel()
    assert np.linalg.norm(np.cross(u, v)) > 1e-3 * np.linalg.norm(u) * np.linalg.norm(v)
    assert np.array_equal(srv02b.K1 @ D, srv02b.K1)
    # a position-sensor error scales every state alike and changes nothing
    assert np.allclose((1.05 * np.eye(3)) @ d.Q_k[0] @ (1.05 * np.eye(3)) / 1.05 ** 2, d.Q_k[0])
    assert exercise("16.3").expected() == "yes"
    assert check("16.3", " Yes ")
    capsys.readouterr()
    assert not check("16.3", "no")
    line = capsys.readouterr().out
    assert line.startswith("Exercise 16.3: not yet") and not re.search(r"\byes\b", line)


def test_16_4_scale_from_an_independent_bisection(capsys):
    P = _max_share_P()
    assert _box_certified(P, 1.0) and not _box_certified(P, 2.0)
    lo, hi = 1.0, 2.0
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if _box_certified(P, mid) else (lo, mid)
    want = exercise("16.4").expected()
    assert want == pytest.approx(lo, rel=1e-5)
    assert check("16.4", round(want, 3))
    # the paper's P's scale, the closest design's, and "1" (the box it was designed for)
    not_yet_without_answer(capsys, "16.4", robust.certified_scale(paper_design().P), want)
    not_yet_without_answer(capsys, "16.4", robust.certified_scale(robust.robust_lmi().P), want)
    not_yet_without_answer(capsys, "16.4", 1.0, want)


def test_16_5_closest_design_at_another_margin(capsys):
    want = exercise("16.5").expected()
    lmi = robust.robust_lmi(margin=nb16.MARGIN_16_5, target_scale=1.0)
    assert min(_lambda_min(lmi.P, a0, b0) for a0, b0 in robust.TABLE1_BOX.vertices()) >= nb16.MARGIN_16_5 - 1e-6
    u = (lmi.P @ srv02b.state_matrices()[1]).ravel()
    angle = np.arccos(u @ srv02b.K1 / np.linalg.norm(u) / np.linalg.norm(srv02b.K1))
    assert want == pytest.approx(1 - angle / np.pi, rel=1e-9)
    # it differs from margin 1's: the closest design's cost depends on the normalisation
    at_one = robust.design_cost(robust.robust_lmi().design).high_gain_fraction
    assert abs(want - at_one) > 0.03
    # wrong: margin 1's share, the target scaled with the margin (same as margin 1), the paper's, SCS's
    not_yet_without_answer(capsys, "16.5", at_one, want)
    scaled = robust.robust_lmi(margin=nb16.MARGIN_16_5)
    not_yet_without_answer(capsys, "16.5", robust.design_cost(scaled.design).high_gain_fraction, want)
    not_yet_without_answer(capsys, "16.5", robust.design_cost(paper_design()).high_gain_fraction, want)
