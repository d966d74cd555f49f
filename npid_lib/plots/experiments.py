"""Plot helpers for the Section 6 experiments: Figures 4, 5, 6 and 7 of the paper, simulated, and Table 2.

Each helper takes ``fig=None`` or ``ax=None`` (a new pyplot figure when None; pass a
``matplotlib.figure.Figure`` to draw without pyplot, as ``npid_lib.reproduce`` does), returns
the list of artists it drew, never calls ``plt.show()`` and applies the suite's style
(:mod:`npid_lib.plots.style`) inside ``style_context``, so the global ``rcParams`` are left as
they were. The m1 values of a sweep are drawn in :data:`~npid_lib.plots.style.M1_COLORS`.
"""
from __future__ import annotations

import matplotlib as mpl
import numpy as np

from ..paper import published as paper
from ..experiments.choices import GROUPED_UP_TO_RAD_S, MIDDLE_BAND_RAD_S
from ..experiments.figure4 import Figure4Runs
from ..experiments.figures5_7 import Figure5Sweep
from ..servo.metrics import chatter_index
from .style import (BAND_COLOR, GUIDE_COLOR, NO_FRICTION_COLOR, NO_FRICTION_LINESTYLE, NPID_COLOR, PAPER_COLOR,
                    PID_COLOR, REFERENCE_COLOR, m1_color, new_axes, style_context)


def figure4(runs: Figure4Runs, fig=None, t_range=(3.0, 10.0), split_control: bool = True) -> dict:
    """Figure 4: motion, error, control and k1(t) for PID and NPID tracking a sinusoid.

    Parameters
    ----------
    runs : Figure4Runs
        From :func:`npid_lib.experiments.figure4_runs`.
    fig : matplotlib.figure.Figure, optional
        Figure to draw on (cleared of nothing; the axes are added). A new one when None.
    t_range : (float, float)
        Time window shown [s].
    split_control : bool
        Draw the PID and NPID commands in two panels with the same scale (five axes), so neither
        hides the other's chatter; False overlays them in one panel (four axes). The legend of each
        command gives its chatter index over the window shown (RMS change per sample [V],
        :func:`npid_lib.experiments.chatter_index`).

    Returns
    -------
    list of Artist
        Every line drawn, top panel first (the axes are ``fig.axes``, top to bottom).
    """
    with style_context():
        n = 5 if split_control else 4
        axes = new_axes(fig=fig, figsize=(8.0, 9.4 if split_control else 8.2), nrows=n, sharex=True)
        fig = axes[0].figure
        ax_y, ax_e, ax_k = axes[0], axes[1], axes[-1]
        ax_u = (axes[2], axes[3]) if split_control else (axes[2], axes[2])
        pid, npid = runs.pid, runs.npid
        sel = (pid.t >= t_range[0]) & (pid.t <= t_range[1])
        t = pid.t[sel]
        lines = []
        lines += ax_y.plot(t, pid.y_d[sel], color=REFERENCE_COLOR, lw=1.0, ls="--", label="reference $y_d$")
        lines += ax_y.plot(t, pid.y[sel], color=PID_COLOR, lw=1.1, label="PID ($m_1$ = 0)")
        lines += ax_y.plot(t, npid.y[sel], color=NPID_COLOR, lw=1.1, label=f"NPID ($m_1$ = {npid.controller.m1:g})")
        ax_y.set_ylabel("motion $y$ [rad]")
        ax_y.legend(loc="upper left", ncol=3)
        for r, c, name, ax in ((pid, PID_COLOR, "PID", ax_u[0]), (npid, NPID_COLOR, "NPID", ax_u[1])):
            lines += ax_e.plot(t, 1e3 * r.e[sel], color=c, lw=0.9, label=name)
            chatter = chatter_index(r.u[sel]) if t.size > 1 else float("nan")
            lines += ax.plot(t, r.u[sel], color=c, lw=0.7, label=f"{name}: chatter {chatter:.3f} V/sample")
        ax_e.set_ylabel("error $e$ [mrad]")
        lines.append(ax_e.axhline(0.0, color=GUIDE_COLOR, lw=0.6))
        ax_e.legend(loc="upper left", ncol=2)
        if split_control:
            lo = min(ax.get_ylim()[0] for ax in ax_u)
            hi = max(ax.get_ylim()[1] for ax in ax_u)
            for ax, name in zip(ax_u, ("PID", "NPID")):
                ax.set_ylim(lo, hi)
                ax.set_ylabel(f"{name} $u$ [V]")
                ax.legend(loc="upper right")
        else:
            ax_u[0].set_ylabel("control $u$ [V]")
            ax_u[0].legend(loc="upper right", ncol=2)
        lines += ax_k.plot(t, npid.k1[sel], color=NPID_COLOR, lw=0.8, label="NPID $k_1(t)$, Eqn (35)")
        lines.append(ax_k.axhline(npid.controller.m1, color=GUIDE_COLOR, lw=0.8, ls=":",
                                  label=f"$m_1$ = {npid.controller.m1:g}"))
        ax_k.set_ylim(-0.2, npid.controller.m1 * 1.4 + 0.1)
        ax_k.set_ylabel("$k_1$ [1]")
        ax_k.set_xlabel("time $t$ [s]")
        ax_k.legend(loc="upper right", ncol=2)
        noise = "with" if runs.settings.get("noise") else "without"
        ax_y.set_title(f"Paper Figure 4 (simulated): PID vs NPID tracking {runs.amplitude:g} sin({runs.freq:g} t) rad, "
                       f"{noise} sensor noise")
        fig.align_ylabels(axes)
        fig.tight_layout()
    return lines


def _per_m1(ax, sweep: Figure5Sweep, values, marker="o") -> list:
    lines = []
    for i, m in enumerate(sweep.m1):
        name = "PID ($m_1$ = 0)" if m == 0 else f"NPID $m_1$ = {m:g}"
        lines += ax.plot(sweep.frequency_rad_s, values[i], marker=marker, ms=3.5, lw=1.2, color=m1_color(i), label=name)
    ax.set_xlabel("reference frequency [rad/s]")
    ax.set_xlim(sweep.frequency_rad_s.min() - 0.3, sweep.frequency_rad_s.max() + 0.3)
    return lines


def figure5(sweep: Figure5Sweep, fig=None) -> dict:
    """Figure 5: RMS tracking error against frequency (log scale) and its reduction in dB.

    The lower panel draws each m1's reduction 20 log10(e_PID / e_NPID) beside the dashed
    "proportional to the increase in k_p" level 20 log10(1 + m1), and the paper's 15 dB.

    Returns
    -------
    list of Artist
        Every line and span drawn, upper panel first (the axes are ``fig.axes``).
    """
    with style_context():
        ax, axd = new_axes(fig=fig, figsize=(8.4, 6.6), nrows=2, sharex=True, gridspec_kw={"height_ratios": [3, 2]})
        fig = ax.figure
        lines = _per_m1(ax, sweep, 1e3 * sweep.rms_error_rad)
        ax.set_yscale("log")
        ax.yaxis.set_major_formatter(mpl.ticker.ScalarFormatter())
        ax.yaxis.set_minor_formatter(mpl.ticker.NullFormatter())
        ax.set_yticks([5, 10, 20, 50])
        ax.set_xlabel("")
        ax.set_ylabel("RMS tracking error [mrad]")
        amp = sweep.settings.get("amplitude", 0.2)
        ax.set_title(f"Paper Figure 5 (simulated): RMS tracking error, amplitude {amp:g} rad")
        for i in range(1, sweep.m1.size):
            lines += axd.plot(sweep.frequency_rad_s, sweep.reduction_db[i], marker="o", ms=3.5, lw=1.2, color=m1_color(i),
                              label=f"$m_1$ = {sweep.m1[i]:g}")
            lines.append(axd.axhline(sweep.proportional_db[i], color=m1_color(i), ls="--", lw=0.8))
        lines.append(axd.axhline(paper.FIGURE5_MAX_REDUCTION_DB.value, color=PAPER_COLOR, ls=":", lw=1.0,
                                 label="paper: up to 15 dB"))
        lines.append(axd.axvspan(*MIDDLE_BAND_RAD_S, color=BAND_COLOR, lw=0, label="middle band (our reading)"))
        axd.set_ylabel("error reduction [dB]")
        axd.set_xlabel("reference frequency [rad/s]")
        axd.set_ylim(0, 17)
        axd.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7.5,
                   title="dashed: proportional\n20 log10(1 + $m_1$)", title_fontsize=7.5)
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0))
        fig.tight_layout()
    return lines


def figure6(sweep: Figure5Sweep, ax=None, ratio_ax=None) -> list:
    """Figure 6: RMS command [V] against frequency for each m1; shades the grouped range (<= 10 rad/s).

    Parameters
    ----------
    sweep : Figure5Sweep
        From :func:`npid_lib.experiments.figure5_sweep`.
    ax : matplotlib.axes.Axes, optional
        Axes for the RMS commands; a new figure when None.
    ratio_ax : matplotlib.axes.Axes, optional
        When given, each NPID command divided by the PID's (m1 = 0) at the same frequency [1] is
        drawn there, where differences of a few per cent that overlap in ``ax`` can be read.

    Returns
    -------
    list of Artist
        Every line and span drawn (those of ``ratio_ax`` last).
    """
    with style_context():
        ax = new_axes(ax, (7.0, 4.2))
        lines = _per_m1(ax, sweep, sweep.rms_command_V)
        lines.append(ax.axvspan(sweep.frequency_rad_s.min(), GROUPED_UP_TO_RAD_S, color=BAND_COLOR, lw=0,
                                label=f"paper: tightly grouped up to {GROUPED_UP_TO_RAD_S:g} rad/s"))
        ax.set_ylabel("RMS command [V]")
        ax.set_title("Paper Figure 6 (simulated): RMS command")
        ax.legend(loc="upper left")
        if ratio_ax is not None:
            pid = sweep.rms_command_V[0]
            for i in range(1, sweep.m1.size):
                lines += ratio_ax.plot(sweep.frequency_rad_s, sweep.rms_command_V[i] / pid, marker="o", ms=3.5,
                                       lw=1.2, color=m1_color(i), label=f"$m_1$ = {sweep.m1[i]:g}")
            lines.append(ratio_ax.axhline(1.0, color=m1_color(0), lw=1.0, label="PID"))
            lines.append(ratio_ax.axvspan(sweep.frequency_rad_s.min(), GROUPED_UP_TO_RAD_S, color=BAND_COLOR, lw=0))
            ratio_ax.set_ylabel("RMS command / PID's [1]")
            ratio_ax.set_xlabel("reference frequency [rad/s]")
            ratio_ax.legend(loc="upper left", ncol=4)
            ax.set_xlabel("")
    return lines


def figure7(sweep: Figure5Sweep, ax=None) -> list:
    """Figure 7: peak command [V] against frequency for each m1, with the 10 V saturation.

    Returns the list of lines drawn.
    """
    with style_context():
        ax = new_axes(ax, (7.0, 4.2))
        lines = _per_m1(ax, sweep, sweep.max_command_V)
        lines.append(ax.axhline(paper.U_SATURATION_V.value, color=PAPER_COLOR, ls="--", lw=1.0,
                                label=f"hardware saturation {paper.U_SATURATION_V.value:g} V"))
        ax.set_ylim(0, paper.U_SATURATION_V.value * 1.08)
        ax.set_ylabel("maximum command [V]")
        ax.set_title("Paper Figure 7 (simulated): maximum command")
        ax.legend(loc="upper left")
    return lines


def residual_map(rmap, ax=None) -> list:
    """Table 2's residual against the swept reference setting, friction on (solid) and off (dotted).

    Returns the list of lines drawn.
    """
    with style_context():
        ax = new_axes(ax, (7.0, 3.8))
        lines = []
        for i, m in enumerate(rmap.m1):
            lines += ax.plot(rmap.values, 1e3 * rmap.residual_rad[i], marker="o", ms=3.5, color=m1_color(i),
                             label=f"$m_1$ = {m:g}, friction")
            lines += ax.plot(rmap.values, 1e3 * rmap.residual_no_friction_rad[i], ls=NO_FRICTION_LINESTYLE,
                             color=m1_color(i),
                             label=f"$m_1$ = {m:g}, no friction")
        ax.set_xlabel(f"reference {rmap.parameter} [{rmap.unit}]")
        ax.set_ylabel("motion-error residual [mrad]")
        ax.set_title(f"Table 2 residual against the reference {rmap.parameter}")
        ax.legend(ncol=2, fontsize=7.5)
    return lines


def table2_bars(result, ax=None) -> list:
    """Table 2 as bars: the paper's residuals beside ours with and without friction [mrad].

    Returns the list of the three ``BarContainer`` drawn (paper, friction, no friction).
    """
    with style_context():
        ax = new_axes(ax, (7.0, 3.8))
        x = np.arange(result.m1.size)
        w = 0.27
        bars = [ax.bar(x - w, 1e3 * result.paper_residual_rad, w, color=PAPER_COLOR, label="paper (measured)"),
                ax.bar(x, 1e3 * result.residual_rad, w, color=NPID_COLOR, label="simulated, friction"),
                ax.bar(x + w, 1e3 * result.residual_no_friction_rad, w, color=NO_FRICTION_COLOR,
                       label="simulated, no friction")]
        ax.set_xticks(x, [f"{m:g}" for m in result.m1])
        ax.set_xlabel("maximum high-gain coefficient $m_1$")
        ax.set_ylabel("motion-error residual [mrad]")
        ax.set_title(f"Paper Table 2 (simulated at {result.amplitude:g} sin({result.freq:g} t) rad)")
        ax.legend()
    return bars
