"""The ideal NPID simulator (regulator and tracking) and the Eqn (3) phase-rule model."""
import numpy as np
import pytest
import scipy.linalg

from npid_lib.theory.design import NPIDDesign, paper_design
from npid_lib.theory import phase_rule
from npid_lib.theory import regulator
from npid_lib.theory.references import ArrayReference, Ramp, Sinusoid, Step
from npid_lib.paper import srv02b

X0 = np.array([0.0, 0.5, 0.0])  # 0.5 rad position error, at rest, no integral
V_TOL = 1e-9  # largest allowed step increase of V relative to max V (integrator tolerance 1e-10)


@pytest.fixture(scope="module")
def design():
    return paper_design()


@pytest.mark.parametrize("q0", [None, 0.006])
def test_switch_rule_V_never_increases(design, q0):
    sim = regulator.simulate(design, X0, 4.0, m1=5.0, q0=q0)
    assert sim.form == ("switched" if q0 is None else "smooth")
    assert regulator.max_relative_increase(sim.V) <= V_TOL
    assert np.all(sim.Vdot <= -np.einsum("ti,ij,tj->t", sim.error, design.Q_L, sim.error) + 1e-9)
    # converges, though on the high-gain side the integrator pole of A - B (K0 + 5 K1) is slow (-0.5)
    assert sim.V[-1] < 1e-3 * sim.V[0]
    assert np.all((sim.k >= 0) & (sim.k <= 5.0))
    if q0 is None:
        assert sim.switches > 0
        # the servo slides on x' Q_k1 x = 0 for part of the run (Filippov coefficient strictly inside (0, m1))
        assert np.any((sim.k[:, 0] > 1e-6) & (sim.k[:, 0] < 5.0 - 1e-6))


def test_switched_run_applies_high_gain_only_in_sector(design):
    sim = regulator.simulate(design, X0, 3.0, m1=5.0)
    q = design.sector_value(sim.error)
    on = sim.k[:, 0] > 0
    tol = 1e-9 * np.abs(q).max()
    assert np.all(q[on] >= -tol)  # Eqn (17): never high gain where x' Q_k x < 0
    assert np.all(q[~on] <= tol)  # and here it is taken wherever it is allowed


@pytest.mark.parametrize("q0", [None, 0.006])
def test_reversed_rule_makes_V_increase(design, q0):
    sim = regulator.simulate(design, X0, 4.0, m1=5.0, q0=q0, rule="reversed")
    assert regulator.max_relative_increase(sim.V) > 1e-2
    assert np.any(sim.Vdot > 0)


def test_linear_limits_match_matrix_exponential(design):
    t_end = 1.5
    for rule, K in [("off", design.K0), ("always", design.K0 + 2.0 * design.K_high[0])]:
        sim = regulator.simulate(design, X0, t_end, m1=2.0, rule=rule, n_points=11)
        expected = scipy.linalg.expm((design.A - design.B @ K) * t_end) @ X0
        np.testing.assert_allclose(sim.x[-1], expected, rtol=1e-7, atol=1e-10)


def test_sinusoid_tracking_and_reference(design):
    ref = Sinusoid(0.2, 5.0)
    xd, xdd = ref.desired(0.3)
    xi = xdd - design.A @ xd
    assert xi[1:] == pytest.approx([0.0, 0.0], abs=1e-15)  # footnote 1: int y_d cancels
    assert ref.xi(0.3, design.A) == pytest.approx(xi, abs=1e-15)  # Eqn (24)
    x0 = ref(0.0) - np.array([0.0, 0.1, 0.0])
    lin = regulator.simulate(design, x0, 6.0, rule="off", reference=ref)
    npid = regulator.simulate(design, x0, 6.0, m1=5.0, q0=0.006, reference=ref)
    late = lin.t > 4.0
    e_lin = np.abs(lin.error[late, 1]).max()
    e_npid = np.abs(npid.error[late, 1]).max()
    assert e_npid < 0.7 * e_lin  # NPID tracks more closely (Figure 5)
    bound = design.bibo_bound(np.linalg.norm(xi) * 0 + 0.2 * 5.0 * np.hypot(5.0, srv02b.A0))
    assert np.linalg.norm(npid.error[late], axis=1).max() < bound


def test_set_point_integral_grows_error_integral_bounded(design):
    ref = Step(1.0)  # the set point y_d = 1 rad from t = 0
    sim = regulator.simulate(design, np.zeros(3), 8.0, m1=5.0, q0=0.006, reference=ref)
    assert sim.x[-1, 2] > 6.0  # int y keeps growing, about t - const
    assert np.abs(sim.error[:, 2]).max() < 1.0  # int e stays bounded
    assert abs(sim.error[-1, 1]) < 1e-6  # zero steady-state error
    assert regulator.max_relative_increase(sim.V) <= V_TOL  # xi = 0 for a set point: Theorem 1 applies


def test_ramp_reference_xi_constant(design):
    # y_d = v t: xi = xdot_d - A x_d = [a0 v, 0, 0] at every t (footnote 1, Eqn 24)
    ref = Ramp(0.5)
    for t in (0.0, 1.3, 8.0):
        x_d, xdot_d = ref.desired(t)
        assert x_d == pytest.approx([0.5, 0.5 * t, 0.25 * t * t])
        assert xdot_d - design.A @ x_d == pytest.approx([0.5 * srv02b.A0, 0.0, 0.0], abs=1e-12)
    h = 1e-6  # xdot_d is the time derivative of x_d
    assert (ref(2.0 + h) - ref(2.0 - h)) / (2 * h) == pytest.approx(ref.desired(2.0)[1], rel=1e-6)
    t = np.linspace(0.0, 8.0, 9)  # vectorised: one row per time
    assert ref.xi(t, design.A) == pytest.approx(np.tile([0.5 * srv02b.A0, 0.0, 0.0], (9, 1)), abs=1e-12)
    with pytest.raises(ValueError, match="rate"):
        Ramp(float("nan"))


@pytest.mark.parametrize("ref, first", [
    (Sinusoid(0.2, 4.0, phase=0.3, offset=0.05), 1), (Step(0.1, 1.0, initial=0.02), 1), (Ramp(-0.4, initial=0.1), 1),
    (ArrayReference([0, 1, 2], [0, 1, 0]), 1),
    # given velocities need not be the slope of y_d's interpolant: only int y_d -> y_d is checked
    (ArrayReference([0, 1, 2], [0, 1, 0], ydot=[0.5, 1.0, -1.0]), 2),
])
def test_reference_rate_is_the_derivative_of_x_d(ref, first):
    t = np.array([0.3, 0.7, 1.4, 1.9])  # away from the step instant and the array's knots
    x_d, xdot_d = ref.desired(t)
    assert np.array_equal(x_d, ref(t)) and x_d.shape == (4, 3)
    ydot, y, Y = ref.states(t)
    assert np.array_equal(xdot_d[:, 1], ydot) and np.array_equal(xdot_d[:, 2], y)  # [yddot_d, ydot_d, y_d]
    h = 1e-6
    assert (ref(t + h)[:, first:] - ref(t - h)[:, first:]) / (2 * h) == pytest.approx(xdot_d[:, first:], abs=1e-6)
    ydot_h = lambda s: ref.states(s)[0]  # noqa: E731 - the velocity the user gave, or the slope
    assert (ydot_h(t + h) - ydot_h(t - h)) / (2 * h) == pytest.approx(xdot_d[:, 0], abs=1e-5)
    for ti in t:  # one instant gives the same numbers as the vectorised call
        xd1, xdd1 = ref.desired(float(ti))
        assert np.array_equal(xd1, x_d[t == ti][0]) and np.array_equal(xdd1, xdot_d[t == ti][0])


def test_simulate_validates(design):
    with pytest.raises(ValueError, match="rule"):
        regulator.simulate(design, X0, 1.0, rule="sometimes")
    with pytest.raises(ValueError, match="x0"):
        regulator.simulate(design, [0.0, 1.0], 1.0)
    with pytest.raises(ValueError, match="t_end"):
        regulator.simulate(design, X0, 0.0)
    with pytest.raises(ValueError, match="q0"):
        regulator.simulate(design, X0, 1.0, q0=-1.0)
    with pytest.raises(ValueError, match="k_fn"):
        regulator.simulate(design, X0, 1.0, q0=0.01, k_fn=lambda e: np.array([-1.0]))
    with pytest.raises(ValueError, match="design"):
        regulator.simulate("servo", X0, 1.0)
    with pytest.raises(ValueError, match="reference"):
        regulator.simulate(design, X0, 1.0, reference=lambda t: (np.zeros(3), np.zeros(3)))
    two_state = NPIDDesign(-np.eye(2), [1, 0], [0, 1], [0, 0], [[0, 1]])
    with pytest.raises(ValueError, match="reference"):
        regulator.simulate(two_state, [0.0, 1.0], 1.0, reference=Step(1.0))  # x_d has 3 states
    with pytest.raises(ValueError, match="V"):
        regulator.max_relative_increase([1.0])


# ---------------------------------------------------------------- Eqn (3)
@pytest.mark.parametrize("reversed_rule", [False, True])
def test_phase_rule_undamped_energy_ratio(reversed_rule):
    sim = phase_rule.simulate_phase_rule(1.0, 0.0, 1.0, 1.0, 0.0, 1.0, 15.0, reversed_rule=reversed_rule)
    ratios = sim.crossing_energies[1:] / sim.crossing_energies[:-1]
    assert len(ratios) >= 5
    np.testing.assert_allclose(ratios, phase_rule.half_cycle_ratio(1.0, 1.0, reversed_rule), rtol=1e-8)


def test_phase_rule_energy_jumps_only_at_turning_points():
    sim = phase_rule.simulate_phase_rule(1.0, 0.0, 1.0, 3.0, 1.0, 0.0, 10.0, n_points=20001)
    dE = np.diff(sim.energy)
    assert np.all(dE <= 1e-9)  # undamped: energy only ever drops (at the turning points)
    assert np.sum(dE < -1e-3) >= 3


def test_phase_rule_beats_both_linear_springs_and_reversed_grows():
    m, c, k0, k1 = 1.0, 0.05, 1.0, 1.0
    npid = phase_rule.simulate_phase_rule(m, c, k0, k1, 0.0, 1.0, 30.0)
    rev = phase_rule.simulate_phase_rule(m, c, k0, k1, 0.0, 1.0, 30.0, reversed_rule=True)
    lin = phase_rule.simulate_phase_rule(m, c, k0, 0.0, 0.0, 1.0, 30.0)
    r_npid = (npid.crossing_energies[-1] / npid.crossing_energies[0]) ** (1 / (len(npid.crossing_energies) - 1))
    r_lin = (lin.crossing_energies[-1] / lin.crossing_energies[0]) ** (1 / (len(lin.crossing_energies) - 1))
    zeta = c / (2 * np.sqrt(m * k0))
    assert r_lin == pytest.approx(np.exp(-2 * np.pi * zeta / np.sqrt(1 - zeta**2)), rel=1e-6)
    assert r_npid < r_lin
    assert rev.crossing_energies[-1] > 100 * rev.crossing_energies[0]


def test_phase_rule_validates():
    with pytest.raises(ValueError, match="m"):
        phase_rule.simulate_phase_rule(0.0, 0.0, 1.0, 1.0, 1.0, 0.0, 1.0)
    with pytest.raises(ValueError, match="e0, edot0"):
        phase_rule.simulate_phase_rule(1.0, 0.0, 1.0, 1.0, 0.0, 0.0, 1.0)
    with pytest.raises(ValueError, match="k1"):
        phase_rule.half_cycle_ratio(1.0, -1.0)


def test_switch_cap_is_reported(design):
    with pytest.raises(RuntimeError, match="max_switches"):
        regulator.simulate(design, X0, 4.0, m1=5.0, max_switches=1)
    with pytest.raises(ValueError, match="max_switches"):
        regulator.simulate(design, X0, 4.0, max_switches=0)
