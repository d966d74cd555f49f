"""What NPID buys without friction: the ideal law k1 = m1 beside the smoothed Eqn (35), same runs.

Notebook 04 (section 7) applies k1 = m1 wherever the switch rule of Eqn (17) allows high gain and
sees the error fall by about 15 dB at 5 rad/s; notebooks 07, 11 and 12 run the servo as the
paper did, with Eqn (35)

    k1 = m1 q1 / (q1 + q0),   q1 = x~' Q_k1 x~ / ||x~||   (0 outside the sector),

and q0 = 0.006, and see a few per cent at 1-2 rad/s. This module runs both laws on the same
frictionless servo runs (same sinusoid, same m1, same sensors, same q1 filter): only the law
that turns q1 into k1 differs.

The compiled servo loop has no switch for "k1 = m1 inside the sector"; it runs Eqn (35), so the
ideal law is Eqn (35) with a tiny q0, :data:`IDEAL_Q0`: once the (filtered) q1 exceeds
1e-5 state units, q1 / (q1 + q0) > 0.9999, so k1 = m1 wherever the switch rule allows high gain
and 0 elsewhere. Units: x~ = [edot, e, int e] is in rad/s, rad and rad s, Q_k1 is scaled to
norm 1 and dimensionless, so q1 and q0 are in those mixed "state units".

* :func:`no_friction_runs`: the two runs (Eqn 35 with the paper's q0, and the ideal law) of one
  setting;
* :func:`no_friction_comparison`: RMS error, high-gain share and the k1 the error sees, for
  each m1 and frequency, for both laws;
* :func:`continuous_ideal_loop`: the same two laws on notebook 04's continuous-time loop
  (:mod:`npid_lib.theory.regulator`: no sampling, no sensors, exact switching);
* :func:`k1_breakdown`: why Eqn (35)'s k1 stays near m1 / 4: q1 rebuilt from e alone, then
  divided by ||x~||, then with the cross term.

This module is numbers only; it draws nothing.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .. import _checks
from ..paper import published
from ..servo.loop import SimResult, simulate
from ..servo.metrics import run_summary, window_start
from ..theory import regulator
from ..theory.design import paper_design
from ..theory.references import Sinusoid
from .choices import AMPLITUDE_RAD, DURATION_S, M1_VALUES, SETTLE_S

#: q0 of Eqn (35) that stands for the ideal law k1 = m1 inside the sector [state units]:
#: q1 / (q1 + q0) > 0.9999 once q1 > 1e-5 (about 1e-7 of the paper's q0 of 0.006).
IDEAL_Q0 = 1e-9
#: Frequencies of the comparison [rad/s]: the 1-2 rad/s of notebooks 07 and 11, notebook 04's
#: 5 rad/s, and the middle band's 10 rad/s.
FREQUENCIES_RAD_S = (1.0, 2.0, 5.0, 10.0)
#: Notebook 04 section 7's continuous-time run: frequency [rad/s], length [s], RMS taken after [s],
#: number of output samples.
CONTINUOUS_FREQ_RAD_S = 5.0
CONTINUOUS_T_END_S = 8.0
CONTINUOUS_AFTER_S = 4.0
CONTINUOUS_POINTS = 1601


def no_friction_runs(freq: float, m1: float, q0: float = published.Q0.value,
                     ideal_q0: float = IDEAL_Q0, **changes) -> tuple[SimResult, SimResult]:
    """One frictionless sinusoid run with Eqn (35) and the same run with the ideal law.

    Parameters
    ----------
    freq : float
        Reference frequency [rad/s].
    m1 : float
        Maximum high-gain coefficient of Eqn (35) [1].
    q0 : float
        Eqn (35)'s transition width for the paper's law [state units] (default 0.006).
    ideal_q0 : float
        The tiny q0 that stands for k1 = m1 inside the sector [state units].
    **changes
        Further settings for :func:`~npid_lib.servo.loop.simulate` (``amplitude`` [rad],
        ``quantization``, ``q1_filter_tau`` [s], ...); ``friction`` is always off.

    Returns
    -------
    (SimResult, SimResult)
        The Eqn (35) run and the ideal-law run.
    """
    if "friction" in changes:
        raise ValueError("friction: these runs are frictionless by definition; drop the keyword")
    q0 = _checks.positive("q0", q0)
    ideal_q0 = _checks.positive("ideal_q0", ideal_q0)
    changes.setdefault("amplitude", AMPLITUDE_RAD)
    changes.setdefault("duration", DURATION_S)
    kw = dict(freq=_checks.positive("freq", freq), m1=_checks.nonnegative("m1", m1), friction=False,
              **changes)
    return simulate(q0=q0, **kw), simulate(q0=ideal_q0, **kw)


def _k1_on(result: SimResult, i0: int) -> float:
    """Mean k1 / m1 over the high-gain samples of the window (nan if none, or m1 = 0) [1]."""
    m1 = result.controller.m1
    on = result.high_gain[i0:]
    return float(np.mean(result.k1[i0:][on]) / m1) if m1 > 0 and on.any() else float("nan")


@dataclass
class NoFrictionComparison:
    """The ideal law and Eqn (35) on the same frictionless runs, per m1 (rows) and frequency.

    Attributes
    ----------
    m1 : (M,) [1]
        The first is 0, the PID (the same run for both laws).
    frequency_rad_s : (F,) [rad/s]
    q0, ideal_q0 : float
        Eqn (35)'s q0 for the paper's law and for the ideal law [state units].
    rms_error_eqn35_rad, rms_error_ideal_rad : (M, F) [rad]
        Steady-state RMS tracking error with each law.
    high_gain_fraction_eqn35, high_gain_fraction_ideal : (M, F) [1]
        Share of the window's samples with k1 > 0.
    k1_on_eqn35, k1_on_ideal : (M, F) [1]
        Mean k1 / m1 over those high-gain samples (nan for m1 = 0).
    chatter_eqn35_V, chatter_ideal_V : (M, F) [V]
        RMS sample-to-sample change of the command
        (:func:`~npid_lib.servo.metrics.chatter_index`): the price of a small q0.
    settings : dict
        The keywords every run shared (amplitude, duration, ...; friction off).
    """

    m1: np.ndarray
    frequency_rad_s: np.ndarray
    q0: float
    ideal_q0: float
    rms_error_eqn35_rad: np.ndarray
    rms_error_ideal_rad: np.ndarray
    high_gain_fraction_eqn35: np.ndarray
    high_gain_fraction_ideal: np.ndarray
    k1_on_eqn35: np.ndarray
    k1_on_ideal: np.ndarray
    chatter_eqn35_V: np.ndarray
    chatter_ideal_V: np.ndarray
    settings: dict = field(default_factory=dict)


def no_friction_comparison(m1=M1_VALUES, freq=FREQUENCIES_RAD_S, q0: float = published.Q0.value,
                           ideal_q0: float = IDEAL_Q0, **changes) -> NoFrictionComparison:
    """RMS error, the k1 the error sees and the chatter: ideal law against Eqn (35), no friction.

    Parameters
    ----------
    m1 : sequence of float
        Maximum high-gain coefficients [1], the first 0 (PID); default 0, 1, 2, 5.
    freq : sequence of float
        Reference frequencies [rad/s] (default :data:`FREQUENCIES_RAD_S`).
    q0, ideal_q0 : float
        Eqn (35)'s q0 for the paper's law (0.006) and for the ideal law [state units].
    **changes
        Further settings shared by every run (see :func:`no_friction_runs`).

    Returns
    -------
    NoFrictionComparison
    """
    m1s = np.atleast_1d(_checks.finite_array("m1", m1)).ravel()
    if m1s.size == 0 or m1s[0] != 0.0:
        raise ValueError(f"m1: expected values starting with 0 (the PID row), got {m1s.tolist()}")
    ws = np.atleast_1d(_checks.finite_array("freq", freq)).ravel()
    names = ("rms_error_{}_rad", "high_gain_fraction_{}", "k1_on_{}", "chatter_{}_V")
    out = {n.format(law): np.full((m1s.size, ws.size), np.nan)
           for n in names for law in ("eqn35", "ideal")}
    settings = {}
    for j, w in enumerate(ws):
        for i, m in enumerate(m1s):
            runs = no_friction_runs(float(w), float(m), q0, ideal_q0, **changes)
            for law, r in zip(("eqn35", "ideal"), runs):
                settle = r.settings.settle
                metrics = run_summary(r, settle=settle)
                i0 = window_start(r.t.size, r.ts, settle, r.freq)
                out[f"rms_error_{law}_rad"][i, j] = metrics["rms_error_rad"]
                out[f"high_gain_fraction_{law}"][i, j] = metrics["high_gain_fraction"]
                out[f"k1_on_{law}"][i, j] = _k1_on(r, i0)
                out[f"chatter_{law}_V"][i, j] = metrics["chatter_V"]
            settings = {k: v for k, v in runs[0].settings.summary().items()
                        if k not in ("freq", "m1", "q0")}
    return NoFrictionComparison(m1=m1s, frequency_rad_s=ws, q0=float(q0), ideal_q0=float(ideal_q0),
                                settings=settings, **out)


@dataclass
class ContinuousComparison:
    """Notebook 04's continuous-time loop (no friction, sampling or sensors), both laws.

    Attributes
    ----------
    m1 : (M,) [1]
    freq : float [rad/s]
    q0 : float
        Eqn (35)'s q0 of the smooth runs [state units].
    rms_error_ideal_rad : (M,) [rad]
        k1 = m1 wherever the switch rule allows it (switched form, exact crossings).
    rms_error_eqn35_rad : (M,) [rad]
        Eqn (35) with q0 (smooth form).
    """

    m1: np.ndarray
    freq: float
    q0: float
    rms_error_ideal_rad: np.ndarray
    rms_error_eqn35_rad: np.ndarray


def continuous_ideal_loop(m1=M1_VALUES, freq: float = CONTINUOUS_FREQ_RAD_S,
                          amplitude: float = AMPLITUDE_RAD,
                          q0: float = published.Q0.value) -> ContinuousComparison:
    """RMS position error of notebook 04's ideal loop with k1 = m1 and with Eqn (35).

    The run of notebook 04 section 7: the design of Section 6, the plant starting on the
    reference, 8 s, RMS of e over t > 4 s on 1601 samples. m1 = 0 is the PID (rule "off").

    Parameters
    ----------
    m1 : sequence of float
        Maximum high-gain coefficients [1].
    freq : float
        Reference frequency [rad/s] (5, notebook 04's).
    amplitude : float
        Reference amplitude [rad].
    q0 : float
        Eqn (35)'s q0 of the smooth runs [state units].
    """
    m1s = np.atleast_1d(_checks.finite_array("m1", m1)).ravel()
    for v in m1s:
        _checks.nonnegative("m1", v)
    q0 = _checks.positive("q0", q0)
    ref = Sinusoid(_checks.nonnegative("amplitude", amplitude), _checks.positive("freq", freq))
    design = paper_design()

    def rms(**kw) -> float:
        sim = regulator.simulate(design, ref(0.0), CONTINUOUS_T_END_S, reference=ref,
                                 n_points=CONTINUOUS_POINTS, **kw)
        late = sim.t > CONTINUOUS_AFTER_S
        return float(np.sqrt(np.mean(sim.error[late, 1] ** 2)))

    ideal, smooth = np.empty(m1s.size), np.empty(m1s.size)
    for i, m in enumerate(m1s):
        if m == 0:
            ideal[i] = smooth[i] = rms(rule="off")
        else:
            ideal[i], smooth[i] = rms(m1=float(m)), rms(m1=float(m), q0=q0)
    return ContinuousComparison(m1=m1s, freq=float(freq), q0=float(q0), rms_error_ideal_rad=ideal,
                                rms_error_eqn35_rad=smooth)


def k1_breakdown(result: SimResult, settle: float | None = None) -> dict:
    """Why Eqn (35) gives k1 well below m1: q1 rebuilt step by step on the high-gain samples.

    On the window's high-gain samples, with x~ = [edot, e, int e] as the controller measured
    it, k1 / m1 = q1 / (q1 + q0) is averaged for q1 computed from

    * ``"e only"``: Q22 |e|, as if x~ were [0, e, 0];
    * ``"/ ||x~||"``: Q22 e^2 / ||x~|| (the norm includes the velocity error);
    * ``"+ cross"``: x~' Q_k1 x~ / ||x~|| (adds 2 Q12 edot e, negative when the error shrinks);
    * ``"unfiltered"``: the controller's own q1 before the low-pass filter;
    * ``"as run"``: the k1 the run applied (filtered q1).

    Parameters
    ----------
    result : SimResult
        A run with m1 > 0.
    settle : float, optional
        Transient discarded [s]; default the run's ``settings.settle``.

    Returns
    -------
    dict
        The five mean k1 / m1 [1] above, plus ``"edot/e"``: the median |edot| / |e| [1/s],
        ``"e_rad"``: the median |e| [rad], and ``"q1"``: the median unfiltered q1 [state units],
        all over the same samples.
    """
    m1, q0 = result.controller.m1, result.controller.q0
    if m1 <= 0:
        raise ValueError(f"result: expected a run with m1 > 0, got m1 = {m1:g}")
    settle = result.settings.settle if settle is None else settle
    i0 = window_start(result.t.size, result.ts, settle, result.freq)
    on = np.flatnonzero(result.high_gain)
    on = on[on >= i0]
    if on.size == 0:
        raise ValueError("result: no high-gain samples in the steady-state window")
    Q = np.array(result.controller.Q_k1)
    x = np.column_stack([result.ydot_d - result.ydot_meas, result.e_meas, result.int_e])[on]
    norm = np.linalg.norm(x, axis=1)
    e = x[:, 1]

    def share(q1) -> float:
        q1 = np.maximum(q1, 0.0)
        return float(np.mean(q1 / (q1 + q0)))

    nz = e != 0
    return {
        "edot/e": float(np.median(np.abs(x[nz, 0] / e[nz]))),
        "e_rad": float(np.median(np.abs(e))),
        "q1": float(np.median(result.q1[on])),
        "e only": share(Q[1, 1] * np.abs(e)),
        "/ ||x~||": share(Q[1, 1] * e ** 2 / norm),
        "+ cross": share(np.einsum("ni,ij,nj->n", x, Q, x) / norm),
        "unfiltered": share(result.q1[on]),
        "as run": float(np.mean(result.k1[on]) / m1),
    }
