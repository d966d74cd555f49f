"""The calibration (notebook 14) as one report: the fit, the predictions labelled fitted / selected on /
predicted with their band, the tie and the hypothesis table -- what ``python -m npid_lib calibrate``
prints and notebook 14 shows.

:func:`calibrate` runs :func:`~npid_lib.experiments.hypotheses.hypothesis_table` and the
winner's :func:`~npid_lib.experiments.hypotheses.profile` and returns a plain dict (lists,
numbers, strings); :func:`report_lines` turns it into the text the command prints.

This module is numbers only; it draws nothing.
"""
from __future__ import annotations

import textwrap

from .calibration import (CALIBRATED_READINGS, FIT_CLAIMS, PID_CHECKS, TABLE1_READINGS, Model, model_settings,
                          prediction_rows, units_as_q0)
from .hypotheses import claim_status, held_out, hypothesis_table, profile, tie

#: Width of the report's lines: longer lists of claims wrap onto indented lines.
WIDTH = 100
#: How each status is printed.
STATUS_LABELS = {"fitted": "fitted", "selected_on": "selected on", "predicted": "predicted"}
#: Short names of the claim groups in the tie table.
GROUP_LABELS = {"table2": "T2", "figure5": "Fig5", "figure6": "Fig6", "figure7": "Fig7", "pid_check": "PID"}


def calibrate() -> dict:
    """Fit on PID evidence, predict the NPID claims, and tabulate every hypothesis (about 20-30 s on 2 cores).

    Returns
    -------
    dict
        ``model`` (the winner's name), ``readings`` (its reading of each unstated choice, 0
        fitted parameters each), ``fitted`` (fitted parameter name -> value),
        ``fit_targets`` and ``pid_checks`` (lists of ``claim``, ``paper``, ``fitted_value`` /
        ``predicted``, ``met``, ``status``), ``predictions`` (list of ``claim``, ``paper``,
        ``predicted``, ``error``, ``error_unit``, ``tolerance``, ``met``, ``status`` --
        ``"predicted"`` (held out: the selection without its group picks the same model) or
        ``"selected_on"`` (a reading of the winner was chosen on it) --, ``band_low``,
        ``band_high``, ``source``), ``knobs`` (``fitted``: parameter -> the claims it was fitted
        on; ``selected``: reading -> the groups of claims that chose it, ``selected_count``
        those away from their Table 1 prior), ``tie`` (the rows meeting as many claims with as
        few fitted parameters, and the rule that orders them), ``units_as_q0`` (each units
        reading as the SI-equivalent q0 range),
        ``band`` (what the profile moved), ``hypotheses`` (the listed rows: ``name``, ``kind``,
        ``fitted_parameters``, ``claims_met``, ``claims_total``, ``broken``,
        ``error_over_tolerance``), ``hypotheses_every`` (the same for every model tried),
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
    status = claim_status(table)
    checks = held_out(table)
    preds = prediction_rows(win)
    for p in preds:
        p["status"] = status[p["claim"]]
        p["band_low"], p["band_high"] = band.low[p["claim"]], band.high[p["claim"]]
    selected = {}
    for h in checks:
        for r in h["decides"]:
            selected.setdefault(r, []).append(h["held_out"])
    keep = ("name", "kind", "fitted_parameters", "claims_met", "claims_total", "broken", "error_over_tolerance")
    return dict(
        model=win.model.name,
        readings=dict(win.model.readings),
        fitted_parameters=win.model.fitted_parameters,
        fitted=fitted,
        fitted_over_table1=win.model.coulomb_scale,
        fit_targets=[dict(claim=c.key, paper=c.paper, fitted_value=win.values[c.key], status="fitted",
                          source=c.source) for c in FIT_CLAIMS],
        pid_checks=[dict(claim=c.key, paper=c.paper, predicted=win.values[c.key], met=win.met(c.key),
                         status="check", source=c.source) for c in PID_CHECKS],
        predictions=preds,
        knobs=dict(fitted={k: [c.key for c in FIT_CLAIMS] for k in fitted},
                   selected={r: dict(on=g, table1_prior=TABLE1_READINGS[r.split("=")[0]] == r.split("=")[1])
                             for r, g in selected.items()},
                   selected_count=sum(TABLE1_READINGS[r.split("=")[0]] != r.split("=")[1] for r in selected)),
        tie=dict(rows=tie(table),
                 rule="most claims met, then fewest fitted parameters, then fewest readings changed from the "
                      "Table 1 model, then the smallest summed |error| / tolerance (0.25 for one-sided claims)"),
        units_as_q0=units_as_q0(),
        band=dict(points=[dict(moved=label, coulomb_scale_x_table1=p.model.coulomb_scale,
                               table2_m1_0=p.values["table2_m1_0"], claims_met=p.claims_met,
                               claims_total=p.claims_total, broken=[k for k in p.tested if not p.met(k)])
                          for label, p in zip(band.labels, band.points)],
                  coulomb_scale_x_table1=list(band.coulomb_scale),
                  moved="stiction F_s/F_c 1-2; noise 0.5-2 ADC levels x Table 2 reference 1 or 2 rad/s x "
                        "Table 2 signal true or measured error; friction refitted to Table 2's PID row at "
                        "every point"),
        hypotheses=[{k: r[k] for k in keep} for r in table.summary()],
        hypotheses_every=[{k: r[k] for k in keep} for r in table.summary(every=True)],
        incompatibilities=dict(exclusive=table.exclusive, antagonisms=table.antagonisms,
                               with_pid_evidence=table.pid_incompatible, never_met=table.never_met,
                               never_together=[list(p) for p in table.never_together]),
        hypotheses_tried=table.tried,
        held_out=checks,
        calibrated_readings_are_winner=Model(CALIBRATED_READINGS).readings == win.model.readings,
        defaults_changed=False,
    )


def _fmt(value: float, unit: str) -> str:
    return f"{value:+.1f} dB" if unit == "dB" else f"{100 * value:+.0f} %"


def _wrapped(first: str, items, indent: int) -> list[str]:
    """``first`` followed by the comma-separated ``items``, wrapped to :data:`WIDTH`."""
    text = first + (", ".join(items) or "-")
    return textwrap.wrap(text, WIDTH, subsequent_indent=" " * indent, break_on_hyphens=False,
                         break_long_words=False)


def report_lines(report: dict) -> list[str]:
    """The report of :func:`calibrate` as text, no line over :data:`WIDTH` characters: fit, the
    labelled predictions with band, knob count, tie, profile, hypothesis table, selection check."""
    n = report["fitted_parameters"]
    knobs = report["knobs"]
    lines = [f"winner: {report['model']}",
             f"  {n} parameter{'s' * (n != 1)} fitted on PID evidence, {knobs['selected_count']} readings "
             "selected on NPID claims"]
    for k, v in report["fitted"].items():
        lines.append(f"  fitted {k} = {v:.4g} ({report['fitted_over_table1']:.3g} x Table 1's 0.015 N m)")
    for t in report["fit_targets"]:
        lines.append(f"  fit target {t['claim']}: paper {t['paper']:.4g}, fitted model {t['fitted_value']:.4g}")
    for t in report["pid_checks"]:
        lines.append(f"  PID check {t['claim']}: below {t['paper']:.4g}, model {t['predicted']:.4g} "
                     f"({'met' if t['met'] else 'broken'})")
    for r, v in knobs["selected"].items():
        prior = " (its Table 1 prior)" if v["table1_prior"] else ""
        lines.append(f"  selected {r}{prior} on: {', '.join(v['on'])}")
    lines += ["", "NPID claims: selected on (a reading of the winner was chosen by it) or predicted (held out:",
              "the selection without it picks the same model):",
              f"  {'claim':27s} {'paper':>7s} {'model':>8s} {'error':>8s}  {'band (profile)':>17s}  "
              f"{'verdict':7s} status"]
    for p in report["predictions"]:
        err = _fmt(p["error"], p["error_unit"])
        band = f"{p['band_low']:.4g}-{p['band_high']:.4g}"
        lines.append(f"  {p['claim']:27s} {p['paper']:7.4g} {p['predicted']:8.4g} {err:>8s}  {band:>17s}  "
                     f"{'met' if p['met'] else 'broken':7s} {STATUS_LABELS[p['status']]}")
    tied = report["tie"]["rows"]
    lines += ["", f"tie: {len(tied)} rows meet {tied[0]['claims_met']}/{tied[0]['claims_total']} with "
              f"{n} fitted; rule: {report['tie']['rule']}"]
    lines = lines[:-1] + textwrap.wrap(lines[-1], WIDTH, subsequent_indent="  ")
    groups = list(tied[0]["by_group"])
    lines += ["  (chg: readings changed from the Table 1 model; sum: summed |error| / tolerance, then its parts)",
              f"  {'hypothesis (friction fitted)':51s} {'chg':>3s} {'sum':>6s} " + " ".join(f"{GROUP_LABELS[g]:>6s}" for g in groups)]
    for t in tied:
        name = t["name"].replace("friction=fitted+", "").replace("+table2_signal=", "+T2 of ")
        lines.append(f"  {name:51s} {t['readings_changed']:3d} {t['error_over_tolerance']:6.2f} "
                     + " ".join(f"{t['by_group'][g]:6.2f}" for g in groups))
    lines += ["", "the profile (what the PID evidence leaves free; friction refitted at each point):"]
    for p in report["band"]["points"]:
        moved = p["moved"].replace("table2_reference=", "T2 at ").replace("table2_signal=", "of ")
        lines += _wrapped(f"  {moved:42s} x{p['coulomb_scale_x_table1']:.2f} {p['claims_met']}/"
                          f"{p['claims_total']}  broken: ", p["broken"], 6)
    lines += [""] + textwrap.wrap(
        f"hypothesis table ({len(report['hypotheses'])} of the {report['hypotheses_tried']} tried: the Table 1 "
        "model, each reading alone and with the friction fitted, the best combinations; every one: "
        "report['hypotheses_every']):", WIDTH, subsequent_indent="  ")
    lines.append(f"  {'hypothesis':76s} {'fitted':>6s} {'met':>6s}")
    for h in report["hypotheses"]:
        lines.append(f"  {h['name']:76s} {h['fitted_parameters']:6d} {h['claims_met']:3d}/{h['claims_total']:<2d}")
        lines += _wrapped("      broken: ", h["broken"], 14)
    lines += [""] + textwrap.wrap(f"selection check ({report['hypotheses_tried']} hypotheses tried; each group "
                                  "of claims left out in turn, the best row on the others):", WIDTH,
                                  subsequent_indent="  ")
    for h in report["held_out"]:
        same = "the winner" if h["same_as_winner"] else "not the winner"
        lines += _wrapped(f"  {h['held_out']:8s} held out: selected {h['selected']} ({same}), meets {h['met']} "
                          f"of {h['total']}; it decided: ", h["decides"], 6)
    inc = report["incompatibilities"]
    lines += [""]
    lines += _wrapped("readings that break a PID-only statement in every row: ",
                      [f"{r} ({c})" for r, c in inc["with_pid_evidence"]], 2)
    lines += _wrapped("never met by any hypothesis: ", inc["never_met"], 2)
    lines += _wrapped("never met together: ", [" & ".join(p) for p in inc["never_together"]], 2)
    lines += _wrapped("readings breaking together what each meets alone: ",
                      [" & ".join(a["readings"]) + f" ({', '.join(a['claims'])})" for a in inc["antagonisms"]], 2)
    return lines
