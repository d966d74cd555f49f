"""Trends of Section 6 on the simulated servo (Figures 4-7, Table 2), with stated tolerances.

The simulation is compared with the paper's *statements* and Table 2's ordering, not with its
magnitudes: the model's friction level, sensors and sampling are assumptions (see
npid_lib.experiments), and notebooks 09-11 discuss every difference in size.
"""
import numpy as np
import pytest

from npid_lib import experiments as ex
from npid_lib.paper import published as paper


@pytest.fixture(scope="module")
def sweep():
    return ex.figure5_sweep()


@pytest.fixture(scope="module")
def t2():
    return ex.table2()


def test_sweep_grid_is_figure5s(sweep):
    assert sweep.frequency_rad_s.tolist() == [float(w) for w in range(1, 16)]
    assert sweep.m1.tolist() == [0.0, 1.0, 2.0, 5.0]
    for name in ("rms_error_rad", "rms_command_V", "max_command_V", "residual_rad", "reduction_db"):
        assert getattr(sweep, name).shape == (4, 15)
    assert np.all(sweep.reduction_db[0] == 0.0)
    assert sweep.proportional_db == pytest.approx([0.0, 6.0206, 9.5424, 15.5630], abs=1e-3)


def test_rms_error_falls_with_m1_in_the_middle_band(sweep):
    # Figure 5: "RMS tracking error steadily decreases with increasing high gain". In the
    # middle band (3-10 rad/s, our reading) every step up in m1 lowers the error by > 1 dB.
    band = sweep.band(*ex.MIDDLE_BAND_RAD_S)
    steps = np.diff(sweep.reduction_db[:, band], axis=0)
    assert np.all(steps > 1.0)
    # ... and it falls with m1 at every frequency of the figure.
    assert np.all(np.diff(sweep.rms_error_rad, axis=0) < 0)


def test_reduction_is_below_proportional(sweep):
    # The paper: reduction "approximately proportional to the increase in k_p" and up to 15 dB.
    # The simulation gives about half the dB of proportional (8.0 dB at m1 = 5 against 15.6):
    # k1 of Eqn (35) reaches m1 only when q1 >> q0 and high gain is on part of the time.
    mid = sweep.middle_band_reduction_db()
    assert mid[1:] == pytest.approx([2.9, 4.7, 7.8], abs=0.5)
    assert np.all(mid[1:] < sweep.proportional_db[1:])
    assert sweep.reduction_db[-1].max() == pytest.approx(8.0, abs=0.5)
    assert sweep.reduction_db[-1].max() < paper.FIGURE5_MAX_REDUCTION_DB.value


def test_rms_command_grouped_up_to_10_rad_s(sweep):
    # Figure 6: "Up to 10.0 rad/sec the RMS commands are very tightly grouped". Stated band:
    # at every frequency up to 10 rad/s the RMS commands of all m1 lie within 5 % of each other
    # (measured: 2.3 % at most).
    spread = sweep.command_spread(ex.GROUPED_UP_TO_RAD_S)
    assert spread.size == 10
    assert np.all(spread < 1.05)


def test_no_command_beyond_saturation(sweep):
    # Figure 7: the hardware saturates at 10 V; no simulated command exceeds it (largest 5.6 V).
    assert sweep.max_command_V.max() <= paper.U_SATURATION_V.value
    assert sweep.max_command_V.max() == pytest.approx(5.6, abs=0.3)


def test_peak_command_rises_with_m1_at_low_frequency(sweep):
    # Figure 7: m1 = 5 "approximately doubles" the low-frequency peak. Without sensor noise the
    # simulation gives a 1.19x rise (with noise 1.67x, see test_noise_raises_peak_ratio).
    ratio = sweep.max_command_V[-1, 0] / sweep.max_command_V[0, 0]
    assert ratio == pytest.approx(1.19, abs=0.05)
    assert np.all(np.diff(sweep.max_command_V[:, 0]) > 0)


def test_table2_residual_falls_with_m1_with_friction(t2):
    # Table 2 (paper 0.0154, 0.0116, 0.0081, 0.0069 rad): strictly falling with m1.
    assert t2.freq == 1.0 and t2.amplitude == 0.2
    assert np.all(np.diff(t2.residual_rad) < 0)
    assert t2.paper_residual_rad == pytest.approx(paper.TABLE2_RESIDUAL_RAD.value)
    # Magnitudes: ours 6.3, 4.5, 3.4, 2.1 mrad, 2.5-3.3x below the measurement (see notebook 11).
    assert t2.residual_rad == pytest.approx([0.00628, 0.00445, 0.00342, 0.00208], rel=0.05)
    # Relative fall from PID to m1 = 5: paper 0.45, ours 0.33.
    assert t2.ratio_to_pid[-1] == pytest.approx(0.33, abs=0.04)
    assert t2.paper_ratio_to_pid[-1] == pytest.approx(0.448, abs=1e-3)


def test_table2_without_friction_residual_is_small_and_flat(t2):
    # Section 6.2's question: is the fall friction compensation or just stiffer control? With
    # friction off the residual is 10x smaller (sensor quantization only, ~0.6 mrad) and does
    # not fall by more than 10 % from m1 = 0 to 5: the fall with friction is friction compensation.
    off = t2.residual_no_friction_rad
    assert np.all(off < 0.15 * t2.residual_rad[0])
    assert off == pytest.approx(off[0], rel=0.10)
    assert np.all(off < t2.residual_rad)


def test_table2_frequency_choice():
    # The residual falls with m1 at the low end (1-3 rad/s, friction-dominated) but not at the
    # top, where the NPID switching itself makes harmonics even without friction.
    rmap = ex.table2_frequency_dependence()
    low = rmap.values <= 3.0
    assert np.all(np.diff(rmap.residual_rad[:, low], axis=0) < 0)
    top = rmap.values == 15.0
    assert rmap.residual_rad[-1, top] > rmap.residual_rad[0, top]
    assert rmap.residual_no_friction_rad[-1, top] > 10 * rmap.residual_no_friction_rad[0, top]


def test_figure4_runs_show_chatter_and_k1():
    runs = ex.figure4_runs()
    pid, npid = runs.summary["pid"], runs.summary["npid"]
    assert npid["rms_error_rad"] < pid["rms_error_rad"]
    assert npid["residual_rad"] < 0.5 * pid["residual_rad"]
    assert runs.npid.k1.max() <= ex.FIGURE4_M1 and runs.npid.k1.min() >= 0.0
    assert np.all(runs.pid.k1 == 0.0)
    # Section 6.1 (paper.FIGURE4_SHOWS_CHATTER): chatter, from quantization, noise and delay.
    assert paper.FIGURE4_SHOWS_CHATTER.value and runs.summary["npid"]["chatter_V"] > 0.1
    # Chatter (RMS sample-to-sample command change) grows with every non-ideal ingredient
    # Section 6.1 names, and NPID chatters more than PID under each.
    cs = runs.chatter_sources
    assert cs["ideal sensors"][1] < 0.01
    assert cs["ideal sensors"][1] < cs["quantization"][1] < cs["quantization + noise"][1]
    assert cs["quantization + noise"][1] < cs["quantization + noise, no q1 filter"][1]
    assert all(npid_c > pid_c for pid_c, npid_c in cs.values())


def test_friction_level_scales_residual():
    s = ex.sensitivity("friction_scale")
    assert np.all(np.diff(s.residual_rad[:, 0]) > 0)  # more friction, larger PID residual
    assert np.all(np.diff(s.residual_rad, axis=1) < 0)  # falling with m1 at every friction level


def test_noise_raises_peak_ratio():
    s = ex.sensitivity("noise")
    assert s.low_freq_peak_ratio[1] > s.low_freq_peak_ratio[0] + 0.3


def test_sensitivity_default_is_among_values():
    for name in ex.SENSITIVITY_PARAMETERS:
        s = ex.sensitivity(name)
        assert s.default in s.values.tolist()
        assert s.residual_rad.shape == (s.values.size, 4)
        assert np.all(s.max_command_V <= 10.0)


def test_bad_inputs_name_the_parameter():
    with pytest.raises(ValueError, match="parameter"):
        ex.sensitivity("gravity")
    with pytest.raises(ValueError, match="m1"):
        ex.figure5_sweep(m1=(1.0, 2.0))
    with pytest.raises(ValueError, match="friction"):
        ex.table2(friction=False)
    with pytest.raises(ValueError, match="u"):
        ex.chatter_index([1.0])


def test_effective_gain_explains_the_reduction():
    # The error falls in proportion to the gain it *sees*: 20 log10 of the e^2-weighted mean of
    # 1 + k1 predicts the simulated middle-band reduction within 1 dB.
    eg = ex.effective_gain(freq=(6.0,))
    assert eg.predicted_db[:, 0] == pytest.approx(eg.observed_db[:, 0], abs=1.0)
    assert np.all(eg.effective_ratio < 1.0 + eg.m1[:, None])
