"""Table 2: the motion-error residual for each m1, friction on and off, beside the paper; its dependence on the reference (Section 6.2).

This module is numbers only; it draws nothing.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .. import _checks
from ..paper import published
from .choices import FREQUENCIES_RAD_S, M1_VALUES, TABLE2_AMPLITUDE_RAD, TABLE2_FREQ_RAD_S
from .figures5_7 import figure5_sweep

@dataclass
class Table2Result:
    """Table 2: motion-error residual for each m1, with friction on and off, beside the published.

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
    printed = dict(zip(published.TABLE2_M1, published.TABLE2_RESIDUAL_RAD.value))
    return np.array([printed.get(float(m), np.nan) for m in np.atleast_1d(m1)], dtype=float)


def table2(m1=M1_VALUES, freq: float = TABLE2_FREQ_RAD_S, amplitude: float = TABLE2_AMPLITUDE_RAD,
           **batch_kw) -> Table2Result:
    """Table 2: residual after removing the least-squares sinusoid at ``freq``, friction on and off.

    The residual is that of :func:`~npid_lib.servo.metrics.steady_state_metrics`: the RMS of the true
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
                                amplitude: float = TABLE2_AMPLITUDE_RAD, settings=None) -> ResidualMap:
    """Table 2's residual at every Figure 5 frequency (friction on and off), amplitude fixed.

    ``settings``: the model the runs start from (default the simulator's, the Table 1 model).
    """
    on = figure5_sweep(m1=m1, freq=freq, amplitude=amplitude, friction=True, settings=settings)
    off = figure5_sweep(m1=m1, freq=freq, amplitude=amplitude, friction=False, settings=settings)
    return ResidualMap("frequency", "rad/s", on.frequency_rad_s, on.m1, on.residual_rad, off.residual_rad)


def table2_amplitude_dependence(m1=M1_VALUES, amplitudes=(0.05, 0.1, 0.2, 0.4),
                                freq: float = TABLE2_FREQ_RAD_S, settings=None) -> ResidualMap:
    """Table 2's residual for several reference amplitudes [rad] at ``freq`` [rad/s] (``settings`` as above)."""
    amps = np.atleast_1d(_checks.finite_array("amplitudes", amplitudes)).ravel()
    rows = [table2(m1=m1, freq=freq, amplitude=float(a), settings=settings) for a in amps]
    return ResidualMap("amplitude", "rad", amps, rows[0].m1, np.stack([r.residual_rad for r in rows], axis=1),
                       np.stack([r.residual_no_friction_rad for r in rows], axis=1))
