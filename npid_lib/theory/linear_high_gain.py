"""Linear high gain on the SRV-02B: the PID K0 with kp raised to 33.33 (1 + m1), analysed as a linear loop.

"Why not just raise kp?" The linear PID with K = [kd, kp (1 + m1), ki] is the NPID of
Section 6 with its high gain always on. This module computes, for each m1, with the
identified plant of Eqns (32)-(33) (no friction, no quantization: the linear part of the
servo), in continuous time and sampled at Ts (zero-order hold plant, the controller of the
simulator: u_k = kd edot_k + kp e_k + ki z_k, z_{k+1} = z_k + Ts e_k, no delay unless asked):

* the closed-loop poles (continuous s; sampled z and log(z) / Ts);
* stability margins (upper and lower gain margin, phase margin, min |1 + L|), with the loop
  **broken at the plant input** (the amplifier voltage u):
  L(s) = (kd s + kp + ki / s) G(s), G(s) = b / (s (s + a0)), which for this state-feedback
  PID equals K (sI - A)^-1 B; sampled, L(z) from u_k to the controller's output, optionally
  with d samples of computation delay z^-d (:func:`loop_transfer_function`). Gain margin
  [1 and dB], phase margin [deg], their crossover frequencies [rad/s], and the stability
  margin min |1 + L| (the inverse of the peak sensitivity);
* the overshoot of the step response y/r (continuous and sampled) and its peak command per
  unit step (linear, before saturation);
* the tracking error |S(jw)| = |1 / (1 + L(jw))| and the command |C S(jw)| per unit
  reference over the Figure 5 frequencies (the controller runs on the full desired state,
  so e = S r exactly for a linear loop);
* the zeros: those of the controller on the error, kd s^2 + kp s + ki = 0, and the zero of
  the reference path y/r the suite's step sees, -ki/kp (the step's desired velocity is zero, so
  the derivative acts on the measurement: y/r = b (kp s + ki) / (s^3 + (a0 + b kd) s^2 + b kp s
  + b ki)); the slow real pole, its mode's amplitude in the unit step response and the damping
  ratio of the complex pair (what sets the overshoot);
* the response y(t) to a step :data:`DISTURBANCE_V` at the plant input (a load disturbance,
  y/d = b s / (s^3 + ...): no zero near the slow pole, which it therefore excites) at
  :data:`DISTURBANCE_TIMES_S`, and its peak;
* the noise-to-command gains: the RMS command per unit RMS white sample noise on the
  potentiometer (rad -> V) and on the tachometer (rad/s -> V) of the sampled loop, its H2
  norm sqrt(sum_k h_k^2) (from the discrete Lyapunov equation), and the RMS command the
  given sensor noise produces (the two sources independent).

Friction, quantization, saturation and chatter are not linear: the simulated runs of
:mod:`npid_lib.experiments.controllers` give those.

This module is numerical only; it draws nothing.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from .. import _checks
from ..paper.srv02b import A0, B_PRINTED, K0_PRINTED

#: The m1 of the linear high-gain comparison (Figure 5's NPID values).
HIGH_GAIN_M1 = (1.0, 2.0, 5.0)
#: The load disturbance of the analysis: a step at the plant input [V], and when y is read [s].
DISTURBANCE_V = 1.0
DISTURBANCE_TIMES_S = (1.0, 2.0, 4.0)
#: Length and resolution of the continuous disturbance response [s].
DISTURBANCE_HORIZON_S = 8.0
DISTURBANCE_DT_S = 1e-4


def high_gain_K0(m1: float, K0=K0_PRINTED) -> np.ndarray:
    """The linear PID [kd, kp (1 + m1), ki] [V s/rad, V/rad, V/(rad s)]: K0 with only kp raised."""
    m1 = _checks.nonnegative("m1", m1)
    K = np.array(_checks.row("K0", K0, 3).ravel(), dtype=float)
    K[1] *= 1.0 + m1
    return K


def _plant(a0, b) -> tuple[float, float]:
    """The plant's pole a0 [1/s] and input gain b [rad/(V s^2)] of Eqn (33), each checked > 0."""
    return _checks.positive("a0", a0), _checks.positive("b", b)


def _closed_loop(K, ts: float | None, a0: float, b: float):
    """Closed loop with inputs [rdot, r, n_pot, n_tach] and outputs [y, u, e]; states [v, y, z].

    Continuous when ``ts`` is None, else sampled (ZOH plant, rectangle integrator).
    """
    import control

    a0, b = _plant(a0, b)
    kd, kp, ki = K
    # u = kd (rdot - v - nv) + kp (r - y - np) + ki z,  z' = r - y - np
    Ku = np.array([[-kd, -kp, ki]])
    Du = np.array([[kd, kp, -kp, -kd]])
    if ts is None:
        Ap = np.array([[-a0, 0.0], [1.0, 0.0]])
        Bp = np.array([[b], [0.0]])
    else:
        pd = control.c2d(control.ss(np.array([[-a0, 0.0], [1.0, 0.0]]), [[b], [0.0]], [[0.0, 1.0]], 0.0), ts)
        Ap, Bp = np.asarray(pd.A), np.asarray(pd.B)
    # z dynamics: z' = -y + r - np (continuous) or z+ = z + ts (r - y - np)
    if ts is None:
        Az = np.array([[0.0, -1.0, 0.0]])
        Bz = np.array([[0.0, 1.0, -1.0, 0.0]])
    else:
        Az = np.array([[0.0, -ts, 1.0]])
        Bz = np.array([[0.0, ts, -ts, 0.0]])
    A = np.vstack([np.hstack([Ap, np.zeros((2, 1))]) + Bp @ Ku, Az])
    B = np.vstack([Bp @ Du, Bz])
    C = np.vstack([[0.0, 1.0, 0.0], Ku, [0.0, -1.0, 0.0]])
    D = np.vstack([[0.0, 0.0, 0.0, 0.0], Du, [0.0, 1.0, 0.0, 0.0]])
    return control.ss(A, B, C, D, dt=0 if ts is None else ts)


def loop_transfer_function(K, ts: float | None = None, delay_samples: int = 0, a0: float = A0,
                           b: float = B_PRINTED):
    """L broken at the plant input u: from the applied voltage to the controller's (negated) command.

    Parameters
    ----------
    K : (3,) array_like
        PID gains [kd, kp, ki].
    ts : float, optional
        Sample period [s]; None for continuous time.
    delay_samples : int
        Computation delay d of the sampled loop (L z^-d); only with ``ts``.
    a0, b : float
        Plant of Eqn (33) [1/s], [rad/(V s^2)].

    Returns
    -------
    control.TransferFunction
        L(s) = (kd s + kp + ki / s) b / (s (s + a0)), or its sampled counterpart L(z).
    """
    import control

    K = _checks.row("K", K, 3).ravel()
    d = _checks.integer("delay_samples", delay_samples, 0)
    a0, b = _plant(a0, b)
    if d and ts is None:
        raise ValueError("delay_samples: a delay in samples needs a sample period ts")
    kd, kp, ki = K
    if ts is None:
        s = control.tf("s")
        return control.minreal((kd * s + kp + ki / s) * control.tf([b], [1.0, a0, 0.0]), verbose=False)
    ts = _checks.positive("ts", ts)
    pd = control.c2d(control.ss(np.array([[-a0, 0.0], [1.0, 0.0]]), [[b], [0.0]], [[0.0, 1.0]], 0.0), ts)
    Ap, Bp = np.asarray(pd.A), np.asarray(pd.B)
    # states [v, y, z]: z+ = z - ts y (r = 0); output w = kd v + kp y - ki z (u = -w closes the loop)
    A = np.vstack([np.hstack([Ap, np.zeros((2, 1))]), [[0.0, -ts, 1.0]]])
    B = np.vstack([Bp, [[0.0]]])
    L = control.tf(control.ss(A, B, [[kd, kp, -ki]], 0.0, dt=ts))
    if d:
        L = L * control.tf([1.0], [1.0] + [0.0] * d, ts)
    return L


def _margins(L) -> dict:
    """Margins of a loop broken at the plant input (see :class:`LinearGainAnalysis`)."""
    import control

    gms, pms, _, wpcs, wgcs, _ = (np.atleast_1d(np.asarray(v, dtype=float))
                                  for v in control.stability_margins(L, returnall=True))
    dt = L.dt if L.isdtime(strict=True) else None
    if dt:  # a phase crossing at the Nyquist frequency itself (z = -1) is not listed
        l_nyq = complex(L(-1.0))
        if l_nyq.real < 0 and abs(l_nyq.imag) < 1e-9 * abs(l_nyq):
            gms, wpcs = np.append(gms, 1.0 / abs(l_nyq)), np.append(wpcs, np.pi / dt)
        w = np.logspace(-2, np.log10(np.pi / dt), 4000)
        lw = np.asarray(L(np.exp(1j * w * dt)), dtype=complex).ravel()
    else:
        w = np.logspace(-2, 5, 4000)
        lw = np.asarray(L(1j * w), dtype=complex).ravel()
    up = gms > 1.0
    lo = gms < 1.0
    upper = float(gms[up].min()) if up.any() else float("inf")
    lower = float(gms[lo].max()) if lo.any() else 0.0
    i_pm = int(np.argmin(pms)) if pms.size else None
    return {"upper_gain_margin": upper,
            "upper_gain_margin_db": float(20 * np.log10(upper)) if np.isfinite(upper) else float("inf"),
            "upper_phase_crossover_rad_s": float(wpcs[up][np.argmin(gms[up])]) if up.any() else float("nan"),
            "lower_gain_margin": lower,
            "phase_margin_deg": float(pms[i_pm]) if i_pm is not None else float("inf"),
            "gain_crossover_rad_s": float(wgcs[i_pm]) if i_pm is not None else float("nan"),
            "stability_margin": float(np.min(np.abs(1.0 + lw)))}


def _h2_discrete(sys) -> float:
    """sqrt(sum_k h_k^2) of a stable discrete SISO system (D included)."""
    A, B, C, D = (np.asarray(m) for m in (sys.A, sys.B, sys.C, sys.D))
    W = scipy.linalg.solve_discrete_lyapunov(A, B @ B.T)
    return float(np.sqrt((C @ W @ C.T + D @ D.T)[0, 0]))


def _step(sys_r, ts: float | None) -> tuple[float, float]:
    """Overshoot [fraction] of y and the peak |u| per unit step [V/rad] of the r -> [y, u] system."""
    import control

    T = np.arange(0.0, 3.0, ts) if ts else np.linspace(0.0, 3.0, 6001)
    r = control.step_response(sys_r, T=T)
    y, u = np.asarray(r.outputs)[0].ravel(), np.asarray(r.outputs)[1].ravel()
    return float(max(0.0, y.max() - 1.0)), float(np.max(np.abs(u)))


def _zeros_and_modes(K, a0: float, b: float) -> dict:
    """Zeros, slow pole, its step-mode amplitude and the pair's damping (continuous loop)."""
    kd, kp, ki = K
    den = np.poly1d([1.0, a0 + b * kd, b * kp, b * ki])
    poles = den.roots
    real = poles[np.abs(poles.imag) < 1e-9 * np.abs(poles)].real
    slow = float(real.max())
    num = np.poly1d([b * kp, b * ki])
    pair = poles[np.abs(poles.imag) >= 1e-9 * np.abs(poles)]
    return {"controller_zeros": np.sort_complex(np.roots([kd, kp, ki]).astype(complex)),
            "reference_zero": float(-ki / kp), "slow_pole": slow,
            "slow_mode_step_residue": float(num(slow) / (slow * den.deriv()(slow))),
            "pair_damping": float(-pair[0].real / abs(pair[0])) if pair.size else float("nan")}


def disturbance_response(K, a0: float = A0, b: float = B_PRINTED, d_V: float = DISTURBANCE_V,
                         horizon_s: float = DISTURBANCE_HORIZON_S, dt_s: float = DISTURBANCE_DT_S):
    """y(t) [rad] of the continuous linear loop after a step ``d_V`` [V] at the plant input.

    y/d = b s / (s^3 + (a0 + b kd) s^2 + b kp s + b ki) (the reference is zero).

    Returns
    -------
    t : (N,) ndarray [s]
    y : (N,) ndarray [rad]
    """
    import control

    kd, kp, ki = _checks.row("K", K, 3).ravel()
    a0, b = _plant(a0, b)
    d_V = _checks.finite_scalar("d_V", d_V)
    dt_s = _checks.positive("dt_s", dt_s)
    t = np.arange(0.0, _checks.positive("horizon_s", horizon_s) + dt_s / 2, dt_s)
    g = control.tf([b * d_V, 0.0], [1.0, a0 + b * kd, b * kp, b * ki])
    return t, np.asarray(control.step_response(g, T=t).outputs, dtype=float).ravel()


@dataclass
class LinearGainAnalysis:
    """The linear analysis of one PID gain vector (see the module docstring).

    Attributes
    ----------
    m1 : float
        kp = K0's kp (1 + m1) [1].
    K : (3,) ndarray
        [kd, kp, ki].
    ts : float
        Sample period of the sampled results [s].
    poles_continuous : (3,) complex ndarray [1/s]
    poles_sampled_z : (3,) complex ndarray (z-plane)
    poles_sampled_s : (3,) complex ndarray, log(z) / ts [1/s]
    margins_continuous, margins_sampled, margins_sampled_delay1 : dict
        Loop broken at the plant input; the last with a one-sample computation delay.
        ``upper_gain_margin`` [1] (and ``_db``, and its ``upper_phase_crossover_rad_s``): the
        factor by which the loop gain may grow before instability (inf: never);
        ``lower_gain_margin`` [1]: the factor it may shrink to (the loop is conditionally
        stable: the double integrator of ki and the plant puts its low-frequency phase near
        -180 deg; 0: any reduction is stable); ``phase_margin_deg`` at
        ``gain_crossover_rad_s``; ``stability_margin``: min |1 + L| over frequency (the
        inverse of the peak sensitivity), on a grid of 4000 points up to 1e5 rad/s or the
        Nyquist frequency.
    stable_continuous, stable_sampled : bool
    step_overshoot_continuous, step_overshoot_sampled : float
        Overshoot of y for a step in r [fraction of the step].
    step_peak_command_V_per_rad : float
        Largest |u| of the sampled step response per rad of step (linear, before the 10 V limit).
    frequency_rad_s : (F,) ndarray
    tracking_gain : (F,) ndarray
        |S(jw)| = |e / r| of the continuous loop [1].
    command_gain_V_per_rad : (F,) ndarray
        |u / r| of the continuous loop [V/rad].
    noise_gain_pot_V_per_rad, noise_gain_tach_V_s_per_rad : float
        RMS command per RMS white sample noise of each sensor, sampled loop (H2 norms).
    noise_rms_command_V : float
        RMS command produced by the given sensor noise (both sensors, independent) [V].
    controller_zeros : (2,) complex ndarray
        Roots of kd s^2 + kp s + ki [1/s] (the PID acting on the error).
    reference_zero : float
        -ki / kp [1/s], the zero of y/r with the derivative on the measurement (the step).
    slow_pole : float
        The real closed-loop pole nearest the origin [1/s] (continuous).
    slow_mode_step_residue : float
        Amplitude of exp(slow_pole t) in the unit step response y/r [1].
    pair_damping : float
        Damping ratio of the complex closed-loop pair (nan when every pole is real).
    disturbance_times_s, disturbance_y_rad : (3,) ndarray
        y [rad] at those times [s] after a :data:`DISTURBANCE_V` step at the plant input.
    disturbance_peak_rad, disturbance_peak_time_s : float
        The largest y of that response [rad] and when [s].
    """

    m1: float
    K: np.ndarray
    ts: float
    poles_continuous: np.ndarray
    poles_sampled_z: np.ndarray
    poles_sampled_s: np.ndarray
    margins_continuous: dict
    margins_sampled: dict
    margins_sampled_delay1: dict
    stable_continuous: bool
    stable_sampled: bool
    step_overshoot_continuous: float
    step_overshoot_sampled: float
    step_peak_command_V_per_rad: float
    frequency_rad_s: np.ndarray
    tracking_gain: np.ndarray
    command_gain_V_per_rad: np.ndarray
    noise_gain_pot_V_per_rad: float
    noise_gain_tach_V_s_per_rad: float
    noise_rms_command_V: float
    controller_zeros: np.ndarray
    reference_zero: float
    slow_pole: float
    slow_mode_step_residue: float
    pair_damping: float
    disturbance_times_s: np.ndarray
    disturbance_y_rad: np.ndarray
    disturbance_peak_rad: float
    disturbance_peak_time_s: float


def analyse_gain(m1: float, noise_pot_rad: float, noise_tach_rad_s: float, ts: float = 1e-3,
                 freq=tuple(float(w) for w in range(1, 16)), K0=K0_PRINTED, a0: float = A0,
                 b: float = B_PRINTED) -> LinearGainAnalysis:
    """The linear analysis of K0 with kp (1 + m1) (see the module docstring).

    Parameters
    ----------
    m1 : float
        kp multiplier minus one, >= 0 (0: the PID K0).
    noise_pot_rad, noise_tach_rad_s : float
        Std of the white sample noise on the potentiometer [rad] and tachometer [rad/s], >= 0.
    ts : float
        Sample period [s] (1 ms).
    freq : sequence of float
        Frequencies of the tracking and command gains [rad/s] (Figure 5's 1-15).
    K0 : (3,) array_like
        The low-gain PID (printed [2.778, 33.33, 100]).
    a0, b : float
        Plant of Eqn (33).
    """
    import control

    K = high_gain_K0(m1, K0)
    ts = _checks.positive("ts", ts)
    sp = _checks.nonnegative("noise_pot_rad", noise_pot_rad)
    st = _checks.nonnegative("noise_tach_rad_s", noise_tach_rad_s)
    w = np.atleast_1d(_checks.finite_array("freq", freq)).ravel()
    cl_c = _closed_loop(K, None, a0, b)
    cl_d = _closed_loop(K, ts, a0, b)
    pc = np.linalg.eigvals(np.asarray(cl_c.A))
    pz = np.linalg.eigvals(np.asarray(cl_d.A))
    # step in r alone (rdot = 0): outputs y and u
    ov_c, _ = _step(cl_c[[0, 1], 1], None)
    ov_d, peak = _step(cl_d[[0, 1], 1], ts)
    L = loop_transfer_function(K, None, a0=a0, b=b)
    s = 1j * w
    Lw = np.asarray(L(s), dtype=complex).ravel()
    S = 1.0 / (1.0 + Lw)
    kd, kp, ki = K
    C = kd * s + kp + ki / s
    stable_d = bool(np.all(np.abs(pz) < 1.0))
    g_pot = _h2_discrete(cl_d[1, 2]) if stable_d else float("inf")
    g_tach = _h2_discrete(cl_d[1, 3]) if stable_d else float("inf")
    td, yd = disturbance_response(K, a0, b)
    t_read = np.asarray(DISTURBANCE_TIMES_S)
    return LinearGainAnalysis(
        m1=float(m1), K=K, ts=ts, poles_continuous=np.sort_complex(pc), poles_sampled_z=np.sort_complex(pz),
        poles_sampled_s=np.sort_complex(np.log(pz.astype(complex)) / ts),
        margins_continuous=_margins(L), margins_sampled=_margins(loop_transfer_function(K, ts, a0=a0, b=b)),
        margins_sampled_delay1=_margins(loop_transfer_function(K, ts, 1, a0=a0, b=b)),
        stable_continuous=bool(np.all(pc.real < 0)), stable_sampled=stable_d,
        step_overshoot_continuous=ov_c, step_overshoot_sampled=ov_d, step_peak_command_V_per_rad=peak,
        frequency_rad_s=w, tracking_gain=np.abs(S), command_gain_V_per_rad=np.abs(C * S),
        noise_gain_pot_V_per_rad=g_pot, noise_gain_tach_V_s_per_rad=g_tach,
        noise_rms_command_V=float(np.hypot(sp * g_pot, st * g_tach)),
        **_zeros_and_modes(K, a0, b), disturbance_times_s=t_read, disturbance_y_rad=np.interp(t_read, td, yd),
        disturbance_peak_rad=float(yd.max()), disturbance_peak_time_s=float(td[np.argmax(yd)]),
    )


def linear_high_gain(noise_pot_rad: float, noise_tach_rad_s: float, m1=(0.0,) + HIGH_GAIN_M1,
                     ts: float = 1e-3, **kw) -> list[LinearGainAnalysis]:
    """:func:`analyse_gain` for each m1 (default 0, 1, 2, 5: the PID and the three high gains)."""
    return [analyse_gain(float(m), noise_pot_rad, noise_tach_rad_s, ts=ts, **kw)
            for m in np.atleast_1d(_checks.finite_array("m1", m1)).ravel()]
