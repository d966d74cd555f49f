"""Closed-loop runs of the NPID controller on the simulated SRV-02B, and steady-state metrics.

The loop, at each sample instant t_k = k Ts (k = 0 .. N-1, N = duration / Ts):

1. the sensors read y and ydot (plus optional seeded noise), quantized by the ADC;
2. the controller (:mod:`npid_lib.controller`) computes the saturated command u_k;
3. the amplifier applies u_{k - delay_samples} (0 V before the first) over [t_k, t_{k+1})
   through a zero-order hold, and the plant is propagated exactly (:func:`servo.propagate`).

The loop is compiled with numba (``cache=True``: the first call in a fresh checkout compiles
for a few seconds, later calls and later processes reuse the cache). A 10 s run at 1 kHz
takes about a millisecond.

Steady-state metrics (:func:`steady_state_metrics`) use the true (unquantized) error over the
window after ``settle`` seconds, trimmed to a whole number of reference periods when at least
one fits. The residual is the RMS of the error left after removing the least-squares fit of
a sin(w t) + b cos(w t) + c at the reference frequency w (Table 2's residual: the sinusoid at
the reference frequency and, our choice, a constant offset, which friction with integral
action can leave).

This module is numerical only; it draws nothing.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numba
import numpy as np

from .. import _checks
from .controller import ControllerParams, control_law
from ..theory.references import Reference, Sinusoid
from .plant import FRICTION_MODELS, ServoParams, friction_levels, propagate, propagate_smooth

METRIC_KEYS = ("rms_error_rad", "rms_command_V", "max_command_V", "residual_rad", "high_gain_fraction")
DEFAULT_SETTLE_S = 3.0
#: Longest run accepted, in samples (2000 s at 1 kHz, about 0.4 GB of time series): beyond it a
#: run would exhaust a laptop's memory rather than teach anything.
MAX_SAMPLES = 2_000_000

# rows of the kernel's output array
_R_Y, _R_V, _R_YM, _R_VM, _R_U, _R_UA, _R_Q1, _R_Q1F, _R_K1, _R_STUCK, _R_IE = range(11)
_NROWS = 11


@numba.njit(cache=True)
def _loop(ydd, yd, ny, nv, a, b, fc, fs, vs, s0, s1, model, nsub, u_max, pot_lsb, tach_lsb,
          pot_max, tach_max, quantize, K0, K1, Q, m1, q0, alpha, delay, ts, v, y, iy, out):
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
            ym = pot_lsb * math.floor(ym / pot_lsb + 0.5)
            vm = tach_lsb * math.floor(vm / tach_lsb + 0.5)
        e = yd[k] - ym
        ed = ydd[k] - vm
        u, q1, q1f, k1 = control_law(ed, e, ie, q1f, alpha, K0, K1, Q, m1, q0, u_max)
        out[_R_YM, k] = ym
        out[_R_VM, k] = vm
        out[_R_U, k] = u
        out[_R_Q1, k] = q1
        out[_R_Q1F, k] = q1f
        out[_R_K1, k] = k1
        out[_R_IE, k] = ie
        ie += ts * e
        j = k - delay
        ua = out[_R_U, j] if j >= 0 else 0.0
        out[_R_UA, k] = ua
        if model == 0:
            out[_R_STUCK, k] = 1.0 if (v == 0.0 and fs > 0.0) else 0.0
            v, y, iy = propagate(v, y, iy, ua, ts, a, b, fc, fs)
        else:
            out[_R_STUCK, k] = 0.0
            v, y, iy, z = propagate_smooth(v, y, iy, z, ua, ts, a, b, fc, fs, vs, s0, s1, model, nsub)


@numba.njit(cache=True)
def _window_metrics(t, e, u, k1, w, i0, res):
    """The five metrics over samples i0..end; w = 0 removes only the mean for the residual."""
    n = e.size - i0
    se = 0.0
    su = 0.0
    mu = 0.0
    hg = 0.0
    for i in range(i0, e.size):
        se += e[i] * e[i]
        su += u[i] * u[i]
        mu = max(mu, abs(u[i]))
        if k1[i] > 0.0:
            hg += 1.0
    # least squares e ~ a sin + b cos + c via 3x3 normal equations (or mean when w = 0)
    nb = 3 if w > 0.0 else 1
    M = np.zeros((3, 3))
    r = np.zeros(3)
    for i in range(i0, e.size):
        if nb == 3:
            bs = (math.sin(w * t[i]), math.cos(w * t[i]), 1.0)
        else:
            bs = (1.0, 0.0, 0.0)
        for p in range(nb):
            r[p] += bs[p] * e[i]
            for q in range(nb):
                M[p, q] += bs[p] * bs[q]
    coef = np.linalg.solve(M[:nb, :nb], r[:nb])
    sr = 0.0
    for i in range(i0, e.size):
        if nb == 3:
            f = coef[0] * math.sin(w * t[i]) + coef[1] * math.cos(w * t[i]) + coef[2]
        else:
            f = coef[0]
        sr += (e[i] - f) ** 2
    res[0] = math.sqrt(se / n)
    res[1] = math.sqrt(su / n)
    res[2] = mu
    res[3] = math.sqrt(sr / n)
    res[4] = hg / n


@numba.njit(cache=True, parallel=True)
def _batch(m1s, q0s, fidx, ydd, yd, ny, nv, a, b, fc, fs, vs, s0, s1, model, nsub, u_max, pot_lsb,
           tach_lsb, pot_max, tach_max, quantize, K0, K1, Q, alphas, delay, ts, x0, freqs, i0s, res):
    n = yd.shape[1]
    t = ts * np.arange(n).astype(np.float64)
    for r in numba.prange(m1s.size):
        out = np.empty((_NROWS, n))
        f = fidx[r]
        _loop(ydd[f], yd[f], ny, nv, a, b, fc, fs, vs, s0, s1, model, nsub, u_max, pot_lsb, tach_lsb,
              pot_max, tach_max, quantize, K0, K1, Q, m1s[r], q0s[r], alphas[r], delay, ts,
              x0[0], x0[1], x0[2], out)
        e = yd[f] - out[_R_Y]
        _window_metrics(t, e, out[_R_U], out[_R_K1], freqs[f], i0s[f], res[r])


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
    servo, controller, reference : the settings used; ts [s]; friction, quantization, noise,
    seed as given; freq [rad/s] of the reference (None if not periodic).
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
    servo: ServoParams
    controller: ControllerParams
    reference: Reference
    ts: float
    friction: bool
    quantization: bool
    noise: bool
    seed: int
    freq: float | None = None
    settings: dict = field(default_factory=dict)


@dataclass
class BatchResult:
    """Steady-state metrics of a grid of sinusoid runs.

    Every metric array is indexed ``[m1, q0, freq]`` (axis 0: ``m1``, axis 1: ``q0``,
    axis 2: ``freq``), with the keys of :data:`METRIC_KEYS`: ``rms_error_rad`` [rad],
    ``rms_command_V`` [V], ``max_command_V`` [V], ``residual_rad`` [rad],
    ``high_gain_fraction`` [1].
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


# ===================================================================== settings helpers
def _n_samples(duration: float, ts: float) -> int:
    duration = _checks.positive("duration", duration)
    ts = _checks.positive("ts", ts)
    ratio = duration / ts
    n = int(round(ratio))
    if n < 2 or abs(ratio - n) > 1e-6 * max(1.0, ratio):
        raise ValueError(f"ts: expected a sample period that divides duration = {duration:g} s into at least "
                         f"2 whole samples, got ts = {ts:g} s (duration / ts = {ratio:g})")
    if n > MAX_SAMPLES:
        raise ValueError(f"duration: expected at most {MAX_SAMPLES} samples ({MAX_SAMPLES * ts:g} s at ts = {ts:g} s), "
                         f"got duration = {duration:g} s ({n} samples)")
    return n


def _below_nyquist(name: str, freq: float, ts: float) -> None:
    """A sinusoid at or above pi/ts cannot be represented by the sampled controller."""
    if freq >= math.pi / ts:
        raise ValueError(f"{name}: expected a reference frequency below the Nyquist limit pi/ts = "
                         f"{math.pi / ts:.4g} rad/s (ts = {ts:g} s), got {freq:g} rad/s")


def _delay_fits(delay_samples: int, n: int) -> None:
    if delay_samples >= n:
        raise ValueError(f"delay_samples: expected fewer delay samples than the run has ({n}), got {delay_samples}")


def _servo_and_controller(servo, controller, m1, q0, q1_filter_tau, delay_samples, u_max, K0, K1):
    servo = ServoParams() if servo is None else servo
    if not isinstance(servo, ServoParams):
        raise ValueError(f"servo: expected a ServoParams, got {type(servo).__name__}")
    if u_max is not None:
        servo = servo.replace(u_max=_checks.positive("u_max", u_max))
    if controller is None:
        kw = dict(m1=m1, q0=q0, q1_filter_tau=q1_filter_tau, delay_samples=delay_samples)
        if K0 is not None:
            kw["K0"] = K0
        if K1 is not None:
            kw["K1"] = K1
        controller = ControllerParams(**kw)
    elif not isinstance(controller, ControllerParams):
        raise ValueError(f"controller: expected a ControllerParams, got {type(controller).__name__}")
    return servo, controller


def _noise(n: int, servo: ServoParams, noise: bool, seed) -> tuple[np.ndarray, np.ndarray]:
    if not noise:
        z = np.zeros(n)
        return z, z
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"seed: expected an integer >= 0, got {seed!r}")
    rng = np.random.default_rng(int(seed))
    return (rng.standard_normal(n) * servo.noise_pot * servo.pot_gain,
            rng.standard_normal(n) * servo.noise_tach * servo.tach_gain)


def _x0(x0) -> np.ndarray:
    x0 = _checks.finite_array("x0", (0.0, 0.0, 0.0) if x0 is None else x0).ravel()
    if x0.shape != (3,):
        raise ValueError(f"x0: expected [ydot, y, int y] (3 numbers), got shape {x0.shape}")
    return x0


def _kernel_args(servo: ServoParams, friction: bool, quantization: bool):
    fc, fs = friction_levels(servo, friction)
    model = FRICTION_MODELS.index(servo.friction_model) if friction else 0
    return (servo.a0 + servo.b * servo.viscous, servo.b, fc, fs, servo.smooth_velocity, servo.lugre_sigma0,
            servo.lugre_sigma1, model, servo.substeps, servo.u_max, servo.pot_lsb, servo.tach_lsb,
            servo.pot_range, servo.tach_range, bool(quantization))


# ===================================================================== one run
def simulate(
    reference: Reference | None = None,
    *,
    freq: float = 1.0,
    amplitude: float = 0.2,
    duration: float = 10.0,
    m1: float = 0.0,
    q0: float = 0.006,
    ts: float = 1e-3,
    friction: bool = True,
    quantization: bool = True,
    noise: bool = False,
    seed: int = 0,
    delay_samples: int = 0,
    q1_filter_tau: float = 0.01,
    u_max: float | None = None,
    servo: ServoParams | None = None,
    controller: ControllerParams | None = None,
    K0=None,
    K1=None,
    x0=None,
) -> SimResult:
    """One closed-loop run of the paper's NPID (m1 = 0: PID) controller on the simulated SRV-02B.

    Parameters
    ----------
    reference : Reference, optional
        Desired trajectory; default ``Sinusoid(amplitude, freq)``.
    freq : float
        Sinusoid frequency [rad/s] (when ``reference`` is None).
    amplitude : float
        Sinusoid amplitude [rad] (when ``reference`` is None).
    duration : float
        Run length [s]; must be a whole number of samples.
    m1 : float
        Maximum high-gain coefficient of Eqn (35) [1].
    q0 : float
        Transition width of Eqn (35) (paper 0.006).
    ts : float
        Sample period of the zero-order hold and the controller [s] (1 ms).
    friction : bool
        Coulomb friction with stiction (the servo's ``friction_model``), or none.
    quantization : bool
        ADC quantization and range clipping of both sensors.
    noise : bool
        Add seeded Gaussian sensor noise (std ``servo.noise_pot``/``noise_tach`` [V]).
    seed : int
        Seed of the noise (numpy ``default_rng``).
    delay_samples : int
        Computation delay [samples] (0 or 1 in the paper's setting).
    q1_filter_tau : float
        Low-pass time constant on q1 [s] (10 ms; 0 disables).
    u_max : float, optional
        Saturation [V]; default ``servo.u_max`` (10 V).
    servo : ServoParams, optional
        Plant, friction and sensor settings (Table 1 defaults).
    controller : ControllerParams, optional
        If given, replaces m1, q0, q1_filter_tau, delay_samples, K0 and K1.
    K0, K1 : (3,) array_like, optional
        Gains [kd, kp, ki]; default the paper's.
    x0 : (3,) array_like, optional
        Initial plant state [ydot, y, int y] [rad/s, rad, rad s]; default at rest at 0.

    Returns
    -------
    SimResult
    """
    servo, controller = _servo_and_controller(servo, controller, m1, q0, q1_filter_tau, delay_samples,
                                              u_max, K0, K1)
    if reference is None:
        reference = Sinusoid(amplitude=_checks.nonnegative("amplitude", amplitude), freq=_checks.positive("freq", freq))
    elif not isinstance(reference, Reference):
        raise ValueError(f"reference: expected a Reference (Sinusoid, Step, ArrayReference), got {type(reference).__name__}")
    n = _n_samples(duration, ts)
    if getattr(reference, "freq", None):
        _below_nyquist("freq", float(reference.freq), ts)
    _delay_fits(controller.delay_samples, n)
    t = ts * np.arange(n)
    ydd, yd, Yd = reference.states(t)
    ny, nv = _noise(n, servo, noise, seed)
    x0 = _x0(x0)
    K0a, K1a, Qa = controller.arrays()
    out = np.empty((_NROWS, n))
    _loop(ydd, yd, ny, nv, *_kernel_args(servo, friction, quantization), K0a, K1a, Qa, controller.m1,
          controller.q0, controller.alpha(ts), controller.delay_samples, ts, x0[0], x0[1], x0[2], out)
    return SimResult(
        t=t, ydot_d=ydd, y_d=yd, int_y_d=Yd, y=out[_R_Y], ydot=out[_R_V], y_meas=out[_R_YM],
        ydot_meas=out[_R_VM], e=yd - out[_R_Y], e_meas=yd - out[_R_YM], int_e=out[_R_IE], u=out[_R_U],
        u_applied=out[_R_UA], q1=out[_R_Q1], q1_filtered=out[_R_Q1F], k1=out[_R_K1],
        high_gain=out[_R_K1] > 0.0, in_sector=out[_R_Q1F] > 0.0, stuck=out[_R_STUCK] > 0.0,
        servo=servo, controller=controller, reference=reference, ts=ts, friction=bool(friction),
        quantization=bool(quantization), noise=bool(noise), seed=seed, freq=reference.freq,
        settings=dict(duration=n * ts, x0=tuple(x0.tolist())),
    )


# ===================================================================== metrics
def window_start(n: int, ts: float, settle: float, freq: float | None) -> int:
    """First sample of the steady-state window: after ``settle`` s, then trimmed to whole periods.

    With a reference frequency and at least one whole period after ``settle``, the window is
    the last floor((T - settle) / period) periods of the run (T = n ts); otherwise it starts
    at ``settle``. At least 2 samples remain.
    """
    settle = _checks.nonnegative("settle", settle)
    i0 = int(math.ceil(settle / ts - 1e-9))
    if i0 > n - 2:
        raise ValueError(f"settle: expected a settling time shorter than the run ({n * ts:g} s), got {settle:g} s")
    if freq:
        period = 2.0 * math.pi / freq
        whole = math.floor((n - i0) * ts / period + 1e-9)
        if whole >= 1:
            i0 = n - int(round(whole * period / ts))
    return i0


def steady_state_metrics(result: SimResult, freq: float | None = None, settle: float = DEFAULT_SETTLE_S) -> dict:
    """Steady-state metrics of one run (see the module docstring for the window and residual).

    Parameters
    ----------
    result : SimResult
    freq : float, optional
        Reference frequency for the residual fit [rad/s]; default ``result.freq``. Without
        one the residual is the error's RMS about its mean.
    settle : float
        Time discarded as transient [s] (3 s).

    Returns
    -------
    dict
        ``rms_error_rad`` [rad], ``rms_command_V`` [V], ``max_command_V`` [V],
        ``residual_rad`` [rad], ``high_gain_fraction`` [1] (fraction of samples with k1 > 0).
    """
    freq = result.freq if freq is None else _checks.positive("freq", freq)
    i0 = window_start(result.t.size, result.ts, settle, freq)
    t, e, u = result.t[i0:], result.e[i0:], result.u[i0:]
    if freq:
        basis = np.column_stack([np.sin(freq * t), np.cos(freq * t), np.ones_like(t)])
    else:
        basis = np.ones((t.size, 1))
    coef, *_ = np.linalg.lstsq(basis, e, rcond=None)
    resid = e - basis @ coef
    return {
        "rms_error_rad": float(np.sqrt(np.mean(e ** 2))),
        "rms_command_V": float(np.sqrt(np.mean(u ** 2))),
        "max_command_V": float(np.max(np.abs(u))),
        "residual_rad": float(np.sqrt(np.mean(resid ** 2))),
        "high_gain_fraction": float(np.mean(result.high_gain[i0:])),
    }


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
    m1=(0.0, 1.0, 2.0, 5.0),
    q0=(0.006,),
    freq=tuple(float(w) for w in range(1, 16)),
    amplitude: float = 0.2,
    duration: float = 10.0,
    settle: float = DEFAULT_SETTLE_S,
    ts: float = 1e-3,
    friction: bool = True,
    quantization: bool = True,
    noise: bool = False,
    seed: int = 0,
    delay_samples: int = 0,
    q1_filter_tau: float = 0.01,
    u_max: float | None = None,
    servo: ServoParams | None = None,
    K0=None,
    K1=None,
    x0=None,
) -> BatchResult:
    """Steady-state metrics of sinusoid runs over the grid m1 x q0 x freq, in one compiled call.

    Each grid point is exactly the run ``simulate(freq=w, amplitude=..., m1=m, q0=q, ...)``
    with the same settings, and its metrics those of ``steady_state_metrics(run,
    settle=settle)``. With ``noise`` every grid point sees the same seeded noise sequence
    (common random numbers), so differences across the grid are the controller's. Runs are
    spread over the CPU cores.

    Parameters
    ----------
    m1 : sequence of float
        Maximum high-gain coefficients [1] (default Figure 5's 0, 1, 2, 5).
    q0 : sequence of float
        Transition widths of Eqn (35) (default 0.006).
    freq : sequence of float
        Reference frequencies [rad/s] (default 1, 2, ..., 15).
    amplitude : float
        Sinusoid amplitude [rad] (0.2).
    duration, settle, ts : float
        Run length, discarded transient, sample period [s].
    friction, quantization, noise, seed, delay_samples, q1_filter_tau, u_max, servo, K0, K1, x0
        As for :func:`simulate`.

    Returns
    -------
    BatchResult
        Metric arrays of shape (len(m1), len(q0), len(freq)), axis order [m1, q0, freq].
    """
    m1s = _axis("m1", m1, _checks.nonnegative)
    q0s = _axis("q0", q0, _checks.positive)
    freqs = _axis("freq", freq, _checks.positive)
    amplitude = _checks.nonnegative("amplitude", amplitude)
    servo, controller = _servo_and_controller(servo, None, float(m1s[0]), float(q0s[0]), q1_filter_tau,
                                              delay_samples, u_max, K0, K1)
    n = _n_samples(duration, ts)
    _below_nyquist("freq", float(freqs.max()), ts)
    _delay_fits(controller.delay_samples, n)
    t = ts * np.arange(n)
    ydd = np.empty((freqs.size, n))
    yd = np.empty((freqs.size, n))
    i0s = np.empty(freqs.size, dtype=np.int64)
    for i, w in enumerate(freqs):
        ydd[i], yd[i], _ = Sinusoid(amplitude=amplitude, freq=float(w)).states(t)
        i0s[i] = window_start(n, ts, settle, float(w))
    ny, nv = _noise(n, servo, noise, seed)
    x0 = _x0(x0)
    M, Q, F = np.meshgrid(np.arange(m1s.size), np.arange(q0s.size), np.arange(freqs.size), indexing="ij")
    run_m1 = np.ascontiguousarray(m1s[M.ravel()])
    run_q0 = np.ascontiguousarray(q0s[Q.ravel()])
    run_f = np.ascontiguousarray(F.ravel().astype(np.int64))
    alphas = np.full(run_m1.size, controller.alpha(ts))
    res = np.empty((run_m1.size, 5))
    K0a, K1a, Qa = controller.arrays()
    _batch(run_m1, run_q0, run_f, ydd, yd, ny, nv, *_kernel_args(servo, friction, quantization), K0a, K1a, Qa,
           alphas, controller.delay_samples, ts, x0, freqs, i0s, res)
    shape = (m1s.size, q0s.size, freqs.size)
    metrics = {k: res[:, j].reshape(shape) for j, k in enumerate(METRIC_KEYS)}
    return BatchResult(
        m1=m1s, q0=q0s, freq=freqs, **metrics,
        settings=dict(amplitude=amplitude, duration=n * ts, settle=settle, ts=ts, friction=bool(friction),
                      quantization=bool(quantization), noise=bool(noise), seed=seed, servo=servo,
                      controller=controller, x0=tuple(x0.tolist())),
    )
