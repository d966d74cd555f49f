"""The NPID controller of Section 6 as it ran on the servo, in error coordinates (Eqns 19-20).

At each sample k (period Ts) the controller reads the measured velocity and position and forms

    x~ = [edot, e, int e] = x_d - x_measured                                   (Eqn 20)
    q1 = z' Q_k1 z / ||z||,  z = diag(x_scale) x~  (0 at x~ = 0; Q_k1 of norm 1)  (Eqn 35)
    q1f = q1f + alpha (q1 - q1f),  alpha = 1 - exp(-Ts / tau)   (Section 6.1 low-pass)
    k1 = m1 q1f / (q1f + q0) if q1f > 0 else 0        (Eqn 35 and the switch rule, Eqn 26)
    u = sat( (K0 + k1 K1) x~ )                                                  (Eqns 6, 19)

The integral state int e is kept by the forward rectangle rule, int e_{k+1} = int e_k + Ts e_k
(int e_0 = 0), on the measured error: the paper implemented the design as a PID on measured
signals, and integrating the error (rather than mixing an exact int y_d with a summed
measured y) leaves no O(Ts) bias between the two. The low-pass filter starts at rest
(q1f = 0 before the first sample). m1 = 0 gives the linear PID baseline K0.

``x_scale`` is the unit in which the experiment's software may have held x~ when it evaluated
Eqn (35) (the paper does not say): the state enters q1 as z = diag(x_scale) x~, while the
gains K0, K1 always act on x~ in rad, rad/s and rad s. A common factor c (degrees: c = 180/pi)
is the same as dividing q0 by c, because q1 is homogeneous of degree 1; different factors per
component (tachometer and potentiometer ADC counts, say) also change which direction of x~
dominates ||z||. The default (1, 1, 1) is SI units.

Defaults: K0 = [2.778, 33.33, 100] as printed, K1 = [0, 33.33, 0], Q_k1 of the NPIDDesign of
Section 6 (Q_L = I), q0 of the paper (``published.Q0``), filter time constant 10 ms (it averages the 36.5 mrad/s
tachometer quantization over about 10 samples while adding only 0.15 rad of lag at the
15 rad/s top of Figure 5, far below the 0.324 s time-to-arrive of the sector boundary).

The other laws the loop can run (the switched Eqn 17, the phase rule of Eqn 3, the
Shahruz-Schwartz law of Eqn 2) and the near-zero-error chatter remedies are settings of the
same dataclass (``law``, ``ss_*``, ``dead_zone_*``, ``hysteresis_q1``, ``q0_growth_error``);
their definitions and the compiled :func:`~npid_lib.servo.laws.control_law` live in
:mod:`npid_lib.servo.laws`. The defaults run the law above, bit for bit.

This module is numerical only; it draws nothing.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import numpy as np

from .. import _checks
from ..paper import published
from ..paper.srv02b import K0_PRINTED, K1 as K1_PAPER
from .laws import LAWS, check_law_settings, control_law, law_index, law_vector  # noqa: F401 (control_law re-exported)


@functools.lru_cache(maxsize=1)
def _paper_Q_k1() -> tuple:
    from ..theory.design import paper_design

    return tuple(map(tuple, paper_design().Q_k[0]))


#: Default time constant of the low-pass filter on q1 [s] (see the module docstring).
DEFAULT_Q1_FILTER_TAU_S = 0.01


@dataclass(frozen=True)
class ControllerParams:
    """Settings of the NPID controller of Section 6.

    Parameters
    ----------
    m1 : float
        Maximum high-gain coefficient of Eqn (35), >= 0 [1]; 0 is the linear PID.
    q0 : float
        Transition width of Eqn (35), > 0 [state units] (default the paper's, ``published.Q0``).
    q1_filter_tau : float
        Time constant of the first-order low-pass on q1 [s], >= 0 (0: no filter).
    K0 : (3,) tuple
        Low-gain PID [kd V s/rad, kp V/rad, ki V/(rad s)] (printed [2.778, 33.33, 100]).
    K1 : (3,) tuple
        High-gain direction [V s/rad, V/rad, V/(rad s)] (paper [0, 33.33, 0]).
    Q_k1 : (3, 3) tuple
        Switching matrix of Eqn (34), norm 1 (default from ``paper_design()``).
    delay_samples : int
        Computation delay: the command computed at sample k is applied over
        [t_{k+d}, t_{k+d+1}) (0: applied at once; 1: the paper-era one-sample delay). Before
        the first command arrives the amplifier outputs 0 V.
    x_scale : (3,) tuple
        Units of [edot, e, int e] inside Eqn (35), each > 0 [1] (default 1, 1, 1: rad/s, rad,
        rad s; see the module docstring).
    law : str
        The control law, one of :data:`~npid_lib.servo.laws.LAWS` (default ``"smoothed_eqn35"``,
        the law above; see :mod:`npid_lib.servo.laws` for Eqns 17, 3 and 2).
    ss_mu, ss_g_p, ss_lambda : float
        Shahruz-Schwartz parameters of Eqn (2), each >= 0: mu [1/rad], g_p [V/rad],
        lambda [1/rad] (only with ``law="shahruz_schwartz_eqn2"``; 0 there is the linear PID).
    dead_zone_e : float
        Near-zero-error remedy: no high gain while |e| < dead_zone_e [rad], >= 0 (0: off).
    dead_zone_q1 : float
        Remedy: the switch needs q1f > dead_zone_q1 [state units], >= 0 (Eqns 35 and 17).
    hysteresis_q1 : float
        Remedy: on above dead_zone_q1 + hysteresis_q1, off at dead_zone_q1 [state units], >= 0.
    q0_growth_error : float
        Remedy: q0 grows as q0 q0_growth_error / |e| while |e| < q0_growth_error [rad], >= 0
        (Eqn 35 only).
    """

    m1: float = 0.0
    q0: float = published.Q0.value
    q1_filter_tau: float = DEFAULT_Q1_FILTER_TAU_S
    K0: tuple = tuple(float(v) for v in K0_PRINTED)
    K1: tuple = tuple(float(v) for v in K1_PAPER)
    Q_k1: tuple = field(default_factory=_paper_Q_k1)
    delay_samples: int = 0
    x_scale: tuple = (1.0, 1.0, 1.0)
    law: str = LAWS[0]
    ss_mu: float = 0.0
    ss_g_p: float = 0.0
    ss_lambda: float = 0.0
    dead_zone_e: float = 0.0
    dead_zone_q1: float = 0.0
    hysteresis_q1: float = 0.0
    q0_growth_error: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "m1", _checks.nonnegative("m1", self.m1))
        object.__setattr__(self, "q0", _checks.positive("q0", self.q0))
        object.__setattr__(self, "q1_filter_tau", _checks.nonnegative("q1_filter_tau", self.q1_filter_tau))
        object.__setattr__(self, "K0", tuple(_checks.row("K0", self.K0, 3).ravel().tolist()))
        object.__setattr__(self, "K1", tuple(_checks.row("K1", self.K1, 3).ravel().tolist()))
        Q = _checks.square_matrix("Q_k1", self.Q_k1, 3)
        if not np.allclose(Q, Q.T):
            raise ValueError("Q_k1: expected a symmetric matrix")
        object.__setattr__(self, "Q_k1", tuple(map(tuple, Q.tolist())))
        object.__setattr__(self, "delay_samples", _checks.integer("delay_samples", self.delay_samples, 0))
        scale = _checks.row("x_scale", self.x_scale, 3).ravel()
        if not np.all(scale > 0):
            raise ValueError(f"x_scale: expected three positive unit factors, got {scale.tolist()}")
        object.__setattr__(self, "x_scale", tuple(scale.tolist()))
        if not isinstance(self.law, str):
            raise ValueError(f"law: expected one of {LAWS}, got {_checks.short(self.law)}")
        for name in ("ss_mu", "ss_g_p", "ss_lambda", "dead_zone_e", "dead_zone_q1", "hysteresis_q1",
                     "q0_growth_error"):
            object.__setattr__(self, name, _checks.nonnegative(name, getattr(self, name)))
        check_law_settings(self)

    def arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """K0 (3,), K1 (3,), Q_k1 (3, 3) and x_scale (3,) as float arrays."""
        return np.array(self.K0), np.array(self.K1), np.array(self.Q_k1), np.array(self.x_scale)

    @property
    def law_index(self) -> int:
        """Index of :attr:`law` in :data:`~npid_lib.servo.laws.LAWS` (the compiled loop's dispatch)."""
        return law_index(self.law)

    def law_vector(self) -> np.ndarray:
        """The law's and the remedies' float parameters, packed for the compiled loop."""
        return law_vector(self)

    def alpha(self, ts: float) -> float:
        """Filter coefficient 1 - exp(-Ts / tau) for sample period ts [s] (1 without filter)."""
        return 1.0 if self.q1_filter_tau == 0 else -math.expm1(-ts / self.q1_filter_tau)
