"""What a robust P costs on the simulated servo: Figure 5's RMS error with its switching matrix
against the paper's (beyond the paper; the design side is :mod:`npid_lib.theory.robust`).

A P changes only the controller's switching matrix Q_k1 (Eqns 16, 34), hence where Eqn (35)
lets high gain act; K0, K1 and m1 stay the paper's. :func:`figure5_cost` runs Figure 5's sweep
(0.2 rad, 1-15 rad/s) with a design's Q_k1 on the nominal simulated servo.

This module is numbers only; it draws nothing.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _checks
from ..theory.design import NPIDDesign
from .choices import FREQUENCIES_RAD_S
from .figures5_7 import figure5_sweep

#: m1 of the cost comparison: Figure 5's largest, where the sector matters most [1].
COST_M1 = 5.0


@dataclass
class Figure5Cost:
    """Figure 5's RMS error of one design's NPID (and of the PID, which no P changes).

    Attributes
    ----------
    frequency_rad_s : (F,) [rad/s]
    m1 : float [1]
    rms_error_rad : (F,) NPID with the design's Q_k1 [rad]
    pid_rms_error_rad : (F,) the PID (m1 = 0) [rad]
    high_gain_fraction : (F,) share of samples in high gain [1]
    """

    frequency_rad_s: np.ndarray
    m1: float
    rms_error_rad: np.ndarray
    pid_rms_error_rad: np.ndarray
    high_gain_fraction: np.ndarray

    @property
    def reduction_db(self) -> np.ndarray:
        """20 log10(PID error / NPID error) per frequency [dB]."""
        return 20.0 * np.log10(self.pid_rms_error_rad / self.rms_error_rad)


def figure5_cost(design: NPIDDesign, m1: float = COST_M1, freq=FREQUENCIES_RAD_S, **batch_kw) -> Figure5Cost:
    """Figure 5's sweep at ``m1`` with the controller's Q_k1 taken from ``design`` (``design.Q_k[0]``).

    Parameters
    ----------
    design : NPIDDesign
        A design of the SRV-02B (the paper's, or a robust one's ``.design``).
    m1 : float
        Maximum high-gain coefficient, > 0 [1] (default 5).
    freq : sequence of float
        Frequencies [rad/s] (default Figure 5's 1-15).
    **batch_kw
        More settings for :func:`~npid_lib.experiments.figures5_7.figure5_sweep` (``servo``, ...).
    """
    if not isinstance(design, NPIDDesign) or design.n != 3:
        raise ValueError(f"design: expected a 3-state NPIDDesign of the SRV-02B, got {design!r}")
    m1 = _checks.positive("m1", m1)
    q = tuple(map(tuple, design.Q_k[0].tolist()))
    s = figure5_sweep(m1=(0.0, m1), freq=freq, Q_k1=q, **batch_kw)
    return Figure5Cost(s.frequency_rad_s, m1, s.rms_error_rad[1], s.rms_error_rad[0], s.high_gain_fraction[1])
