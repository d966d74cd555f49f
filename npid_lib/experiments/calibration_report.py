"""The calibration (notebook 14) as one report: the fit, the out-of-sample predictions with their band,
and the hypothesis table -- what ``python -m npid_lib calibrate`` prints and notebook 14 shows.

:func:`calibrate` runs :func:`~npid_lib.experiments.hypotheses.hypothesis_table` and the
winner's :func:`~npid_lib.experiments.hypotheses.profile` and returns a plain dict (lists,
numbers, strings); :func:`report_lines` turns it into the text the command prints.

This module is numbers only; it draws nothing.
"""
from __future__ import annotations

from .calibration import (CALIBRATED_READINGS, FIT_CLAIMS, PID_CHECKS, Model, model_settings, prediction_rows)
from .hypotheses import held_out, hypothesis_table, profile


def calibrate() -> dict:
    """Fit on PID evidence, predict the NPID claims, and tabulate every hypothesis (about 20-30 s on 2 cores).

    Returns
    -------
    dict
        ``model`` (the winner's name), ``readings`` (its reading of each unstated choice, 0
        fitted parameters each), ``fitted`` (fitted parameter name -> value),
        ``fit_targets`` and ``pid_checks`` (lists of ``claim``, ``paper``, ``fitted_value`` /
        ``predicted``, ``met``), ``predictions`` (list of ``claim``, ``paper``, ``predicted``,
        ``error``, ``error_unit``, ``tolerance``, ``met``, ``band_low``, ``band_high``, ``source``),
        ``band`` (what the profile moved), ``hypotheses`` (list of ``name``, ``kind``,
        ``fitted_parameters``, ``claims_met``, ``claims_total``, ``broken``),
        ``incompatibilities`` (``exclusive``, ``antagonisms``, ``never_met``,
        ``never_together``), ``calibrated_readings_are_winner`` and ``defaults_changed``
        (False: the simulator keeps the Table 1 model, see notebook 14), ``hypotheses_tried``
        (how many models the selection looked at) and ``held_out`` (the leave-one-group-out check).
    """
    table = hypothesis_table()
    win = table.winner
    band = profile(win)
    servo = model_settings(win.model).servo
    fitted = {}
    if win.model.fitted_parameters:
        fitted = {"coulomb_torque_Nm": servo.coulomb_torque}
    preds = prediction_rows(win)
    for p in preds:
        p["band_low"], p["band_high"] = band.low[p["claim"]], band.high[p["claim"]]
    return dict(
        model=win.model.name,
        readings=dict(win.model.readings),
        fitted_parameters=win.model.fitted_parameters,
        fitted=fitted,
        fitted_over_table1=win.model.coulomb_scale,
        fit_targets=[dict(claim=c.key, paper=c.paper, fitted_value=win.values[c.key], source=c.source)
                     for c in FIT_CLAIMS],
        pid_checks=[dict(claim=c.key, paper=c.paper, predicted=win.values[c.key], met=win.met(c.key),
                         source=c.source) for c in PID_CHECKS],
        predictions=preds,
        band=dict(points=[dict(moved=label, coulomb_scale_x_table1=p.model.coulomb_scale,
                               table2_m1_0=p.values["table2_m1_0"], claims_met=p.claims_met,
                               claims_total=p.claims_total, broken=[k for k in p.tested if not p.met(k)])
                          for label, p in zip(band.labels, band.points)],
                  coulomb_scale_x_table1=list(band.coulomb_scale),
                  moved="stiction F_s/F_c 1-2; noise 0.5-2 ADC levels x Table 2 reference 1 or 2 rad/s x "
                        "Table 2 signal true or measured error; friction refitted to Table 2's PID row at "
                        "every point"),
        hypotheses=[{k: r[k] for k in ("name", "kind", "fitted_parameters", "claims_met", "claims_total", "broken")}
                    for r in table.summary()],
        incompatibilities=dict(exclusive=table.exclusive, antagonisms=table.antagonisms,
                               with_pid_evidence=table.pid_incompatible, never_met=table.never_met,
                               never_together=[list(p) for p in table.never_together]),
        hypotheses_tried=table.tried,
        held_out=held_out(table),
        calibrated_readings_are_winner=Model(CALIBRATED_READINGS).readings == win.model.readings,
        defaults_changed=False,
    )


def _fmt(value: float, unit: str) -> str:
    return f"{value:+.1f} dB" if unit == "dB" else f"{100 * value:+.0f} %"


def report_lines(report: dict) -> list[str]:
    """The report of :func:`calibrate` as text: fit, predictions with band, hypothesis table, incompatibilities."""
    n = report["fitted_parameters"]
    lines = [f"winner: {report['model']} ({n} parameter{'s' * (n != 1)} fitted on PID evidence)"]
    for k, v in report["fitted"].items():
        lines.append(f"  fitted {k} = {v:.4g} ({report['fitted_over_table1']:.3g} x Table 1's 0.015 N m)")
    for t in report["fit_targets"]:
        lines.append(f"  fit target {t['claim']}: paper {t['paper']:.4g}, fitted model {t['fitted_value']:.4g}")
    for t in report["pid_checks"]:
        lines.append(f"  PID check {t['claim']}: below {t['paper']:.4g}, model {t['predicted']:.4g} "
                     f"({'met' if t['met'] else 'broken'})")
    lines += ["", "out-of-sample predictions (NPID, nothing adjusted):",
              f"  {'claim':30s} {'paper':>8s} {'predicted':>10s} {'error':>8s}  "
              f"{'band over the profile':>22s}  verdict"]
    for p in report["predictions"]:
        err = _fmt(p["error"], p["error_unit"])
        lines.append(f"  {p['claim']:30s} {p['paper']:8.4g} {p['predicted']:10.4g} {err:>8s}"
                     f"  {p['band_low']:10.4g} - {p['band_high']:<9.4g}  {'met' if p['met'] else 'broken'}")
    lines += ["", "the profile (what the PID evidence leaves free; friction refitted at each point):"]
    for p in report["band"]["points"]:
        lines.append(f"  {p['moved']:72s} friction {p['coulomb_scale_x_table1']:.3f} x  "
                     f"{p['claims_met']}/{p['claims_total']}  broken: {', '.join(p['broken']) or '-'}")
    lines += ["", "hypothesis table:", f"  {'hypothesis':76s} {'fitted':>6s} {'met':>6s}  broken"]
    for h in report["hypotheses"]:
        lines.append(f"  {h['name']:76s} {h['fitted_parameters']:6d} {h['claims_met']:3d}/{h['claims_total']:<2d}  "
                     f"{', '.join(h['broken']) or '-'}")
    lines += ["", f"selection check ({report['hypotheses_tried']} hypotheses tried; each group of claims left out "
              "in turn, the best row on the others):"]
    for h in report["held_out"]:
        lines.append(f"  {h['held_out']:11s} held out: selected {h['selected']}, meets {h['met']} of {h['total']}")
    inc = report["incompatibilities"]
    lines += ["", "readings that break a PID-only statement in every row: "
              + ("; ".join(f"{r} ({c})" for r, c in inc["with_pid_evidence"]) or "-"),
              "never met by any hypothesis: " + (", ".join(inc["never_met"]) or "-"),
              "never met together: " + ("; ".join(" & ".join(p) for p in inc["never_together"]) or "-"),
              "readings breaking together what each meets alone: "
              + ("; ".join(" & ".join(a["readings"]) + f" ({', '.join(a['claims'])})" for a in inc["antagonisms"])
                 or "-")]
    return lines
