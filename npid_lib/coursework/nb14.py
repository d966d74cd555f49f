"""Exercises of notebook 14 (the calibration on PID evidence): answers computed by the calibration protocol."""
from __future__ import annotations

from ..experiments import calibration as cal
from ..experiments import hypotheses as hy
from ..paper import published
from .feedback import Exercise

#: Exercise 14.1: the reading of x~'s units whose SI-equivalent q0 is asked for.
UNITS_READING = "degrees"
#: Exercise 14.2: the model whose friction is fitted (the Table 1 model with only the friction fitted).
FIT_READINGS = (("friction", "fitted"),)
#: Exercise 14.3: the claim asked about, on the model of exercise 14.2.
CLAIM_3 = "figure5_max_reduction_db"
#: Exercise 14.4: the claim whose out-of-sample error is asked for, on the calibrated model.
CLAIM_4 = "table2_m1_5"
#: Exercise 14.5: the group of claims left out of the selection.
HELD_OUT_GROUP = "figure5"


def si_equivalent_q0() -> float:
    """q0 in SI units equivalent to the paper's q0 with x~ in degrees: q0 / (180 / pi) (Eqn 35 is homogeneous)."""
    c = cal.reading("units", UNITS_READING).settings["x_scale"][0]
    return published.Q0.value / c


def fitted_scale() -> float:
    """The friction scale (x Table 1) fitted to Table 2's PID row on the model of :data:`FIT_READINGS`."""
    return cal.fit_friction(cal.Model(FIT_READINGS)).coulomb_scale


def claim_met_after_fit() -> str:
    """"yes" when the friction-fitted Table 1 model meets :data:`CLAIM_3`, else "no"."""
    return "yes" if cal.outcome(cal.Model(FIT_READINGS)).met(CLAIM_3) else "no"


def calibrated_error() -> float:
    """The out-of-sample relative error of :data:`CLAIM_4` under the calibrated model [1]."""
    rows = cal.prediction_rows(cal.outcome(cal.Model(cal.CALIBRATED_READINGS)))
    return next(r["error"] for r in rows if r["claim"] == CLAIM_4)


def held_out_survives() -> str:
    """"yes" when the model selected without :data:`HELD_OUT_GROUP` meets at least half of that group."""
    table = hy.hypothesis_table()  # cheap after calibrate(): the outcomes are cached
    row = next(r for r in hy.held_out(table) if r["held_out"] == HELD_OUT_GROUP)
    return "yes" if 2 * row["met"] >= row["total"] else "no"


EXERCISES = (
    Exercise("14.1", "number", si_equivalent_q0, rel=1e-6,
             hint="q1 of Eqn (35) is homogeneous of degree 1 in x~: multiplying x~ by c multiplies q1 by c, "
                  "so k1 is unchanged if q0 is multiplied by c too; how many degrees is one radian?"),
    # the PID residual jumps by up to about 1 % as stick-slip events come and go, so roots found
    # another way differ by that much
    Exercise("14.2", "number", fitted_scale, rel=1.5e-2,
             hint="solve cal.pid_residual(cal.Model((('friction', 'fitted'),), coulomb_scale=s)) = "
                  "paper.TABLE2_RESIDUAL_RAD.value[0] for s with scipy.optimize.root_scalar "
                  "(method='brentq') on a bracket where the difference changes sign (section 3)."),
    Exercise("14.3", "choice", claim_met_after_fit, choices=("yes", "no"),
             hint="cal.outcome(cal.Model((('friction', 'fitted'),))) fits and evaluates the model; its "
                  "met('figure5_max_reduction_db') says whether the claim is within 2 dB."),
    Exercise("14.4", "number", calibrated_error, rel=1e-6,
             hint="cal.prediction_rows(cal.outcome(cal.Model(cal.CALIBRATED_READINGS))) lists every NPID "
                  "claim with its error; take the row of 'table2_m1_5' (a relative error: negative when "
                  "the prediction is below the paper's)."),
    Exercise("14.5", "choice", held_out_survives, choices=("yes", "no"),
             hint="hy.held_out(hy.hypothesis_table()) lists, for each group of claims left out, the model "
                  "selected on the others and how many of the held-out claims it meets."),
)
