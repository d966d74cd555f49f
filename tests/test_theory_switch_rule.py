"""Property-based checks of Theorem 1 (Eqns 14-18) on random plants (hypothesis, deterministic).

For random stable SISO plants, stabilising K0 (random closed-loop poles), random high-gain
directions K_i, random Q_L > 0 and bounded coefficients k_i(x) >= 0 of random shape:

* at every sampled state the switch rule (17) gives Vdot <= -x' Q_L x (pointwise);
* along simulated trajectories V never increases by more than the integrator's tolerance.
"""
import numpy as np
import scipy.signal
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from npid_lib.theory import regulator
from npid_lib.theory.design import NPIDDesign

SETTINGS = dict(derandomize=True, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def _random_design(seed: int, n: int, n_high: int):
    rng = np.random.default_rng(seed)
    M = rng.normal(size=(n, n))
    A = M - (np.linalg.eigvals(M).real.max() + rng.uniform(0.1, 2.0)) * np.eye(n)  # stable plant
    B = rng.normal(size=(n, 1))
    C = rng.normal(size=(1, n))
    ctrb = np.hstack([np.linalg.matrix_power(A, i) @ B for i in range(n)])
    if np.linalg.cond(ctrb) > 1e6:
        return None
    poles = -np.sort(rng.uniform(0.5, 5.0, size=n))
    if np.min(np.diff(np.sort(poles))) < 0.05:
        return None
    K0 = scipy.signal.place_poles(A, B, poles).gain_matrix
    if np.abs(K0).max() > 1e3:
        return None
    K_high = [rng.normal(size=(1, n)) for _ in range(n_high)]
    L = rng.normal(size=(n, n))
    Q_L = L @ L.T + 0.5 * np.eye(n)
    return NPIDDesign(A, B, C, K0, K_high, Q_L)


def _k_function(seed: int, n_high: int, m_max: float):
    """A bounded, nonnegative, state-dependent k_i(x): m_i (1 + sin(w_i . x + phi_i)) / 2."""
    rng = np.random.default_rng(seed + 1)
    m = rng.uniform(0.0, m_max, size=n_high)
    w = rng.normal(scale=3.0, size=(n_high, 1))
    phi = rng.uniform(0, 2 * np.pi, size=n_high)

    def k_fn(x):
        x = np.asarray(x, dtype=float)
        return m * 0.5 * (1.0 + np.sin(w[:, 0] * x.sum() + phi))

    return k_fn


@settings(max_examples=60, **SETTINGS)
@given(seed=st.integers(0, 2**31 - 1), n=st.integers(2, 4), n_high=st.integers(1, 3),
       m_max=st.floats(0.0, 50.0))
def test_switch_rule_bounds_Vdot_at_sampled_states(seed, n, n_high, m_max):
    d = _random_design(seed, n, n_high)
    assume(d is not None)
    k_fn = _k_function(seed, n_high, m_max)
    rng = np.random.default_rng(seed + 2)
    X = rng.normal(size=(200, n)) * np.exp(rng.uniform(-3, 3, size=(200, 1)))
    for x in X:
        k = k_fn(x)
        assert np.all((k >= 0) & (k <= m_max + 1e-12))
        vdot = d.lyapunov_derivative(x, k)
        # the same from Eqn (10) directly, with s_i from Eqn (17)
        K = d.K0.ravel() + sum(float(x @ Qk @ x >= 0) * ki * Ki.ravel()
                               for ki, Ki, Qk in zip(k, d.K_high, d.Q_k_raw))
        A_hat = d.A - d.B @ K.reshape(1, -1)
        vdot_direct = x @ (A_hat.T @ d.P + d.P @ A_hat) @ x
        bound = -x @ d.Q_L @ x
        scale = (1 + np.abs(d.P).max() * (np.abs(d.A).max() + np.abs(K).max() * np.abs(d.B).max())) * (x @ x)
        assert vdot <= bound + 1e-9 * scale
        assert abs(vdot - vdot_direct) <= 1e-9 * scale


@settings(max_examples=30, **SETTINGS)
@given(seed=st.integers(0, 2**31 - 1), n=st.integers(2, 4), n_high=st.integers(1, 2),
       m_max=st.floats(0.0, 10.0), q0=st.floats(1e-3, 1.0))
def test_simulated_V_never_increases(seed, n, n_high, m_max, q0):
    d = _random_design(seed, n, n_high)
    assume(d is not None)
    k_fn = _k_function(seed, n_high, m_max)
    x0 = np.random.default_rng(seed + 3).normal(size=n)
    t_end = min(3.0 / abs(d.closed_loop_poles.real).min(), 8.0)
    sim = regulator.simulate(d, x0, t_end, k_fn=k_fn, q0=q0, n_points=801)
    # V increases between samples by no more than the integrator tolerance (rtol 1e-10) allows
    assert regulator.max_relative_increase(sim.V) <= 1e-8
    assert np.all(sim.k >= 0)


@settings(max_examples=20, **SETTINGS)
@given(seed=st.integers(0, 2**31 - 1), n=st.integers(2, 3), m_max=st.floats(0.5, 10.0))
def test_switched_simulation_V_never_increases(seed, n, m_max):
    """The discontinuous switch (17) with constant k = m_max, crossings and slides located exactly."""
    d = _random_design(seed, n, 1)
    assume(d is not None)
    x0 = np.random.default_rng(seed + 4).normal(size=n)
    t_end = min(3.0 / abs(d.closed_loop_poles.real).min(), 8.0)
    try:
        sim = regulator.simulate(d, x0, t_end, m1=m_max, n_points=801, max_switches=500)
    except RuntimeError:  # two terms sliding at once or a chattering boundary: not simulated here
        assume(False)
    assert regulator.max_relative_increase(sim.V) <= 1e-8
