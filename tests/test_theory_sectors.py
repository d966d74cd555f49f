"""Sectors of high gain (Figure 8, Section 6.1) and the fraction of state space they cover."""
from __future__ import annotations

import math

import numpy as np
import pytest

from npid_lib.theory.design import paper_design
from npid_lib.paper import published as paper
from npid_lib.theory import sector_fraction, sectors
from npid_lib.paper import srv02b
from npid_lib.theory.design import NPIDDesign


@pytest.fixture(scope="module")
def design():
    return paper_design()


def _design(q_diag, k1):
    A, B, C = srv02b.state_matrices()
    return NPIDDesign(A, B, C, srv02b.K0_PRINTED, [k1], np.diag(q_diag))


# A spread of designs: paper, reweighted Q_L, K1 with velocity / integral / negative parts.
OTHER_DESIGNS = [
    ((1, 1, 1), (0, 33.33, 0)),
    ((100, 1, 1), (0, 33.33, 0)),
    ((1, 0.01, 50), (0, 33.33, 0)),
    ((1, 1, 1), (2.778, 33.33, 0)),
    ((1, 1, 1), (-2.0, 10.0, 100.0)),
    ((0.1, 10, 1), (0, -33.33, 0)),
    ((1, 1, 1), (1.0, 0.0, 0.0)),
]


# ----------------------------------------------------------------------------- Figure 8
def test_time_to_arrive_line_is_papers(design):
    lines = sectors.time_to_arrive_lines(design)
    assert len(lines) == 1
    # Section 6.1 prints 0.324 s (3 significant figures)
    assert lines[0].time_to_arrive_s == pytest.approx(paper.TIME_TO_ARRIVE_S.value, abs=5e-4)
    assert lines[0].time_to_arrive_s == pytest.approx(0.3242, abs=5e-5)
    # the line is P00 edot + P01 e = 0 (plane B'P x = 0 at int e = 0): T = P00 / P01
    P = design.P
    assert lines[0].time_to_arrive_s == pytest.approx(P[0, 0] / P[0, 1], rel=1e-12)


def test_line_bounds_the_sector_in_quadrants_II_and_IV(design):
    T = design.time_to_arrive()[0]
    e = np.array([-0.2, -0.05, 0.05, 0.2])
    # slower than the line (time to arrive > T): high gain allowed; faster: not allowed
    slow = sectors.slice_states(design, e, -e / (1.05 * T))
    fast = sectors.slice_states(design, e, -e / (0.95 * T))
    assert np.all(design.in_sector(slow))
    assert not np.any(design.in_sector(fast))
    assert sectors.e_axis_is_boundary(design)  # the other boundary is e = 0 (Q_k1[0, 0] = 0)


def test_quadrants_I_and_III_are_in_the_sector(design):
    rng = np.random.default_rng(1)
    e = rng.uniform(1e-3, 0.3, 200)
    edot = rng.uniform(1e-3, 2.0, 200)
    assert np.all(design.in_sector(sectors.slice_states(design, e, edot)))  # quadrant I
    assert np.all(design.in_sector(sectors.slice_states(design, -e, -edot)))  # quadrant III


def test_rest_axis_is_in_the_sector_since_cpb_positive(design):
    # Section 6.2: CPB = 0.5658 > 0, so e != 0 with edot = 0 is in the sector (Proposition 3)
    assert design.cpb == pytest.approx(paper.CPB.value, abs=5e-5)
    assert sectors.rest_axis_in_sector(design)
    e = np.linspace(-0.3, 0.3, 61)
    e = e[np.abs(e) > 1e-12]
    assert np.all(design.sector_value(sectors.slice_states(design, e, 0.0)) > 0)


def test_rest_axis_follows_the_sign_of_K1_position_component():
    assert not sectors.rest_axis_in_sector(_design((1, 1, 1), (0, -33.33, 0)))
    assert not sectors.rest_axis_in_sector(_design((1, 1, 1), (1.0, 0.0, 0.0)))


def test_mask_is_the_sign_of_sector_value(design):
    for int_e in (0.0, 3.0, -12.5):
        sl = sectors.sector_slice(design, int_e, num=(41, 37))
        assert sl.value.shape == (37, 41) and sl.mask.shape == (37, 41)
        x = np.zeros((37, 41, 3))
        x[..., 1] = sl.e[None, :]
        x[..., 0] = sl.edot[:, None]
        x[..., 2] = int_e
        np.testing.assert_array_equal(sl.mask, design.sector_value(x) >= 0)
        np.testing.assert_allclose(sl.value, design.sector_value(x), rtol=0, atol=0)
        assert sl.slice_index == 2 and sl.int_e == int_e


def test_mask_uses_the_designs_state_indices():
    """A design with x = [y, ydot, int y] (position first) gives the same picture."""
    A, B, C = srv02b.state_matrices()
    perm = [1, 0, 2]
    Pm = np.eye(3)[perm]
    d0 = paper_design()
    d1 = NPIDDesign(Pm @ A @ Pm.T, Pm @ B, C @ Pm.T, srv02b.K0_PRINTED[perm], [srv02b.K1[perm]],
                    velocity_index=1, position_index=0)
    s0 = sectors.sector_slice(d0, 2.0, num=31)
    s1 = sectors.sector_slice(d1, 2.0, num=31)
    np.testing.assert_array_equal(s0.mask, s1.mask)
    assert d1.time_to_arrive() == pytest.approx(d0.time_to_arrive(), rel=1e-9)


def test_slice_at_int_e_is_shifted_by_P02(design):
    """At int e = s the plane B'P x = 0 reads P00 edot + P01 e + P02 s = 0 (Eqn 16)."""
    P = design.P
    s = 10.0
    e = np.array([-0.2, -0.1, 0.1, 0.2])
    edot_b = -(P[0, 1] * e + P[0, 2] * s) / P[0, 0]
    for sign in (+1, -1):
        x = sectors.slice_states(design, e, edot_b + sign * 1e-3 * np.sign(e), s)
        assert np.all(design.in_sector(x) == (sign > 0))


def test_rank_two_identity(design):
    """x' Q_k1 x = 2 (K1 x)(B' P x) / ||Q_k1_raw|| for every x."""
    rng = np.random.default_rng(2)
    x = rng.standard_normal((500, 3))
    lhs = design.sector_value(x)
    rhs = 2 * (x @ design.K_high[0].ravel()) * (x @ (design.P @ design.B).ravel())
    np.testing.assert_allclose(lhs, rhs / np.linalg.norm(design.Q_k_raw[0], 2), rtol=1e-10, atol=1e-14)


def test_line_in_window():
    e, edot = sectors.line_in_window(-3.0845, (-0.3, 0.3), (-2.0, 2.0))
    np.testing.assert_allclose(edot, -3.0845 * e)
    np.testing.assert_allclose(e, [-0.3, 0.3])
    e, edot = sectors.line_in_window(-20.0, (-0.3, 0.3), (-2.0, 2.0))
    np.testing.assert_allclose(edot, [2.0, -2.0])
    e, edot = sectors.line_in_window(0.0, (-0.3, 0.3), (1.0, 2.0))
    assert np.all(np.isnan(e))


# ----------------------------------------------------------------------------- fractions
def test_fraction_paper_three_methods_agree(design):
    exact = sector_fraction.fraction_exact(design)
    mc = sector_fraction.fraction_monte_carlo(design)
    quad = sector_fraction.fraction_quadrature(design)
    assert mc.n_points == sector_fraction.MC_SAMPLES and mc.stderr == pytest.approx(
        math.sqrt(mc.value * (1 - mc.value) / mc.n_points)
    )
    assert abs(mc.value - exact.value) < 4 * mc.stderr
    # rings exact in phi, 2000 midpoint rings in theta: agrees to about 1e-7 here
    assert quad.value == pytest.approx(exact.value, abs=2e-6)
    # 1 - angle(PB, K1)/pi = 0.9002 for the paper's design
    assert exact.value == pytest.approx(0.9002, abs=1e-4)


@pytest.mark.parametrize("q_diag,k1", OTHER_DESIGNS)
def test_fraction_methods_agree_on_other_designs(q_diag, k1):
    d = _design(q_diag, k1)
    exact = sector_fraction.fraction_exact(d).value
    mc = sector_fraction.fraction_monte_carlo(d, n_samples=50_000, seed=3)
    assert abs(mc.value - exact) < 4 * max(mc.stderr, 1e-4)
    assert sector_fraction.fraction_quadrature(d).value == pytest.approx(exact, abs=2e-5)


def test_fraction_above_half_iff_K1_PB_positive():
    for q_diag, k1 in OTHER_DESIGNS:
        d = _design(q_diag, k1)
        above = sector_fraction.fraction_exact(d).value > 0.5
        assert above == ((d.K_high[0] @ d.P @ d.B).item() > 0)


def test_fraction_in_the_slice_plane(design):
    idx = (design.velocity_index, design.position_index)
    exact = sector_fraction.fraction_exact(design, indices=idx).value
    # in the plane: 1 - angle/pi with the two vectors restricted to (edot, e)
    u = (design.P @ design.B).ravel()[list(idx)]
    v = design.K_high[0].ravel()[list(idx)]
    assert exact == pytest.approx(1 - math.acos(u @ v / np.linalg.norm(u) / np.linalg.norm(v)) / math.pi)
    assert sector_fraction.fraction_quadrature(design, indices=idx).value == pytest.approx(exact, abs=1e-12)
    mc = sector_fraction.fraction_monte_carlo(design, indices=idx)
    assert abs(mc.value - exact) < 4 * mc.stderr


def test_fraction_depends_on_state_units(design):
    """Measuring int e in other units changes the share of directions (not the set)."""
    base = sector_fraction.fraction_exact(design).value
    scaled = sector_fraction.fraction_exact(design, scale=[1, 1, 100]).value
    assert abs(scaled - base) > 0.05
    mc = sector_fraction.fraction_monte_carlo(design, scale=[1, 1, 100])
    assert abs(mc.value - scaled) < 4 * mc.stderr
    assert sector_fraction.fraction_quadrature(design, scale=[1, 1, 100]).value == pytest.approx(scaled, abs=2e-5)


def test_monte_carlo_is_seeded(design):
    a = sector_fraction.fraction_monte_carlo(design, n_samples=1000, seed=7)
    b = sector_fraction.fraction_monte_carlo(design, n_samples=1000, seed=7)
    assert a == b
    assert "N = 1000" in a.describe() and "seed 7" in a.describe()


# ----------------------------------------------------------------------------- errors
@pytest.mark.parametrize(
    "call,name",
    [
        (lambda d: sectors.sector_slice(d, e_range=(1, -1)), "e_range"),
        (lambda d: sectors.sector_slice(d, edot_range=(0, 0)), "edot_range"),
        (lambda d: sectors.sector_slice(d, num=1), "num"),
        (lambda d: sectors.sector_slice(d, int_e=float("nan")), "int_e"),
        (lambda d: sectors.sector_slice(d, slice_index=1), "slice_index"),
        (lambda d: sectors.sector_slice(d, k=1), "k"),
        (lambda d: sector_fraction.fraction_monte_carlo(d, n_samples=10), "n_samples"),
        (lambda d: sector_fraction.fraction_monte_carlo(d, seed=1.5), "seed"),
        (lambda d: sector_fraction.fraction_exact(d, scale=[1, -1, 1]), "scale"),
        (lambda d: sector_fraction.fraction_exact(d, indices=[0, 0]), "indices"),
        (lambda d: sector_fraction.fraction_quadrature(d, indices=[0]), "indices"),
        (lambda d: sector_fraction.fraction_quadrature(d, n_z=2), "n_z"),
    ],
)
def test_bad_input_names_the_parameter(design, call, name):
    with pytest.raises(ValueError, match=name):
        call(design)
