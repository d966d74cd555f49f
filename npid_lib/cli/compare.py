"""``python -m npid_lib compare``: every NPID law the paper names, and linear high gain, on the simulated SRV-02B.

Runs each controller (linear PID; linear high gain kp = 33.33 (1 + m1), m1 = 1, 2, 5; the
phase rule of Eqn 3; Shahruz-Schwartz, Eqn 2, tuned on a step; the switched law of Eqn 17;
the paper's smoothed law of Eqn 35) through the Figure 5 sweep (0.2 rad, 1-15 rad/s), a
0.2 rad step and the Table 2 residual, with its chatter at the Figure 4 setting; then
Kusik's chatter remedies, each alone and the best combination, against the Figure 4
setting and the paper's 75 %; then linear high gain at Eqn (35)'s Figure 4 error (m1 by a
root find) beside Eqn (35); then the linear analysis of high gain (poles, margins at the
plant input, noise-to-command gain; zeros, the slow pole and a 1 V load disturbance). Each
--controller name at most once. About 10-25 s once the simulator is compiled (2 shared cores).
"""
from __future__ import annotations

import argparse

import numpy as np

from .output import strict_json


def add_parser(sub) -> None:
    p = sub.add_parser("compare", help="compare every NPID law and linear high gain; chatter remedies",
                       description=__doc__.split("\n\n", 1)[1])
    p.add_argument("--controller", action="append", default=None, metavar="NAME",
                   help="compare only this controller (repeatable; default all)")
    p.add_argument("--no-remedies", action="store_true", help="skip the chatter remedies")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(run=run)


def _pairs(z) -> list:
    return [[float(np.real(v)), float(np.imag(v))] for v in z]


def linear_rows(analyses) -> list[dict]:
    """The linear high-gain analyses as plain numbers."""
    rows = []
    for a in analyses:
        rows.append({"m1": a.m1, "K": a.K.tolist(), "poles_continuous": _pairs(a.poles_continuous),
                     "poles_sampled_z": _pairs(a.poles_sampled_z),
                     "margins_continuous": a.margins_continuous, "margins_sampled": a.margins_sampled,
                     "margins_sampled_delay1": a.margins_sampled_delay1,
                     "step_overshoot_linear": a.step_overshoot_sampled,
                     "noise_rms_command_V": a.noise_rms_command_V,
                     "controller_zeros": _pairs(a.controller_zeros), "reference_zero": a.reference_zero,
                     "slow_pole": a.slow_pole, "slow_mode_step_residue": a.slow_mode_step_residue,
                     "pair_damping": a.pair_damping if np.isfinite(a.pair_damping) else None,
                     "disturbance_times_s": a.disturbance_times_s.tolist(),
                     "disturbance_y_rad": a.disturbance_y_rad.tolist(),
                     "disturbance_peak_rad": a.disturbance_peak_rad})
    return rows


def _finite(d: dict) -> dict:
    """Margins as JSON: an infinite margin becomes None (strict JSON has no infinity)."""
    return {k: (v if np.isfinite(v) else None) for k, v in d.items()}


def run(args: argparse.Namespace) -> int:
    from ..experiments.controllers import CONTROLLER_NAMES, compare_controllers, matched_error_gain
    from ..experiments.controllers_text import (comparison_lines, linear_lines, matched_lines, remedy_lines,
                                                zero_lines)
    from ..servo.plant import ServoParams
    from ..theory.linear_high_gain import linear_high_gain

    names = tuple(args.controller) if args.controller else CONTROLLER_NAMES
    bad = [n for n in names if n not in CONTROLLER_NAMES]
    if bad:
        raise ValueError(f"--controller: expected names from {', '.join(CONTROLLER_NAMES)}, got {bad[0]!r}")
    twice = [n for i, n in enumerate(names) if n in names[:i]]
    if twice:
        raise ValueError(f"--controller: each name at most once, got {twice[0]!r} twice")
    comparison = compare_controllers(names)
    controllers = [r.as_dict() for r in comparison.results]
    study = None
    out = {"controllers": controllers}
    if not args.no_remedies:
        from ..experiments.chatter import chatter_study

        study = chatter_study()
        out["chatter_remedies"] = [r.as_dict() for r in study.table()]
        out["best_chatter_remedy"] = study.best.as_dict()
        out["paper_chatter_reduction"] = study.paper_reduction
    matched = matched_error_gain()
    out["matched_error"] = matched.as_dict()
    servo = ServoParams()
    analyses = linear_high_gain(servo.pot_lsb, servo.tach_lsb)
    linear = linear_rows(analyses)
    out["shahruz_schwartz_tuning"] = {"params": comparison.tuning.params, "itae": comparison.tuning.itae,
                                      "pid_itae": comparison.tuning.pid_itae,
                                      "overshoot_limit": comparison.tuning.overshoot_limit}
    out["linear_high_gain"] = [dict(a, margins_continuous=_finite(a["margins_continuous"]),
                                    margins_sampled=_finite(a["margins_sampled"]),
                                    margins_sampled_delay1=_finite(a["margins_sampled_delay1"])) for a in linear]
    if args.json:
        print(strict_json(out))
    else:
        blocks = ([comparison_lines(comparison)] + ([remedy_lines(study)] if study else [])
                  + [matched_lines(matched), linear_lines(analyses), zero_lines(analyses)])
        print("\n\n".join("\n".join(b) for b in blocks))
    return 0
