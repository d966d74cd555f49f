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


def high_gain_K0(m1: float, K0=K0_PRINTED) -> np.ndarray:
    """The linear PID [kd, kp (1 + m1), ki] [V s/rad, V/rad, V/(rad s)]: K0 with only kp raised."""
    m1 = _checks.nonnegative("m1", m1)
    K = np.array(_checks.row("K0", K0, 3).ravel(), dtype=float)
    K[1] *= 1.0 + m1
    return K


def _closed_loop(K, ts: float | None, a0: float, b: float):
    """Closed loop with inputs [rdot, r, n_pot, n_tach] and outputs [y, u, e]; states [v, y, z].

    Continuous when ``ts`` is None, else sampled (ZOH plant, rectangle integrator).
    """
    import control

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
    )


def linear_high_gain(noise_pot_rad: float, noise_tach_rad_s: float, m1=(0.0,) + HIGH_GAIN_M1,
                     ts: float = 1e-3, **kw) -> list[LinearGainAnalysis]:
    """:func:`analyse_gain` for each m1 (default 0, 1, 2, 5: the PID and the three high gains)."""
    return [analyse_gain(float(m), noise_pot_rad, noise_tach_rad_s, ts=ts, **kw)
            for m in np.atleast_1d(_checks.finite_array("m1", m1)).ravel()]
