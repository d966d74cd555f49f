"""Bad input to NPIDDesign raises ValueError naming the parameter and what was expected."""
import control
import numpy as np
import pytest

from npid_lib.paper import srv02b
from npid_lib.theory.design import NPIDDesign, high_gain_coefficient

A, B, C = srv02b.state_matrices()
K0, K1 = srv02b.K0_PRINTED, srv02b.K1


def make(**kw):
    args = dict(A=A, B=B, C=C, K0=K0, K_high=[K1], Q_L=None)
    args.update(kw)
    return NPIDDesign(**args)


@pytest.mark.parametrize(
    "kw, pattern",
    [
        (dict(K0=[0.0, 0.0, 0.0]), r"K0: expected a gain that stabilises A - B K0, got closed-loop poles \[.*\]"),
        (dict(K0=[2.778, 33.33, -100.0]), r"K0: .*closed-loop poles"),
        (dict(Q_L=[[1, 2, 0], [0, 1, 0], [0, 0, 1]]), r"Q_L: expected a symmetric matrix"),
        (dict(Q_L=np.diag([1.0, -1.0, 1.0])), r"Q_L: expected a positive definite matrix, got eigenvalues"),
        (dict(Q_L=np.eye(2)), r"Q_L: expected shape \(3, 3\)"),
        (dict(A=np.ones((3, 2))), r"A: expected a square n x n matrix"),
        (dict(B=np.ones((3, 2))), r"B: expected a single-input column"),
        (dict(C=np.ones((2, 3))), r"C: expected a single-output row"),
        (dict(C=[0.0, 0.0, 0.0]), r"C: expected a nonzero output row"),
        (dict(K0=[1.0, 2.0]), r"K0: expected a single-output row of shape \(1, 3\) or length 3"),
        (dict(K_high=[]), r"K_high: expected at least one high-gain vector"),
        (dict(K_high=[[0.0, 1.0]]), r"K_high\[0\]: expected"),
        (dict(K_high=[K1, [0.0, 0.0, 0.0]]), r"K_high\[1\]: expected a nonzero high-gain direction, got all zeros"),
        (dict(K_high=5.0), r"K_high: expected a list"),
        (dict(A=[[np.nan, 0, 0], [1, 0, 0], [0, 1, 0]]), r"A: expected finite numbers, got NaN or infinite"),
        (dict(K0=[np.inf, 33.33, 100]), r"K0: expected finite numbers"),
        (dict(B=["a", 0, 0]), r"B: expected numbers"),
    ],
)
def test_bad_input_names_the_parameter(kw, pattern):
    with pytest.raises(ValueError, match=pattern):
        make(**kw)


def test_state_indices_checked():
    with pytest.raises(ValueError, match=r"velocity_index: expected an integer state index in 0..2, got 3"):
        NPIDDesign(A, B, C, K0, [K1], velocity_index=3)
    with pytest.raises(ValueError, match=r"velocity_index, position_index: expected two different"):
        NPIDDesign(A, B, C, K0, [K1], velocity_index=1, position_index=1)


def test_statespace_must_be_siso_and_strictly_proper():
    with pytest.raises(ValueError, match=r"sys: expected a strictly proper plant \(D = 0\), got D = 1"):
        NPIDDesign.from_statespace(control.ss(A, B, C, 1.0), K0, [K1])
    mimo = control.ss(A, np.hstack([B, B]), C, np.zeros((1, 2)))
    with pytest.raises(ValueError, match=r"sys: expected a single-input single-output plant, got 2 inputs"):
        NPIDDesign.from_statespace(mimo, K0, [K1])


@pytest.mark.parametrize(
    "m1, q0, pattern",
    [
        (-1.0, 0.006, r"m1: expected a value >= 0, got -1"),
        (5.0, 0.0, r"q0: expected a value > 0, got 0"),
        (5.0, -0.01, r"q0: expected a value > 0, got -0.01"),
        (float("nan"), 0.006, r"m1: expected a finite number"),
        (5.0, "wide", r"q0: expected a number, got 'wide'"),
    ],
)
def test_high_gain_coefficient_checks(m1, q0, pattern):
    with pytest.raises(ValueError, match=pattern):
        high_gain_coefficient(0.1, m1, q0)


def test_method_arguments_checked():
    d = make()
    with pytest.raises(ValueError, match=r"x: expected states with last dimension 3"):
        d.sector_value([1.0, 2.0])
    with pytest.raises(ValueError, match=r"k: expected a high-gain term index in 0..0, got 1"):
        d.sector_value([1.0, 2.0, 0.0], k=1)
    with pytest.raises(ValueError, match=r"k_coeffs: expected high-gain coefficients >= 0"):
        d.gain([1.0, 2.0, 0.0], [-1.0])
    with pytest.raises(ValueError, match=r"xi_bar: expected a value >= 0"):
        d.bibo_bound(-1.0)
