"""Plot helpers of the controller comparison (notebook 15): the sweep per law, the error-chatter
trade-off, step responses, the linear loops' response to a load disturbance, and the chatter
remedies against the paper's 75 %.

Each helper takes ``ax=None`` (new axes when None), returns the list of artists it drew for
the data, never calls ``plt.show()`` and applies the suite's style inside ``style_context``.
Colours: :data:`~npid_lib.plots.style.CONTROLLER_COLORS` per controller.
"""
from __future__ import annotations

import numpy as np

from ..experiments.chatter import ChatterStudy
from ..experiments.controllers import ControllerComparison
from ..theory.linear_high_gain import DISTURBANCE_V, disturbance_response
from .style import CONTROLLER_COLORS, GUIDE_COLOR, NPID_COLOR, PAPER_COLOR, REFERENCE_COLOR, new_axes, style_context

#: The sweep metrics :func:`sweep` can draw, with their axis labels.
SWEEP_LABELS = {"rms_error_rad": "RMS error [rad]", "rms_command_V": "RMS command [V]",
                "max_command_V": "peak command [V]", "sweep_residual_rad": "residual [rad]"}


def sweep(comparison: ControllerComparison, metric: str = "rms_error_rad", ax=None, names=None) -> list:
    """One line per controller of a Figure 5-7 metric over frequency (log scale for errors)."""
    if metric not in SWEEP_LABELS:
        raise ValueError(f"metric: expected one of {tuple(SWEEP_LABELS)}, got {metric!r}")
    with style_context():
        ax = new_axes(ax)
        lines = []
        for r in comparison.results:
            if names is not None and r.name not in names:
                continue
            lines += ax.plot(r.frequency_rad_s, getattr(r, metric), marker="o", ms=3, lw=1.2,
                             color=CONTROLLER_COLORS[r.name], label=r.name)
        if metric.endswith("_rad"):
            ax.set_yscale("log")
        ax.set_xlabel("reference frequency [rad/s]")
        ax.set_ylabel(SWEEP_LABELS[metric])
        ax.legend(ncol=2)
    return lines


def tradeoff(comparison: ControllerComparison, ax=None) -> list:
    """Each controller at the Figure 4 setting: RMS error against chatter (lower left is better)."""
    with style_context():
        ax = new_axes(ax)
        arts = []
        for r in comparison.results:
            arts.append(ax.scatter(r.chatter_V, 1e3 * r.figure4_rms_error_rad, s=40,
                                   color=CONTROLLER_COLORS[r.name], label=r.name, zorder=3))
        ax.set_xlabel("chatter index [V] (RMS change of u per 1 ms sample)")
        ax.set_ylabel("RMS tracking error [mrad]")
        ax.set_title("Figure 4 setting (1 rad/s, 0.2 rad, sensor noise)")
        ax.legend(ncol=2, fontsize=7.5)
    return arts


def steps(runs: dict, ax=None) -> list:
    """Step responses y(t) of several controllers (``runs``: name -> SimResult), with the reference."""
    with style_context():
        ax = new_axes(ax)
        lines = []
        first = next(iter(runs.values()))
        lines += ax.plot(first.t, first.y_d, color=REFERENCE_COLOR, ls="--", lw=1.0, label="reference")
        for name, r in runs.items():
            lines += ax.plot(r.t, r.y, color=CONTROLLER_COLORS[name], lw=1.2, label=name)
        ax.set_xlabel("t [s]")
        ax.set_ylabel("y [rad]")
        ax.legend(ncol=2)
    return lines


def disturbance(analyses, ax=None, horizon_s: float = 4.0) -> list:
    """y(t) of each linear gain (``LinearGainAnalysis`` list) after a step of DISTURBANCE_V at the plant input [mrad]."""
    with style_context():
        ax = new_axes(ax)
        lines = []
        for a in analyses:
            name = "linear_pid" if a.m1 == 0.0 else f"linear_high_gain_m1_{a.m1:g}"
            t, y = disturbance_response(a.K, horizon_s=horizon_s)
            lines += ax.plot(t, 1e3 * y, color=CONTROLLER_COLORS[name], lw=1.2, label=name)
        ax.axhline(0.0, color=GUIDE_COLOR, lw=0.8)
        ax.set_xlabel("t [s]")
        ax.set_ylabel(f"y after a {DISTURBANCE_V:g} V input step [mrad]")
        ax.legend()
    return lines


def remedies(study: ChatterStudy, ax=None) -> list:
    """Chatter reduction of each remedy alone, all together and the best combination, beside the paper's 75 %."""
    rows = [r for r in study.table() if r.name not in ("figure4_baseline", "differenced_velocity")]
    with style_context():
        ax = new_axes(ax, figsize=(7.6, 4.8))
        y = np.arange(len(rows))
        arts = [ax.barh(y, [100 * r.chatter_reduction for r in rows], color=NPID_COLOR)]
        arts.append(ax.axvline(100 * study.paper_reduction, color=PAPER_COLOR, ls="--", lw=1.2,
                               label=f"paper (Kusik): {100 * study.paper_reduction:.0f} %"))
        arts.append(ax.axvline(0.0, color=GUIDE_COLOR, lw=0.8))
        ax.set_yticks(y, [r.name.replace("+", " + ") for r in rows], fontsize=7.5)
        ax.invert_yaxis()
        ax.set_xlabel("chatter reduction against the Figure 4 setting [%]")
        ax.legend(loc="center right")
    return arts
