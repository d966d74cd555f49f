"""``python -m npid_lib calibrate [--json]``: calibrate the simulated servo on PID evidence and score the NPID results.

Fits the one parameter the PID evidence can pin (the Coulomb friction, to Table 2's m1 = 0
residual, by a scipy root find), tests every reading of the paper's unstated choices (units
of x~ in Eqn 35, velocity source, friction, sensor noise, q1 filter, Table 2's reference and
signal) as a hypothesis with 0 continuous parameters, selects the readings by the NPID claims
(a discrete fit: x~'s units are a coarse grid over q0), and labels every NPID claim "selected on"
or "predicted" (held out, by leaving each group of claims out of the selection), with the band
the unpinned settings leave and the rows tied with the winner. About 20-30 s on 2 cores. The simulator's
defaults are not changed (see notebook 14); ``reproduce --model calibrated`` writes the
figures of the calibrated model.

--json prints one object: fitted, fit_targets, predictions (each with a status), knobs, tie,
hypotheses and more (see
npid_lib.experiments.calibration_report.calibrate).
"""
from __future__ import annotations

import argparse

from .output import strict_json


def add_parser(sub) -> None:
    p = sub.add_parser(
        "calibrate",
        help="fit the servo on PID evidence, select readings and predict the held-out NPID claims",
        description=__doc__.split("\n\n", 1)[1],
    )
    p.add_argument("--json", action="store_true", help="print one JSON object instead of the text report")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from ..experiments.calibration_report import calibrate, report_lines

    report = calibrate()
    print(strict_json(report) if args.json else "\n".join(report_lines(report)))
    return 0
