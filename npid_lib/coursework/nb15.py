"""Exercises of notebook 15 (every NPID law and linear high gain on one servo; Kusik's chatter remedies).

Answers computed from the linear analysis (:mod:`npid_lib.theory.linear_high_gain`), the
comparison (:mod:`npid_lib.experiments.controllers`) and the remedies
(:mod:`npid_lib.experiments.chatter`).
"""
from __future__ import annotations

from functools import lru_cache

from ..experiments import chatter
from ..experiments.controllers import figure4_run
from ..servo.controller import ControllerParams
from ..servo.metrics import run_summary
from ..servo.plant import ServoParams
from ..theory.linear_high_gain import analyse_gain
from .feedback import Exercise

#: Exercise 15.1: the m1 of the linear high gain whose continuous phase margin is asked for.
PM_M1 = 5.0
#: Exercise 15.2: the m1 whose noise-to-command RMS is asked for (beyond section 2's table: not interpolated).
NOISE_M1 = 10.0
#: Exercise 15.2: the tachometer's noise in ADC levels (a worn tachometer; the potentiometer keeps one level).
NOISE_TACH_LEVELS = 4.0
#: Exercise 15.3: the m1 at which the phase rule's chatter is compared with Eqn (35)'s (section 3 runs m1 = 5).
CHATTER_M1 = 2.0
#: Exercise 15.4: the remedies combined.
COMBINATION = ("quiet_sensors", "sample_rate_4_khz")


@lru_cache(maxsize=None)
def _analysis(m1: float):
    s = ServoParams()
    return analyse_gain(m1, s.pot_lsb, s.tach_lsb)


def phase_margin_deg() -> float:
    """Continuous phase margin of kp = 33.33 (1 + PM_M1), loop broken at the plant input [deg]."""
    return _analysis(PM_M1).margins_continuous["phase_margin_deg"]


def noise_rms_command_V() -> float:
    """RMS command from white noise of one ADC level on the potentiometer and NOISE_TACH_LEVELS on the
    tachometer, kp = 33.33 (1 + NOISE_M1), sampled at 1 ms [V]."""
    s = ServoParams()
    return analyse_gain(NOISE_M1, s.pot_lsb, NOISE_TACH_LEVELS * s.tach_lsb).noise_rms_command_V


def phase_rule_chatter_ratio() -> float:
    """Chatter of Eqn (3) over that of Eqn (35), both with m1 = CHATTER_M1, at the Figure 4 setting [1]."""
    c3 = run_summary(figure4_run(ControllerParams(law="phase_eqn3", m1=CHATTER_M1)))["chatter_V"]
    c35 = run_summary(figure4_run(ControllerParams(law="smoothed_eqn35", m1=CHATTER_M1)))["chatter_V"]
    return c3 / c35


def combination_reduction() -> float:
    """Chatter reduction [fraction] of :data:`COMBINATION` against the Figure 4 setting."""
    base = chatter.chatter_on_grid(chatter.remedied_run(()))
    return 1.0 - chatter.chatter_on_grid(chatter.remedied_run(COMBINATION)) / base


EXERCISES = (
    Exercise("15.1", "number", phase_margin_deg, rel=2e-3,
             hint="build L(s) = (kd s + kp + ki/s) b / (s (s + a0)) with control.tf, kp = 33.33 (1 + m1), "
                  "and take the phase margin of control.stability_margins (degrees); the loop is broken at "
                  "the plant input, and it is the continuous loop that is asked for."),
    Exercise("15.2", "number", noise_rms_command_V, rel=0.012,
             hint="either the H2 gains of section 2 (analyse_gain(m1, pot noise, tach noise).noise_rms_command_V, "
                  "each noise as a standard deviation in rad and rad/s) or a seeded run of at least 60 s with a "
                  "zero reference, friction and quantization off and noise on (K0 with kp raised, m1 = 0, "
                  "servo=ServoParams(noise_tach=...)): the RMS of u after the transient, in volts. The two "
                  "sensors' contributions add as powers, and only the potentiometer's grows with kp."),
    Exercise("15.3", "number", phase_rule_chatter_ratio, rel=5e-3,
             hint="run figure4_run(ControllerParams(law=..., m1=2.0)) for law 'phase_eqn3' and 'smoothed_eqn35' "
                  "and divide the first run_summary(...)['chatter_V'] by the second (a ratio, not a difference; "
                  "section 3's table is at m1 = 5, not 2)."),
    Exercise("15.4", "number", combination_reduction, rel=5e-3,
             hint="1 - chatter / baseline chatter, both with chatter.chatter_on_grid (the 4 kHz run is "
                  "averaged to 1 ms first) of chatter.remedied_run(names); a fraction, not a per cent; "
                  "keep at least three significant digits."),
)
