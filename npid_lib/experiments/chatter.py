"""Kusik's chatter remedies measured on the simulated servo against the Figure 4 setting (Section 6.1; beyond).

Section 6.1: chatter "arises with non-ideal attributes of the system: sensor quantization and
other noise and sampling delay. By optimizing sensor characteristics and sample rate, and
modifying the behavior of NPID control around zero error, Kusik found that chatter could be
reduced by 75 %". Kusik's thesis is not available to us, so each remedy here is one
setting, fixed in advance by a stated rule (never tuned on the chatter it is measured by):

================================  ==============================================================
``adc_16_bit``                    sensor resolution: a 16-bit ADC instead of 12 (both sensors;
                                  the analog noise is unchanged, 4.883 mV)
``quiet_sensors``                 better sensors: noise std a quarter of a 12-bit level
``sample_rate_4_khz``             sample rate 4 kHz (Ts = 0.25 ms; the same noise per sample)
``dead_zone_e``                   no high gain while |e| < one potentiometer level (2.95 mrad)
``dead_zone_q1``                  the switch needs q1f > q0 (Eqn 35 shifted by q0)
``hysteresis_q1``                 the switch turns on at q1f > q0 and off at q1f <= 0
``q0_growth``                     q0 grows as q0 e_g / |e| below e_g = one potentiometer level
``differenced_velocity``          for comparison (not a remedy): velocity from the differenced
                                  potentiometer instead of the tachometer
================================  ==============================================================

The baseline is the Figure 4 run of :mod:`npid_lib.experiments.figure4` (Eqn 35, m1 = 5,
1 rad/s, 0.2 rad, seeded noise of one ADC level, 12 bits, 1 ms). Chatter is the suite's
chatter index (:func:`~npid_lib.servo.metrics.chatter_index`, the RMS sample-to-sample change
of the command over the steady-state window); a run sampled faster than 1 ms is first
averaged over each 1 ms (the voltage the motor integrates over the baseline's sample), so
that the index compares the same thing at every sample rate (the index of the run's own
samples is kept beside it: at 4 kHz, with the same noise per sample, most of the averaged
index's fall is the averaging of four independent noise samples, about 1/sqrt(4)). The reduction is
1 - chatter / chatter(baseline), beside the paper's 75 %; the price is the RMS tracking
error of the same run against the baseline's.

Every combination of the seven remedies (2^7 runs) is measured; the **best combination** is
the one of largest chatter reduction whose RMS tracking error stays within
:data:`MAX_ERROR_PRICE` of the baseline's (a remedy that removes NPID's gain removes its
chatter too: the limit keeps the NPID worth having).

This module is numbers only; it draws nothing.
"""
from __future__ import annotations

import itertools
from dataclasses import dataclass, replace

import numpy as np

from .. import _checks
from ..paper import published
from ..servo.controller import ControllerParams
from ..servo.metrics import chatter_index
from ..servo.plant import ServoParams
from .choices import FIGURE4_M1
from .controllers import figure4_run

#: The ADC resolution of the resolution remedy [bits].
ADC_BITS_REMEDY = 16
#: The sensor-noise std of the quiet-sensor remedy, as a fraction of the default (one 12-bit level).
QUIET_NOISE_FACTOR = 0.25
#: The sample period of the sample-rate remedy [s] (4 kHz).
TS_REMEDY_S = 0.25e-3
#: The chatter index is compared on this sample grid [s] (the baseline's, 1 ms).
CHATTER_GRID_S = 1e-3
#: The largest rise of the RMS tracking error the best combination may cost [fraction].
MAX_ERROR_PRICE = 0.25
#: The remedies that are combined (``differenced_velocity`` is measured alone, for comparison).
REMEDIES = ("adc_16_bit", "quiet_sensors", "sample_rate_4_khz", "dead_zone_e", "dead_zone_q1", "hysteresis_q1",
            "q0_growth")
COMPARISONS = ("differenced_velocity",)


def _changes(names) -> tuple[dict, dict, dict]:
    """(controller changes, servo changes, run changes) of the remedies ``names``."""
    s0 = ServoParams()
    q0 = ControllerParams().q0
    ctrl, servo, run = {}, {}, {}
    for n in names:
        if n == "adc_16_bit":
            servo["adc_bits"] = ADC_BITS_REMEDY
        elif n == "quiet_sensors":
            servo.update(noise_pot=QUIET_NOISE_FACTOR * s0.noise_pot, noise_tach=QUIET_NOISE_FACTOR * s0.noise_tach)
        elif n == "sample_rate_4_khz":
            run["ts"] = TS_REMEDY_S
        elif n == "dead_zone_e":
            ctrl["dead_zone_e"] = s0.pot_lsb
        elif n == "dead_zone_q1":
            ctrl["dead_zone_q1"] = q0
        elif n == "hysteresis_q1":
            ctrl["hysteresis_q1"] = q0
        elif n == "q0_growth":
            ctrl["q0_growth_error"] = s0.pot_lsb
        elif n == "differenced_velocity":
            servo["velocity_source"] = "differenced"
        else:
            raise ValueError(f"remedies: expected names from {REMEDIES + COMPARISONS}, got {n!r}")
    return ctrl, servo, run


def remedied_run(names=(), m1: float = FIGURE4_M1):
    """The Figure 4 NPID run with the remedies ``names`` applied (a SimResult)."""
    ctrl, servo, run = _changes(names)
    c = replace(ControllerParams(m1=m1), **ctrl)
    return figure4_run(c, servo=ServoParams().replace(**servo), **run)


def chatter_on_grid(result, grid_s: float = CHATTER_GRID_S) -> float:
    """Chatter index [V] of a run over its metrics window, the command averaged onto a ``grid_s`` grid first."""
    k = int(round(grid_s / result.ts))
    if k < 1 or abs(k * result.ts - grid_s) > 1e-9 * grid_s:
        raise ValueError(f"grid_s: expected a whole multiple of the run's ts = {result.ts:g} s, got {grid_s:g} s")
    i0 = result.settings.window_start()
    i0 += (-i0) % k
    u = result.u[i0:]
    u = u[: u.size - u.size % k].reshape(-1, k).mean(axis=1)
    return chatter_index(u)


def _rms_error(result) -> float:
    i0 = result.settings.window_start()
    return float(np.sqrt(np.mean(result.e[i0:] ** 2)))


@dataclass
class RemedyResult:
    """One remedy (or combination) at the Figure 4 setting.

    Attributes
    ----------
    name : str
        The remedy, or the remedies joined by ``+``.
    remedies : tuple of str
    chatter_V : float
        Chatter index [V] (on the 1 ms grid).
    chatter_per_sample_V : float
        Chatter index of the run's own samples [V] (the same as ``chatter_V`` at 1 ms; per
        0.25 ms sample at 4 kHz, not averaged).
    chatter_reduction : float
        1 - chatter_V / baseline chatter [fraction] (the paper's is 0.75).
    rms_error_rad : float
        RMS tracking error [rad]; ``error_price`` its rise over the baseline's [fraction].
    """

    name: str
    remedies: tuple
    chatter_V: float
    chatter_reduction: float
    rms_error_rad: float
    error_price: float
    chatter_per_sample_V: float

    def as_dict(self) -> dict:
        """The ``chatter_remedies`` entry of ``compare --json``."""
        return {"name": self.name, "chatter_V": self.chatter_V, "chatter_reduction": self.chatter_reduction,
                "rms_error_rad": self.rms_error_rad, "error_price": self.error_price,
                "chatter_per_sample_V": self.chatter_per_sample_V}


@dataclass
class ChatterStudy:
    """Every remedy alone, the best combination, and all combinations.

    Attributes
    ----------
    baseline : RemedyResult
        The Figure 4 NPID run (name ``figure4_baseline``).
    pid : RemedyResult
        The linear PID at the same setting (the chatter NPID adds to).
    alone : list of RemedyResult
        Each of :data:`REMEDIES` and :data:`COMPARISONS` alone.
    best : RemedyResult
        The best combination (module docstring); ``all_together`` every remedy at once.
    combinations : list of RemedyResult
        All 2^7 combinations (the empty one is the baseline).
    paper_reduction : float
        The paper's 0.75.
    """

    baseline: RemedyResult
    pid: RemedyResult
    alone: list
    best: RemedyResult
    all_together: RemedyResult
    combinations: list
    paper_reduction: float

    def table(self) -> list[RemedyResult]:
        """The rows ``compare`` prints: baseline, PID, each remedy alone, all together, the best."""
        best = replace(self.best, name="best: " + self.best.name)
        together = replace(self.all_together, name="all remedies together")
        return [self.baseline, self.pid, *self.alone, together, best]


def chatter_study(max_error_price: float = MAX_ERROR_PRICE) -> ChatterStudy:
    """Measure every remedy and combination at the Figure 4 setting (see the module docstring)."""
    max_error_price = _checks.nonnegative("max_error_price", max_error_price)
    base_run = remedied_run(())
    c0, e0 = chatter_on_grid(base_run), _rms_error(base_run)

    def result(name, names, run):
        c, e = chatter_on_grid(run), _rms_error(run)
        return RemedyResult(name=name, remedies=tuple(names), chatter_V=c, chatter_reduction=1.0 - c / c0,
                            rms_error_rad=e, error_price=e / e0 - 1.0,
                            chatter_per_sample_V=chatter_index(run.u, run.settings.window_start()))

    baseline = result("figure4_baseline", (), base_run)
    pid = result("linear_pid", (), remedied_run((), m1=0.0))
    alone = [result(n, (n,), remedied_run((n,))) for n in REMEDIES + COMPARISONS]
    combos = []
    for k in range(len(REMEDIES) + 1):
        for names in itertools.combinations(REMEDIES, k):
            combos.append(baseline if not names else result("+".join(names), names, remedied_run(names)))
    ok = [r for r in combos if r.error_price <= max_error_price]
    best = max(ok, key=lambda r: r.chatter_reduction)
    return ChatterStudy(baseline=baseline, pid=pid, alone=alone, best=best, all_together=combos[-1],
                        combinations=combos, paper_reduction=float(published.CHATTER_REDUCTION.value))
