"""Linear high gain kp = 33.33 (1 + m1): the analysis against independent computations and simulated runs."""
from __future__ import annotations

import control
import numpy as np
import pytest

from npid_lib.paper.srv02b import A0, B_PRINTED, K0_PRINTED
from npid_lib.servo.loop import simulate
from npid_lib.servo.plant import ServoParams
from npid_lib.theory.linear_high_gain import analyse_gain, high_gain_K0, linear_high_gain, loop_transfer_function
from npid_lib.theory.references import Sinusoid, Step

SERVO = ServoParams()
LINEAR = dict(friction=False, quantization=False)


@pytest.fixture(scope="module")
def analyses():
    return {a.m1: a for a in linear_high_gain(SERVO.pot_lsb, SERVO.tach_lsb)}


def test_gains_and_the_pid_poles_of_section_6(analyses):
    assert high_gain_K0(5.0) == pytest.approx([2.778, 199.98, 100.0])
    # the printed poles of Section 6: -24.2, -12.0, -4.8
    assert np.sort(analyses[0.0].poles_continuous.real) == pytest.approx([-24.2, -12.0, -4.8], abs=0.05)


@pytest.mark.parametrize("m1", [0.0, 1.0, 2.0, 5.0])
def test_poles_are_the_roots_of_the_characteristic_polynomial(analyses, m1):
    kd, kp, ki = high_gain_K0(m1)
    b, a = B_PRINTED, A0
    roots = np.roots([1.0, a + b * kd, b * kp, b * ki])
    assert np.sort_complex(roots) == pytest.approx(analyses[m1].poles_continuous, abs=1e-9)
    assert analyses[m1].stable_continuous and analyses[m1].stable_sampled
    # sampled poles near exp(s ts) of the continuous ones at 1 ms
    assert np.sort_complex(analyses[m1].poles_sampled_s) == pytest.approx(np.sort_complex(roots), abs=1.0)


def test_loop_transfer_function_is_the_pid_times_the_plant():
    s = control.tf("s")
    kd, kp, ki = high_gain_K0(2.0)
    want = (kd * s + kp + ki / s) * control.tf([B_PRINTED], [1, A0, 0])
    got = loop_transfer_function(high_gain_K0(2.0))
    for w in (0.5, 3.0, 40.0, 300.0):
        assert complex(got(1j * w)) == pytest.approx(complex(want(1j * w)), rel=1e-9)


def test_phase_margin_falls_with_gain_and_delay(analyses):
    pm = [analyses[m].margins_sampled["phase_margin_deg"] for m in (0.0, 1.0, 2.0, 5.0)]
    assert np.all(np.diff(pm) < 0)
    for a in analyses.values():
        assert a.margins_sampled_delay1["phase_margin_deg"] < a.margins_sampled["phase_margin_deg"]
        # at the gain crossover |L| = 1
        L = loop_transfer_function(a.K)
        assert abs(complex(L(1j * a.margins_continuous["gain_crossover_rad_s"]))) == pytest.approx(1.0, rel=1e-6)


def test_upper_gain_margin_of_the_sampled_loop_is_where_it_goes_unstable(analyses):
    a = analyses[5.0]
    gm = a.margins_sampled_delay1["upper_gain_margin"]
    Ld = loop_transfer_function(a.K, 1e-3, 1)
    for factor, stable in ((0.98 * gm, True), (1.02 * gm, False)):
        cl = control.feedback(factor * Ld, 1)
        assert bool(np.all(np.abs(cl.poles()) < 1)) == stable


@pytest.mark.parametrize("m1", [0.0, 5.0])
def test_noise_to_command_gain_matches_a_seeded_simulation(analyses, m1):
    a = analyses[m1]
    run = simulate(Sinusoid(0.0, 1.0), K0=tuple(a.K), m1=0.0, noise=True, seed=3, duration=60.0, **LINEAR)
    rms = np.sqrt(np.mean(run.u[5000:] ** 2))
    assert rms == pytest.approx(a.noise_rms_command_V, rel=0.03)  # 55,000 samples: about 1 % sampling error


@pytest.mark.parametrize("m1", [1.0, 5.0])
def test_tracking_gain_matches_the_linear_simulated_loop(analyses, m1):
    a = analyses[m1]
    run = simulate(freq=5.0, K0=tuple(a.K), m1=0.0, duration=20.0, **LINEAR)
    rms = np.sqrt(np.mean(run.e[10000:] ** 2))
    assert rms == pytest.approx(0.2 * a.tracking_gain[4] / np.sqrt(2), rel=0.01)


def test_step_overshoot_matches_the_linear_simulated_step(analyses):
    a = analyses[2.0]
    run = simulate(Step(0.01), K0=tuple(a.K), m1=0.0, duration=3.0, **LINEAR)
    assert np.max(np.abs(run.u)) < 10  # unsaturated: linear
    assert (run.y.max() - 0.01) / 0.01 == pytest.approx(a.step_overshoot_sampled, abs=2e-3)
    assert a.step_peak_command_V_per_rad == pytest.approx(a.K[1], rel=1e-9)  # kp on the step at t = 0


@pytest.mark.parametrize("m1", [0.0, 1.0, 5.0])
def test_zeros_are_the_pid_roots_and_minus_ki_over_kp(analyses, m1):
    a = analyses[m1]
    kd, kp, ki = a.K
    for z in a.controller_zeros:
        assert abs(kd * z ** 2 + kp * z + ki) < 1e-9 * kp
    assert a.reference_zero == pytest.approx(-ki / kp)
    real = a.poles_continuous[np.abs(a.poles_continuous.imag) < 1e-9].real
    assert a.slow_pole == pytest.approx(real.max())


def test_at_m1_5_the_zeros_are_apart_and_the_slow_pole_sits_on_minus_ki_over_kp(analyses):
    a = analyses[5.0]
    assert np.sort(a.controller_zeros.real) == pytest.approx([-71.48, -0.504], abs=0.01)  # not a double zero
    assert a.slow_pole == pytest.approx(-0.504, abs=0.001)
    assert abs(a.slow_pole - a.reference_zero) < 0.01 * abs(a.slow_pole)  # nearly cancelled in y/r
    assert np.all(np.abs(analyses[0.0].controller_zeros + 6.0) < 0.11)  # the PID's near-double zero at -6


@pytest.mark.parametrize("m1", [0.0, 5.0])
def test_slow_mode_amplitude_is_the_late_step_response(analyses, m1):
    a = analyses[m1]
    kd, kp, ki = a.K
    t = np.linspace(0.0, 4.0, 40001)
    y = control.step_response(control.tf([B_PRINTED * kp, B_PRINTED * ki], [1.0, A0 + B_PRINTED * kd,
                                                                               B_PRINTED * kp, B_PRINTED * ki]),
                              T=t).outputs
    i = np.searchsorted(t, 2.0)  # the faster poles have died out
    assert (y[i] - 1.0) == pytest.approx(a.slow_mode_step_residue * np.exp(a.slow_pole * t[i]), rel=1e-3)


@pytest.mark.parametrize("m1", [0.0, 5.0])
def test_load_disturbance_response_integrates_the_loop(analyses, m1):
    import scipy.integrate

    a = analyses[m1]
    kd, kp, ki = a.K

    def f(_t, x):
        v, y, z = x
        u = -kd * v - kp * y + ki * z + 1.0  # 1 V step at the plant input
        return [-A0 * v + B_PRINTED * u, v, -y]

    sol = scipy.integrate.solve_ivp(f, (0.0, 4.0), [0.0, 0.0, 0.0], t_eval=a.disturbance_times_s,
                                    rtol=1e-10, atol=1e-13, method="LSODA")
    assert a.disturbance_y_rad == pytest.approx(sol.y[1], rel=1e-3, abs=1e-7)


def test_the_stiff_loop_holds_a_load_disturbance_longer(analyses):
    pid, stiff = analyses[0.0], analyses[5.0]
    assert 1e3 * stiff.disturbance_y_rad == pytest.approx([3.07, 1.85, 0.68], abs=0.01)
    assert np.all(stiff.disturbance_y_rad > pid.disturbance_y_rad)  # a slow tail ...
    assert stiff.disturbance_peak_rad < pid.disturbance_peak_rad / 3  # ... after a smaller peak


def test_step_overshoot_is_that_of_the_derivative_on_the_measurement(analyses):
    a = analyses[0.0]
    kd, kp, ki = a.K
    den = [1.0, A0 + B_PRINTED * kd, B_PRINTED * kp, B_PRINTED * ki]
    t = np.linspace(0.0, 3.0, 30001)
    on_error = control.step_response(control.tf([B_PRINTED * kd, B_PRINTED * kp, B_PRINTED * ki], den), T=t)
    assert a.step_overshoot_continuous == pytest.approx(0.189, abs=0.001)
    assert float(on_error.outputs.max() - 1.0) == pytest.approx(0.147, abs=0.001)  # a different number


def test_bad_inputs_name_the_parameter():
    with pytest.raises(ValueError, match="m1"):
        high_gain_K0(-1.0)
    with pytest.raises(ValueError, match="noise_pot_rad"):
        analyse_gain(1.0, -1.0, 0.0)
    with pytest.raises(ValueError, match="delay_samples"):
        loop_transfer_function(K0_PRINTED, None, 1)
