"""Monte Carlo over Table 1's ranges: the draws (seeded, their distributions), certified fractions,
the simulated metrics against direct runs, and executors (process and thread pools) giving the
serial result bit for bit.
"""
from __future__ import annotations

import concurrent.futures

import numpy as np
import pytest

from npid_lib.experiments import monte_carlo as mc
from npid_lib.experiments.choices import AMPLITUDE_RAD, SETTLE_S, TABLE2_FREQ_RAD_S
from npid_lib.paper import srv02b
from npid_lib.servo.loop import simulate
from npid_lib.servo.metrics import steady_state_metrics
from npid_lib.servo.plant import ServoParams
from npid_lib.theory import robust
from npid_lib.theory.design import paper_design


def test_draws_are_seeded_and_reproducible():
    a, b = mc.sample_plants(50, seed=4), mc.sample_plants(50, seed=4)
    for k in ("a0", "b0", "coulomb_torque"):
        assert np.array_equal(getattr(a, k), getattr(b, k))
    assert not np.array_equal(a.a0, mc.sample_plants(50, seed=5).a0)


def test_normal_draws_read_the_range_as_90_percent():
    s = mc.sample_plants(40_000, seed=1, distribution="normal")
    t1 = srv02b.TABLE1
    assert s.a0.std() == pytest.approx(t1.a0.uncertainty / 1.6449, rel=0.02)
    assert s.b0.mean() == pytest.approx(t1.b0.value, abs=0.005)
    assert np.mean(np.abs(s.a0 - t1.a0.value) <= t1.a0.uncertainty) == pytest.approx(0.90, abs=0.01)
    tau = ServoParams().coulomb_torque
    assert np.mean(np.abs(s.coulomb_torque - tau) <= mc.FRICTION_HALF_RANGE * tau) == pytest.approx(0.90, abs=0.01)
    # the tails leave the box: a plant is inside with probability 0.9 ** 2
    assert s.in_box.mean() == pytest.approx(0.81, abs=0.01)


def test_uniform_draws_stay_in_the_box():
    s = mc.sample_plants(5000, seed=2, distribution="uniform")
    assert s.in_box.all()
    tau = ServoParams().coulomb_torque
    assert np.all(np.abs(s.coulomb_torque - tau) <= mc.FRICTION_HALF_RANGE * tau)
    assert s.a0.min() < 2.22 and s.a0.max() > 2.50


def test_certified_fraction_is_the_share_of_positive_definite_Q_L():
    s = mc.sample_plants(300, seed=0)
    P = paper_design().P
    want = np.mean([np.linalg.eigvalsh(-(A.T @ P + P @ A)).min() > 0
                    for A in (srv02b.state_matrices(x, x * y)[0] - srv02b.state_matrices(x, x * y)[1]
                              @ srv02b.K0_PRINTED.reshape(1, -1) for x, y in zip(s.a0, s.b0))])
    assert mc.certified_fraction(P, s) == pytest.approx(want, abs=1e-15)
    assert 0.0 < want < 1.0
    robust_P = robust.robust_lmi().P
    uniform = mc.sample_plants(300, seed=0, distribution="uniform")
    assert mc.certified_fraction(robust_P, uniform) == 1.0  # every plant in the box: the vertex theorem


@pytest.fixture(scope="module")
def few():
    return mc.sample_plants(7, seed=11, distribution="uniform")


@pytest.fixture(scope="module")
def serial(few):
    return mc.simulate_plants(few, m1=(0.0, 5.0), chunk_size=3)


def test_metrics_are_those_of_direct_runs(few, serial):
    for i in (0, 6):
        servo = few.servo(i)
        assert servo.b == pytest.approx(few.a0[i] * few.b0[i], rel=1e-15)
        for j, m1 in enumerate((0.0, 5.0)):
            got = steady_state_metrics(simulate(freq=TABLE2_FREQ_RAD_S, amplitude=AMPLITUDE_RAD, m1=m1, servo=servo),
                                       settle=SETTLE_S)
            for k, v in got.items():
                assert serial.metrics[k][i, j] == pytest.approx(v, rel=1e-9, abs=1e-12)


def test_quantiles_and_reduction(serial):
    q = serial.quantile_table("residual_rad")
    assert q.shape == (2, 3)
    assert q == pytest.approx(np.quantile(serial.metrics["residual_rad"], mc.QUANTILES, axis=0).T)
    assert np.all(np.diff(q, axis=1) >= 0)
    red = serial.quantile_table("reduction_db")
    assert red[0] == pytest.approx([0, 0, 0]) and np.all(red[1] > 0)


def test_chunking_does_not_change_the_result(few, serial):
    other = mc.simulate_plants(few, m1=(0.0, 5.0), chunk_size=100)
    for k in serial.metrics:
        assert np.array_equal(other.metrics[k], serial.metrics[k])


def test_process_pool_gives_the_serial_result_bit_for_bit(few, serial):
    with mc.process_pool(2) as pool:
        par = mc.simulate_plants(few, m1=(0.0, 5.0), chunk_size=3, executor=pool)
    for k in serial.metrics:
        assert np.array_equal(par.metrics[k], serial.metrics[k])


def test_any_executor_thread_pool_too(few, serial):
    with concurrent.futures.ThreadPoolExecutor(2) as pool:
        par = mc.simulate_plants(few, m1=(0.0, 5.0), chunk_size=2, executor=pool)
    for k in serial.metrics:
        assert np.array_equal(par.metrics[k], serial.metrics[k])


def test_robust_switching_matrix_changes_npid_not_pid(few, serial):
    q = robust.robust_lmi().design.Q_k[0]
    other = mc.simulate_plants(few, m1=(0.0, 5.0), chunk_size=3, Q_k1=q)
    assert np.array_equal(other.metrics["rms_error_rad"][:, 0], serial.metrics["rms_error_rad"][:, 0])
    assert not np.array_equal(other.metrics["rms_error_rad"][:, 1], serial.metrics["rms_error_rad"][:, 1])


@pytest.mark.parametrize("kw, name", [
    (dict(n=0), "n"), (dict(n=10, seed=-1), "seed"), (dict(n=10, distribution="cauchy"), "distribution"),
    (dict(n=10, friction_half_range=1.0), "friction_half_range"),
])
def test_bad_draws_are_named(kw, name):
    with pytest.raises(ValueError, match=f"^{name}:"):
        mc.sample_plants(**kw)


@pytest.mark.parametrize("kw, name", [
    (dict(m1=(1.0, 5.0)), "m1"), (dict(freq=0.0), "freq"), (dict(chunk_size=0), "chunk_size"),
    (dict(executor="two"), "executor"),
])
def test_bad_simulation_arguments_are_named(few, kw, name):
    with pytest.raises(ValueError, match=f"^{name}:"):
        mc.simulate_plants(few, **kw)
    with pytest.raises(ValueError, match="^samples:"):
        mc.simulate_plants([1, 2, 3])
