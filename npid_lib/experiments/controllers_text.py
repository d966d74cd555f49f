"""The printed tables of the controller comparison, the chatter remedies and the linear high-gain
analysis, as lists of lines (``python -m npid_lib compare`` and notebook 15 print the same).

This module is numbers only; it draws nothing.
"""
from __future__ import annotations

import numpy as np

from .chatter import MAX_ERROR_PRICE, ChatterStudy
from .controllers import ControllerComparison

#: The sweep frequencies whose RMS error the comparison table shows [rad/s].
TABLE_FREQUENCIES_RAD_S = (1.0, 5.0, 15.0)


def comparison_lines(comparison: ControllerComparison) -> list[str]:
    """Per controller: RMS error at 1, 5, 15 rad/s, peak sweep command, chatter, step, Table 2 residual."""
    lines = ["controllers (Figure 5 sweep 0.2 rad; step 0.2 rad; chatter at the Figure 4 setting)",
             f"{'controller':<24s} {'rms error [mrad]':^26s} {'peak u':>6s} {'chatter':>8s} {'step':>6s} "
             f"{'step u':>6s} {'Table 2':>8s}",
             f"{'':<24s}" + "".join(f" {f'{w:g} rad/s':>8s}" for w in TABLE_FREQUENCIES_RAD_S)
             + f" {'[V]':>6s} {'[V]':>8s} {'ovsh':>6s} {'[V]':>6s} {'[mrad]':>8s}"]
    for r in comparison.results:
        e = dict(zip(r.frequency_rad_s.tolist(), r.rms_error_rad.tolist()))
        cells = "".join(f" {1e3 * e[w]:8.3f}" if w in e else f" {'-':>8s}" for w in TABLE_FREQUENCIES_RAD_S)
        lines.append(f"{r.name:<24s}{cells} {r.max_command_V.max():6.2f} {r.chatter_V:8.4f} "
                     f"{100 * r.step_overshoot:5.1f}% {r.step_max_command_V:6.2f} {1e3 * r.residual_rad:8.3f}")
    return lines


def remedy_lines(study: ChatterStudy) -> list[str]:
    """Chatter, reduction against the Figure 4 setting, RMS error and its price, per remedy."""
    lines = ["chatter remedies (Figure 4 setting: Eqn 35, m1 = 5, 1 rad/s, 0.2 rad, noise 1 LSB, 12 bit, 1 ms)",
             "chatter: RMS change of u per 1 ms (4 kHz runs averaged over each 1 ms first); per sample: "
             "the same per sample of the run",
             f"{'remedy':<62s} {'chatter [V]':>11s} {'per sample':>10s} {'reduction':>9s} {'rms error':>10s} "
             f"{'price':>7s}"]
    for r in study.table():
        lines.append(f"{r.name:<62s} {r.chatter_V:11.4f} {r.chatter_per_sample_V:10.4f} "
                     f"{100 * r.chatter_reduction:8.1f}% {1e3 * r.rms_error_rad:6.3f} mrad {100 * r.error_price:+6.1f}%")
    lines.append(f"paper (Kusik): {100 * study.paper_reduction:.0f} % reduction; best combination here: "
                 f"{100 * study.best.chatter_reduction:.1f} % (tracking error price at most "
                 f"{100 * MAX_ERROR_PRICE:.0f} %)")
    return lines


def _poles(p) -> str:
    p = np.asarray(p)
    return ", ".join(f"{z.real:.1f}±{z.imag:.1f}j" if abs(z.imag) > 1e-9 else f"{z.real:.1f}"
                     for z in p if z.imag >= 0)


def linear_lines(analyses) -> list[str]:
    """The linear high-gain analysis (a list of :class:`~npid_lib.theory.linear_high_gain.LinearGainAnalysis`)."""
    lines = ["linear high gain kp = 33.33 (1 + m1): loop broken at the plant input; PM, min|1+L| and the upper",
             "gain margin GM of the loop sampled at 1 ms (d=1: with one sample of delay); noise u: RMS command",
             "from one 12-bit ADC level of white noise on both sensors; overshoot of the linear sampled step",
             f"{'m1':>3s} {'kp':>7s} {'closed-loop poles (continuous) [1/s]':<38s} {'PM':>6s} {'PM d=1':>6s} "
             f"{'min|1+L|':>8s} {'GM d=1':>7s} {'ovsh':>6s} {'noise u':>8s}"]
    for a in analyses:
        ms, md = a.margins_sampled, a.margins_sampled_delay1
        lines.append(f"{a.m1:3g} {a.K[1]:7.2f} {_poles(a.poles_continuous):<38s} {ms['phase_margin_deg']:5.1f}° "
                     f"{md['phase_margin_deg']:5.1f}° {ms['stability_margin']:8.3f} "
                     f"{md['upper_gain_margin_db']:5.1f}dB {100 * a.step_overshoot_sampled:5.1f}% "
                     f"{a.noise_rms_command_V:6.3f} V")
    return lines


def _zeros(z) -> str:
    z = np.asarray(z)
    if np.all(np.abs(z.imag) < 1e-9):
        return ", ".join(f"{v.real:.3f}" for v in z)
    return ", ".join(f"{v.real:.2f}±{abs(v.imag):.2f}j" for v in z if v.imag > 0)


def _damping(zeta: float) -> str:
    return f"{zeta:6.3f}" if np.isfinite(zeta) else f"{'-':>6s}"


def zero_lines(analyses) -> list[str]:
    """Zeros, the slow pole and a 1 V load disturbance per linear gain (continuous loop)."""
    a0 = analyses[0]
    times = "".join(f" {f'y({t:g} s)':>8s}" for t in a0.disturbance_times_s)
    lines = ["zeros and the slow pole (continuous loop): PID zeros kd s^2 + kp s + ki = 0; reference zero",
             "-ki/kp (y/r of the step, derivative on the measurement); residue: the slow mode's amplitude in",
             "the unit step; zeta: damping of the complex pair (-: every pole real); y(t): after a 1 V step",
             "at the plant input [mrad]",
             f"{'m1':>3s} {'PID zeros [1/s]':<18s} {'ref zero':>8s} {'slow pole':>9s} {'residue':>8s} "
             f"{'zeta':>6s}{times} {'peak y':>7s} {'at':>6s}"]
    for a in analyses:
        ys = "".join(f" {1e3 * y:8.2f}" for y in a.disturbance_y_rad)
        lines.append(f"{a.m1:3g} {_zeros(a.controller_zeros):<18s} {a.reference_zero:8.3f} {a.slow_pole:9.3f} "
                     f"{a.slow_mode_step_residue:8.4f} {_damping(a.pair_damping)}{ys} "
                     f"{1e3 * a.disturbance_peak_rad:7.2f} {a.disturbance_peak_time_s:5.3f}s")
    return lines


def matched_lines(matched) -> list[str]:
    """Linear high gain at Eqn (35)'s Figure 4 error beside Eqn (35) (a ``MatchedError``)."""
    lines = [f"matched error: linear high gain with m1 = {matched.m1:.3f} (kp = "
             f"{matched.linear.controller.K0[1]:.2f} V/rad) has Eqn (35)'s Figure 4 RMS error "
             f"{1e3 * matched.target_rms_error_rad:.3f} mrad ({matched.evaluations} runs of the root find)",
             f"{'controller':<24s} {'Fig 4 err':>9s} {'chatter':>8s} {'peak u':>6s} {'Table 2':>8s} {'step':>6s} "
             + "".join(f" {f'{w:g} rad/s':>8s}" for w in TABLE_FREQUENCIES_RAD_S),
             f"{'':<24s} {'[mrad]':>9s} {'[V]':>8s} {'[V]':>6s} {'[mrad]':>8s} {'ovsh':>6s} "
             + "".join(f" {'[mrad]':>8s}" for _ in TABLE_FREQUENCIES_RAD_S)]
    for r in (matched.linear, matched.npid):
        e = dict(zip(r.frequency_rad_s.tolist(), r.rms_error_rad.tolist()))
        cells = "".join(f" {1e3 * e[w]:8.3f}" if w in e else f" {'-':>8s}" for w in TABLE_FREQUENCIES_RAD_S)
        lines.append(f"{r.name:<24s} {1e3 * r.figure4_rms_error_rad:9.3f} {r.chatter_V:8.4f} "
                     f"{r.max_command_V.max():6.2f} {1e3 * r.residual_rad:8.3f} {100 * r.step_overshoot:5.1f}%{cells}")
    lines.append(f"chatter ratio at matched error: {matched.linear.chatter_V / matched.npid.chatter_V:.2f}")
    return lines
