"""Figures 5-7: RMS error, RMS command and peak command over 1-15 rad/s for each m1, beside the paper's statements (Section 6.1).

This module is numbers only; it draws nothing.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .. import _checks
from ..paper import published
from ..servo.loop import simulate_batch
from .choices import (AMPLITUDE_RAD, DURATION_S, FREQUENCIES_RAD_S, GROUPED_UP_TO_RAD_S, M1_VALUES, MIDDLE_BAND_RAD_S,
                      SEED, SETTLE_S)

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


def m1_axis(m1) -> np.ndarray:
    """The m1 values of a sweep as an array; the first must be 0 (the PID reference row) [1]."""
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
        Passed to :func:`~npid_lib.servo.loop.simulate_batch` (``friction``, ``ts``,
        ``quantization``, ``noise``, ``q1_filter_tau``, ``servo``, ...).

    Returns
    -------
    Figure5Sweep
    """
    m1s = m1_axis(m1)
    batch_kw.setdefault("duration", DURATION_S)
    batch_kw.setdefault("settle", SETTLE_S)
    batch_kw.setdefault("seed", SEED)
    b = simulate_batch(m1=m1s, freq=freq, amplitude=amplitude, **batch_kw)
    g = {k: v[:, 0, :] for k, v in b.metrics().items()}
    red = 20.0 * np.log10(g["rms_error_rad"][0] / g["rms_error_rad"])
    return Figure5Sweep(frequency_rad_s=b.freq, m1=b.m1, reduction_db=red,
                        proportional_db=20.0 * np.log10(1.0 + b.m1), settings=b.settings, **g)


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
        dict(statement=f"largest error reduction at m1 = {sweep.m1[big]:g}", source=published.FIGURE5_MAX_REDUCTION_DB.source,
             paper=f"{published.FIGURE5_MAX_REDUCTION_DB.value:.0f} dB ('as much as')",
             ours=f"{sweep.reduction_db[big].max():.1f} dB at {sweep.frequency_rad_s[np.argmax(sweep.reduction_db[big])]:g} rad/s"),
    ]
    for i in range(1, sweep.m1.size):
        rows.append(dict(
            statement=f"middle-band reduction, m1 = {sweep.m1[i]:g} (k_p x {1 + sweep.m1[i]:g})",
            source=published.FIGURE5_MIDDLE_BAND_PROPORTIONAL.source,
            paper=f"~ proportional: {sweep.proportional_db[i]:.1f} dB",
            ours=f"{mid[i]:.1f} dB (mean over {MIDDLE_BAND_RAD_S[0]:g}-{MIDDLE_BAND_RAD_S[1]:g} rad/s)"))
    rows.append(dict(statement=f"RMS commands tightly grouped up to {GROUPED_UP_TO_RAD_S:g} rad/s",
                     source=published.FIGURE6_COMMANDS_GROUPED_BELOW_RAD_S.source, paper="tightly grouped",
                     ours=f"max/min over m1 at most {spread.max():.3f}"))
    if m1_1.size:
        d = sweep.rms_command_V[m1_1[0], band12] - sweep.rms_command_V[0, band12]
        rows.append(dict(statement="m1 = 1 RMS command below PID's at 1-2 rad/s",
                         source=published.FIGURE6_M1_1_LOWER_BAND_RAD_S.source, paper="lower",
                         ours=("lower" if np.all(d < 0) else "higher") + f" by {np.abs(d).max() * 1e3:.1f} mV at most"))
    rows.append(dict(statement=f"peak command at 1 rad/s, m1 = {sweep.m1[big]:g} over PID",
                     source=published.FIGURE7_M1_5_PEAK_RATIO_LOW_FREQ.source,
                     paper=f"~ {published.FIGURE7_M1_5_PEAK_RATIO_LOW_FREQ.value:.0f}", ours=f"{lo_peak:.2f}"))
    rows.append(dict(statement="largest command anywhere on the grid", source=published.U_SATURATION_V.source,
                     paper=f"saturates at {published.U_SATURATION_V.value:.0f} V", ours=f"{sweep.max_command_V.max():.2f} V"))
    return rows
