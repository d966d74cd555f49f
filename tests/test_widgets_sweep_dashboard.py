"""The live sweep dashboard (notebook 12), built headless: controls drive runs, readout and figure.

The readout must show exactly the steady-state metrics of a direct ``simulate()`` call with
the same settings; the PID baseline and the m1 curve must be cached; bad settings must show
a message, not raise.
"""
from __future__ import annotations

import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from npid_lib.experiments import live_sweep  # noqa: E402
from npid_lib.plots import live_sweep as plots_live_sweep  # noqa: E402
from npid_lib import widgets  # noqa: E402
from npid_lib.servo.loop import simulate, simulate_batch  # noqa: E402
from npid_lib.servo.metrics import steady_state_metrics  # noqa: E402


@pytest.fixture
def dash():
    return widgets.live_sweep()


def _direct(**kw) -> dict:
    """Metrics of a direct simulate() call: 10 s run, 3 s discarded (the live sweep's window)."""
    args = dict(m1=5.0, q0=0.006, freq=1.0, amplitude=0.2, friction=True, quantization=True, ts=1e-3,
                q1_filter_tau=0.01)
    args.update(kw)
    return steady_state_metrics(simulate(duration=10.0, **args), settle=3.0)


def _readout_rows(dash) -> dict:
    """{label: (pid, npid)} parsed from the readout's HTML table."""
    rows = {}
    for label, pid, npid in re.findall(r"<tr><td[^>]*>([^<]+)</td><td[^>]*>([-0-9.]+)</td><td[^>]*><b>([-0-9.]+)</b>",
                                       dash.readout.value):
        rows[label] = (float(pid), float(npid))
    return rows


def _check_readout_matches(dash, **kw):
    npid, pid = _direct(**kw), _direct(**dict(kw, m1=0.0))
    assert dash.sweep_run.metrics["rms_error_rad"] == pytest.approx(npid["rms_error_rad"], rel=1e-12)
    assert dash.sweep_run.metrics["rms_command_V"] == pytest.approx(npid["rms_command_V"], rel=1e-12)
    assert dash.sweep_run.metrics["max_command_V"] == pytest.approx(npid["max_command_V"], rel=1e-12)
    assert dash.sweep_run.pid_metrics["rms_error_rad"] == pytest.approx(pid["rms_error_rad"], rel=1e-12)
    rows = _readout_rows(dash)
    # printed with 3 decimals: RMS error in mrad, commands in V
    assert rows["RMS error [mrad]"] == pytest.approx((1e3 * pid["rms_error_rad"], 1e3 * npid["rms_error_rad"]), abs=6e-4)
    assert rows["RMS command [V]"] == pytest.approx((pid["rms_command_V"], npid["rms_command_V"]), abs=6e-4)
    assert rows["peak command [V]"] == pytest.approx((pid["max_command_V"], npid["max_command_V"]), abs=6e-4)


def test_builds_with_figure4_defaults(dash):
    assert set(dash.controls) == {"m1", "q0", "freq", "amplitude", "friction", "quantization", "ts_ms", "tau_ms"}
    assert dash.controls["m1"].value == 5.0 and (dash.controls["m1"].min, dash.controls["m1"].max) == (0.0, 10.0)
    q0 = dash.controls["q0"]  # log10 q0 from about -4 to -1 on a 0.05 grid through the paper's 0.006
    assert q0.min == pytest.approx(-4.0, abs=0.05) and q0.max == pytest.approx(-1.0, abs=0.05)
    k = (np.log10(0.006) - q0.min) / q0.step
    assert k == pytest.approx(round(k), abs=1e-9)
    assert dash.error is None and dash.n_updates == 1 and dash.n_full_draws == 1
    nbagg = sys.modules["ipympl.backend_nbagg"]
    assert isinstance(dash.canvas, nbagg.Canvas)
    assert all(plt.figure(n) is not dash.figure for n in plt.get_fignums())
    assert "m1 = 5.00" in dash.readout.value and "NPID / PID" in dash.readout.value
    _check_readout_matches(dash)


def test_m1_change_matches_direct_simulation_and_moves_figure(dash):
    line = dash.artists.lines["u_npid"]
    before = np.asarray(line.get_ydata()).copy()
    dash.controls["m1"].value = 8.0
    assert dash.artists.lines["u_npid"] is line  # updated in place, not re-created
    assert np.any(np.asarray(line.get_ydata()) != before)
    np.testing.assert_array_equal(line.get_ydata(), dash.sweep_run.npid.u)
    assert "m1 = 8.00" in dash.readout.value
    _check_readout_matches(dash, m1=8.0)
    x, y = dash.artists.lines["curve_e_now"].get_data()
    assert list(x) == [8.0] and y[0] == pytest.approx(1e3 * dash.sweep_run.metrics["rms_error_rad"])


def test_m1_zero_is_the_pid_baseline(dash):
    dash.controls["m1"].value = 0.0
    m, p = dash.sweep_run.metrics, dash.sweep_run.pid_metrics
    assert m["rms_error_rad"] == p["rms_error_rad"] and m["high_gain_fraction"] == 0.0
    _check_readout_matches(dash, m1=0.0)


def test_q0_and_friction_changes_match_direct_simulation(dash):
    dash.controls["q0"].value = 0.05
    _check_readout_matches(dash, q0=0.05)
    dash.controls["friction"].value = False
    _check_readout_matches(dash, q0=0.05, friction=False)
    dash.controls["quantization"].value = False
    dash.controls["freq"].value = 6.0
    dash.controls["ts_ms"].value = 2.0
    dash.controls["tau_ms"].value = 0.0
    _check_readout_matches(dash, q0=0.05, friction=False, quantization=False, freq=6.0, ts=2e-3, q1_filter_tau=0.0)
    assert dash.error is None


def test_pid_baseline_cached_per_non_m1_setting(dash):
    model = dash.model
    assert model.pid_runs == 1 and model.curves_computed == 1
    pid = dash.sweep_run.pid
    for m in (1.0, 2.5, 7.3, 0.0, 10.0):
        dash.controls["m1"].value = m
    assert model.pid_runs == 1 and model.curves_computed == 1  # m1 alone: nothing recomputed but the NPID run
    assert dash.sweep_run.pid is pid
    dash.controls["q0"].value = 0.02  # q0 does not act at m1 = 0: PID kept, curve recomputed
    assert model.pid_runs == 1 and model.curves_computed == 2
    dash.controls["friction"].value = False
    assert model.pid_runs == 2 and model.curves_computed == 3
    dash.controls["friction"].value = True  # back to a cached setting
    assert model.pid_runs == 2 and model.curves_computed == 3
    assert dash.sweep_run.pid is pid


def test_m1_moves_use_the_fast_redraw(dash):
    fast0 = dash.n_fast_draws
    for m in (5.1, 5.2, 5.3, 5.4):
        dash.controls["m1"].value = m
    assert dash.n_fast_draws == fast0 + 4
    full0 = dash.n_full_draws
    dash.controls["amplitude"].value = 0.5  # a non-m1 setting: full draw
    assert dash.n_full_draws == full0 + 1


def test_fast_redraw_paints_what_a_full_draw_paints(dash):
    """The blitted frame equals a full draw of the same setting, pixel for pixel."""
    for m in (5.2, 5.4):
        dash.controls["m1"].value = m
    assert dash.n_fast_draws >= 2
    fast = np.asarray(dash.canvas.buffer_rgba()).copy()
    dash.figure.canvas.draw()
    full = np.asarray(dash.canvas.buffer_rgba())
    np.testing.assert_array_equal(fast, full)


def test_curve_is_simulate_batch_over_the_m1_grid(dash):
    c = dash.m1_curve
    np.testing.assert_array_equal(c.m1, np.linspace(0.0, 10.0, 21))
    b = simulate_batch(m1=c.m1, q0=(0.006,), freq=(1.0,), amplitude=0.2, duration=10.0, settle=3.0)
    np.testing.assert_allclose(c.rms_error_rad, b.rms_error_rad[:, 0, 0], rtol=1e-12)
    direct = _direct(m1=2.0)
    assert c.rms_error_rad[4] == pytest.approx(direct["rms_error_rad"], rel=1e-9)
    x, y = dash.artists.lines["curve_e"].get_data()
    np.testing.assert_allclose(y, 1e3 * c.rms_error_rad)


@pytest.mark.parametrize("control, value, name", [
    ("ts_ms", 3.0, "ts"),  # 10 s / 3 ms is not a whole number of samples
    ("ts_ms", 0.0, "ts"),
    ("ts_ms", 200.0, "ts"),  # longer than the 100 ms allowed
    ("tau_ms", -5.0, "q1_filter_tau"),
])
def test_bad_setting_shows_a_message_and_recovers(dash, control, value, name):
    good = dash.controls[control].value
    n = dash.n_updates
    dash.controls[control].value = value  # no exception escapes
    assert dash.error is not None and dash.error.startswith(name + ":")
    assert "Invalid setting" in dash.message.value and dash.message.layout.display == "block"
    assert dash.n_updates == n
    dash.controls[control].value = good
    assert dash.error is None and dash.message.layout.display == "none"
    assert dash.n_updates == n + 1


def test_setting_validation_names_the_parameter():
    with pytest.raises(ValueError, match="^m1:"):
        live_sweep.SweepSetting(m1=-1.0)
    with pytest.raises(ValueError, match="^q0:"):
        live_sweep.SweepSetting(q0=0.0)
    with pytest.raises(ValueError, match="^friction:"):
        live_sweep.SweepSetting(friction="yes")
    with pytest.raises(ValueError, match="^ts: .*got ts = 3 ms"):
        live_sweep.SweepSetting(ts=3e-3)
    with pytest.raises(ValueError, match="^colour: not a live sweep setting"):
        widgets.live_sweep(colour="red")
    with pytest.raises(ValueError, match="^m1_grid:"):
        live_sweep.LiveSweep(m1_grid=[0.0, 0.0])


def test_cache_is_bounded():
    model = live_sweep.LiveSweep(m1_grid=(0.0, 5.0))
    for k in range(live_sweep.CACHE_SIZE + 3):
        model.pid(live_sweep.SweepSetting(amplitude=0.05 + 0.01 * k))
    assert len(model._pid) == live_sweep.CACHE_SIZE


def test_static_figure_draws_the_same_numbers():
    model = live_sweep.LiveSweep()
    s = live_sweep.SweepSetting()
    run, curve = model.run(s), model.curve(s)
    fig = plt.figure()
    try:
        art = plots_live_sweep.plot_live_sweep(run, curve, fig=fig)
        np.testing.assert_array_equal(art.lines["e_npid"].get_ydata(), 1e3 * run.npid.e)
        np.testing.assert_array_equal(art.lines["e_pid"].get_ydata(), 1e3 * run.pid.e)
        assert not any(a.get_animated() for a in art.artists)  # all drawn by savefig
        labels = [ax.get_ylabel() for ax in art.axes.values()]
        assert all(re.search(r"\[.+\]|Eqn", lab) for lab in labels), labels
        assert [t.get_text() for t in art.legend.get_texts()] == ["reference y_d", "PID (m1 = 0)", "NPID (m1 as set)"]
    finally:
        plt.close(fig)


def test_frames_wait_for_the_browser_view(dash):
    """No frame is sent before a view connects; the first one is left to the view's own request."""
    canvas = dash.canvas
    dash.controls["m1"].value = 5.5
    assert canvas._data_url is None  # nothing sent, so no data URL (ipympl 0.10 would store it unprefixed)
    canvas.syncing_data_url = False  # the view said "initialized"
    deferred = dash.n_deferred_draws
    dash.controls["m1"].value = 5.6
    assert dash.n_deferred_draws == deferred + 1 and dash.n_browser_draws == 0
    canvas.handle_event({"type": "draw"})  # the view asks for its first frame
    assert dash.n_browser_draws == 1 and not canvas._png_is_old  # drawn and sent
    fast = dash.n_fast_draws
    dash.controls["m1"].value = 5.7
    assert dash.n_fast_draws == fast + 1  # from now on frames go out at once
    assert not canvas._png_is_old and canvas._data_url is None
