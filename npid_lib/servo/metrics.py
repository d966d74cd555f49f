"""Steady-state metrics of closed-loop runs: the window, RMS error and command, peak command,
Table 2's residual, the chatter index and the share of samples in high gain.

The window (:func:`window_start`) starts after ``settle`` seconds and is trimmed to a whole
number of reference periods when at least one fits. Every metric uses the true (unquantized)
error e = y_d - y over that window:

* ``rms_error_rad`` [rad], ``rms_command_V`` [V], ``max_command_V`` [V] (the command u_k);
* ``residual_rad`` [rad]: the RMS of the error left after removing the least-squares fit of
  a sin(w t) + b cos(w t) + c at the reference frequency w (Table 2's residual: the sinusoid at
  the reference frequency and, our choice, a constant offset, which friction with integral
  action can leave); without a reference frequency, the RMS about the mean;
* ``high_gain_fraction`` [1]: the share of samples with k1 > 0;
* ``chatter_V`` [V] (:func:`chatter_index`): the RMS sample-to-sample change of the command;
* ``mean_k1`` [1]: the time-mean of the high-gain coefficient.

:func:`residual` is Table 2's residual of any error signal (given its sample times).

:func:`steady_state_metrics` computes the first five for one run with numpy; its compiled twin
:func:`window_metrics` does the same inside :func:`npid_lib.servo.loop.simulate_batch` (the tests
hold the two equal to 1e-9).

This module is numerical only; it draws nothing.
"""
from __future__ import annotations

import math

import numba
import numpy as np

from .. import _checks

#: The steady-state metrics of one run, in the order they are printed.
METRIC_KEYS = ("rms_error_rad", "rms_command_V", "max_command_V", "residual_rad", "high_gain_fraction")
#: Units of :data:`METRIC_KEYS` ("" for a fraction).
METRIC_UNITS = {"rms_error_rad": "rad", "rms_command_V": "V", "max_command_V": "V", "residual_rad": "rad",
                "high_gain_fraction": ""}


def window_start(n: int, ts: float, settle: float, freq: float | None, whole_periods: bool = False) -> int:
    """First sample of the steady-state window: after ``settle`` s, then trimmed to whole periods.

    With a reference frequency and at least one whole period after ``settle``, the window is
    the last floor((T - settle) / period) periods of the run (T = n ts); otherwise it starts
    at ``settle``. At least 2 samples remain.

    Parameters
    ----------
    n : int
        Samples in the run.
    ts : float
        Sample period [s].
    settle : float
        Transient discarded [s].
    freq : float or None
        Reference frequency [rad/s], or None for a reference that is not periodic.
    whole_periods : bool
        Require at least one whole reference period in the window (else ValueError naming ``freq``).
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
        elif whole_periods:
            raise ValueError(f"freq: expected at least one whole reference period (2 pi / freq = {period:.4g} s) "
                             f"in the metrics window (duration {n * ts:g} s minus settle {settle:g} s), got "
                             f"freq = {freq:g} rad/s: lengthen the run or raise the frequency")
    return i0


def steady_state_metrics(result, freq: float | None = None, settle: float | None = None) -> dict:
    """Steady-state metrics of one run (see the module docstring for the window and residual).

    Parameters
    ----------
    result : SimResult
        A run of :func:`npid_lib.servo.loop.simulate`.
    freq : float, optional
        Reference frequency for the residual fit [rad/s]; default ``result.freq``. Without
        one the residual is the error's RMS about its mean.
    settle : float, optional
        Time discarded as transient [s]; default the run's ``settings.settle`` (3 s).

    Returns
    -------
    dict
        The keys of :data:`METRIC_KEYS`: ``rms_error_rad`` [rad], ``rms_command_V`` [V],
        ``max_command_V`` [V], ``residual_rad`` [rad], ``high_gain_fraction`` [1].
    """
    freq = result.freq if freq is None else _checks.positive("freq", freq)
    settle = result.settings.settle if settle is None else settle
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


def residual(t, e, freq: float | None) -> float:
    """Table 2's residual of an error signal: its RMS after removing a sin(w t) + b cos(w t) + c.

    The least-squares fit of the sinusoid at the reference frequency w and a constant offset
    is removed from ``e`` and the RMS of what is left returned (the ``residual_rad`` of
    :func:`steady_state_metrics`, for any signal). Pass the samples of a whole number of
    reference periods to measure what Table 2 measures.

    Parameters
    ----------
    t : array_like, shape (N,)
        Sample times [s].
    e : array_like, shape (N,)
        Error samples [rad] (any unit: the residual has the unit of ``e``).
    freq : float or None
        Reference frequency w [rad/s], > 0; None removes only the mean.

    Returns
    -------
    float
        The RMS of the error left over [unit of ``e``].
    """
    t = _checks.finite_array("t", t).ravel()
    e = _checks.finite_array("e", e).ravel()
    if t.shape != e.shape:
        raise ValueError(f"e: expected one sample per time in t ({t.size}), got {e.size} samples")
    if e.size < 4:
        raise ValueError(f"e: expected at least 4 samples (three fitted coefficients), got {e.size}")
    if freq is None:
        basis = np.ones((t.size, 1))
    else:
        w = _checks.positive("freq", freq)
        basis = np.column_stack([np.sin(w * t), np.cos(w * t), np.ones_like(t)])
    coef, *_ = np.linalg.lstsq(basis, e, rcond=None)
    return float(np.sqrt(np.mean((e - basis @ coef) ** 2)))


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


def run_summary(result, settle: float | None = None) -> dict:
    """:func:`steady_state_metrics` of one run plus ``chatter_V`` [V] and ``mean_k1`` [1] over the same window.

    Parameters
    ----------
    result : SimResult
    settle : float, optional
        Transient discarded [s]; default the run's ``settings.settle``.
    """
    settle = result.settings.settle if settle is None else settle
    m = steady_state_metrics(result, settle=settle)
    i0 = window_start(result.t.size, result.ts, settle, result.freq)
    m["chatter_V"] = chatter_index(result.u, i0)
    m["mean_k1"] = float(np.mean(result.k1[i0:]))
    return m


@numba.njit(cache=True)
def window_metrics(t, e, u, k1, w, i0, res):
    """The five metrics of :data:`METRIC_KEYS` over samples i0..end into ``res``; w = 0 removes only the mean."""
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
