"""``python -m npid_lib compare``: every NPID law the paper names, and linear high gain, on the simulated SRV-02B.

Runs each controller (linear PID; linear high gain kp = 33.33 (1 + m1), m1 = 1, 2, 5; the
phase rule of Eqn 3; Shahruz-Schwartz, Eqn 2, tuned on a step; the switched law of Eqn 17;
the paper's smoothed law of Eqn 35) through the Figure 5 sweep (0.2 rad, 1-15 rad/s), a
0.2 rad step and the Table 2 residual, with its chatter at the Figure 4 setting; then
Kusik's chatter remedies, each alone and the best combination, against the Figure 4
setting and the paper's 75 %; then the linear analysis of high gain (poles, margins at the
plant input, noise-to-command gain). About 5 s once the simulator is compiled.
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


def linear_rows() -> list[dict]:
    """The linear high-gain analysis as plain numbers (m1 = 0, 1, 2, 5)."""
    from ..servo.plant import ServoParams
    from ..theory.linear_high_gain import linear_high_gain

    s = ServoParams()
    rows = []
    for a in linear_high_gain(s.pot_lsb, s.tach_lsb):
        rows.append({"m1": a.m1, "K": a.K.tolist(), "poles_continuous": _pairs(a.poles_continuous),
                     "poles_sampled_z": _pairs(a.poles_sampled_z),
                     "margins_continuous": a.margins_continuous, "margins_sampled": a.margins_sampled,
                     "margins_sampled_delay1": a.margins_sampled_delay1,
                     "step_overshoot_linear": a.step_overshoot_sampled,
                     "noise_rms_command_V": a.noise_rms_command_V})
    return rows


def _finite(d: dict) -> dict:
    """Margins as JSON: an infinite margin becomes None (strict JSON has no infinity)."""
    return {k: (v if np.isfinite(v) else None) for k, v in d.items()}


def print_tables(controllers, remedies, linear) -> None:
    """The three tables of the text output."""
    print("controllers (Figure 5 sweep 0.2 rad; step 0.2 rad; chatter at the Figure 4 setting)")
    print(f"{'controller':<24s} {'rms error [mrad]':^26s} {'peak':>6s} {'chatter':>8s} {'step':>6s} {'step':>6s} "
          f"{'Table 2':>8s}")
    print(f"{'':<24s} {'1 rad/s':>8s} {'5 rad/s':>8s} {'15 rad/s':>8s} {'[V]':>6s} {'[V]':>8s} {'ovsh':>6s} "
          f"{'[V]':>6s} {'[mrad]':>8s}")
    for c in controllers:
        e = dict(zip(c["frequency_rad_s"], c["rms_error_rad"]))
        cells = "".join(f" {1e3 * e[w]:8.3f}" if w in e else f" {'-':>8s}" for w in (1.0, 5.0, 15.0))
        print(f"{c['name']:<24s}{cells} {max(c['max_command_V']):6.2f} {c['chatter_V']:8.4f} "
              f"{100 * c['step_overshoot']:5.1f}% {c['step_max_command_V']:6.2f} {1e3 * c['residual_rad']:8.3f}")
    if remedies is not None:
        print()
        print("chatter remedies (Figure 4 setting: Eqn 35, m1 = 5, 1 rad/s, 0.2 rad, noise 1 LSB, 12 bit, 1 ms)")
        print(f"{'remedy':<62s} {'chatter [V]':>11s} {'reduction':>9s} {'rms error':>10s} {'price':>7s}")
        for r in remedies["rows"]:
            print(f"{r['name']:<62s} {r['chatter_V']:11.4f} {100 * r['chatter_reduction']:8.1f}% "
                  f"{1e3 * r['rms_error_rad']:6.3f} mrad {100 * r['error_price']:+6.1f}%")
        print(f"paper (Kusik): {100 * remedies['paper']:.0f} % reduction; best combination here: "
              f"{100 * remedies['best']:.1f} % (tracking error price at most {100 * remedies['limit']:.0f} %)")
    print()
    print("linear high gain kp = 33.33 (1 + m1): loop broken at the plant input, sampled at 1 ms")
    print(f"{'m1':>3s} {'kp':>7s} {'closed-loop poles (continuous) [1/s]':<40s} {'PM':>6s} {'PM d=1':>6s} "
          f"{'min|1+L|':>8s} {'GM up':>7s} {'noise u':>8s}")
    for a in linear:
        poles = ", ".join(f"{re:.1f}{im:+.1f}j" if abs(im) > 1e-9 else f"{re:.1f}" for re, im in a["poles_continuous"]
                          if im >= 0)
        ms, md = a["margins_sampled"], a["margins_sampled_delay1"]
        gm = ms["upper_gain_margin_db"]
        print(f"{a['m1']:3g} {a['K'][1]:7.2f} {poles:<40s} {ms['phase_margin_deg']:5.1f}° {md['phase_margin_deg']:5.1f}° "
              f"{ms['stability_margin']:8.3f} {gm:5.1f}dB {a['noise_rms_command_V']:6.3f} V")


def run(args: argparse.Namespace) -> int:
    from ..experiments.controllers import CONTROLLER_NAMES, compare_controllers

    names = tuple(args.controller) if args.controller else CONTROLLER_NAMES
    bad = [n for n in names if n not in CONTROLLER_NAMES]
    if bad:
        raise ValueError(f"--controller: expected names from {', '.join(CONTROLLER_NAMES)}, got {bad[0]!r}")
    comparison = compare_controllers(names)
    controllers = [r.as_dict() for r in comparison.results]
    remedies = None
    out = {"controllers": controllers}
    if not args.no_remedies:
        from ..experiments.chatter import MAX_ERROR_PRICE, chatter_study

        study = chatter_study()
        rows = [r.as_dict() for r in study.table()]
        remedies = {"rows": rows, "paper": study.paper_reduction, "best": study.best.chatter_reduction,
                    "limit": MAX_ERROR_PRICE}
        out["chatter_remedies"] = rows
        out["best_chatter_remedy"] = study.best.as_dict()
        out["paper_chatter_reduction"] = study.paper_reduction
    linear = linear_rows()
    out["shahruz_schwartz_tuning"] = {"params": comparison.tuning.params, "itae": comparison.tuning.itae,
                                      "pid_itae": comparison.tuning.pid_itae,
                                      "overshoot_limit": comparison.tuning.overshoot_limit}
    out["linear_high_gain"] = [dict(a, margins_continuous=_finite(a["margins_continuous"]),
                                    margins_sampled=_finite(a["margins_sampled"]),
                                    margins_sampled_delay1=_finite(a["margins_sampled_delay1"])) for a in linear]
    if args.json:
        print(strict_json(out))
    else:
        print_tables(controllers, remedies, linear)
    return 0
