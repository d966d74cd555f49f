"""Calibrate the simulated servo on PID evidence, then score the NPID claims (notebook 14).

The protocol
    1. **Readings.** Each choice the paper leaves unstated (:data:`READINGS`) has a few
       discrete readings, each pinned by a physical prior (what the experiment's software and
       hardware plausibly did), and the prior reading the simulator's defaults use
       (:data:`TABLE1_READINGS`). A reading has 0 *continuous* fitted parameters, except the
       friction reading ``"fitted"``: one Coulomb level, fitted on PID evidence. Choosing a
       reading by the NPID claims is still a fit, a discrete one: the units of x~ are a coarse
       grid over q0 (:func:`units_as_q0`), so choosing them on Figure 5 tunes q0.
    2. **Fit on PID only** (:func:`fit_friction`). The only PID number the paper prints is
       Table 2's m1 = 0 residual, 0.0154 rad (:data:`FIT_CLAIMS`); a scipy ``root_scalar``
       (Brent) finds the Coulomb torque whose PID residual equals it. The second PID statement,
       "a stiff and well damped control which remains within the actuator limits over the
       range of test motions" (Section 6), is a bound: the PID's largest command on the Figure
       5 grid must stay below the 10 V saturation (:data:`PID_CHECKS`). Neither involves m1,
       so x~'s units (:class:`~npid_lib.servo.controller.ControllerParams` ``x_scale``), which
       only enter Eqn (35), cannot be fitted at all: they are discrete hypotheses.
    3. **Score** (:func:`evaluate`): every NPID claim of :data:`NPID_CLAIMS` (Table 2 at m1 =
       1, 2, 5; Figure 5's largest and middle-band reductions; Figure 7's peak ratio; Figure 6's
       m1 = 1 command), with no continuous parameter further adjusted, against the issue's
       tolerances (Table 2 and Figure 7 within 25 %, Figure 5 within 2 dB). Which of them the
       winning readings were *selected on* and which are genuinely *predicted* (held out) is
       :func:`~npid_lib.experiments.hypotheses.claim_status`.

Each :class:`Model` (one reading per choice, plus the continuous settings the profile moves)
turns into :class:`~npid_lib.servo.settings.RunSettings` through :func:`model_settings`, and every
prediction is one :func:`~npid_lib.servo.loop.simulate_batch` grid (m1 = 0, 1, 2, 5 x 1..15
rad/s; Table 2 is the column at its reference frequency, or, when Table 2 is read from the
measured error, :func:`~npid_lib.servo.loop.simulate` runs at that frequency). The hypothesis table, the winner and
its band live in :mod:`npid_lib.experiments.hypotheses`.

This module is numbers only; it draws nothing.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field, replace

import numpy as np
from scipy.optimize import root_scalar

from .. import _checks
from ..paper import published
from ..servo.loop import simulate, simulate_batch
from ..servo.metrics import residual
from ..servo.plant import ServoParams
from ..servo.settings import RunSettings
from .calibration_claims import CLAIMS, FIT_CLAIMS, NPID_CLAIMS, PID_CHECKS, Claim  # noqa: F401 (re-exported)
from .choices import AMPLITUDE_RAD, FREQUENCIES_RAD_S, M1_VALUES, MIDDLE_BAND_RAD_S, TABLE2_FREQ_RAD_S


_SERVO = ServoParams()


@dataclass(frozen=True)
class Reading:
    """One reading of an unstated choice: its name, the prior that pins it, and what it sets."""

    choice: str
    name: str
    prior: str
    settings: dict = field(default_factory=dict, hash=False, compare=False)
    fitted_parameters: int = 0


def _r(choice, name, prior, fitted=0, **settings):
    return Reading(choice, name, prior, settings, fitted)


#: The unstated choices and their readings; the first reading of each is the simulator's default.
READINGS = {
    "units": (
        _r("units", "rad", "SI units, as the paper writes Eqns (33)-(35)", x_scale=(1.0, 1.0, 1.0)),
        _r("units", "degrees", "x~ held in degrees and deg/s (a factor 180/pi on every component)",
           x_scale=(180.0 / math.pi,) * 3),
        _r("units", "sensor_volts", "x~ in the sensors' volts: velocity / 7.48, position / 0.6044 (Table 1)",
           x_scale=(1.0 / _SERVO.tach_gain, 1.0 / _SERVO.pot_gain, 1.0 / _SERVO.pot_gain)),
        _r("units", "adc_counts", "x~ in ADC counts of each sensor (12 bits over +-10 V): velocity / 36.5 mrad/s, "
           "position and int e / 2.95 mrad",
           x_scale=(1.0 / _SERVO.tach_lsb, 1.0 / _SERVO.pot_lsb, 1.0 / _SERVO.pot_lsb)),
    ),
    "velocity": (
        _r("velocity", "tachometer", "Table 1 lists an integral tachometer", velocity_source="tachometer"),
        _r("velocity", "differenced", "velocity as the backward difference of the potentiometer reading",
           velocity_source="differenced"),
    ),
    "friction": (
        _r("friction", "table1", "Table 1's 0.015 N m through R / Kt (0.703 V)", friction_conversion="motor"),
        _r("friction", "inertia", "Table 1's 0.015 N m through J and the identified gain (x 1.98, 1.39 V)",
           friction_conversion="inertia"),
        _r("friction", "fitted", "Coulomb level fitted to Table 2's PID row (root find)", fitted=1,
           friction_conversion="motor"),
    ),
    "noise": (
        _r("noise", "none", "ideal sensors apart from the 12-bit ADC", noise=False),
        _r("noise", "one_lsb", "Gaussian sensor noise of one ADC level on both sensors", noise=True),
    ),
    "q1_filter": (
        _r("q1_filter", "10ms", "the low-pass of Section 6.1, 10 ms", q1_filter_tau=0.01),
        _r("q1_filter", "none", "no filter on q1", q1_filter_tau=0.0),
    ),
    "table2_reference": (
        _r("table2_reference", "1rad_s", "Figure 5's amplitude at its lowest frequency (friction dominates)",
           table2_freq=TABLE2_FREQ_RAD_S),
        _r("table2_reference", "2rad_s", "Figure 5's amplitude at 2 rad/s", table2_freq=2.0),
    ),
    "table2_signal": (
        _r("table2_signal", "true_error", "the residual of the true motion error (the simulator's metric)",
           table2_signal="true_error"),
        _r("table2_signal", "measured_error", "the residual of the error the potentiometer measured (noise and "
           "quantization included): the only motion signal the experiment had", table2_signal="measured_error"),
    ),
}
CHOICES = tuple(READINGS)
#: The readings of the simulator's defaults (the Table 1 model): the first of each choice.
TABLE1_READINGS = {c: rs[0].name for c, rs in READINGS.items()}
#: Physical bound on the static (breakaway) friction over Coulomb for the profile [1]: Table 1
#: lists one level (ratio 1); a geared DC motor's breakaway rarely exceeds twice its Coulomb level.
STATIC_RATIO_BOUNDS = (1.0, 2.0)
#: Bracket of the fitted Coulomb torque, as multiples of Table 1's 0.015 N m [1] (beyond about 6x
#: with stiction the PID sticks for whole periods and the residual is no longer monotonic).
FRICTION_BRACKET = (0.25, 5.0)


def units_as_q0() -> dict:
    """Each units reading of x~ as the q0 it amounts to in SI units: name -> (smallest, largest) [1].

    q1 of Eqn (35) is homogeneous of degree 1 in x~, so scaling x~ by c is the same as dividing
    q0 by c: a uniform factor (degrees) is exactly q0 / c; per-sensor factors (volts, ADC
    counts) give q0 / c_i along each component, and also change which component dominates
    ||x~||. The readings are a coarse grid over the paper's q0 = 0.006.
    """
    q0 = published.Q0.value
    return {r.name: (q0 / max(r.settings["x_scale"]), q0 / min(r.settings["x_scale"])) for r in READINGS["units"]}


def reading(choice: str, name: str) -> Reading:
    """The :class:`Reading` ``name`` of ``choice`` (ValueError naming the parameter otherwise)."""
    if choice not in READINGS:
        raise ValueError(f"choice: expected one of {list(READINGS)}, got {choice!r}")
    for r in READINGS[choice]:
        if r.name == name:
            return r
    raise ValueError(f"{choice}: expected one of {[r.name for r in READINGS[choice]]}, got {name!r}")


@dataclass(frozen=True)
class Model:
    """One reading per unstated choice, plus the continuous settings the profile moves.

    ``readings`` maps each of :data:`CHOICES` to a reading name (missing ones take
    :data:`TABLE1_READINGS`); ``coulomb_scale`` multiplies Table 1's Coulomb torque (the
    friction reading ``"fitted"`` sets it by :func:`fit_friction`); ``static_ratio`` and
    ``noise_lsb`` (noise std in ADC levels when the noise reading is on) are the profile's.
    """

    readings: tuple = ()
    coulomb_scale: float = 1.0
    static_ratio: float = 1.0
    noise_lsb: float = 1.0

    def __post_init__(self) -> None:
        for name in ("coulomb_scale", "static_ratio", "noise_lsb"):
            object.__setattr__(self, name, _checks.positive(name, getattr(self, name)))
        pairs = () if isinstance(self.readings, str) else tuple(self.readings)
        if isinstance(self.readings, str) or not all(
                isinstance(p, (tuple, list)) and len(p) == 2 and all(isinstance(v, str) for v in p) for p in pairs):
            raise ValueError(f"readings: expected (choice, reading) pairs of strings, got {self.readings!r}")
        given = dict(pairs)
        full = {c: given.pop(c, TABLE1_READINGS[c]) for c in CHOICES}
        if given:
            raise ValueError(f"readings: unknown choice {sorted(given)[0]!r}; expected one of {list(CHOICES)}")
        for c, n in full.items():
            reading(c, n)
        object.__setattr__(self, "readings", tuple(full.items()))

    def __getitem__(self, choice: str) -> str:
        return dict(self.readings)[choice]

    @property
    def fitted_parameters(self) -> int:
        """Parameters fitted on PID evidence (0 or 1) [1]."""
        return sum(reading(c, n).fitted_parameters for c, n in self.readings)

    @property
    def changed(self) -> dict:
        """The readings that differ from the Table 1 model's."""
        return {c: n for c, n in self.readings if n != TABLE1_READINGS[c]}

    @property
    def name(self) -> str:
        """``"table1"`` or the changed readings joined by ``+`` (``"units=adc_counts+friction=fitted"``)."""
        return "+".join(f"{c}={n}" for c, n in self.changed.items()) or "table1"

    @property
    def table2_freq(self) -> float:
        """Table 2's reference frequency under this model [rad/s]."""
        return float(reading("table2_reference", self["table2_reference"]).settings["table2_freq"])


def model_settings(model: Model) -> RunSettings:
    """The :class:`RunSettings` of a model (Figure 5's 0.2 rad sinusoid reference, PID m1 = 0).

    The friction readings ``"table1"`` and ``"inertia"`` use Table 1's torque as it is (their
    ``coulomb_scale`` is ignored); ``"fitted"`` multiplies it by ``model.coulomb_scale``.
    """
    flat = {}
    for c, n in model.readings:
        flat.update(reading(c, n).settings)
    flat.pop("table2_freq")
    flat.pop("table2_signal")
    servo_kw = {k: flat.pop(k) for k in ("velocity_source", "friction_conversion") if k in flat}
    scale = model.coulomb_scale if model["friction"] == "fitted" else 1.0
    lsb = _SERVO.adc_lsb * model.noise_lsb
    servo = _SERVO.replace(coulomb_torque=_SERVO.coulomb_torque * scale, static_ratio=float(model.static_ratio),
                           noise_pot=lsb, noise_tach=lsb, **servo_kw)
    return RunSettings.make(amplitude=AMPLITUDE_RAD, servo=servo, **flat)


def _grid(settings: RunSettings, m1=M1_VALUES):
    return simulate_batch(m1=m1, freq=FREQUENCIES_RAD_S, settings=settings)


def evaluate(model: Model) -> dict:
    """Every claim of :data:`CLAIMS` under ``model``: claim key -> simulated value.

    One :func:`~npid_lib.servo.loop.simulate_batch` grid, m1 = 0, 1, 2, 5 x 1..15 rad/s, of
    :func:`model_settings`; Table 2 is its column at ``model.table2_freq`` (with the
    ``table2_signal`` reading ``"measured_error"``, :func:`table2_residuals` of the measured error).
    """
    b = _grid(model_settings(model))
    e, rc, pk, res = (getattr(b, k)[:, 0, :] for k in ("rms_error_rad", "rms_command_V", "max_command_V",
                                                         "residual_rad"))
    w = b.freq
    red = 20.0 * np.log10(e[0] / e)
    mid = (w >= MIDDLE_BAND_RAD_S[0] - 1e-9) & (w <= MIDDLE_BAND_RAD_S[1] + 1e-9)
    j2 = int(np.flatnonzero(np.isclose(w, model.table2_freq))[0])
    i = {m: int(np.flatnonzero(b.m1 == m)[0]) for m in M1_VALUES}
    low = w <= 2.0 + 1e-9
    if model["table2_signal"] == "measured_error":
        out = dict(zip((f"table2_m1_{m:g}" for m in M1_VALUES), table2_residuals(model)))
    else:
        out = {f"table2_m1_{m:g}": float(res[i[m], j2]) for m in M1_VALUES}
    out.update(pid_peak_command_V=float(pk[0].max()), figure5_max_reduction_db=float(red[i[5.0]].max()),
               figure7_peak_ratio_m1_5=float(pk[i[5.0], 0] / pk[0, 0]),
               figure6_m1_1_command_ratio=float(np.max(rc[i[1.0], low] / rc[0, low])))
    out.update({f"figure5_mid_band_db_m1_{m:g}": float(red[i[m], mid].mean()) for m in (1.0, 2.0, 5.0)})
    return out


def table2_residuals(model: Model, m1=M1_VALUES) -> list[float]:
    """Table 2's residuals for each m1 under ``model`` [rad], of the signal its ``table2_signal`` reads.

    ``"true_error"``: the :func:`~npid_lib.servo.loop.simulate_batch` residual (true error);
    ``"measured_error"``: :func:`~npid_lib.servo.metrics.residual` of the measured error
    y_d - y_measured of one :func:`~npid_lib.servo.loop.simulate` run each, over the same window.
    """
    s = model_settings(model)
    w = model.table2_freq
    if model["table2_signal"] == "true_error":
        return [float(v) for v in simulate_batch(m1=m1, freq=(w,), settings=s).residual_rad[:, 0, 0]]
    out = []
    for m in m1:
        r = simulate(settings=s, m1=float(m), freq=w)
        i0 = r.settings.window_start()
        out.append(float(residual(r.t[i0:], r.e_meas[i0:], w)))
    return out


def pid_residual(model: Model) -> float:
    """Table 2's PID (m1 = 0) residual under ``model`` [rad]: the fit's target quantity."""
    return table2_residuals(model, m1=(0.0,))[0]


#: Choices that enter only Eqn (35): with m1 = 0 they cannot change a PID run by a single bit
#: (x~'s units scale q1 only; the q1 filter filters q1 only; k1 = 0 either way).
NPID_ONLY_CHOICES = ("units", "q1_filter")


def pid_view(model: Model) -> Model:
    """``model`` with its NPID-only choices (:data:`NPID_ONLY_CHOICES`) at their Table 1 readings:
    the same PID runs, so the same PID-fitted friction."""
    r = dict(model.readings)
    r.update({c: TABLE1_READINGS[c] for c in NPID_ONLY_CHOICES})
    return replace(model, readings=tuple(r.items()))


def fit_friction(model: Model) -> Model:
    """``model`` with its Coulomb level fitted to Table 2's PID residual (friction reading ``"fitted"``).

    Brent's root find (``scipy.optimize.root_scalar``) on log(residual / 0.0154) over
    log(coulomb_scale) in :data:`FRICTION_BRACKET`, to 1e-4 in the log; models with another
    friction reading are returned unchanged. The PID residual is a stick-slip quantity: it
    jumps by up to about 1 % under a 1e-4 change of friction (which reversals stick), so the
    root lands within about 1 % of 0.0154 rad; the report prints the value reached. The root is
    found once per :func:`pid_view` (models differing only in NPID-only choices share it).

    Raises
    ------
    ValueError
        If no Coulomb level in the bracket gives the printed residual.
    """
    if model["friction"] != "fitted":
        return model
    return replace(model, coulomb_scale=_pid_root(replace(pid_view(model), coulomb_scale=1.0)))


@functools.lru_cache(maxsize=256)
def _pid_root(model: Model) -> float:
    target = FIT_CLAIMS[0].paper

    def f(log_scale):
        return math.log(pid_residual(replace(model, coulomb_scale=math.exp(log_scale))) / target)

    lo, hi = (math.log(v) for v in FRICTION_BRACKET)
    if f(lo) * f(hi) > 0:
        raise ValueError(f"{model.name}: no Coulomb level within {FRICTION_BRACKET} x Table 1 gives the PID residual "
                         f"{target} rad of Table 2")
    sol = root_scalar(f, bracket=(lo, hi), method="brentq", xtol=1e-4)
    return float(math.exp(sol.root))


@dataclass
class Outcome:
    """A model after the fit, with every claim's value and verdict.

    ``values`` holds every key of :data:`CLAIMS`; ``fitted`` names the claims the fit used
    (they are met by construction and do not count as evidence); ``tested`` the others.
    """

    model: Model
    values: dict

    @property
    def fitted(self) -> tuple:
        return tuple(c.key for c in FIT_CLAIMS) if self.model.fitted_parameters else ()

    @property
    def tested(self) -> tuple:
        return tuple(k for k in CLAIMS if k not in self.fitted)

    def met(self, key: str) -> bool:
        return CLAIMS[key].met(self.values[key])

    @property
    def claims_met(self) -> int:
        return sum(self.met(k) for k in self.tested)

    @property
    def claims_total(self) -> int:
        return len(self.tested)

    def score(self) -> tuple:
        """Ranking key: more claims met, then fewer fitted parameters, fewer readings changed from the
        Table 1 model, and the smaller summed |error| / tolerance (0.25 for one-sided claims)."""
        miss = sum(abs(CLAIMS[k].error(self.values[k])) / (CLAIMS[k].tolerance or 0.25) for k in self.tested)
        return (-self.claims_met, self.model.fitted_parameters, len(self.model.changed), miss)


@functools.lru_cache(maxsize=512)
def outcome(model: Model) -> Outcome:
    """Fit ``model`` on PID evidence (if its friction is ``"fitted"``), then evaluate every claim.

    Cached per process (a model is frozen and its runs deterministic): the hypothesis table, the
    profile and the exercises share one simulation per model. Do not modify the result.
    """
    fitted = fit_friction(model)
    return Outcome(fitted, evaluate(fitted))


def prediction_rows(result: Outcome) -> list[dict]:
    """The NPID claims of an outcome: claim, paper, predicted (the model's value), error, error_unit,
    tolerance, met (whether each was selected on or held out is
    :func:`~npid_lib.experiments.hypotheses.claim_status`)."""
    return [dict(claim=c.key, paper=c.paper, predicted=result.values[c.key], error=c.error(result.values[c.key]),
                 error_unit=c.error_unit, tolerance=c.tolerance, met=c.met(result.values[c.key]), source=c.source)
            for c in NPID_CLAIMS]


# ===================================================================== the calibrated model
#: The readings of the calibrated model: the winner of
#: :func:`~npid_lib.experiments.hypotheses.hypothesis_table` (x~ in ADC counts inside Eqn 35,
#: friction fitted to Table 2's PID row, one ADC level of sensor noise; a test checks that the
#: table still picks it). Every other choice keeps its Table 1 reading.
CALIBRATED_READINGS = (("units", "adc_counts"), ("friction", "fitted"), ("noise", "one_lsb"))


def calibrated_model() -> Model:
    """The calibrated :class:`Model`: :data:`CALIBRATED_READINGS` with the friction fitted on PID evidence."""
    return fit_friction(Model(CALIBRATED_READINGS))


def calibrated_settings(**changes) -> RunSettings:
    """:class:`RunSettings` of the calibrated servo (the simulator's defaults stay the Table 1 model).

    The Table 1 model with x~ in ADC counts of each sensor inside Eqn (35)
    (``x_scale = (1/tach_lsb, 1/pot_lsb, 1/pot_lsb)``), Coulomb friction fitted so that the PID
    residual of Table 2 is 0.0154 rad (about 3 x Table 1's 0.015 N m) and seeded sensor noise
    of one ADC level; Figure 5's 0.2 rad sinusoid. ``changes`` are flat settings on top, as for
    :meth:`RunSettings.make` (``m1=5, freq=2``). Pass the result as ``settings=`` to
    :func:`~npid_lib.servo.loop.simulate`, :func:`~npid_lib.servo.loop.simulate_batch` or the
    experiments.
    """
    return RunSettings.make(model_settings(calibrated_model()), **changes)
