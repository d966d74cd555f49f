"""How the Figure 5-7 and Table 2 headline numbers move with each assumption the paper does not state.

This module is numbers only; it draws nothing.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _checks
from ..servo.plant import ServoParams
from ..servo.settings import RunSettings
from .choices import FREQUENCIES_RAD_S, M1_VALUES, TABLE2_FREQ_RAD_S
from .figures5_7 import m1_axis, figure5_sweep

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


def _sweep_kwargs(parameter: str, value: float, servo: ServoParams) -> dict:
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


def default_value(parameter: str, settings: RunSettings | None = None) -> float:
    """The value of one assumption of :data:`SENSITIVITY_PARAMETERS` in ``settings`` (default the simulator's
    own defaults; ``friction_scale`` is relative to the settings' friction, so always 1)."""
    s = RunSettings() if settings is None else settings
    servo = s.servo
    noise = servo.noise_pot / servo.adc_lsb if s.noise else 0.0
    return float({"friction_scale": 1.0, "static_ratio": servo.static_ratio, "adc_bits": servo.adc_bits,
                  "ts": s.ts, "q1_filter_tau": s.controller.q1_filter_tau, "noise": noise}[parameter])


def sensitivity(parameter: str, values=None, m1=M1_VALUES, settings: RunSettings | None = None) -> Sensitivity:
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
    settings : RunSettings, optional
        The model the assumption is moved from (default the simulator's, the Table 1 model).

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
        s = figure5_sweep(m1=m1, settings=settings,
                          **_sweep_kwargs(parameter, float(v), (settings or RunSettings()).servo))
        res.append(s.residual_rad[:, i_t2])
        mid.append(s.middle_band_reduction_db())
        mx.append(float(s.reduction_db[-1].max()))
        spread.append(float(s.command_spread().max()))
        peak.append(float(s.max_command_V[-1, 0] / s.max_command_V[0, 0]))
        umax.append(float(s.max_command_V.max()))
    return Sensitivity(parameter=parameter, unit=unit, values=vals, default=default_value(parameter, settings),
                       m1=m1_axis(m1), residual_rad=np.array(res), middle_band_reduction_db=np.array(mid),
                       max_reduction_db=np.array(mx), command_spread=np.array(spread),
                       low_freq_peak_ratio=np.array(peak), max_command_V=np.array(umax))


def all_sensitivities(settings: RunSettings | None = None) -> dict:
    """:func:`sensitivity` for every key of :data:`SENSITIVITY_PARAMETERS`, by name (from ``settings``)."""
    return {p: sensitivity(p, settings=settings) for p in SENSITIVITY_PARAMETERS}
