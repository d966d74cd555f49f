"""The experiments of Section 6 on the simulated SRV-02B: Figure 4, Figures 5-7, Table 2, sensitivity.

One definition of each experiment, shared by the notebooks (09-11) and by
``python -m npid_lib reproduce``. Everything is deterministic (sensor noise, where used, is
seeded) and returned as plain dataclasses of numpy arrays. This module draws nothing.

Choices the paper does not state (each is a module constant, and each has a sensitivity study)

* **Table 2's reference.** The paper gives neither frequency nor amplitude. We use
  :data:`TABLE2_FREQ_RAD_S` = 1 rad/s and :data:`TABLE2_AMPLITUDE_RAD` = 0.2 rad: Figure 5's
  amplitude and its lowest frequency, where the desired velocity (at most 0.2 rad/s) is smallest
  and every reversal is slow, so that friction and stiction dominate the error left after the
  sinusoid is removed -- the condition Section 5 names ("the influence of static friction is
  greatest when desired velocities and accelerations are small") and the premise of the
  residual test of Section 6.2 ("friction ... will make the dominant contribution to this
  residual"). :func:`table2_frequency_dependence` and :func:`table2_amplitude_dependence` show
  how the residuals move with that choice.
* **Figure 4's run.** Not stated either. :data:`FIGURE4_FREQ_RAD_S` = 1 rad/s and 0.2 rad (the
  Table 2 reference), m1 = 5 as stated, and seeded sensor noise of one ADC level switched ON:
  Section 6.1 attributes the chatter of Figure 4 to "sensor quantization and other noise and
  sampling delay", so the run that shows it includes them.
* **The middle frequency band** of Section 6.1 is not given numerically; we take
  :data:`MIDDLE_BAND_RAD_S` = 3 to 10 rad/s (above the friction-dominated low end, below the
  top of the range where the low-gain PID itself runs out of bandwidth).
* Figures 5-7 and Table 2 use the simulator's defaults (:mod:`npid_lib.servo`,
  :mod:`npid_lib.controller`): 1 ms sampling, 12-bit ADC, 10 ms q1 filter, Coulomb friction
  0.703 V (Table 1's 0.015 N m through R / Kt), no noise, no delay, 10 s runs of which the
  first 3 s are discarded.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .. import _checks
from ..paper import published as paper
from ..servo.plant import ServoParams
from ..servo.loop import SimResult, simulate, simulate_batch, steady_state_metrics, window_start

#: m1 values of Figures 5-7 and Table 2 (m1 = 0 is the linear PID).
M1_VALUES = tuple(float(m) for m in paper.FIGURE5_M1)
#: Figure 5's frequencies, 1 to 15 rad/s in 1 rad/s steps [rad/s].
FREQUENCIES_RAD_S = tuple(float(w) for w in range(1, 16))
#: Figure 5's amplitude [rad].
AMPLITUDE_RAD = float(paper.FIGURE5_AMPLITUDE_RAD.value)
#: Table 2's reference frequency (our choice, see the module docstring) [rad/s].
TABLE2_FREQ_RAD_S = 1.0
#: Table 2's reference amplitude (our choice: Figure 5's) [rad].
TABLE2_AMPLITUDE_RAD = AMPLITUDE_RAD
#: Figure 4's reference frequency [rad/s] and amplitude [rad] (our choice).
FIGURE4_FREQ_RAD_S = 1.0
FIGURE4_AMPLITUDE_RAD = AMPLITUDE_RAD
#: Figure 4's m1 (stated in Section 6.1).
FIGURE4_M1 = float(paper.FIGURE4_M1.value)
#: "Middle frequency range" of Section 6.1 (our reading) [rad/s].
MIDDLE_BAND_RAD_S = (3.0, 10.0)
#: Upper end of the tight grouping of RMS commands (Section 6.1) [rad/s].
GROUPED_UP_TO_RAD_S = float(paper.FIGURE6_COMMANDS_GROUPED_BELOW_RAD_S.value)
#: Run length and discarded transient of every run [s].
DURATION_S = 10.0
SETTLE_S = 3.0
#: Seed of the sensor noise where noise is on.
SEED = 0


# ===================================================================== Figure 4
@dataclass
class Figure4Runs:
    """PID and NPID tracking the same sinusoid (Figure 4), plus chatter measures.

    Attributes
    ----------
    pid, npid : SimResult
        The m1 = 0 and m1 = :data:`FIGURE4_M1` runs (full time series).
    freq, amplitude : float
        Reference [rad/s], [rad].
    window_start_s : float
        Start of the steady-state window used by ``summary`` [s].
    summary : dict
        ``{"pid": {...}, "npid": {...}}`` with the steady-state metrics of
        :func:`~npid_lib.simulate.steady_state_metrics` plus ``chatter_V`` (RMS sample-to-sample
        change of the command, :func:`chatter_index`) and ``mean_k1`` (mean high-gain coefficient).
    chatter_sources : dict
        Chatter index [V] of the NPID and PID runs under increasingly non-ideal sensing:
        keys ``"ideal sensors"``, ``"quantization"``, ``"quantization + noise"``,
        ``"quantization + noise, no q1 filter"``, ``"quantization + noise + 1-sample delay"``;
        each value ``(pid_chatter_V, npid_chatter_V)``.
    settings : dict
        The simulate() keywords of the two runs.
    """

    pid: SimResult
    npid: SimResult
    freq: float
    amplitude: float
    window_start_s: float
    summary: dict
    chatter_sources: dict
    settings: dict = field(default_factory=dict)


def chatter_index(u, start: int = 0) -> float:
    """RMS sample-to-sample change of the command from sample ``start`` on [V].

    A smooth command tracking a 1 rad/s sinusoid changes by millivolts per 1 ms sample; the
    chatter of Figure 4 (switching driven by sensor quantization and noise) shows up as changes
    of tenths of a volt.

    Parameters
    ----------
    u : array_like, shape (N,)
        Command sequence [V].
    start : int
        First sample used.
    """
    u = _checks.finite_array("u", u).ravel()[int(start):]
    if u.size < 2:
        raise ValueError(f"u: expected at least 2 samples after start = {start}, got {u.size}")
    return float(np.sqrt(np.mean(np.diff(u) ** 2)))


def _summary(run: SimResult) -> dict:
    m = steady_state_metrics(run, settle=SETTLE_S)
    i0 = window_start(run.t.size, run.ts, SETTLE_S, run.freq)
    m["chatter_V"] = chatter_index(run.u, i0)
    m["mean_k1"] = float(np.mean(run.k1[i0:]))
    return m


def figure4_runs(freq: float = FIGURE4_FREQ_RAD_S, amplitude: float = FIGURE4_AMPLITUDE_RAD,
                 m1: float = FIGURE4_M1, noise: bool = True, seed: int = SEED) -> Figure4Runs:
    """Figure 4: motion, error, control and k1(t) for PID and NPID tracking one sinusoid.

    Parameters
    ----------
    freq : float
        Reference frequency [rad/s] (default 1, our choice).
    amplitude : float
        Reference amplitude [rad] (default 0.2).
    m1 : float
        NPID maximum high-gain coefficient of Eqn (35) [1] (paper: 5).
    noise : bool
        Seeded Gaussian sensor noise of one ADC level (default on, see the module docstring).
    seed : int
        Noise seed.

    Returns
    -------
    Figure4Runs
    """
    kw = dict(freq=_checks.positive("freq", freq), amplitude=_checks.nonnegative("amplitude", amplitude),
              duration=DURATION_S, noise=bool(noise), seed=seed)
    m1 = _checks.nonnegative("m1", m1)
    pid = simulate(m1=0.0, **kw)
    npid = simulate(m1=m1, **kw)
    i0 = window_start(pid.t.size, pid.ts, SETTLE_S, pid.freq)
    sources = {}
    variants = (("ideal sensors", dict(quantization=False, noise=False)),
                ("quantization", dict(noise=False)),
                ("quantization + noise", dict(noise=True)),
                ("quantization + noise, no q1 filter", dict(noise=True, q1_filter_tau=0.0)),
                ("quantization + noise + 1-sample delay", dict(noise=True, delay_samples=1)))
    base = {k: v for k, v in kw.items() if k != "noise"}
    for name, extra in variants:
        pair = []
        for m in (0.0, m1):
            r = simulate(m1=m, **base, **extra)
            pair.append(chatter_index(r.u, i0))
        sources[name] = tuple(pair)
    return Figure4Runs(pid=pid, npid=npid, freq=kw["freq"], amplitude=kw["amplitude"],
                       window_start_s=float(pid.t[i0]), summary={"pid": _summary(pid), "npid": _summary(npid)},
                       chatter_sources=sources, settings=dict(kw, m1=m1))


# ===================================================================== Figures 5-7
@dataclass
class Figure5Sweep:
    """The Figure 5-7 grid: steady-state metrics for m1 x frequency.

    Attributes
    ----------
    frequency_rad_s : (F,) [rad/s]
    m1 : (M,) [1]
    rms_error_rad, rms_command_V, max_command_V, residual_rad, high_gain_fraction : (M, F)
        Steady-state metrics (Figure 5, 6, 7; Table 2's residual; fraction of samples in high gain).
    reduction_db : (M, F)
        Figure 5's error reduction relative to the PID row (m1 = 0):
        20 log10(rms_error[m1 = 0] / rms_error[m1]) [dB]; 0 for the PID row.
    proportional_db : (M,)
        The reduction "proportional to the increase in k_p": 20 log10(1 + m1) [dB].
    settings : dict
        Keywords of the batch (amplitude, friction, ts, ...).
    """

    frequency_rad_s: np.ndarray
    m1: np.ndarray
    rms_error_rad: np.ndarray
    rms_command_V: np.ndarray
    max_command_V: np.ndarray
    residual_rad: np.ndarray
    high_gain_fraction: np.ndarray
    reduction_db: np.ndarray
    proportional_db: np.ndarray
    settings: dict = field(default_factory=dict)

    def band(self, lo: float, hi: float) -> np.ndarray:
        """Boolean mask of the frequencies in [lo, hi] [rad/s]."""
        return (self.frequency_rad_s >= lo - 1e-9) & (self.frequency_rad_s <= hi + 1e-9)

    def middle_band_reduction_db(self, band=MIDDLE_BAND_RAD_S) -> np.ndarray:
        """Mean error reduction over the middle band, one value per m1 [dB]."""
        return self.reduction_db[:, self.band(*band)].mean(axis=1)

    def command_spread(self, up_to: float = GROUPED_UP_TO_RAD_S) -> np.ndarray:
        """Per frequency up to ``up_to``: max over m1 / min over m1 of the RMS command [1]."""
        rc = self.rms_command_V[:, self.band(-np.inf, up_to)]
        return rc.max(axis=0) / rc.min(axis=0)


def _m1_axis(m1) -> np.ndarray:
    arr = np.atleast_1d(_checks.finite_array("m1", m1)).ravel()
    if arr.size == 0 or arr[0] != 0.0:
        raise ValueError(f"m1: expected values starting with 0 (the PID reference row), got {arr.tolist()}")
    for v in arr:
        _checks.nonnegative("m1", v)
    return arr


def figure5_sweep(m1=M1_VALUES, freq=FREQUENCIES_RAD_S, amplitude: float = AMPLITUDE_RAD, **batch_kw) -> Figure5Sweep:
    """Figures 5-7: RMS error, RMS command and peak command over frequency, for each m1.

    Parameters
    ----------
    m1 : sequence of float
        Maximum high-gain coefficients, the first 0 (PID) [1] (default 0, 1, 2, 5).
    freq : sequence of float
        Sinusoid frequencies [rad/s] (default 1, 2, ..., 15).
    amplitude : float
        Sinusoid amplitude [rad] (0.2).
    **batch_kw
        Passed to :func:`~npid_lib.simulate.simulate_batch` (``friction``, ``ts``,
        ``quantization``, ``noise``, ``q1_filter_tau``, ``servo``, ...).

    Returns
    -------
    Figure5Sweep
    """
    m1s = _m1_axis(m1)
    batch_kw.setdefault("duration", DURATION_S)
    batch_kw.setdefault("settle", SETTLE_S)
    batch_kw.setdefault("seed", SEED)
    b = simulate_batch(m1=m1s, q0=(float(paper.Q0.value),), freq=freq, amplitude=amplitude, **batch_kw)
    g = {k: v[:, 0, :] for k, v in b.metrics().items()}
    red = 20.0 * np.log10(g["rms_error_rad"][0] / g["rms_error_rad"])
    return Figure5Sweep(frequency_rad_s=b.freq, m1=b.m1, reduction_db=red,
                        proportional_db=20.0 * np.log10(1.0 + b.m1), settings=b.settings, **g)


# ===================================================================== Table 2
@dataclass
class Table2Result:
    """Table 2: motion-error residual for each m1, with friction on and off, beside the paper.

    Attributes
    ----------
    m1 : (M,) [1]
    residual_rad : (M,)
        Residual with friction (the reproduction of Table 2) [rad].
    residual_no_friction_rad : (M,)
        Same runs on a frictionless servo [rad].
    paper_residual_rad : (M,)
        Table 2 as printed [rad] (NaN for an m1 the paper does not list).
    rms_error_rad, rms_error_no_friction_rad : (M,)
        Total RMS tracking error of the same runs [rad].
    freq, amplitude : float
        The reference used [rad/s], [rad].
    """

    m1: np.ndarray
    residual_rad: np.ndarray
    residual_no_friction_rad: np.ndarray
    paper_residual_rad: np.ndarray
    rms_error_rad: np.ndarray
    rms_error_no_friction_rad: np.ndarray
    freq: float
    amplitude: float
    settings: dict = field(default_factory=dict)

    @property
    def ratio_to_pid(self) -> np.ndarray:
        """Our residual over our PID residual, per m1 [1]."""
        return self.residual_rad / self.residual_rad[0]

    @property
    def paper_ratio_to_pid(self) -> np.ndarray:
        """The paper's residual over its PID residual, per m1 [1]."""
        return self.paper_residual_rad / self.paper_residual_rad[0]


def paper_table2(m1) -> np.ndarray:
    """Table 2's printed residuals [rad] for the given m1 values (NaN where not printed)."""
    printed = dict(zip(paper.TABLE2_M1, paper.TABLE2_RESIDUAL_RAD.value))
    return np.array([printed.get(float(m), np.nan) for m in np.atleast_1d(m1)], dtype=float)


def table2(m1=M1_VALUES, freq: float = TABLE2_FREQ_RAD_S, amplitude: float = TABLE2_AMPLITUDE_RAD,
           **batch_kw) -> Table2Result:
    """Table 2: residual after removing the least-squares sinusoid at ``freq``, friction on and off.

    The residual is that of :func:`~npid_lib.simulate.steady_state_metrics`: the RMS of the true
    error over whole reference periods after 3 s, once a sin + b cos + c at the reference
    frequency has been fitted and removed.

    Parameters
    ----------
    m1 : sequence of float
        Maximum high-gain coefficients, the first 0 [1] (default 0, 1, 2, 5).
    freq : float
        Reference frequency [rad/s] (default 1, see the module docstring).
    amplitude : float
        Reference amplitude [rad] (default 0.2).
    **batch_kw
        Passed to :func:`figure5_sweep` (``ts``, ``servo``, ``q1_filter_tau``, ...), but not
        ``friction``, which this function sets both ways.

    Returns
    -------
    Table2Result
    """
    if "friction" in batch_kw:
        raise ValueError("friction: table2 runs both with and without friction; do not pass it")
    freq = _checks.positive("freq", freq)
    on = figure5_sweep(m1=m1, freq=(freq,), amplitude=amplitude, friction=True, **batch_kw)
    off = figure5_sweep(m1=m1, freq=(freq,), amplitude=amplitude, friction=False, **batch_kw)
    return Table2Result(m1=on.m1, residual_rad=on.residual_rad[:, 0], residual_no_friction_rad=off.residual_rad[:, 0],
                        paper_residual_rad=paper_table2(on.m1), rms_error_rad=on.rms_error_rad[:, 0],
                        rms_error_no_friction_rad=off.rms_error_rad[:, 0], freq=freq,
                        amplitude=float(amplitude), settings=on.settings)


@dataclass
class ResidualMap:
    """Table 2's residual over a swept reference setting (frequency or amplitude).

    Attributes
    ----------
    parameter : str
        ``"frequency"`` or ``"amplitude"``.
    unit : str
    values : (V,)
        The swept setting.
    m1 : (M,)
    residual_rad, residual_no_friction_rad : (M, V) [rad]
    """

    parameter: str
    unit: str
    values: np.ndarray
    m1: np.ndarray
    residual_rad: np.ndarray
    residual_no_friction_rad: np.ndarray


def table2_frequency_dependence(m1=M1_VALUES, freq=FREQUENCIES_RAD_S,
                                amplitude: float = TABLE2_AMPLITUDE_RAD) -> ResidualMap:
    """Table 2's residual at every Figure 5 frequency (friction on and off), amplitude fixed."""
    on = figure5_sweep(m1=m1, freq=freq, amplitude=amplitude, friction=True)
    off = figure5_sweep(m1=m1, freq=freq, amplitude=amplitude, friction=False)
    return ResidualMap("frequency", "rad/s", on.frequency_rad_s, on.m1, on.residual_rad, off.residual_rad)


def table2_amplitude_dependence(m1=M1_VALUES, amplitudes=(0.05, 0.1, 0.2, 0.4),
                                freq: float = TABLE2_FREQ_RAD_S) -> ResidualMap:
    """Table 2's residual for several reference amplitudes [rad] at ``freq`` [rad/s]."""
    amps = np.atleast_1d(_checks.finite_array("amplitudes", amplitudes)).ravel()
    rows = [table2(m1=m1, freq=freq, amplitude=float(a)) for a in amps]
    return ResidualMap("amplitude", "rad", amps, rows[0].m1, np.stack([r.residual_rad for r in rows], axis=1),
                       np.stack([r.residual_no_friction_rad for r in rows], axis=1))


# ===================================================================== sensitivity
#: The assumptions the paper does not state, with the values swept and their units.
SENSITIVITY_PARAMETERS = {
    "friction_scale": ("x Table 1 Coulomb torque", (0.5, 1.0, round(ServoParams().physical_gain_ratio, 2), 3.0)),
    "static_ratio": ("F_s / F_c", (1.0, 1.5, 2.0)),
    "adc_bits": ("bits", (10, 12, 14, 16)),
    "ts": ("s", (0.5e-3, 1e-3, 2e-3, 5e-3)),
    "q1_filter_tau": ("s", (0.0, 0.005, 0.01, 0.02)),
    "noise": ("ADC levels rms", (0.0, 1.0)),
}


@dataclass
class Sensitivity:
    """How the headline numbers move with one assumption the paper does not state.

    Attributes
    ----------
    parameter : str
        A key of :data:`SENSITIVITY_PARAMETERS`.
    unit : str
    values : (V,)
        The values swept (the simulator's default is among them).
    default : float
        The simulator's default value.
    m1 : (M,)
    residual_rad : (V, M)
        Table 2 residual at :data:`TABLE2_FREQ_RAD_S` [rad].
    middle_band_reduction_db : (V, M)
        Figure 5 error reduction averaged over :data:`MIDDLE_BAND_RAD_S` [dB].
    max_reduction_db : (V,)
        Largest reduction for the largest m1 over all frequencies [dB] (paper: up to 15).
    command_spread : (V,)
        Largest max/min over m1 of the RMS command, frequencies up to 10 rad/s [1].
    low_freq_peak_ratio : (V,)
        Peak command of the largest m1 over the PID's at 1 rad/s [1] (paper: about 2).
    max_command_V : (V,)
        Largest command over the whole grid [V] (hardware limit 10 V).
    """

    parameter: str
    unit: str
    values: np.ndarray
    default: float
    m1: np.ndarray
    residual_rad: np.ndarray
    middle_band_reduction_db: np.ndarray
    max_reduction_db: np.ndarray
    command_spread: np.ndarray
    low_freq_peak_ratio: np.ndarray
    max_command_V: np.ndarray


def _sweep_kwargs(parameter: str, value: float) -> dict:
    servo = ServoParams()
    if parameter == "friction_scale":
        return dict(servo=servo.replace(coulomb_torque=servo.coulomb_torque * value))
    if parameter == "static_ratio":
        return dict(servo=servo.replace(static_ratio=float(value)))
    if parameter == "adc_bits":
        return dict(servo=servo.replace(adc_bits=int(value)))
    if parameter == "ts":
        return dict(ts=float(value))
    if parameter == "q1_filter_tau":
        return dict(q1_filter_tau=float(value))
    if parameter == "noise":
        if value == 0:
            return dict(noise=False)
        lsb = servo.adc_lsb * value
        return dict(noise=True, servo=servo.replace(noise_pot=lsb, noise_tach=lsb))
    raise ValueError(f"parameter: expected one of {sorted(SENSITIVITY_PARAMETERS)}, got {parameter!r}")


_DEFAULTS = {"friction_scale": 1.0, "static_ratio": 1.0, "adc_bits": 12, "ts": 1e-3, "q1_filter_tau": 0.01,
             "noise": 0.0}


def sensitivity(parameter: str, values=None, m1=M1_VALUES) -> Sensitivity:
    """Sweep one unstated assumption and recompute the Figure 5-7 and Table 2 headline numbers.

    Parameters
    ----------
    parameter : str
        ``"friction_scale"`` (multiplier of Table 1's 0.015 N m; 1.98 is the inertia-route
        conversion of :mod:`npid_lib.servo`), ``"static_ratio"`` (stiction F_s / F_c),
        ``"adc_bits"`` (ADC resolution over +-10 V), ``"ts"`` (sample period [s]),
        ``"q1_filter_tau"`` (low-pass on q1 [s]), ``"noise"`` (sensor noise, ADC levels rms).
    values : sequence, optional
        Values to sweep; default those of :data:`SENSITIVITY_PARAMETERS`.
    m1 : sequence of float
        m1 values, the first 0 [1].

    Returns
    -------
    Sensitivity
    """
    if parameter not in SENSITIVITY_PARAMETERS:
        raise ValueError(f"parameter: expected one of {sorted(SENSITIVITY_PARAMETERS)}, got {parameter!r}")
    unit, default_values = SENSITIVITY_PARAMETERS[parameter]
    vals = np.atleast_1d(_checks.finite_array("values", default_values if values is None else values)).ravel()
    i_t2 = FREQUENCIES_RAD_S.index(TABLE2_FREQ_RAD_S)
    res, mid, mx, spread, peak, umax = [], [], [], [], [], []
    for v in vals:
        s = figure5_sweep(m1=m1, **_sweep_kwargs(parameter, float(v)))
        res.append(s.residual_rad[:, i_t2])
        mid.append(s.middle_band_reduction_db())
        mx.append(float(s.reduction_db[-1].max()))
        spread.append(float(s.command_spread().max()))
        peak.append(float(s.max_command_V[-1, 0] / s.max_command_V[0, 0]))
        umax.append(float(s.max_command_V.max()))
    return Sensitivity(parameter=parameter, unit=unit, values=vals, default=float(_DEFAULTS[parameter]),
                       m1=_m1_axis(m1), residual_rad=np.array(res), middle_band_reduction_db=np.array(mid),
                       max_reduction_db=np.array(mx), command_spread=np.array(spread),
                       low_freq_peak_ratio=np.array(peak), max_command_V=np.array(umax))


def all_sensitivities() -> dict:
    """:func:`sensitivity` for every key of :data:`SENSITIVITY_PARAMETERS`, by name."""
    return {p: sensitivity(p) for p in SENSITIVITY_PARAMETERS}


# ===================================================================== comparison with the paper
def figure5_comparison(sweep: Figure5Sweep) -> list[dict]:
    """The statements of Section 6.1 on Figures 5-7, each beside what the simulation gives.

    Returns
    -------
    list of dict
        Each with ``statement`` (the paper's words, shortened), ``source``, ``paper`` (the
        published value or claim) and ``ours`` (the simulated value), as strings.
    """
    big = int(np.argmax(sweep.m1))
    mid = sweep.middle_band_reduction_db()
    spread = sweep.command_spread()
    lo_peak = sweep.max_command_V[big, 0] / sweep.max_command_V[0, 0]
    m1_1 = np.flatnonzero(sweep.m1 == 1.0)
    band12 = sweep.band(1.0, 2.0)
    rows = [
        dict(statement=f"largest error reduction at m1 = {sweep.m1[big]:g}", source=paper.FIGURE5_MAX_REDUCTION_DB.source,
             paper=f"{paper.FIGURE5_MAX_REDUCTION_DB.value:.0f} dB ('as much as')",
             ours=f"{sweep.reduction_db[big].max():.1f} dB at {sweep.frequency_rad_s[np.argmax(sweep.reduction_db[big])]:g} rad/s"),
    ]
    for i in range(1, sweep.m1.size):
        rows.append(dict(
            statement=f"middle-band reduction, m1 = {sweep.m1[i]:g} (k_p x {1 + sweep.m1[i]:g})",
            source=paper.FIGURE5_MIDDLE_BAND_PROPORTIONAL.source,
            paper=f"~ proportional: {sweep.proportional_db[i]:.1f} dB",
            ours=f"{mid[i]:.1f} dB (mean over {MIDDLE_BAND_RAD_S[0]:g}-{MIDDLE_BAND_RAD_S[1]:g} rad/s)"))
    rows.append(dict(statement=f"RMS commands tightly grouped up to {GROUPED_UP_TO_RAD_S:g} rad/s",
                     source=paper.FIGURE6_COMMANDS_GROUPED_BELOW_RAD_S.source, paper="tightly grouped",
                     ours=f"max/min over m1 at most {spread.max():.3f}"))
    if m1_1.size:
        d = sweep.rms_command_V[m1_1[0], band12] - sweep.rms_command_V[0, band12]
        rows.append(dict(statement="m1 = 1 RMS command below PID's at 1-2 rad/s",
                         source=paper.FIGURE6_M1_1_LOWER_BAND_RAD_S.source, paper="lower",
                         ours=("lower" if np.all(d < 0) else "higher") + f" by {np.abs(d).max() * 1e3:.1f} mV at most"))
    rows.append(dict(statement=f"peak command at 1 rad/s, m1 = {sweep.m1[big]:g} over PID",
                     source=paper.FIGURE7_M1_5_PEAK_RATIO_LOW_FREQ.source,
                     paper=f"~ {paper.FIGURE7_M1_5_PEAK_RATIO_LOW_FREQ.value:.0f}", ours=f"{lo_peak:.2f}"))
    rows.append(dict(statement="largest command anywhere on the grid", source=paper.U_SATURATION_V.source,
                     paper=f"saturates at {paper.U_SATURATION_V.value:.0f} V", ours=f"{sweep.max_command_V.max():.2f} V"))
    return rows


# ===================================================================== why the reduction is below proportional
def effective_gain_ratio(result: SimResult, settle: float = SETTLE_S) -> float:
    """Error-power-weighted mean stiffness ratio over the steady-state window [1].

    With K1 = [0, k_p, 0] (Section 6: K1's position entry equals K0's 33.33 V/rad), the
    proportional gain at sample k is k_p (1 + k1_k). Weighting 1 + k1 by e^2 gives the gain
    increase the error actually sees: sum((1 + k1) e^2) / sum(e^2). If the error falls in
    proportion to the gain (Section 6.1), the reduction is 20 log10 of this ratio [dB].

    Parameters
    ----------
    result : SimResult
        One run of :func:`~npid_lib.simulate.simulate`.
    settle : float
        Transient discarded [s].
    """
    i0 = window_start(result.t.size, result.ts, settle, result.freq)
    e2 = result.e[i0:] ** 2
    return float(np.sum((1.0 + result.k1[i0:]) * e2) / np.sum(e2))


@dataclass
class EffectiveGain:
    """How much of m1 the error sees, per m1 (rows) and frequency (columns).

    Attributes
    ----------
    m1 : (M,), frequency_rad_s : (F,)
    mean_k1 : (M, F)
        Time-mean of k1 over the window [1].
    high_gain_fraction : (M, F)
        Fraction of samples with k1 > 0 [1].
    effective_ratio : (M, F)
        :func:`effective_gain_ratio` [1].
    predicted_db : (M, F)
        20 log10(effective_ratio) [dB]: the reduction if error were inversely proportional
        to the gain the error sees.
    observed_db : (M, F)
        The simulated reduction 20 log10(e_PID / e_NPID) [dB].
    """

    m1: np.ndarray
    frequency_rad_s: np.ndarray
    mean_k1: np.ndarray
    high_gain_fraction: np.ndarray
    effective_ratio: np.ndarray
    predicted_db: np.ndarray
    observed_db: np.ndarray


def effective_gain(m1=M1_VALUES[1:], freq=(2.0, 6.0, 10.0), amplitude: float = AMPLITUDE_RAD) -> EffectiveGain:
    """:func:`effective_gain_ratio` and the reductions it predicts and the simulation gives.

    Parameters
    ----------
    m1 : sequence of float
        NPID m1 values (> 0) [1].
    freq : sequence of float
        Frequencies [rad/s].
    amplitude : float
        [rad].
    """
    m1s = np.atleast_1d(_checks.finite_array("m1", m1)).ravel()
    ws = np.atleast_1d(_checks.finite_array("freq", freq)).ravel()
    shape = (m1s.size, ws.size)
    mean_k1, hg, ratio, obs = (np.empty(shape) for _ in range(4))
    for j, w in enumerate(ws):
        pid = steady_state_metrics(simulate(freq=float(w), amplitude=amplitude, m1=0.0, duration=DURATION_S),
                                   settle=SETTLE_S)
        for i, m in enumerate(m1s):
            r = simulate(freq=float(w), amplitude=amplitude, m1=float(m), duration=DURATION_S)
            i0 = window_start(r.t.size, r.ts, SETTLE_S, r.freq)
            mean_k1[i, j] = float(np.mean(r.k1[i0:]))
            hg[i, j] = float(np.mean(r.k1[i0:] > 0))
            ratio[i, j] = effective_gain_ratio(r)
            obs[i, j] = 20.0 * np.log10(pid["rms_error_rad"] / steady_state_metrics(r, settle=SETTLE_S)["rms_error_rad"])
    return EffectiveGain(m1=m1s, frequency_rad_s=ws, mean_k1=mean_k1, high_gain_fraction=hg, effective_ratio=ratio,
                         predicted_db=20.0 * np.log10(ratio), observed_db=obs)
