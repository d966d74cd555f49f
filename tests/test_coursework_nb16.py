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


def test_16_1_from_numpy_eigenvalues(capsys):
    want = _lambda_min(paper_design().P, 2.21, 5.59)
    assert exercise("16.1").expected() == pytest.approx(want, rel=1e-12)
    assert want < 0
    assert check("16.1", want)
    # b taken as b0 instead of a0 b0, and the sign of Q_L forgotten
    not_yet_without_answer(capsys, "16.1", _lambda_min(paper_design().P, 2.21, 5.59 / 2.21), want)
    not_yet_without_answer(capsys, "16.1", -want, want)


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


def test_16_3_sector_does_not_move_with_b(capsys):
    d = paper_design()
    for factor in (0.5, 1.1, 3.0):
        _, B, _ = srv02b.state_matrices(b=factor * srv02b.B_PRINTED)
        K1 = srv02b.K1.reshape(1, -1)
        assert K1.T @ B.T @ d.P + d.P @ B @ K1 == pytest.approx(factor * d.Q_k_raw[0], rel=1e-12)
    assert exercise("16.3").expected() == "no"
    assert check("16.3", " No ")
    capsys.readouterr()
    assert not check("16.3", "yes")
    line = capsys.readouterr().out
    assert line.startswith("Exercise 16.3: not yet") and not re.search(r"\bno\b", line)


def test_16_4_scale_from_an_independent_bisection(capsys):
    P = paper_design().P
    lo, hi = 0.0, 1.0
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if _box_certified(P, mid) else (lo, mid)
    want = exercise("16.4").expected()
    assert want == pytest.approx(lo, rel=1e-5)
    assert check("16.4", round(want, 3))
    not_yet_without_answer(capsys, "16.4", 1.0, want)
    not_yet_without_answer(capsys, "16.4", 0.5 * want, want)


def test_16_5_wide_box_design_certifies_and_gives_the_angle(capsys):
    want = exercise("16.5").expected()
    lmi = robust.robust_lmi(robust.TABLE1_BOX.scaled(nb16.BOX_SCALE_16_5))
    assert _box_certified(lmi.P, nb16.BOX_SCALE_16_5)
    u = (lmi.P @ srv02b.state_matrices()[1]).ravel()
    angle = np.arccos(u @ srv02b.K1 / np.linalg.norm(u) / np.linalg.norm(srv02b.K1))
    assert want == pytest.approx(1 - angle / np.pi, rel=1e-9)
    # the smallest P of the same LMI gives nearly the same share: the answer is not the objective's artefact
    trace = robust.robust_lmi(robust.TABLE1_BOX.scaled(nb16.BOX_SCALE_16_5), objective="trace")
    assert robust.design_cost(trace.design).high_gain_fraction == pytest.approx(want, rel=1e-2)
    # it costs more than Table 1's box does
    assert want < robust.design_cost(robust.robust_lmi().design).high_gain_fraction
    not_yet_without_answer(capsys, "16.5", robust.design_cost(paper_design()).high_gain_fraction, want)
