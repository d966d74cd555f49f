"""Closed-loop runs of the NPID controller on the simulated SRV-02B: one run, or a grid of runs.

The loop, at each sample instant t_k = k Ts (k = 0 .. N-1, N = duration / Ts):

1. the sensors read y and ydot (plus optional seeded noise), quantized by the ADC; with
   ``velocity_source="differenced"`` the velocity is instead the backward difference of the
   measured position;
2. the controller (:mod:`npid_lib.servo.controller`) computes the saturated command u_k with
   its law (:mod:`npid_lib.servo.laws`: Eqn 35 by default, or Eqns 17, 3, 2);
3. the amplifier applies u_{k - delay_samples} (0 V before the first) over [t_k, t_{k+1})
   through a zero-order hold, and the plant is propagated exactly
   (:func:`npid_lib.servo.plant.propagate`).

What a run depends on is one :class:`~npid_lib.servo.settings.RunSettings`; :func:`simulate` and
:func:`simulate_batch` take it (``settings=``) and/or its flat keywords (``m1=5, freq=2``).
The metrics of the runs are those of :mod:`npid_lib.servo.metrics`.

The loop is compiled with numba (``cache=True``: the first call in a fresh checkout compiles
for a few seconds, later calls and later processes reuse the cache). A 10 s run at 1 kHz
takes about a millisecond. The kernel takes the plant and sensor settings packed in one float
vector (:func:`plant_vector`) and the integer options in another, in the orders of the
``_P_*`` and ``_O_*`` indices below.

This module is numerical only; it draws nothing.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numba
import numpy as np

from .. import _checks
from ..paper import published
from ..theory.references import Reference
from .controller import control_law
from .metrics import METRIC_KEYS, window_metrics
from .plant import FRICTION_MODELS, VELOCITY_SOURCES, friction_levels, propagate, propagate_smooth
from .settings import RunSettings

# rows of the kernel's output array
_R_Y, _R_V, _R_YM, _R_VM, _R_U, _R_UA, _R_Q1, _R_Q1F, _R_K1, _R_STUCK, _R_IE = range(11)
_NROWS = 11
# entries of the plant vector: velocity pole a [1/s], input gain b, Coulomb and static friction [V],
# v_s [rad/s], LuGre sigma0 and sigma1, saturation [V], sensor resolutions and ranges [rad, rad/s]
_P_A, _P_B, _P_FC, _P_FS, _P_VS, _P_S0, _P_S1, _P_UMAX, _P_POT_LSB, _P_TACH_LSB, _P_POT_MAX, _P_TACH_MAX = range(12)
# entries of the option vector: friction model index, sub-steps, quantize (0/1), delay [samples],
# velocity source index (VELOCITY_SOURCES), control law index (servo.laws.LAWS)
_O_MODEL, _O_NSUB, _O_QUANTIZE, _O_DELAY, _O_VELOCITY, _O_LAW = range(6)


@numba.njit(cache=True)
def _loop(ydd, yd, ny, nv, plant, opts, K0, K1, Q, S, L, m1, q0, alpha, ts, x0, out):
    a, b, fc, fs = plant[_P_A], plant[_P_B], plant[_P_FC], plant[_P_FS]
    vs, s0, s1, u_max = plant[_P_VS], plant[_P_S0], plant[_P_S1], plant[_P_UMAX]
    pot_lsb, tach_lsb, pot_max, tach_max = plant[_P_POT_LSB], plant[_P_TACH_LSB], plant[_P_POT_MAX], plant[_P_TACH_MAX]
    model, nsub, quantize, delay = opts[_O_MODEL], opts[_O_NSUB], opts[_O_QUANTIZE] != 0, opts[_O_DELAY]
    differenced = opts[_O_VELOCITY] == 1
    law = opts[_O_LAW]
    hg = False
    v, y, iy = x0[0], x0[1], x0[2]
    n = yd.size
    z = 0.0
    ie = 0.0
    q1f = 0.0
    for k in range(n):
        out[_R_Y, k] = y
        out[_R_V, k] = v
        ym = y + ny[k]
        vm = v + nv[k]
        if quantize:
            ym = min(max(ym, -pot_max), pot_max)
            vm = min(max(vm, -tach_max), tach_max)
            ym = pot_lsb * np.floor(ym / pot_lsb + 0.5)
            vm = tach_lsb * np.floor(vm / tach_lsb + 0.5)
        if differenced:
            vm = (ym - out[_R_YM, k - 1]) / ts if k > 0 else 0.0
        e = yd[k] - ym
        ed = ydd[k] - vm
        u, q1, q1f, k1, hg, die = control_law(ed, e, ie, q1f, hg, alpha, K0, K1, Q, S, m1, q0, u_max, law, L)
        out[_R_YM, k] = ym
        out[_R_VM, k] = vm
        out[_R_U, k] = u
        out[_R_Q1, k] = q1
        out[_R_Q1F, k] = q1f
        out[_R_K1, k] = k1
        out[_R_IE, k] = ie
        ie += ts * die
        j = k - delay
        ua = out[_R_U, j] if j >= 0 else 0.0
        out[_R_UA, k] = ua
        if model == 0:
            out[_R_STUCK, k] = 1.0 if (v == 0.0 and fs > 0.0) else 0.0
            v, y, iy = propagate(v, y, iy, ua, ts, a, b, fc, fs)
        else:
            out[_R_STUCK, k] = 0.0
            v, y, iy, z = propagate_smooth(v, y, iy, z, ua, ts, a, b, fc, fs, vs, s0, s1, model, nsub)


@numba.njit(cache=True, parallel=True)
def _batch(m1s, q0s, fidx, ydd, yd, ny, nv, plant, opts, K0, K1, Q, S, L, alphas, ts, x0, freqs, i0s, res):
    n = yd.shape[1]
    t = ts * np.arange(n).astype(np.float64)
    for r in numba.prange(m1s.size):
        out = np.empty((_NROWS, n))
        f = fidx[r]
        _loop(ydd[f], yd[f], ny, nv, plant, opts, K0, K1, Q, S, L, m1s[r], q0s[r], alphas[r], ts, x0, out)
        e = yd[f] - out[_R_Y]
        window_metrics(t, e, out[_R_U], out[_R_K1], freqs[f], i0s[f], res[r])


def plant_vector(settings: RunSettings) -> tuple[np.ndarray, np.ndarray]:
    """The kernel's plant vector (floats, ``_P_*`` order) and option vector (integers, ``_O_*`` order)."""
    servo = settings.servo
    fc, fs = friction_levels(servo, settings.friction)
    plant = np.array([servo.a0 + servo.b * servo.viscous, servo.b, fc, fs, servo.smooth_velocity, servo.lugre_sigma0,
                      servo.lugre_sigma1, servo.u_max, servo.pot_lsb, servo.tach_lsb, servo.pot_range,
                      servo.tach_range])
    model = FRICTION_MODELS.index(servo.friction_model) if settings.friction else 0
    opts = np.array([model, servo.substeps, int(settings.quantization), settings.controller.delay_samples,
                     VELOCITY_SOURCES.index(servo.velocity_source), settings.controller.law_index], dtype=np.int64)
    return plant, opts


# ===================================================================== results
@dataclass
class SimResult:
    """Time series of one closed-loop run, sampled at t_k = k Ts (values at the sample instant).

    Attributes
    ----------
    t : (N,) [s]
    ydot_d, y_d, int_y_d : (N,) desired state x_d [rad/s, rad, rad s]
    y, ydot : (N,) true position [rad] and velocity [rad/s]
    y_meas, ydot_meas : (N,) sensor readings (noise, quantization) [rad, rad/s]
    e : (N,) true tracking error y_d - y [rad]
    e_meas : (N,) error the controller saw [rad]
    int_e : (N,) the controller's integral state [rad s]
    u : (N,) command computed at t_k, saturated [V]
    u_applied : (N,) voltage held over [t_k, t_{k+1}) (u delayed by ``delay_samples``) [V]
    q1, q1_filtered : (N,) Eqn (35) q1 before and after the low-pass filter
    k1 : (N,) high-gain coefficient
    high_gain : (N,) bool, k1 > 0 (high gain applied; always False for m1 = 0)
    in_sector : (N,) bool, filtered q1 > 0 (switch of Eqn 26 on, whatever m1)
    stuck : (N,) bool, the servo is at rest held by static friction (Coulomb model)
    settings : RunSettings, everything the run depended on; ``servo``, ``controller``,
    ``reference``, ``ts`` [s], ``friction``, ``quantization``, ``noise``, ``seed`` and ``freq``
    [rad/s] (None if not periodic) read from it.
    """

    t: np.ndarray
    ydot_d: np.ndarray
    y_d: np.ndarray
    int_y_d: np.ndarray
    y: np.ndarray
    ydot: np.ndarray
    y_meas: np.ndarray
    ydot_meas: np.ndarray
    e: np.ndarray
    e_meas: np.ndarray
    int_e: np.ndarray
    u: np.ndarray
    u_applied: np.ndarray
    q1: np.ndarray
    q1_filtered: np.ndarray
    k1: np.ndarray
    high_gain: np.ndarray
    in_sector: np.ndarray
    stuck: np.ndarray
    settings: RunSettings = field(default_factory=RunSettings)

    servo = property(lambda self: self.settings.servo, doc="ServoParams of the run.")
    controller = property(lambda self: self.settings.controller, doc="ControllerParams of the run.")
    reference = property(lambda self: self.settings.reference, doc="Reference of the run.")
    ts = property(lambda self: self.settings.ts, doc="Sample period [s].")
    friction = property(lambda self: self.settings.friction, doc="Friction on.")
    quantization = property(lambda self: self.settings.quantization, doc="Sensor quantization on.")
    noise = property(lambda self: self.settings.noise, doc="Sensor noise on.")
    seed = property(lambda self: self.settings.seed, doc="Noise seed.")
    freq = property(lambda self: self.settings.freq, doc="Reference frequency [rad/s], None if not periodic.")


@dataclass
class BatchResult:
    """Steady-state metrics of a grid of sinusoid runs.

    Every metric array is indexed ``[m1, q0, freq]`` (axis 0: ``m1``, axis 1: ``q0``,
    axis 2: ``freq``), with the keys of :data:`~npid_lib.servo.metrics.METRIC_KEYS`:
    ``rms_error_rad`` [rad], ``rms_command_V`` [V], ``max_command_V`` [V], ``residual_rad``
    [rad], ``high_gain_fraction`` [1]. ``settings`` is :meth:`RunSettings.summary` of the
    settings every grid point shares (without ``freq``).
    """

    m1: np.ndarray
    q0: np.ndarray
    freq: np.ndarray
    rms_error_rad: np.ndarray
    rms_command_V: np.ndarray
    max_command_V: np.ndarray
    residual_rad: np.ndarray
    high_gain_fraction: np.ndarray
    settings: dict = field(default_factory=dict)

    def metrics(self) -> dict:
        """The five metric arrays by name."""
        return {k: getattr(self, k) for k in METRIC_KEYS}


# ===================================================================== one run
def simulate(reference: Reference | None = None, *, settings: RunSettings | None = None, **changes) -> SimResult:
    """One closed-loop run of the paper's NPID (m1 = 0: PID) controller on the simulated SRV-02B.

    Parameters
    ----------
    reference : Reference, optional
        Desired trajectory; default that of ``settings`` (the sinusoid ``freq``, ``amplitude``).
    settings : RunSettings, optional
        Everything the run depends on (default ``RunSettings()``: Figure 5's 0.2 rad, 1 rad/s
        sinusoid, 10 s at 1 kHz, PID, friction and quantization on, no noise).
    **changes
        Flat settings on top of ``settings``, as for :meth:`RunSettings.make`: ``freq``
        [rad/s], ``amplitude`` [rad], ``duration`` [s], ``ts`` [s], ``m1``, ``q0``,
        ``q1_filter_tau`` [s], ``delay_samples``, ``K0``, ``K1``, ``law`` (and its ``ss_*`` and
        remedy settings, :mod:`npid_lib.servo.laws`), ``friction``,
        ``quantization``, ``noise``, ``seed``, ``u_max`` [V], ``servo``, ``controller``,
        ``x0`` [rad/s, rad, rad s].

    Returns
    -------
    SimResult
    """
    if reference is not None:
        changes["reference"] = reference
    s = RunSettings.make(settings, **changes)
    n = s.n_samples
    t = s.ts * np.arange(n)
    ydd, yd, Yd = s.reference.states(t)
    ny, nv = s.noise_sequences()
    plant, opts = plant_vector(s)
    c = s.controller
    K0a, K1a, Qa, Sa = c.arrays()
    out = np.empty((_NROWS, n))
    _loop(ydd, yd, ny, nv, plant, opts, K0a, K1a, Qa, Sa, c.law_vector(), c.m1, c.q0, c.alpha(s.ts), s.ts,
          np.array(s.x0), out)
    return SimResult(
        t=t, ydot_d=ydd, y_d=yd, int_y_d=Yd, y=out[_R_Y], ydot=out[_R_V], y_meas=out[_R_YM],
        ydot_meas=out[_R_VM], e=yd - out[_R_Y], e_meas=yd - out[_R_YM], int_e=out[_R_IE], u=out[_R_U],
        u_applied=out[_R_UA], q1=out[_R_Q1], q1_filtered=out[_R_Q1F], k1=out[_R_K1],
        high_gain=out[_R_K1] > 0.0, in_sector=out[_R_Q1F] > 0.0, stuck=out[_R_STUCK] > 0.0, settings=s,
    )


# ===================================================================== grid
def _axis(name: str, values, check) -> np.ndarray:
    arr = np.atleast_1d(_checks.finite_array(name, values)).ravel()
    if arr.size == 0:
        raise ValueError(f"{name}: expected at least one value")
    for v in arr:
        check(name, v)
    return arr


def simulate_batch(
    *,
    m1=published.FIGURE5_M1,
    q0=(published.Q0.value,),
    freq=tuple(float(w) for w in range(1, 16)),
    settings: RunSettings | None = None,
    **changes,
) -> BatchResult:
    """Steady-state metrics of sinusoid runs over the grid m1 x q0 x freq, in one compiled call.

    Each grid point is exactly the run ``simulate(settings=..., freq=w, m1=m, q0=q, ...)`` with
    the same settings, and its metrics those of ``steady_state_metrics(run)``. With ``noise``
    every grid point sees the same seeded noise sequence (common random numbers), so
    differences across the grid are the controller's. Runs are spread over the CPU cores.

    Parameters
    ----------
    m1 : sequence of float
        Maximum high-gain coefficients [1] (default Figure 5's 0, 1, 2, 5).
    q0 : sequence of float
        Transition widths of Eqn (35) (default the paper's, ``published.Q0``).
    freq : sequence of float
        Reference frequencies [rad/s] (default 1, 2, ..., 15).
    settings : RunSettings, optional
        What every grid point shares (its reference must be a sinusoid: its amplitude is used).
    **changes
        Flat settings on top of ``settings`` as for :meth:`RunSettings.make` (``amplitude``,
        ``duration``, ``settle``, ``ts``, ``friction``, ...), but not ``reference``.

    Returns
    -------
    BatchResult
        Metric arrays of shape (len(m1), len(q0), len(freq)), axis order [m1, q0, freq].
    """
    if "reference" in changes:
        raise ValueError("reference: simulate_batch runs sinusoids; give amplitude (and the freq grid) instead")
    m1s = _axis("m1", m1, _checks.nonnegative)
    q0s = _axis("q0", q0, _checks.positive)
    freqs = _axis("freq", freq, _checks.positive)
    base = RunSettings.make(settings, m1=float(m1s[0]), q0=float(q0s[0]), **changes)
    if base.amplitude is None:
        raise ValueError("settings: simulate_batch runs sinusoids; expected settings with a Sinusoid reference")
    n = base.n_samples
    t = base.ts * np.arange(n)
    ydd = np.empty((freqs.size, n))
    yd = np.empty((freqs.size, n))
    i0s = np.empty(freqs.size, dtype=np.int64)
    for i, w in enumerate(freqs):
        sw = base.replace(freq=float(w))
        ydd[i], yd[i], _ = sw.reference.states(t)
        i0s[i] = sw.window_start()
    ny, nv = base.noise_sequences()
    M, Q, F = np.meshgrid(np.arange(m1s.size), np.arange(q0s.size), np.arange(freqs.size), indexing="ij")
    run_m1 = np.ascontiguousarray(m1s[M.ravel()])
    run_q0 = np.ascontiguousarray(q0s[Q.ravel()])
    run_f = np.ascontiguousarray(F.ravel().astype(np.int64))
    c = base.controller
    alphas = np.full(run_m1.size, c.alpha(base.ts))
    res = np.empty((run_m1.size, 5))
    plant, opts = plant_vector(base)
    K0a, K1a, Qa, Sa = c.arrays()
    _batch(run_m1, run_q0, run_f, ydd, yd, ny, nv, plant, opts, K0a, K1a, Qa, Sa, c.law_vector(), alphas, base.ts,
           np.array(base.x0), freqs, i0s, res)
    shape = (m1s.size, q0s.size, freqs.size)
    metrics = {k: res[:, j].reshape(shape) for j, k in enumerate(METRIC_KEYS)}
    summary = base.summary()
    summary.pop("freq")
    return BatchResult(m1=m1s, q0=q0s, freq=freqs, **metrics, settings=summary)
