"""The calibration drawn (notebook 14): the PID-only fit, and every NPID claim's error against its tolerance,
labelled "selected on" or "predicted" (held out).

Numbers come from :mod:`npid_lib.experiments.calibration` and
:mod:`npid_lib.experiments.calibration_report`; colours from :mod:`npid_lib.plots.style`.
"""
from __future__ import annotations

import numpy as np

from .style import BAND_COLOR, GUIDE_COLOR, NPID_COLOR, PAPER_COLOR, PID_COLOR, new_axes, style_context


def fit_curve(scales, residuals_rad, target_rad: float, root: float, ax=None) -> list:
    """The PID residual against the friction scale, the printed target and the root found [mrad].

    Returns the list of artists drawn (curve, target line, root marker).
    """
    with style_context():
        ax = new_axes(ax, (6.4, 3.6))
        drawn = ax.plot(scales, 1e3 * np.asarray(residuals_rad), "o-", color=PID_COLOR, ms=3,
                        label="simulated PID residual (m1 = 0)")
        drawn.append(ax.axhline(1e3 * target_rad, color=PAPER_COLOR, ls="--", lw=1, label="Table 2, m1 = 0 (paper)"))
        drawn += ax.plot([root], [1e3 * target_rad], "D", color=NPID_COLOR, label=f"root: {root:.3g} x Table 1")
        ax.set_xlabel("Coulomb friction [x Table 1's 0.015 N m]")
        ax.set_ylabel("Table 2 residual [mrad]")
        ax.set_title("The one fit: friction pinned by the PID row of Table 2")
        ax.legend()
    return drawn


def prediction_errors(rows_by_model: dict, ax=None) -> list:
    """Each NPID claim's error over its tolerance, one bar per model; the band as error bars.

    ``rows_by_model`` maps a label to the prediction rows of
    :func:`~npid_lib.experiments.calibration.prediction_rows` (optionally with ``band_low`` /
    ``band_high``). One-sided claims (tolerance 0) are scaled by 0.25 and met below 0; for the
    others the shaded strip |error| <= tolerance is where a claim is met. When the first model's
    rows carry a ``status`` (:func:`~npid_lib.experiments.calibration_report.calibrate`), each
    claim's label says whether the winner was selected on it or predicts it (held out).

    Returns the list of bar containers drawn, one per model.
    """
    colors = (PID_COLOR, NPID_COLOR)
    with style_context():
        ax = new_axes(ax, (7.6, 4.4))
        labels = [r["claim"] for r in next(iter(rows_by_model.values()))]
        y = np.arange(len(labels))
        h = 0.8 / len(rows_by_model)
        ax.axvspan(-1.0, 1.0, color=BAND_COLOR, zorder=0)
        ax.axvline(0.0, color=GUIDE_COLOR, lw=0.8)
        drawn = []
        for i, (name, rows) in enumerate(rows_by_model.items()):
            tol = np.array([r["tolerance"] or 0.25 for r in rows])
            err = np.array([r["error"] for r in rows]) / tol
            xerr = None
            if all("band_low" in r for r in rows):
                lo = np.array([_err(r, r["band_low"]) for r in rows]) / tol
                hi = np.array([_err(r, r["band_high"]) for r in rows]) / tol
                xerr = np.vstack([np.clip(err - np.minimum(lo, hi), 0, None),
                                  np.clip(np.maximum(lo, hi) - err, 0, None)])
            drawn.append(ax.barh(y + (i - (len(rows_by_model) - 1) / 2) * h, err, h, xerr=xerr,
                                 color=colors[i % len(colors)], label=name, capsize=2))
        rows0 = next((r for r in rows_by_model.values() if all("status" in x for x in r)),
                     next(iter(rows_by_model.values())))
        status = {"selected_on": " [selected on]", "predicted": " [predicted]"}
        ticks = [lab + (" (met if < 0)" if r["tolerance"] == 0 else "") + status.get(r.get("status"), "")
                 for lab, r in zip(labels, rows0)]
        ax.set_yticks(y, ticks)
        ax.invert_yaxis()
        ax.set_xlabel("error / tolerance (shaded: claim met)")
        ax.set_title("NPID claims: error / tolerance (selected on, or predicted: held out)")
        ax.legend(loc="lower left")
    return drawn


def _err(row: dict, value: float) -> float:
    return value - row["paper"] if row["error_unit"] == "dB" else (value - row["paper"]) / row["paper"]
