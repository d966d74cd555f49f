"""Why Figure 5's reduction is below proportional: the gain increase the error actually sees.

This module is numbers only; it draws nothing.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _checks
from ..servo.loop import SimResult, simulate
from ..servo.metrics import steady_state_metrics, window_start
from .choices import AMPLITUDE_RAD, DURATION_S, M1_VALUES, SETTLE_S

def effective_gain_ratio(result: SimResult, settle: float = SETTLE_S) -> float:
    """Error-power-weighted mean stiffness ratio over the steady-state window [1].

    With K1 = [0, k_p, 0] (Section 6: K1's position entry equals K0's 33.33 V/rad), the
    proportional gain at sample k is k_p (1 + k1_k). Weighting 1 + k1 by e^2 gives the gain
    increase the error actually sees: sum((1 + k1) e^2) / sum(e^2). If the error falls in
    proportion to the gain (Section 6.1), the reduction is 20 log10 of this ratio [dB].

    Parameters
    ----------
    result : SimResult
        One run of :func:`~npid_lib.servo.loop.simulate`.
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
