"""Exercises of notebook 14 (the calibration on PID evidence): answers computed by the calibration protocol.

None of the answers is printed in the notebook: each asks for another reading, another fit target
or another selection than the ones the notebook shows.
"""
from __future__ import annotations

import functools
import math

from scipy.optimize import root_scalar

from ..experiments import calibration as cal
from ..experiments import hypotheses as hy
from ..paper import published
from .feedback import Exercise

#: Exercise 14.1: x~ held in arc-minutes (and arc-min/s, arc-min s): the factor on every component.
ARCMIN_PER_RAD = 60.0 * 180.0 / math.pi
#: Exercise 14.2: the other fit target, Table 2's m1 = 1 row (an NPID number), on the calibrated readings.
FIT_M1 = 1.0
#: Exercise 14.3: the model and the claim whose simulated value is asked for.
MODEL_3 = (("units", "degrees"), ("friction", "fitted"))
CLAIM_3 = "figure5_mid_band_db_m1_2"
#: Exercise 14.4: the runner-up of the tie (the same readings as the winner but x~ in degrees) and its claim.
RUNNER_UP = (("units", "degrees"), ("friction", "fitted"), ("noise", "one_lsb"))
CLAIM_4 = "table2_m1_5"
#: Exercise 14.5: the groups of claims left out of the selection together.
LEFT_OUT_5 = ("table2", "figure7")
#: Relative tolerance of answers computed from printed numbers (about 0.5 %).
PRINTED_REL = 5e-3


def si_equivalent_q0() -> float:
    """q0 in SI units equivalent to the paper's q0 with x~ in arc-minutes: q0 / (60 * 180 / pi) (Eqn 35 is
    homogeneous of degree 1 in x~)."""
    return published.Q0.value / ARCMIN_PER_RAD


@functools.lru_cache(maxsize=1)
def scale_fitted_on_m1_1() -> float:
    """The friction scale (x Table 1) at which Table 2's m1 = 1 residual of the calibrated readings equals
    the paper's (Brent's root find over 1-5 x Table 1, as section 4 does for m1 = 0)."""
    target = dict(zip(published.TABLE2_M1, published.TABLE2_RESIDUAL_RAD.value))[FIT_M1]

    def f(s):
        m = cal.Model(cal.CALIBRATED_READINGS, coulomb_scale=s)
        return cal.table2_residuals(m, m1=(FIT_M1,))[0] - target

    return float(root_scalar(f, bracket=(1.0, 5.0), method="brentq", xtol=1e-4).root)


def value_3() -> float:
    """:data:`CLAIM_3` simulated under :data:`MODEL_3` (friction fitted on the PID row) [dB]."""
    return cal.outcome(cal.Model(MODEL_3)).values[CLAIM_3]


def runner_up_error() -> float:
    """The relative error of :data:`CLAIM_4` under :data:`RUNNER_UP` [1]."""
    rows = cal.prediction_rows(cal.outcome(cal.Model(RUNNER_UP)))
    return next(r["error"] for r in rows if r["claim"] == CLAIM_4)


def friction_when_left_out() -> str:
    """The friction reading of the model selected with the groups :data:`LEFT_OUT_5` left out."""
    table = hy.hypothesis_table()  # cheap after calibrate(): the outcomes are cached
    keys = tuple(k for g in LEFT_OUT_5 for k in hy.CLAIM_GROUPS[g])
    return hy.select(table.outcomes, keys).model["friction"]


EXERCISES = (
    Exercise("14.1", "number", si_equivalent_q0, rel=PRINTED_REL,
             hint="section 3: multiplying x~ by c multiplies q1 by c, so the SI q0 is the arc-minute q0 divided "
                  "by c; how many arc-minutes is one radian?"),
    # the residual jumps by up to about 1 % as stick-slip events come and go, so roots found
    # another way differ by that much
    Exercise("14.2", "number", scale_fitted_on_m1_1, rel=1.5e-2,
             hint="section 4 fits the PID row with a root find; do the same for another row of Table 2, with "
                  "the calibrated readings held fixed (cal.table2_residuals takes the m1 values to run)."),
    Exercise("14.3", "number", value_3, rel=PRINTED_REL,
             hint="every row of section 5 is an outcome of a model; an outcome keeps each claim's simulated "
                  "value, not only its verdict (the middle band is in dB, not a ratio)."),
    Exercise("14.4", "number", runner_up_error, rel=PRINTED_REL,
             hint="the runner-up is the second row of the tie in section 5; its Table 2 error is computed the "
                  "way the winner's is (a relative error, negative when the model is below the paper)."),
    Exercise("14.5", "choice", friction_when_left_out, choices=tuple(r.name for r in cal.READINGS["friction"]),
             hint="section 6 leaves one group out at a time; the selection rule takes any claims to leave out. "
                  "Remember what the rule prefers when rows meet as many claims."),
)
