"""Every NPID law the paper names, and plain high gain, on the same simulated SRV-02B (beyond the paper).

Each controller (:data:`CONTROLLER_NAMES`) is a :class:`~npid_lib.servo.controller.ControllerParams`
run by the same compiled loop on the same servo (friction, 12-bit quantization, 1 ms), with
the same references and metrics:

* the **Figure 5 sweep**: 0.2 rad sinusoids at 1-15 rad/s, RMS error, RMS and peak command
  (no noise, as Figures 5-7; one :func:`~npid_lib.servo.loop.simulate` run per frequency, the
  runs :func:`~npid_lib.servo.loop.simulate_batch` would make: the sweep is 15 runs of about
  2 ms, and a clean clone then compiles only the single-run loop, not the parallel batch);
* **Table 2's residual**: the sweep's residual at :data:`~npid_lib.experiments.choices.TABLE2_FREQ_RAD_S`
  (the run :func:`~npid_lib.experiments.table2.table2` makes);
* a **step** of :data:`STEP_RAD` (Figure 5's amplitude) from rest: overshoot and peak command;
* **chatter** at the Figure 4 setting (1 rad/s, 0.2 rad, seeded noise of one ADC level):
  :func:`~npid_lib.servo.metrics.chatter_index` over the steady-state window.

The controllers: ``linear_pid`` (K0 as printed); ``linear_high_gain_m1_1``, ``_2``, ``_5``
(K0 with kp = 33.33 (1 + m1), m1 = 0 in the loop: high gain always on); ``phase_rule_eqn3``
(Eqn 3 with k1 = m1 = 5 on kp); ``shahruz_schwartz_eqn2`` (Eqn 2, mu, g_p and lambda from
:func:`tune_shahruz_schwartz`); ``switched_eqn17`` (the switch rule with k1 = m1 = 5 inside
the sector); ``smoothed_eqn35`` (the paper's law, m1 = 5, q0 = 0.006).

Tuning of Eqn (2) (:func:`tune_shahruz_schwartz`): Shahruz and Schwartz choose mu, g_p and
lambda by optimising a step response ("rapid transits with improved damping"). We do the
same, and on the step only, never on the sweep or the chatter the comparison reports: the
grid :data:`SS_GRID` is searched for the smallest ITAE, the integral of t |e(t)| over the
:data:`STEP_DURATION_S` s step of :data:`STEP_RAD`, among the settings whose step (a) does
not overshoot more than the linear PID's and (b) keeps its command inside the amplifier's
+-10 V (never saturates).

Matched error (:func:`matched_error_gain`): the comparison at equal m1 is not a comparison at
equal tracking: linear high gain at m1 = 5 tracks far better than Eqn (35) at m1 = 5. The
linear gain whose Figure 4 RMS error equals Eqn (35)'s is found by a root find on m1
(:data:`MATCH_BRACKET_M1`, to :data:`MATCH_XTOL_M1`) and run through the same sweep, step,
residual and chatter, beside Eqn (35).

This module is numbers only; it draws nothing.
"""
from __future__ import annotations

import functools
import itertools
from dataclasses import dataclass, field, replace

import numpy as np
import scipy.optimize

from .. import _checks
from ..paper import published
from ..servo.controller import ControllerParams
from ..servo.loop import simulate
from ..servo.metrics import METRIC_KEYS, run_summary, steady_state_metrics
from ..theory.linear_high_gain import HIGH_GAIN_M1, high_gain_K0
from ..theory.references import Step
from .choices import (AMPLITUDE_RAD, DURATION_S, FIGURE4_AMPLITUDE_RAD, FIGURE4_FREQ_RAD_S, FIGURE4_M1,
                      FREQUENCIES_RAD_S, SEED, SETTLE_S, TABLE2_FREQ_RAD_S)

#: The step of the comparison [rad] (Figure 5's amplitude) and its run length [s].
STEP_RAD = AMPLITUDE_RAD
STEP_DURATION_S = 3.0
#: The high gain of the nonlinear laws (Figure 4's m1 = 5: kp up to 200 V/rad).
NPID_M1 = FIGURE4_M1
#: The Eqn (2) tuning grid: mu [1/rad], g_p [V/rad], lambda [1/rad].
SS_GRID = {"ss_mu": (0.0, 5.0, 10.0, 20.0, 50.0), "ss_g_p": (0.0, 2.0, 5.0, 10.0, 20.0, 50.0),
           "ss_lambda": (0.0, 2.0, 5.0, 10.0, 20.0)}
#: The m1 interval searched for the linear gain of Eqn (35)'s Figure 4 error, and the root's tolerance.
MATCH_BRACKET_M1 = (1.0, 2.0)
MATCH_XTOL_M1 = 1e-3
#: The controllers compared, in the order they are printed.
CONTROLLER_NAMES = (("linear_pid",) + tuple(f"linear_high_gain_m1_{m:g}" for m in HIGH_GAIN_M1)
                    + ("phase_rule_eqn3", "shahruz_schwartz_eqn2", "switched_eqn17", "smoothed_eqn35"))


def _step_metrics(ctrl: ControllerParams) -> dict:
    r = simulate(Step(STEP_RAD), duration=STEP_DURATION_S, controller=ctrl)
    e = r.y_d - r.y
    return {"overshoot": float(max(0.0, (r.y.max() - STEP_RAD) / STEP_RAD)),
            "max_command_V": float(np.max(np.abs(r.u))),
            "itae": float(np.sum(r.t * np.abs(e)) * r.ts)}


@dataclass
class ShahruzSchwartzTuning:
    """The documented tuning of Eqn (2) (module docstring).

    Attributes
    ----------
    params : dict
        The chosen ``ss_mu`` [1/rad], ``ss_g_p`` [V/rad], ``ss_lambda`` [1/rad].
    itae : float
        Its step ITAE [rad s^2]; ``pid_itae`` the linear PID's (the grid point 0, 0, 0).
    overshoot_limit : float
        The linear PID's step overshoot [fraction], the bound the choice respects.
    candidates, feasible : int
        Grid points tried, and those meeting both constraints.
    """

    params: dict
    itae: float
    pid_itae: float
    overshoot_limit: float
    candidates: int
    feasible: int


@functools.lru_cache(maxsize=1)
def tune_shahruz_schwartz() -> ShahruzSchwartzTuning:
    """mu, g_p, lambda of Eqn (2) by the smallest step ITAE under the overshoot and saturation constraints."""
    base = ControllerParams(law="shahruz_schwartz_eqn2")
    pid = _step_metrics(base)
    u_max = published.U_SATURATION_V.value
    best, best_itae, feasible, n = None, np.inf, 0, 0
    names = tuple(SS_GRID)
    for values in itertools.product(*SS_GRID.values()):
        n += 1
        p = dict(zip(names, values))
        m = _step_metrics(replace(base, **p))
        if m["overshoot"] <= pid["overshoot"] and m["max_command_V"] < u_max:
            feasible += 1
            if m["itae"] < best_itae:
                best, best_itae = p, m["itae"]
    return ShahruzSchwartzTuning(params=best, itae=best_itae, pid_itae=pid["itae"],
                                 overshoot_limit=pid["overshoot"], candidates=n, feasible=feasible)


def linear_high_gain_controller(m1: float) -> ControllerParams:
    """Linear high gain: K0 with kp = 33.33 (1 + m1), the loop's own m1 = 0 (k1 = 0: a linear PID)."""
    return ControllerParams(K0=tuple(high_gain_K0(m1)))


def law_label(ctrl: ControllerParams) -> str:
    """The law a ControllerParams runs, in words: ``linear (K0)`` when its high gain is never used."""
    if ctrl.law in ("smoothed_eqn35", "switched_eqn17", "phase_eqn3") and ctrl.m1 == 0.0:
        return "linear (K0)"
    return ctrl.law


def controller(name: str) -> ControllerParams:
    """The ControllerParams of one compared controller (names: :data:`CONTROLLER_NAMES`)."""
    if name == "linear_pid":
        return ControllerParams()
    for m in HIGH_GAIN_M1:
        if name == f"linear_high_gain_m1_{m:g}":
            return linear_high_gain_controller(m)
    if name == "phase_rule_eqn3":
        return ControllerParams(law="phase_eqn3", m1=NPID_M1)
    if name == "shahruz_schwartz_eqn2":
        return ControllerParams(law="shahruz_schwartz_eqn2", **tune_shahruz_schwartz().params)
    if name == "switched_eqn17":
        return ControllerParams(law="switched_eqn17", m1=NPID_M1)
    if name == "smoothed_eqn35":
        return ControllerParams(m1=NPID_M1)
    raise ValueError(f"name: expected one of {CONTROLLER_NAMES}, got {name!r}")


def figure4_run(ctrl: ControllerParams, **changes):
    """The Figure 4 setting (1 rad/s, 0.2 rad, seeded noise) with controller ``ctrl`` (and ``changes``)."""
    kw = dict(freq=FIGURE4_FREQ_RAD_S, amplitude=FIGURE4_AMPLITUDE_RAD, duration=DURATION_S, settle=SETTLE_S,
              noise=True, seed=SEED, controller=ctrl)
    kw.update(changes)
    return simulate(**kw)


@dataclass
class ControllerResult:
    """One controller on the servo (attributes as the ``compare --json`` keys).

    Attributes
    ----------
    name : str
    controller : ControllerParams
    frequency_rad_s : (F,) [rad/s]
    rms_error_rad, rms_command_V, max_command_V, sweep_residual_rad : (F,)
        The Figure 5 sweep [rad, V, V, rad].
    residual_rad : float
        Table 2's residual (the sweep at 1 rad/s) [rad].
    step_overshoot : float
        Overshoot of the step of :data:`STEP_RAD` [fraction]; ``step_max_command_V`` its peak [V].
    chatter_V : float
        Chatter index at the Figure 4 setting [V]; ``figure4_rms_error_rad`` the error there [rad].
    """

    name: str
    controller: ControllerParams
    frequency_rad_s: np.ndarray
    rms_error_rad: np.ndarray
    rms_command_V: np.ndarray
    max_command_V: np.ndarray
    sweep_residual_rad: np.ndarray
    residual_rad: float
    step_overshoot: float
    step_max_command_V: float
    chatter_V: float
    figure4_rms_error_rad: float

    def as_dict(self) -> dict:
        """Plain numbers and lists, the ``controllers`` entries of ``compare --json``."""
        return {"name": self.name, "law": self.controller.law, "frequency_rad_s": self.frequency_rad_s.tolist(),
                "rms_error_rad": self.rms_error_rad.tolist(), "rms_command_V": self.rms_command_V.tolist(),
                "max_command_V": self.max_command_V.tolist(), "chatter_V": self.chatter_V,
                "step_overshoot": self.step_overshoot, "step_max_command_V": self.step_max_command_V,
                "residual_rad": self.residual_rad, "figure4_rms_error_rad": self.figure4_rms_error_rad}


def run_controller(name: str, freq=FREQUENCIES_RAD_S, ctrl: ControllerParams | None = None) -> ControllerResult:
    """The sweep, Table 2's residual, the step and the Figure 4 chatter of one controller.

    ``ctrl`` runs a controller outside :data:`CONTROLLER_NAMES` under the label ``name``.
    """
    ctrl = controller(name) if ctrl is None else ctrl
    freqs = np.atleast_1d(_checks.finite_array("freq", freq)).ravel()
    for w in freqs:
        _checks.positive("freq", w)

    def metrics(w: float) -> dict:
        return steady_state_metrics(simulate(freq=float(w), amplitude=AMPLITUDE_RAD, duration=DURATION_S,
                                             settle=SETTLE_S, controller=ctrl))

    rows = [metrics(w) for w in freqs]
    g = {k: np.array([r[k] for r in rows]) for k in METRIC_KEYS}
    i = np.flatnonzero(np.isclose(freqs, TABLE2_FREQ_RAD_S))
    residual = float(g["residual_rad"][i[0]]) if i.size else metrics(TABLE2_FREQ_RAD_S)["residual_rad"]
    step = _step_metrics(ctrl)
    f4 = run_summary(figure4_run(ctrl), SETTLE_S)
    return ControllerResult(name=name, controller=ctrl, frequency_rad_s=freqs, rms_error_rad=g["rms_error_rad"],
                            rms_command_V=g["rms_command_V"], max_command_V=g["max_command_V"],
                            sweep_residual_rad=g["residual_rad"], residual_rad=residual,
                            step_overshoot=step["overshoot"], step_max_command_V=step["max_command_V"],
                            chatter_V=f4["chatter_V"], figure4_rms_error_rad=f4["rms_error_rad"])


@dataclass
class ControllerComparison:
    """Every controller of :data:`CONTROLLER_NAMES` on the servo, and the Eqn (2) tuning used."""

    results: list
    tuning: ShahruzSchwartzTuning
    settings: dict = field(default_factory=dict)

    def by_name(self, name: str) -> ControllerResult:
        """The result of the controller ``name``."""
        for r in self.results:
            if r.name == name:
                return r
        raise ValueError(f"name: expected one of {[r.name for r in self.results]}, got {name!r}")


def compare_controllers(names=CONTROLLER_NAMES, freq=FREQUENCIES_RAD_S) -> ControllerComparison:
    """:func:`run_controller` for each name (default every controller of :data:`CONTROLLER_NAMES`)."""
    results = [run_controller(n, freq) for n in names]
    return ControllerComparison(results=results, tuning=tune_shahruz_schwartz(),
                                settings=dict(amplitude=AMPLITUDE_RAD, duration=DURATION_S, settle=SETTLE_S,
                                              step_rad=STEP_RAD, figure4_freq=FIGURE4_FREQ_RAD_S, seed=SEED))


def figure4_rms_error(ctrl: ControllerParams) -> float:
    """RMS tracking error [rad] of ``ctrl`` at the Figure 4 setting (steady-state window)."""
    return run_summary(figure4_run(ctrl), SETTLE_S)["rms_error_rad"]


@dataclass
class MatchedError:
    """Linear high gain tuned to Eqn (35)'s Figure 4 RMS error, beside Eqn (35) (module docstring).

    Attributes
    ----------
    m1 : float
        The linear gain's kp = 33.33 (1 + m1) at which its Figure 4 RMS error equals the target [1].
    target_rms_error_rad : float
        Eqn (35)'s Figure 4 RMS error [rad].
    linear, npid : ControllerResult
        The matched linear gain (name ``linear_high_gain_matched``) and ``smoothed_eqn35``.
    evaluations : int
        Figure 4 runs the root find made.
    """

    m1: float
    target_rms_error_rad: float
    linear: ControllerResult
    npid: ControllerResult
    evaluations: int

    def as_dict(self) -> dict:
        """The ``matched_error`` entry of ``compare --json``."""
        return {"m1": self.m1, "target_rms_error_rad": self.target_rms_error_rad,
                "linear": self.linear.as_dict(), "npid": self.npid.as_dict(), "evaluations": self.evaluations}


def matched_error_gain(bracket=MATCH_BRACKET_M1, xtol: float = MATCH_XTOL_M1) -> MatchedError:
    """The m1 of linear high gain whose Figure 4 RMS error equals Eqn (35)'s, both run in full.

    Brent's method on m1 within ``bracket`` (the error falls with m1: at the ends it is above
    and below Eqn 35's) to ``xtol``.
    """
    b = _checks.finite_array("bracket", bracket).ravel()
    if b.shape != (2,) or not 0.0 <= b[0] < b[1]:
        raise ValueError(f"bracket: expected (low, high) with 0 <= low < high, got {bracket!r}")
    return _matched_error_gain(float(b[0]), float(b[1]), _checks.positive("xtol", xtol))


@functools.lru_cache(maxsize=1)
def _matched_error_gain(lo: float, hi: float, xtol: float) -> MatchedError:
    npid = run_controller("smoothed_eqn35")
    target = npid.figure4_rms_error_rad
    calls = [0]

    def gap(m1: float) -> float:
        calls[0] += 1
        return figure4_rms_error(linear_high_gain_controller(m1)) - target

    if gap(lo) * gap(hi) > 0:
        raise ValueError(f"bracket: the linear gain's Figure 4 error does not cross Eqn (35)'s "
                         f"{1e3 * target:.3f} mrad between m1 = {lo:g} and {hi:g}")
    m1 = float(scipy.optimize.brentq(gap, lo, hi, xtol=xtol))
    linear = run_controller("linear_high_gain_matched", ctrl=linear_high_gain_controller(m1))
    return MatchedError(m1=m1, target_rms_error_rad=target, linear=linear, npid=npid, evaluations=calls[0])
