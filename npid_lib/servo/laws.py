"""The sampled control laws the servo loop can run, and the near-zero-error chatter remedies.

Every law acts on the measured state error x~ = [edot, e, int e] (Eqns 19-20) and commands

    u = sat( K(x~) x~ ),   K = K0 + k1 K1                                      (Eqns 6, 19)

with its own high-gain coefficient k1 (or, for Eqn 2, its own proportional gain):

``"smoothed_eqn35"`` (default, the law the experiment ran; Section 6.1)
    k1 = m1 q1f / (q1f + q0) where q1f > 0, else 0, q1f the low-pass filtered
    q1 = x~' Q_k1 x~ / ||x~|| of Eqn (35). m1 = 0 is the linear PID K0, and a linear PID of
    any gains is this law with m1 = 0 and those gains in K0 (linear high gain:
    K0 = [kd, kp (1 + m1), ki]).
``"switched_eqn17"`` (Section 2.1, Eqn 17; Eqn 26 for tracking)
    k1 = m1 where q1f > 0, else 0: the switch rule with the constant high gain k1 = m1
    inside the sector, the law Theorems 1 and 2 are proved for, without Eqn (35)'s
    smoothing.
``"phase_eqn3"`` (Introduction, Eqn 3)
    k1 = m1 when sgn(e) = sgn(edot) (the error grows: moving away from the goal), else 0:
    the simple phase-based rule (kp = k0 + k1 moving away, k0 moving toward) with K1 as
    the direction of the added gain ([0, kp, 0]: k_p(t) = kp (1 + m1) while moving away).
``"shahruz_schwartz_eqn2"`` (Introduction, Eqn 2; Shahruz and Schwartz 1994, 1997)
    the magnitude-based NPI law, u = kd edot + [kp + g_p exp(lambda |e|)] e + ki xi with
    xi' = e / (1 + mu^2 e^2): by mu the integral is softer for large errors, by g_p and
    lambda the proportional term stiffer. Eqn (2) is a PI law; on the SRV-02B the
    derivative term kd of K0 is kept, because the PI loop alone is unstable on this plant
    (kp a0 = 78.7 < ki = 100 fails the Routh test of s^3 + a0 s^2 + b kp s + b ki). The
    recorded k1 is the added proportional gain as a multiple of kp, g_p exp(lambda |e|) / kp.
    m1, q0 and K1 are not used.

Near-zero-error remedies (Section 6.1: Kusik found chatter could be reduced by "modifying the
behavior of NPID control around zero error"); each 0 (off) by default:

``dead_zone_e`` [rad] (every law)
    no high gain (k1 = 0; for Eqn 2 no g_p term) while |e| < dead_zone_e.
``dead_zone_q1`` [state units] (Eqn 35 and Eqn 17)
    the switch needs q1f > dead_zone_q1, and Eqn (35) runs on q1f - dead_zone_q1 (so k1
    stays continuous); a stricter switch than Eqn (17), so Theorem 1 still holds.
``hysteresis_q1`` [state units] (Eqn 35 and Eqn 17)
    the switch turns on when q1f rises above dead_zone_q1 + hysteresis_q1 and off only when
    it falls to dead_zone_q1 or below: high gain is never kept where x~' Q_k1 x~ < 0, so
    this too respects Eqn (17). The switch state is the one state the remedy adds.
``q0_growth_error`` [rad] (Eqn 35)
    q0 grows near zero error, q0 (q0_growth_error / |e|) while |e| < q0_growth_error, so
    k1 = m1 q1f |e| / (q1f |e| + q0 q0_growth_error) falls smoothly to 0 at e = 0.

The compiled :func:`control_law` dispatches on the law's index in :data:`LAWS`; its float
parameters come packed in one vector (:func:`law_vector`, ``_L_*`` order).

This module is numerical only; it draws nothing.
"""
from __future__ import annotations

import math

import numba
import numpy as np

#: The control laws, in the order of their integer index in the compiled loop.
LAWS = ("smoothed_eqn35", "switched_eqn17", "phase_eqn3", "shahruz_schwartz_eqn2")
#: The laws that switch on q1 of Eqn (35) (the q1 remedies apply to them).
Q1_LAWS = ("smoothed_eqn35", "switched_eqn17")
#: Shahruz-Schwartz parameters (used only by Eqn 2) and the laws each remedy applies to.
SS_FIELDS = ("ss_mu", "ss_g_p", "ss_lambda")
REMEDY_LAWS = {"dead_zone_e": LAWS, "dead_zone_q1": Q1_LAWS, "hysteresis_q1": Q1_LAWS,
               "q0_growth_error": ("smoothed_eqn35",)}

# entries of the law vector
_L_MU, _L_GP, _L_LAMBDA, _L_DZ_E, _L_DZ_Q1, _L_HYST, _L_Q0G = range(7)
_LAW_VECTOR_FIELDS = SS_FIELDS + tuple(REMEDY_LAWS)


def law_index(law: str) -> int:
    """Index of ``law`` in :data:`LAWS` (ValueError naming ``law`` otherwise)."""
    if law not in LAWS:
        raise ValueError(f"law: expected one of {LAWS}, got {law!r}")
    return LAWS.index(law)


def check_law_settings(params) -> None:
    """The rules tying a ControllerParams' law to its parameters (ValueError naming the field).

    Shahruz-Schwartz parameters are only for Eqn (2), each remedy only for the laws of
    :data:`REMEDY_LAWS`, and Eqn (2) needs a positive kp (its k1 is recorded relative to it).
    """
    law_index(params.law)
    for name in SS_FIELDS:
        if getattr(params, name) != 0.0 and params.law != "shahruz_schwartz_eqn2":
            raise ValueError(f"{name}: a Shahruz-Schwartz parameter of Eqn (2), used only with "
                             f"law='shahruz_schwartz_eqn2', got {getattr(params, name):g} with law={params.law!r}")
    for name, laws in REMEDY_LAWS.items():
        if getattr(params, name) != 0.0 and params.law not in laws:
            raise ValueError(f"{name}: applies to the laws {laws}, got {getattr(params, name):g} "
                             f"with law={params.law!r}")
    if params.law == "shahruz_schwartz_eqn2" and params.K0[1] <= 0.0:
        raise ValueError(f"K0: Eqn (2) needs a positive kp (K0[1]), got {params.K0[1]:g}")


def law_vector(params) -> np.ndarray:
    """The float parameters of the law and remedies of a ControllerParams, in ``_L_*`` order."""
    return np.array([float(getattr(params, name)) for name in _LAW_VECTOR_FIELDS])


@numba.njit(cache=True)
def control_law(ed, e, ie, q1f, hg, alpha, K0, K1, Q, S, m1, q0, u_max, law, L):
    """One sample of the law ``law`` (index in :data:`LAWS`) on measured errors.

    Parameters
    ----------
    ed, e, ie : float
        Measured edot [rad/s], e [rad] and the integral state (int e, or xi of Eqn 2) [rad s].
    q1f : float
        Filtered q1 from the previous sample.
    hg : bool
        Switch state from the previous sample (the hysteresis remedy's memory).
    alpha : float
        Low-pass coefficient of q1 in (0, 1].
    K0, K1 : (3,) arrays
        Gains [V s/rad, V/rad, V/(rad s)].
    Q : (3, 3) array
        Q_k1 of Eqn (34).
    S : (3,) array
        Units of [edot, e, int e] inside Eqn (35) (``ControllerParams.x_scale``).
    m1, q0 : float
        Eqn (35) parameters (m1 also the high gain of Eqns 3 and 17).
    u_max : float
        Saturation [V].
    law : int
        Index in :data:`LAWS`.
    L : (7,) array
        Law and remedy parameters (:func:`law_vector`).

    Returns
    -------
    u, q1, q1f, k1, hg, die : float, float, float, float, bool, float
        Saturated command [V], raw and filtered q1, the high-gain coefficient, the switch
        state, and the integrand of the integral state (e; Eqn 2: e / (1 + mu^2 e^2)) [rad].
    """
    zd, ze, zi = S[0] * ed, S[1] * e, S[2] * ie
    nrm = math.sqrt(zd * zd + ze * ze + zi * zi)
    q1 = 0.0
    if nrm > 0.0:
        qf = (Q[0, 0] * zd * zd + Q[1, 1] * ze * ze + Q[2, 2] * zi * zi
              + 2.0 * (Q[0, 1] * zd * ze + Q[0, 2] * zd * zi + Q[1, 2] * ze * zi))
        q1 = qf / nrm
    q1f = q1f + alpha * (q1 - q1f)
    dz_e = L[_L_DZ_E]
    near_zero = dz_e > 0.0 and abs(e) < dz_e
    die = e
    if law == 3:  # Shahruz-Schwartz, Eqn (2)
        mu = L[_L_MU]
        die = e / (1.0 + mu * mu * e * e)
        extra = 0.0 if near_zero else L[_L_GP] * math.exp(L[_L_LAMBDA] * abs(e))
        k1 = extra / K0[1]
        hg = extra > 0.0
        u = K0[0] * ed + (K0[1] + extra) * e + K0[2] * ie
    else:
        if law == 2:  # phase rule, Eqn (3): high gain while sgn(e) = sgn(edot)
            hg = e * ed > 0.0 and not near_zero
            k1 = m1 if hg else 0.0
        else:  # Eqns (35) and (17) on q1f, with the q1 remedies
            dz_q, hyst = L[_L_DZ_Q1], L[_L_HYST]
            qe = q1f - dz_q if dz_q > 0.0 else q1f
            if hyst > 0.0:
                hg = qe > 0.0 if hg else qe > hyst
            else:
                hg = qe > 0.0
            hg = hg and not near_zero
            if not hg:
                k1 = 0.0
            elif law == 1:
                k1 = m1
            else:
                q0g = L[_L_Q0G]
                if q0g > 0.0 and abs(e) < q0g:
                    k1 = m1 * qe * abs(e) / (qe * abs(e) + q0 * q0g)
                else:
                    k1 = m1 * qe / (qe + q0)
        u = (K0[0] + k1 * K1[0]) * ed + (K0[1] + k1 * K1[1]) * e + (K0[2] + k1 * K1[2]) * ie
    if u > u_max:
        u = u_max
    elif u < -u_max:
        u = -u_max
    return u, q1, q1f, k1, hg, die
