"""The simulated SRV-02B servo: identified plant, friction with stiction, actuator and sensors.

The plant is the model the paper identified by frequency response (Eqn 32), in the state of
Eqn (33), x = [ydot, y, int y], with friction entered at the input as an equivalent voltage:

    ydd = -a0 ydot + b (u_sat - F),     b = a0 b0 = 13.90 rad/(V s^2) (as printed),

where u_sat is the amplifier voltage limited to +-u_max (10 V) and held constant between
samples (zero-order hold), and F [V] is friction.

Friction (default, ``friction_model="coulomb"``)
    * sliding (ydot != 0): F = F_c sign(ydot) + f_v ydot (Coulomb, optional viscous);
    * stuck (ydot = 0): the servo stays at rest while |u_sat| <= F_s, the static level
      (F_s = static_ratio F_c >= F_c); it breaks away, sliding in the direction of u_sat,
      only when |u_sat| > F_s.

Converting Table 1's Coulomb torque 0.015 N m to the model's volts
    Table 1's physical parameters and the identified model disagree by about a factor of two:
    Kt / (R J) = 0.1537 / (7.2 x 0.000775) = 27.5 rad/(V s^2) against the identified
    b = 13.90. A friction torque tau_f can therefore be put into volts two ways:

    * ``"motor"`` (default): the voltage that produces tau_f through the motor,
      F_c = tau_f R / Kt = 0.015 x 7.2 / 0.1537 = 0.703 V. It uses only the electrical
      nameplate data (torque constant, resistance), which also set the breakaway voltage a
      technician would measure, and it keeps the identified input path (what was actually
      measured) as the one that turns volts into acceleration;
    * ``"inertia"``: the voltage that gives the same deceleration tau_f / J through the
      identified input gain, F_c = tau_f / (J b) = 0.015 / (0.000775 x 13.90) = 1.392 V.
      It trusts the listed inertia instead of Kt / R.

    The two differ by the factor Kt / (R J b) = 1.98 that separates Table 1 from Eqn (32).

Between samples the input is constant and, while sliding, so is the Coulomb term, so the
motion has the closed form ydot(t) = v_inf + (ydot0 - v_inf) exp(-a t) (and y, int y by
integration). :func:`propagate` uses it, finds a velocity zero crossing inside a sample
analytically and then decides stick or slide: no integrator step, no chatter artefact, and
the same answer however the interval is subdivided.

Optional comparison models (integrated with fixed sub-steps, see :func:`propagate_smooth`):
``"tanh"``, F = F_c tanh(ydot / v_s), and ``"lugre"`` (bristle model, Canudas de Wit et al.
1995) with z' = ydot - |ydot| z / g(ydot), g = (F_c + (F_s - F_c) exp(-(ydot/v_s)^2)) / sigma0,
F = sigma0 z + sigma1 z'.

Sensors (Table 1 gains; the ADC is an assumption, Table 1 gives none)
    potentiometer 0.6044 rad/V and tachometer 7.48 rad/s/V, read by a 12-bit ADC over
    +-10 V: LSB 20 V / 4096 = 4.883 mV, i.e. 2.951 mrad of position and 36.52 mrad/s of
    velocity; readings are rounded to the nearest level (mid-tread) and clipped to the ADC
    range. Optional Gaussian sensor noise (std in ADC volts, default 1 LSB) is added before
    quantization.

This module is numerical only; it draws nothing.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numba
import numpy as np

from .. import _checks
from ..paper.srv02b import A0, B_PRINTED, TABLE1, U_MAX

FRICTION_CONVERSIONS = ("motor", "inertia")
FRICTION_MODELS = ("coulomb", "tanh", "lugre")
#: How the controller measures velocity: Table 1's tachometer, or the backward difference of the
#: (quantized, noisy) potentiometer reading, (y_k - y_{k-1}) / Ts.
VELOCITY_SOURCES = ("tachometer", "differenced")


@dataclass(frozen=True)
class ServoParams:
    """Settings of the simulated SRV-02B (defaults from Table 1 and Eqn 32).

    Parameters
    ----------
    a0 : float
        Motor pole of Eqn (32) [1/s] (Table 1: 2.36).
    b : float
        Input gain a0 b0 of Eqn (33) [rad/(V s^2)] (printed 13.90).
    coulomb_torque : float
        Coulomb friction torque at the output [N m] (Table 1: 0.015).
    static_ratio : float
        Static (breakaway) level over the Coulomb level, >= 1 [1] (default 1: Table 1 lists one
        friction level).
    viscous : float
        Viscous friction in model volts per output velocity [V s/rad] (default 0; the
        identified a0 already holds the motor's back-EMF and viscous damping).
    friction_conversion : {"motor", "inertia"}
        How torque becomes model volts (see the module docstring): tau R / Kt (default) or
        tau / (J b).
    friction_model : {"coulomb", "tanh", "lugre"}
        Exact Coulomb with stiction (default) or a smooth/bristle model for comparison.
    torque_constant, resistance, inertia : float
        Table 1: Kt [N m/A], R [ohm], J [kg m^2], used only for the friction conversion.
    u_max : float
        Amplifier saturation [V] (10 V).
    adc_bits : int
        ADC resolution [bits] (assumed 12).
    adc_range : float
        ADC input range +-adc_range [V] (assumed 10 V).
    pot_gain : float
        Potentiometer sensitivity [rad/V] (Table 1: 0.6044).
    tach_gain : float
        Tachometer sensitivity [rad/s/V] (Table 1: 7.48).
    noise_pot, noise_tach : float
        Std of the optional Gaussian sensor noise, in ADC volts [V] (default 1 LSB, 4.883 mV).
    smooth_velocity : float
        v_s of the tanh and LuGre models [rad/s] (default 0.01).
    lugre_sigma0 : float
        Bristle stiffness [V/rad] (default 1e4: pre-sliding displacement F_c / sigma0 = 70 urad,
        well below one potentiometer level).
    lugre_sigma1 : float
        Bristle damping [V s/rad] (default 50: about critical damping of the bristle mode
        sqrt(b sigma0) = 373 rad/s).
    substeps : int
        Fixed sub-steps per sample for the tanh and LuGre models (default 50).
    velocity_source : {"tachometer", "differenced"}
        The measured velocity: the tachometer of Table 1 (default), or the backward difference
        of the measured position, (y_m,k - y_m,k-1) / Ts (0 at the first sample).
    """

    a0: float = A0
    b: float = B_PRINTED
    coulomb_torque: float = TABLE1.coulomb_friction.value
    static_ratio: float = 1.0
    viscous: float = 0.0
    friction_conversion: str = "motor"
    friction_model: str = "coulomb"
    torque_constant: float = TABLE1.torque_constant.value
    resistance: float = TABLE1.resistance.value
    inertia: float = TABLE1.inertia.value
    u_max: float = U_MAX
    adc_bits: int = 12
    adc_range: float = 10.0
    pot_gain: float = TABLE1.position_sensitivity.value
    tach_gain: float = TABLE1.tachometer_sensitivity.value
    noise_pot: float = 20.0 / 4096
    noise_tach: float = 20.0 / 4096
    smooth_velocity: float = 0.01
    lugre_sigma0: float = 1.0e4
    lugre_sigma1: float = 50.0
    substeps: int = 50
    velocity_source: str = "tachometer"

    def __post_init__(self) -> None:
        for name in ("a0", "b", "torque_constant", "resistance", "inertia", "u_max", "adc_range",
                     "pot_gain", "tach_gain", "smooth_velocity", "lugre_sigma0"):
            _checks.positive(name, getattr(self, name))
        for name in ("coulomb_torque", "viscous", "noise_pot", "noise_tach", "lugre_sigma1"):
            _checks.nonnegative(name, getattr(self, name))
        if _checks.finite_scalar("static_ratio", self.static_ratio) < 1.0:
            raise ValueError(f"static_ratio: expected static friction >= Coulomb friction (ratio >= 1), "
                             f"got {self.static_ratio:g}")
        if self.friction_conversion not in FRICTION_CONVERSIONS:
            raise ValueError(f"friction_conversion: expected one of {FRICTION_CONVERSIONS}, "
                             f"got {self.friction_conversion!r}")
        if self.friction_model not in FRICTION_MODELS:
            raise ValueError(f"friction_model: expected one of {FRICTION_MODELS}, got {self.friction_model!r}")
        if self.velocity_source not in VELOCITY_SOURCES:
            raise ValueError(f"velocity_source: expected one of {VELOCITY_SOURCES}, got {self.velocity_source!r}")
        for name in ("adc_bits", "substeps"):
            _checks.integer(name, getattr(self, name), 1)

    # ------------------------------------------------------------ friction in model volts
    @property
    def coulomb_V(self) -> float:
        """Coulomb friction as model input voltage F_c [V] (0.703 V motor route, 1.392 V inertia)."""
        if self.friction_conversion == "motor":
            return self.coulomb_torque * self.resistance / self.torque_constant
        return self.coulomb_torque / (self.inertia * self.b)

    @property
    def static_V(self) -> float:
        """Static (breakaway) friction level F_s = static_ratio F_c [V]."""
        return self.static_ratio * self.coulomb_V

    @property
    def physical_gain_ratio(self) -> float:
        """Kt / (R J b): how far Table 1's physics is from the identified gain (about 1.98)."""
        return self.torque_constant / (self.resistance * self.inertia * self.b)

    # ------------------------------------------------------------ sensors
    @property
    def adc_lsb(self) -> float:
        """One ADC level [V]: 2 adc_range / 2**adc_bits (4.883 mV)."""
        return 2.0 * self.adc_range / 2 ** self.adc_bits

    @property
    def pot_lsb(self) -> float:
        """Potentiometer resolution [rad] (2.951 mrad)."""
        return self.pot_gain * self.adc_lsb

    @property
    def tach_lsb(self) -> float:
        """Tachometer resolution [rad/s] (36.52 mrad/s)."""
        return self.tach_gain * self.adc_lsb

    @property
    def pot_range(self) -> float:
        """Largest measurable |y| [rad] (6.044 rad)."""
        return self.pot_gain * self.adc_range

    @property
    def tach_range(self) -> float:
        """Largest measurable |ydot| [rad/s] (74.8 rad/s)."""
        return self.tach_gain * self.adc_range

    def replace(self, **changes) -> "ServoParams":
        """A copy with some fields changed (validated again)."""
        known = {f.name for f in fields(self)}
        unknown = sorted(set(changes) - known)
        if unknown:
            raise ValueError(f"{unknown[0]}: not a ServoParams field; expected one of {sorted(known)}")
        values = {f.name: getattr(self, f.name) for f in fields(self)}
        values.update(changes)
        return ServoParams(**values)


# ===================================================================== exact propagation
@numba.njit(cache=True, inline="always")
def _segment(v0, y0, iy0, w, a, t):
    """Closed-form motion for time t under constant acceleration input w and pole a."""
    vinf = w / a
    d = v0 - vinf
    em = -math.expm1(-a * t)  # 1 - exp(-a t)
    v = vinf + d * (1.0 - em)
    y = y0 + vinf * t + d * em / a
    iy = iy0 + y0 * t + 0.5 * vinf * t * t + d * (t - em / a) / a
    return v, y, iy


@numba.njit(cache=True)
def propagate(v, y, iy, u, h, a, b, fc, fs):
    """Exact motion over h seconds with constant applied voltage u (Coulomb friction + stiction).

    Parameters
    ----------
    v, y, iy : float
        State at the start: ydot [rad/s], y [rad], int y [rad s]. v == 0 means at rest.
    u : float
        Applied (already saturated) voltage, constant over the interval [V].
    h : float
        Interval [s], >= 0.
    a : float
        Velocity pole a0 (+ b f_v with viscous friction) [1/s], > 0.
    b : float
        Input gain [rad/(V s^2)].
    fc, fs : float
        Coulomb and static friction [V], 0 <= fc <= fs.

    Returns
    -------
    v, y, iy : float
        State after h; v is exactly 0 when the servo ends the interval stuck.
    """
    if fs <= 0.0 and fc <= 0.0:
        return _segment(v, y, iy, b * u, a, h)
    if v == 0.0:
        if abs(u) <= fs:  # stuck: static friction balances the applied voltage
            return 0.0, y, iy + y * h
        s = 1.0 if u > 0.0 else -1.0  # breakaway in the direction of u
        return _segment(0.0, y, iy, b * (u - s * fc), a, h)
    s = 1.0 if v > 0.0 else -1.0
    w = b * (u - s * fc)
    vinf = w / a
    if vinf * s < 0.0:  # decelerating towards zero: find the crossing analytically
        tc = math.log1p(-v / vinf) / a
        if tc < h:
            v1, y1, iy1 = _segment(v, y, iy, w, a, tc)
            r = h - tc
            if abs(u) <= fs:  # stick for the rest of the interval
                return 0.0, y1, iy1 + y1 * r
            s2 = 1.0 if u > 0.0 else -1.0  # torque large enough: reverse without sticking
            return _segment(0.0, y1, iy1, b * (u - s2 * fc), a, r)
    return _segment(v, y, iy, w, a, h)


@numba.njit(cache=True)
def propagate_smooth(v, y, iy, z, u, h, a, b, fc, fs, vs, sigma0, sigma1, model, nsub):
    """Motion over h seconds with a smooth (model 1: tanh) or LuGre (model 2) friction model.

    Fixed sub-steps h / nsub: the bristle state z [rad] is updated implicitly (stable for any
    step), the velocity semi-implicitly in the pole a. Returns v, y, iy, z.
    """
    hs = h / nsub
    for _ in range(nsub):
        if model == 1:
            f = fc * math.tanh(v / vs)
            zn = z
        else:
            g = (fc + (fs - fc) * math.exp(-(v / vs) ** 2)) / sigma0
            zn = (z + hs * v) / (1.0 + hs * abs(v) / g)
            zdot = (zn - z) / hs
            f = sigma0 * zn + sigma1 * zdot
        vn = (v + hs * b * (u - f)) / (1.0 + hs * a)
        iy += hs * y + 0.5 * hs * hs * v
        y += 0.5 * hs * (v + vn)
        v, z = vn, zn
    return v, y, iy, z


# ===================================================================== Python-level use
def friction_levels(servo: ServoParams, friction: bool = True) -> tuple[float, float]:
    """(F_c, F_s) in model volts, or (0, 0) with friction off."""
    if not friction:
        return 0.0, 0.0
    return servo.coulomb_V, servo.static_V


@dataclass
class OpenLoopResponse:
    """The servo's response to a held voltage sequence (no controller).

    Attributes
    ----------
    t : (N + 1,) [s]
        Sample instants, including the final one.
    ydot, y, int_y : (N + 1,)
        Velocity [rad/s], position [rad] and int y [rad s] at those instants.
    u : (N,)
        The applied (saturated) voltage over each sample [V].
    """

    t: np.ndarray
    ydot: np.ndarray
    y: np.ndarray
    int_y: np.ndarray
    u: np.ndarray


def open_loop_response(u, ts: float, servo: ServoParams | None = None, *, friction: bool = True,
                       x0=(0.0, 0.0, 0.0)) -> OpenLoopResponse:
    """The servo's response to a sampled voltage sequence held between samples (no controller).

    Parameters
    ----------
    u : array_like, shape (N,)
        Voltage commands [V], each held for ts seconds; saturated at +-servo.u_max.
    ts : float
        Sample period [s].
    servo : ServoParams, optional
        Servo settings (defaults of Table 1).
    friction : bool
        Include friction.
    x0 : (3,) array_like
        Initial [ydot, y, int y] [rad/s, rad, rad s].

    Returns
    -------
    OpenLoopResponse
    """
    servo = ServoParams() if servo is None else servo
    u = _checks.finite_array("u", u).ravel()
    ts = _checks.positive("ts", ts)
    x0 = _checks.finite_array("x0", x0).ravel()
    if x0.shape != (3,):
        raise ValueError(f"x0: expected [ydot, y, int y] (3 numbers), got shape {x0.shape}")
    us = np.clip(u, -servo.u_max, servo.u_max)
    fc, fs = friction_levels(servo, friction)
    out = np.empty((3, u.size + 1))
    model = FRICTION_MODELS.index(servo.friction_model) if friction else 0
    _open_loop(us, ts, servo.a0 + servo.b * servo.viscous, servo.b, fc, fs, servo.smooth_velocity,
               servo.lugre_sigma0, servo.lugre_sigma1, model, servo.substeps, x0[0], x0[1], x0[2], out)
    return OpenLoopResponse(t=ts * np.arange(u.size + 1), ydot=out[0], y=out[1], int_y=out[2], u=us)


@numba.njit(cache=True)
def _open_loop(u, ts, a, b, fc, fs, vs, s0, s1, model, nsub, v, y, iy, out):
    z = 0.0
    out[0, 0], out[1, 0], out[2, 0] = v, y, iy
    for k in range(u.size):
        if model == 0:
            v, y, iy = propagate(v, y, iy, u[k], ts, a, b, fc, fs)
        else:
            v, y, iy, z = propagate_smooth(v, y, iy, z, u[k], ts, a, b, fc, fs, vs, s0, s1, model, nsub)
        out[0, k + 1], out[1, k + 1], out[2, k + 1] = v, y, iy
