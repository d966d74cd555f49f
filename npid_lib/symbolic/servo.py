"""Closed forms for the SRV-02B servo of Section 6 (Eqns 32-34, Proposition 3, Figure 8).

Model (Eqn 33), x = [ydot, y, int y], input gain b = a0 b0:

    A = [[-a0, 0, 0], [1, 0, 0], [0, 1, 0]],  B = [b, 0, 0]',  C = [0, 1, 0],

PID low gain K0 = [kd, kp, ki] and Q_L = I. The closed-loop characteristic polynomial is
s^3 + (a0 + b kd) s^2 + b kp s + b ki, stable iff every coefficient is positive and
(a0 + b kd) kp > ki (Routh); that Routh factor is the denominator of P.

With K1 = kp1 C (stiffness to position error, kp1 > 0), Q_k1 = kp1 b (e2 P[0, :] + P[:, 0] e2'):
its (1,1) entry is 0, Q12 = kp1 b P11, Q22 = 2 kp1 b P12 (1-based), so on the slice int y = 0
x' Q_k1 x = e (2 Q12 edot + Q22 e), and the sector boundary in quadrants II and IV is the line
of time to arrive -e/edot = 2 Q12/Q22 = P11/P12, independent of kp1.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import sympy as sp

from .. import _checks
from ..theory.references import Sinusoid
from .algebra import lyapunov_exact

#: Symbols of the servo closed forms (all positive): a0 [1/s], b0 [rad/(V s)], b = a0 b0
#: [rad/(V s^2)], kd [V s/rad], kp [V/rad], ki [V/(rad s)].
a0, b0, b, kd, kp, ki = sp.symbols("a_0 b_0 b k_d k_p k_i", positive=True)


def servo_matrices(a: sp.Expr = a0, gain: sp.Expr = b) -> tuple[sp.Matrix, sp.Matrix, sp.Matrix]:
    """A, B, C of Eqn (33) with symbolic (or exact numeric) a0 and input gain b."""
    A = sp.Matrix([[-a, 0, 0], [1, 0, 0], [0, 1, 0]])
    B = sp.Matrix([gain, 0, 0])
    C = sp.Matrix([[0, 1, 0]])
    return A, B, C


@lru_cache(maxsize=1)
def servo_P() -> sp.Matrix:
    """P(a0, b, kd, kp, ki) solving A_L' P + P A_L = -I exactly, A_L = A - B [kd, kp, ki]."""
    A, B, _ = servo_matrices()
    K0 = sp.Matrix([[kd, kp, ki]])
    return lyapunov_exact(A - B * K0, sp.eye(3)).applyfunc(sp.factor)


def routh_factor() -> sp.Expr:
    """(a0 + b kd) kp - ki: positive iff the PID closed loop (with positive gains) is stable."""
    return (a0 + b * kd) * kp - ki


def characteristic_polynomial(s: sp.Symbol | None = None) -> sp.Expr:
    """det(s I - A_L) = s^3 + (a0 + b kd) s^2 + b kp s + b ki."""
    s = sp.Symbol("s") if s is None else s
    A, B, _ = servo_matrices()
    A_L = A - B * sp.Matrix([[kd, kp, ki]])
    return sp.expand((s * sp.eye(3) - A_L).det(method="berkowitz"))


def cpb_expr(in_b0: bool = False) -> sp.Expr:
    """C P B of Eqn (31) in closed form.

    Equal to ((a0 + b kd)^2 + b ki (a0 + b kd) + b^2 ki^2) / (2 b ki ((a0 + b kd) kp - ki)):
    positive whenever the PID loop is stable, so Proposition 3 always holds for this servo
    with Q_L = I. With ``in_b0`` the input gain is written b = a0 b0.
    """
    _, B, C = servo_matrices()
    expr = sp.factor((C * servo_P() * B)[0, 0])
    return sp.factor(expr.subs(b, a0 * b0)) if in_b0 else expr


def time_to_arrive_expr(in_b0: bool = False) -> sp.Expr:
    """Time to arrive of Figure 8 [s]: 2 Q12/Q22 of Q_k1 for K1 along C, = P11/P12 (1-based)."""
    P = servo_P()
    expr = sp.factor(P[0, 0] / P[0, 1])
    return sp.factor(expr.subs(b, a0 * b0)) if in_b0 else expr


def q_k1_expr(kp1: sp.Expr | None = None) -> sp.Matrix:
    """Unscaled Q_k1 = K1' B' P + P B K1 (Eqn 16) for K1 = [0, kp1, 0]; kp1 symbolic by default."""
    kp1 = sp.Symbol("k_p1", positive=True) if kp1 is None else kp1
    _, B, _ = servo_matrices()
    K1 = sp.Matrix([[0, kp1, 0]])
    P = servo_P()
    return (K1.T * B.T * P + P * B * K1).applyfunc(sp.factor)


def _values(a0_: float, b_: float, kd_: float, kp_: float, ki_: float) -> dict:
    vals = {
        a0: _checks.positive("a0", a0_),
        b: _checks.positive("b", b_),
        kd: _checks.positive("kd", kd_),
        kp: _checks.positive("kp", kp_),
        ki: _checks.positive("ki", ki_),
    }
    if (vals[a0] + vals[b] * vals[kd]) * vals[kp] <= vals[ki]:
        raise ValueError(
            f"ki: expected ki < (a0 + b kd) kp = {(vals[a0] + vals[b] * vals[kd]) * vals[kp]:g} "
            f"for a stable PID loop (Routh), got {vals[ki]:g}"
        )
    return vals


def cpb(a0_: float, b_: float, kd_: float, kp_: float, ki_: float) -> float:
    """C P B for the servo (Eqn 31), from the closed form.

    Parameters
    ----------
    a0_ : float
        Motor pole [1/s].
    b_ : float
        Input gain a0 b0 [rad/(V s^2)].
    kd_, kp_, ki_ : float
        PID gains [V s/rad], [V/rad], [V/(rad s)]; must stabilise (Routh).
    """
    return float(_cpb_fn()(*_values(a0_, b_, kd_, kp_, ki_).values()))


def time_to_arrive(a0_: float, b_: float, kd_: float, kp_: float, ki_: float) -> float:
    """The Figure 8 time to arrive [s] for K1 along C, from the closed form P11/P12."""
    return float(_tta_fn()(*_values(a0_, b_, kd_, kp_, ki_).values()))


@lru_cache(maxsize=1)
def _cpb_fn():
    return sp.lambdify((a0, b, kd, kp, ki), cpb_expr(), "math")


@lru_cache(maxsize=1)
def _tta_fn():
    return sp.lambdify((a0, b, kd, kp, ki), time_to_arrive_expr(), "math")


def pid_from_double_zero(zero: float, ki_: float) -> tuple[float, float, float]:
    """PID gains with a double compensator zero at s = -zero and integral gain ki.

    kd s^2 + kp s + ki = kd (s + zero)^2 gives kd = ki / zero^2, kp = 2 ki / zero
    (the paper's zero = 6, ki = 100: kd = 25/9, kp = 100/3).

    Parameters
    ----------
    zero : float
        Magnitude of the double zero [1/s], > 0.
    ki_ : float
        Integral gain [V/(rad s)], > 0.
    """
    z = _checks.positive("zero", zero)
    k = _checks.positive("ki", ki_)
    return k / z**2, 2 * k / z, k


@dataclass(frozen=True)
class SinusoidReference:
    """The exact (sympy) form of ``theory.references.Sinusoid(amplitude, omega)``, and its xi.

    y_d = amplitude sin(omega t) (phase 0, offset 0, int y_d from 0) in the states of Eqn (33):
    ``x_d``, ``xdot_d`` and ``xi`` are what the numerical reference returns from
    ``desired(t)`` and ``xi(t, A)``; :meth:`numeric` gives that reference for numbers.
    """

    t: sp.Symbol  #: time [s]
    amplitude: sp.Symbol  #: Y [rad]
    omega: sp.Symbol  #: [rad/s]
    x_d: sp.Matrix  #: [ydot_d, y_d, int y_d]
    xdot_d: sp.Matrix  #: [yddot_d, ydot_d, y_d]
    xi: sp.Matrix  #: Eqn (24): [amplitude omega (a0 cos - omega sin), 0, 0]
    xi_bar: sp.Expr  #: max_t ||xi|| = amplitude omega sqrt(omega^2 + a0^2)

    def numeric(self, amplitude: float, omega: float) -> Sinusoid:
        """The numerical reference with these values [rad], [rad/s]: ``Sinusoid(amplitude, freq=omega)``."""
        return Sinusoid(amplitude=amplitude, freq=omega)


def sinusoid_reference() -> SinusoidReference:
    """xi(t) of Eqn (24) for the servo tracking y_d = Y sin(omega t) (int y_d from 0).

    The exact counterpart of :class:`npid_lib.theory.references.Sinusoid`, derived here by
    differentiating and integrating y_d. The int y component cancels (footnote 1): xi has only
    a velocity entry, Y omega (a0 cos(omega t) - omega sin(omega t)), whose peak is
    Y omega sqrt(omega^2 + a0^2).
    """
    t = sp.Symbol("t", real=True)
    Y, w = sp.symbols("Y omega", positive=True)
    tau = sp.Symbol("tau", real=True)
    y_d = Y * sp.sin(w * t)
    x_d = sp.Matrix([sp.diff(y_d, t), y_d, sp.integrate(y_d.subs(t, tau), (tau, 0, t))])
    xdot_d = x_d.diff(t)
    A, _, _ = servo_matrices()
    xi = (xdot_d - A * x_d).applyfunc(sp.simplify)
    # amplitude of p cos + q sin is sqrt(p^2 + q^2)
    v = sp.expand(xi[0])
    p = v.coeff(sp.cos(w * t))
    q = v.coeff(sp.sin(w * t))
    xi_bar = sp.factor(sp.sqrt(sp.factor(p**2 + q**2)))
    return SinusoidReference(t, Y, w, x_d, xdot_d, xi, xi_bar)


def sinusoid_xi_bar(amplitude: float, omega: float, a0_: float) -> float:
    """Numeric xi-bar [rad/s^2] for y_d = amplitude sin(omega t): amplitude omega sqrt(omega^2 + a0^2).

    Parameters
    ----------
    amplitude : float
        Reference amplitude [rad], >= 0.
    omega : float
        Reference frequency [rad/s], >= 0.
    a0_ : float
        Motor pole [1/s], > 0.
    """
    Y = _checks.nonnegative("amplitude", amplitude)
    w = _checks.nonnegative("omega", omega)
    a = _checks.positive("a0", a0_)
    return float(Y * w * np.hypot(w, a))


def sinusoid_bounds(design, amplitude: float, omega: float) -> tuple[float, float, float]:
    """(xi-bar, x-bar of Eqn 27, ultimate bound) for a servo design tracking amplitude sin(omega t).

    Parameters
    ----------
    design : NPIDDesign
        A design on the states [ydot, y, int y] of Eqn (33); a0 is read from A[0, 0] = -a0.
    amplitude : float
        Reference amplitude [rad].
    omega : float
        Reference frequency [rad/s].

    Returns
    -------
    xi_bar : float
        max ||xi(t)|| [rad/s^2].
    x_bar : float
        Eqn (27) radius 2 lambda_max(P) xi_bar / lambda_min(Q_L), outside which Vdot < 0.
    ultimate : float
        Radius of the smallest ball containing the smallest V-level set that contains the x-bar ball.
    """
    A = getattr(design, "A", None)
    if A is None or np.shape(A) != (3, 3) or not np.allclose(np.asarray(A)[1:, :], [[1, 0, 0], [0, 1, 0]]):
        raise ValueError("design: expected an NPIDDesign on the servo states [ydot, y, int y] of Eqn (33)")
    xi_bar = sinusoid_xi_bar(amplitude, omega, -float(A[0, 0]))
    return xi_bar, design.bibo_bound(xi_bar), design.ultimate_bound(xi_bar)
